# The shipped `pretrained` policy (mrtanav/pretrained/) as one schedule: `mrtanav train --recipe pretrained`.
# The original run was two commands, the first stopped by hand at iteration 470 (docs/results/README.md).
# Here stage 1 ends there by its budget, and its lr_final is the learning rate the stopped run had
# reached (1e-3 decaying linearly toward 1e-4 over 6M robot-steps, stopped at 1,925,120), so it
# decays exactly as the shipped stage 1 did. Stage 2 is one linear decay over its 733 iterations;
# the shipped stage 2 started on a 4M-step schedule and was resumed at iteration 450 with
# --steps 3000000, which steepened its decay from there (docs/sweeps.md). tests/train/test_recipe.py
# checks both stages' configs against the shipped records.
description: "The paper's network for N = 2: the paper's reward on uniform goals, then r_o capped at 0 with goals biased to walls and corners"
eval: {every: 10, scenario: paper-random-goals, sim_hours: 0.25}   # validation seed 12345 (docs/splits.md)
stages:
  - name: allocate
    config: fast
    steps: 1925120            # 470 iterations of 4,096 robot-steps
    set:
      env.scenario: paper-random-goals
      env.overrides: {}       # the paper's uncapped r_o
      ppo.lr: 1.0e-3
      ppo.lr_final: 7.116803278688524e-4
  - name: refine
    config: fast              # r_o <= 0, goals pushed toward walls and corners (paper-train)
    steps: 3000000            # 733 iterations: lr 5e-4 -> 5e-5
    set:
      ppo.lr_final: 5.0e-5
