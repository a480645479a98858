# Moving obstacles for 4 robots: the scale-4 arena (5.23 m) with 4 non-reactive cylinders (r 0.12 m): two
# bounce off the walls (0.15 and 0.2 m/s), two loop waypoints (0.15 and 0.2 m/s). Random starts and goals.
name: movers-4
description: "4 robots, scale-4 arena + 4 moving cylinders (2 bouncing, 2 waypoint loops, 0.15-0.2 m/s), random starts and goals"
n_robots: 4
geometry:
  arena: {xmin: -2.6163, xmax: 2.6163, ymin: -2.6163, ymax: 2.6163, wall_thickness: 0.15}
  movers:
    - {radius: 0.12, mode: bounce, position: [0.0, 0.0], velocity: [0.12, 0.09]}
    - {radius: 0.12, mode: bounce, position: [1.2, -1.2], velocity: [-0.12, 0.16]}
    - {radius: 0.12, mode: waypoints, waypoints: [[1.3, 1.3], [-1.3, 1.3], [-1.3, -1.3], [1.3, -1.3]], speed: 0.2}
    - {radius: 0.12, mode: waypoints, waypoints: [[-1.8, 0.0], [0.0, 1.8], [1.8, 0.0], [0.0, -1.8]], speed: 0.15}
task: {T_max: 169.7}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.25, E_g: 1}
