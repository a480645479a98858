# Moving obstacles for 2 robots: the paper's arena with 2 non-reactive cylinders (r 0.12 m, as ROBOTIS
# stage 4's): one bounces off the walls at 0.15 m/s, one loops 4 waypoints at 0.2 m/s. They restart with
# every episode; starts keep clear of where they start. Random starts and goals.
name: movers-2
description: "2 robots, paper arena + 2 moving cylinders (bouncing 0.15 m/s, waypoint loop 0.2 m/s), random starts and goals"
n_robots: 2
geometry:
  arena: {xmin: -1.85, xmax: 1.85, ymin: -1.85, ymax: 1.85, wall_thickness: 0.15}
  movers:
    - {radius: 0.12, mode: bounce, position: [0.0, 0.0], velocity: [0.12, 0.09]}
    - {radius: 0.12, mode: waypoints, waypoints: [[0.8, 0.8], [-0.8, 0.8], [-0.8, -0.8], [0.8, -0.8]], speed: 0.2}
task: {T_max: 120.0}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.25, E_g: 1}
