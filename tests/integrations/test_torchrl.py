"""The TorchRL adapter: TorchRL's own spec checker, and every step against the batched env."""

import pytest
import torch
from tensordict import TensorDict
from torchrl.envs.utils import check_env_specs

from mrtanav.env.config import load_scenario
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.integrations.gymnasium import obs_to_vector
from mrtanav.integrations.torchrl import MRTATorchRLEnv


def test_check_env_specs_passes():
    check_env_specs(MRTATorchRLEnv("paper", num_envs=3, seed=0))
    check_env_specs(MRTATorchRLEnv("scale-4", num_envs=2, seed=1))


def test_steps_match_the_batched_env_and_finished_worlds_restart():
    env = MRTATorchRLEnv("paper", num_envs=3, seed=5)
    # the oracle: the same worlds driven directly, the same arithmetic: equal bit for bit
    twin = BatchedEnv(load_scenario("paper"), 3, seed=5)
    td = env.reset()
    obs, _ = twin.reset(seed=5)
    assert torch.equal(td["agents", "observation"], obs_to_vector(obs, twin.single_observation_space))
    g = torch.Generator().manual_seed(0)
    ends = 0
    for _ in range(250):
        a = torch.randint(0, 17 * 17, (3, 2), generator=g)
        td.set(("agents", "action"), a)
        out, td = env.step_and_maybe_reset(td)
        obs, reward, term, trunc, info = twin.step(torch.stack([a // 17, a % 17], -1))
        nxt = out["next"]
        assert torch.equal(nxt["agents", "reward"][..., 0], reward)
        assert nxt["terminated"][:, 0].tolist() == term.tolist() and nxt["truncated"][:, 0].tolist() == trunc.tolist()
        want = obs_to_vector(obs, twin.single_observation_space)
        if "done_envs" in info:  # the step reports the last observation; the reset hands out the first
            ends += len(info["done_envs"])
            last = want.clone()
            last[info["done_envs"]] = obs_to_vector(info["final_obs"], twin.single_observation_space)
            assert torch.equal(nxt["agents", "observation"], last)
        assert torch.equal(td["agents", "observation"], want)
    assert ends > 0


def test_running_worlds_cannot_be_reset_alone():
    env = MRTATorchRLEnv("paper", num_envs=2, seed=0)
    env.reset()
    with pytest.raises(ValueError, match="only finished worlds"):
        env.reset(TensorDict({"_reset": torch.tensor([[True], [False]])}, batch_size=[2]))
