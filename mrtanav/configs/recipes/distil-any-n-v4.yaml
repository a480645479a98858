# Issue 36, leg 17 of docs/results/distil/legs.md: distil-any-n-v3 with leg 13b's lineage restated.
#   mrtanav train --recipe distil-any-n-v4 --seed S --out runs/v4-sS      (resumable with --resume)
# Hypothesis (leg 14): v3's student, trained from fresh weights, falls short of leg 13b's on dense-8
# behind the shield (83.7% solved against 93.2%, its time-outs 16.3% against 6.8%). Leg 13b's DAgger
# on scale-16 started from a student with some 10M robot-steps of PPO behind the shield, much of it on
# dense-8 (legs 7-12); v3 goes from DAgger straight to 1M steps of PPO. Here 2M steps of the same PPO
# come between the DAgger rounds on N = 4..8 and those on scale-16, then the 1M steps of leg 13b.
# Stages 1-3 are v3's (the same names and keys: a v3 run's first three stage folders can be kept).
description: >-
  distil-any-n-v3 with PPO behind the shield between the DAgger rounds on N = 4..8 and those on
  scale-16 (leg 13b's lineage)
eval: {every: 0}
stages:
  - name: dagger-scale-4
    kind: dagger
    config: fast-any-n-mix
    init: none
    steps: 131072            # 8 rounds of 64 steps x 64 worlds x 4 robots
    set: {env.scenario: scale-4, env.num_envs: 64, env.mix: [], run.threads: 1,
          fast_network.k_goals: 8, fast_network.k_robots: 7, fast_network.width: 64,
          fast_network.hidden: 128, fast_network.goal_rank: free_first, fast_network.assign: sinkhorn,
          fast_network.assign_attend: 3.0}
    imitation: {steps_per_round: 64, beta0: 1.0, beta_decay: 0.7, epochs: 3, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 300000, shield: true, shield_labels: true}
  - name: dagger-scale-8
    kind: dagger
    config: fast-any-n-mix
    steps: 393216            # 12 rounds of 64 steps x 64 worlds x 8 robots
    set: {env.scenario: scale-8, env.num_envs: 64, env.mix: [], run.threads: 1,
          fast_network.k_goals: 8, fast_network.k_robots: 7, fast_network.width: 64,
          fast_network.hidden: 128, fast_network.goal_rank: free_first, fast_network.assign: sinkhorn,
          fast_network.assign_attend: 3.0}
    imitation: {steps_per_round: 64, beta0: 0.5, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 400000, shield: true, shield_labels: true}
  - name: dagger-dense-8
    kind: dagger
    config: fast-any-n-mix
    steps: 393216            # 12 rounds of 64 steps x 64 worlds x 8 robots
    set: {env.scenario: dense-8, env.num_envs: 64, env.mix: [], run.threads: 1,
          fast_network.k_goals: 8, fast_network.k_robots: 7, fast_network.width: 64,
          fast_network.hidden: 128, fast_network.goal_rank: free_first, fast_network.assign: sinkhorn,
          fast_network.assign_attend: 3.0}
    imitation: {steps_per_round: 64, beta0: 0.5, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 400000, shield: true, shield_labels: true}
  - name: ppo-mix-1
    config: fast-any-n-mix
    steps: 2000000
    set: {env.scenario: dense-8, env.num_envs: 24, run.threads: 1,
          fast_network.k_goals: 8, fast_network.k_robots: 7, fast_network.width: 64,
          fast_network.hidden: 128, fast_network.goal_rank: free_first, fast_network.assign: sinkhorn,
          fast_network.assign_attend: 3.0,
          env.mix: [{scenario: scale-16, num_envs: 16}, {scenario: scale-8, num_envs: 16}],
          ppo.shield: true, ppo.shield_penalty: 0.5, ppo.ref_kl: 0.3, ppo.ref_kl_final: 0.0,
          ppo.lr: 3.0e-4, ppo.lr_final: 3.0e-5}
  - name: dagger-scale-16
    kind: dagger
    config: fast-any-n-mix
    steps: 524288            # 16 rounds of 64 steps x 32 worlds x 16 robots
    set: {env.scenario: scale-16, env.num_envs: 32, env.mix: [], run.threads: 1,
          fast_network.k_goals: 8, fast_network.k_robots: 7, fast_network.width: 64,
          fast_network.hidden: 128, fast_network.goal_rank: free_first, fast_network.assign: sinkhorn,
          fast_network.assign_attend: 3.0}
    imitation: {steps_per_round: 64, beta0: 0.3, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 500000, shield: true, shield_labels: true}
  - name: ppo-mix-2
    config: fast-any-n-mix
    steps: 1000000
    set: {env.scenario: dense-8, env.num_envs: 24, run.threads: 1,
          fast_network.k_goals: 8, fast_network.k_robots: 7, fast_network.width: 64,
          fast_network.hidden: 128, fast_network.goal_rank: free_first, fast_network.assign: sinkhorn,
          fast_network.assign_attend: 3.0,
          env.mix: [{scenario: scale-16, num_envs: 16}, {scenario: scale-8, num_envs: 16}],
          ppo.shield: true, ppo.shield_penalty: 0.5, ppo.ref_kl: 0.3, ppo.ref_kl_final: 0.0,
          ppo.lr: 3.0e-4, ppo.lr_final: 3.0e-5}
