"""Simulator + env throughput: random actions on the paper scenario (prints JSON).

    python benchmarks/sim_throughput.py [--envs 1 64 1024 4096] [--repeats 5] [--no-compile] [--out FILE]

For each batch size: warm-up steps, then ``repeats`` timed runs of ``steps`` env steps; reports the
median env-steps/s and robot-steps/s of the **default** configuration (what ``train`` and ``eval``
use: ``compile=None``, i.e. compiled from 2^18 readings per scan, eager in cache-sized env blocks
below; ``mrtanav.sim.accel``) and with ``compile=True`` (torch.compile of
the lidar cast; ``--no-compile`` skips these), plus ns per robot-beam to show that the cost grows
linearly with envs x robots x beams. ``startup`` is the time to the first step of a default
1024-env simulator in a fresh process, with an empty and with a filled TorchInductor cache.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import torch

import mrtanav
from mrtanav.utils.files import write_json
from mrtanav.utils.perf import cpu_name, tune_malloc


def measure(num_envs: int, compile_: bool | None, repeats: int, steps: int, seed: int = 0) -> dict:
    """``compile_`` None = the default configuration (compiled by size), True = always compiled."""
    env = mrtanav.make_vec_env("paper", num_envs=num_envs, seed=seed, compile=compile_)
    env.reset()
    g = torch.Generator().manual_seed(seed)
    actions = [torch.randint(0, env.K, (num_envs, env.N, 2), generator=g) for _ in range(16)]
    for i in range(10):
        env.step(actions[i % 16])
    rates = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for i in range(steps):
            env.step(actions[i % 16])
        rates.append(steps / (time.perf_counter() - t0))
    env_steps = statistics.median(rates)
    robot_steps = env_steps * num_envs * env.N
    return {"num_envs": num_envs, "config": "compile=True" if compile_ else "default", "compile": env.sim.compile,
            "env_steps_per_s": round(env_steps, 1),
            "robot_steps_per_s": round(robot_steps),
            "ns_per_robot_beam": round(1e9 / (robot_steps * env.cfg.lidar.beams), 3),
            "runs_robot_steps_per_s": [round(r * num_envs * env.N) for r in rates]}


STARTUP = """
import sys, time, torch, mrtanav
torch.set_num_threads(int(sys.argv[1]))
t0 = time.perf_counter()
env = mrtanav.make_vec_env("paper", num_envs=int(sys.argv[2]), seed=0)
env.reset()
env.step(torch.zeros(env.B, env.N, 2, dtype=torch.long))
print(time.perf_counter() - t0, env.sim.compile)
"""


def startup(num_envs: int, threads: int) -> dict:
    """Seconds from building a default env to its first step done, in fresh processes: with an
    empty TorchInductor cache (the first run on a machine) and again with that cache filled."""
    out = {"num_envs": num_envs}
    with tempfile.TemporaryDirectory() as cache:
        for label in ("cold_cache_s", "warm_cache_s"):
            proc = subprocess.run([sys.executable, "-c", STARTUP, str(threads), str(num_envs)], capture_output=True,
                                  text=True, timeout=600, env={**os.environ, "TORCHINDUCTOR_CACHE_DIR": cache})
            seconds, compiled = proc.stdout.split()
            out[label], out["compiled"] = round(float(seconds), 2), compiled == "True"
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--envs", type=int, nargs="+", default=[1, 64, 1024, 4096])
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--no-compile", action="store_true")
    p.add_argument("--threads", type=int, default=min(2, os.cpu_count() or 1))
    p.add_argument("--startup-envs", type=int, default=1024,
                   help="envs of the start-up measurement (1024: compiled; a few: eager, for smoke runs)")
    p.add_argument("--out", help="also write the JSON here")
    args = p.parse_args()
    torch.set_num_threads(args.threads)
    malloc_tuned = tune_malloc()
    results = []
    for compile_ in ([None] if args.no_compile else [None, True]):
        for b in args.envs:
            steps = max(20, min(400, 20000 // b))
            results.append(measure(b, compile_, args.repeats, steps))
    first = startup(args.startup_envs, args.threads)
    report = {"benchmark": "sim_throughput", "startup": first, "scenario": "paper", "robots_per_env": 2,
              "torch": torch.__version__, "threads": torch.get_num_threads(),
              "cpu": cpu_name(), "malloc_tuned": malloc_tuned,
              "repeats": args.repeats, "results": results}
    print(json.dumps(report, indent=1))
    if args.out:
        write_json(args.out, report)


if __name__ == "__main__":
    main()
