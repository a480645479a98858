"""compile=None decides by size; a failing torch.compile falls back to eager with one warning."""

import pytest
import torch

import mrtanav.sim.accel as accel
from mrtanav.sim.accel import AUTO_COMPILE_READINGS, CompiledOrEager, resolve_compile
from mrtanav.train.config import load_train_config


def test_auto_compile_threshold():
    assert AUTO_COMPILE_READINGS == 262_144
    assert resolve_compile(None, 1024, 2, 360) is True  # 737,280 readings
    assert resolve_compile(None, 32, 2, 360) is False  # 23,040
    assert resolve_compile(None, 364, 2, 360) is False and resolve_compile(None, 365, 2, 360) is True
    assert resolve_compile(False, 4096, 2, 360) is False and resolve_compile(True, 1, 1, 8) is True
    with pytest.raises(ValueError, match="compile must be true, false or null"):
        resolve_compile("yes", 1, 1, 8)


def test_failed_compile_falls_back_to_eager(monkeypatch, capsys):
    def broken(fn, **kwargs):
        def run(*args):
            raise RuntimeError("no C++ compiler")
        return run

    monkeypatch.setattr(accel.torch, "compile", broken)
    monkeypatch.setattr(accel, "_announced", set())
    f = CompiledOrEager(lambda x: x * 2, "a test function")
    with pytest.warns(RuntimeWarning, match="torch.compile of a test function failed .*no C\\+\\+ compiler"):
        assert torch.equal(f(torch.ones(3)), torch.full((3,), 2.0))
    assert f.compiled is None and torch.equal(f(torch.ones(2)), torch.full((2,), 2.0))  # eager from now on
    assert "compiling a test function" in capsys.readouterr().err  # announced once, before trying


def test_run_records_hold_the_decided_setting():
    small = load_train_config({"env": {"scenario": "paper", "num_envs": 4}})
    big = load_train_config({"env": {"scenario": "paper", "num_envs": 2048}})
    assert small.env.compile is None and small.resolved().env.compile is False
    assert big.resolved().env.compile is True
    assert load_train_config({"env": {"num_envs": 2048, "compile": False}}).resolved().env.compile is False
