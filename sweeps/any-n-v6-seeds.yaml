# Issue 36: the distil-any-n-v6 recipe (mrtanav/configs/recipes/distil-any-n-v6.yaml: DAgger from the
# expert over N = 4..16 behind the shield with the assignment share in view and an endgame stage, then
# 2M robot-steps of PPO behind the shield; chosen on validation, docs/results/distil/legs.md legs 21-21c)
# from scratch
# with three training seeds, each evaluated on the empty-arena rows the recipe
# trains for, plain and behind the shield (2 simulated h x test seeds 0-2, argmax). Nothing here
# chooses by the final evaluation: no ASHA, no selection; the quick evaluations (validation seed
# 12345) only record the time to quality. Resumable across sittings:
#   mrtanav sweep sweeps/any-n-v6-seeds.yaml --out runs/seeds-v6 [--resume]
#   mrtanav sweep-report runs/seeds-v6 --out docs/results/seeds-v6
name: any-n-v6-seeds
description: "distil-any-n-v6 (issue 36) from scratch, three training seeds, plain and behind the shield"
recipe: distil-any-n-v6
seeds: [0, 1, 2]
# Two trials at a time, one core each (about 45 min of training and 70 min of final evaluations each):
# the whole machine for about 4 h.
resources: {cpu: 1}
threads: 1
max_concurrent: 2
score: {scenario: dense-8, sim_hours: 0.1, every: 20, metric: success_rate, num_envs: 16}
final: {scenarios: [scale-4, scale-8, dense-4, dense-8, scale-16], sim_hours: 2.0, seeds: [0, 1, 2], shield: true}
