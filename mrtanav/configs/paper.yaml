# The paper's training settings, exactly Table 2 (Elfakharany & Ismail 2021, Sec. 5.2), plus the
# authors' code where the paper is silent (K = 17 classes per head, minibatch 256, Adam eps 1e-7,
# laser layer 128 as the paper says; the code used 256). 10 parallel worlds x 2 robots (Sec. 5.1).
# One iteration = 1100 steps x 10 envs x 2 robots = 22,000 robot-steps; the paper trained ~8k
# iterations (94 h on a DGX-1).
name: paper
description: "Paper Table 2: PPO, 10 envs x 2 robots, T_th 1100, E 10, lr 5e-5"
env:
  scenario: paper          # fixed starts, 33 training goal pairs (docs/authors-code.md 1-2)
  num_envs: 10
  overrides:
    q: 5                   # consecutive frames per observation
    T_max: 120.0           # max. episode time [s]
    E_g: 50                # episodes before the goal positions change
    r_terminal: 15.0
    w_g: 200.0
    w_oth1: 3.5
    w_oth2: 3.409
    w_t: -5.0
    R: 0.2                 # robot radius [m]
    K: 17                  # classes per action head (authors' code; the paper gives no number)
ppo:
  rollout_steps: 1100      # T_th, data collection threshold (per robot)
  lam: 0.92                # GAE decay (the authors' code hard-codes 0.95)
  gamma: 0.98
  epochs: 10               # E
  clip_eps: 0.2            # epsilon
  c1: 5.0                  # value loss factor
  c2: 0.01                 # entropy factor
  lr: 5.0e-5               # l_r, constant (the code's decay schedule never takes effect)
  lr_schedule: constant
  adam_eps: 1.0e-7         # Keras default used by the authors
  minibatch_size: 256      # authors' code
  microbatch_size: 128     # compute chunk only: same gradient, faster on CPU caches
  max_grad_norm: null      # no clipping in the paper or the code
  reward_scale: 1.0
  bootstrap_truncated: true
network:
  laser_width: 128
run:
  total_steps: 176000000   # ~8k iterations x 22,000 robot-steps, as in the paper
  seed: 0
  device: cpu
  checkpoint_every: 10
