"""Run and output folders: one writer at a time, nothing written before the checks pass, a run
killed before its first checkpoint can be restarted, leftovers of interrupted writes removed."""

import csv
import os
import signal
import subprocess
import sys

import pytest
import torch
import yaml
from safetensors import safe_open

from mrtanav.cli import main
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.utils.lock import LOCK_NAME, FolderBusyError, FolderLock

TINY = {"env": {"scenario": "paper", "num_envs": 2},
        "ppo": {"rollout_steps": 8, "epochs": 1, "minibatch_size": 16},
        "run": {"total_steps": 64, "checkpoint_every": 1}}


def _cfg(tmp_path):
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(TINY))
    return str(path)


def test_a_second_writer_is_refused_naming_the_holder(tmp_path, capsys):
    out = tmp_path / "run"
    with FolderLock(out, "train"):
        assert main(["train", _cfg(tmp_path), "--out", str(out), "--quiet"]) == 2
        err = capsys.readouterr().err
        assert f"is in use by process {os.getpid()} (train" in err and "Traceback" not in err
        with pytest.raises(FolderBusyError):
            FolderLock(out, "eval").acquire()
    assert not (out / "progress.csv").exists()  # the refused run wrote nothing
    with FolderLock(out, "eval"):  # released on exit
        pass


def test_a_lock_held_by_a_killed_process_does_not_block(tmp_path):
    out = tmp_path / "run"
    code = ("import sys, time; from mrtanav.utils.lock import FolderLock; "
            f"FolderLock({str(out)!r}, 'train').acquire(); print('held', flush=True); time.sleep(60)")
    holder = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(FolderBusyError, match=f"process {holder.pid}"):
            FolderLock(out, "train").acquire()
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait(timeout=30)
    assert (out / LOCK_NAME).exists()  # the file stays behind, but nothing holds it
    with FolderLock(out, "train"):
        pass


def test_refused_run_leaves_quick_eval_untouched(tmp_path, capsys):
    out = tmp_path / "run"
    cfg = _cfg(tmp_path)
    assert main(["train", cfg, "--out", str(out), "--quiet", "--eval-every", "2", "--eval-hours", "0.005",
                 "--steps", "128"]) == 0
    before = (out / "quick_eval.csv").read_text()
    assert len(before.splitlines()) == 3  # header + iterations 2 and 4
    assert main(["train", cfg, "--out", str(out), "--quiet", "--eval-every", "2"]) == 2  # no --resume
    assert "already holds a training run" in capsys.readouterr().err
    assert (out / "quick_eval.csv").read_text() == before


def test_run_killed_before_its_first_checkpoint_restarts(tmp_path, capsys):
    out = tmp_path / "run"
    out.mkdir()
    (out / "progress.csv").write_text("iteration\n")  # what a kill -9 before the first checkpoint leaves
    (out / "config.yaml").write_text("name: old\n")
    (out / "tb").mkdir()
    cfg = _cfg(tmp_path)
    assert main(["train", cfg, "--out", str(out), "--quiet", "--resume"]) == 2
    err = capsys.readouterr().err
    assert "nothing to resume" in err and "run without --resume" in err
    assert main(["train", cfg, "--out", str(out), "--quiet"]) == 0
    assert "starting it afresh" in capsys.readouterr().err
    rows = list(csv.DictReader(open(out / "progress.csv")))
    assert [int(r["iteration"]) for r in rows] == [1, 2] and (out / "checkpoint.safetensors").exists()


def test_leftover_temp_files_are_removed_on_the_next_start(tmp_path):
    out = tmp_path / "run"
    cfg = _cfg(tmp_path)
    assert main(["train", cfg, "--out", str(out), "--quiet", "--steps", "32"]) == 0
    leak = out / ".checkpoint.safetensors.tmp-999999"
    leak.write_bytes(b"half a checkpoint")
    assert main(["train", cfg, "--out", str(out), "--quiet", "--resume"]) == 0
    assert not leak.exists() and not list(out.glob(".*.tmp-*"))


@pytest.mark.parametrize("kind", ["file", "parent-file", "empty"])
def test_unusable_out_is_refused_before_anything_runs(tmp_path, capsys, monkeypatch, kind):
    target = {"file": tmp_path / "f", "parent-file": tmp_path / "f" / "run", "empty": ""}[kind]
    (tmp_path / "f").write_text("x")
    stepped = []  # the event that must not happen: an environment stepped before the refusal
    monkeypatch.setattr(BatchedEnv, "step", lambda self, actions: stepped.append(1))
    assert main(["train", _cfg(tmp_path), "--out", str(target), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and "Traceback" not in err and not stepped


def test_a_trained_policy_is_never_replaced(tmp_path, capsys):
    """A folder whose checkpoint was deleted but whose policy remains is refused, not restarted."""
    out = tmp_path / "run"
    cfg = _cfg(tmp_path)
    assert main(["train", cfg, "--out", str(out), "--quiet", "--steps", "32"]) == 0
    (out / "checkpoint.safetensors").unlink()
    before = (out / "policy.safetensors").read_bytes()
    assert main(["train", cfg, "--out", str(out), "--quiet"]) == 2
    assert "holds a trained policy" in capsys.readouterr().err
    assert (out / "policy.safetensors").read_bytes() == before


def _tensors(path):
    with safe_open(str(path), "pt") as f:
        return {k: f.get_tensor(k) for k in f.keys()}, f.metadata()


def test_a_complete_checkpoint_always_lets_the_run_finish(tmp_path, capsys):
    """kill -9 inside the final policy write leaves a whole checkpoint at the run's last step and
    no policy (the atomic write never renamed its temp file): ``--resume`` writes the policy, equal to
    the one the uninterrupted run wrote, and says that nothing was left to train."""
    out = tmp_path / "run"
    cfg = _cfg(tmp_path)
    assert main(["train", cfg, "--out", str(out), "--quiet", "--steps", "32"]) == 0
    policy = out / "policy.safetensors"
    whole = _tensors(policy)
    policy.rename(out / f".policy.safetensors.tmp-{os.getpid()}")  # what the killed writer left
    capsys.readouterr()
    assert main(["train", cfg, "--out", str(out), "--quiet", "--steps", "32", "--resume"]) == 0
    assert "nothing to train, writing its final files" in capsys.readouterr().err
    again = _tensors(policy)
    assert again[1] == whole[1] and again[0].keys() == whole[0].keys()  # metadata, tensor names
    assert all(torch.equal(again[0][k], v) for k, v in whole[0].items())  # the same weights, bit for bit
    assert not [p.name for p in out.iterdir() if ".tmp-" in p.name]
