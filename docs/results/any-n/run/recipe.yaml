recipe: distil-any-n-v6
description: 'distil-any-n-v5 with an endgame curriculum: DAgger and PPO on dense-8
  begun with 5 robots parked (leg 21)'
seed: 0
changes: {}
eval:
  every: 20
  scenario: dense-8
  sim_hours: 0.1
  num_envs: 16
stages:
- name: dagger-scale-4
  folder: 1-dagger-scale-4
  steps: 131072
  init: none
  config:
    name: distil-any-n-v6/dagger-scale-4
    description: Fast any-N network, N = 2..8 together (paper arena, scale-N, dense-N),
      k = 4 goals / 3 robots
    method: fast-any-n
    env:
      scenario: scale-4
      overrides:
        r_o_max: 0.0
        progress_goal: nearest_free
      num_envs: 64
      compile: false
      assignment: index
      navigation_reward:
        r_arrival: 15.0
        w_g: 2.5
        r_collision: -15.0
        w_w: -0.1
        w_threshold: 0.7
      mix: []
    ppo:
      rollout_steps: 32
      gamma: 0.98
      lam: 0.95
      epochs: 2
      clip_eps: 0.2
      c1: 0.5
      c2: 0.01
      lr: 0.001
      lr_schedule: linear
      lr_final: 0.0001
      adam_eps: 1.0e-05
      minibatch_size: 4096
      microbatch_size: 4096
      max_grad_norm: 0.5
      reward_scale: 0.1
      bootstrap_truncated: true
      shield: false
      shield_penalty: 0.0
      shield_imitation: 0.0
      value_norm: true
      value_norm_decay: 0.9
      ref_kl: 0.0
      ref_kl_final: 0.0
    network:
      laser_width: 128
    long_network:
      squash: false
      log_std_init: -0.5
    set_network:
      laser_width: 128
      width: 64
    fast_network:
      sectors: 36
      frames: 2
      laser_width: 64
      width: 64
      hidden: 128
      k_goals: 8
      k_robots: 7
      goal_rank: free_first
      assign: sinkhorn
      assign_attend: 3.0
      assign_tau: 0.001
      assign_view: all
    run:
      total_steps: 131072
      seed: 0
      device: cpu
      threads: 1
      checkpoint_every: 5
      init_from: null
      init_exclude: []
      init_only: []
    resolved_scenario:
      name: scale-4
      description: 4 robots, 5.23 m square arena (paper density), random starts and
        goals, E_g 1
      n_robots: 4
      n_goals: null
      geometry:
        arena:
          xmin: -2.6163
          xmax: 2.6163
          ymin: -2.6163
          ymax: 2.6163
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
        T_max: 169.7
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
        progress_goal: nearest_free
      observation:
        q: 5
        dist_norm: 3.5355
        heading_norm: 3.141592653589793
        lidar_norm: 3.5
      starts:
        mode: random
        poses: []
        min_separation: 0.45
        wall_clearance: 0.3
        parked: 0
        parked_offset: 0.17
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.25
        edge_bias: 0.0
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
    resolved_mix: null
- name: dagger-scale-8
  folder: 2-dagger-scale-8
  steps: 393216
  init: previous
  config:
    name: distil-any-n-v6/dagger-scale-8
    description: Fast any-N network, N = 2..8 together (paper arena, scale-N, dense-N),
      k = 4 goals / 3 robots
    method: fast-any-n
    env:
      scenario: scale-8
      overrides:
        r_o_max: 0.0
        progress_goal: nearest_free
      num_envs: 64
      compile: false
      assignment: index
      navigation_reward:
        r_arrival: 15.0
        w_g: 2.5
        r_collision: -15.0
        w_w: -0.1
        w_threshold: 0.7
      mix: []
    ppo:
      rollout_steps: 32
      gamma: 0.98
      lam: 0.95
      epochs: 2
      clip_eps: 0.2
      c1: 0.5
      c2: 0.01
      lr: 0.001
      lr_schedule: linear
      lr_final: 0.0001
      adam_eps: 1.0e-05
      minibatch_size: 4096
      microbatch_size: 4096
      max_grad_norm: 0.5
      reward_scale: 0.1
      bootstrap_truncated: true
      shield: false
      shield_penalty: 0.0
      shield_imitation: 0.0
      value_norm: true
      value_norm_decay: 0.9
      ref_kl: 0.0
      ref_kl_final: 0.0
    network:
      laser_width: 128
    long_network:
      squash: false
      log_std_init: -0.5
    set_network:
      laser_width: 128
      width: 64
    fast_network:
      sectors: 36
      frames: 2
      laser_width: 64
      width: 64
      hidden: 128
      k_goals: 8
      k_robots: 7
      goal_rank: free_first
      assign: sinkhorn
      assign_attend: 3.0
      assign_tau: 0.001
      assign_view: all
    run:
      total_steps: 393216
      seed: 0
      device: cpu
      threads: 1
      checkpoint_every: 5
      init_from: null
      init_exclude: []
      init_only: []
    resolved_scenario:
      name: scale-8
      description: 8 robots, 7.40 m square arena (paper density), random starts and
        goals, E_g 1
      n_robots: 8
      n_goals: null
      geometry:
        arena:
          xmin: -3.7
          xmax: 3.7
          ymin: -3.7
          ymax: 3.7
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
        T_max: 240.0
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
        progress_goal: nearest_free
      observation:
        q: 5
        dist_norm: 3.5355
        heading_norm: 3.141592653589793
        lidar_norm: 3.5
      starts:
        mode: random
        poses: []
        min_separation: 0.45
        wall_clearance: 0.3
        parked: 0
        parked_offset: 0.17
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.25
        edge_bias: 0.0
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
    resolved_mix: null
- name: dagger-dense-8
  folder: 3-dagger-dense-8
  steps: 393216
  init: previous
  config:
    name: distil-any-n-v6/dagger-dense-8
    description: Fast any-N network, N = 2..8 together (paper arena, scale-N, dense-N),
      k = 4 goals / 3 robots
    method: fast-any-n
    env:
      scenario: dense-8
      overrides:
        r_o_max: 0.0
        progress_goal: nearest_free
      num_envs: 64
      compile: false
      assignment: index
      navigation_reward:
        r_arrival: 15.0
        w_g: 2.5
        r_collision: -15.0
        w_w: -0.1
        w_threshold: 0.7
      mix: []
    ppo:
      rollout_steps: 32
      gamma: 0.98
      lam: 0.95
      epochs: 2
      clip_eps: 0.2
      c1: 0.5
      c2: 0.01
      lr: 0.001
      lr_schedule: linear
      lr_final: 0.0001
      adam_eps: 1.0e-05
      minibatch_size: 4096
      microbatch_size: 4096
      max_grad_norm: 0.5
      reward_scale: 0.1
      bootstrap_truncated: true
      shield: false
      shield_penalty: 0.0
      shield_imitation: 0.0
      value_norm: true
      value_norm_decay: 0.9
      ref_kl: 0.0
      ref_kl_final: 0.0
    network:
      laser_width: 128
    long_network:
      squash: false
      log_std_init: -0.5
    set_network:
      laser_width: 128
      width: 64
    fast_network:
      sectors: 36
      frames: 2
      laser_width: 64
      width: 64
      hidden: 128
      k_goals: 8
      k_robots: 7
      goal_rank: free_first
      assign: sinkhorn
      assign_attend: 3.0
      assign_tau: 0.001
      assign_view: all
    run:
      total_steps: 393216
      seed: 0
      device: cpu
      threads: 1
      checkpoint_every: 5
      init_from: null
      init_exclude: []
      init_only: []
    resolved_scenario:
      name: dense-8
      description: 8 robots in the paper's 3.7 m arena, random starts and goals, E_g
        1
      n_robots: 8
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
        progress_goal: nearest_free
      observation:
        q: 5
        dist_norm: 3.5355
        heading_norm: 3.141592653589793
        lidar_norm: 3.5
      starts:
        mode: random
        poses: []
        min_separation: 0.45
        wall_clearance: 0.3
        parked: 0
        parked_offset: 0.17
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.25
        edge_bias: 0.0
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
    resolved_mix: null
- name: dagger-endgame-8
  folder: 4-dagger-endgame-8
  steps: 327680
  init: previous
  config:
    name: distil-any-n-v6/dagger-endgame-8
    description: Fast any-N network, N = 2..8 together (paper arena, scale-N, dense-N),
      k = 4 goals / 3 robots
    method: fast-any-n
    env:
      scenario: dense-8
      overrides:
        r_o_max: 0.0
        progress_goal: nearest_free
        starts_parked: 5
      num_envs: 64
      compile: false
      assignment: index
      navigation_reward:
        r_arrival: 15.0
        w_g: 2.5
        r_collision: -15.0
        w_w: -0.1
        w_threshold: 0.7
      mix: []
    ppo:
      rollout_steps: 32
      gamma: 0.98
      lam: 0.95
      epochs: 2
      clip_eps: 0.2
      c1: 0.5
      c2: 0.01
      lr: 0.001
      lr_schedule: linear
      lr_final: 0.0001
      adam_eps: 1.0e-05
      minibatch_size: 4096
      microbatch_size: 4096
      max_grad_norm: 0.5
      reward_scale: 0.1
      bootstrap_truncated: true
      shield: false
      shield_penalty: 0.0
      shield_imitation: 0.0
      value_norm: true
      value_norm_decay: 0.9
      ref_kl: 0.0
      ref_kl_final: 0.0
    network:
      laser_width: 128
    long_network:
      squash: false
      log_std_init: -0.5
    set_network:
      laser_width: 128
      width: 64
    fast_network:
      sectors: 36
      frames: 2
      laser_width: 64
      width: 64
      hidden: 128
      k_goals: 8
      k_robots: 7
      goal_rank: free_first
      assign: sinkhorn
      assign_attend: 3.0
      assign_tau: 0.001
      assign_view: all
    run:
      total_steps: 327680
      seed: 0
      device: cpu
      threads: 1
      checkpoint_every: 5
      init_from: null
      init_exclude: []
      init_only: []
    resolved_scenario:
      name: dense-8
      description: 8 robots in the paper's 3.7 m arena, random starts and goals, E_g
        1
      n_robots: 8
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
        progress_goal: nearest_free
      observation:
        q: 5
        dist_norm: 3.5355
        heading_norm: 3.141592653589793
        lidar_norm: 3.5
      starts:
        mode: random
        poses: []
        min_separation: 0.45
        wall_clearance: 0.3
        parked: 5
        parked_offset: 0.17
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.25
        edge_bias: 0.0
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
    resolved_mix: null
- name: dagger-scale-16
  folder: 5-dagger-scale-16
  steps: 524288
  init: previous
  config:
    name: distil-any-n-v6/dagger-scale-16
    description: Fast any-N network, N = 2..8 together (paper arena, scale-N, dense-N),
      k = 4 goals / 3 robots
    method: fast-any-n
    env:
      scenario: scale-16
      overrides:
        r_o_max: 0.0
        progress_goal: nearest_free
      num_envs: 32
      compile: false
      assignment: index
      navigation_reward:
        r_arrival: 15.0
        w_g: 2.5
        r_collision: -15.0
        w_w: -0.1
        w_threshold: 0.7
      mix: []
    ppo:
      rollout_steps: 32
      gamma: 0.98
      lam: 0.95
      epochs: 2
      clip_eps: 0.2
      c1: 0.5
      c2: 0.01
      lr: 0.001
      lr_schedule: linear
      lr_final: 0.0001
      adam_eps: 1.0e-05
      minibatch_size: 4096
      microbatch_size: 4096
      max_grad_norm: 0.5
      reward_scale: 0.1
      bootstrap_truncated: true
      shield: false
      shield_penalty: 0.0
      shield_imitation: 0.0
      value_norm: true
      value_norm_decay: 0.9
      ref_kl: 0.0
      ref_kl_final: 0.0
    network:
      laser_width: 128
    long_network:
      squash: false
      log_std_init: -0.5
    set_network:
      laser_width: 128
      width: 64
    fast_network:
      sectors: 36
      frames: 2
      laser_width: 64
      width: 64
      hidden: 128
      k_goals: 8
      k_robots: 7
      goal_rank: free_first
      assign: sinkhorn
      assign_attend: 3.0
      assign_tau: 0.001
      assign_view: all
    run:
      total_steps: 524288
      seed: 0
      device: cpu
      threads: 1
      checkpoint_every: 5
      init_from: null
      init_exclude: []
      init_only: []
    resolved_scenario:
      name: scale-16
      description: 16 robots, 10.47 m square arena (paper density), random starts
        and goals, E_g 1
      n_robots: 16
      n_goals: null
      geometry:
        arena:
          xmin: -5.2326
          xmax: 5.2326
          ymin: -5.2326
          ymax: 5.2326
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
        T_max: 339.4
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
        progress_goal: nearest_free
      observation:
        q: 5
        dist_norm: 3.5355
        heading_norm: 3.141592653589793
        lidar_norm: 3.5
      starts:
        mode: random
        poses: []
        min_separation: 0.45
        wall_clearance: 0.3
        parked: 0
        parked_offset: 0.17
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.25
        edge_bias: 0.0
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
    resolved_mix: null
- name: ppo-mix
  folder: 6-ppo-mix
  steps: 2000000
  init: previous
  config:
    name: distil-any-n-v6/ppo-mix
    description: Fast any-N network, N = 2..8 together (paper arena, scale-N, dense-N),
      k = 4 goals / 3 robots
    method: fast-any-n
    env:
      scenario: dense-8
      overrides:
        r_o_max: 0.0
        progress_goal: nearest_free
      num_envs: 16
      compile: false
      assignment: index
      navigation_reward:
        r_arrival: 15.0
        w_g: 2.5
        r_collision: -15.0
        w_w: -0.1
        w_threshold: 0.7
      mix:
      - scenario: scale-16
        overrides: {}
        num_envs: 16
      - scenario: scale-8
        overrides: {}
        num_envs: 16
      - scenario: dense-8
        overrides:
          starts_parked: 5
        num_envs: 8
    ppo:
      rollout_steps: 32
      gamma: 0.98
      lam: 0.95
      epochs: 2
      clip_eps: 0.2
      c1: 0.5
      c2: 0.01
      lr: 0.0003
      lr_schedule: linear
      lr_final: 3.0e-05
      adam_eps: 1.0e-05
      minibatch_size: 4096
      microbatch_size: 4096
      max_grad_norm: 0.5
      reward_scale: 0.1
      bootstrap_truncated: true
      shield: true
      shield_penalty: 0.5
      shield_imitation: 0.0
      value_norm: true
      value_norm_decay: 0.9
      ref_kl: 0.3
      ref_kl_final: 0.0
    network:
      laser_width: 128
    long_network:
      squash: false
      log_std_init: -0.5
    set_network:
      laser_width: 128
      width: 64
    fast_network:
      sectors: 36
      frames: 2
      laser_width: 64
      width: 64
      hidden: 128
      k_goals: 8
      k_robots: 7
      goal_rank: free_first
      assign: sinkhorn
      assign_attend: 3.0
      assign_tau: 0.001
      assign_view: all
    run:
      total_steps: 2000000
      seed: 0
      device: cpu
      threads: 1
      checkpoint_every: 5
      init_from: null
      init_exclude: []
      init_only: []
    resolved_scenario:
      name: dense-8
      description: 8 robots in the paper's 3.7 m arena, random starts and goals, E_g
        1
      n_robots: 8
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
        progress_goal: nearest_free
      observation:
        q: 5
        dist_norm: 3.5355
        heading_norm: 3.141592653589793
        lidar_norm: 3.5
      starts:
        mode: random
        poses: []
        min_separation: 0.45
        wall_clearance: 0.3
        parked: 0
        parked_offset: 0.17
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.25
        edge_bias: 0.0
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
    resolved_mix:
    - name: scale-16
      description: 16 robots, 10.47 m square arena (paper density), random starts
        and goals, E_g 1
      n_robots: 16
      n_goals: null
      geometry:
        arena:
          xmin: -5.2326
          xmax: 5.2326
          ymin: -5.2326
          ymax: 5.2326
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
        T_max: 339.4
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
        progress_goal: nearest_free
      observation:
        q: 5
        dist_norm: 3.5355
        heading_norm: 3.141592653589793
        lidar_norm: 3.5
      starts:
        mode: random
        poses: []
        min_separation: 0.45
        wall_clearance: 0.3
        parked: 0
        parked_offset: 0.17
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.25
        edge_bias: 0.0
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
    - name: scale-8
      description: 8 robots, 7.40 m square arena (paper density), random starts and
        goals, E_g 1
      n_robots: 8
      n_goals: null
      geometry:
        arena:
          xmin: -3.7
          xmax: 3.7
          ymin: -3.7
          ymax: 3.7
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
        T_max: 240.0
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
        progress_goal: nearest_free
      observation:
        q: 5
        dist_norm: 3.5355
        heading_norm: 3.141592653589793
        lidar_norm: 3.5
      starts:
        mode: random
        poses: []
        min_separation: 0.45
        wall_clearance: 0.3
        parked: 0
        parked_offset: 0.17
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.25
        edge_bias: 0.0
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
    - name: dense-8
      description: 8 robots in the paper's 3.7 m arena, random starts and goals, E_g
        1
      n_robots: 8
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
        progress_goal: nearest_free
      observation:
        q: 5
        dist_norm: 3.5355
        heading_norm: 3.141592653589793
        lidar_norm: 3.5
      starts:
        mode: random
        poses: []
        min_separation: 0.45
        wall_clearance: 0.3
        parked: 5
        parked_offset: 0.17
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.25
        edge_bias: 0.0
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
