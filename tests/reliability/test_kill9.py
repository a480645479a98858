"""kill -9 at random moments (one of them inside a checkpoint write): every restart resumes, and
the end result is bitwise that of an uninterrupted run, with the last checkpoint always intact and
no temporary file left behind."""

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import torch
import yaml

from mrtanav.policies.io import load_policy
from mrtanav.train.checkpoint import CHECKPOINT_NAME, read_checkpoint
from mrtanav.train.run import train

ROOT = Path(__file__).resolve().parents[2]
CFG = {"env": {"scenario": "paper", "num_envs": 2},
       "ppo": {"rollout_steps": 16, "epochs": 2, "minibatch_size": 32, "microbatch_size": 16, "lr": 1e-3},
       "run": {"total_steps": 16 * 2 * 2 * 24, "checkpoint_every": 1, "seed": 11, "threads": 1}}
# the child trains through the CLI; with SLOW_WRITE set, every checkpoint write pauses between writing its
# temporary file and renaming it, so that a kill can land inside the write
CHILD = """
import os, sys, time
import mrtanav.utils.tensorfile as tf
if os.environ.get("SLOW_WRITE"):
    real = tf.os.replace
    def slow(src, dst):
        time.sleep(1.5)
        real(src, dst)
    tf.os.replace = slow
from mrtanav.cli import main
sys.exit(main(sys.argv[1:]))
"""


def _launch(cfg, out, slow):
    args = [sys.executable, "-c", CHILD, "train", str(cfg), "--out", str(out), "--quiet"]
    if (out / CHECKPOINT_NAME).exists():
        args.append("--resume")
    env = {**os.environ, "OMP_NUM_THREADS": "1", **({"SLOW_WRITE": "1"} if slow else {})}
    return subprocess.Popen(args, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def test_kill9_campaign_resumes_bitwise(tmp_path):
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text(yaml.safe_dump(CFG))
    train(CFG, tmp_path / "reference", quiet=True, tensorboard=False)
    out = tmp_path / "killed"
    rng = random.Random(3)
    kills, inside_write, last_iteration = 0, False, 0
    for _attempt in range(12):
        slow = not inside_write and kills >= 1  # the second kill targets a checkpoint write
        proc = _launch(cfg, out, slow)
        t0 = time.perf_counter()
        if kills < 4:
            if slow:  # wait for the temporary checkpoint file, then kill inside the write
                while time.perf_counter() - t0 < 120 and not list(out.glob(f".{CHECKPOINT_NAME}.tmp-*")):
                    time.sleep(0.02)
                inside_write = bool(list(out.glob(f".{CHECKPOINT_NAME}.tmp-*")))
            else:
                time.sleep(rng.uniform(3.0, 6.0))  # start-up takes a few seconds: some kills land before a checkpoint
            if proc.poll() is None:
                proc.send_signal(signal.SIGKILL)
                proc.wait(timeout=60)
                kills += 1
                if (out / CHECKPOINT_NAME).exists():  # the previous checkpoint is intact and never goes back
                    it = read_checkpoint(out / CHECKPOINT_NAME).counters.iteration
                    assert it >= last_iteration
                    last_iteration = it
                continue
        _, err = proc.communicate(timeout=600)
        assert proc.returncode == 0, err[-2000:]
        break
    assert kills >= 3 and inside_write
    assert not list(out.glob(".*.tmp-*"))
    a = load_policy(tmp_path / "reference" / "policy.safetensors").net.state_dict()
    b = load_policy(out / "policy.safetensors").net.state_dict()
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert read_checkpoint(out / CHECKPOINT_NAME).counters.iteration == 24
