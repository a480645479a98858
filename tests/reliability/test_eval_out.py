"""``mrtanav eval --out``: checked before anything runs, never silently mixed with an earlier run,
and an interrupted evaluation (Ctrl-C, SIGTERM, Ctrl-C twice) still writes its results."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from mrtanav.cli import main
from mrtanav.env.vec_env import BatchedEnv

ROOT = Path(__file__).resolve().parents[2]
QUICK = ["--policy", "nearest-goal", "--scenario", "paper-test", "--sim-hours", "0.005", "--envs", "2", "--quiet"]


@pytest.mark.parametrize("kind", ["file", "parent-file", "empty", "unwritable"])
def test_unusable_out_is_refused_up_front(tmp_path, capsys, monkeypatch, kind):
    (tmp_path / "f").write_text("x")
    target = {"file": tmp_path / "f", "parent-file": tmp_path / "f" / "out", "empty": "",
              "unwritable": tmp_path / "ro"}[kind]
    if kind == "unwritable":  # root ignores file modes, so the write probe is made to fail as a read-only folder does
        real = Path.write_bytes

        def refuse(self, data):
            if self.name.startswith(".write-test-"):
                raise PermissionError(13, "Permission denied")
            return real(self, data)
        monkeypatch.setattr(Path, "write_bytes", refuse)
    stepped = []  # the event that must not happen: an environment stepped before the refusal
    monkeypatch.setattr(BatchedEnv, "step", lambda self, actions: stepped.append(1))
    assert main(["eval", *QUICK[:6], "--sim-hours", "1000", "--out", str(target)]) == 2  # would run for minutes
    err = capsys.readouterr().err
    assert err.startswith("mrtanav: error: --out") and "Traceback" not in err
    assert not stepped and not (tmp_path / "ro" / "results.json").exists()
    if kind == "unwritable":
        assert "cannot write there (Permission denied)" in err


@pytest.mark.slow
def test_non_empty_out_needs_overwrite_and_overwrite_removes_stale_files(tmp_path, capsys):
    out = tmp_path / "ev"
    assert main(["eval", *QUICK, "--out", str(out)]) == 0
    stale = out / "figures" / "fig99_from_an_older_version.png"
    stale.write_bytes(b"old")
    before = json.loads((out / "results.json").read_text())
    capsys.readouterr()
    assert main(["eval", *QUICK, "--seed", "3", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "is not empty" in err and "pass --overwrite" in err
    assert json.loads((out / "results.json").read_text()) == before  # untouched
    assert main(["eval", *QUICK, "--seed", "3", "--out", str(out), "--overwrite"]) == 0
    assert json.loads((out / "results.json").read_text())["seed"] == 3
    assert not stale.exists() and (out / "report.html").exists()


# the child runs the CLI and touches STARTED once its protocol has stepped the environments 20 times
CHILD = """
import sys
from pathlib import Path
from mrtanav.env.vec_env import BatchedEnv
real, steps = BatchedEnv.step, [0]
def step(self, actions):
    steps[0] += 1
    if steps[0] == 20:
        Path(sys.argv[1]).touch()
    return real(self, actions)
BatchedEnv.step = step
from mrtanav.cli import main
from mrtanav.env.vec_env import BatchedEnv
sys.exit(main(sys.argv[2:]))
"""


def _start_eval(tmp_path):
    out, started = tmp_path / "long", tmp_path / "started"
    cmd = [sys.executable, "-c", CHILD, str(started), "eval", "--policy", "random", "--scenario", "paper-test",
           "--sim-hours", "200", "--envs", "2", "--out", str(out)]
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 300  # a hang guard only: the protocol starts within seconds
    while not started.exists() and proc.poll() is None:  # the event: the protocol is running
        assert time.monotonic() < deadline, "hang guard: the evaluation did not start in 300 s"
        time.sleep(0.05)
    return proc, out


@pytest.mark.slow
@pytest.mark.parametrize("signals", [[signal.SIGTERM], [signal.SIGINT, signal.SIGINT]], ids=["sigterm", "ctrl-c-twice"])
def test_interrupted_evaluation_writes_partial_results(tmp_path, signals):
    proc, out = _start_eval(tmp_path)
    assert proc.poll() is None, proc.stderr.read()[-2000:]
    for sig in signals:
        proc.send_signal(sig)
        time.sleep(0.2)
    _, err = proc.communicate(timeout=600)  # a hang guard: seconds when idle
    assert proc.returncode == 130, err[-2000:]
    assert "Traceback" not in err
    res = json.loads((out / "results.json").read_text())
    assert res["interrupted"] is True and (out / "report.html").exists() and (out / "episodes.csv").exists()


def test_bad_policy_with_overwrite_keeps_the_earlier_evaluation(tmp_path, capsys):
    out = tmp_path / "ev"
    assert main(["eval", *QUICK, "--out", str(out)]) == 0
    before = (out / "results.json").read_bytes()
    assert main(["eval", "--policy", "no-such-policy", "--out", str(out), "--overwrite", "--quiet"]) == 2
    assert "no-such-policy" in capsys.readouterr().err
    assert (out / "results.json").read_bytes() == before and (out / "report.html").exists()


# the child pauses inside the writing of its outputs (report.html, after results.json and the logs)
# until the parent has sent its signals and touched GO
CHILD_WRITING = """
import sys, time
from pathlib import Path
import mrtanav.eval.run as run
real = run.write_report
def write_report(*a, **k):
    Path(sys.argv[1]).touch()
    deadline = time.monotonic() + 300  # a hang guard only
    while not Path(sys.argv[2]).exists() and time.monotonic() < deadline:
        time.sleep(0.02)
    return real(*a, **k)
run.write_report = write_report
from mrtanav.cli import main
sys.exit(main(sys.argv[3:]))
"""


@pytest.mark.slow
@pytest.mark.parametrize("signals", [[signal.SIGTERM], [signal.SIGHUP], [signal.SIGINT, signal.SIGINT]],
                         ids=["sigterm", "sighup", "ctrl-c-twice"])
def test_an_interrupt_while_writing_never_cuts_the_writing(tmp_path, signals):
    out, writing, go = tmp_path / "ev", tmp_path / "writing", tmp_path / "go"
    cmd = [sys.executable, "-c", CHILD_WRITING, str(writing), str(go), "eval", *QUICK, "--out", str(out)]
    proc = subprocess.Popen(cmd, cwd=ROOT, env={**os.environ, "OMP_NUM_THREADS": "1"}, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 300  # a hang guard: seconds when idle
    while not writing.exists() and proc.poll() is None:
        assert time.monotonic() < deadline, "hang guard: the evaluation did not reach its writing in 300 s"
        time.sleep(0.02)
    for sig in signals:
        proc.send_signal(sig)
    time.sleep(0.2)  # not a verdict: only lets the signals land before the writing resumes
    go.touch()
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0 and "Traceback" not in err, err[-2000:]
    assert "further interrupts are ignored" in err
    res = json.loads((out / "results.json").read_text())
    assert res["interrupted"] is False and res["episodes"] > 0
    assert (out / "report.html").stat().st_size > 0 and (out / "episodes.csv").exists()
    assert not [p.name for p in out.iterdir() if ".tmp-" in p.name]


@pytest.mark.slow
def test_sighup_during_the_protocol_keeps_the_partial_results(tmp_path):
    proc, out = _start_eval(tmp_path)
    proc.send_signal(signal.SIGHUP)
    _, err = proc.communicate(timeout=600)  # a hang guard: seconds when idle
    assert proc.returncode == 130 and "Traceback" not in err, err[-2000:]
    res = json.loads((out / "results.json").read_text())
    assert res["interrupted"] is True and (out / "report.html").exists()
