# scale-8: 8 robots at the paper's density: a square arena of inner side
# 3.7 m x sqrt(N / 2) = 7.400 m, random starts and goals with the clearances of `random`, T_max
# scaled with the side (120 s x sqrt(N / 2)), new goals every episode (E_g 1). docs/scale.md.
name: scale-8
description: "8 robots, 7.40 m square arena (paper density), random starts and goals, E_g 1"
n_robots: 8
geometry:
  arena: {xmin: -3.7, xmax: 3.7, ymin: -3.7, ymax: 3.7, wall_thickness: 0.15}
task: {T_max: 240.0}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.25, E_g: 1}
