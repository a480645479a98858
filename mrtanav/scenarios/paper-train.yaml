# Training goals for `fast.yaml`: the paper arena and starts, 2 goals anywhere free, with half of
# the draws pushed toward the walls and corners (edge_bias), where the paper's goal tables put
# many goals (0.29-0.35 m from the walls) and where a uniform draw rarely goes. New goals every
# episode (E_g = 1): with the paper's E_g = 50, failed configurations are replayed until they fill
# the batches, and a fine-tuning run with it lost the allocation (Category B rose to 70% of its
# training episodes within 500 iterations). Never the paper's test pairs as such: positions are
# continuous.
name: paper-train
description: "Paper arena and starts, 2 random goals biased toward walls and corners (training)"
n_robots: 2
geometry:
  arena: {xmin: -1.85, xmax: 1.85, ymin: -1.85, ymax: 1.85, wall_thickness: 0.15}
starts:
  mode: fixed
  poses: [[1.529, 0.873, 3.139593], [-1.392, -0.736, 1.570796]]
goals: {mode: random, min_separation: 0.5, min_start_distance: 0.4, wall_clearance: 0.27, edge_bias: 0.5, E_g: 1}
