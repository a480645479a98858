# A warehouse for 4 robots: the scale-4 arena (5.23 m) with 3 shelf rows (0.4 m x 3.0 m boxes), aisles
# 1.0 m wide between them and the walls, 1.1 m cross aisles at both ends. Random starts and goals.
name: warehouse-4
description: "4 robots, scale-4 arena + 3 shelf rows, aisles 1.0 m wide, random starts and goals"
n_robots: 4
geometry:
  arena: {xmin: -2.6163, xmax: 2.6163, ymin: -2.6163, ymax: 2.6163, wall_thickness: 0.15}
  boxes: [[-1.4, 0.0, 0.2, 1.5], [0.0, 0.0, 0.2, 1.5], [1.4, 0.0, 0.2, 1.5]]
task: {T_max: 210.0}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.3, E_g: 1}
