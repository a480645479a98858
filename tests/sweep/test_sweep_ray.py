"""mrtanav sweep end to end on a local Ray instance: 2 settings x 2 seeds with tiny budgets,
interrupted (Ctrl-C) after a few trials, then --resume: finished trials are kept, a trial stopped
mid-way continues from its checkpoint, every trial ends, and sweep-report reads the result."""

import json
import signal
import subprocess
import sys
import time

import pytest
import yaml

from mrtanav.env.config import load_scenario
from mrtanav.utils.config import to_dict

SPEC = {"name": "tiny", "config": "fast", "steps": 128, "seeds": [0, 1],
        "set": {"env.num_envs": 2, "ppo.rollout_steps": 8, "ppo.minibatch_size": 16, "ppo.epochs": 1,
                "run.checkpoint_every": 1},
        "grid": {"ppo.lr": [1.0e-3, 5.0e-4]},
        "resources": {"cpu": 1}, "max_concurrent": 2,
        "score": {"scenario": "paper-random-goals", "sim_hours": 0.005, "every": 4, "num_envs": 2},
        "final": {"scenarios": ["paper-test"], "sim_hours": 0.005, "seeds": [0], "num_envs": 4}}
# hang guards only: the whole test takes about 1 min on an idle 2-core machine and ~5 min at a load
# average of 10; each wait below is 20x its idle time or more
HANG_GUARD_S = 1200


def _sweep(*args: str) -> list[str]:
    return [sys.executable, "-m", "mrtanav.cli", "sweep", *args, "--quiet"]


@pytest.mark.slow
def test_sweep_killed_and_resumed_on_local_ray(tmp_path):
    spec, out = tmp_path / "tiny.yaml", tmp_path / "out"
    # quick and final evaluations on a 6 s-episode copy of paper-random-goals: the trials' evaluations stay tiny
    world = tmp_path / "tiny-world.yaml"
    world.write_text(yaml.safe_dump({**to_dict(load_scenario("paper-random-goals", T_max=6.0)), "name": "tiny-world"}))
    SPEC["score"]["scenario"] = str(world)
    SPEC["final"]["scenarios"] = [str(world)]
    spec.write_text(yaml.safe_dump(SPEC))
    proc = subprocess.Popen(_sweep(str(spec), "--out", str(out)), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    # the event: 2 trials ended (each writes its trial.json when it ends); reaching the deadline fails the test
    deadline = time.monotonic() + HANG_GUARD_S
    while len(list(out.glob("trials/*/trial.json"))) < 2 and proc.poll() is None:
        if time.monotonic() > deadline:
            proc.kill()
            raise AssertionError(f"hang guard: fewer than 2 trials ended in {HANG_GUARD_S} s")
        time.sleep(0.1)
    assert proc.poll() is None, "the sweep ended before the Ctrl-C: " + proc.communicate()[0][-2000:]
    proc.send_signal(signal.SIGINT)  # Ctrl-C
    text = proc.communicate(timeout=HANG_GUARD_S)[0]
    assert proc.returncode != 0 and "--resume" in text, text[-2000:]
    done = {p.parent.name: p.stat().st_mtime_ns for p in out.glob("trials/*/trial.json")}
    assert 2 <= len(done) < 4, f"{len(done)} trials ended before the Ctrl-C"
    midway = {p.parent.parent.name: p.read_bytes().splitlines()[:2] for p in out.glob("trials/*/*/progress.csv")
              if p.parent.parent.name not in done and (p.parent / "checkpoint.safetensors").exists()}

    res = subprocess.run(_sweep(str(spec), "--out", str(out), "--resume"), capture_output=True, text=True,
                         timeout=HANG_GUARD_S)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    assert f"{len(done)} ended earlier, kept" in res.stdout and "sweep: 4 finished" in res.stdout
    assert {p.parent.name: p.stat().st_mtime_ns for p in out.glob("trials/*/trial.json") if p.parent.name in done} \
        == done  # not run again
    for tid, head in midway.items():  # continued from its checkpoint: the rows before the stop are kept
        rows = (out / "trials" / tid / "1-train" / "progress.csv").read_bytes().splitlines()
        assert rows[:2] == head and [r.split(b",")[0] for r in rows[1:]] == [b"1", b"2", b"3", b"4"]
    trial = json.loads((out / "trials" / "s1-seed1" / "trial.json").read_text())
    assert trial["changes"] == {**SPEC["set"], "ppo.lr": 5.0e-4} and trial["seed"] == 1
    assert trial["training"]["robot_steps"] == 128 and "success_rate" in trial["final"][str(world)]["0"]

    rep = subprocess.run([sys.executable, "-m", "mrtanav.cli", "sweep-report", str(out)], capture_output=True,
                         text=True, timeout=HANG_GUARD_S)
    assert rep.returncode == 0 and rep.stdout.count("2 of 2 seeds finished") == 2, rep.stdout + rep.stderr

    spec.write_text(yaml.safe_dump({**SPEC, "max_concurrent": 1}))  # placement may change
    res = subprocess.run(_sweep(str(spec), "--out", str(out), "--resume"), capture_output=True, text=True,
                         timeout=HANG_GUARD_S)
    assert res.returncode == 0 and "4 ended earlier, kept" in res.stdout, res.stdout + res.stderr
    spec.write_text(yaml.safe_dump({**SPEC, "seeds": [0, 1, 2]}))
    res = subprocess.run(_sweep(str(spec), "--out", str(out), "--resume"), capture_output=True, text=True,
                         timeout=HANG_GUARD_S)
    assert res.returncode == 2 and "the spec differs" in res.stderr
