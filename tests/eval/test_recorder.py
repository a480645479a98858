"""EpisodeRecorder: each world's current path and reward terms, streamed into records as episodes end."""

import numpy as np

from mrtanav.eval.recorder import EpisodeRecorder


def _episode_info(n_envs: int, n: int, g: int, terms: tuple[str, ...]) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(0)
    info = {"length": np.array([2] * n_envs), "time_s": np.array([0.4] * n_envs), "outcome": np.zeros(n_envs, int),
            "category": np.zeros(n_envs, int), "combo": np.arange(n_envs), "start": rng.random((n_envs, n, 3)),
            "goals": rng.random((n_envs, g, 2)), "goal": np.zeros((n_envs, n), int),
            "arrival_time_s": rng.random((n_envs, n)), "distance_m": rng.random((n_envs, n)),
            "robot_category": np.zeros((n_envs, n), int)}
    info.update({f"return_{k}": rng.random((n_envs, n)) for k in terms})
    return info


def test_paths_terms_and_start_order():
    terms = ("r_d", "r_t")
    start = np.zeros((2, 1, 3), np.float32)
    rec = EpisodeRecorder(2, 1, max_steps=4, term_names=terms, start_poses=start)
    for step in (1, 2):  # both worlds play two steps; world 1's episode ends at step 2, then world 0's at 3
        k = rec.after_step(step, np.full((2, 1, 3), step, np.float32), np.full((2, 1, 2), -step, np.float32))
        assert list(k) == [step, step]
    assert list(rec.elapsed(2, 0.2)) == [0.4, 0.4]
    ep = _episode_info(1, 1, 1, terms)
    assert rec.keep(ep, 0, 1, 2) == 0
    rec.restart(np.array([1]), 2, np.full((1, 1, 3), 9.0, np.float32))
    k = rec.after_step(3, np.full((2, 1, 3), 3.0, np.float32), np.zeros((2, 1, 2), np.float32))
    assert list(k) == [3, 1] and rec.poses[0, 1, 0, 0] == 9.0  # world 1's next path starts at its start pose
    assert rec.keep(ep, 0, 0, 3) == 1
    log = rec.log([0, 1], dt=0.2, world={}, n_goals=1)
    assert list(log.env) == [0, 1] and list(log.start_step) == [0, 0]  # start order: (start step, world)
    assert [len(p) for p in log.paths] == [4, 3] and [len(t) for t in log.terms] == [3, 2]
    assert log.paths[1][:, 0, 0].tolist() == [0.0, 1.0, 2.0] and log.terms[1][:, 0, 0].tolist() == [-1.0, -2.0]
    assert rec.log([], dt=0.2, world={}, n_goals=1).n_episodes == 0
