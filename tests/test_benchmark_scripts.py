"""Every benchmark script runs end to end with tiny settings and writes the JSON its table reads.

Smoke runs only (no timing is asserted: performance targets live in the benchmarks themselves).
"""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests.scripts import load_script

ROOT = Path(__file__).resolve().parent.parent
TINY = {
    "eval_speed": ["--policies", "random", "pretrained", "--sim-hours", "0.01", "--envs", "2", "--repeats", "1"],
    "decision_latency": ["--policies", "pretrained", "--repeats", "1", "--calls", "3"],
    "sim_throughput": ["--envs", "1", "4", "--repeats", "1", "--no-compile", "--startup-envs", "4"],
    "scale_throughput": ["--robots", "64", "--repeats", "1", "--steps", "2", "--threads", "1"],
    "decision_scale": ["--sizes", "4", "16", "--robots", "16", "--rounds", "1", "--calls", "2"],
    "threads": ["--repeats", "1", "--sim-hours", "0.005", "--envs", "2", "--iterations", "1", "--train-envs", "2",
                "--loads", "idle"],
}


def _run(name, args, tmp_path):
    out = tmp_path / f"results-{name}.json"
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / f"{name}.py"), *args, "--out", str(out)],
                          capture_output=True, text=True, timeout=1200, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-2000:]
    data = json.loads(out.read_text())
    assert data == json.loads(proc.stdout) and data["benchmark"] == name
    return data


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(TINY))
def test_benchmark_runs_and_its_table_renders(name, tmp_path):
    data = _run(name, TINY[name], tmp_path)
    tables = load_script("benchmarks/tables.py", "bench_tables")
    render = {"eval_speed": tables.eval_table, "decision_latency": tables.decision_table,
              "sim_throughput": tables.sim_table, "scale_throughput": tables.scale_table,
              "threads": tables.threads_table, "decision_scale": tables.decision_scale_table}[name]
    text = "\n".join(render(data))
    assert text.count("\n|") >= 3  # a header, a rule and at least one row
    if name == "eval_speed":
        pre = next(r for r in data["results"] if r["policy"] == "pretrained")
        assert pre["median_total_s"] >= pre["median_protocol_s"] > 0
        verdict = "**met**" if pre["median_total_s"] <= 10.0 else "**missed**"
        assert f"in all: {verdict}" in text
    if name == "scale_throughput":
        assert [r["N"] for r in data["simulator"]["rows"]] == [2, 8, 32]
        assert [r["envs"] for r in data["environment"]["rows"]] == [32, 8, 2]
        ratio = data["simulator"]["rows"][2]["us_per_robot_step"] / data["simulator"]["rows"][0]["us_per_robot_step"]
        assert data["simulator"]["cost_ratio_32_vs_2"] == pytest.approx(ratio, rel=0.01)
    if name == "threads":
        row = data["rows"][0]
        e, t = row["eval_protocol_s"], row["train_samples_per_s"]
        m = str(data["many"])
        assert row["eval_slowdown_many_vs_1"] == pytest.approx(e[m] / e["1"])  # the ratio of the medians
        assert row["train_speedup_many_vs_1"] == pytest.approx(t[m] / t["1"])
        assert data["one_thread_fastest"]["idle"]["eval"] == (row["eval_slowdown_many_vs_1"] >= 1)
    if name == "decision_scale":
        rows = data["rows"]
        assert [(r["n_robots"], r["robots_per_call"]) for r in rows] == [(4, 16), (16, 16)]
        assert rows[1]["ratio_to_smallest"] == pytest.approx(rows[1]["us_per_robot"] / rows[0]["us_per_robot"],
                                                             rel=0.01)  # both rounded to the printed digits
        assert data["met"] == (rows[1]["ratio_to_smallest"] <= 1.5)
        assert set(data["variants"]) == {"robot", "world", "robot-local"} and data["variants"]["robot"] == rows
        assert data["met_by_variant"] == {v: r[-1]["ratio_to_smallest"] <= 1.5 for v, r in data["variants"].items()}
        assert data["network"]["assign"] == "sinkhorn"  # the distilled student, its share included
    if name == "sim_throughput":
        assert {r["config"] for r in data["results"]} == {"default"}
        assert all(r["compile"] is False for r in data["results"])  # 1 and 4 envs are below the threshold


@pytest.mark.slow
def test_vmas_comparison_refuses_cleanly_without_vmas(tmp_path):
    """Without the optional extra the script names the install command and exits 2 (no traceback)."""
    code = ("import sys, runpy; sys.modules['vmas'] = None; sys.argv = ['vmas_compare.py']; "
            f"runpy.run_path({str(ROOT / 'benchmarks' / 'vmas_compare.py')!r}, run_name='__main__')")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr and "pip install" in proc.stderr
