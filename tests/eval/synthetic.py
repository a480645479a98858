"""A hand-made episode log with known answers (see test_metrics.py for the arithmetic)."""

import numpy as np

from mrtanav.env.episode import COLLISION, SUCCESS, TIMEOUT
from mrtanav.env.rules import CAT_A, CAT_B, CAT_C, NONE
from mrtanav.eval.log import EpisodeLog


def synthetic_log() -> EpisodeLog:
    # goal 0 at (1.2, 0), goal 1 at (0, 2.2); robot 0 starts at (0, 0), robot 1 at (0, 1):
    # each robot's own goal is 1.2 m from its start, i.e. 1.0 m beyond the 0.2 m goal radius
    E, N = 5, 2
    start = np.tile(np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]), (E, 1, 1))
    goals = np.tile(np.array([[1.2, 0.0], [0.0, 2.2]]), (E, 1, 1))
    nan = np.nan
    goal = np.array([[0, 1], [0, -1], [-1, -1], [-1, -1], [-1, -1]])
    arrival = np.array([[5.0, 6.0], [4.0, nan], [nan, nan], [nan, nan], [nan, nan]])
    distance = np.array([[1.5, 1.2], [1.1, 0.7], [0.3, 0.2], [0.5, 0.5], [0.9, 0.1]])
    time_s = np.array([6.0, 8.0, 120.0, 10.0, 10.0])
    outcome = np.array([SUCCESS, COLLISION, TIMEOUT, COLLISION, COLLISION])
    category = np.array([NONE, CAT_B, NONE, CAT_C, CAT_A])
    robot_cat = np.array([[0, 0], [0, CAT_B], [0, 0], [CAT_C, CAT_C], [CAT_A, 0]])
    final = np.zeros((E, N, 3))
    final[1, 1, :2] = (0.9, 0.1)
    final[3, :, :2] = ((0.5, 0.5), (0.6, 0.8))
    final[4, 0, :2] = (1.6, -0.2)
    lengths = (time_s / 0.2).astype(int)
    ends = np.concatenate([goals, np.zeros((E, N, 1))], -1)
    paths = [np.linspace(start[e], ends[e], n + 1) for e, n in enumerate(lengths)]
    terms = [np.full((n, N, 4), 0.5) for n in lengths]
    return EpisodeLog(n_robots=N, dt=0.2, env=np.arange(E), start_step=np.zeros(E, int), length=lengths,
                      time_s=time_s, outcome=outcome, category=category, combo=np.zeros(E, int), start=start,
                      goals=goals, goal=goal, arrival_time_s=arrival, distance_m=distance, robot_category=robot_cat,
                      final=final, returns=np.zeros((E, N, 4)), paths=paths, terms=terms)
