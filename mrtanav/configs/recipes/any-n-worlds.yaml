# The complex-worlds curriculum (docs/worlds.md): the shipped any-n weights (any-n-worlds.yaml's
# run.init_from) first on clutter-2 alone, then on teams of up to 4 with movers, then on the whole
# any-n-worlds mix (N up to 8, -realistic groups, empty arenas). Runs 1 and 2 of
# docs/results/any-n-worlds/legs.md trained the whole mix from the start and did not learn; on
# clutter-2 alone the same network did (the diagnostics there).
description: "any-n fine-tuned for the worlds in three stages: clutter-2, then N <= 4 with movers, then the whole any-n-worlds mix"
eval: {every: 20, scenario: clutter-4, sim_hours: 0.1}   # validation seed 12345 (docs/splits.md)
stages:
  - name: clutter-2
    config: any-n-worlds
    steps: 1228800            # 300 iterations of 32 envs x 2 robots x 64 steps
    set:
      env.scenario: clutter-2
      env.num_envs: 32
      env.mix: []
  - name: small-teams
    config: any-n-worlds
    steps: 1228800            # 200 iterations of 6,144 robot-steps
    set:
      env.scenario: clutter-2
      env.num_envs: 8
      env.mix:
        - {scenario: clutter-4, num_envs: 6}
        - {scenario: movers-2, num_envs: 8}
        - {scenario: movers-4, num_envs: 6}
        - {scenario: scale-4, num_envs: 4}
      ppo.lr: 1.5e-4
      ppo.lr_final: 5.0e-5
  - name: whole-mix
    config: any-n-worlds
    steps: 1945600            # 200 iterations of 9,728 robot-steps
    set:
      ppo.lr: 1.0e-4
      ppo.lr_final: 1.0e-5
