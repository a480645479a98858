# Issue 36, leg 18 of docs/results/distil/legs.md, run from the repository root after leg 13b:
#   mrtanav train --recipe docs/results/distil/leg18-recipe.yaml --out runs/distil-18
# Hypothesis (legs 13b, 16): leg 13b's student collides without the shield (dense-8: 27.6% of the
# episodes, Category B 15.3%) because every label it was taught was taken behind the shield
# (projected onto its admissible classes), and 3M steps of unshielded PPO did not teach avoidance
# (leg 16). The expert avoids parked and moving robots by itself; DAgger rounds without the shield
# (the student's own unshielded states, the expert's labels as they are) teach that, now that the
# share gives the student the expert's allocation. From leg 13b's student, on dense-8.
description: "Leg 18: DAgger on dense-8 without the shield, from leg 13b's student"
eval: {every: 0}
stages:
  - name: dagger-dense-8-unshielded
    kind: dagger
    config: fast-any-n-mix
    init: none
    steps: 393216            # 12 rounds of 64 steps x 64 worlds x 8 robots
    set: {env.scenario: dense-8, env.num_envs: 64, env.mix: [], run.threads: 1, fast_network.k_goals: 8,
          fast_network.k_robots: 7, fast_network.width: 64, fast_network.hidden: 128,
          fast_network.goal_rank: free_first, fast_network.assign: sinkhorn, fast_network.assign_attend: 3.0,
          run.init_from: runs/ft-11/policy.safetensors}
    imitation: {steps_per_round: 64, beta0: 0.3, beta_decay: 0.85, epochs: 2, minibatch_size: 2048, lr: 1.0e-3,
                buffer_size: 400000, shield: false, shield_labels: false}
