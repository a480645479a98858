# The paper arena and fixed starts, with N goals drawn anywhere in the free arena (not from the
# authors' tables): a wider training distribution, and a robustness test beyond the 43 pairs.
name: paper-random-goals
description: "Paper arena and starts, 2 goals at random free positions (new goals every episode)"
n_robots: 2
geometry:
  arena: {xmin: -1.85, xmax: 1.85, ymin: -1.85, ymax: 1.85, wall_thickness: 0.15}
starts:
  mode: fixed
  poses: [[1.529, 0.873, 3.139593], [-1.392, -0.736, 1.570796]]
goals: {mode: random, min_separation: 0.5, min_start_distance: 0.4, wall_clearance: 0.28, E_g: 1}
