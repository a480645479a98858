# Issue 36, leg 4 of docs/results/distil/legs.md, run from the repository root after leg 3:
#   mrtanav train --recipe docs/results/distil/leg4-recipe.yaml --out runs/distil-4
# A dense-8 DAgger stage from leg 3's scale-8 student that keeps leg 3's samples (imitation.carry).
# Hypothesis: leg 1's dense-8 stage made scale-8 worse because its buffer held dense-8 samples
# only; starting the buffer with the scale-8 samples (same N = 8, G = 8 and view), and keeping
# both (buffer_size 400,000), the student learns dense-8 without forgetting scale-8.
description: "Leg 4: DAgger on dense-8 from leg 3's scale-8 student, leg 3's samples carried"
eval: {every: 0}
stages:
  - name: dagger-dense-8
    kind: dagger
    config: fast-any-n-mix
    init: none
    steps: 786432            # 24 rounds of 64 steps x 64 worlds x 8 robots
    set: {env.scenario: dense-8, env.num_envs: 64, env.mix: [], run.threads: 2, fast_network.k_goals: 8,
          fast_network.k_robots: 7, fast_network.width: 64, fast_network.hidden: 128,
          run.init_from: runs/distil-3/1-dagger-scale-8/policy.safetensors}
    imitation: {steps_per_round: 64, beta0: 0.5, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 400000, carry: true}
