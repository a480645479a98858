"""The action shield (mrtanav.policies.shield): the simulator is the oracle for every claim."""

from __future__ import annotations

import math

import pytest
import torch

import mrtanav
from mrtanav.env.config import load_scenario
from mrtanav.env.rules import CAT_A, CAT_B
from mrtanav.policies.registry import make_policy
from mrtanav.policies.shield import ShieldCore, or_fold
from mrtanav.policies.shield_policy import ShieldedPolicy
from mrtanav.policies.shield_robots import locate
from mrtanav.policies.shield_tables import pack_bits, unpack_bits
from mrtanav.policies.spec import split_shield as split_spec
from mrtanav.sim.world import Simulator

K = 17
STOP = 8 * K + 8
FULL_AHEAD = 16 * K + 8  # v = 16/17 of v_scale (0.2447 m/s), w = 0


def test_bits_round_trip_and_fold() -> None:
    g = torch.Generator().manual_seed(0)
    bits = torch.rand(6, 7, K * K, generator=g) < 0.1
    words = pack_bits(bits)
    assert torch.equal(unpack_bits(words, K * K), bits)
    assert torch.equal(unpack_bits(or_fold(words), K * K), bits.any(1))


def test_spec_suffix() -> None:
    assert split_spec("any-n+shield") == ("any-n", True)
    assert split_spec("any-n") == ("any-n", False)
    policy, about = make_policy("nearest-goal+shield", load_scenario("paper-test"))
    assert isinstance(policy, ShieldedPolicy) and policy.name == "nearest-goal+shield" and "shield" in about


def _wall_scan(core: ShieldCore, d_ahead: float) -> torch.Tensor:
    """An observation of one robot facing a wall ``d_ahead`` m in front of its centre (no other return)."""
    ang = torch.arange(core.beams) * (2 * math.pi / core.beams)
    cos = torch.cos(ang)
    r = torch.where(cos > 0.05, (d_ahead + core.offset) / cos.clamp_min(1e-6), torch.tensor(3.5)).clamp(max=3.5)
    o_l = (r / core.lidar_norm).view(1, 1, 1, -1).expand(1, 1, 5, -1)
    return {"o_l": o_l, "o_aux": torch.zeros(1, 1, 3)}


def test_hand_checked_wall_distances() -> None:
    """Full speed ahead for 0.2 s covers 0.2 x 0.2447 = 0.0489 m; the wall clearance is 0.22 (1.1 R)
    + 0.02 margin + 2 x 0.01 noise = 0.26 m, plus at most 0.019 m of grid and sampling slack."""
    core = ShieldCore(load_scenario("paper-test"))
    assert core.clearance[0] == pytest.approx(0.26)
    travel = 0.2 * 0.26 * 16 / 17
    far = core.allowed(_wall_scan(core, travel + 0.26 + 0.025))[0]
    near = core.allowed(_wall_scan(core, travel + 0.26 - 0.002))[0]
    assert far[FULL_AHEAD] and not near[FULL_AHEAD]
    assert near[STOP] and near[0 * K + 8]  # stop and full reverse stay admissible
    boxed = core.allowed(_wall_scan(core, 0.23))[0]  # already inside the margin: only reversing or stop
    assert boxed[STOP] and not boxed[9 * K + 8]


def _random_states(n: int, seed: int) -> tuple[Simulator, torch.Tensor]:
    """``n`` one-robot worlds: the paper's arena with 6 random cylinders each, the robot at a random
    pose at least 0.24 m (1.1 R + 0.02) from every surface."""
    scen = load_scenario("paper-test", lidar_noise_std=0.0)
    g = torch.Generator().manual_seed(seed)
    sim = Simulator(n, 1, scen.robot, scen.lidar, scen.geometry, max_circles=6, compile=False)
    centres = torch.rand(n, 6, 2, generator=g) * 3.2 - 1.6
    circles = torch.cat((centres, 0.1 + 0.15 * torch.rand(n, 6, 1, generator=g)), -1)
    sim.set_circles(torch.ones(n, dtype=torch.bool), circles, torch.ones(n, 6, dtype=torch.bool))
    yaw = (torch.rand(n, 1, 1, generator=g) * 2 - 1) * math.pi
    poses = torch.cat((torch.rand(n, 1, 2, generator=g) * 3.6 - 1.8, yaw), -1)
    sim.reset_envs(torch.ones(n, dtype=torch.bool), poses)
    keep = sim.surface_distance()[:, 0] > 0.24
    return sim, keep


def _step_and_check(sim: Simulator, scen, actions: torch.Tensor) -> torch.Tensor:
    """Step every world by its class actions (n, 2) for one period, in four quarters; True where the
    robot came within 1.1 R of a surface (Category A) at any quarter."""
    v = ((2 * actions[:, 0] + 1) / K - 1) * scen.robot.v_scale
    w = ((2 * actions[:, 1] + 1) / K - 1) * scen.robot.w_scale
    hit = torch.zeros(actions.shape[0], dtype=torch.bool)
    for _ in range(4):
        sim.step(v.view(-1, 1), w.view(-1, 1), scen.task.dt / 4)
        hit |= sim.surface_distance()[:, 0] < scen.task.wall_factor * scen.task.R
    return hit


def test_property_random_static_worlds_and_counter_example() -> None:
    """4096 seeded random states: a random admissible class never reaches 1.1 R of a surface when the
    simulator steps it; random unshielded classes in the same states do (the oracle can fail)."""
    scen = load_scenario("paper-test", lidar_noise_std=0.0)
    core = ShieldCore(scen)
    sim, keep = _random_states(4096, seed=3)
    start = sim.state_dict()
    scan = sim.scan()  # (n, 1, R), no noise
    obs = {"o_l": (scan / core.lidar_norm).unsqueeze(2), "o_aux": torch.zeros(scan.shape[0], 1, 3)}
    allowed = core.allowed(obs)
    g = torch.Generator().manual_seed(4)
    score = torch.rand(allowed.shape, generator=g).masked_fill(~allowed, -1.0)
    score[:, STOP] = -0.5  # prefer any admissible move over stopping
    k = score.argmax(-1)
    shielded = _step_and_check(sim, scen, torch.stack((k // K, k % K), -1))
    assert int(keep.sum()) > 2000
    assert not bool((shielded & keep).any())
    assert float((k[keep] != STOP).float().mean()) > 0.9  # it moved, it did not just stop
    sim.load_state_dict(start)
    masked_k = torch.rand(allowed.shape, generator=g).masked_fill(allowed, -1.0).argmax(-1)
    has_masked = ~allowed.all(-1)
    unshielded = _step_and_check(sim, scen, torch.stack((masked_k // K, masked_k % K), -1))
    assert int((unshielded & keep & has_masked).sum()) >= 10  # masked classes that do collide


@pytest.mark.parametrize(("scenario", "escape"), [("clutter-4", 0.0), ("dense-8", 0.01),
                                                  pytest.param("clutter-4-realistic", 0.0, marks=pytest.mark.slow)])
def test_closed_loop_random_policy_no_static_collisions(scenario: str, escape: float) -> None:
    """Random classes behind the shield in the simulator itself for 24 worlds x N robots x 120 steps
    (11,520 decisions at N = 4), under noise, and with latency, acceleration limits and dropouts;
    with ``escape`` > 0 (classes may close in on a robot by 1 cm per decision, down to the
    collision distance) among 8 robots that park next to each other: no Category A or B
    collision; unshielded, the same policy has many."""
    from mrtanav.policies.builtins import load_baseline_config

    scen = load_scenario(scenario)
    settings = load_baseline_config({"shield": {"escape": escape}})
    counts = {}
    for shield in (False, True):
        policy, _ = make_policy("random+shield" if shield else "random", scen, seed=0, baselines=settings)
        env = mrtanav.make_vec_env(scenario, num_envs=24, seed=1)
        obs, _ = env.reset(seed=1)
        cats = torch.zeros(4, dtype=torch.long)
        for _ in range(120):
            obs, _, _, _, info = env.step(policy.act(obs).to_env())
            cats += torch.bincount(info["collision"].flatten(), minlength=4)
        counts[shield] = cats
    assert int(counts[True][CAT_A] + counts[True][CAT_B]) == 0
    assert int(counts[False][CAT_A]) > 20


def test_robot_i_does_not_read_robot_j() -> None:
    """Perturbing robot j's own inputs (its scan, previous action, goal frames) leaves robot i's
    mask and shielded action unchanged, for the learned any-N policy on dense-8."""
    scen = load_scenario("dense-8")
    policy, _ = make_policy("any-n+shield", scen, seed=0)
    env = mrtanav.make_vec_env("dense-8", num_envs=4, seed=2)
    obs, _ = env.reset(seed=2)
    for _ in range(5):
        obs, *_ = env.step(policy.act(obs).to_env())
    base_mask = policy.allowed(obs).view(4, 8, -1)
    base = policy.act(obs).actions
    j = 3
    bad = {k: v.clone() for k, v in obs.items()}
    g = torch.Generator().manual_seed(0)
    bad["o_l"][:, j] = torch.rand(bad["o_l"][:, j].shape, generator=g) * 0.1  # everything next to j
    bad["o_aux"][:, j, 1:] = torch.rand(4, 2, generator=g) * 2 - 1
    bad["o_e"][:, j] = torch.rand(bad["o_e"][:, j].shape, generator=g)
    mask = policy.allowed(bad).view(4, 8, -1)
    acts = policy.act(bad).actions
    others = [i for i in range(8) if i != j]
    assert torch.equal(mask[:, others], base_mask[:, others])
    assert torch.equal(acts[:, others], base[:, others])
    assert not torch.equal(mask[:, j], base_mask[:, j])  # j's own mask did read j's inputs


def test_continuous_policy_gets_admissible_values() -> None:
    """A navigation (continuous) command is replaced by the nearest admissible class's (v, w)."""
    scen = load_scenario("paper-test")
    core = ShieldCore(scen)

    class Ahead:
        name, n_goals_input = "ahead", 1
        task = mrtanav.policies.base.TaskSpec("navigation")

        def act(self, obs, deterministic=True):
            b, n = obs["o_z"].shape[:2]
            return mrtanav.policies.base.PolicyOutput(actions=torch.tensor([1.0, 0.0]).expand(b, n, 2).clone())

    policy = ShieldedPolicy(Ahead(), scen)
    obs = _wall_scan(core, 0.27)
    nav = {"o_z": obs["o_l"][:, :, -3:] - 0.5, "o_v": torch.zeros(1, 1, 2)}
    out = policy.act(nav).to_env()[0, 0]
    assert out.dtype == torch.float32 and float(out[0]) <= 1.0 / 17 + 1e-6  # no longer full ahead
    assert bool(policy.last_vetoed[0, 0])


def _frames(pose: torch.Tensor, goals: torch.Tensor) -> torch.Tensor:
    """Normalised goal frame (2, G) of a robot at ``pose`` (x, y, yaw) (the mrta task's o_e row)."""
    rel = goals - pose[:2]
    head = torch.atan2(rel[:, 1], rel[:, 0]) - pose[2]
    head = torch.atan2(torch.sin(head), torch.cos(head))
    return torch.stack((rel.norm(dim=-1) / 3.5355, head / math.pi))


def _two_robots(other: tuple[float, float, float], goals: list[tuple[float, float]]) -> dict[str, torch.Tensor]:
    """Robot i at the origin facing +x with an empty scan, robot j at ``other``, both standing still
    (q = 5 identical frames): the observation of robot i."""
    g = torch.tensor(goals)
    e = _frames(torch.zeros(3), g).view(1, 1, 1, 2, -1).expand(1, 1, 5, 2, -1)
    o = _frames(torch.tensor(other), g).view(1, 1, 1, 1, 2, -1).expand(1, 1, 1, 5, 2, -1)
    return {"o_e": e, "o_o": o, "o_l": torch.ones(1, 1, 5, 360), "o_aux": torch.zeros(1, 1, 3)}


def test_locate_other_robots_exactly() -> None:
    """The goal frames place every other robot at its simulator pose (to float32 rounding) on dense-8."""
    env = mrtanav.make_vec_env("dense-8", num_envs=2, seed=1)
    obs, _ = env.reset(seed=1)
    x, y, parked = locate(obs, 3.5355, math.pi, 0.2, 0.005)
    poses = env.sim.poses
    rel = poses[:, None, :, :2] - poses[:, :, None, :2]  # (B, i, j, 2) world offsets j - i
    c, s = torch.cos(poses[..., 2]).unsqueeze(-1), torch.sin(poses[..., 2]).unsqueeze(-1)
    tx, ty = c * rel[..., 0] + s * rel[..., 1], -s * rel[..., 0] + c * rel[..., 1]  # in i's frame
    idx = env.sim.other_idx  # (N, N-1)
    true_x = torch.stack([tx[:, i, idx[i]] for i in range(8)], 1).reshape(16, 7)
    true_y = torch.stack([ty[:, i, idx[i]] for i in range(8)], 1).reshape(16, 7)
    assert torch.allclose(x, true_x, atol=1e-5) and torch.allclose(y, true_y, atol=1e-5)
    assert not bool(parked.any())  # nobody stands on a goal at the start


def test_escape_floors_by_hand() -> None:
    """Walls: wall_factor R + noise_k sigma = 0.2 + 2 x 0.01; robots 0 without ``escape``, else the
    collision distance 2 R = 0.4 m (+ the pose-noise term, 0 here; a housing return + 0.104 m)."""
    from mrtanav.policies.shield import escape_floors
    from mrtanav.policies.shield_tables import ShieldConfig

    scen = load_scenario("dense-8")
    lid = scen.lidar
    assert scen.task.R == 0.2 and scen.realism.pose_noise_std == 0.0 and scen.realism.yaw_noise_std == 0.0
    wall = 0.2 * scen.task.wall_factor + 2.0 * lid.noise_std
    assert escape_floors(scen, ShieldConfig()) == pytest.approx((wall, 0.0, 0.0, 0.0))
    housing = 0.4 + lid.robot_scan_offset + lid.robot_scan_radius + 2.0 * lid.noise_std
    assert escape_floors(scen, ShieldConfig(escape=0.01)) == pytest.approx((wall, housing, 0.4, 0.4))


def test_escape_closes_in_on_parked_robots_never_into_them() -> None:
    """``nearest-goal`` sends several robots of dense-8 to the same goals, so they drive up to robots
    parked there. The simulator's own distances: without ``escape`` a moving robot never comes
    inside the parked clearance (0.42 m); with escape 1 cm it does (it may pass sideways), yet never
    within the collision distance 0.4 m, and no Category B collision happens."""
    from mrtanav.policies.builtins import load_baseline_config

    scen = load_scenario("dense-8")
    eye = torch.eye(8, dtype=torch.bool)
    seen = {}
    for escape in (0.0, 0.01):
        policy, _ = make_policy("nearest-goal+shield", scen, seed=0,
                                baselines=load_baseline_config({"shield": {"escape": escape}}))
        env = mrtanav.make_vec_env("dense-8", num_envs=16, seed=1)
        obs, _ = env.reset(seed=1)
        cat_b, closest, inside = 0, math.inf, 0
        for _ in range(200):
            obs, _, _, _, info = env.step(policy.act(obs).to_env())
            cat_b += int((info["collision"] == CAT_B).sum())
            parked = env.parked_goal >= 0
            pairs = (~parked).unsqueeze(-1) & parked.unsqueeze(1) & ~eye  # (B, moving i, parked j)
            d = env.sim.robot_distances()[pairs]
            if d.numel():
                closest, inside = min(closest, float(d.min())), inside + int((d < 0.42).sum())
        seen[escape] = (cat_b, closest, inside)
    assert seen[0.0][0] == 0 and seen[0.0][2] == 0 and seen[0.0][1] >= 0.42
    assert seen[0.01][0] == 0 and seen[0.01][2] > 100 and seen[0.01][1] > 0.4


def test_parked_robot_next_to_a_goal_and_escape() -> None:
    """A robot parked 0.6 m ahead no longer blocks driving on (the housing rule kept 0.57 m from its
    returns); at 0.43 m closing in is masked, backing away and turning in place are not."""
    core = ShieldCore(load_scenario("dense-8"))
    goals = [(0.7, 0.0), (-1.0, 1.0), (0.0, -1.5)]
    far = core.allowed(_two_robots((0.65, 0.0, 3.0), goals))[0]
    assert far[FULL_AHEAD]
    near = core.allowed(_two_robots((0.43, 0.0, 3.0), goals))[0]
    assert not near[FULL_AHEAD] and near[0 * K + 8] and near[8 * K + 16] and near[STOP]


def test_masked_first_choice_drives_rather_than_stops() -> None:
    """``select: moving`` keeps an admissible first choice, else takes the most probable admissible
    class that drives, and stops only when nothing else is admissible; ``nearest`` goes to the
    admissible class nearest in (v, w)."""
    from mrtanav.policies.shield_policy import choose

    log_p = torch.full((3, K * K), -10.0)
    log_p[:, FULL_AHEAD], log_p[:, STOP], log_p[:, 12 * K + 2] = -0.1, -1.0, -5.0
    allowed = torch.ones(3, K * K, dtype=torch.bool)
    allowed[1:, FULL_AHEAD] = False
    allowed[2] = False
    allowed[2, STOP] = allowed[2, 8 * K + 3] = True
    first = log_p.argmax(-1)
    log_p = log_p.masked_fill(~allowed, -1e9)  # as masked_log_probs leaves it
    assert choose(first, log_p, allowed, K, "moving").tolist() == [FULL_AHEAD, 12 * K + 2, 8 * K + 3]
    assert choose(first, log_p, allowed, K, "probable").tolist() == [FULL_AHEAD, STOP, STOP]
    assert int(choose(first, log_p, allowed, K, "nearest")[1]) in (15 * K + 8, 16 * K + 7, 16 * K + 9)


def test_sample_select_keeps_admissible_first_choice_and_draws_only_admissible() -> None:
    """``select: sample``: an admissible first choice is kept; a vetoed one is replaced by a draw from
    the masked joint, never a masked class, with frequencies exp(log_p) (a binomial bound), and
    the same generator seed gives the same draws."""
    from mrtanav.policies.shield_policy import choose

    m = 4000
    log_p = torch.full((m, K * K), -1e9)
    log_p[:, STOP], log_p[:, 12 * K + 2], log_p[:, 8 * K + 3] = math.log(0.5), math.log(0.3), math.log(0.2)
    allowed = log_p > -1e8
    first = torch.full((m,), FULL_AHEAD)  # vetoed everywhere but row 0
    allowed[0, FULL_AHEAD] = True
    k = choose(first, log_p, allowed, K, "sample", torch.Generator().manual_seed(3))
    assert int(k[0]) == FULL_AHEAD
    rest = k[1:]
    assert bool(allowed[1:].gather(-1, rest.unsqueeze(-1)).all())
    for cls, p in ((STOP, 0.5), (12 * K + 2, 0.3), (8 * K + 3, 0.2)):
        freq = float((rest == cls).double().mean())
        assert abs(freq - p) < 5 * math.sqrt(p * (1 - p) / (m - 1))
    again = choose(first, log_p, allowed, K, "sample", torch.Generator().manual_seed(3))
    assert torch.equal(k, again)


def test_baseline_config_shield_section_reaches_the_shield() -> None:
    """``--baseline-config``'s ``shield`` section sets the shield of every ``+shield`` policy, and the
    description names the setting that differs from the default; an unknown key is refused."""
    from mrtanav.policies.builtins import load_baseline_config
    from mrtanav.utils.config import ConfigError

    cfg = load_baseline_config({"shield": {"select": "sample", "margin": 0.03}})
    policy, about = make_policy("nearest-goal+shield", load_scenario("paper-test"), baselines=cfg)
    assert policy.core.cfg.select == "sample" and policy.core.cfg.margin == 0.03
    assert "select sample" in about and "margin 0.03" in about
    with pytest.raises(ConfigError, match="shield.selekt"):
        load_baseline_config({"shield": {"selekt": "sample"}})


def test_project_classes_by_hand():
    """K = 3: a class is kept where admissible, else the admissible class nearest in normalised
    (v, w) (grid -2/3, 0, 2/3)."""
    from mrtanav.policies.shield_policy import project_classes

    K = 3
    allowed = torch.zeros(3, K * K, dtype=torch.bool)
    allowed[0, 2 * K + 2] = True  # only (2, 2)
    allowed[1, [0 * K + 1, 2 * K + 2]] = True  # (0, 1) and (2, 2)
    allowed[2, :] = True
    classes = torch.tensor([[0, 0], [1, 1], [1, 0]])
    got = project_classes(classes, allowed, K)
    # row 0: the only admissible; row 1: (1, 1) -> (0, 1) at distance 2/3 beats (2, 2) at 2/3 sqrt(2);
    # row 2: admissible, kept
    assert got.tolist() == [[2, 2], [0, 1], [1, 0]] and got.dtype == classes.dtype
