import pytest
import torch

from mrtanav.env import MRTAVecEnv, load_scenario

torch.set_num_threads(1)  # a fixed small thread count, as `make test` sets (docs/threads.md)


def fixed_scenario(starts, goals, **overrides):
    """A paper-arena scenario with hand-placed starts and goals and noise-free lidar."""
    data = {
        "name": "test", "n_robots": len(starts),
        "starts": {"mode": "fixed", "poses": [list(p) for p in starts]},
        "goals": {"mode": "fixed", "positions": [list(g) for g in goals]},
        "lidar": {"noise_std": 0.0},
    }
    return load_scenario(data, **overrides)


@pytest.fixture
def make_env():
    def _make(starts, goals, num_envs=1, seed=0, **overrides):
        auto_reset = overrides.pop("auto_reset", True)
        env = MRTAVecEnv(fixed_scenario(starts, goals, **overrides), num_envs=num_envs, seed=seed,
                         auto_reset=auto_reset)
        env.reset()
        return env
    return _make


def idx_for(value: float, K: int = 17) -> int:
    """Class index whose Eq. 3-4 value is nearest to ``value``."""
    vals = [(2 * a + 1) / K - 1 for a in range(K)]
    return min(range(K), key=lambda a: abs(vals[a] - value))


def const_actions(env, lin: int, ang: int) -> torch.Tensor:
    a = torch.empty(env.B, env.N, 2, dtype=torch.long)
    a[..., 0], a[..., 1] = lin, ang
    return a
