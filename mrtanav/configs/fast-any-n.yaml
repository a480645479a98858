# Issue 35: the fast any-N network (mrtanav/policies/fast_network.py) on the N = 2 training
# distribution of `fast.yaml` (paper starts, random goals), with a PPO loop sized for a 2-core CPU:
# many environments (the simulator's cost per robot falls with the batch), short rollouts, few
# epochs over large minibatches (MAPPO's finding), value normalisation. Rollouts act through the
# inference-mode sampling path and store the network's prepared observation (lidar sectors).
# Validation while training: `--eval-scenario paper-random-goals` (seed 12345, the default).
name: fast-any-n
description: "Fast any-N network at N = 2: 256 envs x 2 robots, 32-step rollouts, 2 epochs of 4 minibatches, value norm"
method: fast-any-n
env:
  scenario: paper-train
  num_envs: 256
  overrides:
    r_o_max: 0.0             # as fast.yaml
    progress_goal: nearest_free   # as any-n.yaml
ppo:
  rollout_steps: 32          # 256 x 32 x 2 = 16,384 robot-steps per iteration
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
run:
  total_steps: 3000000
  seed: 0
  device: cpu
  threads: 2
  checkpoint_every: 10
