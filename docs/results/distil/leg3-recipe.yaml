# Issue 36, leg 3 of docs/results/distil/legs.md, run from the repository root after leg 2:
#   mrtanav train --recipe docs/results/distil/leg3-recipe.yaml --out runs/distil-3
# Leg 2's scale-8 stage again, with every other robot of an 8-robot team in view (k_robots 7
# instead of 4). Hypothesis: leg 2's Category B collisions come from robots parked out of view:
# "who holds goal k" is computed over the robots in view, so a goal held by a robot beyond the 4
# nearest looks free. Starts from leg 2's scale-4 stage (a set network: its weights serve any
# number of robots in view); 2 epochs per round, 200,000 samples kept.
description: "Leg 3: DAgger on scale-8 with 8 goals / 7 robots in view, from leg 2's scale-4 student"
eval: {every: 0}
stages:
  - name: dagger-scale-8
    kind: dagger
    config: fast-any-n-mix
    init: none
    steps: 983040            # 30 rounds of 64 steps x 64 worlds x 8 robots
    set: {env.scenario: scale-8, env.num_envs: 64, env.mix: [], run.threads: 1, fast_network.k_goals: 8,
          fast_network.k_robots: 7, fast_network.width: 64, fast_network.hidden: 128,
          run.init_from: runs/distil-2/1-dagger-scale-4/policy.safetensors}
    imitation: {steps_per_round: 64, beta0: 0.5, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 200000}
