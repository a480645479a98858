# Issue 36, leg 24 of docs/results/distil/legs.md: distil-any-n-v6 (leg 21) with the shield's 2 cm margin
# removed (shield.margin: 0.0: robots keep the collision distance itself from a parked robot's centre) in the
# endgame DAgger stage, the scale-16 stage and PPO; stages 1-3 are leg 21's (kept from runs/leg21).
# Evaluated behind the same shield: --baseline-config runs/leg22/margin00.yaml (shield: {margin: 0.0}).
description: "leg 21 (distil-any-n-v6) with the shield margin 0 from the endgame stage on (leg 24)"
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
  - name: dagger-endgame-8
    kind: dagger
    config: fast-any-n-mix
    steps: 327680            # 10 rounds of 64 steps x 64 worlds x 8 robots
    set: {shield.margin: 0.0, env.scenario: dense-8, env.num_envs: 64, env.mix: [], run.threads: 1,
          env.overrides: {r_o_max: 0.0, progress_goal: nearest_free, starts_parked: 5},
          fast_network.k_goals: 8, fast_network.k_robots: 7, fast_network.width: 64,
          fast_network.hidden: 128, fast_network.goal_rank: free_first, fast_network.assign: sinkhorn,
          fast_network.assign_attend: 3.0}
    imitation: {steps_per_round: 64, beta0: 0.3, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 500000, shield: true, shield_labels: true, carry: true}
  - name: dagger-scale-16
    kind: dagger
    config: fast-any-n-mix
    steps: 524288            # 16 rounds of 64 steps x 32 worlds x 16 robots
    set: {shield.margin: 0.0, env.scenario: scale-16, env.num_envs: 32, env.mix: [], run.threads: 1,
          fast_network.k_goals: 8, fast_network.k_robots: 7, fast_network.width: 64,
          fast_network.hidden: 128, fast_network.goal_rank: free_first, fast_network.assign: sinkhorn,
          fast_network.assign_attend: 3.0}
    imitation: {steps_per_round: 64, beta0: 0.3, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 500000, shield: true, shield_labels: true}
  - name: ppo-mix
    config: fast-any-n-mix
    steps: 2000000
    set: {shield.margin: 0.0, env.scenario: dense-8, env.num_envs: 16, run.threads: 1,
          fast_network.k_goals: 8, fast_network.k_robots: 7, fast_network.width: 64,
          fast_network.hidden: 128, fast_network.goal_rank: free_first, fast_network.assign: sinkhorn,
          fast_network.assign_attend: 3.0,
          env.mix: [{scenario: scale-16, num_envs: 16}, {scenario: scale-8, num_envs: 16},
                 {scenario: dense-8, overrides: {starts_parked: 5}, num_envs: 8}],
          ppo.shield: true, ppo.shield_penalty: 0.5, ppo.ref_kl: 0.3, ppo.ref_kl_final: 0.0,
          ppo.lr: 3.0e-4, ppo.lr_final: 3.0e-5}
