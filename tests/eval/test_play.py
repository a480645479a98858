"""``mrtanav play``: the video holds every step of the episodes the env plays, the outcomes match."""

import imageio.v2 as imageio
import numpy as np
import pytest
import torch

from mrtanav.cli import main
from mrtanav.env.config import load_scenario
from mrtanav.env.episode import OUTCOME_NAMES
from mrtanav.env.rules import CAT_B
from mrtanav.eval.play import play
from mrtanav.eval.protocol import make_eval_env
from mrtanav.policies.registry import make_policy
from tests.conftest import fixed_scenario
from tests.tolerance import assert_paths_close


def _oracle(spec, scen, episodes, seed, categories=False):
    """Outcomes and lengths (or, with ``categories``, per-robot collision categories) of the first
    episodes of one world, stepped directly."""
    policy, _ = make_policy(spec, scen, seed=seed)
    env = make_eval_env(policy, scen, 1, "cpu", seed)
    obs, _ = env.reset(seed=seed)
    out = []
    while len(out) < episodes:
        obs, _, _, _, info = env.step(policy.act(obs, deterministic=True).to_env())
        if "done_envs" in info:
            ep = info["episode"]
            out.append((OUTCOME_NAMES[int(ep["outcome"][0])],
                        ep["robot_category"][0].tolist() if categories else int(ep["length"][0])))
    return out


def test_gif_frames_and_outcomes_match_the_env(tmp_path):
    scen = load_scenario("random", obstacles_count=3)
    res = play("nearest-goal", scen, tmp_path / "v.gif", episodes=2, seed=4, fps=5, size_px=128, progress=False)
    want = _oracle("nearest-goal", scen, 2, 4)
    assert res["outcomes"] == [o for o, _ in want]
    # per episode of n steps: its first frame, n - 1 steps, and the last one held for a second (fps frames)
    assert res["frames"] == sum(n + 5 for _, n in want)
    frames = imageio.mimread(tmp_path / "v.gif", memtest=False)
    # Pillow stores a held frame once, with the summed duration: fps identical frames -> 1 per episode
    assert len(frames) == res["frames"] - 2 * (5 - 1) and frames[0].shape[:2] == (128, 128)
    assert not list(tmp_path.glob(".v.gif.tmp-*"))  # written atomically


def test_mp4_and_cli(tmp_path, capsys):
    assert main(["play", "--policy", "nearest-goal", "--out", str(tmp_path / "v.mp4"), "--episodes", "1",
                 "--size", "96", "--lidar", "--quiet", "--threads", "1"]) == 0
    assert (tmp_path / "v.mp4").stat().st_size > 1000 and "1 episodes" in capsys.readouterr().out
    assert torch.get_num_threads() == 1


@pytest.mark.parametrize("args, msg", [(["--out", "v.avi"], "must end in .gif or .mp4"),
                                       (["--out", "f/v.gif"], "--out f: exists and is not a folder"),
                                       (["--out", "d.gif"], "is a folder")])
def test_bad_output_refused(tmp_path, monkeypatch, capsys, args, msg):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "f").write_text("a file")
    (tmp_path / "d.gif").mkdir()
    assert main(["play", "--policy", "random", *args]) == 2
    assert msg in capsys.readouterr().err


def test_play_writes_into_a_missing_folder(tmp_path, monkeypatch):
    """The README's own command on a fresh clone: `runs/` does not exist yet."""
    monkeypatch.chdir(tmp_path)
    assert main(["play", "--policy", "random", "--out", "runs/new/v.gif", "--episodes", "1", "--size", "64",
                 "--quiet"]) == 0
    assert (tmp_path / "runs" / "new" / "v.gif").stat().st_size > 0


def _drawn_frames(monkeypatch):
    """Every call of play's render_frame: (poses, scan, caption, collided)."""
    import mrtanav.eval.play as play_module

    calls = []
    real = play_module.render_frame

    def spy(cfg, poses, goals, parked, scan, *args, **kwargs):
        caption = args[6] if len(args) > 6 else kwargs.get("caption")
        calls.append((poses.copy(), None if scan is None else scan.copy(), caption, kwargs.get("collided")))
        return real(cfg, poses, goals, parked, scan, *args, **kwargs)

    monkeypatch.setattr(play_module, "render_frame", spy)
    return calls


def test_end_frame_draws_the_scan_of_its_own_poses(tmp_path, monkeypatch):
    """The frame held at an episode's end draws the lidar scan taken at the poses it draws (not the
    next episode's first scan), checked against the simulator's scan at those poses, and marks the
    robots that collided with their category."""
    from mrtanav.env.vec_env import BatchedEnv

    # robot 0 drives into robot 1, parked on the goal nearest to it (Category B), in every episode;
    # no random obstacles or movers and no lidar noise: a scan is a function of the poses
    scen = fixed_scenario([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)], [(1.0, 0.0), (1.6, 0.0)], T_max=10.0)
    calls = _drawn_frames(monkeypatch)
    res = play("nearest-goal", scen, tmp_path / "v.gif", episodes=2, seed=3, fps=2, size_px=64, lidar=True,
               progress=False)
    policy, _ = make_policy("nearest-goal", scen, seed=3)
    check = BatchedEnv(scen, num_envs=1, seed=0, task=policy.task)
    check.reset(seed=0)
    ends = [c for c in calls if ":" in c[2]]
    assert len(ends) == 2 and [c[2].split(": ")[1] for c in ends] == res["outcomes"] == ["collision"] * 2
    for poses, scan, caption, _ in calls:
        check.sim.reset_envs(torch.ones(1, dtype=torch.bool), torch.as_tensor(poses)[None])
        want = check.sim.scan(check.generator)[0].numpy()
        assert scan is not None, caption
        assert_paths_close(scan, want, what=caption)  # the same simulator at the same poses
    # the end frame's poses are the episode's last, not the next episode's start
    assert not np.allclose(ends[0][0], np.array([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)]), atol=1e-3)
    for (_, _, caption, collided), (_, cat) in zip(ends, _oracle("nearest-goal", scen, 2, 3, categories=True)):
        assert collided is not None and collided.tolist() == cat == [CAT_B, 0], caption


def test_collided_robot_is_marked_in_red():
    from mrtanav.env.render import render_frame

    scen = load_scenario("paper-test")
    poses = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]], np.float32)
    args = (scen, poses, np.zeros((0, 2)), np.zeros(2, bool), None, poses[None], 0.0, 0.0, 200)
    plain = render_frame(*args)
    marked = render_frame(*args, collided=np.array([0, 2]))
    changed = (plain != marked).any(-1)
    red = changed & (marked[..., 0] > 180) & (marked[..., 1] < 60) & (marked[..., 2] < 60)
    assert red.sum() > 20
    # only robot 1 (at x = 1 m: the right half of the picture, the top half) is marked
    ys, xs = np.nonzero(changed)
    assert xs.min() > marked.shape[1] // 2 and ys.max() < marked.shape[0] // 2
