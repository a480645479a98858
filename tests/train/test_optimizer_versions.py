"""The trainer's optimizer step is seen by the acting paths' cached weights (fused Adam writes the
parameters in place without bumping their version counters; make_optimizer bumps them)."""

import pytest
import torch

from mrtanav.env.config import load_scenario
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.actor_critic import ActorCriticPolicy
from mrtanav.policies.base import flatten_obs
from mrtanav.policies.fast_policy import FastPolicy
from mrtanav.train.trainer import make_optimizer
from tests.tolerance import assert_paths_close


def _flat_obs():
    env = BatchedEnv(load_scenario("paper"), 4, seed=0)
    obs, _ = env.reset(seed=0)
    return flatten_obs(obs)


@pytest.mark.parametrize("kind", ["fast", "paper"])
def test_acting_after_an_optimizer_step_uses_the_new_weights(kind):
    torch.manual_seed(0)
    policy = (FastPolicy.build_fast(5, 360, 17, seed=0) if kind == "fast"
              else ActorCriticPolicy.build(2, 5, 360, 17, seed=0))
    forward = getattr(policy.net, "actor_logits", lambda o: policy.net(o)[0])
    obs = _flat_obs()
    opt = make_optimizer(policy.net.parameters(), lr=0.05, eps=1e-5)
    before = policy.actor(obs).clone()  # builds the cache
    for _ in range(3):
        logits = forward(obs)
        opt.zero_grad()
        (logits[..., 0] - logits[..., 1]).sum().backward()  # moves the logits visibly
        opt.step()
        after = policy.actor(obs)
        with torch.no_grad():
            want = forward(obs)
        assert_paths_close(want, after, what=f"{kind}: cached actor after a step")
    assert (after - before).abs().max() > 1e-3  # the steps changed the logits
