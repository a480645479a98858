# Stage 3 of the shipped Long et al. policy: linear (unsquashed) mean heads, re-initialised, on the
# stage-2 trunk (`--init-from runs/long-2/checkpoint.safetensors`), random starts and goals. Stages
# 1-2 used Long's sigmoid/tanh means; the v mean saturated at 1 (the robot never slowed down and
# arced into walls when its goal was behind it), and a saturated sigmoid has no gradient left.
name: long-stage3
description: "Long et al. stage 3: linear mean heads re-initialised on the stage-2 trunk, nav-train"
method: long
env:
  scenario: nav-train
  num_envs: 32
  assignment: index
  navigation_reward: {r_arrival: 15.0, w_g: 2.5, r_collision: -15.0, w_w: -0.1, w_threshold: 0.7}
ppo:
  rollout_steps: 64
  gamma: 0.99
  lam: 0.95
  epochs: 4
  clip_eps: 0.2
  c1: 0.5
  c2: 0.0005
  lr: 2.0e-4
  lr_schedule: linear
  lr_final: 2.0e-5
  adam_eps: 1.0e-5
  minibatch_size: 512
  microbatch_size: 256
  max_grad_norm: 0.5
  reward_scale: 0.1
  bootstrap_truncated: true
long_network: {squash: false, log_std_init: -0.5}
run:
  total_steps: 2000000
  seed: 0
  device: cpu
  checkpoint_every: 10
  init_exclude: [mean.]    # the mean heads start fresh (linear now); trunk, value head and log-std carry over
