# The any-N recipe: one attention network (mrtanav/policies/set_network.py) trained at once on
# team sizes 2 to 8, in the paper arena and in arenas at the paper's density. Everything PPO does is
# `fast.yaml`'s; what differs is the data (eight groups of environments per iteration, about the same
# number of robots each, so no team size dominates) and the network. The lidar encoder starts from
# the shipped 2-robot policy's (same layers and shapes); everything else starts fresh.
# Validation while training: `--eval-scenario dense-4` with its own seed (never a test seed).
name: any-n
description: "Any-N attention policy: N = 2..8 trained together (paper arena, scale-N, dense-N), fast.yaml's PPO"
method: any-n
env:
  scenario: paper-train      # the paper's starts with random goals (paper family's training distribution)
  num_envs: 16
  overrides:
    r_o_max: 0.0             # as fast.yaml: only the occupied-goal penalty part of r_o
    # r_d pays progress toward the nearest goal nobody holds. The paper's r_d (nearest goal, held
    # or not) pays up to +10 a step for driving into a goal a parked robot holds, and only -15 for
    # the crash: with 3-8 robots every Category B collision of two earlier runs was exactly that
    # (docs/results/any-n-v1/legs.md)
    progress_goal: nearest_free
  mix:
    - {scenario: scale-2, num_envs: 8}
    - {scenario: dense-3, num_envs: 6}
    - {scenario: scale-4, num_envs: 6}
    - {scenario: dense-4, num_envs: 6}
    - {scenario: dense-6, num_envs: 3}
    - {scenario: scale-8, num_envs: 3}
    - {scenario: dense-8, num_envs: 3}
ppo:
  rollout_steps: 64
  lam: 0.95
  gamma: 0.98
  epochs: 4
  clip_eps: 0.2
  c1: 0.5
  c2: 0.01
  lr: 5.0e-4
  lr_schedule: linear
  lr_final: 5.0e-5
  adam_eps: 1.0e-5
  minibatch_size: 512
  microbatch_size: 128
  max_grad_norm: 0.5
  reward_scale: 0.1
  bootstrap_truncated: true
set_network:
  laser_width: 128
  width: 64
run:
  total_steps: 5000000
  seed: 0
  device: cpu
  threads: 2
  checkpoint_every: 5
  init_from: mrtanav/pretrained/policy.safetensors
  init_only: [conv1_, conv2_, laser_fc_]
