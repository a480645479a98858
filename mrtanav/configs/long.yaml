# Long et al. (2018)'s navigation policy, retrained in our simulator for the baselines.
# Their network, observation (3 lidar frames, polar goal, velocity), Gaussian actions and reward
# (arrival +15, progress 2.5 per m, collision -15, rotation -0.1 |w| above 0.7 rad/s); PPO with our
# CPU settings (fast.yaml) instead of theirs (lr 5e-5, 128-step horizons of 24-44 robots, clip 0.1,
# value weight 20, entropy 5e-4): on a 2-core CPU their learning rate would not converge within
# the budget. The paper's authors (Elfakharany & Ismail 2021) trained Long with Long's hyper-parameters for 22 h.
name: long
description: "Long et al. 2018 policy on pre-assigned goals (index), paper arena, random goals; our PPO settings"
method: long
env:
  scenario: paper-train    # paper arena and starts, random goals (half pushed toward walls), new every episode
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
  lr: 3.0e-4
  lr_schedule: linear
  lr_final: 3.0e-5
  adam_eps: 1.0e-5
  minibatch_size: 512
  microbatch_size: 256
  max_grad_norm: 0.5
  reward_scale: 0.1
  bootstrap_truncated: true
long_network: {squash: true, log_std_init: -0.5}   # Long et al.'s sigmoid / tanh means (as run for stages 1-2)
run:
  total_steps: 3000000
  seed: 0
  device: cpu
  checkpoint_every: 10
