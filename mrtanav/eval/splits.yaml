# Training, validation and test settings of every benchmark family (docs/splits.md).
#
# An evaluation is (scenario, seed): the seed fixes the goal sequence, the starts and the sensor
# noise. Reported numbers use the test seeds only; quick evaluations, early stopping and model
# selection use the validation seeds only (`train --eval-every` refuses anything else), and never a
# test-only scenario. `train` lists each family's training distributions: scenarios trainers draw
# from (their own seeds); evaluating a policy on one measures it in distribution.
test_seeds: [0, 1, 2]
validation_seeds: [12345, 100, 101, 102, 103, 104, 105, 106, 107, 108, 109]
families:
  paper:
    train: [paper, paper-train, paper-random-goals]
    validation: [paper-random-goals]
    test_only: [paper-test]          # the paper's 43 goal pairs: reported numbers only
  scale:
    # issue 36's curriculum trains team sizes up to 32 (any-n-v1, issue 12's, stopped at 8: its
    # record below says so); 64 and 128 are never trained
    train: [scale-2, scale-4, scale-8, scale-16, scale-32]
    validation: [scale-2, scale-4, scale-8, scale-16, scale-32]
    test_only: [scale-64, scale-128]  # team sizes never trained
  dense:
    train: [dense-3, dense-4, dense-6, dense-8]
    validation: [dense-3, dense-4, dense-6, dense-8]
    test_only: []
  # complex worlds (docs/worlds.md): clutter and movers are training and validation settings (a
  # <world>-realistic variant inherits its world's split); the warehouse's narrow aisles, ROBOTIS stage 2
  # and the two-mover paper arena are held out
  worlds:
    train: [nav-train, clutter-2, clutter-4, clutter-8, movers-2, movers-4, movers-8]
    validation: [clutter-2, clutter-4, clutter-8, movers-2, movers-4, movers-8]
    test_only: [stage2, dynamic, warehouse-2, warehouse-4, warehouse-8]
# What each shipped policy saw while it was developed (its training record in docs/results).
# trained: the scenarios it trained on. chosen: scenarios whose evaluations chose anything for it
# (quick evaluations, a stopping point, a recipe change). Its numbers on either are not held out; for
# `pretrained` and `long` that includes the test-only paper-test, which steered them before this file
# existed. `long` covers fan-* (it runs Long's policy).
shipped:
  pretrained:
    trained: [paper-random-goals, paper-train]
    chosen: [paper-test]
    note: "quick evaluations on paper-test chose the stage-1 stopping point; a paper-test evaluation led to the corner-goal fix (edge_bias)"
  long:
    trained: [paper-train, nav-train, paper-random-goals]  # nav-train's random starts and goals cover it
    chosen: [paper-test]
    note: "quick evaluations on paper-test chose when to stop each stage"
  any-n:
    trained: [scale-4, scale-8, dense-8, scale-16]  # dense-8 also begun with 5 of 8 robots parked (the endgame stage)
    chosen: [scale-4, scale-8, dense-4, dense-8, scale-16, scale-32]
    note: "distil-any-n-v6, training seed 0 (DAgger from the expert, then PPO behind the shield; fresh weights); validation evaluations on these rows (seed 12345, 1 simulated h) chose the recipe over legs 1-22 of docs/results/distil/legs.md"
  any-n-v1:
    trained: [paper-train, scale-2, dense-3, scale-4, dense-4, dense-6, scale-8, dense-8]
    chosen: [dense-4, paper-test]
    note: "shipped as any-n until 2026-12-22; quick evaluations on dense-4, validation seed 12345 (quick_eval.csv); its lidar encoder starts from pretrained's, which paper-test steered"
  any-n-worlds:
    trained: [paper-train, scale-2, dense-3, scale-4, dense-4, dense-6, scale-8, dense-8, clutter-2, clutter-4, movers-2, movers-4]
    chosen: [clutter-2, clutter-4, movers-4, dense-4, paper-test]
    note: "stage 2 of the any-n-worlds recipe, fine-tuned from any-n-v1 (whose record it inherits); quick evaluations on clutter-4 and the diagnostics on clutter-2 (validation seed 12345) chose the curriculum; clutter-4 and movers-4 (validation seed 100) chose the stage"
