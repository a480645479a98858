"""Where the PPO update's time goes, and what the micro-batch size changes (prints JSON).

    python benchmarks/ppo_profile.py [--config fast] [--microbatches 64 128 256 512] [--out FILE]

One rollout of the config is collected, then one epoch of ``ppo_update`` over it is timed for each
micro-batch size (median of 3, the same weights restored before each), and one epoch is profiled
with ``torch.profiler``: the share of the matrix products (``bmm``/``baddbmm``/``mm``/``addmm``)
against everything else. The micro-batch size changes only the chunking of the gradient sum.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from dataclasses import replace

import torch
from torch.profiler import profile

from mrtanav.train.config import load_train_config
from mrtanav.train.ppo import compute_gae, ppo_update
from mrtanav.train.rollout import collect
from mrtanav.train.trainer import Trainer
from mrtanav.utils.files import write_json
from mrtanav.utils.perf import cpu_name, tune_malloc

MATMULS = ("aten::bmm", "aten::baddbmm", "aten::mm", "aten::addmm")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--config", default="fast")
    p.add_argument("--microbatches", type=int, nargs="+", default=[64, 128, 256, 512])
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--out", help="also write the JSON here")
    args = p.parse_args()
    torch.set_num_threads(args.threads)
    tune_malloc()
    cfg = load_train_config(args.config)
    trainer = Trainer(cfg)
    trainer.train_iteration()  # warm-up
    buf, c = trainer.buffer, cfg.ppo
    collect(trainer.env, trainer.policy, buf, trainer.obs)
    adv, ret = compute_gae(buf.reward, buf.value, buf.active, buf.done, buf.boot_value, buf.last_value, c.gamma, c.lam)
    n, flops = int(buf.active.sum()), trainer.policy.net.flops_per_sample()
    weights = {k: v.clone() for k, v in trainer.policy.net.state_dict().items()}

    def epoch(micro: int) -> float:
        trainer.policy.net.load_state_dict(weights)
        t0 = time.perf_counter()
        ppo_update(trainer.policy, trainer.optimizer, buf, adv, ret, replace(c, epochs=1, microbatch_size=micro),
                   trainer.shuffle)
        return time.perf_counter() - t0

    sweep = []
    for micro in args.microbatches:
        t = statistics.median(epoch(micro) for _ in range(3))
        sweep.append({"microbatch_size": micro, "epoch_s": round(t, 3), "gflops": round(n * flops / t / 1e9, 1)})
    trainer.policy.net.load_state_dict(weights)
    with profile() as prof:
        ppo_update(trainer.policy, trainer.optimizer, buf, adv, ret, replace(c, epochs=1), trainer.shuffle)
    ops = prof.key_averages()
    total = sum(e.self_cpu_time_total for e in ops)
    mm = sum(e.self_cpu_time_total for e in ops if e.key in MATMULS)
    top = sorted(ops, key=lambda e: -e.self_cpu_time_total)[:6]
    report = {"benchmark": "ppo_profile", "config": args.config, "torch": torch.__version__, "cpu": cpu_name(),
              "threads": torch.get_num_threads(), "samples": n, "config_microbatch_size": c.microbatch_size,
              "microbatch_sweep": sweep, "matmul_share": round(mm / total, 3),
              "top_ops": [{"op": e.key, "share": round(e.self_cpu_time_total / total, 3)} for e in top]}
    print(json.dumps(report, indent=1))
    if args.out:
        write_json(args.out, report)


if __name__ == "__main__":
    main()
