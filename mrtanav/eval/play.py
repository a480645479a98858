"""``mrtanav play``: a video (GIF or MP4) of a policy's episodes in one world.

The whole world is drawn every step (:func:`mrtanav.env.render.render_frame`): the fence, boxes,
static circles and this episode's random obstacles, moving obstacles (hatched), goals, robots
with their trails, and optionally each robot's lidar returns. Actions are the policy's
deterministic ones (as in evaluation). Each episode's last frame is held for a second and
captioned with its outcome; it shows that episode's last poses with the scan taken there (the
world is reset only after it is drawn) and marks each robot that collided with a red X and its
category (A, B, C). Frames are streamed to the file (not kept in memory), which is
written atomically. GIF needs only Pillow; MP4 needs ``imageio-ffmpeg`` (``pip install
mrtanav[video]``).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch

from mrtanav.env.config import ScenarioConfig, load_scenario
from mrtanav.env.episode import OUTCOME_NAMES
from mrtanav.env.render import render_frame
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.base import Policy
from mrtanav.policies.registry import BaselineConfig, make_policy
from mrtanav.utils.files import atomic_path, check_out_folder
from mrtanav.utils.progress import phase

FORMATS = (".gif", ".mp4")


def _writer(path: Path, fps: int):  # noqa: ANN202
    try:
        import imageio.v2 as imageio
    except ImportError:
        raise ValueError("play needs imageio (pip install 'mrtanav[video]')") from None
    if path.suffix == ".mp4":
        try:
            import imageio_ffmpeg  # noqa: F401
        except ImportError:
            raise ValueError("MP4 needs imageio-ffmpeg (pip install 'mrtanav[video]'), or write a .gif") from None
        return imageio.get_writer(path, fps=fps, codec="libx264", macro_block_size=8)
    return imageio.get_writer(path, mode="I", duration=1000 / fps, loop=0)


def _check_args(out: Path, episodes: int, fps: int) -> None:
    """Refuse a bad output name, episode count or frame rate; create a missing output folder."""
    if out.suffix.lower() not in FORMATS:
        raise ValueError(f"--out must end in {' or '.join(FORMATS)}, got {out.name!r}")
    if not isinstance(episodes, int) or not 1 <= episodes <= 100:
        raise ValueError(f"--episodes must be an integer in [1, 100], got {episodes!r}")
    if not isinstance(fps, int) or not 1 <= fps <= 60:
        raise ValueError(f"--fps must be an integer in [1, 60], got {fps!r}")
    if out.is_dir():
        raise ValueError(f"--out {out}: is a folder; give a file name ending in {' or '.join(FORMATS)}")
    check_out_folder(out.parent, "--out")  # a missing folder is created; a file in the way is refused


class _Framer:
    """Draws one world (env 0 of ``env``) as it is now: the env does not auto-reset, so at an
    episode's end it still holds that episode's goals, obstacles and last lidar scan."""

    def __init__(self, env: BatchedEnv, scen: ScenarioConfig, lidar: bool, size_px: int) -> None:
        self.env, self.scen, self.lidar, self.size_px = env, scen, lidar, size_px
        self.offset = env.sim.lidar.cfg.offset

    def __call__(self, trails: list[np.ndarray], caption: str | None,
                 collided: np.ndarray | None = None) -> np.ndarray:
        """The world now, the robots at ``trails[-1]``; ``collided`` (N,): each robot's collision
        category (0: none), marked at an episode's end."""
        env, scen = self.env, self.scen
        scan = None
        if self.lidar and "lidar" in env.stacks:  # the scan taken at the poses drawn
            scan = (env.stacks["lidar"][0, :, -1] * scen.observation.lidar_norm).cpu().numpy()
        circles = env.sim.circles[0][env.sim.circle_valid[0]].cpu().numpy()
        movers = None
        if env.sim.mover_pos.shape[1]:
            movers = torch.cat([env.sim.mover_pos[0], env.sim.mover_radius.unsqueeze(-1)], -1).cpu().numpy()
        return render_frame(scen, trails[-1], env.goals[0].cpu().numpy(), env.parked[0].cpu().numpy(), scan,
                            np.stack(trails, 0), self.offset, float(env.time_s[0]), self.size_px, circles, movers,
                            caption, boxes=env.sim.boxes[0].cpu().numpy(), collided=collided)


def _play_episodes(env: BatchedEnv, policy: Policy, obs: Any, frame: _Framer, emit: Callable[..., None],
                   episodes: int, fps: int, bar: Any) -> list[str]:
    """Step ``env`` until ``episodes`` episodes ended, emitting every frame; returns their outcomes.
    Each episode's last frame (its last poses, scan and the robots that collided) is held for a
    second, then the world is reset for the next one."""
    outcomes: list[str] = []
    trails = [env.poses[0].cpu().numpy()]
    emit(frame(trails, f"episode 1/{episodes}"))
    while len(outcomes) < episodes:
        obs, _, _, _, info = env.step(policy.act(obs, deterministic=True).to_env())
        trails.append(env.poses[0].cpu().numpy())
        if "done_envs" not in info:
            emit(frame(trails, f"episode {len(outcomes) + 1}/{episodes}"))
            continue
        outcome = OUTCOME_NAMES[int(info["episode"]["outcome"][0])]
        outcomes.append(outcome)
        emit(frame(trails, f"episode {len(outcomes)}: {outcome}", info["episode"]["robot_category"][0].cpu().numpy()),
             fps)
        bar.update()
        obs, _ = env.reset()  # the next episode, as auto-reset would have started it (the goal schedule decides)
        trails = [env.poses[0].cpu().numpy()]
        if len(outcomes) < episodes:
            emit(frame(trails, f"episode {len(outcomes) + 1}/{episodes}"))
    return outcomes


def play(policy_spec: str | Policy, scenario: str | ScenarioConfig, out: str | Path, episodes: int = 3,
         seed: int = 0, fps: int = 10, lidar: bool = False, size_px: int = 480, device: str | torch.device = "cpu",
         baselines: BaselineConfig | None = None, progress: bool = True) -> dict:
    """Write ``out`` (.gif or .mp4) with ``episodes`` episodes; returns what was played."""
    out = Path(out)
    _check_args(out, episodes, fps)
    scen = scenario if isinstance(scenario, ScenarioConfig) else load_scenario(scenario)
    if isinstance(policy_spec, str):
        policy, _ = make_policy(policy_spec, scen, seed=seed, device=device, baselines=baselines)
    else:
        policy = policy_spec
    env = BatchedEnv(scen, num_envs=1, device=device, seed=seed, task=policy.task, auto_reset=False)
    obs, _ = env.reset(seed=seed)
    frame = _Framer(env, scen, lidar, size_px)
    outcomes: list[str] = []
    frames = 0

    with atomic_path(out, suffix=out.suffix.lower()) as tmp, phase("play", total=episodes, unit="episode",
                                                                   quiet=None if progress else True) as bar:
        writer = _writer(tmp, fps)

        def emit(img: np.ndarray, times: int = 1) -> None:
            nonlocal frames
            for _ in range(times):
                writer.append_data(img)
            frames += times

        try:
            outcomes = _play_episodes(env, policy, obs, frame, emit, episodes, fps, bar)
        finally:
            writer.close()
    return {"out": str(out), "episodes": episodes, "outcomes": outcomes, "frames": frames, "fps": fps,
            "policy": policy.name, "scenario": scen.name}
