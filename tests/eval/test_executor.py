"""Executors: in this process or in worker processes, the same rows and episode logs, bit for bit."""

import dataclasses
import json
from dataclasses import replace

import numpy as np
import pytest

from mrtanav.eval.executor import SerialExecutor
from mrtanav.eval.parallel import ProcessExecutor
from mrtanav.eval.settings import EvalSettings
from mrtanav.eval.single import EvalTask
from mrtanav.utils.files import json_safe

TASKS = [EvalTask("nearest-goal", "dense-3", 0), EvalTask("nearest-goal", "dense-3", 1),
         EvalTask("hungarian-orca", "dense-3", 0)]
SETTINGS = EvalSettings(sim_hours=0.004, seeds=(0, 1), num_envs=2, quiet=True)


def _row(r: dict) -> str:
    """A result row without what differs between two runs of the same evaluation (timings, provenance)."""
    return json.dumps(json_safe({k: v for k, v in r.items() if k not in ("wall_s", "provenance")}))


def _same_log(a, b) -> bool:
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            if not np.array_equal(x, y, equal_nan=x.dtype.kind == "f"):
                return False
        elif isinstance(x, list):
            if len(x) != len(y) or not all(np.array_equal(p, q) for p, q in zip(x, y)):
                return False
        elif x != y:
            return False
    return True


@pytest.mark.slow
def test_serial_and_processes_give_the_same_rows(tmp_path):
    serial = SerialExecutor().run(TASKS, replace(SETTINGS, out=tmp_path / "a"), log=lambda _: None)
    said = []
    procs = ProcessExecutor(2).run(TASKS, replace(SETTINGS, out=tmp_path / "b", threads=1), log=said.append)
    assert [r["seed"] for r, _ in procs] == [0, 1, 0] and [r["method"] for r, _ in procs][-1] == "hungarian-orca"
    assert [_row(r) for r, _ in serial] == [_row(r) for r, _ in procs]
    assert all(_same_log(a, b) for (_, a), (_, b) in zip(serial, procs))
    assert sum("dense-3: " in line for line in said) == 3  # each worker's evaluation said once
    assert sorted(p.name for p in (tmp_path / "b" / "runs").glob("*.json")) == [
        "hungarian-orca-seed0.json", "nearest-goal-seed0.json", "nearest-goal-seed1.json"]


def test_serial_reads_finished_runs_back_with_resume(tmp_path):
    settings = replace(SETTINGS, out=tmp_path)
    first = SerialExecutor().run(TASKS[:1], settings, log=lambda _: None)
    said: list[str] = []
    again = SerialExecutor().run(TASKS[:1], replace(settings, resume=True), log=said.append)
    assert said == [f"nearest-goal seed 0: read back from {tmp_path / 'runs'}"]
    assert _row(again[0][0]) == _row(first[0][0]) and _same_log(again[0][1], first[0][1])
    other = replace(settings, resume=True, num_envs=3)  # other settings: the record is not reused
    assert ProcessExecutor(2).pending(TASKS[:1], other) == TASKS[:1]
    assert ProcessExecutor(2).pending(TASKS[:1], replace(settings, resume=True)) == []


def test_executors_refuse_what_they_cannot_do():
    with pytest.raises(ValueError, match="--jobs must be at least 1, got 0"):
        ProcessExecutor(0)
    with pytest.raises(ValueError, match="--jobs needs --out"):
        ProcessExecutor(2).run(TASKS, SETTINGS)
    assert SerialExecutor().run([], SETTINGS) == [] and ProcessExecutor.needs_out and not SerialExecutor.needs_out
