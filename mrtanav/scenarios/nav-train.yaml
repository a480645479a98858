# Training scenario for the navigation baselines (Long et al.'s policy, stage 2): the paper arena,
# random start poses (any heading, down to 0.3 m from the walls, like Long et al.'s random resets)
# and random goals with half the draws pushed toward the walls and corners, new every episode.
# Random starts teach what the paper's two fixed starts rarely show: turning on the spot next to
# a wall instead of arcing into it.
name: nav-train
description: "Paper arena, random starts and goals (biased toward walls), new every episode (navigation training)"
n_robots: 2
geometry:
  arena: {xmin: -1.85, xmax: 1.85, ymin: -1.85, ymax: 1.85, wall_thickness: 0.15}
starts: {mode: random, min_separation: 0.6, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.5, min_start_distance: 0.4, wall_clearance: 0.27, edge_bias: 0.5, E_g: 1}
