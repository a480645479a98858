"""A diverged update never reaches a checkpoint: the run stops naming the iteration and the
tensor, the last finite checkpoint stays, and ``--resume`` finishes from it bit for bit."""

import pytest
import torch
import yaml

from mrtanav.cli import main
from mrtanav.policies.io import load_policy
from mrtanav.train.checkpoint import CHECKPOINT_NAME, NonFiniteStateError, read_checkpoint
from mrtanav.train.run import train

CFG = {"env": {"scenario": "paper", "num_envs": 2},
       "ppo": {"rollout_steps": 8, "epochs": 1, "minibatch_size": 16, "microbatch_size": 8, "lr": 1e-3},
       "run": {"total_steps": 5 * 8 * 2 * 2, "checkpoint_every": 1, "seed": 5}}


def test_adam_eps_zero_is_stopped_before_any_checkpoint(tmp_path, capsys):
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text(yaml.safe_dump({**CFG, "ppo": {**CFG["ppo"], "adam_eps": 0.0}}))
    assert main(["train", str(cfg), "--out", str(tmp_path / "run"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "training diverged at iteration 1 (32 robot-steps)" in err and "NaN or infinite" in err
    assert "Traceback" not in err and not (tmp_path / "run" / CHECKPOINT_NAME).exists()


@pytest.mark.slow
def test_the_last_finite_checkpoint_stays_and_resume_finishes(tmp_path):
    def poison(trainer, row):  # a diverged update at iteration 3
        if trainer.counters.iteration == 3:
            with torch.no_grad():
                next(trainer.policy.net.parameters()).view(-1)[0] = float("nan")

    with pytest.raises(NonFiniteStateError, match=r"iteration 3 \(96 robot-steps\): model/"):
        train(CFG, tmp_path / "run", quiet=True, tensorboard=False, on_iteration=poison)
    assert read_checkpoint(tmp_path / "run" / CHECKPOINT_NAME).counters.iteration == 2
    train(CFG, tmp_path / "run", quiet=True, tensorboard=False, resume=True)
    train(CFG, tmp_path / "reference", quiet=True, tensorboard=False)
    a = load_policy(tmp_path / "run" / "policy.safetensors").net.state_dict()
    b = load_policy(tmp_path / "reference" / "policy.safetensors").net.state_dict()
    assert all(torch.equal(a[k], b[k]) for k in a)
