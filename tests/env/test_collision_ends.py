"""task.collision_ends: robot (a training option): a collision stops only the robot that collided."""

import pytest
import torch

from mrtanav.env.episode import COLLISION
from mrtanav.env.rules import CAT_A, CAT_C
from mrtanav.utils.config import ConfigError
from tests.conftest import fixed_scenario
from tests.tolerance import EPS32, ULPS

FULL, STOP = 16, 8  # as in test_rules.py: class 16 drives 0.04894 m per 0.2 s step, class 8 stands
STEP = 0.26 * 16 / 17 * 0.2


def _env(make_env, starts, goals, mode):
    return make_env(starts, goals, collision_ends=mode)


def test_the_others_go_on_after_a_crash(make_env):
    # robot 0 reaches x = 1.5 + 3 * 0.04894 > 1.63 (the wall's 1.1 R) at step 3; robot 1 parks after
    # 7 steps of 0.04894 m (0.5 m to its goal, radius 0.2), as in test_rules.py
    starts, goals = [(1.5, 0.0, 0.0), (-1.0, 0.5, 0.0)], [(-0.5, 0.5), (-1.0, -1.0)]
    paper = _env(make_env, starts, goals, "episode")
    for _ in range(3):
        _, _, term, _, info = paper.step(torch.tensor([[[FULL, STOP], [FULL, STOP]]]))
    assert bool(term[0]) and info["episode"]["outcome"].item() == COLLISION  # the paper's rule: all stop

    env = _env(make_env, starts, goals, "robot")
    a = torch.tensor([[[FULL, STOP], [FULL, STOP]]])
    for _ in range(3):
        _, r, term, _, info = env.step(a)
    assert info["collision"][0].tolist() == [CAT_A, 0] and info["reward_terms"]["r_col"][0].tolist() == [-15.0, 0.0]
    terms = torch.stack([v[0, 0] for v in info["reward_terms"].values()])
    assert abs(r[0, 0].item() - terms.double().sum().item()) <= ULPS * EPS32 * terms.abs().sum().item()
    assert not bool(term[0]) and info["robot_done"][0].tolist() == [True, False]
    stopped = env.poses[0, 0].clone()
    assert stopped[0].item() == pytest.approx(1.5 + 3 * STEP, abs=1e-4)
    for k in range(4, 8):
        _, r, term, _, info = env.step(a)
        assert info["active"][0].tolist() == [False, True] and r[0, 0].item() == 0.0
        assert bool(term[0]) == (k == 7)
        assert k == 7 or torch.equal(env.poses[0, 0], stopped)  # it stands where it crashed (7: auto-reset)
    ep = info["episode"]
    assert ep["outcome"].item() == COLLISION and ep["category"].item() == CAT_A  # the crash, 4 steps earlier
    assert ep["goal"].tolist() == [[-1, 0]]


def test_a_crashed_robot_is_an_obstacle(make_env):
    # both drive +x; robot 0 crashes into the wall at step 3 and stops at 1.5 + 3 * 0.04894; robot 1,
    # 0.5 m behind, is within 2 R = 0.4 m of it after 3 more steps: an obstacle hit (A), not C
    env = _env(make_env, [(1.5, 0.0, 0.0), (1.0, 0.0, 0.0)], [(-1.5, 1.5), (-1.5, -1.5)], "robot")
    a = torch.tensor([[[FULL, STOP], [FULL, STOP]]])
    cats = []
    for _ in range(6):
        _, _, term, _, info = env.step(a)
        cats.append(info["collision"][0].tolist())
    assert cats == [[0, 0], [0, 0], [CAT_A, 0], [0, 0], [0, 0], [0, CAT_A]]
    assert cats[-1][1] != CAT_C and bool(term[0]) and info["episode"]["category"].item() == CAT_A


def test_snapshot_keeps_who_stopped(make_env):
    env = _env(make_env, [(1.5, 0.0, 0.0), (-1.0, 0.5, 0.0)], [(-0.5, 0.5), (-1.0, -1.0)], "robot")
    a = torch.tensor([[[FULL, STOP], [FULL, STOP]]])
    for _ in range(3):
        env.step(a)
    snap = env.state_dict()
    assert snap["env.crash_cat"][0].tolist() == [CAT_A, 0]
    after = [env.step(a)[1].clone() for _ in range(2)]
    env.load_state_dict(snap)
    assert env.acting[0].tolist() == [False, True]
    assert all(torch.equal(env.step(a)[1], r) for r in after)


def test_paper_scenarios_keep_the_paper_rule_and_bad_values_are_refused():
    assert fixed_scenario([(0, 0, 0)], [(1, 1)]).task.collision_ends == "episode"
    with pytest.raises(ConfigError, match="collision_ends"):
        fixed_scenario([(0, 0, 0)], [(1, 1)], collision_ends="team")
