# A warehouse for 8 robots: the scale-8 arena (7.40 m) with 4 shelf rows (0.4 m x 5.0 m boxes), inner aisles
# 1.0 m wide (1.4 m by the walls), 1.2 m cross aisles at both ends. Random starts and goals.
name: warehouse-8
description: "8 robots, scale-8 arena + 4 shelf rows, inner aisles 1.0 m wide, random starts and goals"
n_robots: 8
geometry:
  arena: {xmin: -3.7, xmax: 3.7, ymin: -3.7, ymax: 3.7, wall_thickness: 0.15}
  boxes: [[-2.1, 0.0, 0.2, 2.5], [-0.7, 0.0, 0.2, 2.5], [0.7, 0.0, 0.2, 2.5], [2.1, 0.0, 0.2, 2.5]]
task: {T_max: 300.0}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.3, E_g: 1}
