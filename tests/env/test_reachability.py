"""Reachability of clutter layouts (a goal walled in is rejected), random boxes per environment."""

import pytest
import torch

from mrtanav.env.config import load_scenario
from mrtanav.env.reachability import reachable
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.sim.config import ArenaConfig
from mrtanav.sim.geometry import box_distance, circle_distance
from mrtanav.utils.config import to_dict

ARENA = ArenaConfig()  # the paper's [-1.85, 1.85]^2
RING = [[1.0, 1.5, 0.6, 0.1], [1.0, 0.5, 0.6, 0.1], [0.5, 1.0, 0.1, 0.6], [1.5, 1.0, 0.1, 0.6]]  # walls round (1, 1)
START = torch.tensor([[[-1.0, -1.0, 0.0], [-1.0, 1.0, 0.0]]])


def _ok(goals, boxes=(), circles=()):
    b = torch.tensor(boxes, dtype=torch.float32).reshape(1, -1, 4)
    c = torch.tensor(circles, dtype=torch.float32).reshape(1, -1, 3)
    return bool(reachable(ARENA, 0.15, START, torch.tensor([goals], dtype=torch.float32), b, c)[0])


def test_an_enclosed_goal_is_rejected_and_an_open_one_accepted():
    assert not _ok([[1.0, 1.0], [0.0, -1.0]], RING)  # goal 0 inside a closed ring of four boxes
    assert _ok([[1.0, 1.0], [0.0, -1.0]], RING[:2] + RING[3:])  # without its left wall: open to the arena
    assert not _ok([[1.0, 1.0], [0.0, -1.0]], RING[1:])  # without its top wall: 0.25 m to the fence, too narrow
    assert _ok([[0.0, 0.0], [0.0, -1.0]], RING)  # goals outside the ring
    assert not _ok([[0.0, 0.0], [1.0, 1.0]], RING)  # any goal inside fails the layout


@pytest.mark.parametrize("gap, expected", [(0.2, False), (0.45, True)])  # a 0.3 m robot through a door
def test_a_door_narrower_than_the_robot_closes_the_room(gap, expected):
    # a wall across the arena at x = 0 with one door of width `gap` centred at y = 0
    half = (3.7 - gap) / 4
    wall = [[0.0, -1.85 + half, 0.05, half], [0.0, 1.85 - half, 0.05, half]]
    assert _ok([[1.0, 0.0], [1.0, 1.0]], wall) is expected


def test_a_cylinder_in_a_corridor_blocks_it():
    corridor = [[0.0, 0.6, 1.85, 0.05], [0.0, -0.6, 1.85, 0.05]]  # 1.1 m corridor, rooms above and below
    start = torch.tensor([[[-1.5, 0.0, 0.0], [-1.2, 0.0, 0.0]]])
    goals = torch.tensor([[[1.5, 0.0], [1.2, 0.0]]])
    b = torch.tensor(corridor).reshape(1, -1, 4)
    assert bool(reachable(ARENA, 0.15, start, goals, b, torch.zeros(1, 0, 3))[0])
    plug = torch.tensor([[[0.0, 0.0, 0.5]]])  # fills the corridor
    assert not bool(reachable(ARENA, 0.15, start, goals, b, plug)[0])


def _clutter(**over):
    return load_scenario("clutter-4", **over)


def test_clutter_layouts_keep_clearances_and_are_reachable():
    s = _clutter()
    env = BatchedEnv(s, num_envs=16, seed=3)
    env.reset(seed=3)
    sched = env.schedule
    assert sched.boxes.shape == (16, s.obstacles.boxes, 4) and sched.obstacles.shape == (16, s.obstacles.count, 3)
    starts = env.sim.poses[..., :2]
    clear = s.obstacles.clearance  # starts and goals keep it from every random obstacle's surface
    for pts in (sched.goals, starts):
        assert (box_distance(pts, sched.boxes.unsqueeze(1)) >= clear - 1e-5).all()
        assert (circle_distance(pts, sched.obstacles.unsqueeze(1)) >= clear - 1e-5).all()
    boxes = sched.boxes
    circles = sched.obstacles
    assert reachable(s.geometry.arena, s.robot.body_radius, env.sim.poses, sched.goals, boxes, circles).all()
    assert torch.equal(env.sim.boxes, boxes)  # the simulator holds each environment's own boxes


def test_the_lidar_sees_each_environments_own_boxes():
    env = BatchedEnv(_clutter(lidar_noise_std=0.0), num_envs=2, seed=1)
    env.reset(seed=1)
    before = env.sim.scan(env.generator)
    boxes = env.sim.boxes.clone()
    far = boxes.clone()
    far[1, :, :2] = 1e4  # move env 1's boxes away
    far[1, :, 2:] = 0.0
    env.sim.set_boxes(torch.tensor([False, True]), far[:, len(env.cfg.geometry.boxes):])
    after = env.sim.scan(env.generator)
    assert torch.equal(before[0], after[0]) and not torch.equal(before[1], after[1])
    assert (after[1] >= before[1] - 1e-6).all()  # removing obstacles only lengthens readings


def test_boxes_travel_in_the_state_and_in_the_episode_record():
    env = BatchedEnv(_clutter(T_max=2.0), num_envs=4, seed=2)
    env.reset(seed=2)
    twin = BatchedEnv(_clutter(T_max=2.0), num_envs=4, seed=9)
    twin.load_state_dict(env.state_dict())
    assert torch.equal(twin.sim.boxes, env.sim.boxes) and torch.equal(twin.schedule.boxes, env.schedule.boxes)
    stop = torch.full((4, 4, 2), 8)
    for _ in range(10):
        *_, info = env.step(stop)
        if "episode" in info:
            break
    assert info["episode"]["obstacle_boxes"].shape == (4, env.cfg.obstacles.boxes, 4)


def test_a_layout_that_stays_cut_off_is_refused_with_the_knob_to_turn():
    # a fixed wall across the arena: a draw succeeds only with all 8 starts and goals on one side
    data = {**to_dict(_clutter()), "obstacles": {"count": 0, "boxes": 0, "reachable": True, "max_tries": 3}}
    data["geometry"]["boxes"] = [[0.0, 0.0, 0.05, 2.62]]
    with pytest.raises(ValueError, match="lower the obstacle density"):
        BatchedEnv(load_scenario(data), num_envs=2, seed=0).reset(seed=0)


def _dilation_oracle(free, row, col):
    """The region reached from each environment's first point by 3 x 3 dilations masked by the free
    cells, to the fixpoint (an independent flood fill), then whether every point was reached."""
    import torch.nn.functional as F  # noqa: N812

    e = free.shape[0]
    env = torch.arange(e).unsqueeze(1).expand_as(row)
    cur = torch.zeros_like(free)
    cur[env[:, 0], row[:, 0], col[:, 0]] = True
    cur = (cur & free).unsqueeze(1).float()
    region = free.unsqueeze(1).float()
    while True:
        nxt = F.max_pool2d(cur, 3, stride=1, padding=1) * region
        if torch.equal(nxt, cur):
            break
        cur = nxt
    return (cur[:, 0][env, row, col] > 0).all(-1)


def test_labelled_regions_agree_with_a_dilation_flood_fill():
    from mrtanav.env.reachability import SLACK, cell_of, free_cells

    g = torch.Generator().manual_seed(0)
    e = 200
    boxes = torch.cat((torch.rand(e, 4, 2, generator=g) * 3.4 - 1.7, torch.rand(e, 4, 2, generator=g) * 0.3 + 0.05), -1)
    circles = torch.cat((torch.rand(e, 5, 2, generator=g) * 3.4 - 1.7, torch.rand(e, 5, 1, generator=g) * 0.3), -1)
    starts = torch.cat((torch.rand(e, 4, 2, generator=g) * 3.4 - 1.7, torch.zeros(e, 4, 1)), -1)
    goals = torch.rand(e, 4, 2, generator=g) * 3.4 - 1.7
    got = reachable(ARENA, 0.15, starts, goals, boxes, circles)
    free = free_cells(ARENA, SLACK * 0.15, boxes, circles, torch.device("cpu"), e)
    row, col = cell_of(ARENA, torch.cat((starts[..., :2], goals), 1), free.shape[1:])
    want = _dilation_oracle(free, row, col)
    assert torch.equal(got, want)
    assert 20 < int(got.sum()) < 180  # the draws cover both answers
