# scale-128: 128 robots at the paper's density: a square arena of inner side
# 3.7 m x sqrt(N / 2) = 29.600 m, random starts and goals with the clearances of `random`, T_max
# scaled with the side (120 s x sqrt(N / 2)), new goals every episode (E_g 1). Issue 36's zero-shot
# row: no policy trains at this team size (docs/scale.md).
name: scale-128
description: "128 robots, 29.60 m square arena (paper density), random starts and goals, E_g 1"
n_robots: 128
geometry:
  arena: {xmin: -14.8000, xmax: 14.8000, ymin: -14.8000, ymax: 14.8000, wall_thickness: 0.15}
task: {T_max: 960.0}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.25, E_g: 1}
