"""The complex worlds: every one loads and runs, starts keep clear of movers, shelves and clutter,
and the evaluation's log, figures and report carry each episode's own boxes."""

import json
import re

import numpy as np
import pytest
import torch

from mrtanav.env.config import load_scenario
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.eval.run import evaluate
from mrtanav.eval.splits import family_of
from mrtanav.sim.geometry import box_distance, circle_distance

WORLDS = [f"{w}-{n}" for w in ("clutter", "movers", "warehouse") for n in (2, 4, 8)]


@pytest.mark.parametrize("name", WORLDS)
def test_every_world_runs_and_starts_clear(name):
    s = load_scenario(name)
    env = BatchedEnv(s, num_envs=4, seed=0)
    env.reset(seed=0)
    xy = env.sim.poses[..., :2]
    assert (env.sim.surface_distance() >= s.starts.wall_clearance - 1e-5).all()  # fence, shelves, clutter
    if s.geometry.movers:
        assert (circle_distance(xy, env.schedule.mover_start.unsqueeze(1)) >= s.starts.wall_clearance - 1e-5).all()
    if s.geometry.boxes:
        assert (box_distance(env.schedule.goals, torch.tensor(s.geometry.boxes)) >= s.goals.wall_clearance - 1e-5).all()
    for _ in range(5):
        env.step(torch.randint(0, 17, (4, s.n_robots, 2), generator=torch.Generator().manual_seed(1)))
    assert family_of(name) == "worlds" and family_of(f"{name}-realistic") == "worlds"


def test_the_report_draws_each_episodes_boxes(tmp_path):
    res = evaluate("nearest-goal", "clutter-2", 0.02, tmp_path / "ev", num_envs=4, seed=0)
    assert res["episodes"] > 0
    html = (tmp_path / "ev" / "report.html").read_text()
    data = json.loads(re.search(r'<script type="application/json" id="replay-data">(.*?)</script>', html,
                                re.S).group(1))
    ep = data["episodes"][0]
    assert len(ep["boxes"]) == 3 and len(ep["obstacles"]) == 4  # clutter-2: 3 random boxes, 4 cylinders
    npz = np.load(tmp_path / "ev" / "trajectories.npz")
    assert npz["obstacle_boxes"].shape[1:] == (3, 4)
