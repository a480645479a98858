# Our settings for the quickest time-to-quality on a 2-core CPU. Same method as the paper (PPO,
# Algorithm 1), same observation, action space (two 17-way heads) and networks; PPO's knobs, the
# data layout and the training goal distribution change, and one reward term is capped (below).
name: fast
description: "Tuned for a 2-core CPU: 32 envs x 2 robots, random training goals, 64-step rollouts, lr 5e-4 decaying, r_o <= 0"
env:
  scenario: paper-train    # paper arena and starts, goals anywhere free (half the draws pushed toward walls
                           # and corners), new ones every episode: wider than the 33 pairs, so the policy
                           # also handles the 10 test-only pairs (uniform goals left corner goals unlearnt)
  num_envs: 32             # many short trajectories per iteration: fresher, less correlated data
  overrides:
    # r_o capped at 0 (a pure "occupied goal" penalty). Uncapped, r_o = 3.5 log10(d/D) + 3.409 is
    # about +3 per step whenever the other robot is away from my goal, while parking ends my
    # reward stream: waiting near the goal out-earns the +15 for reaching it until t ~ 75 s, and
    # a policy trained with it learned exactly that (time-outs rose to 25-35% on paper-test).
    r_o_max: 0.0
ppo:
  rollout_steps: 64        # 32 x 64 x 2 = 4,096 robot-steps per iteration (paper: 22,000): 5x more updates per sample
  lam: 0.95                # the authors' code value; a little less bias in the advantages
  gamma: 0.98              # paper
  epochs: 4                # fewer passes over each batch: the update, not the simulator, bounds speed on CPU
  clip_eps: 0.2            # paper
  c1: 0.5                  # separate value network: with Adam the factor matters little; 0.5 is the usual PPO value
  c2: 0.01                 # paper
  lr: 5.0e-4               # 10x the paper's: fine with small batches, clipping and decay (approx. KL ~0.01-0.03)
  lr_schedule: linear      # decays to lr_final over the run: settles the policy at the end
  lr_final: 5.0e-5
  adam_eps: 1.0e-5
  minibatch_size: 512      # 8 minibatches per epoch
  microbatch_size: 128     # fastest chunk on this CPU (cache-resident activations); no effect on the result
  max_grad_norm: 0.5       # guards the larger learning rate
  reward_scale: 0.1        # returns of tens -> a few units: the value net fits them sooner
  bootstrap_truncated: true
network:
  laser_width: 128         # paper
run:
  total_steps: 4000000
  seed: 0
  device: cpu
  checkpoint_every: 10
