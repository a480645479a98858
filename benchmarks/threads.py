"""One torch thread against all cores, on an idle and on a loaded machine (the default of ``--threads``).

    python benchmarks/threads.py [--repeats 3] [--out benchmarks/results-threads.json]

Two workloads, each a fresh ``mrtanav`` process so that the thread count is the only difference:
evaluation (``mrtanav eval``: the protocol's wall time from ``results.json``) and training
(``mrtanav train fast``: the median samples/s of its iterations from ``progress.csv``). "Loaded"
runs one busy process per core beside it, as on a shared machine. Thread counts, loads and
repeats are interleaved; medians are reported with the ratio all-cores / 1 thread. Prints JSON.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from sim_throughput import cpu_name  # noqa: E402

BUSY = "import time\nt = time.time()\nwhile time.time() - t < 3600: pass\n"


def _mrtanav(*args: str) -> list[str]:
    return [sys.executable, "-m", "mrtanav.cli", *args]


def run_eval(threads: int, sim_hours: float, envs: int, tmp: Path) -> float:
    out = tmp / f"eval-{threads}-{time.monotonic_ns()}"
    subprocess.run(_mrtanav("eval", "--policy", "pretrained", "--scenario", "paper-test", "--sim-hours",
                            str(sim_hours), "--envs", str(envs), "--out", str(out), "--threads", str(threads),
                            "--quiet"), check=True, capture_output=True, timeout=3600)
    return float(json.loads((out / "results.json").read_text())["wall_s"])


def run_train(threads: int, iterations: int, tmp: Path, envs: int = 32) -> float:
    out = tmp / f"train-{threads}-{time.monotonic_ns()}"
    steps = iterations * envs * 2 * 64  # fast.yaml: envs x 2 robots x 64-step rollouts per iteration
    subprocess.run(_mrtanav("train", "fast", "--out", str(out), "--steps", str(steps), "--threads", str(threads),
                            "--set", f"env.num_envs={envs}", "--quiet"), check=True, capture_output=True, timeout=3600)
    with open(out / "progress.csv", newline="") as fh:
        sps = [float(r["samples_per_s"]) for r in csv.DictReader(fh)]
    return statistics.median(sps[1:] or sps)  # the first iteration includes warm-up


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--sim-hours", type=float, default=0.2, help="evaluation budget per run")
    p.add_argument("--envs", type=int, default=32)
    p.add_argument("--iterations", type=int, default=4, help="training iterations per run")
    p.add_argument("--train-envs", type=int, default=32, help="env.num_envs of the training runs (fast.yaml: 32)")
    p.add_argument("--many", type=int, default=os.cpu_count() or 1, help="the 'all cores' thread count")
    p.add_argument("--loads", nargs="+", default=["idle", "loaded"], choices=("idle", "loaded"))
    p.add_argument("--out", default=None)
    args = p.parse_args()
    counts = sorted({1, args.many})
    times: dict[str, dict[str, dict[int, list[float]]]] = {
        w: {ld: {k: [] for k in counts} for ld in args.loads} for w in ("eval", "train")}
    with tempfile.TemporaryDirectory() as td:
        tmp = Path(td)
        for _ in range(args.repeats):
            for load in args.loads:
                busy = [subprocess.Popen([sys.executable, "-c", BUSY]) for _ in range(os.cpu_count() or 1)] \
                    if load == "loaded" else []
                try:
                    for k in counts:
                        times["eval"][load][k].append(run_eval(k, args.sim_hours, args.envs, tmp))
                        times["train"][load][k].append(run_train(k, args.iterations, tmp, args.train_envs))
                finally:
                    for b in busy:
                        b.kill()
                        b.wait()
    rows = []
    for load in args.loads:
        e = {k: statistics.median(v) for k, v in times["eval"][load].items()}
        t = {k: statistics.median(v) for k, v in times["train"][load].items()}
        rows.append({"load": load, "eval_protocol_s": e, "train_samples_per_s": t,
                     "eval_slowdown_many_vs_1": e[args.many] / e[1], "train_speedup_many_vs_1": t[args.many] / t[1]})
    import torch

    data = {"benchmark": "threads", "cpu": cpu_name(), "cores": os.cpu_count(), "many": args.many,
            "torch": torch.__version__, "repeats": args.repeats, "sim_hours": args.sim_hours, "envs": args.envs,
            "iterations": args.iterations, "train_envs": args.train_envs, "rows": rows,
            "one_thread_fastest": {r["load"]: {"eval": r["eval_slowdown_many_vs_1"] >= 1,
                                               "train": r["train_speedup_many_vs_1"] <= 1} for r in rows},
            "raw": {w: {ld: {str(k): v for k, v in d.items()} for ld, d in x.items()} for w, x in times.items()}}
    text = json.dumps(data, indent=1)
    if args.out:
        Path(args.out).write_text(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
