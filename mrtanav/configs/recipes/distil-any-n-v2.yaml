# Issue 36, leg 2 of docs/results/distil/legs.md: distil-any-n with a wider student (goal tokens 64,
# trunk 128) whose local view holds the 8 nearest goals and the 4 nearest other robots (leg 1's
# 4 goals can all be taken at N = 8, leaving no free goal in view), and 3 epochs per round; by
# behaviour cloning then DAgger rounds (train/dagger_run.py), over a curriculum of team sizes:
# scale-4, then scale-8, then dense-8 (one stage per N: a stage's samples share one shape).
# Every stage's worlds are training distributions (docs/splits.md); its validation is separate
# (`mrtanav eval ... --seed 12345`, docs/results/distil/legs.md).
description: "Expert distilled into the fast any-N network, wider, k = 8 goals / 4 robots: DAgger on scale-4, scale-8, dense-8"
eval: {every: 0}
stages:
  - name: dagger-scale-4
    kind: dagger
    config: fast-any-n-mix
    init: none
    steps: 327680            # 20 rounds of 64 steps x 64 worlds x 4 robots
    set: {env.scenario: scale-4, env.num_envs: 64, env.mix: [], run.threads: 1, fast_network.k_goals: 8,
          fast_network.k_robots: 4, fast_network.width: 64, fast_network.hidden: 128}
    imitation: {steps_per_round: 64, beta0: 1.0, beta_decay: 0.85, epochs: 3, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 300000}
  - name: dagger-scale-8
    kind: dagger
    config: fast-any-n-mix
    steps: 983040            # 30 rounds of 64 steps x 64 worlds x 8 robots
    set: {env.scenario: scale-8, env.num_envs: 64, env.mix: [], run.threads: 1, fast_network.k_goals: 8,
          fast_network.k_robots: 4, fast_network.width: 64, fast_network.hidden: 128}
    imitation: {steps_per_round: 64, beta0: 0.5, beta_decay: 0.85, epochs: 3, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 300000}
  - name: dagger-dense-8
    kind: dagger
    config: fast-any-n-mix
    steps: 655360            # 20 rounds of 64 steps x 64 worlds x 8 robots
    set: {env.scenario: dense-8, env.num_envs: 64, env.mix: [], run.threads: 1, fast_network.k_goals: 8,
          fast_network.k_robots: 4, fast_network.width: 64, fast_network.hidden: 128}
    imitation: {steps_per_round: 64, beta0: 0.5, beta_decay: 0.85, epochs: 3, minibatch_size: 2048, lr: 5.0e-4,
                buffer_size: 300000}
