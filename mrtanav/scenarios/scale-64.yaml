# scale-64: 64 robots at the paper's density: a square arena of inner side
# 3.7 m x sqrt(N / 2) = 20.930 m, random starts and goals with the clearances of `random`, T_max
# scaled with the side (120 s x sqrt(N / 2)), new goals every episode (E_g 1). Issue 36's zero-shot
# row: no policy trains at this team size (docs/scale.md).
name: scale-64
description: "64 robots, 20.93 m square arena (paper density), random starts and goals, E_g 1"
n_robots: 64
geometry:
  arena: {xmin: -10.4652, xmax: 10.4652, ymin: -10.4652, ymax: 10.4652, wall_thickness: 0.15}
task: {T_max: 678.8}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.25, E_g: 1}
