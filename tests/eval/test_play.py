"""``mrtanav play``: the video holds every step of the episodes the env plays, the outcomes match."""

import imageio.v2 as imageio
import pytest
import torch

from mrtanav.cli import main
from mrtanav.env.config import load_scenario
from mrtanav.env.episode import OUTCOME_NAMES
from mrtanav.eval.play import play
from mrtanav.eval.protocol import make_eval_env
from mrtanav.policies.registry import make_policy


def _oracle(spec, scen, episodes, seed):
    """Outcomes and lengths of the first episodes of one world, stepped directly."""
    policy, _ = make_policy(spec, scen, seed=seed)
    env = make_eval_env(policy, scen, 1, "cpu", seed)
    obs, _ = env.reset(seed=seed)
    out = []
    while len(out) < episodes:
        obs, _, _, _, info = env.step(policy.act(obs, deterministic=True).to_env())
        if "done_envs" in info:
            out.append((OUTCOME_NAMES[int(info["episode"]["outcome"][0])], int(info["episode"]["length"][0])))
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
