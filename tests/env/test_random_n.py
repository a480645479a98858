"""random-N holds every N that `mrtanav list` promises (1..128): above 16 the arena grows so the
robots are as dense as at 16; up to 16 it is the paper arena, unchanged."""

import math

import pytest
import torch

from mrtanav.env import BatchedEnv, load_scenario


def test_up_to_16_robots_the_paper_arena_is_kept():
    assert load_scenario("random-16").geometry.arena == load_scenario("paper").geometry.arena


@pytest.mark.parametrize("n", [24, 64, 128])
def test_more_robots_get_a_larger_arena_and_every_layout_places(n):
    arena = load_scenario(f"random-{n}").geometry.arena
    side16 = load_scenario("random-16").geometry.arena
    assert arena.xmax - arena.xmin == pytest.approx((side16.xmax - side16.xmin) * math.sqrt(n / 16))
    env = BatchedEnv(load_scenario(f"random-{n}"), 4, seed=0)
    for seed in range(3):  # fresh starts and goals every time
        env.reset(seed=seed)
        poses = env.poses[..., :2]
        gaps = torch.cdist(poses, poses) + torch.eye(n) * 1e9
        assert gaps.min() >= 0.45 - 1e-5  # starts.min_separation held
