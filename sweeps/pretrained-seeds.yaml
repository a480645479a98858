# The `pretrained` recipe (mrtanav/configs/recipes/pretrained.yaml) from scratch with five training
# seeds, each evaluated on paper-test and paper-random-goals (2 simulated h x test seeds 0-2, argmax).
# `make seeds` runs it (resumable: RESUME=1) and writes the report to docs/results/seeds/.
# Nothing here chooses by the final evaluation: no ASHA, no selection; the quick evaluations
# (validation seed 12345) only record the time to quality.
name: pretrained-seeds
description: "the shipped recipe of the paper's network (N = 2), five training seeds"
recipe: pretrained
seeds: [0, 1, 2, 3, 4]
# One trial at a time on both cores: an iteration took about 2 s (quick evaluations included) against
# about 6.7 s for each of two one-thread trials side by side (docs/results/seeds/legs.md, legs 3 and 12).
resources: {cpu: 2}
threads: 2
max_concurrent: 1
score: {scenario: paper-random-goals, sim_hours: 0.25, every: 10, metric: success_rate}
final: {scenarios: [paper-test, paper-random-goals], sim_hours: 2.0, seeds: [0, 1, 2]}
