name: fast
description: 'Tuned for a 2-core CPU: 32 envs x 2 robots, random training goals, 64-step
  rollouts, lr 1e-3 decaying'
env:
  scenario: paper-random-goals
  overrides: {}
  num_envs: 32
  compile: false
ppo:
  rollout_steps: 64
  gamma: 0.98
  lam: 0.95
  epochs: 4
  clip_eps: 0.2
  c1: 0.5
  c2: 0.01
  lr: 0.001
  lr_schedule: linear
  lr_final: 0.0001
  adam_eps: 1.0e-05
  minibatch_size: 512
  microbatch_size: 128
  max_grad_norm: 0.5
  reward_scale: 0.1
  bootstrap_truncated: true
network:
  laser_width: 128
run:
  total_steps: 6000000
  seed: 0
  device: cpu
  threads: null
  checkpoint_every: 10
