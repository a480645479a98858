# Our settings for the quickest time-to-quality on a 2-core CPU (same method, observation, action
# space and networks as the paper; only PPO's knobs and the data layout change).
name: fast
description: "Tuned for a 2-core CPU: 32 envs x 2 robots, short rollouts, 4 epochs, lr 3e-4 decaying"
env:
  scenario: paper
  num_envs: 32             # more, shorter trajectories per iteration: fresher data, less correlated
  overrides: {}            # the paper's task and reward unchanged (Table 2 values come from the scenario)
ppo:
  rollout_steps: 128       # 32 x 128 x 2 = 8,192 robot-steps per iteration (paper: 22,000); 3x more updates per sample
  lam: 0.95                # the authors' code value; a little less bias in the advantages
  gamma: 0.98              # paper
  epochs: 4                # fewer passes over each batch: the update, not the simulator, bounds speed on CPU
  clip_eps: 0.2            # paper
  c1: 0.5                  # separate value network: with Adam the factor matters little; 0.5 is the usual PPO value
  c2: 0.01                 # paper
  lr: 3.0e-4               # 6x the paper's: fine with small batches and gradient clipping
  lr_schedule: linear      # decays to lr_final over the run: settles the policy at the end
  lr_final: 3.0e-5
  adam_eps: 1.0e-5
  minibatch_size: 512      # 16 minibatches per epoch
  microbatch_size: 128     # fastest chunk on this CPU (cache-resident activations)
  max_grad_norm: 0.5       # guards the larger learning rate
  reward_scale: 0.1        # returns of tens -> a few units: the value net fits them sooner
  bootstrap_truncated: true
network:
  laser_width: 128         # paper
run:
  total_steps: 20000000
  seed: 0
  device: cpu
  checkpoint_every: 10
