# Clutter for 8 robots: the scale-8 arena (7.40 m) with 16 random cylinders and 12 random boxes, about 5.5%
# of the floor, redrawn with the goals; reachable layouts only (see clutter-2).
name: clutter-8
description: "8 robots, scale-8 arena (7.40 m) + 16 random cylinders and 12 random boxes (about 5.5% of the floor), reachable layouts, random starts and goals"
n_robots: 8
geometry:
  arena: {xmin: -3.7, xmax: 3.7, ymin: -3.7, ymax: 3.7, wall_thickness: 0.15}
task: {T_max: 240.0}
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.3, E_g: 1}
obstacles: {count: 16, radius_min: 0.1, radius_max: 0.2, boxes: 12, box_half_min: 0.1, box_half_max: 0.3, clearance: 0.35, separation: 0.3, reachable: true}
