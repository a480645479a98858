"""Success against actuation latency and lidar noise, for learned policies and ORCA (prints JSON).

    python tools/sensitivity.py [--world clutter-4] [--policies any-n hungarian-orca]
                                [--sim-hours 0.5] [--seeds 0] [--out docs/results/worlds] [--jobs 2]

Each point is an evaluation of the world with one real-robot effect changed from the plain world:
``realism.latency_steps`` in 0..3 control periods, or ``lidar.noise_std`` in 0.01..0.05 m (test
seeds, argmax). Writes ``sensitivity.json`` (every point: success, collisions, episodes) and
``sensitivity.png`` (two panels) into ``--out``. ORCA reads privileged state, not the lidar, so
the lidar noise changes nothing for it: the flat line says so.

Each finished point is kept in ``--out/sensitivity-points/`` (one JSON file per point, named by
its policy, effect, value, seed and budget): a stopped run started again reads those back and
runs only the rest. ``--jobs J`` runs the points in J processes (one torch thread each; with one
job the points run in this process at its thread count, as before).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from mrtanav.env.config import load_scenario  # noqa: E402
from mrtanav.eval.metrics import compute_metrics  # noqa: E402
from mrtanav.eval.plots import _save, plt  # noqa: E402
from mrtanav.eval.protocol import run_protocol  # noqa: E402
from mrtanav.policies.registry import make_policy  # noqa: E402
from mrtanav.utils.files import write_json  # noqa: E402

SWEEPS = {"latency_steps": [0, 1, 2, 3], "noise_std": [0.01, 0.02, 0.03, 0.04, 0.05]}
LABELS = {"latency_steps": "actuation latency [control periods of 0.2 s]", "noise_std": "lidar noise std [m]"}


def point(policy: str, world: str, key: str, value: float, sim_hours: float, seed: int) -> dict:
    override = {"latency_steps": int(value)} if key == "latency_steps" else {"lidar_noise_std": float(value)}
    scen = load_scenario(world, **override)
    pol, _ = make_policy(policy, scen, seed=seed)
    res = run_protocol(pol, scen, sim_hours, num_envs=32, seed=seed)
    m = compute_metrics(res.log, scen.robot.v_max, pol.n_goals_input or scen.G, n_boot=1,
                        goal_radius=scen.task.goal_radius)
    return {"policy": policy, "world": world, "key": key, "value": value, "seed": seed,
            "episodes": int(res.log.n_episodes), "success_rate": float(m["success_rate"]),
            "collision_pct": float(m["collision_pct"])}


def _cache(out: Path, policy: str, world: str, key: str, value: float, sim_hours: float, seed: int) -> Path:
    name = f"{policy}_{world}_{key}_{value:g}_s{seed}_h{sim_hours:g}"
    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in name)
    return out / "sensitivity-points" / f"{safe}.json"


def _one_thread() -> None:
    import torch

    torch.set_num_threads(1)  # each worker process: two jobs on two cores


def _run_one(job: tuple) -> dict:
    out, args = job
    pt = point(*args)
    path = _cache(out, *args)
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
        path = _cache(out, *a)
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
    _save(fig, path)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--world", default="clutter-4")
    p.add_argument("--policies", nargs="+", default=["any-n", "hungarian-orca"])
    p.add_argument("--sim-hours", type=float, default=0.5)
    p.add_argument("--seeds", type=int, nargs="+", default=[0])
    p.add_argument("--out", default=str(ROOT / "docs" / "results" / "worlds"))
    p.add_argument("--jobs", type=int, default=1, help="points run in this many processes")
    args = p.parse_args()
    out = Path(args.out)
    points = run_points([(pol, args.world, key, v, args.sim_hours, s) for pol in args.policies
                         for key, values in SWEEPS.items() for v in values for s in args.seeds], out, args.jobs)
    write_json(out / "sensitivity.json", {"world": args.world, "sim_hours_per_point": args.sim_hours,
                                          "seeds": args.seeds, "points": points})
    figure(points, out / "sensitivity.png")
    print(json.dumps({"points": len(points), "out": str(out)}))


if __name__ == "__main__":
    main()
