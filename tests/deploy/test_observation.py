"""The deployment observation builder against the simulator, and LaserScan handling by hand."""

import math

import numpy as np
import pytest
import torch

from mrtanav.deploy.observation import ObservationBuilder, Scan, scan_to_beams, twist
from mrtanav.env.config import load_scenario
from mrtanav.env.vec_env import BatchedEnv

INC = 2 * math.pi / 360


def _scan(ranges, angle_min=0.0, inc=INC, laser_yaw=0.0):
    return Scan(list(ranges), angle_min, inc, 0.12, 3.5, laser_yaw)


def test_builder_equals_the_simulators_observation_step_by_step():
    scen = load_scenario("scale-4")
    env = BatchedEnv(scen, 1, seed=3)
    obs, _ = env.reset(seed=3)
    builders = [ObservationBuilder(scen, i) for i in range(scen.n_robots)]
    g = torch.Generator().manual_seed(0)
    prev = np.zeros((scen.n_robots, 2))
    for t in range(40):
        poses, goals = env.poses[0].numpy(), env.goals[0].numpy()
        for i, b in enumerate(builders):
            readings = (env.stacks["lidar"][0, i, -1] * scen.observation.lidar_norm).numpy()
            beams = scan_to_beams(_scan(readings), 360, 0.12, 3.5)
            (b.reset if t == 0 else b.push)(poses, goals, beams)
            got = b.observation(int(env.t[0]), prev[i])
            for k, v in got.items():
                torch.testing.assert_close(v, obs[k][:, i:i + 1], rtol=0, atol=0, msg=f"step {t} robot {i} {k}")
        actions = torch.randint(0, 17, (1, scen.n_robots, 2), generator=g)
        actions[..., 0] = 12  # forward, so that episodes last
        obs, _, term, trunc, info = env.step(actions)
        if "done_envs" in info:
            break
        prev = env.prev_action[0].numpy()
    assert t >= 10


def test_laserscan_conventions_by_hand():
    r = np.full(360, 2.0)
    r[0], r[90], r[180] = math.inf, math.nan, 0.0  # no return, NaN, LDS-01's invalid 0
    r[45] = 5.0  # beyond the message's range_max
    beams = scan_to_beams(_scan(r), 360, 0.12, 3.5)
    assert beams[0] == beams[90] == beams[180] == beams[45] == 3.5 and beams[1] == 2.0
    r = np.arange(360) * 0.005 + 0.2  # distinct readings: where each beam comes from
    # a scan starting behind the robot (angle_min = -pi): beam 0 (ahead) is the scan's ray 180
    assert scan_to_beams(_scan(r, angle_min=-math.pi), 360, 0.12, 3.5)[0] == pytest.approx(r[180])
    # a laser mounted backwards (yaw pi): beam 0 (ahead of the robot) is the laser's ray 180
    assert scan_to_beams(_scan(r, laser_yaw=math.pi), 360, 0.12, 3.5)[90] == pytest.approx(r[270])
    # a clockwise scan (negative increment): beam 90 (left) is the ray at -(-90 deg)
    assert scan_to_beams(_scan(r, inc=-INC), 360, 0.12, 3.5)[90] == pytest.approx(r[270])
    # a 180-degree scan (front half): beams behind read "no return"
    half = scan_to_beams(_scan(r[:181], angle_min=-math.pi / 2), 360, 0.12, 3.5)
    assert half[0] == pytest.approx(r[90]) and half[180] == 3.5
    # 720 rays at half a degree: each beam takes the ray at its angle
    fine = scan_to_beams(_scan(np.arange(720) * 0.004 + 0.2, inc=INC / 2), 360, 0.12, 3.5)
    assert fine[10] == pytest.approx(0.2 + 20 * 0.004)
    with pytest.raises(ValueError, match="angles must be finite"):
        scan_to_beams(_scan(r, inc=0.0), 360, 0.12, 3.5)


def test_twist_and_bad_inputs():
    scen = load_scenario("paper-test")
    v, w, c = twist([16, 8], scen)  # Eq. 3-4: class 16 -> c = 33/17 - 1
    assert c[0] == pytest.approx(33 / 17 - 1) and v == pytest.approx(min(0.26, c[0] * 0.26)) and w == 0.0
    assert twist([0, 0], scen)[1] == pytest.approx(-min(1.82, (1 / 17 - 1) * -1.8))
    with pytest.raises(ValueError, match="two classes"):
        twist([17, 0], scen)
    b = ObservationBuilder(scen, 0)
    with pytest.raises(RuntimeError, match="reset"):
        b.observation(0, (0, 0))
    with pytest.raises(ValueError, match="poses must be 2 finite"):
        b.reset(np.zeros((3, 3)), np.zeros((2, 2)), np.full(360, 3.5))
    with pytest.raises(ValueError, match="finite"):
        b.reset(np.array([[0, 0, math.nan], [1, 1, 0]]), np.zeros((2, 2)), np.full(360, 3.5))
