# Issue 36, leg 6 of docs/results/distil/legs.md, run from the repository root after leg 4:
#   mrtanav train --recipe docs/results/distil/leg6-recipe.yaml --out runs/distil-6
# Leg 5 (DAgger rounds on dense-8 behind the shield, from leg 4, leg 4's samples carried) with every
# expert label projected onto the shield's admissible classes (imitation.shield_labels).
# Hypothesis (measured after leg 5, runs/leg5-veto/measure.py): where the shield vetoes the
# student's first choice, the expert's label is vetoed too in 58-73% of the robot-steps, so leg 5's
# labels taught actions the shield then forbids; projected labels teach the admissible move nearest
# to the expert's.
description: "Leg 6: DAgger on dense-8 behind the shield with shield-projected labels, from leg 4"
eval: {every: 0}
stages:
  - name: dagger-dense-8-shield-labels
    kind: dagger
    config: fast-any-n-mix
    init: none
    steps: 524288            # 16 rounds of 64 steps x 64 worlds x 8 robots
    set: {env.scenario: dense-8, env.num_envs: 64, env.mix: [], run.threads: 2, fast_network.k_goals: 8,
          fast_network.k_robots: 7, fast_network.width: 64, fast_network.hidden: 128,
          run.init_from: runs/distil-4/1-dagger-dense-8/policy.safetensors}
    imitation: {steps_per_round: 64, beta0: 0.3, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 500000, carry: true, shield: true, shield_labels: true}
