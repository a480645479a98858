# Issue 36, leg 13c (the control of leg 13) of docs/results/distil/legs.md, run from the repository root after leg 12:
#   mrtanav train --recipe docs/results/distil/leg13c-recipe.yaml --out runs/distil-13c
# The control: the same DAgger without the share (fast_network.assign: none) from leg 10b's student,
# so that leg 13's agreement with the expert can be told apart from what DAgger alone gives.
description: "Leg 13c: leg 13 without the assignment share (the control), from leg 10b"
eval: {every: 0}
stages:
  - name: dagger-scale-16-control
    kind: dagger
    config: fast-any-n-mix
    init: none
    steps: 524288            # 16 rounds of 64 steps x 32 worlds x 16 robots
    set: {env.scenario: scale-16, env.num_envs: 32, env.mix: [], run.threads: 1, fast_network.k_goals: 8,
          fast_network.k_robots: 7, fast_network.width: 64, fast_network.hidden: 128,
          fast_network.goal_rank: free_first, fast_network.assign: none,
          run.init_from: runs/ft-8/policy.safetensors}
    imitation: {steps_per_round: 64, beta0: 0.3, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 500000, carry: false, shield: true, shield_labels: true}
