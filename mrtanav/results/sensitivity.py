"""Success against actuation latency and lidar noise, for learned policies and ORCA (``tools/sensitivity.py``).

Each point is an evaluation of the world with one real-robot effect changed from the plain world:
``realism.latency_steps`` in 0..3 control periods, or ``lidar.noise_std`` in 0.01..0.05 m (test
seeds, argmax). ORCA reads privileged state, not the lidar, so the lidar noise changes nothing for
it. Each finished point is kept in ``OUT/sensitivity-points/`` (one JSON file per point, named by
its policy, effect, value, seed and budget): a stopped run started again reads those back and runs
only the rest, in ``jobs`` processes (one torch thread each) or in this process.
"""

from __future__ import annotations

import json
import multiprocessing as mp
from pathlib import Path

from mrtanav.env.config import load_scenario
from mrtanav.eval.metrics import compute_metrics
from mrtanav.eval.plots import plt, save_figure
from mrtanav.eval.protocol import run_protocol
from mrtanav.policies.registry import make_policy
from mrtanav.utils.files import write_json

SWEEPS = {"latency_steps": [0, 1, 2, 3], "noise_std": [0.01, 0.02, 0.03, 0.04, 0.05]}
LABELS = {"latency_steps": "actuation latency [control periods of 0.2 s]", "noise_std": "lidar noise std [m]"}


def point(policy: str, world: str, key: str, value: float, sim_hours: float, seed: int) -> dict:
    """One point: ``world`` with ``key`` set to ``value``, ``sim_hours`` of ``policy`` at ``seed``."""
    override = {"latency_steps": int(value)} if key == "latency_steps" else {"lidar_noise_std": float(value)}
    scen = load_scenario(world, **override)
    pol, _ = make_policy(policy, scen, seed=seed)
    res = run_protocol(pol, scen, sim_hours, num_envs=32, seed=seed)
    m = compute_metrics(res.log, scen.robot.v_max, pol.n_goals_input or scen.G, n_boot=1,
                        goal_radius=scen.task.goal_radius)
    return {"policy": policy, "world": world, "key": key, "value": value, "seed": seed,
            "episodes": int(res.log.n_episodes), "success_rate": float(m["success_rate"]),
            "collision_pct": float(m["collision_pct"])}


def cache_path(out: Path, policy: str, world: str, key: str, value: float, sim_hours: float, seed: int) -> Path:
    """Where the point of these arguments is kept under ``out``."""
    name = f"{policy}_{world}_{key}_{value:g}_s{seed}_h{sim_hours:g}"
    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in name)
    return out / "sensitivity-points" / f"{safe}.json"


def _one_thread() -> None:
    import torch

    torch.set_num_threads(1)  # each worker process: two jobs on two cores


def _run_one(job: tuple) -> dict:
    out, args = job
    pt = point(*args)
    path = cache_path(out, *args)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_json(path, pt)  # atomic: a stopped run keeps only whole points
    return pt


def run_points(jobs_args: list[tuple], out: Path, jobs: int = 1) -> list[dict]:
    """Every point of ``jobs_args`` (``point``'s arguments), reading back the finished ones from
    ``out/sensitivity-points`` and running the rest (in ``jobs`` processes when > 1)."""
    if jobs < 1:
        raise ValueError(f"--jobs must be at least 1, got {jobs}")
    done: dict[tuple, dict] = {}
    for a in jobs_args:
        path = cache_path(out, *a)
        if path.is_file():
            done[a] = json.loads(path.read_text(encoding="utf-8"))
    todo = [(out, a) for a in jobs_args if a not in done]
    if jobs > 1 and len(todo) > 1:
        with mp.get_context("spawn").Pool(min(jobs, len(todo)), initializer=_one_thread) as pool:
            for (_, a), pt in zip(todo, pool.imap(_run_one, todo)):
                done[a] = pt
    else:
        for job in todo:
            done[job[1]] = _run_one(job)
    return [done[a] for a in jobs_args]


def figure(points: list[dict], path: Path) -> None:
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, key in zip(axes, SWEEPS):
        for i, pol in enumerate(sorted({p["policy"] for p in points})):
            pts = sorted((p["value"], p["success_rate"]) for p in points if p["policy"] == pol and p["key"] == key)
            ax.plot([x for x, _ in pts], [100 * y for _, y in pts], marker="o", color=f"C{i}", label=pol)
        ax.set_xlabel(LABELS[key])
        ax.set_ylabel("success [%]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"sensitivity on {points[0]['world']}" if points else "sensitivity", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)
