name: long-stage3
description: 'Long et al. stage 3: linear mean heads re-initialised on the stage-2
  trunk, nav-train'
method: long
env:
  scenario: nav-train
  overrides: {}
  num_envs: 32
  compile: false
  assignment: index
  navigation_reward:
    r_arrival: 15.0
    w_g: 2.5
    r_collision: -15.0
    w_w: -0.1
    w_threshold: 0.7
ppo:
  rollout_steps: 64
  gamma: 0.99
  lam: 0.95
  epochs: 4
  clip_eps: 0.2
  c1: 0.5
  c2: 0.0005
  lr: 0.0002
  lr_schedule: linear
  lr_final: 2.0e-05
  adam_eps: 1.0e-05
  minibatch_size: 512
  microbatch_size: 256
  max_grad_norm: 0.5
  reward_scale: 0.1
  bootstrap_truncated: true
network:
  laser_width: 128
long_network:
  squash: false
  log_std_init: -0.5
run:
  total_steps: 2000000
  seed: 0
  device: cpu
  threads: null
  checkpoint_every: 10
  init_from: runs/long-2/checkpoint.safetensors
  init_exclude:
  - mean.
