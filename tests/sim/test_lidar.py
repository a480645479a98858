import math

import pytest
import torch

from mrtanav.sim import GeometryConfig, LidarConfig, MoverConfig, RobotConfig, Simulator
from mrtanav.sim.config import ArenaConfig


def _sim(poses, noise=0.0, **geo):
    n = len(poses)
    s = Simulator(1, n, RobotConfig(), LidarConfig(noise_std=noise), GeometryConfig(**geo))
    s.reset_envs(torch.tensor([True]), torch.tensor([poses], dtype=torch.float32))
    return s


def test_walls_from_the_centre():
    # lidar 0.064 m behind a robot at the origin facing +x; inner faces at +-1.85
    r = _sim([[0.0, 0.0, 0.0]]).scan()[0, 0]
    assert r[0].item() == pytest.approx(1.914, abs=1e-5)  # ahead
    assert r[90].item() == pytest.approx(1.85, abs=1e-5)  # left (beams are counter-clockwise)
    assert r[180].item() == pytest.approx(1.786, abs=1e-5)  # behind
    assert r[45].item() == pytest.approx(1.85 / math.sin(math.pi / 4), abs=1e-4)  # hits y = 1.85 first


def test_heading_rotates_the_scan():
    r = _sim([[0.0, 0.0, math.pi / 2]]).scan()[0, 0]
    assert r[0].item() == pytest.approx(1.914, abs=1e-5)  # ahead is now +y
    assert r[270].item() == pytest.approx(1.85, abs=1e-5)  # right is +x


def test_circle_obstacle():
    # cylinder r 0.15 at (1, 0): lidar at -0.064 -> 1.064 - 0.15
    r = _sim([[0.0, 0.0, 0.0]], circles=[(1.0, 0.0, 0.15)]).scan()[0, 0]
    assert r[0].item() == pytest.approx(0.914, abs=1e-5)
    # beam 5 deg grazes it: perpendicular offset 1.064 sin 5deg = 0.0927 < 0.15 -> hits the circle
    a = math.radians(5)
    along, perp = 1.064 * math.cos(a), 1.064 * math.sin(a)
    assert r[5].item() == pytest.approx(along - math.sqrt(0.15**2 - perp**2), abs=1e-5)
    assert r[20].item() > 1.8  # misses


def test_other_robot_is_seen_as_its_lds_housing():
    # robot 1 at (1, 0): housing r 0.055, 0.049 m behind its centre -> near face at 0.896
    r = _sim([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]).scan()[0]
    assert r[0, 0].item() == pytest.approx(0.896 + 0.064, abs=1e-5)
    # robot 1 looking back at robot 0: its lidar at 0.936, robot 0's housing spans [-0.104, 0.006]
    assert r[1, 180].item() == pytest.approx(0.930, abs=1e-5)


def test_box_obstacle():
    r = _sim([[0.0, 0.0, 0.0]], boxes=[(1.0, 0.0, 0.1, 0.5)]).scan()[0, 0]
    assert r[0].item() == pytest.approx(0.9 + 0.064, abs=1e-5)


def test_min_and_max_range():
    # far corner: beams toward the far walls exceed 3.5 m and read exactly range_max
    r = _sim([[-1.7, -1.7, math.radians(45)]]).scan()[0, 0]
    assert r[0].item() == 3.5
    # a cylinder right behind the lidar: the hit (0.05 m) is clamped up to range_min 0.12
    r = _sim([[0.0, 0.0, 0.0]], circles=[(-0.2, 0.0, 0.086)]).scan()[0, 0]
    assert r[180].item() == pytest.approx(0.12)


def test_noise_statistics_and_seed():
    s = _sim([[0.0, 0.0, 0.0]], noise=0.01)
    exact = s.scan_hits()[0, 0]
    g = torch.Generator().manual_seed(3)
    draws = torch.stack([s.scan(g)[0, 0] for _ in range(200)])
    err = draws - exact
    assert err.mean().abs().item() < 2e-3 and err.std().item() == pytest.approx(0.01, rel=0.1)
    g1, g2 = torch.Generator().manual_seed(5), torch.Generator().manual_seed(5)
    assert torch.equal(s.scan(g1), s.scan(g2))


def test_large_batches_use_the_noise_pool_with_correct_statistics():
    s = Simulator(128, 2, RobotConfig(), LidarConfig(noise_std=0.01), GeometryConfig())
    s.reset_envs(torch.ones(128, dtype=torch.bool), torch.tensor([[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]]).expand(128, 2, 3))
    g = torch.Generator().manual_seed(0)
    err = s.scan(g) - s.scan_hits().clamp(0.12, 3.5)
    assert err.std().item() == pytest.approx(0.01, rel=0.05)


def test_moving_obstacle_is_seen_and_moves():
    mv = MoverConfig(radius=0.1, mode="bounce", position=(1.0, 0.0), velocity=(0.5, 0.0))
    s = _sim([[0.0, 0.0, 0.0]], movers=[mv])
    assert s.scan()[0, 0, 0].item() == pytest.approx(0.964, abs=1e-5)
    s.step(torch.zeros(1, 1), torch.zeros(1, 1), 0.2)
    assert s.mover_pos[0, 0, 0].item() == pytest.approx(1.1, abs=1e-5)
    assert s.scan()[0, 0, 0].item() == pytest.approx(1.064, abs=1e-5)


def test_waypoint_mover_loops_and_bounce_reflects():
    wp = MoverConfig(radius=0.1, mode="waypoints", waypoints=[(0.0, 0.0), (1.0, 0.0)], speed=0.5)
    bo = MoverConfig(radius=0.1, mode="bounce", position=(1.6, 0.0), velocity=(0.5, 0.0))
    s = _sim([[-1.0, -1.0, 0.0]], movers=[wp, bo])
    for _ in range(20):  # 4 s at 0.5 m/s along a 1 m leg: out and back
        s.step(torch.zeros(1, 1), torch.zeros(1, 1), 0.2)
    assert s.mover_pos[0, 0].tolist() == pytest.approx([0.0, 0.0], abs=0.051)  # within one sub-step
    assert s.mover_vel[0, 1, 0].item() < 0  # bounced off x = 1.85 - 0.1
    assert s.mover_pos[0, 1, 0].item() <= 1.75 + 1e-6


def test_chunked_full_scan_is_bit_identical(monkeypatch):
    """A full scan computed in env blocks equals the one-pass scan exactly (same noise draw)."""
    from mrtanav.sim.world import Simulator as Sim

    def scans(chunk):
        monkeypatch.setattr(Sim, "SCAN_CHUNK", chunk)
        g = torch.Generator().manual_seed(0)
        s = Simulator(7, 3, RobotConfig(), LidarConfig(noise_std=0.01), GeometryConfig(circles=[(1.0, 0.5, 0.2)]))
        poses = torch.rand(7, 3, 3, generator=g) * torch.tensor([2.0, 2.0, 6.0]) - torch.tensor([1.0, 1.0, 3.0])
        s.reset_envs(torch.ones(7, dtype=torch.bool), poses)
        return s.scan(torch.Generator().manual_seed(1))

    one_pass = scans(10**9)
    assert torch.equal(scans(2 * 3 * 360), one_pass)  # blocks of 2 envs (the last one holds 1)
    assert torch.equal(scans(1), one_pass)  # one env per block


@pytest.mark.parametrize("n, circles, housing_offset", [
    (32, [], 0.049), (8, [(0.5, 0.5, 0.2), (-1.0, 0.3, 0.12)], 0.049), (2, [(1.0, 0.0, 0.15)] * 4, 0.049),
    (6, [], -0.25)])
def test_culled_cast_equals_the_full_cast(monkeypatch, n, circles, housing_offset):
    """Culling circles by range and casting each on a window of beams gives every reading of the
    full cast exactly (noise-free and with noise), including circles right next to a lidar. With a
    housing 0.31 m in front of the lidar, a robot would see its own housing unless it is hidden."""
    from mrtanav.sim.world import Simulator as Sim

    def scans(cull_from):
        monkeypatch.setattr(Sim, "CULL_MIN_CIRCLES", cull_from)
        g = torch.Generator().manual_seed(n)
        side = 1.85 * math.sqrt(max(n, 2) / 2)
        geo = GeometryConfig(arena=ArenaConfig(xmin=-side, xmax=side, ymin=-side, ymax=side), circles=circles)
        s = Simulator(5, n, RobotConfig(), LidarConfig(noise_std=0.01, robot_scan_offset=housing_offset), geo)
        poses = (torch.rand(5, n, 3, generator=g) * 2 - 1) * torch.tensor([side - 0.3, side - 0.3, math.pi])
        poses[0, 1, :2] = poses[0, 0, :2] + torch.tensor([0.21, 0.0])  # a housing 0.1 m from a lidar
        s.reset_envs(torch.ones(5, dtype=torch.bool), poses)
        return s.scan(torch.Generator().manual_seed(1)), s.scan_hits()

    full_r, full_h = scans(10**9)
    cull_r, cull_h = scans(1)
    rmax = LidarConfig().range_max
    assert torch.equal(cull_r, full_r)
    assert torch.equal(cull_h.clamp_max(rmax), full_h.clamp_max(rmax))
    assert (full_h < rmax).any() and (cull_h >= full_h).all()  # culled hits beyond range read larger, never less
