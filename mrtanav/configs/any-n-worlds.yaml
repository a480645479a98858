# The complex-worlds recipe: the first any-N policy (any-n-v1, mrtanav/pretrained/any-n-v1) fine-tuned on the
# training worlds of docs/worlds.md (random clutter, moving cylinders) with and without the
# real-robot effects, at N = 2, 4 and 8, plus two groups of the empty arenas it was trained on, so
# that what it learned there is kept. Everything else is any-n.yaml's: the same PPO, reward and
# network; the whole network starts from the shipped any-n weights.
# Validation while training: `--eval-scenario clutter-4` with its validation seed (never a test seed).
# The warehouse and stage2 are test-only worlds: never trained on.
name: any-n-worlds
description: "any-n fine-tuned on clutter-N and movers-N (N = 2, 4, 8), plain and -realistic, with empty-arena groups"
method: any-n
env:
  scenario: clutter-2
  num_envs: 6
  overrides:
    r_o_max: 0.0
    progress_goal: nearest_free
    # a collision stops only the robot that collided; the others go on (Long et al.'s episodes; a
    # training-only deviation, docs/fidelity.md). Run 1 with the paper's rule (the episode ends at
    # the first collision) did not learn in 104 iterations: docs/results/any-n-worlds/legs.md
    collision_ends: robot
  mix:
    - {scenario: clutter-4, num_envs: 4}
    - {scenario: clutter-8, num_envs: 2}
    - {scenario: movers-2, num_envs: 6}
    - {scenario: movers-4, num_envs: 4}
    - {scenario: movers-8, num_envs: 2}
    - {scenario: clutter-4-realistic, num_envs: 4}
    - {scenario: movers-4-realistic, num_envs: 4}
    - {scenario: scale-4, num_envs: 4}
    - {scenario: dense-4, num_envs: 4}
ppo:
  rollout_steps: 64
  lam: 0.95
  gamma: 0.98
  epochs: 4
  clip_eps: 0.2
  c1: 0.5
  c2: 0.01
  lr: 2.5e-4
  lr_schedule: linear
  lr_final: 2.5e-5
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
  total_steps: 3000000
  seed: 0
  device: cpu
  threads: 1
  checkpoint_every: 5
  init_from: mrtanav/pretrained/any-n-v1/policy.safetensors
