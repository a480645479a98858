# Moving obstacles for 8 robots: the scale-8 arena (7.40 m) with 8 non-reactive cylinders (r 0.12 m): four
# bounce off the walls, four loop waypoints, 0.15-0.2 m/s. Random starts and goals.
name: movers-8
description: "8 robots, scale-8 arena + 8 moving cylinders (4 bouncing, 4 waypoint loops, 0.15-0.2 m/s), random starts and goals"
n_robots: 8
geometry:
  arena: {xmin: -3.7, xmax: 3.7, ymin: -3.7, ymax: 3.7, wall_thickness: 0.15}
  movers:
    - {radius: 0.12, mode: bounce, position: [0.0, 0.0], velocity: [0.12, 0.09]}
    - {radius: 0.12, mode: bounce, position: [1.8, -1.8], velocity: [-0.12, 0.16]}
    - {radius: 0.12, mode: bounce, position: [-1.8, 1.8], velocity: [0.16, -0.12]}
    - {radius: 0.12, mode: bounce, position: [-2.5, -2.5], velocity: [0.1, 0.11]}
    - {radius: 0.12, mode: waypoints, waypoints: [[2.0, 2.0], [-2.0, 2.0], [-2.0, -2.0], [2.0, -2.0]], speed: 0.2}
    - {radius: 0.12, mode: waypoints, waypoints: [[-2.8, 0.0], [0.0, 2.8], [2.8, 0.0], [0.0, -2.8]], speed: 0.15}
    - {radius: 0.12, mode: waypoints, waypoints: [[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]], speed: 0.15}
    - {radius: 0.12, mode: waypoints, waypoints: [[3.0, -3.0], [3.0, 3.0], [-3.0, 3.0], [-3.0, -3.0]], speed: 0.2}
task: {T_max: 240.0}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.25, E_g: 1}
