"""A quick evaluation every K training iterations (for time-to-quality records).

``QuickEval`` is a callback for ``mrtanav.train.run.train(on_iteration=...)``: every ``every``
iterations it runs the test protocol (argmax actions) for ``sim_hours`` on ``scenario`` with the
current policy (a validation setting: a test-only scenario or a non-validation seed is refused,
``mrtanav.eval.splits``) and appends a row to ``quick_eval.csv`` in the run folder, and the same
metrics to TensorBoard (``tb/quick_eval``, tags ``quick_eval/<scenario>/<metric>``) with robot-steps as
the x axis. It only needs the trainer's ``policy`` and ``counters``, never the trainer itself.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

from mrtanav.env.config import load_scenario
from mrtanav.eval.metrics import METRICS, compute_metrics
from mrtanav.eval.protocol import run_protocol
from mrtanav.eval.splits import check_validation
from mrtanav.policies.inference import training_forward
from mrtanav.utils.files import atomic_write


def fields() -> tuple[str, ...]:
    """quick_eval.csv columns: counters, then every registered metric marked ``quick``, the wall
    time, and the setting it ran on (the record of which validation runs chose anything)."""
    return ("iteration", "robot_steps", "wall_time_s", "episodes",
            *(m.name for m in METRICS.values() if m.quick), "eval_wall_s", "scenario", "seed", "sim_hours")


class QuickEval:
    def __init__(self, out: str | Path, every: int, scenario: str = "paper-random-goals", sim_hours: float = 0.25,
                 num_envs: int = 32, seed: int = 12345, tensorboard: bool = True):
        self.path = Path(out) / "quick_eval.csv"
        self.tensorboard, self.tb = tensorboard, None
        self.every, self.sim_hours, self.num_envs, self.seed = every, sim_hours, num_envs, seed
        self.scenario = load_scenario(scenario)
        check_validation(self.scenario.name, seed, "train --eval-every")  # never a test setting
        self.fields = fields()

    def begin(self, start_iteration: int, start_steps: int = 0) -> None:
        """Called by ``train`` once the run folder passed its checks (and is locked): keep the rows
        up to the checkpoint's iteration, drop those an interrupted session wrote after it (from
        TensorBoard too: events past ``start_steps`` robot-steps are purged)."""
        self._trim(start_iteration)
        if self.tensorboard:
            from torch.utils.tensorboard import SummaryWriter

            self.tb = SummaryWriter(str(self.path.parent / "tb" / "quick_eval"),
                                    purge_step=start_steps + 1 if start_steps else None)

    def close(self) -> None:
        if self.tb is not None:
            self.tb.close()
            self.tb = None

    def _trim(self, keep_through: int) -> None:
        if not self.path.exists():
            return
        with open(self.path, newline="") as fh:
            rows = [r for r in csv.DictReader(fh) if int(r["iteration"]) <= keep_through]
        self._write(rows, "w")

    def _write(self, rows: list[dict[str, Any]], mode: str) -> None:
        """``mode`` "w" rewrites the file atomically, "a" appends (with a header if the file is new).
        A file written before a quick metric was added (another header) is first rewritten with
        the current columns, its rows keeping their values and leaving the new columns empty."""
        if mode == "a" and self.path.exists() and self._header() != list(self.fields):
            with open(self.path, newline="") as fh:
                rows = list(csv.DictReader(fh)) + rows
            mode = "w"
        if mode == "w" or not self.path.exists():
            def write(fh) -> None:  # noqa: ANN001
                w = csv.DictWriter(fh, self.fields, extrasaction="ignore")
                w.writeheader()
                w.writerows(rows)

            atomic_write(self.path, write, newline="")
            return
        with open(self.path, "a", newline="") as fh:
            csv.DictWriter(fh, self.fields, extrasaction="ignore").writerows(rows)

    def _header(self) -> list[str]:
        with open(self.path, newline="") as fh:
            return next(csv.reader(fh), [])

    def __call__(self, trainer: Any, row: dict[str, Any]) -> dict[str, Any] | None:
        it = trainer.counters.iteration
        if it % self.every:
            return None
        with training_forward():  # the training record must not depend on the inference layout
            res = run_protocol(trainer.policy, self.scenario, self.sim_hours, num_envs=self.num_envs,
                               seed=self.seed, device=trainer.policy.device)
        if res.interrupted:  # Ctrl-C during the evaluation stops the training too
            raise KeyboardInterrupt
        n_in = trainer.policy.n_goals_input or self.scenario.G
        m = compute_metrics(res.log, self.scenario.robot.v_max, n_in, n_boot=1,
                            goal_radius=self.scenario.task.goal_radius)
        out = {"iteration": it, "robot_steps": trainer.counters.robot_steps,
               "wall_time_s": round(trainer.counters.wall_time_s, 2), "episodes": res.log.n_episodes,
               **{k: round(float(m[k]), 5) for k in self.fields[4:-4]}, "eval_wall_s": round(res.wall_s, 2),
               "scenario": self.scenario.name, "seed": self.seed, "sim_hours": self.sim_hours}
        self._write([out], "a")
        if self.tb is not None:
            for k in ("episodes", *self.fields[4:-4]):
                self.tb.add_scalar(f"quick_eval/{self.scenario.name}/{k}", float(out[k]), out["robot_steps"])
            self.tb.flush()
        return out
