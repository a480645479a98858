# The shipped Long et al. baseline (mrtanav/pretrained/long/) as one schedule. The original stages 1
# and 2 were stopped by hand after iterations 326 and 147 (docs/results/long/README.md); here each
# ends there by its budget, with lr_final = the learning rate the stopped run had reached.
description: "Long et al. 2018 on pre-assigned goals: squashed heads on paper-train, then nav-train, then linear mean heads re-initialised"
eval: {every: 25, scenario: paper-random-goals, sim_hours: 0.25}
stages:
  - name: paper-train
    config: long
    steps: 1335296            # 326 iterations (of 733 for 3M robot-steps)
    set: {ppo.lr_final: 1.8012295081967214e-4}
  - name: nav-train
    config: long-stage2
    steps: 602112             # 147 iterations (of 367 for 1.5M robot-steps)
    set: {ppo.lr_final: 1.281967213114754e-4}
  - name: linear-heads
    config: long-stage3       # init_exclude: [mean.]
    steps: 2000000
