# The `any-n-v1` policy (mrtanav/pretrained/any-n-v1/, shipped as `any-n` until 2026-12-22): one stage, run 3 of
# docs/results/any-n-v1/legs.md (it was only paused and resumed, never re-scheduled).
description: "The permutation-invariant set network on a mix of N = 2..8 (configs/any-n.yaml)"
eval: {every: 20, scenario: dense-4, sim_hours: 0.1}
stages:
  - name: mix
    config: any-n
    steps: 5000000
