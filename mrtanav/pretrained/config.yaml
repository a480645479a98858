name: fast
description: 'Tuned for a 2-core CPU: 32 envs x 2 robots, random training goals, 64-step
  rollouts, lr 5e-4 decaying, r_o <= 0'
env:
  scenario: paper-train
  overrides:
    r_o_max: 0.0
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
  lr: 0.0005
  lr_schedule: linear
  lr_final: 5.0e-05
  adam_eps: 1.0e-05
  minibatch_size: 512
  microbatch_size: 128
  max_grad_norm: 0.5
  reward_scale: 0.1
  bootstrap_truncated: true
network:
  laser_width: 128
run:
  total_steps: 3000000
  seed: 0
  device: cpu
  threads: null
  checkpoint_every: 10
  init_from: runs/mrta-1/stage1-it470.safetensors
