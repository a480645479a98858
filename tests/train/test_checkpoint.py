"""Checkpoints: round trip, bit-exact resume, refusal of missing / truncated / corrupt files."""

import csv

import pytest
import torch

from mrtanav.policies.io import load_policy
from mrtanav.train.checkpoint import CHECKPOINT_NAME, read_checkpoint
from mrtanav.train.config import load_train_config
from mrtanav.train.run import TrainError, train
from mrtanav.train.trainer import Trainer
from mrtanav.utils.tensorfile import TensorFileError

PER_IT = 8 * 3 * 2  # rollout_steps x envs x robots
SMALL = {"env": {"scenario": "paper", "num_envs": 3},
         "ppo": {"rollout_steps": 8, "epochs": 2, "minibatch_size": 16, "microbatch_size": 8, "lr": 1e-3,
                 "lr_schedule": "linear"},
         "run": {"total_steps": 5 * PER_IT, "checkpoint_every": 2, "seed": 3}}


def _weights(path):
    return load_policy(path).net.state_dict()


def test_round_trip_restores_everything(tmp_path):
    t1 = Trainer(load_train_config(SMALL))
    t1.train_iteration()
    t1.save(tmp_path / "c.safetensors")
    ck = read_checkpoint(tmp_path / "c.safetensors")
    assert ck.counters.iteration == 1 and ck.counters.robot_steps == PER_IT
    assert ck.cfg == t1.cfg.resolved()  # the record holds the resolved scenario
    assert ck.cfg.resolved_scenario["n_robots"] == 2 and ck.cfg.resolved_scenario["task"]["T_max"] == 120.0
    t2 = Trainer(load_train_config(SMALL))
    t2.restore(ck)
    for k, v in t1.policy.net.state_dict().items():
        assert torch.equal(v, t2.policy.net.state_dict()[k])
    s1, s2 = t1.optimizer.state_dict()["state"], t2.optimizer.state_dict()["state"]
    assert all(torch.equal(s1[i][k], s2[i][k]) for i in s1 for k in s1[i])
    e1, e2 = t1.env.state_dict(), t2.env.state_dict()
    assert all(torch.equal(e1[k], e2[k]) for k in e1)
    assert all(torch.equal(t1.obs[k], t2.obs[k]) for k in t1.obs)


CONSTANT = {**SMALL, "ppo": {**SMALL["ppo"], "lr_schedule": "constant"}}


@pytest.mark.slow
def test_resume_is_bit_identical(tmp_path):
    """3 iterations + resume + 2 iterations == 5 uninterrupted iterations (CPU). The lr is constant
    here: a linear schedule spans run.total_steps, so extending a run stretches it."""
    train(CONSTANT, tmp_path / "full", quiet=True, tensorboard=False)
    train(CONSTANT, tmp_path / "split", steps=3 * PER_IT, quiet=True, tensorboard=False)
    assert read_checkpoint(tmp_path / "split" / CHECKPOINT_NAME).counters.iteration == 3
    train(CONSTANT, tmp_path / "split", steps=5 * PER_IT, resume=True, quiet=True, tensorboard=False)
    a, b = _weights(tmp_path / "full" / "policy.safetensors"), _weights(tmp_path / "split" / "policy.safetensors")
    assert all(torch.equal(a[k], b[k]) for k in a)
    def rows(name):
        with open(tmp_path / name / "progress.csv", newline="") as fh:
            return list(csv.DictReader(fh))

    rows_full, rows_split = rows("full"), rows("split")
    assert len(rows_full) == len(rows_split) == 5
    timing = {"wall_time_s", "samples_per_s", "rollout_s", "update_s"}  # everything else must match
    assert [{k: v for k, v in r.items() if k not in timing} for r in rows_full] == \
        [{k: v for k, v in r.items() if k not in timing} for r in rows_split]
    assert {r["policy_loss"] for r in rows_full} != {""}


@pytest.mark.parametrize("damage", ["truncate", "flip", "empty", "garbage"])
def test_damaged_checkpoint_is_refused(tmp_path, damage):
    t = Trainer(load_train_config(SMALL))
    path = tmp_path / "c.safetensors"
    t.save(path)
    blob = bytearray(path.read_bytes())
    if damage == "truncate":
        blob = blob[: len(blob) // 2]
    elif damage == "flip":
        blob[-100] ^= 0xFF
    elif damage == "empty":
        blob = bytearray()
    else:
        blob = bytearray(b"\x80\x04pickle?" * 10)
    path.write_bytes(bytes(blob))
    with pytest.raises(TensorFileError, match="truncated|corrupt"):
        read_checkpoint(path)


def test_missing_and_wrong_kind(tmp_path):
    with pytest.raises(TensorFileError, match="no such file"):
        read_checkpoint(tmp_path / "nope.safetensors")
    t = Trainer(load_train_config(SMALL))
    t.save_policy(tmp_path / "p.safetensors")
    with pytest.raises(TensorFileError, match="not a mrtanav-checkpoint-v3 or mrtanav-checkpoint-v2 or mrtanav-ch"):
        read_checkpoint(tmp_path / "p.safetensors")


def test_resume_refusals(tmp_path):
    with pytest.raises(TrainError, match="no checkpoint at"):
        train(SMALL, tmp_path / "a", resume=True, quiet=True, tensorboard=False)
    train(SMALL, tmp_path / "b", steps=PER_IT, quiet=True, tensorboard=False)
    with pytest.raises(TrainError, match="already holds a training run"):
        train(SMALL, tmp_path / "b", quiet=True, tensorboard=False)
    other = {**SMALL, "ppo": {**SMALL["ppo"], "lr": 5e-4}}
    with pytest.raises(TrainError, match="ppo.lr: checkpoint 0.001 vs given 0.0005"):
        train(other, tmp_path / "b", resume=True, quiet=True, tensorboard=False)
    # --steps below where the run is: said, not a silent run of zero iterations
    with pytest.raises(TrainError, match=f"already at {PER_IT:,} robot-steps, past --steps {PER_IT - 1:,}"):
        train(SMALL, tmp_path / "b", steps=PER_IT - 1, resume=True, quiet=True, tensorboard=False)
    # the run folder's config.yaml edited after the start (it would be ignored): refused, naming the key
    recorded = tmp_path / "b" / "config.yaml"
    original = recorded.read_text()
    assert "num_envs: 3" in original
    recorded.write_text(original.replace("num_envs: 3", "num_envs: 8"))
    with pytest.raises(TrainError, match="config.yaml was changed after the run started .env.num_envs: checkpoint 3 "
                                         "vs config.yaml 8"):
        train(SMALL, tmp_path / "b", steps=2 * PER_IT, resume=True, quiet=True, tensorboard=False)
    recorded.write_text(original)  # restored: the resume goes on
    train(SMALL, tmp_path / "b", steps=2 * PER_IT, resume=True, quiet=True, tensorboard=False)
    (tmp_path / "b" / CHECKPOINT_NAME).write_bytes(b"12345678")
    with pytest.raises(TensorFileError):
        train(SMALL, tmp_path / "b", resume=True, quiet=True, tensorboard=False)


@pytest.mark.slow
def test_interrupt_writes_the_last_finished_iteration(tmp_path, monkeypatch):
    calls = {"n": 0}
    original = Trainer.train_iteration

    def flaky(self, **kwargs):
        calls["n"] += 1
        if calls["n"] == 4:
            raise KeyboardInterrupt
        return original(self, **kwargs)

    monkeypatch.setattr(Trainer, "train_iteration", flaky)
    with pytest.raises(KeyboardInterrupt):
        train(SMALL, tmp_path / "r", quiet=True, tensorboard=False)
    assert read_checkpoint(tmp_path / "r" / CHECKPOINT_NAME).counters.iteration == 3
    monkeypatch.setattr(Trainer, "train_iteration", original)
    # the interrupted run, resumed, ends where an uninterrupted one does (linear lr schedule)
    train(SMALL, tmp_path / "r", resume=True, quiet=True, tensorboard=False)
    train(SMALL, tmp_path / "full", quiet=True, tensorboard=False)
    a, b = _weights(tmp_path / "full" / "policy.safetensors"), _weights(tmp_path / "r" / "policy.safetensors")
    assert all(torch.equal(a[k], b[k]) for k in a)


def test_init_from_starts_with_the_given_weights(tmp_path):
    t = Trainer(load_train_config(SMALL))
    t.train_iteration()
    t.save_policy(tmp_path / "p.safetensors")
    cfg = load_train_config({**SMALL, "run": {**SMALL["run"], "seed": 9, "init_from": str(tmp_path / "p.safetensors")}})
    t2 = Trainer(cfg)
    assert all(torch.equal(v, t2.policy.net.state_dict()[k]) for k, v in t.policy.net.state_dict().items())
    assert not t2.optimizer.state_dict()["state"]  # a fresh optimizer
    with pytest.raises(TrainError, match="--init-from: no such file"):
        train(SMALL, tmp_path / "z", init_from=str(tmp_path / "missing.safetensors"), quiet=True, tensorboard=False)


@pytest.mark.parametrize("signame", ["SIGTERM", "SIGHUP"])
def test_sigterm_and_sighup_are_handled_like_ctrl_c(tmp_path, monkeypatch, signame):
    import os
    import signal

    sig = getattr(signal, signame, None)
    if sig is None:
        pytest.skip(f"a platform without {signame}")
    before = signal.getsignal(sig)
    original = Trainer.train_iteration
    calls = {"n": 0}

    def terminated(self, **kwargs):
        calls["n"] += 1
        if calls["n"] == 3:
            os.kill(os.getpid(), sig)
        return original(self, **kwargs)

    monkeypatch.setattr(Trainer, "train_iteration", terminated)
    with pytest.raises(KeyboardInterrupt):
        train(SMALL, tmp_path / "t", quiet=True, tensorboard=False)
    assert read_checkpoint(tmp_path / "t" / CHECKPOINT_NAME).counters.iteration == 2
    assert signal.getsignal(sig) == before


@pytest.mark.parametrize("when", ["checkpoint", "policy"])
def test_an_interrupt_while_writing_takes_effect_only_after_the_write(tmp_path, monkeypatch, capsys, when):
    """A signal inside a periodic checkpoint write: the write finishes, then the run stops with that
    checkpoint; inside the final policy write: the policy is written and the run ends normally."""
    import os
    import signal

    method = {"checkpoint": "save", "policy": "save_policy"}[when]
    original = getattr(Trainer, method)

    def interrupted(self, path, *args):
        os.kill(os.getpid(), signal.SIGTERM)  # arrives mid-write
        return original(self, path, *args)

    monkeypatch.setattr(Trainer, method, interrupted)
    cfg = {**SMALL, "run": {**SMALL["run"], "checkpoint_every": 1}}
    out = tmp_path / "t"
    if when == "checkpoint":
        with pytest.raises(KeyboardInterrupt):
            train(cfg, out, quiet=True, tensorboard=False)
        assert read_checkpoint(out / CHECKPOINT_NAME).counters.iteration == 1  # whole, and the run stopped there
        assert not (out / "policy.safetensors").exists()
    else:
        t = train(cfg, out, quiet=True, tensorboard=False)
        assert load_policy(out / "policy.safetensors").net.state_dict().keys() == t.policy.net.state_dict().keys()
        assert "further interrupts are ignored" in capsys.readouterr().err
    assert not [p.name for p in out.iterdir() if ".tmp-" in p.name]
