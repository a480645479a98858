"""Train Stable-Baselines3 PPO on mrtanav's task and evaluate it with mrtanav's protocol.

    pip install -e ".[sb3]"
    python examples/sb3_ppo.py --steps 200000 --out runs/sb3      # trains, saves runs/sb3/model.zip
    mrtanav eval --policy sb3:runs/sb3/model.zip --scenario paper-test --out runs/sb3/eval

Every robot of every world is one sub-env of a Gymnasium vector env (parameter sharing);
parked robots' dead steps are dropped from PPO's update by ``ActiveRolloutBuffer``
(docs/ecosystem.md). SB3's default MlpPolicy on the flat observation is far weaker than the
paper's network (``mrtanav train fast``): this shows the plumbing, not a competitive policy.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import torch
from stable_baselines3 import PPO

from mrtanav.env.config import load_scenario
from mrtanav.eval.run import evaluate, markdown_table
from mrtanav.integrations.gymnasium import MRTAVectorEnv
from mrtanav.integrations.sb3 import ActiveRolloutBuffer, SB3Policy, SB3VecEnv


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="paper-random-goals", help="training scenario")
    p.add_argument("--worlds", type=int, default=16, help="parallel worlds (x N robots = SB3's n_envs)")
    p.add_argument("--steps", type=int, default=50_000, help="robot-steps to train")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--eval-scenario", default="paper-test")
    p.add_argument("--eval-hours", type=float, default=0.1)
    p.add_argument("--out", default="runs/sb3")
    args = p.parse_args()
    torch.set_num_threads(1)  # docs/threads.md
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    venv = SB3VecEnv(MRTAVectorEnv(args.scenario, num_worlds=args.worlds, seed=args.seed))
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=512, n_epochs=4, learning_rate=3e-4, seed=args.seed,
                rollout_buffer_class=ActiveRolloutBuffer, rollout_buffer_kwargs={"venv": venv},
                tensorboard_log=str(out / "tb"), device="cpu", verbose=1)
    model.learn(total_timesteps=args.steps, progress_bar=False)
    model.save(out / "model.zip")
    print(f"saved {out / 'model.zip'}; evaluate it with: mrtanav eval --policy sb3:{out / 'model.zip'} "
          f"--scenario {args.eval_scenario} --out {out / 'eval'}")
    policy = SB3Policy(model, load_scenario(args.eval_scenario), name="sb3-ppo")
    results = evaluate(policy, args.eval_scenario, args.eval_hours, out / "eval-python", overwrite=True, progress=True)
    print(markdown_table([results]))


if __name__ == "__main__":
    main()
