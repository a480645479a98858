"""Per-robot decision cost of the distilled student against team size, N = 4 .. 128 (prints JSON).

    python benchmarks/decision_scale.py [--policy FILE] [--sizes 4 8 16 32 64 128] [--robots 128]
                                        [--rounds 7] [--calls 20] [--out FILE]

Issue 36's target: the per-robot decision cost at N = 128 within 1.5x of N = 4. A decision is the
greedy actor path (``FastPolicy.act(obs, deterministic=True)``'s logits) of the student in
``--policy`` (default: the distillation's chosen student, ``docs/results/distil/weights/leg21``),
on observations recorded from ``scale-N`` after a few steps. Every call decides ``--robots``
robots (``robots / N`` worlds of ``scale-N``), so the batch is the same at every N and only the
team size changes; one thread; rounds interleaved over N and over the ways of deciding, each the
median of ``calls`` calls; reported: the median over rounds in us per robot, and the ratio to the
smallest N. The ways of deciding (``variants``):

* ``robot`` (the target's): each robot computes its own decision from its own observation, as on
  a robot: the assignment share (``fast_network.assign``) is robot i's own Sinkhorn over every
  robot and goal it observes, O(N G) per sweep. The rows are handed over with the robots of each
  world out of order, so the evaluation's once-per-world shortcut does not apply;
* ``world``: the evaluation's shortcut (whole worlds in order: the share computed once per world
  and read by each of its robots, ``fast_network.world_distances``): not available on a robot;
* ``robot-local``: as ``robot`` with ``assign_view: local`` (the share of the local view's robots
  over its goals, a fixed size at any N), the same weights: the cost of that design, not a policy
  that was trained or evaluated.

The local view itself still reads the full observation (every other robot's distance to every goal,
O(N G) numbers per robot) to rank goals and robots; the network after it sees a fixed number of
each.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time
from dataclasses import replace
from pathlib import Path

import torch

from mrtanav.env.config import load_scenario
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.fast_policy import FastPolicy
from mrtanav.policies.io import load_policy

ROOT = Path(__file__).resolve().parent.parent
STUDENT = ROOT / "docs" / "results" / "distil" / "weights" / "leg21" / "policy.safetensors"
VARIANTS = ("robot", "world", "robot-local")


def observations(n: int, robots: int, steps: int = 3) -> dict[str, torch.Tensor]:
    """Flat observations (M, ...) of ``robots / n`` worlds of scale-N after ``steps`` random steps."""
    scen = load_scenario(f"scale-{n}")
    envs = max(1, robots // n)
    env = BatchedEnv(scen, envs, seed=0)
    obs, _ = env.reset(seed=0)
    gen = torch.Generator().manual_seed(0)
    for _ in range(steps):
        obs, *_ = env.step(torch.randint(0, 17, (envs, n, 2), generator=gen))
    return {k: v.flatten(0, 1) for k, v in obs.items()}


def out_of_order(obs: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """The same robot observations, rolled by one row: no world's robots are in order any more."""
    return {k: v.roll(1, 0).contiguous() for k, v in obs.items()}


def time_call(policy: FastPolicy, obs: dict[str, torch.Tensor], calls: int) -> float:
    """Median seconds of one greedy decision of every robot in ``obs``."""
    out = []
    with torch.inference_mode():
        for _ in range(calls):
            t = time.perf_counter()
            policy.actor.logits(obs).argmax(-1)
            out.append(time.perf_counter() - t)
    return statistics.median(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", default=str(STUDENT), help="a fast student's policy file")
    ap.add_argument("--sizes", nargs="+", type=int, default=[4, 8, 16, 32, 64, 128])
    ap.add_argument("--robots", type=int, default=128, help="robots decided per call at every N")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--calls", type=int, default=20)
    ap.add_argument("--out", default=None, help="also write the JSON here")
    args = ap.parse_args()
    torch.set_num_threads(1)
    policy = load_policy(args.policy)
    if not isinstance(policy, FastPolicy):
        raise SystemExit(f"--policy {args.policy}: a {type(policy).__name__}, not the fast student")
    trained = policy.net.cfg
    views = {"robot": trained, "world": trained, "robot-local": replace(trained, assign_view="local")}
    obs = {n: observations(n, args.robots) for n in args.sizes}
    given = {"robot": {n: out_of_order(o) for n, o in obs.items()}, "world": obs}
    given["robot-local"] = given["robot"]
    runs: dict[str, dict[int, list[float]]] = {v: {n: [] for n in args.sizes} for v in VARIANTS}
    for r in range(args.rounds + 1):  # the first round warms up
        for v in VARIANTS:
            policy.net.cfg = views[v]
            for n in args.sizes:
                t = time_call(policy, given[v][n], args.calls if r else 3)
                if r:
                    runs[v][n].append(1e6 * t / given[v][n]["o_e"].shape[0])
    policy.net.cfg = trained

    def rows(v: str) -> list[dict]:
        base = statistics.median(runs[v][args.sizes[0]])
        return [{"n_robots": n, "robots_per_call": obs[n]["o_e"].shape[0],
                 "us_per_robot": round(statistics.median(runs[v][n]), 2),
                 "rounds_us": [round(x, 2) for x in runs[v][n]],
                 "ratio_to_smallest": round(statistics.median(runs[v][n]) / base, 3)} for n in args.sizes]

    variants = {v: rows(v) for v in VARIANTS}
    net = {k: getattr(trained, k) for k in ("width", "hidden", "k_goals", "k_robots", "goal_rank", "assign",
                                            "assign_view")}
    out = {"benchmark": "decision_scale", "threads": 1, "torch": torch.__version__,
           "cpu": platform.processor() or platform.machine(), "policy": Path(args.policy).name
           if not Path(args.policy).is_relative_to(ROOT) else str(Path(args.policy).relative_to(ROOT)),
           "load_average": [round(x, 2) for x in os.getloadavg()], "network": net,
           "target": f"N = {args.sizes[-1]} within 1.5x of N = {args.sizes[0]}",
           "rows": variants["robot"], "variants": variants,
           "met": variants["robot"][-1]["ratio_to_smallest"] <= 1.5,
           "met_by_variant": {v: r[-1]["ratio_to_smallest"] <= 1.5 for v, r in variants.items()}}
    text = json.dumps(out, indent=2)
    print(text)
    if args.out:
        from mrtanav.utils.files import write_text

        write_text(args.out, text + "\n")


if __name__ == "__main__":
    main()
