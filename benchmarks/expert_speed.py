"""The expert's speed: real-time factor of 32 worlds at N = 8 and its planning time per step (JSON).

    python benchmarks/expert_speed.py [--scenarios scale-8 clutter-8] [--envs 32] [--steps 300]
                                      [--warmup 20] [--repeats 3] [--out FILE]

For each scenario, ``envs`` worlds run the ``expert`` (mrtanav/policies/expert.py) through the
ordinary policy interface (the mrta task with privileged ``s_*`` keys), auto-reset included, for
``steps`` control periods after ``warmup`` periods. Reported per scenario (medians over
``repeats`` rounds): the real-time factor (simulated seconds of all worlds per wall second,
environment step included; ``cpu_real_time_factor`` the same per second of this process's CPU
time, which a loaded machine changes less) and the expert's own planning time per step (``Expert.label``: fields,
assignment, jam planning, local motion, safety filter), in ms per batched step and us per robot.
The target (issue 33): >= 100x real time for 32 worlds at N = 8, on the 2-core machine, one thread.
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
from mrtanav.policies.expert import ExpertPolicy


def time_row(name: str, envs: int, steps: int, warmup: int, repeats: int) -> dict:
    scen = load_scenario(name)
    rtf, cpu_rtf, plan_ms = [], [], []
    with torch.inference_mode():
        for r in range(repeats):
            policy = ExpertPolicy(scen)
            env = BatchedEnv(scen, num_envs=envs, seed=r, task=policy.task)
            obs, _ = env.reset(seed=r)
            for _ in range(warmup):
                obs, *_ = env.step(policy.act(obs).actions)
            e = policy.expert
            e.plan_seconds, e.plan_calls = 0.0, 0
            t, c = time.perf_counter(), time.process_time()
            for _ in range(steps):
                obs, *_ = env.step(policy.act(obs).actions)
            wall, cpu = time.perf_counter() - t, time.process_time() - c
            rtf.append(envs * steps * scen.task.dt / wall)
            cpu_rtf.append(envs * steps * scen.task.dt / cpu)
            plan_ms.append(1e3 * e.plan_seconds / max(1, e.plan_calls))
    ms = statistics.median(plan_ms)
    return {"scenario": name, "envs": envs, "robots": scen.n_robots, "steps": steps, "repeats": repeats,
            "real_time_factor": round(statistics.median(rtf), 1), "real_time_factor_rounds": [round(x, 1) for x in rtf],
            "cpu_real_time_factor": round(statistics.median(cpu_rtf), 1),
            "plan_ms_per_step": round(ms, 2), "plan_us_per_robot": round(1e3 * ms / (envs * scen.n_robots), 2),
            "plan_ms_rounds": [round(x, 2) for x in plan_ms]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenarios", nargs="+", default=["scale-8", "dense-8", "clutter-8", "warehouse-8"])
    ap.add_argument("--envs", type=int, default=32)
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--warmup", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default=None, help="also write the JSON here")
    args = ap.parse_args()
    torch.set_num_threads(1)
    rows = [time_row(name, args.envs, args.steps, args.warmup, args.repeats) for name in args.scenarios]
    out = {"benchmark": "expert_speed", "threads": 1, "torch": torch.__version__,
           "cpu": platform.processor() or platform.machine(), "target_real_time_factor": 100.0, "rows": rows,
           "met": {r["scenario"]: r["real_time_factor"] >= 100.0 for r in rows if r["robots"] == 8}}
    text = json.dumps(out, indent=2)
    print(text)
    if args.out:
        from mrtanav.utils.files import write_text

        write_text(args.out, text + "\n")


if __name__ == "__main__":
    main()
