"""A training session: fresh or resumed, with logs, periodic/final/Ctrl-C checkpoints."""

from __future__ import annotations

import shutil
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from mrtanav.train.checkpoint import CHECKPOINT_NAME, read_checkpoint
from mrtanav.train.config import TrainConfig, load_train_config
from mrtanav.train.diff import differences
from mrtanav.train.logger import TrainLogger
from mrtanav.train.ppo import iterations_for, learning_rate
from mrtanav.train.trainer import Snapshot, Trainer
from mrtanav.utils.config import ConfigError, to_dict
from mrtanav.utils.files import check_out_folder, write_text
from mrtanav.utils.lock import FolderLock, remove_leftover_temp_files
from mrtanav.utils.progress import phase
from mrtanav.utils.signals import interrupt_guard
from mrtanav.utils.threads import resolve_threads

# run settings that may change when a run is resumed; everything else must match the checkpoint
RESUMABLE = ("total_steps", "device", "threads", "checkpoint_every", "init_from")


class TrainError(ValueError):
    """A training session cannot start (bad output folder, missing checkpoint, config mismatch)."""


def _note_schedule_change(ckpt, cfg: TrainConfig, out: Path) -> None:  # noqa: ANN001 (a Checkpoint)
    """A resume with another budget stretches a decaying learning rate over the new budget: say so,
    with the rate the next iteration had and now has (docs/sweeps.md)."""
    old_steps, new_steps = ckpt.cfg.run.total_steps, cfg.run.total_steps
    if old_steps == new_steps or cfg.ppo.lr_schedule == "constant" or cfg.ppo.lr_final == cfg.ppo.lr:
        return
    it, per = ckpt.counters.iteration, max(1, ckpt.counters.robot_steps // max(1, ckpt.counters.iteration))
    before = learning_rate(cfg.ppo, it, iterations_for(old_steps, per))
    after = learning_rate(cfg.ppo, it, iterations_for(new_steps, per))
    print(f"mrtanav: resuming {out} with {new_steps:,} robot-steps instead of {old_steps:,}: the learning rate "
          f"decays over the new budget, so iteration {it + 1} uses {after:.3g} (it would have used {before:.3g})",
          file=sys.stderr)


def _note_thread_change(before: int | None, now: int | None, out: Path) -> None:
    """A resume on another thread count trains on (its float32 sums are split differently, so the
    weights drift from an uninterrupted run's in the last bits and then apart): say so."""
    if before is not None and now is not None and before != now:
        print(f"mrtanav: {out} was trained with {before} thread(s), resumed with {now}: the result is valid but "
              "not bitwise that of an uninterrupted run (docs/threads.md); pass --threads "
              f"{before} to reproduce it", file=sys.stderr)


def _check_recorded_config(out: Path, expected: dict) -> None:
    """The run folder's ``config.yaml`` must still say what its checkpoint trains with (the
    resumable run settings aside): an edited file would be silently ignored, so it is refused,
    naming the keys."""
    recorded = out / "config.yaml"
    if not recorded.is_file():
        return
    try:
        rec = to_dict(load_train_config(recorded).resolved())
    except (ConfigError, OSError, ValueError) as err:
        raise TrainError(f"--resume: {recorded} no longer loads ({err}); restore it or start a new run") from None
    for k in RESUMABLE:
        rec["run"].pop(k, None)
    for k in ("name", "description"):
        rec.pop(k, None)
    diff = differences(expected, rec, names=("checkpoint", "config.yaml"))
    if diff:
        raise TrainError(f"--resume: {recorded} was changed after the run started ({'; '.join(diff[:6])}); the "
                         "checkpoint trains with its own config: restore the file, or start a new run with the "
                         "new values")


def prepare(config: str | Path | dict | TrainConfig, out: str | Path, steps: int | None = None,
            seed: int | None = None, device: str | None = None, resume: bool = False,
            init_from: str | None = None, threads: int | None = None):
    """Resolve the config and the checkpoint to resume from (or refuse, with the reason). The
    thread count is recorded resolved (``--threads``, else ``run.threads``, else the default)."""
    out = Path(out)
    ckpt_path = out / CHECKPOINT_NAME
    given = load_train_config(config).with_run(total_steps=steps, seed=seed, device=device, init_from=init_from,
                                               threads=threads)
    given = given.with_run(threads=resolve_threads(given.run.threads))
    if given.run.init_from and not Path(given.run.init_from).is_file():
        raise TrainError(f"--init-from: no such file {given.run.init_from}")
    if not resume:
        if ckpt_path.exists():
            raise TrainError(f"{out} already holds a training run (its checkpoint: {ckpt_path}); pass --resume to "
                             "continue it, or choose another --out")
        if (out / "policy.safetensors").exists():  # a finished run whose checkpoint is gone: never delete it
            raise TrainError(f"{out} holds a trained policy ({out / 'policy.safetensors'}); choose another --out")
        return given, None  # a folder without a checkpoint has nothing to resume: it is (re)started
    if not ckpt_path.exists():
        raise TrainError(f"--resume: no checkpoint at {ckpt_path} (no run, or one stopped before its first "
                         "checkpoint: nothing to resume); run without --resume to start it")
    ckpt = read_checkpoint(ckpt_path)
    a, b = to_dict(ckpt.cfg.resolved()), to_dict(given.resolved())  # resolved values, not names
    for k in RESUMABLE:
        a["run"].pop(k), b["run"].pop(k)
    for k in ("name", "description"):
        a.pop(k), b.pop(k)
    diff = differences(a, b)
    if diff:
        raise TrainError("--resume: the given config differs from the checkpoint's: " + "; ".join(diff[:6]))
    _check_recorded_config(out, a)
    cfg = ckpt.cfg.with_run(total_steps=steps if steps is not None else given.run.total_steps, device=device,
                            threads=given.run.threads, checkpoint_every=given.run.checkpoint_every)
    done = ckpt.counters.robot_steps
    if steps is not None and steps < done:  # say so instead of silently training nothing
        raise TrainError(f"--resume: the run in {out} is already at {done:,} robot-steps, past --steps {steps:,}; "
                         "pass a larger --steps to train on")
    _note_schedule_change(ckpt, cfg, out)
    _note_thread_change(ckpt.cfg.run.threads, cfg.run.threads, out)
    if cfg.run.total_steps <= done:  # e.g. killed after its last checkpoint: only the final files are written
        print(f"mrtanav: the run in {out} is already at {done:,} robot-steps (of {cfg.run.total_steps:,}); nothing "
              "to train, writing its final files", file=sys.stderr)
    return cfg, ckpt


def train(config: str | Path | dict | TrainConfig, out: str | Path, steps: int | None = None,
          seed: int | None = None, device: str | None = None, resume: bool = False, quiet: bool = False,
          tensorboard: bool = True,
          on_iteration: Callable[[Trainer, dict], dict[str, Any] | None] | None = None,
          init_from: str | None = None, threads: int | None = None) -> Trainer:
    """Train until ``run.total_steps`` robot-steps, holding ``out``'s lock (a second process is
    refused); writes into ``out``:
    ``checkpoint.safetensors`` (every ``checkpoint_every`` iterations, at the end and on Ctrl-C),
    ``policy.safetensors`` (final weights), ``progress.csv``, ``tb/`` and ``config.yaml``. SIGTERM
    is treated like Ctrl-C (a checkpoint of the last finished iteration, then KeyboardInterrupt).
    ``on_iteration(trainer, row)`` runs after each logged iteration (e.g. a quick evaluation); a
    dict it returns is printed above the progress bar."""
    out = check_out_folder(out, "--out")  # before Path(): Path("") would be the working folder
    with FolderLock(out, "train"):
        return _train_locked(config, out, steps, seed, device, resume, quiet, tensorboard, on_iteration, init_from,
                             threads)


# what a run writes into its folder (a restart before the first checkpoint replaces these)
RUN_FILES = ("progress.csv", "quick_eval.csv", "config.yaml")


def _train_locked(config, out: Path, steps, seed, device, resume, quiet, tensorboard, on_iteration,  # noqa: ANN001
                  init_from, threads) -> Trainer:
    remove_leftover_temp_files(out)  # an interrupted atomic write's leftovers (we hold the lock)
    cfg, ckpt = prepare(config, out, steps, seed, device, resume, init_from, threads)
    if ckpt is None and any((out / f).exists() for f in (*RUN_FILES, "tb")):
        print(f"mrtanav: {out} holds the logs of a run stopped before its first checkpoint; starting it afresh",
              file=sys.stderr)
        for f in RUN_FILES:
            (out / f).unlink(missing_ok=True)
        shutil.rmtree(out / "tb", ignore_errors=True)
    record = yaml.safe_dump(to_dict(cfg.resolved()), sort_keys=False)
    write_text(out / "config.yaml", record)
    with phase("start-up: environments, networks" + (", checkpoint" if ckpt is not None else ""), quiet=quiet):
        trainer = Trainer(cfg)
        if ckpt is not None:
            trainer.restore(ckpt)
    ckpt_path = out / CHECKPOINT_NAME
    c = trainer.counters
    logger = TrainLogger(out, trainer.n_iterations * trainer.robot_steps_per_iteration, c.iteration,
                         c.robot_steps, quiet, record, tensorboard, reward_terms=trainer.env.task.reward_terms)
    saved_at = c.iteration
    snap: Snapshot | None = None
    if on_iteration is not None and hasattr(on_iteration, "begin"):
        on_iteration.begin(c.iteration, c.robot_steps)  # e.g. QuickEval drops rows after the checkpoint, only now

    note = "mrtanav: writing the checkpoint and policy; further interrupts are ignored until they are written"
    with interrupt_guard(note) as guard:  # Ctrl-C, SIGTERM (`kill`, a scheduler) and SIGHUP alike
        try:
            while trainer.counters.iteration < trainer.n_iterations:
                row = trainer.train_iteration(on_step=logger.advance)
                logger.log(row)
                if on_iteration is not None:
                    extra = on_iteration(trainer, row)
                    if extra:
                        logger.message(" ".join(f"{k}={v}" for k, v in extra.items()))
                snap = trainer.snapshot()
                it = trainer.counters.iteration
                if it % cfg.run.checkpoint_every == 0 or it == trainer.n_iterations:
                    with guard.deferred():  # an interrupt during the write takes effect after it
                        trainer.save(ckpt_path, snap)
                        saved_at = it
        except KeyboardInterrupt:
            guard.shield()
            if snap is not None and snap.counters.iteration > saved_at:
                trainer.save(ckpt_path, snap)
                saved_at = snap.counters.iteration
            logger.message(f"interrupted: checkpoint of iteration {saved_at} in {ckpt_path}; continue with --resume")
            raise
        finally:
            logger.close()
            if on_iteration is not None and hasattr(on_iteration, "close"):
                on_iteration.close()
        guard.shield()  # the final files are written whatever arrives now
        if saved_at < trainer.counters.iteration or not ckpt_path.exists():
            trainer.save(ckpt_path)
        trainer.save_policy(out / "policy.safetensors")
    return trainer
