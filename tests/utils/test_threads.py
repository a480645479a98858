import pytest
import torch

from mrtanav.utils.threads import DEFAULT_THREADS, ENV_VAR, apply_threads, resolve_threads


def test_default_env_var_and_explicit(monkeypatch):
    monkeypatch.delenv(ENV_VAR, raising=False)
    assert resolve_threads(None) == DEFAULT_THREADS == 1
    monkeypatch.setenv(ENV_VAR, "3")
    assert resolve_threads(None) == 3
    assert resolve_threads(2) == 2  # an explicit request wins over the environment


@pytest.mark.parametrize("bad", [0, -1, 2000, True, 1.5])
def test_out_of_range_refused(bad):
    with pytest.raises(ValueError, match=r"--threads must be an integer in \[1, 1024\]"):
        resolve_threads(bad)


def test_bad_env_var_refused_naming_it(monkeypatch):
    monkeypatch.setenv(ENV_VAR, "many")
    with pytest.raises(ValueError, match=ENV_VAR):
        resolve_threads(None)


def test_apply_sets_torch():
    before = torch.get_num_threads()
    try:
        assert apply_threads(2) == 2 and torch.get_num_threads() == 2
        assert apply_threads(1) == 1 and torch.get_num_threads() == 1
    finally:
        torch.set_num_threads(before)
