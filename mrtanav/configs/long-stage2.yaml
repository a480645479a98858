# Stage 2 of the shipped Long et al. policy: continue from stage 1 (`long.yaml`) with
# `--init-from runs/long-1/policy.safetensors` on random starts and goals (`nav-train`); a lower
# learning rate. Same network, reward and PPO otherwise.
name: long-stage2
description: "Long et al. stage 2: from stage 1 weights, random starts and goals (nav-train); our PPO settings"
method: long
env:
  scenario: nav-train      # random starts (any heading, near walls too) and random goals
  num_envs: 32
  assignment: index        # robot i -> goal i: random pairings, so crossings and parked robots in the way occur
  navigation_reward: {r_arrival: 15.0, w_g: 2.5, r_collision: -15.0, w_w: -0.1, w_threshold: 0.7}
ppo:
  rollout_steps: 64        # 32 x 64 x 2 = 4,096 robot-steps per iteration
  gamma: 0.99              # Long et al.
  lam: 0.95                # Long et al.
  epochs: 4
  clip_eps: 0.2
  c1: 0.5
  c2: 0.0005               # Long et al.'s entropy weight
  lr: 2.0e-4
  lr_schedule: linear
  lr_final: 2.0e-5
  adam_eps: 1.0e-5
  minibatch_size: 512
  microbatch_size: 256
  max_grad_norm: 0.5
  reward_scale: 0.1
  bootstrap_truncated: true
long_network: {squash: true, log_std_init: -0.5}   # Long et al.'s sigmoid / tanh means (as run for stages 1-2)
run:
  total_steps: 1500000
  seed: 0
  device: cpu
  checkpoint_every: 10
