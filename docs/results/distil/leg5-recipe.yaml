# Issue 36, leg 5 of docs/results/distil/legs.md, run from the repository root after leg 4:
#   mrtanav train --recipe docs/results/distil/leg5-recipe.yaml --out runs/distil-5
# DAgger rounds on dense-8 in which the student drives behind the action shield (imitation.shield),
# from leg 4's student, leg 4's samples (scale-8 and dense-8) carried. Hypothesis: behind the shield
# the student's failures are time-outs, robots that wait where the shield stops them; those states
# are never visited unshielded, so no expert label ever covered them. Collected behind the shield,
# the expert labels them with what it would do there (go around, or another goal).
description: "Leg 5: DAgger on dense-8 behind the shield, from leg 4's student, leg 4's samples carried"
eval: {every: 0}
stages:
  - name: dagger-dense-8-shield
    kind: dagger
    config: fast-any-n-mix
    init: none
    steps: 524288            # 16 rounds of 64 steps x 64 worlds x 8 robots
    set: {env.scenario: dense-8, env.num_envs: 64, env.mix: [], run.threads: 2, fast_network.k_goals: 8,
          fast_network.k_robots: 7, fast_network.width: 64, fast_network.hidden: 128,
          run.init_from: runs/distil-4/1-dagger-dense-8/policy.safetensors}
    imitation: {steps_per_round: 64, beta0: 0.3, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 500000, carry: true, shield: true}
