# Issue 36, leg 14 of docs/results/distil/legs.md: legs 1-13b folded into one recipe from fresh
# weights, so that the student can be trained again with another seed (the three training seeds):
#   mrtanav train --recipe distil-any-n-v3 --seed S --out runs/v3-sS      (resumable with --resume)
# Hypothesis: what made leg 13b's student (runs/ft-11) was the view (free goals first, every robot
# in view, the assignment share with its pooling prior) and DAgger behind the shield with
# projected labels (leg 13: agreement 80% with the share, 48% without), then leg 10b's PPO behind
# the shield; the long chain of legs before it (2-12) is not needed once the share is in view.
# DAgger over a curriculum of team sizes (one stage per shape: scale-4, scale-8, dense-8,
# scale-16), then PPO on the dense-8 / scale-16 / scale-8 mix of legs 8-13b.
description: >-
  The expert distilled into the fast any-N network with the assignment share (DAgger over N = 4..16
  behind the shield), then PPO behind the shield on a mix of N = 8 and 16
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
  - name: ppo-mix
    config: fast-any-n-mix
    steps: 1000000
    set: {env.scenario: dense-8, env.num_envs: 24, run.threads: 1,
          fast_network.k_goals: 8, fast_network.k_robots: 7, fast_network.width: 64,
          fast_network.hidden: 128, fast_network.goal_rank: free_first, fast_network.assign: sinkhorn,
          fast_network.assign_attend: 3.0,
          env.mix: [{scenario: scale-16, num_envs: 16}, {scenario: scale-8, num_envs: 16}],
          ppo.shield: true, ppo.shield_penalty: 0.5, ppo.ref_kl: 0.3, ppo.ref_kl_final: 0.0,
          ppo.lr: 3.0e-4, ppo.lr_final: 3.0e-5}
