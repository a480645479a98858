"""kill -9 at chosen points of a training run: after checkpoint k is written, inside a checkpoint
write (its temporary file written, not yet renamed), and at a seeded random rollout step. Every
restart resumes, and the end result is bitwise that of an uninterrupted run, with the last
checkpoint always intact and no temporary file left behind.

The kills are events, not timings: the child process runs the CLI with hooks that SIGKILL it at
the chosen point (the kernel ends it as it would for ``kill -9`` from outside: no handler, no
clean-up), so the campaign is the same on a fast machine and a slow one. Wall clocks serve only as
hang guards, far above the measured time of one launch (seconds).
"""

import os
import random
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import torch
import yaml

from mrtanav.policies.io import load_policy
from mrtanav.train.checkpoint import CHECKPOINT_NAME, read_checkpoint
from mrtanav.train.run import train

ROOT = Path(__file__).resolve().parents[2]
ITERATIONS = 24
ROLLOUT = 16
CFG = {"env": {"scenario": "paper", "num_envs": 2},
       "ppo": {"rollout_steps": ROLLOUT, "epochs": 2, "minibatch_size": 32, "microbatch_size": 16, "lr": 1e-3},
       "run": {"total_steps": ROLLOUT * 2 * 2 * ITERATIONS, "checkpoint_every": 1, "seed": 11, "threads": 1}}
# The child trains through the CLI. KILL_AFTER_CHECKPOINT=k: SIGKILL right after its k-th checkpoint
# is renamed into place; KILL_IN_WRITE=k: SIGKILL inside its k-th checkpoint write, after the temporary
# file is complete and before the rename; KILL_AT_STEP=s: SIGKILL at its s-th environment step.
CHILD = """
import os, signal, sys
import mrtanav.utils.tensorfile as tf
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.train.checkpoint import CHECKPOINT_NAME

def die():
    os.kill(os.getpid(), signal.SIGKILL)

after, inside, at = (int(os.environ.get(k, 0)) for k in ("KILL_AFTER_CHECKPOINT", "KILL_IN_WRITE", "KILL_AT_STEP"))
writes = [0]
real_replace = tf.os.replace
def replace(src, dst):
    if str(dst).endswith(CHECKPOINT_NAME):
        writes[0] += 1
        if writes[0] == inside:
            die()
    real_replace(src, dst)
    if str(dst).endswith(CHECKPOINT_NAME) and writes[0] == after:
        die()
tf.os.replace = replace

steps = [0]
real_step = BatchedEnv.step
def step(self, actions):
    steps[0] += 1
    if steps[0] == at:
        die()
    return real_step(self, actions)
BatchedEnv.step = step

from mrtanav.cli import main
sys.exit(main(sys.argv[1:]))
"""
HANG_GUARD_S = 600  # one launch takes a few seconds


def _run(cfg: Path, out: Path, **kill: int) -> subprocess.CompletedProcess:
    args = [sys.executable, "-c", CHILD, "train", str(cfg), "--out", str(out), "--quiet"]
    if (out / CHECKPOINT_NAME).exists():
        args.append("--resume")
    env = {**os.environ, "OMP_NUM_THREADS": "1", **{k.upper(): str(v) for k, v in kill.items()}}
    return subprocess.run(args, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                          timeout=HANG_GUARD_S)


def _iteration(out: Path) -> int:
    return read_checkpoint(out / CHECKPOINT_NAME).counters.iteration


@pytest.mark.slow
def test_kill9_campaign_resumes_bitwise(tmp_path):
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text(yaml.safe_dump(CFG))
    train(CFG, tmp_path / "reference", quiet=True, tensorboard=False)
    out = tmp_path / "killed"
    rng = random.Random(3)
    step = rng.randint(ROLLOUT + 1, 5 * ROLLOUT)  # inside a rollout after a checkpoint, before the next
    history = []
    for kill in ({"kill_after_checkpoint": 3}, {"kill_in_write": 2}, {"kill_at_step": step}):
        proc = _run(cfg, out, **kill)
        assert proc.returncode == -signal.SIGKILL, (kill, proc.returncode, proc.stderr[-2000:])
        history.append(_iteration(out))  # the checkpoint in place is intact (its checksum is read)
        if "kill_in_write" in kill:  # the kill really landed inside the write
            assert list(out.glob(f".{CHECKPOINT_NAME}.tmp-*")), "no temporary file: the kill missed the write"
    # after 3 checkpoints; the kill inside the 2nd write of the resumed run keeps the 1st of it (4);
    # the kill at a rollout step lands before the launch's 2nd checkpoint (step <= 5 rollouts)
    assert history[0] == 3 and history[1] == 4 and 4 <= history[2] < 4 + 5, history
    proc = _run(cfg, out)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert not list(out.glob(".*.tmp-*"))  # the killed writer's temporary file was removed
    a = load_policy(tmp_path / "reference" / "policy.safetensors").net.state_dict()
    b = load_policy(out / "policy.safetensors").net.state_dict()
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert _iteration(out) == ITERATIONS
