"""Per-iteration logging: ``progress.csv``, TensorBoard scalars and a progress bar with ETA."""

from __future__ import annotations

import csv
import math
from pathlib import Path

from mrtanav.utils.files import write_csv
from mrtanav.utils.progress import bar as progress_bar
from mrtanav.utils.progress import is_quiet

HEAD = ("iteration", "robot_steps", "samples", "wall_time_s", "episodes", "episode_reward")
TAIL = (
    "episode_length", "success_rate", "collision_rate", "category_a_rate", "category_b_rate", "category_c_rate",
    "timeout_rate", "policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction", "explained_variance",
    "learning_rate", "samples_per_s", "rollout_s", "update_s",
)


def columns(reward_terms: tuple[str, ...] = ("r_d", "r_col", "r_o", "r_t")) -> tuple[str, ...]:
    """progress.csv columns: one ``episode_<term>`` per reward term of the task."""
    return HEAD + tuple(f"episode_{k}" for k in reward_terms) + TAIL


COLUMNS = columns()  # the paper task's columns
# loss terms only some runs have (ppo.ref_kl, ppo.shield_imitation): TensorBoard only, so that every
# progress.csv keeps one header and a resumed run appends to it
OPTIONAL_LOSSES = ("ref_kl", "shield_nll")


def _fmt(v: float | int | None) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    return str(v) if isinstance(v, int) else f"{v:.6g}"


class TrainLogger:
    """Writes one row per iteration (runs with ``env.mix`` also log every group's success rate to
    TensorBoard, under ``groups/``). On resume, rows after the checkpoint's iteration (written
    by an interrupted session) are dropped from the CSV and purged from TensorBoard, so the logs
    match the resumed run."""

    def __init__(self, out: Path, total_steps: int, start_iteration: int, start_steps: int,
                 quiet: bool = False, hparams_text: str | None = None, tensorboard: bool = True,
                 reward_terms: tuple[str, ...] = ("r_d", "r_col", "r_o", "r_t")):
        self.out = Path(out)
        self.columns = columns(tuple(reward_terms))
        self.csv_path = self.out / "progress.csv"
        self._trim_csv(start_iteration)
        new = not self.csv_path.exists()
        self._fh = open(self.csv_path, "a", newline="")
        self._csv = csv.writer(self._fh)
        if new:
            self._csv.writerow(self.columns)
            self._fh.flush()
        self.tb = None
        if tensorboard:
            from torch.utils.tensorboard import SummaryWriter

            self.tb = SummaryWriter(str(self.out / "tb"), purge_step=start_iteration + 1 if start_iteration else None)
            if hparams_text:
                self.tb.add_text("hyperparameters", "```\n" + hparams_text + "\n```", start_iteration)
        self.bar = None
        if not (quiet or is_quiet()):
            self.bar = progress_bar("train", total=total_steps, unit="step", initial=min(start_steps, total_steps),
                                    unit_scale=True)

    def advance(self, robot_steps: int) -> None:
        """Move the bar during a rollout (every step, so the first iteration is not silent); the
        exact count is set again when the iteration is logged."""
        if self.bar is not None:
            self.bar.update(min(robot_steps, self.bar.total - self.bar.n))

    def _trim_csv(self, keep_through: int) -> None:
        if not self.csv_path.exists():
            return
        with open(self.csv_path, newline="") as fh:
            rows = list(csv.reader(fh))
        if not rows or tuple(rows[0]) != self.columns:
            raise ValueError(f"{self.csv_path} exists but is not a progress log of this version; "
                             "move it away or choose another --out")
        kept = [rows[0]] + [r for r in rows[1:] if r and int(r[0]) <= keep_through]
        if len(kept) != len(rows):
            write_csv(self.csv_path, kept[0], kept[1:])

    def log(self, row: dict[str, float | int]) -> None:
        self._csv.writerow([_fmt(row.get(c)) for c in self.columns])
        self._fh.flush()
        it = int(row["iteration"])
        if self.tb is not None:
            groups = [c for c in row if c.startswith("group")]  # env.mix runs: each group's success rate
            extra = [c for c in OPTIONAL_LOSSES if c in row]  # loss terms of options that are on
            for c in [*self.columns[1:], *extra, *groups]:
                v = row.get(c)
                if v is not None and not (isinstance(v, float) and math.isnan(v)):
                    self.tb.add_scalar(f"groups/{c}" if c in groups else f"train/{c}", v, it)
            self.tb.flush()
        if self.bar is not None:
            self.bar.n = min(int(row["robot_steps"]), self.bar.total)
            post = {"it": it, "reward": _fmt(row.get("episode_reward")),
                    "success": _fmt(row.get("success_rate")), "sps": f"{row.get('samples_per_s', 0):.0f}"}
            self.bar.set_postfix(post, refresh=False)
            self.bar.refresh()

    def message(self, text: str) -> None:
        if self.bar is not None:
            self.bar.write(text)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        if self.tb is not None:
            self.tb.close()
        self._fh.close()
