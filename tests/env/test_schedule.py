"""Goal schedule rules (Sec. 5.1) and the bundled scenarios' exact tables."""

import math

import pytest
import torch

import mrtanav
from mrtanav.env.config import load_scenario, scenario_names
from mrtanav.env.goals import GoalSchedule


def test_paper_tables_are_the_authors():
    s = load_scenario("paper-test")
    assert len(s.goals.combos) == 43 and s.goals.combos[33] == [17, 13] and s.goals.combos[-1] == [5, 5]
    assert len(load_scenario("paper").goals.combos) == 33 and load_scenario("paper").goals.E_g == 50
    assert s.goals.E_g == 5
    assert s.goals.candidates[0][13] == (-0.3421, 0.957) and s.goals.candidates[1][13] == (0.3469, -0.9859)
    assert s.goals.candidates[0][8] == (0, -1) and s.goals.candidates[1][17] == (-1, 0)
    assert s.starts.poses[0] == pytest.approx((1.529, 0.873, 2 * math.atan2(1000, 1)), abs=1e-6)
    assert s.starts.poses[1] == pytest.approx((-1.392, -0.736, math.pi / 2), abs=1e-6)
    assert s.lidar.robot_scan_radius == 0.055 and s.lidar.robot_scan_offset == 0.049


def test_all_bundled_scenarios_load_and_step():
    for name in scenario_names():
        name = "random-3" if name == "random" else name
        env = mrtanav.make_vec_env(name, num_envs=2, seed=0)
        env.reset()
        env.step(torch.full((2, env.N, 2), 10))
    s2 = load_scenario("stage2")
    assert s2.geometry.circles == [(0.6, 0.6, 0.15), (0.6, -0.6, 0.15), (-0.6, 0.6, 0.15), (-0.6, -0.6, 0.15)]


def test_table_draws_are_uniform_over_combos():
    cfg = load_scenario("paper-test")
    sched = GoalSchedule(cfg, 4300, torch.device("cpu"))
    sched.draw_goals(torch.ones(4300, dtype=torch.bool), torch.Generator().manual_seed(0), None)
    counts = torch.bincount(sched.combo, minlength=43)
    assert counts.min() > 60 and counts.max() < 145  # expected 100 each
    c = sched.combo[0].item()
    i0, i1 = cfg.goals.combos[c]
    want = torch.tensor([cfg.goals.candidates[0][i0], cfg.goals.candidates[1][i1]])
    assert torch.allclose(sched.goals[0], want)


def test_goals_change_on_success_or_after_E_g():
    cfg = load_scenario("paper", E_g=3)
    sched = GoalSchedule(cfg, 2, torch.device("cpu"))
    done = torch.tensor([True, True])
    assert sched.end_episodes(done, torch.tensor([False, True])).tolist() == [False, True]
    assert sched.end_episodes(done, torch.tensor([False, False])).tolist() == [False, False]
    assert sched.end_episodes(done, torch.tensor([False, False])).tolist() == [True, True]


def test_env_keeps_goals_for_E_g_timeouts():
    env = mrtanav.make_vec_env("paper", num_envs=1, seed=0, T_max=0.4, E_g=3)
    env.reset()
    counts = []
    for _ in range(12):
        env.step(torch.full((1, 2, 2), 8))
        counts.append(env.schedule.episodes_with_goals.item())
    assert counts == [0, 1, 1, 2, 2, 0, 0, 1, 1, 2, 2, 0]


@pytest.mark.parametrize("n", [1, 2, 5, 16])
def test_random_scenario_respects_spacing(n):
    env = mrtanav.make_vec_env(f"random-{n}", num_envs=32, seed=n)
    env.reset()
    cfg = env.cfg
    p, g = env.poses[..., :2], env.goals
    assert p.abs().max() <= 1.85 - cfg.starts.wall_clearance + 1e-6
    assert g.abs().max() <= 1.85 - cfg.goals.wall_clearance + 1e-6
    if n > 1:
        d = (p.unsqueeze(1) - p.unsqueeze(2)).norm(dim=-1) + torch.eye(n) * 10
        assert d.min() >= cfg.starts.min_separation - 1e-6
    dg = (p.unsqueeze(2) - g.unsqueeze(1)).norm(dim=-1)
    assert dg.min() >= cfg.goals.min_start_distance - 1e-6


def test_edge_bias_keeps_clearance_and_favours_walls():
    import mrtanav

    def share_near_walls(name):
        env = mrtanav.make_vec_env(name, num_envs=1500, seed=0)
        env.reset()
        g = env.goals.reshape(-1, 2)
        assert g.abs().max() <= 1.85 - 0.27 + 1e-6  # clearance from the walls still holds
        return (g.abs() > 1.45).any(-1).float().mean().item(), (g.abs() > 1.45).all(-1).float().mean().item()

    edge_u, corner_u = share_near_walls("paper-random-goals")
    edge_b, corner_b = share_near_walls("paper-train")
    assert edge_b > 1.5 * edge_u and corner_b > 4 * corner_u
