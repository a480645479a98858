"""GAE (Alg. 1 lines 9-10) against hand-computed values and a plain Python loop."""

import pytest
import torch

from mrtanav.train.ppo import compute_gae
from tests.tolerance import path_errors

R = torch.tensor([1.0, 2.0, 3.0])
V = torch.tensor([0.5, 1.0, 1.5])
G, L = 0.5, 0.5  # gamma, lambda: gamma * lambda = 0.25


def _gae(done=(0, 0, 0), boot=(0.0, 0.0, 0.0), active=(1, 1, 1), last=2.0):
    t = lambda x, dt=torch.float32: torch.tensor(x, dtype=dt).view(3, 1)  # noqa: E731
    adv, ret = compute_gae(t(R.tolist()), t(V.tolist()), t(active, torch.bool), t(done, torch.bool),
                           t(boot), torch.tensor([last]), G, L)
    return adv.view(-1).tolist(), ret.view(-1).tolist()


def test_no_episode_end_bootstraps_the_last_value():
    # delta_2 = 3 + 0.5 * 2 - 1.5 = 2.5; delta_1 = 2 + 0.75 - 1 = 1.75; delta_0 = 1 + 0.5 - 0.5 = 1
    adv, ret = _gae()
    assert adv == pytest.approx([1.0 + 0.25 * (1.75 + 0.25 * 2.5), 1.75 + 0.25 * 2.5, 2.5])
    assert ret == pytest.approx([a + v for a, v in zip(adv, V.tolist())])


def test_terminal_state_has_no_bootstrap_and_cuts_the_trace():
    adv, _ = _gae(done=(0, 1, 0))
    assert adv == pytest.approx([1.0 + 0.25 * 1.0, 2.0 - 1.0, 2.5])


def test_time_limit_truncation_bootstraps_the_final_observation():
    adv, _ = _gae(done=(0, 1, 0), boot=(0.0, 4.0, 0.0))  # V(final obs) = 4
    assert adv == pytest.approx([1.0 + 0.25 * 3.0, 2.0 + 0.5 * 4.0 - 1.0, 2.5])


def test_parked_robot_gap():
    """Robot parks at t=0 (terminal), waits inactive at t=1, starts a new episode at t=2."""
    adv, ret = _gae(done=(1, 0, 0), active=(1, 0, 1))
    assert adv == pytest.approx([1.0 - 0.5, 0.0, 2.5])
    assert ret[1] == 0.0


def _loop_reference(reward, value, active, done, boot, last, gamma, lam):
    """Per robot stream: split into trajectories, plain backward recursion."""
    T, S = reward.shape
    adv = torch.zeros(T, S, dtype=torch.float64)
    for s in range(S):
        nxt_adv, nxt_v = 0.0, float(last[s])
        for t in reversed(range(T)):
            if not active[t, s]:
                nxt_adv, nxt_v = 0.0, float(value[t, s])
                continue
            if done[t, s]:
                delta = float(reward[t, s]) + gamma * float(boot[t, s]) - float(value[t, s])
                a = delta
            else:
                delta = float(reward[t, s]) + gamma * nxt_v - float(value[t, s])
                a = delta + gamma * lam * nxt_adv
            adv[t, s] = a
            nxt_adv, nxt_v = a, float(value[t, s])
    return adv


def test_random_streams_match_a_python_loop():
    g = torch.Generator().manual_seed(0)
    T, S = 40, 6
    reward, value = torch.randn(T, S, generator=g), torch.randn(T, S, generator=g)
    done = torch.rand(T, S, generator=g) < 0.15
    # after a done: with some probability the robot stays parked (inactive) for a few steps
    active = torch.ones(T, S, dtype=torch.bool)
    for s in range(S):
        t = 0
        while t < T:
            if done[t, s] and torch.rand(1, generator=g).item() < 0.5:
                gap = int(torch.randint(1, 4, (1,), generator=g))
                active[t + 1:t + 1 + gap, s] = False
                done[t + 1:t + 1 + gap, s] = False
                t += gap
            t += 1
    boot = torch.where(torch.rand(T, S, generator=g) < 0.5, torch.randn(T, S, generator=g), torch.zeros(T, S))
    boot = boot * done
    last = torch.randn(S, generator=g)
    adv, ret = compute_gae(reward, value, active, done, boot, last, 0.98, 0.92)
    ref = _loop_reference(reward, value, active, done, boot, last, 0.98, 0.92)
    path_errors(ref, gae=adv)  # the float32 recursion against the float64 loop, within the bound
    assert torch.equal(ret, (adv + value) * active)  # the same arithmetic
