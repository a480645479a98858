recipe: any-n-worlds
description: 'any-n fine-tuned for the worlds in three stages: clutter-2, then N <=
  4 with movers, then the whole any-n-worlds mix'
seed: 0
changes: {}
eval:
  every: 20
  scenario: clutter-4
  sim_hours: 0.1
  num_envs: 32
stages:
- name: clutter-2
  folder: 1-clutter-2
  steps: 1228800
  init: previous
  config:
    name: any-n-worlds/clutter-2
    description: any-n fine-tuned on clutter-N and movers-N (N = 2, 4, 8), plain and
      -realistic, with empty-arena groups
    method: any-n
    env:
      scenario: clutter-2
      overrides:
        r_o_max: 0.0
        progress_goal: nearest_free
        collision_ends: robot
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
      rollout_steps: 64
      gamma: 0.98
      lam: 0.95
      epochs: 4
      clip_eps: 0.2
      c1: 0.5
      c2: 0.01
      lr: 0.00025
      lr_schedule: linear
      lr_final: 2.5e-05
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
    set_network:
      laser_width: 128
      width: 64
    run:
      total_steps: 1228800
      seed: 0
      device: cpu
      threads: 1
      checkpoint_every: 5
      init_from: mrtanav/pretrained/any-n-v1/policy.safetensors
      init_exclude: []
      init_only: []
    resolved_scenario:
      name: clutter-2
      description: 2 robots, paper arena + 4 random cylinders and 3 random boxes (about
        5.5% of the floor), reachable layouts, random starts and goals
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
        collision_ends: robot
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
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.3
        edge_bias: 0.0
      obstacles:
        count: 4
        radius_min: 0.1
        radius_max: 0.2
        clearance: 0.35
        boxes: 3
        box_half_min: 0.1
        box_half_max: 0.3
        separation: 0.3
        reachable: true
        max_tries: 50
      realism:
        latency_steps: 0
        pose_noise_std: 0.0
        yaw_noise_std: 0.0
    resolved_mix: null
- name: small-teams
  folder: 2-small-teams
  steps: 1228800
  init: previous
  config:
    name: any-n-worlds/small-teams
    description: any-n fine-tuned on clutter-N and movers-N (N = 2, 4, 8), plain and
      -realistic, with empty-arena groups
    method: any-n
    env:
      scenario: clutter-2
      overrides:
        r_o_max: 0.0
        progress_goal: nearest_free
        collision_ends: robot
      num_envs: 8
      compile: false
      assignment: index
      navigation_reward:
        r_arrival: 15.0
        w_g: 2.5
        r_collision: -15.0
        w_w: -0.1
        w_threshold: 0.7
      mix:
      - scenario: clutter-4
        overrides: {}
        num_envs: 6
      - scenario: movers-2
        overrides: {}
        num_envs: 8
      - scenario: movers-4
        overrides: {}
        num_envs: 6
      - scenario: scale-4
        overrides: {}
        num_envs: 4
    ppo:
      rollout_steps: 64
      gamma: 0.98
      lam: 0.95
      epochs: 4
      clip_eps: 0.2
      c1: 0.5
      c2: 0.01
      lr: 0.00015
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
    set_network:
      laser_width: 128
      width: 64
    run:
      total_steps: 1228800
      seed: 0
      device: cpu
      threads: 1
      checkpoint_every: 5
      init_from: mrtanav/pretrained/any-n-v1/policy.safetensors
      init_exclude: []
      init_only: []
    resolved_scenario:
      name: clutter-2
      description: 2 robots, paper arena + 4 random cylinders and 3 random boxes (about
        5.5% of the floor), reachable layouts, random starts and goals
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
        collision_ends: robot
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
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.3
        edge_bias: 0.0
      obstacles:
        count: 4
        radius_min: 0.1
        radius_max: 0.2
        clearance: 0.35
        boxes: 3
        box_half_min: 0.1
        box_half_max: 0.3
        separation: 0.3
        reachable: true
        max_tries: 50
      realism:
        latency_steps: 0
        pose_noise_std: 0.0
        yaw_noise_std: 0.0
    resolved_mix:
    - name: clutter-4
      description: 4 robots, scale-4 arena (5.23 m) + 8 random cylinders and 6 random
        boxes (about 5.5% of the floor), reachable layouts, random starts and goals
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
        collision_ends: robot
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
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.3
        edge_bias: 0.0
      obstacles:
        count: 8
        radius_min: 0.1
        radius_max: 0.2
        clearance: 0.35
        boxes: 6
        box_half_min: 0.1
        box_half_max: 0.3
        separation: 0.3
        reachable: true
        max_tries: 50
      realism:
        latency_steps: 0
        pose_noise_std: 0.0
        yaw_noise_std: 0.0
    - name: movers-2
      description: 2 robots, paper arena + 2 moving cylinders (bouncing 0.15 m/s,
        waypoint loop 0.2 m/s), random starts and goals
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
        movers:
        - radius: 0.12
          mode: bounce
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.12
          - 0.09
          waypoints: []
          speed: 0.1
        - radius: 0.12
          mode: waypoints
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.0
          - 0.0
          waypoints:
          - - 0.8
            - 0.8
          - - -0.8
            - 0.8
          - - -0.8
            - -0.8
          - - 0.8
            - -0.8
          speed: 0.2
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
        collision_ends: robot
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
    - name: movers-4
      description: 4 robots, scale-4 arena + 4 moving cylinders (2 bouncing, 2 waypoint
        loops, 0.15-0.2 m/s), random starts and goals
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
        movers:
        - radius: 0.12
          mode: bounce
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.12
          - 0.09
          waypoints: []
          speed: 0.1
        - radius: 0.12
          mode: bounce
          position:
          - 1.2
          - -1.2
          velocity:
          - -0.12
          - 0.16
          waypoints: []
          speed: 0.1
        - radius: 0.12
          mode: waypoints
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.0
          - 0.0
          waypoints:
          - - 1.3
            - 1.3
          - - -1.3
            - 1.3
          - - -1.3
            - -1.3
          - - 1.3
            - -1.3
          speed: 0.2
        - radius: 0.12
          mode: waypoints
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.0
          - 0.0
          waypoints:
          - - -1.8
            - 0.0
          - - 0.0
            - 1.8
          - - 1.8
            - 0.0
          - - 0.0
            - -1.8
          speed: 0.15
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
        collision_ends: robot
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
    - name: scale-4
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
        collision_ends: robot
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
- name: whole-mix
  folder: 3-whole-mix
  steps: 1945600
  init: previous
  config:
    name: any-n-worlds/whole-mix
    description: any-n fine-tuned on clutter-N and movers-N (N = 2, 4, 8), plain and
      -realistic, with empty-arena groups
    method: any-n
    env:
      scenario: clutter-2
      overrides:
        r_o_max: 0.0
        progress_goal: nearest_free
        collision_ends: robot
      num_envs: 6
      compile: false
      assignment: index
      navigation_reward:
        r_arrival: 15.0
        w_g: 2.5
        r_collision: -15.0
        w_w: -0.1
        w_threshold: 0.7
      mix:
      - scenario: clutter-4
        overrides: {}
        num_envs: 4
      - scenario: clutter-8
        overrides: {}
        num_envs: 2
      - scenario: movers-2
        overrides: {}
        num_envs: 6
      - scenario: movers-4
        overrides: {}
        num_envs: 4
      - scenario: movers-8
        overrides: {}
        num_envs: 2
      - scenario: clutter-4-realistic
        overrides: {}
        num_envs: 4
      - scenario: movers-4-realistic
        overrides: {}
        num_envs: 4
      - scenario: scale-4
        overrides: {}
        num_envs: 4
      - scenario: dense-4
        overrides: {}
        num_envs: 4
    ppo:
      rollout_steps: 64
      gamma: 0.98
      lam: 0.95
      epochs: 4
      clip_eps: 0.2
      c1: 0.5
      c2: 0.01
      lr: 0.0001
      lr_schedule: linear
      lr_final: 1.0e-05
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
    set_network:
      laser_width: 128
      width: 64
    run:
      total_steps: 1945600
      seed: 0
      device: cpu
      threads: 1
      checkpoint_every: 5
      init_from: mrtanav/pretrained/any-n-v1/policy.safetensors
      init_exclude: []
      init_only: []
    resolved_scenario:
      name: clutter-2
      description: 2 robots, paper arena + 4 random cylinders and 3 random boxes (about
        5.5% of the floor), reachable layouts, random starts and goals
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
        collision_ends: robot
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
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.3
        edge_bias: 0.0
      obstacles:
        count: 4
        radius_min: 0.1
        radius_max: 0.2
        clearance: 0.35
        boxes: 3
        box_half_min: 0.1
        box_half_max: 0.3
        separation: 0.3
        reachable: true
        max_tries: 50
      realism:
        latency_steps: 0
        pose_noise_std: 0.0
        yaw_noise_std: 0.0
    resolved_mix:
    - name: clutter-4
      description: 4 robots, scale-4 arena (5.23 m) + 8 random cylinders and 6 random
        boxes (about 5.5% of the floor), reachable layouts, random starts and goals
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
        collision_ends: robot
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
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.3
        edge_bias: 0.0
      obstacles:
        count: 8
        radius_min: 0.1
        radius_max: 0.2
        clearance: 0.35
        boxes: 6
        box_half_min: 0.1
        box_half_max: 0.3
        separation: 0.3
        reachable: true
        max_tries: 50
      realism:
        latency_steps: 0
        pose_noise_std: 0.0
        yaw_noise_std: 0.0
    - name: clutter-8
      description: 8 robots, scale-8 arena (7.40 m) + 16 random cylinders and 12 random
        boxes (about 5.5% of the floor), reachable layouts, random starts and goals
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
        collision_ends: robot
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
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.3
        edge_bias: 0.0
      obstacles:
        count: 16
        radius_min: 0.1
        radius_max: 0.2
        clearance: 0.35
        boxes: 12
        box_half_min: 0.1
        box_half_max: 0.3
        separation: 0.3
        reachable: true
        max_tries: 50
      realism:
        latency_steps: 0
        pose_noise_std: 0.0
        yaw_noise_std: 0.0
    - name: movers-2
      description: 2 robots, paper arena + 2 moving cylinders (bouncing 0.15 m/s,
        waypoint loop 0.2 m/s), random starts and goals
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
        movers:
        - radius: 0.12
          mode: bounce
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.12
          - 0.09
          waypoints: []
          speed: 0.1
        - radius: 0.12
          mode: waypoints
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.0
          - 0.0
          waypoints:
          - - 0.8
            - 0.8
          - - -0.8
            - 0.8
          - - -0.8
            - -0.8
          - - 0.8
            - -0.8
          speed: 0.2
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
        collision_ends: robot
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
    - name: movers-4
      description: 4 robots, scale-4 arena + 4 moving cylinders (2 bouncing, 2 waypoint
        loops, 0.15-0.2 m/s), random starts and goals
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
        movers:
        - radius: 0.12
          mode: bounce
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.12
          - 0.09
          waypoints: []
          speed: 0.1
        - radius: 0.12
          mode: bounce
          position:
          - 1.2
          - -1.2
          velocity:
          - -0.12
          - 0.16
          waypoints: []
          speed: 0.1
        - radius: 0.12
          mode: waypoints
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.0
          - 0.0
          waypoints:
          - - 1.3
            - 1.3
          - - -1.3
            - 1.3
          - - -1.3
            - -1.3
          - - 1.3
            - -1.3
          speed: 0.2
        - radius: 0.12
          mode: waypoints
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.0
          - 0.0
          waypoints:
          - - -1.8
            - 0.0
          - - 0.0
            - 1.8
          - - 1.8
            - 0.0
          - - 0.0
            - -1.8
          speed: 0.15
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
        collision_ends: robot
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
    - name: movers-8
      description: 8 robots, scale-8 arena + 8 moving cylinders (4 bouncing, 4 waypoint
        loops, 0.15-0.2 m/s), random starts and goals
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
        movers:
        - radius: 0.12
          mode: bounce
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.12
          - 0.09
          waypoints: []
          speed: 0.1
        - radius: 0.12
          mode: bounce
          position:
          - 1.8
          - -1.8
          velocity:
          - -0.12
          - 0.16
          waypoints: []
          speed: 0.1
        - radius: 0.12
          mode: bounce
          position:
          - -1.8
          - 1.8
          velocity:
          - 0.16
          - -0.12
          waypoints: []
          speed: 0.1
        - radius: 0.12
          mode: bounce
          position:
          - -2.5
          - -2.5
          velocity:
          - 0.1
          - 0.11
          waypoints: []
          speed: 0.1
        - radius: 0.12
          mode: waypoints
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.0
          - 0.0
          waypoints:
          - - 2.0
            - 2.0
          - - -2.0
            - 2.0
          - - -2.0
            - -2.0
          - - 2.0
            - -2.0
          speed: 0.2
        - radius: 0.12
          mode: waypoints
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.0
          - 0.0
          waypoints:
          - - -2.8
            - 0.0
          - - 0.0
            - 2.8
          - - 2.8
            - 0.0
          - - 0.0
            - -2.8
          speed: 0.15
        - radius: 0.12
          mode: waypoints
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.0
          - 0.0
          waypoints:
          - - 1.0
            - 1.0
          - - -1.0
            - 1.0
          - - -1.0
            - -1.0
          - - 1.0
            - -1.0
          speed: 0.15
        - radius: 0.12
          mode: waypoints
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.0
          - 0.0
          waypoints:
          - - 3.0
            - -3.0
          - - 3.0
            - 3.0
          - - -3.0
            - 3.0
          - - -3.0
            - -3.0
          speed: 0.2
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
        collision_ends: robot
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
    - name: clutter-4-realistic
      description: 4 robots, scale-4 arena (5.23 m) + 8 random cylinders and 6 random
        boxes (about 5.5% of the floor), reachable layouts, random starts and goals
        + real-robot effects (latency, acceleration limits, pose noise, lidar dropouts)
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
        lin_acc_max: 2.5
        ang_acc_max: 3.2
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
        dropout: 0.02
      task:
        R: 0.2
        goal_radius: 0.2
        wall_factor: 1.1
        robot_factor: 2.0
        T_max: 169.7
        dt: 0.2
        K: 17
        collision_ends: robot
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
      goals:
        mode: random
        candidates: []
        combos: []
        positions: []
        E_g: 1
        min_separation: 0.4
        min_start_distance: 0.4
        wall_clearance: 0.3
        edge_bias: 0.0
      obstacles:
        count: 8
        radius_min: 0.1
        radius_max: 0.2
        clearance: 0.35
        boxes: 6
        box_half_min: 0.1
        box_half_max: 0.3
        separation: 0.3
        reachable: true
        max_tries: 50
      realism:
        latency_steps: 1
        pose_noise_std: 0.02
        yaw_noise_std: 0.02
    - name: movers-4-realistic
      description: 4 robots, scale-4 arena + 4 moving cylinders (2 bouncing, 2 waypoint
        loops, 0.15-0.2 m/s), random starts and goals + real-robot effects (latency,
        acceleration limits, pose noise, lidar dropouts)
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
        movers:
        - radius: 0.12
          mode: bounce
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.12
          - 0.09
          waypoints: []
          speed: 0.1
        - radius: 0.12
          mode: bounce
          position:
          - 1.2
          - -1.2
          velocity:
          - -0.12
          - 0.16
          waypoints: []
          speed: 0.1
        - radius: 0.12
          mode: waypoints
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.0
          - 0.0
          waypoints:
          - - 1.3
            - 1.3
          - - -1.3
            - 1.3
          - - -1.3
            - -1.3
          - - 1.3
            - -1.3
          speed: 0.2
        - radius: 0.12
          mode: waypoints
          position:
          - 0.0
          - 0.0
          velocity:
          - 0.0
          - 0.0
          waypoints:
          - - -1.8
            - 0.0
          - - 0.0
            - 1.8
          - - 1.8
            - 0.0
          - - 0.0
            - -1.8
          speed: 0.15
      robot:
        v_scale: 0.26
        w_scale: 1.8
        v_max: 0.26
        w_max: 1.82
        lin_acc_max: 2.5
        ang_acc_max: 3.2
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
        dropout: 0.02
      task:
        R: 0.2
        goal_radius: 0.2
        wall_factor: 1.1
        robot_factor: 2.0
        T_max: 169.7
        dt: 0.2
        K: 17
        collision_ends: robot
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
        latency_steps: 1
        pose_noise_std: 0.02
        yaw_noise_std: 0.02
    - name: scale-4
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
        collision_ends: robot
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
    - name: dense-4
      description: 4 robots in the paper's 3.7 m arena, random starts and goals, E_g
        1
      n_robots: 4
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
        collision_ends: robot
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
