"""Resuming with a larger budget stretches a decaying learning rate: the run says so, with numbers."""

from mrtanav.train.ppo import learning_rate
from mrtanav.train.run import train

CFG = {"env": {"scenario": "paper", "num_envs": 2},
       "ppo": {"rollout_steps": 8, "epochs": 1, "minibatch_size": 16, "microbatch_size": 8, "lr": 1e-3,
               "lr_schedule": "linear", "lr_final": 1e-4},
       "run": {"total_steps": 2 * 32, "checkpoint_every": 1, "seed": 5}}


def test_a_larger_budget_on_resume_is_announced(tmp_path, capsys):
    train(CFG, tmp_path / "run", quiet=True, tensorboard=False)
    capsys.readouterr()
    trainer = train(CFG, tmp_path / "run", steps=4 * 32, quiet=True, tensorboard=False, resume=True)
    err = capsys.readouterr().err
    ppo = trainer.cfg.ppo
    # iteration 3 of 2 (clamped: lr_final) before; of 4: 1e-3 + (1e-4 - 1e-3) * 2 / 3 now
    want_before, want_after = learning_rate(ppo, 2, 2), learning_rate(ppo, 2, 4)
    assert abs(want_after - (1e-3 - 9e-4 * 2 / 3)) < 1e-15 and abs(want_before - 1e-4) < 1e-15
    assert "with 128 robot-steps instead of 64" in err
    assert f"iteration 3 uses {want_after:.3g} (it would have used {want_before:.3g})" in err
    train(CFG, tmp_path / "same", quiet=True, tensorboard=False)
    capsys.readouterr()
    train(CFG, tmp_path / "same", quiet=True, tensorboard=False, resume=True)  # same budget: nothing said
    assert "instead of" not in capsys.readouterr().err
