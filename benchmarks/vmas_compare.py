"""Robot-steps/s of mrtanav (default config) vs VMAS 1.5 on the same arena, interleaved (prints JSON).

    python benchmarks/vmas_compare.py [--envs 1024] [--repeats 5] [--threads 2] [--out FILE]

Ours: ``make_vec_env("paper")`` with random class actions. VMAS: a custom ``BaseScenario`` copying the
paper arena (free interior, 4 ``Line`` walls), robot disc radius, fixed starts, 360-beam ``Lidar`` of
the same range, diff-drive dynamics with our speed limits, dt and substeps; random continuous
actions in range. Each repeat times ours for ``--steps-ours`` steps, then VMAS for ``--steps-vmas``
steps; ratio = median(ours) / median(VMAS) robot-steps/s (also the median of the per-pair ratios).
Needs ``pip install "vmas>=1.5,<1.6"``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from typing import Any

import torch

import mrtanav
from mrtanav.env.config import ScenarioConfig
from mrtanav.utils.files import write_json
from mrtanav.utils.perf import cpu_name, tune_malloc

TARGET = 20.0
INSTALL_HINT = 'vmas_compare.py needs VMAS: pip install "vmas>=1.5,<1.6" (or pip install "mrtanav[bench]")'


def vmas_scenario_class(cfg: ScenarioConfig) -> type:
    """A VMAS ``BaseScenario`` modelled on ``cfg`` (the paper arena); built lazily so vmas stays optional."""
    from vmas.simulator.core import Agent, Landmark, Line, Sphere, World
    from vmas.simulator.dynamics.diff_drive import DiffDrive
    from vmas.simulator.scenario import BaseScenario
    from vmas.simulator.sensors import Lidar

    a, rob, lid = cfg.geometry.arena, cfg.robot, cfg.lidar
    poses = [list(p) for p in cfg.starts.poses]

    class PaperArena(BaseScenario):
        def make_world(self, batch_dim: int, device: torch.device, **kwargs: Any) -> World:
            world = World(batch_dim, device, dt=cfg.task.dt, substeps=rob.substeps)
            for i in range(cfg.n_robots):
                world.add_agent(Agent(
                    name=f"robot_{i}", collide=True, shape=Sphere(radius=rob.body_radius),
                    u_range=[rob.v_max, rob.w_max], dynamics=DiffDrive(world),
                    sensors=[Lidar(world, n_rays=lid.beams, max_range=lid.range_max)]))
            w, h = a.xmax - a.xmin, a.ymax - a.ymin
            self.walls = [(Landmark(name=f"wall_{k}", collide=True, shape=Line(length=ln)), pos, rot)
                          for k, (ln, pos, rot) in enumerate([
                              (w, (0.5 * (a.xmin + a.xmax), a.ymin), 0.0),
                              (w, (0.5 * (a.xmin + a.xmax), a.ymax), 0.0),
                              (h, (a.xmin, 0.5 * (a.ymin + a.ymax)), torch.pi / 2),
                              (h, (a.xmax, 0.5 * (a.ymin + a.ymax)), torch.pi / 2)])]
            for wall, _, _ in self.walls:
                world.add_landmark(wall)
            return world

        def reset_world_at(self, env_index: int | None = None) -> None:
            dev = self.world.device
            for wall, pos, rot in self.walls:
                wall.set_pos(torch.tensor(pos, device=dev), batch_index=env_index)
                wall.set_rot(torch.tensor([rot], device=dev), batch_index=env_index)
            for agent, (x, y, yaw) in zip(self.world.agents, poses):
                agent.set_pos(torch.tensor([x, y], device=dev), batch_index=env_index)
                agent.set_rot(torch.tensor([yaw], device=dev), batch_index=env_index)

        def observation(self, agent: Agent) -> torch.Tensor:
            return torch.cat([agent.sensors[0].measure(), agent.state.pos, agent.state.vel], dim=-1)

        def reward(self, agent: Agent) -> torch.Tensor:
            return torch.zeros(self.world.batch_dim, device=self.world.device)

    return PaperArena


def time_steps(step: Any, actions: list, steps: int) -> float:
    """Env steps/s over ``steps`` calls of ``step``, cycling through pre-drawn ``actions``."""
    t0 = time.perf_counter()
    for i in range(steps):
        step(actions[i % len(actions)])
    return steps / (time.perf_counter() - t0)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--envs", type=int, default=1024)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--steps-ours", type=int, default=100)
    p.add_argument("--steps-vmas", type=int, default=10)
    p.add_argument("--warmup", type=int, default=5, help="untimed steps per simulator before the first repeat")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", help="also write the JSON here (atomically)")
    args = p.parse_args()
    try:
        import vmas
    except ImportError:
        print(INSTALL_HINT, file=sys.stderr)
        sys.exit(2)
    torch.set_num_threads(args.threads)
    malloc_tuned = tune_malloc()
    B, g = args.envs, torch.Generator().manual_seed(args.seed)

    ours = mrtanav.make_vec_env("paper", num_envs=B, seed=args.seed)
    ours.reset()
    N, cfg = ours.N, ours.cfg
    ours_actions = [torch.randint(0, ours.K, (B, N, 2), generator=g) for _ in range(16)]

    venv = vmas.make_env(scenario=vmas_scenario_class(cfg)(), num_envs=B, device="cpu",
                         continuous_actions=True, seed=args.seed)
    venv.reset()
    hi = torch.tensor([cfg.robot.v_max, cfg.robot.w_max])
    vmas_actions = [[(2 * torch.rand(B, 2, generator=g) - 1) * hi for _ in range(N)] for _ in range(16)]

    time_steps(ours.step, ours_actions, max(args.warmup, 10))
    time_steps(venv.step, vmas_actions, args.warmup)
    ours_runs, vmas_runs = [], []
    for _ in range(args.repeats):
        ours_runs.append(time_steps(ours.step, ours_actions, args.steps_ours) * B * N)
        vmas_runs.append(time_steps(venv.step, vmas_actions, args.steps_vmas) * B * N)
    ours_med, vmas_med = statistics.median(ours_runs), statistics.median(vmas_runs)
    ratio = ours_med / vmas_med
    arena = f"[{cfg.geometry.arena.xmin}, {cfg.geometry.arena.xmax}]^2 free interior"
    result = {
        "benchmark": "vmas_compare", "vmas_version": vmas.__version__, "torch": torch.__version__,
        "threads": torch.get_num_threads(), "cpu": cpu_name(),
        "malloc_tuned": malloc_tuned, "envs": B, "robots_per_env": N, "beams": cfg.lidar.beams,
        "repeats": args.repeats, "steps": {"ours": args.steps_ours, "vmas": args.steps_vmas, "warmup": args.warmup},
        "unit": "robot_steps_per_s",
        "ours": {"runs": [round(r) for r in ours_runs], "median": round(ours_med)},
        "vmas": {"runs": [round(r) for r in vmas_runs], "median": round(vmas_med)},
        "ratio": round(ratio, 2),
        "ratio_pairs_median": round(statistics.median(o / v for o, v in zip(ours_runs, vmas_runs)), 2),
        "target": TARGET, "meets_target": ratio >= TARGET,
        "scenario": {
            "ours": f"mrtanav make_vec_env('paper') default config: {N} robots, {arena}, "
                    f"{cfg.lidar.beams}-beam lidar {cfg.lidar.range_max} m, random class actions (K={ours.K})",
            "vmas": f"custom BaseScenario: {N} Sphere agents r={cfg.robot.body_radius} m, DiffDrive (rk4), "
                    f"4 Line walls bounding {arena}, Lidar {cfg.lidar.beams} rays {cfg.lidar.range_max} m, "
                    f"dt={cfg.task.dt} substeps={cfg.robot.substeps}, obs = lidar + pos + vel, zero reward, "
                    "uniform random continuous actions"},
    }
    print(json.dumps(result, indent=1))
    if args.out:
        write_json(args.out, result)


if __name__ == "__main__":
    main()
