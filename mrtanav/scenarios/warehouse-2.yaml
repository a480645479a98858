# A warehouse for 2 robots: the paper's arena with 2 shelf rows (0.4 m x 2.0 m boxes) and aisles about 1 m
# wide between them and the walls, 0.85 m cross aisles at both ends: the narrow-passage case. Random starts
# and goals in the aisles.
name: warehouse-2
description: "2 robots, paper arena + 2 shelf rows, aisles about 1 m wide, random starts and goals"
n_robots: 2
geometry:
  arena: {xmin: -1.85, xmax: 1.85, ymin: -1.85, ymax: 1.85, wall_thickness: 0.15}
  boxes: [[-0.7, 0.0, 0.2, 1.0], [0.7, 0.0, 0.2, 1.0]]
task: {T_max: 150.0}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.3, E_g: 1}
