"""Per-robot decision cost of the fast student against team size, N = 4 .. 128 (prints JSON).

    python benchmarks/decision_scale.py [--sizes 4 8 16 32 64 128] [--robots 128] [--rounds 7]
                                        [--calls 20] [--out FILE]

Issue 36's target: the per-robot decision cost at N = 128 within 1.5x of N = 4. A decision is
``FastPolicy.act(obs, deterministic=True)`` (the greedy actor path a robot or an evaluation runs)
of the issue's student network (``fast_network`` of the distillation legs: goal tokens 64 wide,
trunk 128, the local view of the 8 nearest goals, free ones first, and 7 nearest robots), on
observations recorded from ``scale-N`` after a few steps. Every call decides ``--robots`` robots
(``robots / N`` worlds of ``scale-N``), so the batch is the same at every N and only the team size
changes; one thread; rounds interleaved over N, each the median of ``calls`` calls; reported:
the median over rounds in us per robot, and the ratio to the smallest N. The local view reads the
full observation (every other robot's distance to every goal, O(N G) numbers per robot) to rank
goals and robots; the network after it sees a fixed number of each.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time

import torch

from mrtanav.env.config import load_scenario
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.fast_network import FastNetworkConfig
from mrtanav.policies.fast_policy import FastPolicy

STUDENT = FastNetworkConfig(width=64, hidden=128, k_goals=8, k_robots=7, goal_rank="free_first")


def observations(n: int, robots: int, steps: int = 3) -> dict[str, torch.Tensor]:
    scen = load_scenario(f"scale-{n}")
    envs = max(1, robots // n)
    env = BatchedEnv(scen, envs, seed=0)
    obs, _ = env.reset(seed=0)
    gen = torch.Generator().manual_seed(0)
    for _ in range(steps):
        obs, *_ = env.step(torch.randint(0, 17, (envs, n, 2), generator=gen))
    return obs


def time_call(policy: FastPolicy, obs: dict[str, torch.Tensor], calls: int) -> float:
    """Median seconds of one ``act`` call."""
    out = []
    with torch.inference_mode():
        for _ in range(calls):
            t = time.perf_counter()
            policy.act(obs, deterministic=True)
            out.append(time.perf_counter() - t)
    return statistics.median(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", nargs="+", type=int, default=[4, 8, 16, 32, 64, 128])
    ap.add_argument("--robots", type=int, default=128, help="robots decided per call at every N")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--calls", type=int, default=20)
    ap.add_argument("--out", default=None, help="also write the JSON here")
    args = ap.parse_args()
    torch.set_num_threads(1)
    policy = FastPolicy.build_fast(5, 360, 17, STUDENT, seed=0)
    obs = {n: observations(n, args.robots) for n in args.sizes}
    for n in args.sizes:  # warm-up
        time_call(policy, obs[n], 3)
    runs: dict[int, list[float]] = {n: [] for n in args.sizes}
    for _ in range(args.rounds):
        for n in args.sizes:
            robots = obs[n]["o_e"].shape[0] * n
            runs[n].append(1e6 * time_call(policy, obs[n], args.calls) / robots)
    base = statistics.median(runs[args.sizes[0]])
    rows = [{"n_robots": n, "robots_per_call": obs[n]["o_e"].shape[0] * n,
             "us_per_robot": round(statistics.median(runs[n]), 2), "rounds_us": [round(x, 2) for x in runs[n]],
             "ratio_to_smallest": round(statistics.median(runs[n]) / base, 3)} for n in args.sizes]
    last = rows[-1]
    out = {"benchmark": "decision_scale", "threads": 1, "torch": torch.__version__,
           "cpu": platform.processor() or platform.machine(), "network": {k: getattr(STUDENT, k) for k in
                                                                           ("width", "hidden", "k_goals", "k_robots",
                                                                            "goal_rank")},
           "target": f"N = {last['n_robots']} within 1.5x of N = {args.sizes[0]}", "rows": rows,
           "met": last["ratio_to_smallest"] <= 1.5}
    text = json.dumps(out, indent=2)
    print(text)
    if args.out:
        from mrtanav.utils.files import write_text

        write_text(args.out, text + "\n")


if __name__ == "__main__":
    main()
