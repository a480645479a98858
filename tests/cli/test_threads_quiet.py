"""``--threads N`` and ``--quiet`` on every computing command."""

import pytest
import torch
import yaml

from mrtanav.cli import build_parser, main
from tests.cli.test_train_cli import TINY


@pytest.fixture(autouse=True)
def _keep_threads():
    before = torch.get_num_threads()
    yield
    torch.set_num_threads(before)


def test_every_computing_command_has_threads_and_quiet():
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    for name in ("demo", "train", "eval", "compare"):
        opts = {o for a in sub.choices[name]._actions for o in a.option_strings}
        assert {"--threads", "--quiet"} <= opts, name


@pytest.mark.slow
def test_eval_threads_set_and_quiet_is_silent(tmp_path, capsys):
    out = tmp_path / "ev"
    assert main(["eval", "--policy", "nearest-goal", "--sim-hours", "0.005", "--envs", "2", "--out", str(out),
                 "--threads", "2", "--quiet"]) == 0
    assert torch.get_num_threads() == 2
    cap = capsys.readouterr()
    # no bar, no status line: with --quiet only a warning about the budget itself may remain
    assert [x for x in cap.err.splitlines() if not x.startswith("mrtanav: warning: only ")] == []
    assert "started within the 0.005 h budget" in cap.out and "simulated h in all" in cap.out
    assert main(["eval", "--policy", "nearest-goal", "--sim-hours", "0.005", "--envs", "2", "--out",
                 str(tmp_path / "ev2")]) == 0
    err = capsys.readouterr().err
    for phase in ("eval", "figures", "report.html"):  # every phase after the protocol shows itself too
        assert phase in err, phase
    assert torch.get_num_threads() == 1  # the default
    # the documented claim (docs/threads.md): an evaluation does not depend on the thread count
    assert (out / "episodes.csv").read_bytes() == (tmp_path / "ev2" / "episodes.csv").read_bytes()


def test_train_threads_are_recorded_resolved(tmp_path, capsys):
    cfg = tmp_path / "tiny.yaml"
    cfg.write_text(yaml.safe_dump(TINY))
    assert main(["train", str(cfg), "--out", str(tmp_path / "a"), "--threads", "2"]) == 0
    assert yaml.safe_load((tmp_path / "a" / "config.yaml").read_text())["run"]["threads"] == 2
    err = capsys.readouterr().err
    assert "start-up" in err and "train" in err
    assert main(["train", str(cfg), "--out", str(tmp_path / "b"), "--quiet"]) == 0
    assert yaml.safe_load((tmp_path / "b" / "config.yaml").read_text())["run"]["threads"] == 1  # null -> 1
    assert capsys.readouterr().err == ""


def test_bad_threads_refused(capsys):
    with pytest.raises(SystemExit):
        main(["eval", "--policy", "random", "--out", "x", "--threads", "0"])
    assert "--threads must be an integer in [1, 1024], got 0" in capsys.readouterr().err


def test_training_progress_moves_every_rollout_step():
    from mrtanav.train.config import load_train_config
    from mrtanav.train.trainer import Trainer

    trainer = Trainer(load_train_config(TINY))
    calls: list[int] = []
    trainer.train_iteration(on_step=calls.append)
    assert calls == [2 * 2] * 8  # 8 rollout steps of 2 envs x 2 robots


def test_resuming_with_another_thread_count_says_it_is_not_bitwise(tmp_path, capsys):
    """Training's float sums split differently over threads: a resume on another count is allowed,
    and said (docs/threads.md); the same count says nothing."""
    cfg = tmp_path / "tiny.yaml"
    cfg.write_text(yaml.safe_dump(TINY))
    out = tmp_path / "a"
    steps = TINY["run"]["total_steps"]
    assert main(["train", str(cfg), "--out", str(out), "--threads", "1", "--quiet", "--steps", str(steps // 2)]) == 0
    assert main(["train", str(cfg), "--out", str(out), "--threads", "1", "--quiet", "--resume"]) == 0
    assert "thread" not in capsys.readouterr().err
    out2 = tmp_path / "b"
    assert main(["train", str(cfg), "--out", str(out2), "--threads", "1", "--quiet", "--steps", str(steps // 2)]) == 0
    assert main(["train", str(cfg), "--out", str(out2), "--threads", "2", "--quiet", "--resume"]) == 0
    err = capsys.readouterr().err
    assert "trained with 1 thread(s), resumed with 2" in err and "not bitwise" in err
