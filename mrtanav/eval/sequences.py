"""Goal sequences of B parallel worlds, ordered as the paper's single world would play them.

The paper's protocol (Sec. 5.3) is one world that plays goal *sequences*: a goal set repeated
until every robot reached a unique goal or E_g episodes were played, then a new set; for 2 h. B
worlds in parallel would change what is counted if each world simply played its share of the time:
a world whose share ends in the middle of a sequence cuts its repeats short, so hard goal sets
weigh less, and results depend on B. Measured over 16 seeds (`tools/protocol_worlds.py`,
`docs/results/protocol-worlds.json`): `nearest-goal` on `paper-test`, success 71.5% with 8 worlds
and 73.3% with 64 under that rule, 71.3% and 71.3% with this one.

Here every sequence gets an index when it starts (world e starts sequence e; later ones number on
in order of start), and the episodes are laid end to end in (sequence, position) order, as one
world would have played them: an episode counts if its start on that virtual timeline is before
the budget (the same start-time rule as before, now per sequence). Sequences are i.i.d. draws, so
the counted set is distributed as in the paper's single world for every B. A world stops adding
episodes once its current episode cannot start before the budget any more (the lower bound of its
virtual start only grows), and the protocol ends when no world can.

With an episode budget (``max_episodes`` = N, ``mrtanav eval --episodes N``) the same timeline
decides, by count instead of time: the first N episodes in (sequence, position) order are counted,
and a world stops adding episodes once its current episode's place on the timeline (a lower bound:
finished sequences count their episodes, running ones at least those begun) is N or later.
"""

from __future__ import annotations

import numpy as np


class SequenceBook:
    """Books every finished episode as (sequence, position, duration), and which world is where."""

    def __init__(self, num_envs: int, budget_s: float, max_episodes: int | None = None):
        self.budget = budget_s
        self.max_episodes = max_episodes  # None: the time budget decides, else the first N episodes count
        self.seq = np.arange(num_envs)  # each world's current sequence
        self.pos = np.zeros(num_envs, np.int64)  # its current episode's place in that sequence
        self.done_s = np.zeros(num_envs, np.float64)  # finished episodes' time, per sequence
        self.done_n = np.zeros(num_envs, np.int64)  # finished episodes, per sequence
        self.kept = 0  # episodes booked with a record
        self.next = num_envs
        self.episodes: list[tuple[int, int, float, int]] = []  # (sequence, position, duration, record or -1)

    def starts_lower_bound(self, elapsed_s: np.ndarray) -> np.ndarray:
        """Lower bound (B,) of the virtual start of each world's current episode, given the time
        ``elapsed_s`` (B,) it has run so far (finished sequences count exactly, running ones at least
        what they have played). It only grows as the worlds play on."""
        total = self.done_s.copy()
        np.add.at(total, self.seq, elapsed_s)
        seq_start = np.cumsum(total) - total
        return seq_start[self.seq] + self.done_s[self.seq]

    def may_start(self, elapsed_s: np.ndarray) -> np.ndarray:
        """(B,) whether each world's current episode may still start within the budget (its lower
        bound, :meth:`starts_lower_bound`, is before it; with ``max_episodes``, its place,
        :meth:`place_lower_bound`, is before N): once False for a world, it stays False."""
        if self.max_episodes is not None:
            return self.place_lower_bound() < self.max_episodes
        return self.starts_lower_bound(elapsed_s) < self.budget

    def place_lower_bound(self) -> np.ndarray:
        """Lower bound (B,) of each world's current episode's place (0-based) on the virtual timeline:
        finished sequences count their episodes exactly, running ones those finished plus the one
        being played. It only grows as the worlds play on."""
        total = self.done_n.copy()
        np.add.at(total, self.seq, 1)
        seq_start = np.cumsum(total) - total
        return seq_start[self.seq] + self.done_n[self.seq]

    def end_episode(self, env: int, duration_s: float, new_sequence: bool, record: int) -> None:
        """Book a finished episode of world ``env`` (``record``: its index in the protocol's records,
        -1 if it was not kept because it cannot count)."""
        s, p = int(self.seq[env]), int(self.pos[env])
        self.episodes.append((s, p, float(duration_s), record))
        self.done_s[s] += duration_s
        self.done_n[s] += 1
        self.kept += record >= 0
        if new_sequence:
            self.seq[env], self.pos[env] = self.next, 0
            self.next += 1
            self.done_s = np.append(self.done_s, 0.0)
            self.done_n = np.append(self.done_n, 0)
        else:
            self.pos[env] = p + 1

    def counted(self) -> list[int]:
        """Record indices of the counted episodes: those whose start on the virtual timeline (every
        booked episode laid end to end in (sequence, position) order) is before the budget (with
        ``max_episodes``: the first N on it). After an interruption, the timeline stops at the first
        episode still being played."""
        if not self.episodes:
            return []
        ep = np.array([(s, p, d, r) for s, p, d, r in self.episodes], dtype=np.float64)
        first_missing = min((int(s), int(p)) for s, p in zip(self.seq, self.pos))
        order = np.lexsort((ep[:, 1], ep[:, 0]))
        out, t = [], 0.0
        for i in order:
            s, p, d, r = int(ep[i, 0]), int(ep[i, 1]), ep[i, 2], int(ep[i, 3])
            full = len(out) >= self.max_episodes if self.max_episodes is not None else t >= self.budget
            if full or (s, p) > first_missing:
                break
            if r < 0:
                raise RuntimeError("an episode that counts was not recorded")  # the lower bound rules this out
            out.append(r)
            t += d
        return out
