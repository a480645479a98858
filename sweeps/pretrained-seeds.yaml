# The `pretrained` recipe (mrtanav/configs/recipes/pretrained.yaml) from scratch with five training
# seeds, each evaluated on paper-test and paper-random-goals (2 simulated h x test seeds 0-2, argmax).
# `make seeds` runs it (resumable: RESUME=1) and writes the report to docs/results/seeds/.
# Nothing here chooses by the final evaluation: no ASHA, no selection; the quick evaluations
# (validation seed 12345) only record the time to quality.
name: pretrained-seeds
description: "the shipped recipe of the paper's network (N = 2), five training seeds"
recipe: pretrained
seeds: [0, 1, 2, 3, 4]
resources: {cpu: 1}
threads: 1
max_concurrent: 2
score: {scenario: paper-random-goals, sim_hours: 0.25, every: 10, metric: success_rate}
final: {scenarios: [paper-test, paper-random-goals], sim_hours: 2.0, seeds: [0, 1, 2]}
