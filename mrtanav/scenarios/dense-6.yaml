# dense-6: 6 robots in the paper's 3.7 m arena (crowded: coordination is the test), random starts and
# goals with the clearances of `random`, the paper's T_max 120 s, new goals every episode (E_g 1). docs/scale.md.
name: dense-6
description: "6 robots in the paper's 3.7 m arena, random starts and goals, E_g 1"
n_robots: 6
geometry:
  arena: {xmin: -1.85, xmax: 1.85, ymin: -1.85, ymax: 1.85, wall_thickness: 0.15}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.25, E_g: 1}
