"""Training throughput: whole PPO iterations (rollout + update) for the bundled configs (prints JSON).

    python benchmarks/train_throughput.py [--configs paper fast] [--iterations 3] [--no-reference]
    python benchmarks/train_throughput.py --configs fast any-n fast-any-n fast-any-n-mix --interleave

For each config: one warm-up iteration, then ``iterations`` timed ones (with ``--interleave``: every
config's trainer is built and warmed up first, then the timed iterations alternate between the
configs, round by round, so that a shared machine's load falls on all of them alike, and each
config's median is also given as a ratio to the first config's); reports the median
robot-steps (samples) per second of whole iterations, the rollout and update seconds, and the
update's achieved GFLOP/s (analytic FLOPs of the networks' forward + backward over every sample
and epoch, divided by the update time) next to a dense fp32 matmul's GFLOP/s measured in the same
run. With the reference on, one epoch of the same minibatches is also run through a
straightforward ``nn.Conv1d``/``nn.Linear`` implementation of the two networks, for comparison.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from dataclasses import replace

import torch
import torch.nn.functional as F  # noqa: N812
from torch import nn

from mrtanav.policies.fast_network import FastActorCritic
from mrtanav.policies.networks import PaperActorCritic
from mrtanav.train.config import load_train_config
from mrtanav.train.ppo import compute_gae, ppo_update
from mrtanav.train.rollout import collect
from mrtanav.train.trainer import Trainer
from mrtanav.utils.files import write_json
from mrtanav.utils.perf import cpu_name, tune_malloc


def matmul_gflops(n: int = 2048, repeats: int = 7) -> float:
    a, b = torch.randn(n, n), torch.randn(n, n)
    for _ in range(2):
        a @ b
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        a @ b
        times.append(time.perf_counter() - t0)
    return 2 * n**3 / statistics.median(times) / 1e9


class ReferenceNet(nn.Module):
    """The two networks written the obvious way (separate modules, nn.Conv1d), for comparison."""

    def __init__(self, n: int, q: int, beams: int, K: int, width: int):
        super().__init__()

        def trunk() -> nn.ModuleDict:
            l2 = ((beams - 5) // 2 + 1 - 3) // 2 + 1
            return nn.ModuleDict({"c1": nn.Conv1d(q, 32, 5, 2), "c2": nn.Conv1d(32, 32, 3, 2),
                                  "fl": nn.Linear(32 * l2, width), "fo": nn.Linear(q * 2 * n, 32),
                                  "fc": nn.Linear(width + 32 * (n - 1) + q * 2 * n + 3, 256)})
        self.actor, self.critic = trunk(), trunk()
        self.pi, self.v, self.K = nn.Linear(256, 2 * K), nn.Linear(256, 1), K

    @staticmethod
    def _trunk(m: nn.ModuleDict, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        x = F.relu(m["fl"](F.relu(m["c2"](F.relu(m["c1"](obs["o_l"])))).flatten(1)))
        o = F.relu(m["fo"](obs["o_o"].flatten(2))).flatten(1)
        return F.relu(m["fc"](torch.cat((x, o, obs["o_e"].flatten(1), obs["o_aux"]), 1)))

    def forward(self, obs: dict[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        return self.pi(self._trunk(self.actor, obs)).view(-1, 2, self.K), self.v(self._trunk(self.critic, obs))


def reference_epoch_s(trainer: Trainer, n_samples: int) -> float:
    """One epoch of minibatches through :class:`ReferenceNet` with a PPO-shaped loss."""
    net = trainer.policy.net
    ref = ReferenceNet(net.n_robots, net.q, net.beams, net.K, net.cfg.laser_width)
    opt = torch.optim.Adam(ref.parameters(), lr=1e-5)
    buf, mb = trainer.buffer, trainer.cfg.ppo.minibatch_size
    idx = buf.active.flatten().nonzero().squeeze(-1)[:n_samples]
    actions = buf.actions.view(-1, 2)
    t0 = time.perf_counter()
    for start in range(0, idx.numel(), mb):
        i = idx[start:start + mb]
        logits, value = ref(buf.flat_obs(i))
        logp = torch.log_softmax(logits, -1).gather(-1, actions[i].unsqueeze(-1)).sum()
        loss = -(logp.exp() * 0.1).mean() + value.pow(2).mean()
        opt.zero_grad()
        loss.backward()
        opt.step()
    return time.perf_counter() - t0


def net_flops(trainer: Trainer) -> int | None:
    """FLOPs per sample of the update (forward + backward), averaged over the groups by robots."""
    net = trainer.policy.net
    if isinstance(net, PaperActorCritic):
        return net.flops_per_sample()
    if not isinstance(net, FastActorCritic):
        return None  # the attention network has no analytic count
    robots = [env.B * env.N for env in trainer.envs]
    per = [net.flops_per_sample(n_robots=env.N, n_goals=env.G) for env in trainer.envs]
    return round(sum(r * f for r, f in zip(robots, per)) / sum(robots))


def timed(trainer: Trainer) -> tuple[dict, int]:
    """One iteration's log row and the samples its update went through (samples x epochs)."""
    before = trainer.counters.samples
    row = trainer.train_iteration()
    return row, (trainer.counters.samples - before) * trainer.cfg.ppo.epochs


def measure(name: str, iterations: int, reference: bool) -> dict:
    trainer = Trainer(load_train_config(name))
    trainer.train_iteration()  # warm-up (allocations, first-touch)
    return summarise(name, trainer, [timed(trainer) for _ in range(iterations)], reference)


def summarise(name: str, trainer: Trainer, timings: list[tuple[dict, int]], reference: bool) -> dict:
    cfg = trainer.cfg
    rows, samples_per_update = [r for r, _ in timings], [s for _, s in timings]
    iterations = len(rows)
    flops = net_flops(trainer)
    per_it = trainer.robot_steps_per_iteration
    upd = [r["update_s"] for r in rows]
    gflops = [s * flops / u / 1e9 for s, u in zip(samples_per_update, upd)] if flops else [float("nan")]
    out = {
        "config": name, "method": cfg.method, "groups": len(trainer.envs),
        "robots_per_env": sorted({env.N for env in trainer.envs}), "num_envs": sum(env.B for env in trainer.envs),
        "robots": trainer.env.N,
        "robot_steps_per_iteration": per_it, "epochs": cfg.ppo.epochs, "minibatch_size": cfg.ppo.minibatch_size,
        "iterations_timed": iterations,
        "samples_per_s": round(statistics.median(r["samples_per_s"] for r in rows), 1),
        "rollout_s": round(statistics.median(r["rollout_s"] for r in rows), 3),
        "update_s": round(statistics.median(upd), 3),
        "update_share": round(statistics.median(r["update_s"] / (r["update_s"] + r["rollout_s"]) for r in rows), 3),
        "flops_per_sample": flops,
        "update_gflops": round(statistics.median(gflops), 1),
    }
    if reference and isinstance(trainer.policy.net, PaperActorCritic):
        # rerun one epoch of ours on the same data for a same-moment comparison
        buf, c = trainer.buffer, cfg.ppo
        collect(trainer.env, trainer.policy, buf, trainer.obs)
        adv, ret = compute_gae(buf.reward, buf.value, buf.active, buf.done, buf.boot_value, buf.last_value,
                               c.gamma, c.lam)
        n = int(buf.active.sum())
        one = replace(c, epochs=1)
        t0 = time.perf_counter()
        ppo_update(trainer.policy, trainer.optimizer, buf, adv, ret, one, trainer.shuffle)
        ours = time.perf_counter() - t0
        ref = reference_epoch_s(trainer, n)
        out.update({"epoch_s_ours": round(ours, 3), "epoch_s_reference_nn_conv1d": round(ref, 3),
                    "speedup_vs_reference": round(ref / ours, 2)})
    return out


def interleaved(names: list[str], iterations: int, reference: bool) -> list[dict]:
    """Every config warmed up, then ``iterations`` rounds of one timed iteration per config."""
    trainers = [Trainer(load_train_config(n)) for n in names]
    for tr in trainers:
        tr.train_iteration()
    timings: list[list[tuple[dict, int]]] = [[] for _ in names]
    for _ in range(iterations):
        for tr, out in zip(trainers, timings):
            out.append(timed(tr))
    results = [summarise(n, tr, t, reference) for n, tr, t in zip(names, trainers, timings)]
    for r, t in zip(results, timings):  # per-round ratios to the first config (same moment, same load)
        ratios = [a["samples_per_s"] / b["samples_per_s"] for (a, _), (b, _) in zip(t, timings[0])]
        r["ratio_to_first"] = round(statistics.median(ratios), 2)
    return results


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--configs", nargs="+", default=["paper", "fast"])
    p.add_argument("--iterations", type=int, default=3)
    p.add_argument("--no-reference", action="store_true")
    p.add_argument("--interleave", action="store_true", help="alternate the configs' timed iterations")
    p.add_argument("--threads", type=int, default=min(2, os.cpu_count() or 1))
    p.add_argument("--out", help="also write the JSON here")
    args = p.parse_args()
    torch.set_num_threads(args.threads)
    tune_malloc()
    mm = matmul_gflops()
    if args.interleave:
        results = interleaved(args.configs, args.iterations, not args.no_reference)
    else:
        results = [measure(c, args.iterations, not args.no_reference) for c in args.configs]
    mm_after = matmul_gflops()
    matmul = max(mm, mm_after)
    for r in results:
        r["update_vs_matmul"] = round(r["update_gflops"] / matmul, 3) if r["update_gflops"] == r["update_gflops"] \
            else None
    report = {
        "benchmark": "train_throughput", "torch": torch.__version__, "threads": torch.get_num_threads(),
        "cpu": cpu_name(), "cores": os.cpu_count(),
        "matmul_fp32_gflops": round(matmul, 1), "matmul_fp32_gflops_before_after": [round(mm, 1), round(mm_after, 1)],
        "target_update_vs_matmul": 0.45, "interleaved": args.interleave, "results": results,
    }
    print(json.dumps(report, indent=2))
    if args.out:
        write_json(args.out, report)


if __name__ == "__main__":
    main()
