"""The actor-only inference path: same logits as the training forward (within the float32 bound of
tests/tolerance.py), the same decisions beyond near-ties, the same training.

The oracle for the logits is the training forward (both trunks) of the same network; evaluation
decisions and a short training run's checkpoint are compared with the path switched off.
"""

import contextlib
import csv

import pytest
import torch
from safetensors.torch import load_file

from mrtanav.deploy.export import record_observations
from mrtanav.env.config import load_scenario
from mrtanav.eval.periodic import QuickEval
from mrtanav.policies import ActorCriticPolicy, PaperActorCritic
from mrtanav.policies.inference import PaperActor, set_fast_inference
from mrtanav.policies.long import LongPolicy
from mrtanav.policies.registry import make_policy
from mrtanav.train.checkpoint import CHECKPOINT_NAME
from mrtanav.train.run import train
from tests.policies.test_networks import _obs
from tests.tolerance import argmax_agreement, assert_paths_close


@contextlib.contextmanager
def fast(enabled: bool):
    previous = set_fast_inference(enabled)
    try:
        yield
    finally:
        set_fast_inference(previous)


def _perturbed(net, seed=0):
    with torch.no_grad():  # non-zero biases so that every layer's layout is checked
        g = torch.Generator().manual_seed(seed)
        for p in net.parameters():
            p.add_(0.02 * torch.randn(p.shape, generator=g))
    return net


@pytest.mark.parametrize("n,g,beams,width", [(2, 2, 360, 128), (3, 5, 360, 256), (1, 1, 41, 16), (2, 2, 42, 8)])
def test_actor_logits_equal_the_training_forward(n, g, beams, width):
    from mrtanav.policies.networks import NetworkConfig

    net = _perturbed(PaperActorCritic(n, 5, beams, 17, NetworkConfig(laser_width=width), seed=1, n_goals=g))
    gen = torch.Generator().manual_seed(2)
    obs = {"o_l": torch.rand(7, 5, beams, generator=gen), "o_o": torch.rand(7, n - 1, 5 * 2 * g, generator=gen),
           "o_e": torch.rand(7, 5, 2, g, generator=gen), "o_aux": torch.rand(7, 3, generator=gen)}
    with torch.no_grad():
        ref = net(obs)[0]
    assert_paths_close(PaperActor(net)(obs), ref, what="actor-only vs training forward")


def test_cache_follows_in_place_weight_updates():
    """A policy evaluated during training must act with its current weights."""
    net = PaperActorCritic(2, 5, 360, 17, seed=0)
    actor, obs = PaperActor(net), _obs(3)
    before = actor(obs)
    opt = torch.optim.SGD(net.parameters(), lr=0.5)
    logits, value = net(obs)
    (logits.square().sum() + value.sum()).backward()
    opt.step()
    after = actor(obs)
    assert not torch.allclose(before, after)
    with torch.no_grad():
        assert_paths_close(after, net(obs)[0], what="after an optimizer step")
    net.load_state_dict(PaperActorCritic(2, 5, 360, 17, seed=5).state_dict())  # in-place copy
    with torch.no_grad():
        assert_paths_close(actor(obs), net(obs)[0], what="after load_state_dict")


def test_greedy_act_skips_the_value_and_keeps_actions():
    policy = ActorCriticPolicy.build(2, 5, 360, 17, seed=4)
    _perturbed(policy.net)
    obs = {k: v.view(3, 2, *v.shape[1:]) for k, v in _obs(6).items()}
    with fast(True):
        out = policy.act(obs, deterministic=True)
    with fast(False):
        ref = policy.act(obs, deterministic=True)
    assert out.value is None and out.log_prob is None and ref.value is not None
    assert torch.equal(out.actions, ref.actions)


def test_long_mean_action_is_the_forward_mean():
    policy = LongPolicy.build(seed=1)
    g = torch.Generator().manual_seed(0)
    obs = {"o_z": torch.rand(2, 2, 3, 360, generator=g), "o_g": torch.rand(2, 2, 2, generator=g),
           "o_v": torch.rand(2, 2, 2, generator=g)}
    with fast(True):
        out = policy.act(obs)
    with fast(False):
        ref = policy.act(obs)
    assert out.value is None
    assert torch.equal(out.actions, ref.actions) and torch.equal(out.to_env(), ref.to_env())


@pytest.mark.parametrize("spec", ["pretrained", "long-hungarian"])
def test_evaluation_decisions_are_unchanged(spec):
    """On the observations of evaluation episodes, the actor-only path and the training forward
    give the same logits (means) within the float32 bound, and the same argmax wherever the top-two
    margin is clear of it. The two paths are not the same arithmetic, so whole episodes are not
    compared: a near-tie may flip one argmax and the episodes diverge from there (the near-ties are
    counted and printed)."""
    scenario = load_scenario("paper-test")
    policy, _ = make_policy(spec, scenario)
    with fast(False):
        obs = record_observations(policy, scenario, 400, num_envs=8, seed=3)
    shaped = {k: v.unsqueeze(1) for k, v in obs.items()}  # (M, 1, ...): one robot per row
    if spec == "pretrained":
        with torch.no_grad():
            full = policy.net(obs)[0]
        quick = PaperActor(policy.net)(obs)
        assert_paths_close(quick, full, what="logits")
        ties = argmax_agreement(quick, full, what="argmax")
        print(f"{spec}: {ties}")
        with fast(True):
            acts = policy.act(shaped, deterministic=True).actions[:, 0]
        assert torch.equal(acts, quick.argmax(-1))  # act() is the actor-only path's argmax
    else:
        with fast(True):
            quick = policy.act(shaped).actions
        with fast(False):
            full = policy.act(shaped).actions
        assert_paths_close(quick, full, what="mean actions")


@pytest.mark.slow
def test_training_checkpoint_and_quick_evals_are_unchanged(tmp_path):
    """Training samples through the full forward and its quick evaluations act inside
    ``training_forward``: neither the weights, the optimizer state, the environment state nor the
    quick-evaluation rows move (a fresh network's near-tied logits would otherwise flip argmaxes)."""
    cfg = {"env": {"scenario": "paper", "num_envs": 2},
           "ppo": {"rollout_steps": 8, "epochs": 1, "minibatch_size": 16, "microbatch_size": 8, "lr": 1e-3},
           "run": {"total_steps": 3 * 8 * 2 * 2, "checkpoint_every": 1, "seed": 5}}
    rows = {}
    for enabled in (False, True):
        out = tmp_path / str(enabled)
        quick = QuickEval(out, every=1, scenario="paper-random-goals", sim_hours=0.01, num_envs=2, seed=101)
        with fast(enabled):
            train(cfg, out, quiet=True, tensorboard=False, on_iteration=quick)
        with open(out / "quick_eval.csv", newline="") as fh:
            rows[enabled] = [{k: v for k, v in r.items() if not k.endswith("_s")} for r in csv.DictReader(fh)]
    a, b = load_file(tmp_path / "False" / CHECKPOINT_NAME), load_file(tmp_path / "True" / CHECKPOINT_NAME)
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    assert rows[False] == rows[True] and len(rows[True]) == 3
