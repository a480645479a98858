name: fast
description: 'Tuned for a 2-core CPU: 32 envs x 2 robots, random training goals, 64-step
  rollouts, lr 5e-4 decaying, r_o <= 0'
method: mrta
env:
  scenario: paper-train
  overrides:
    r_o_max: 0.0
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
long_network:
  squash: false
  log_std_init: -0.5
run:
  total_steps: 3000000
  seed: 0
  device: cpu
  threads: null
  checkpoint_every: 10
  init_from: runs/mrta-1/stage1-it470.safetensors
  init_exclude: []
resolved_scenario:
  name: paper-train
  description: Paper arena and starts, 2 random goals biased toward walls and corners
    (training)
  n_robots: 2
  n_goals: null
  geometry:
    arena:
      xmin: -1.85
      xmax: 1.85
      ymin: -1.85
      ymax: 1.85
      wall_thickness: 0.15
    boxes: []
    circles: []
    movers: []
  robot:
    v_scale: 0.26
    w_scale: 1.8
    v_max: 0.26
    w_max: 1.82
    lin_acc_max: null
    ang_acc_max: null
    body_radius: 0.15
    substeps: 2
  lidar:
    beams: 360
    range_min: 0.12
    range_max: 3.5
    noise_std: 0.01
    offset: 0.064
    robot_scan_radius: 0.055
    robot_scan_offset: 0.049
    dropout: 0.0
  task:
    R: 0.2
    goal_radius: 0.2
    wall_factor: 1.1
    robot_factor: 2.0
    T_max: 120.0
    dt: 0.2
    K: 17
    collision_ends: episode
  reward:
    r_terminal: 15.0
    w_g: 200.0
    w_oth1: 3.5
    w_oth2: 3.409
    w_t: -5.0
    D: 3.5355
    r_d_clip: 10.0
    r_o_normalized: true
    d_oth_min: 0.01
    r_o_max: 0.0
    progress_goal: nearest
  observation:
    q: 5
    dist_norm: 3.5355
    heading_norm: 3.141592653589793
    lidar_norm: 3.5
  starts:
    mode: fixed
    poses:
    - - 1.529
      - 0.873
      - 3.139593
    - - -1.392
      - -0.736
      - 1.570796
    min_separation: 0.6
    wall_clearance: 0.35
    parked: 0
    parked_offset: 0.17
  goals:
    mode: random
    candidates: []
    combos: []
    positions: []
    E_g: 1
    min_separation: 0.5
    min_start_distance: 0.4
    wall_clearance: 0.27
    edge_bias: 0.5
  obstacles:
    count: 0
    radius_min: 0.1
    radius_max: 0.2
    clearance: 0.35
    boxes: 0
    box_half_min: 0.1
    box_half_max: 0.3
    separation: 0.0
    reachable: false
    max_tries: 50
  realism:
    latency_steps: 0
    pose_noise_std: 0.0
    yaw_noise_std: 0.0
