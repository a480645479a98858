# Issue 35: the fast any-N network's N = 2 recipe (mrtanav/configs/fast-any-n.yaml) from scratch with
# five training seeds, 600,000 robot-steps each (every seed of docs/results/fast/legs.md had met every
# target by then), each evaluated on paper-test and paper-random-goals (2 simulated h x test seeds
# 0-2, argmax). `make seeds-fast` runs it (resumable: RESUME=1) and writes the report to
# docs/results/seeds-fast/. Nothing here chooses by the final evaluation: no ASHA, no selection; the
# quick evaluations (validation seed 12345, every 3 iterations = 49,152 robot-steps) only record the
# time to quality.
name: fast-seeds
description: "the fast any-N network's N = 2 recipe (fast-any-n), five training seeds, 600k robot-steps each"
config: fast-any-n
steps: 600000
seeds: [0, 1, 2, 3, 4]
# One trial at a time on one core: the other core stays free for the machine's other work.
resources: {cpu: 1}
threads: 1
max_concurrent: 1
score: {scenario: paper-random-goals, sim_hours: 0.25, every: 3, metric: success_rate}
final: {scenarios: [paper-test, paper-random-goals], sim_hours: 2.0, seeds: [0, 1, 2]}
