"""Cost per robot as the team grows: the simulator and the environment at N = 2, 8 and 32 (prints JSON).

    python benchmarks/scale_throughput.py [--repeats 5] [--steps 10] [--threads 2] [--robots 4096] [--out FILE]

For (N, envs) = (2, 2048), (8, 512) and (32, 128) (``--robots`` = 4,096 robots each) on the ``scale-N`` scenarios,
random actions, the default configuration (``compile=None``). Two figures per setting, from
interleaved runs (medians):

* **simulator**: what the world costs, ``Simulator.step`` (kinematics, contacts) plus
  ``Simulator.scan`` (the lidar against walls and every other robot's housing). The lidar tests
  only the circles and beams that can hit within range (``Lidar.cast_circles_culled``), so the
  cost per robot should stay nearly flat in N; target: N = 32 within 2x of N = 2;
* **environment**: the whole ``BatchedEnv.step``, with the paper's observation, whose o_o holds
  every other robot's q goal frames of every goal: (N - 1) q 2 G numbers per robot, which grows
  as N^2 per robot by definition of the observation (not a simulator cost).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import torch

import mrtanav
from mrtanav.utils.files import write_json
from mrtanav.utils.perf import cpu_name

TEAM_SIZES = (2, 8, 32)
TARGET = 2.0


def _runner(n: int, envs: int, part: str):
    env = mrtanav.make_vec_env(f"scale-{n}", num_envs=envs, seed=0)
    env.reset(seed=0)
    g = torch.Generator().manual_seed(n)
    actions = [torch.randint(0, env.K, (envs, n, 2), generator=g) for _ in range(8)]
    cmds = [(torch.rand(envs, n, generator=g) * 0.26, (torch.rand(envs, n, generator=g) * 2 - 1) * 1.8)
            for _ in range(8)]
    sim = env.sim

    def run(steps: int) -> float:
        t0 = time.perf_counter()
        for i in range(steps):
            if part == "simulator":
                sim.step(*cmds[i % 8], env.dt)
                sim.scan(env.generator)
            else:
                env.step(actions[i % 8])
        return steps * envs * n / (time.perf_counter() - t0)

    run(3)  # warm-up (and the compile, where the default compiles)
    return run, env.sim.compile


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--steps", type=int, default=10)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--robots", type=int, default=4096, help="robots per setting (envs = robots / N)")
    p.add_argument("--out", default=None)
    args = p.parse_args()
    torch.set_num_threads(args.threads)
    settings = tuple((n, max(1, args.robots // n)) for n in TEAM_SIZES)
    results = {}
    for part in ("simulator", "environment"):
        runners = {n: _runner(n, envs, part) for n, envs in settings}
        rates = {n: [] for n, _ in settings}
        for _ in range(args.repeats):  # interleaved: machine noise hits every setting alike
            for n, _ in settings:
                rates[n].append(runners[n][0](args.steps))
        med = {n: statistics.median(r) for n, r in rates.items()}
        rows = [{"N": n, "envs": envs, "compile": runners[n][1], "robot_steps_per_s": round(med[n]),
                 "us_per_robot_step": round(1e6 / med[n], 3),
                 "runs_robot_steps_per_s": [round(r) for r in rates[n]]} for n, envs in settings]
        ratio = rows[-1]["us_per_robot_step"] / rows[0]["us_per_robot_step"]
        results[part] = {"rows": rows, "cost_ratio_32_vs_2": round(ratio, 2)}
    out = {"benchmark": "scale_throughput", "torch": torch.__version__, "cpu": cpu_name(), "threads": args.threads,
           "repeats": args.repeats, "steps": args.steps, "target_simulator_ratio": TARGET,
           "meets_target": results["simulator"]["cost_ratio_32_vs_2"] <= TARGET, **results}
    text = json.dumps(out, indent=1)
    print(text)
    if args.out:
        write_json(args.out, out)


if __name__ == "__main__":
    main()
