# random-N: N robots and N goals at random free positions in the paper arena, starts redrawn every
# episode, goals on the E_g schedule. Use as `random-4` or override n_robots / obstacles_count.
name: random
description: "Random starts and goals in the paper arena (any N from 1 to 64)"
n_robots: 2
geometry:
  arena: {xmin: -1.85, xmax: 1.85, ymin: -1.85, ymax: 1.85, wall_thickness: 0.15}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.25, E_g: 50}
obstacles: {count: 0, radius_min: 0.1, radius_max: 0.2, clearance: 0.35}
