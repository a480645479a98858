# Issue 36, item 1: distil the privileged `expert` (policies/expert.py) into the fast any-N network
# with the local view of fast-any-n-mix (the 4 nearest goals, the 3 nearest other robots), by
# behaviour cloning then DAgger rounds (train/dagger_run.py), over a curriculum of team sizes:
# scale-4, then scale-8, then dense-8 (one stage per N: a stage's samples share one shape).
# Every stage's worlds are training distributions (docs/splits.md); its validation is separate
# (`mrtanav eval ... --seed 12345`, docs/results/distil/legs.md).
description: "Expert distilled into the fast any-N network (k = 4 goals / 3 robots): DAgger on scale-4, scale-8, dense-8"
eval: {every: 0}
stages:
  - name: dagger-scale-4
    kind: dagger
    config: fast-any-n-mix
    init: none
    steps: 327680            # 20 rounds of 64 steps x 64 worlds x 4 robots
    set: {env.scenario: scale-4, env.num_envs: 64, env.mix: [], run.threads: 1}
    imitation: {steps_per_round: 64, beta0: 1.0, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 300000}
  - name: dagger-scale-8
    kind: dagger
    config: fast-any-n-mix
    steps: 983040            # 30 rounds of 64 steps x 64 worlds x 8 robots
    set: {env.scenario: scale-8, env.num_envs: 64, env.mix: [], run.threads: 1}
    imitation: {steps_per_round: 64, beta0: 0.5, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 300000}
  - name: dagger-dense-8
    kind: dagger
    config: fast-any-n-mix
    steps: 655360            # 20 rounds of 64 steps x 64 worlds x 8 robots
    set: {env.scenario: dense-8, env.num_envs: 64, env.mix: [], run.threads: 1}
    imitation: {steps_per_round: 64, beta0: 0.5, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 5.0e-4,
                buffer_size: 300000}
