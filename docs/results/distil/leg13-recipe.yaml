# Issue 36, leg 13 of docs/results/distil/legs.md, run from the repository root after leg 12:
#   mrtanav train --recipe docs/results/distil/leg13-recipe.yaml --out runs/distil-13
# Hypothesis (leg 12): PPO's per-robot reward pays a robot for taking the nearest free goal, so the
# fine-tuned students grab goals and leave the last robot a far one (makespan 2.6x the expert's on
# scale-16); the expert's labels encode its squared-distance min-sum allocation, which the student
# could not observe before (the capacity probe: half its labels were unpredictable) and now sees
# as the assignment share. DAgger on scale-16 behind the shield, with the share in view and the
# pooling prior at beta = 3, from leg 12's student.
description: "Leg 13: DAgger on scale-16 behind the shield with the assignment share, from leg 12"
eval: {every: 0}
stages:
  - name: dagger-scale-16-share
    kind: dagger
    config: fast-any-n-mix
    init: none
    steps: 524288            # 16 rounds of 64 steps x 32 worlds x 16 robots
    set: {env.scenario: scale-16, env.num_envs: 32, env.mix: [], run.threads: 1, fast_network.k_goals: 8,
          fast_network.k_robots: 7, fast_network.width: 64, fast_network.hidden: 128,
          fast_network.goal_rank: free_first, fast_network.assign: sinkhorn, fast_network.assign_attend: 3.0,
          run.init_from: runs/ft10-att3.safetensors}
    imitation: {steps_per_round: 64, beta0: 0.3, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 500000, carry: false, shield: true, shield_labels: true}
