# Clutter for 4 robots: the scale-4 arena (5.23 m, the paper's floor area per robot) with 8 random cylinders
# and 6 random boxes, about 5.5% of the floor, redrawn with the goals; reachable layouts only (see clutter-2).
name: clutter-4
description: "4 robots, scale-4 arena (5.23 m) + 8 random cylinders and 6 random boxes (about 5.5% of the floor), reachable layouts, random starts and goals"
n_robots: 4
geometry:
  arena: {xmin: -2.6163, xmax: 2.6163, ymin: -2.6163, ymax: 2.6163, wall_thickness: 0.15}
task: {T_max: 169.7}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.3, E_g: 1}
obstacles: {count: 8, radius_min: 0.1, radius_max: 0.2, boxes: 6, box_half_min: 0.1, box_half_max: 0.3, clearance: 0.35, separation: 0.3, reachable: true}
