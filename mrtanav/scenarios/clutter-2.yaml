# Clutter for 2 robots: the paper's arena with 4 random cylinders (r 0.1-0.2 m) and 3 random boxes (half
# sides 0.1-0.3 m), about 5.5% of the floor on average, redrawn with the goals. A layout is kept only if
# every start and goal lies in one free region (obstacles.reachable, mrtanav.env.reachability).
name: clutter-2
description: "2 robots, paper arena + 4 random cylinders and 3 random boxes (about 5.5% of the floor), reachable layouts, random starts and goals"
n_robots: 2
geometry:
  arena: {xmin: -1.85, xmax: 1.85, ymin: -1.85, ymax: 1.85, wall_thickness: 0.15}
task: {T_max: 120.0}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.3, E_g: 1}
obstacles: {count: 4, radius_min: 0.1, radius_max: 0.2, boxes: 3, box_half_min: 0.1, box_half_max: 0.3, clearance: 0.35, separation: 0.3, reachable: true}
