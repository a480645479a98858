"""Sizes that cannot fit are refused up front; evaluation memory does not grow with --sim-hours."""

import resource
import tracemalloc

import pytest

import mrtanav
from mrtanav.cli import main
from mrtanav.env.config import load_scenario
from mrtanav.eval.protocol import run_protocol
from mrtanav.policies.scripted import RandomPolicy
from mrtanav.train.config import load_train_config
from mrtanav.train.trainer import Trainer


def test_huge_batches_are_refused_with_the_estimate(capsys):
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB
    with pytest.raises(ValueError, match=r"num_envs 10000000 needs about [\d,.]+ GB of memory .* this machine has"):
        mrtanav.make_vec_env("paper", 10_000_000)
    assert main(["eval", "--policy", "random", "--envs", "10000000", "--sim-hours", "0.01",
                 "--out", "/tmp/never-written-mrtanav"]) == 2
    assert "num_envs 10000000 needs about" in capsys.readouterr().err
    with pytest.raises(ValueError, match="ppo.rollout_steps 1000000 .* needs about"):
        Trainer(load_train_config({"ppo": {"rollout_steps": 1_000_000}}))
    # refused before allocating: the process's peak memory did not grow by anything like the estimate
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - peak < 1024 * 1024


class _StopAfter(RandomPolicy):
    """Acts randomly for a few steps, then is 'interrupted' (as Ctrl-C would)."""

    def __init__(self, calls):
        super().__init__(17, seed=0)
        self.calls = calls

    def act(self, obs, deterministic=True):
        self.calls -= 1
        if self.calls < 0:
            raise KeyboardInterrupt
        return super().act(obs, deterministic)


def test_evaluation_memory_does_not_grow_with_sim_hours():
    scen = load_scenario("paper-test")
    peaks = []
    for hours in (0.01, 1000.0):  # 1000 h over 2 envs used to preallocate 9M steps of poses and terms (~1 GB)
        tracemalloc.start()
        res = run_protocol(_StopAfter(20), scen, hours, num_envs=2, seed=0)
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
        assert res.interrupted
    assert peaks[1] < 50e6 and peaks[1] < 3 * peaks[0] + 5e6
