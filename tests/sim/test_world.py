"""Simulator queries: robot distances, by hand and against each other."""

import torch

import mrtanav
from tests.tolerance import assert_paths_close


def test_nearest_robot_distance_by_hand():
    env = mrtanav.make_vec_env("scale-4", num_envs=1, seed=0)
    sim = env.sim
    sim.poses = torch.tensor([[[0.0, 0.0, 0.0], [3.0, 4.0, 1.0], [0.0, 1.0, 2.0], [-2.0, 0.0, 0.0]]])
    # nearest others: robot 0 -> robot 2 (1 m); 1 -> 2 (sqrt(9 + 9)); 2 -> 0 (1 m); 3 -> 0 (2 m)
    want = torch.tensor([[1.0, 18 ** 0.5, 1.0, 2.0]])
    torch.testing.assert_close(sim.nearest_robot_distance(), want)


def test_nearest_robot_distance_matches_the_pairwise_matrix():
    env = mrtanav.make_vec_env("scale-32", num_envs=8, seed=3)
    env.reset(seed=3)
    sim = env.sim
    assert_paths_close(sim.nearest_robot_distance(), sim.robot_distances().amin(-1), what="nearest robot")
