"""The task seam: a new variant is one file (tests/env/example_task.py) that trains through the
normal trainer and evaluates through the normal protocol; G > N goals; explicit state dicts."""

import csv
import json

import pytest
import torch

import mrtanav
from mrtanav.env import BatchedEnv, TaskSpec, load_scenario
from mrtanav.eval.run import evaluate
from mrtanav.train.run import train
from tests.conftest import fixed_scenario
from tests.env import example_task  # noqa: F401  (registers the task and its method)

TINY = {"method": "nearest-free-ppo", "env": {"scenario": "paper-test", "num_envs": 4},
        "ppo": {"rollout_steps": 16, "epochs": 1, "minibatch_size": 64, "microbatch_size": 64, "lr": 1e-3},
        "run": {"total_steps": 3 * 16 * 4 * 2, "checkpoint_every": 1}}


@pytest.mark.slow
def test_example_task_trains_and_evaluates(tmp_path):
    trainer = train(TINY, tmp_path / "run", quiet=True, tensorboard=False)
    assert trainer.counters.iteration == 3 and trainer.env.task.name == "nearest-free"
    with open(tmp_path / "run" / "progress.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 3 and "episode_r_near" in rows[0] and "episode_r_d" not in rows[0]
    assert {r["value_loss"] for r in rows} != {""}
    # the saved policy records its task, so `mrtanav eval --policy FILE` runs it in that task
    res = evaluate(str(tmp_path / "run" / "policy.safetensors"), "paper-test", 0.05, tmp_path / "ev", num_envs=4)
    assert res["episodes"] > 0
    with open(tmp_path / "ev" / "episodes.csv", newline="") as fh:
        header = next(csv.reader(fh))
    assert "return_r_near" in header and "return_r_col" in header and "return_r_d" not in header
    assert json.loads((tmp_path / "ev" / "world.json").read_text())["reward_terms"] == ["r_near", "r_col"]


def test_example_task_reward_by_hand():
    # robot 0 at the origin facing +x, its nearest free goal 0.3 m ahead; robot 1 far away
    scen = fixed_scenario([(0.0, 0.0, 0.0), (-1.5, -1.5, 0.0)], [(0.6, 0.0), (0.3, 0.0)])
    env = BatchedEnv(scen, 1, seed=0, task="nearest-free")
    env.reset()
    forward = torch.tensor([[[16, 8], [8, 8]]])  # robot 0: v = 0.26 x 16/17 m/s, w = 0; robot 1 creeps
    _, r, _, _, info = env.step(forward)
    step = 0.26 * 16 / 17 * 0.2  # metres driven in one 0.2 s period
    assert info["reward_terms"]["r_near"][0, 0].item() == pytest.approx(10 * step, rel=1e-4)
    assert info["reward_terms"]["r_col"][0].tolist() == [0.0, 0.0]
    assert r[0, 0].item() == pytest.approx(10 * step, rel=1e-4)
    rewards = []
    for _ in range(3):  # 0.3 - 2 x 0.0489 = 0.202 m after step 2; 0.153 m (inside the disc) after step 3
        _, r, _, _, info = env.step(forward)
        rewards.append(info["reward_terms"]["r_near"][0, 0].item())
    assert env.parked_goal[0, 0].item() == 1  # parked on step 3; step 4 it no longer acts (reward 0)
    assert rewards == [pytest.approx(10 * step, rel=1e-4), 5.0, 0.0]


def test_more_goals_than_robots():
    """G = N + 2: observation, spaces and parking follow G; an episode ends when every robot parks."""
    scen = load_scenario("random-2", n_goals=4, lidar_noise_std=0.0)
    env = mrtanav.make_vec_env(scen, num_envs=3, seed=0)
    obs, _ = env.reset()
    assert env.goals.shape == (3, 4, 2) and obs["o_e"].shape == (3, 2, 5, 2, 4)
    assert obs["o_o"].shape == (3, 2, 1, 5, 2, 4)
    assert env.single_observation_space["o_e"].shape == (5, 2, 4)
    goals = torch.tensor([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
    s = fixed_scenario([(0.5, 0.0, 0.0), (-0.5, 0.0, 3.14159265)], goals.tolist(), n_goals=4)
    e = BatchedEnv(s, 1, seed=0)
    e.reset()
    for _ in range(20):
        _, _, term, _, info = e.step(torch.tensor([[[16, 8], [16, 8]]]))
        if "episode" in info:
            break
    ep = info["episode"]
    assert bool(ep["success"][0]) and ep["goal"][0].tolist() == [0, 1] and ep["goals"].shape == (1, 4, 2)
    with pytest.raises(ValueError, match="n_goals: 1 goals for 2 robots"):
        load_scenario("random-2", n_goals=1)


def test_navigation_task_assigns_n_of_g_goals():
    goals = [[1.0, 1.0], [-1.0, 0.0], [1.0, 0.0], [0.0, -1.4]]
    s = fixed_scenario([(0.8, 0.0, 0.0), (-0.8, 0.0, 0.0)], goals, n_goals=4)
    env = BatchedEnv(s, 1, seed=0, task=TaskSpec("navigation", {"assignment": "hungarian"}))
    _, info = env.reset()
    assert info["assigned"].tolist() == [[2, 1]]  # the two nearest goals, not goals 0 and 1


@pytest.mark.parametrize("task", ["mrta", TaskSpec("navigation", {"assignment": "greedy"}), "nearest-free"])
def test_state_dict_round_trip_is_exact(task):
    scen = load_scenario("random-2", n_goals=3)
    a = BatchedEnv(scen, 4, seed=1, task=task)
    a.reset()
    space = a.single_action_space
    gen = torch.Generator().manual_seed(0)

    def act():
        if a.task.continuous:
            return torch.rand(4, 2, 2, generator=gen) * 2 - 1
        return torch.randint(0, 17, (4, 2, 2), generator=gen)

    for _ in range(30):
        a.step(act())
    state = a.state_dict()
    assert not any(k.startswith("env._") for k in state)  # an explicit list, no attribute sweep
    b = BatchedEnv(scen, 4, seed=99, task=task)
    b.load_state_dict(state)
    for _ in range(40):
        acts = act()
        oa, ra, *_ = a.step(acts)
        ob, rb, *_ = b.step(acts.clone())
        assert torch.equal(ra, rb) and all(torch.equal(oa[k], ob[k]) for k in oa)
    assert space is not None
    with pytest.raises(ValueError, match="shape"):
        BatchedEnv(load_scenario("random-2", n_goals=4), 4, task=task).load_state_dict(state)


def test_unknown_task_is_named():
    with pytest.raises(ValueError, match="unknown task 'nope'; registered"):
        BatchedEnv(load_scenario("paper"), 1, task="nope")
