"""A short BenchMARL MAPPO (or IPPO, ...) experiment on the MRTA task.

    pip install -e ".[benchmarl]"
    python examples/benchmarl_mappo.py --algorithm mappo --frames 60000 --out runs/benchmarl
    mrtanav eval --policy benchmarl:runs/benchmarl/actor.safetensors --scenario paper-random-goals

BenchMARL builds the experiment (collector, MLP actor and critic, loss, CSV logs) from its own
YAML defaults; this script only swaps in our task (``mrtanav.integrations.benchmarl``) and sizes the
run for a small CPU. Results land in ``--out`` as BenchMARL writes them (csv and json, and a
checkpoint at the end); the trained actor is exported to ``--out``/actor.safetensors
(``mrtanav.integrations.benchmarl.export_policy``) for ``mrtanav eval --policy benchmarl:FILE``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import torch
from benchmarl.algorithms import IppoConfig, MappoConfig
from benchmarl.experiment import Experiment, ExperimentConfig
from benchmarl.models.mlp import MlpConfig

from mrtanav.integrations.benchmarl import MRTABenchMARLTask, export_policy

ALGORITHMS = {"mappo": MappoConfig, "ippo": IppoConfig}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--algorithm", choices=sorted(ALGORITHMS), default="mappo")
    p.add_argument("--scenario", default="paper-random-goals")
    p.add_argument("--frames", type=int, default=60_000, help="environment frames (world-steps x worlds)")
    p.add_argument("--batch", type=int, default=6_000, help="frames collected per iteration")
    p.add_argument("--envs", type=int, default=30, help="parallel worlds")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="runs/benchmarl")
    args = p.parse_args()
    torch.set_num_threads(1)  # docs/threads.md
    Path(args.out).mkdir(parents=True, exist_ok=True)
    cfg = ExperimentConfig.get_from_yaml()
    cfg.prefer_continuous_actions = False
    cfg.max_n_frames = args.frames
    cfg.on_policy_collected_frames_per_batch = args.batch
    cfg.on_policy_n_envs_per_worker = args.envs
    cfg.on_policy_minibatch_size = min(cfg.on_policy_minibatch_size, args.batch)
    cfg.on_policy_n_minibatch_iters = 4
    cfg.evaluation = True
    cfg.evaluation_interval = args.batch * max(1, args.frames // args.batch // 2)
    cfg.evaluation_episodes = 4
    cfg.render = False
    cfg.loggers = ["csv"]
    cfg.save_folder = args.out
    cfg.checkpoint_at_end = True
    cfg.sampling_device = cfg.train_device = cfg.buffer_device = "cpu"
    experiment = Experiment(task=MRTABenchMARLTask.PAPER.get_task(config={"scenario": args.scenario}),
                            algorithm_config=ALGORITHMS[args.algorithm].get_from_yaml(),
                            model_config=MlpConfig.get_from_yaml(), critic_model_config=MlpConfig.get_from_yaml(),
                            seed=args.seed, config=cfg)
    experiment.run()
    actor = export_policy(experiment, Path(args.out) / "actor.safetensors")
    print(f"BenchMARL {args.algorithm} on {args.scenario}: {args.frames} frames; logs in {experiment.folder_name}")
    print(f"score it: mrtanav eval --policy benchmarl:{actor} --scenario {args.scenario}")


if __name__ == "__main__":
    main()
