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
    train: [scale-2, scale-4, scale-8]
    validation: [scale-2, scale-4, scale-8]
    test_only: [scale-16, scale-32]  # team sizes never trained
  dense:
    train: [dense-3, dense-4, dense-6, dense-8]
    validation: [dense-3, dense-4, dense-6, dense-8]
    test_only: []
  worlds:
    train: [nav-train]
    validation: []
    test_only: [stage2, dynamic]
