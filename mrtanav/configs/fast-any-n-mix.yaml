# Issue 35: the fast any-N network trained at once on team sizes 2 to 8 (the groups of
# `any-n.yaml`, scaled up: about the same number of robots per group), `fast-any-n.yaml`'s PPO.
# The local observation (the 4 nearest goals and the 3 nearest other robots) bounds the network's
# cost per robot whatever N is. Validation while training: `--eval-scenario dense-4`.
name: fast-any-n-mix
description: "Fast any-N network, N = 2..8 together (paper arena, scale-N, dense-N), k = 4 goals / 3 robots"
method: fast-any-n
env:
  scenario: paper-train
  num_envs: 128
  overrides:
    r_o_max: 0.0
    progress_goal: nearest_free
  mix:
    - {scenario: scale-2, num_envs: 64}
    - {scenario: dense-3, num_envs: 48}
    - {scenario: scale-4, num_envs: 48}
    - {scenario: dense-4, num_envs: 48}
    - {scenario: dense-6, num_envs: 24}
    - {scenario: scale-8, num_envs: 24}
    - {scenario: dense-8, num_envs: 24}
ppo:
  rollout_steps: 32          # (256 + 64 + 144 + 192 + 192 + 144 + 192 + 192) robots x 32 = 43,008 robot-steps
  lam: 0.95
  gamma: 0.98
  epochs: 2
  clip_eps: 0.2
  c1: 0.5
  c2: 0.01
  lr: 1.0e-3
  lr_schedule: linear
  lr_final: 1.0e-4
  adam_eps: 1.0e-5
  minibatch_size: 4096
  microbatch_size: 4096
  max_grad_norm: 0.5
  reward_scale: 0.1
  bootstrap_truncated: true
  value_norm: true
fast_network:
  sectors: 36
  frames: 2
  laser_width: 64
  width: 32
  hidden: 64
  k_goals: 4
  k_robots: 3
run:
  total_steps: 5000000
  seed: 0
  device: cpu
  threads: 2
  checkpoint_every: 5
