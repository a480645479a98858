"""The action shield's check per robot decision, 64 robots batched, one thread (prints JSON).

    python benchmarks/shield_speed.py [--repeats 7] [--calls 50] [--out FILE]

Times :meth:`mrtanav.policies.shield.ShieldCore.allowed` (other robots located from the goal
frames -> the near returns only -> one gather of the bit-packed sweep tables -> segmented OR -> the
(64, 289) admissible mask) on observations
recorded from a random-policy run of each scenario (64 robots in all: 8 worlds x 8 robots on
``dense-8``, 16 x 4 on ``clutter-4``; the ``-realistic`` variants use the 17-state tables of the
latency and acceleration limits). Each figure is the median over ``repeats`` rounds of the mean of
``calls`` calls, in microseconds per robot: ``us_per_robot`` wall clock, ``cpu_us_per_robot`` this
process's CPU time (on a shared machine the wall clock also counts the time other jobs held the
core). The target (issue 34): <= 20 us per robot decision.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time

import torch

from mrtanav.env.config import load_scenario
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.scripted import RandomPolicy
from mrtanav.policies.shield import ShieldCore

ROWS = (("dense-8", 8), ("clutter-4", 16), ("dense-8-realistic", 8), ("clutter-4-realistic", 16))


def observations(name: str, envs: int, steps: int = 20) -> dict[str, torch.Tensor]:
    """The observation after ``steps`` random steps (robots spread out, scans realistic)."""
    scen = load_scenario(name)
    env = BatchedEnv(scen, num_envs=envs, seed=0)
    obs, _ = env.reset(seed=0)
    policy = RandomPolicy(scen.task.K, seed=0)
    for _ in range(steps):
        obs, *_ = env.step(policy.act(obs).to_env())
    return obs


def time_row(name: str, envs: int, repeats: int, calls: int) -> dict:
    scen = load_scenario(name)
    t0 = time.perf_counter()
    core = ShieldCore(scen)
    build_s = time.perf_counter() - t0
    obs = observations(name, envs)
    robots = envs * scen.n_robots
    with torch.inference_mode():
        for _ in range(5):
            core.allowed(obs)
        rounds, cpu = [], []
        for _ in range(repeats):
            t, c = time.perf_counter(), time.process_time()
            for _ in range(calls):
                ok = core.allowed(obs)
            rounds.append((time.perf_counter() - t) / calls / robots * 1e6)
            cpu.append((time.process_time() - c) / calls / robots * 1e6)
    return {"scenario": name, "robots": robots, "us_per_robot": round(statistics.median(rounds), 2),
            "cpu_us_per_robot": round(statistics.median(cpu), 2),
            "us_per_robot_rounds": [round(r, 2) for r in rounds], "table_states": core.tables.states,
            "table_mib": round(core.tables.table.numel() * 8 / 2**20, 2), "table_build_s": round(build_s, 2),
            "clearance_m": [round(c, 4) for c in core.clearance],
            "admissible_fraction": round(float(ok.float().mean()), 3)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--calls", type=int, default=50)
    ap.add_argument("--out", default=None, help="also write the JSON here")
    args = ap.parse_args()
    torch.set_num_threads(1)
    rows = [time_row(name, envs, args.repeats, args.calls) for name, envs in ROWS]
    out = {"benchmark": "shield_speed", "threads": 1, "torch": torch.__version__, "cpu": platform.processor()
           or platform.machine(), "target_us_per_robot": 20.0, "rows": rows,
           "met_cpu": all(r["cpu_us_per_robot"] <= 20.0 for r in rows),
           "met_wall": all(r["us_per_robot"] <= 20.0 for r in rows), "load_average": list(os.getloadavg())}
    text = json.dumps(out, indent=2)
    print(text)
    if args.out:
        from mrtanav.utils.files import write_text

        write_text(args.out, text + "\n")


if __name__ == "__main__":
    main()
