# scale-4: 4 robots at the paper's density: a square arena of inner side
# 3.7 m x sqrt(N / 2) = 5.233 m, random starts and goals with the clearances of `random`, T_max
# scaled with the side (120 s x sqrt(N / 2)), new goals every episode (E_g 1). docs/scale.md.
name: scale-4
description: "4 robots, 5.23 m square arena (paper density), random starts and goals, E_g 1"
n_robots: 4
geometry:
  arena: {xmin: -2.6163, xmax: 2.6163, ymin: -2.6163, ymax: 2.6163, wall_thickness: 0.15}
task: {T_max: 169.7}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.25, E_g: 1}
