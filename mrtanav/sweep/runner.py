"""``mrtanav sweep``: every trial of a spec as an ordinary run folder, scheduled by Ray Tune.

Written into ``--out``:

* ``sweep.yaml``: the spec as run (resolved), its settings and its trials (id, setting, seed,
  changed keys). A resumed sweep must have the same record (only ``resources``,
  ``max_concurrent`` and ``threads`` may change): it runs exactly the same trials.
* ``trials/<id>/``: the trial's recipe run (``mrtanav train --recipe`` layout: one folder per
  stage, checkpoints, ``progress.csv``, ``quick_eval.csv``, ``tb/``, ``policy.safetensors``),
  ``final/<scenario>-seed<k>/`` (its final evaluations: ``results.json`` and the usual files; a
  scenario given as a YAML path by its stem, :func:`final_folders`, never outside ``--out``) and,
  once all of that is done, ``trial.json``. ``status.json`` is written by the driver when a trial
  ends any other way (stopped early by ASHA, or failed, with the error).
* ``ray/``: Ray Tune's own experiment folder (its logs; mrtanav does not resume from it).

Resuming (``--resume``) does not depend on Ray's state: trials with a ``trial.json`` or stopped
early are kept, every other trial is started again and continues from its own checkpoints (a
stage resumes where it stopped, a final evaluation already written is read back). ASHA's rungs
then start from the trials that are still running. Without ``--address`` Ray runs on this machine
(``ray.init`` with this machine's cores); with it, the sweep joins that cluster, and ``--out`` must
be a folder every node sees at the same path (trials write their run folders there).
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import yaml

from mrtanav.eval.evaluated import scenario_folders
from mrtanav.sweep.spec import SweepConfig, load_sweep, setting_label
from mrtanav.train.diff import differences
from mrtanav.train.recipe import RecipeEvalConfig
from mrtanav.utils.config import from_dict, to_dict
from mrtanav.utils.files import check_out_folder, write_json, write_text
from mrtanav.utils.lock import FolderLock

SWEEP_RECORD = "sweep.yaml"


def plan(sw: SweepConfig) -> dict:
    """The record of what ``sw`` runs: its settings and trials (a trial = a setting x a seed)."""
    settings = sw.settings()
    trials = [{"id": f"s{i}-seed{seed}", "setting": i, "seed": seed, "changes": {**sw.set, **ch}}
              for i, ch in enumerate(settings) for seed in sw.seeds]
    return {"spec": to_dict(sw), "settings": [{"index": i, "label": setting_label(ch), "changes": ch}
                                              for i, ch in enumerate(settings)], "trials": trials}


def trial_label(record: dict, trial_id: str) -> str:
    """The setting of trial ``trial_id`` of ``record`` (:func:`plan`), e.g. ``ppo.lr=0.0005`` (``base``: none)."""
    t = next((x for x in record["trials"] if x["id"] == trial_id), None)
    if t is None:
        ids = [x["id"] for x in record["trials"]]
        raise ValueError(f"trial {trial_id!r}: not a trial of this sweep (expected one of "
                         f"{', '.join(ids[:6])}{', ...' if len(ids) > 6 else ''})")
    return record["settings"][t["setting"]]["label"]


def trial_name(record: dict, trial_id: str, width: int = 80) -> str:
    """The name Ray Tune shows for a trial: its id (setting and seed) and its setting's values,
    e.g. ``s1-seed0 ppo.lr=0.0005``, cut to ``width`` characters."""
    name = f"{trial_id} {trial_label(record, trial_id)}"
    return name if len(name) <= width else name[:width - 3] + "..."


def trial_dirname(record: dict, trial_id: str) -> str:
    """:func:`trial_name` as a folder name for Ray's own trial folders (no ``/``, spaces or commas)."""
    return re.sub(r"[^A-Za-z0-9._=+-]+", "_", trial_name(record, trial_id)).strip("_")


def param_space(record: dict, pending: list[str]) -> dict:
    """What Ray Tune searches: the ``pending`` trial ids (a grid), and each one's setting, so that
    Tune's tables and its "best trial" line name the values (``setting``) and not only the id."""
    from ray import tune

    labels = {tid: trial_label(record, tid) for tid in pending}
    return {"trial": tune.grid_search(list(pending)),
            "setting": tune.sample_from(lambda config: labels[config["trial"]])}


# spec keys that may change when a sweep is resumed: how trials are placed, not what they run
PLACEMENT = ("resources", "max_concurrent", "threads")


def _identity(record: dict) -> dict:
    """What a resumed sweep must keep: the record without its placement keys. The recorded spec is
    read through today's SweepConfig, so a key added since (e.g. ``final.shield``) takes its default,
    which is the behaviour the sweep was started with; a record it cannot read is compared as it is."""
    spec = record.get("spec", {})
    try:
        spec = to_dict(from_dict(SweepConfig, spec))
    except (ValueError, TypeError):  # ConfigError is a ValueError: the comparison names the difference
        pass
    return {**record, "spec": {k: v for k, v in spec.items() if k not in PLACEMENT}}


def trial_state(out: Path, trial_id: str) -> str:
    """finished, stopped (early, by the scheduler), failed or pending."""
    folder = out / "trials" / trial_id
    if (folder / "trial.json").is_file():
        return "finished"
    try:
        status = json.loads((folder / "status.json").read_text(encoding="utf-8"))["status"]
    except (OSError, ValueError, KeyError, TypeError):  # none, or not a whole record: the trial runs again
        return "pending"
    return status if status in ("stopped", "failed") else "pending"


def final_folders(scenarios: list[str]) -> dict[str, str]:
    """The folder name, inside a trial's ``final/``, of each final scenario (:func:`scenario_folders`:
    a bundled name as it is, a YAML path by its sanitized stem, de-duplicated), so that every
    evaluation stays inside the trial's folder."""
    return scenario_folders(scenarios)


def run_finals(sw: SweepConfig, folder: Path, device: str) -> dict[str, dict[str, dict]]:
    """A trained trial's final evaluations, each in ``folder/final/<name>-seed<k>/`` (behind the
    shield: ``<name>+shield-seed<k>/``; :func:`final_folders`; one already written whole is read back):
    ``{column: {seed: metrics}}``, a column being a scenario or ``<scenario>+shield``
    (:meth:`FinalConfig.columns`)."""
    from mrtanav.eval.evaluated import load_results
    from mrtanav.eval.metrics import METRICS
    from mrtanav.eval.run import evaluate

    def read_back(where: Path) -> dict | None:  # one a stopped trial finished, whole; else None (run again)
        try:
            return load_results(where) if (where / "results.json").is_file() else None
        except ValueError:
            return None

    final: dict[str, dict[str, dict]] = {}
    names = final_folders(list(sw.final.scenarios))
    for column, scen, suffix in sw.final.columns():
        for seed in sw.final.seeds:
            where = folder / "final" / f"{names[scen]}{suffix}-seed{seed}"
            res = read_back(where) or evaluate(str(folder / "policy.safetensors") + suffix, scen, sw.final.sim_hours,
                                               where, num_envs=sw.final.num_envs, seed=seed, device=device,
                                               overwrite=True)
            final.setdefault(column, {})[str(seed)] = {k: res[k] for k in ("episodes", *METRICS) if k in res}
    return final


def run_trial(config: dict, out: str, record: dict) -> None:
    """One trial, in a Ray worker: train its recipe (resuming), evaluate it, write trial.json.
    Reports the score to Ray Tune after each quick evaluation, and once more at the end."""
    from ray import tune

    from mrtanav.eval.periodic import QuickEval
    from mrtanav.train.recipe import train_recipe

    sw = from_dict(SweepConfig, record["spec"])
    t = next(x for x in record["trials"] if x["id"] == config["trial"])
    folder = Path(out) / "trials" / t["id"]
    folder.mkdir(parents=True, exist_ok=True)
    s = sw.score
    rec = replace(sw.recipe_config(), eval=RecipeEvalConfig(every=s.every, scenario=s.scenario,
                                                            sim_hours=s.sim_hours, num_envs=s.num_envs))
    last: dict[str, Any] = {}

    def make_hook(stage_folder: Path, e: RecipeEvalConfig) -> Callable:
        quick = QuickEval(stage_folder, e.every, e.scenario, e.sim_hours, num_envs=e.num_envs)

        class Reporting:  # QuickEval, and each of its rows to Tune
            begin, close = quick.begin, quick.close

            def __call__(self, trainer: Any, row: dict) -> dict | None:
                got = quick(trainer, row)
                if got is not None:
                    last.update(got, stage=stage_folder.name, score=float(got[s.metric]))
                    tune.report({k: v for k, v in last.items() if isinstance(v, (int, float, str))})
                return got

        return Reporting()

    device = "cuda" if sw.resources.gpu > 0 else "cpu"
    summary = train_recipe(rec, folder, seed=t["seed"], resume=(folder / "recipe.yaml").is_file(),
                           changes=t["changes"], quiet=True, threads=sw.threads, device=device,
                           make_hook=make_hook, log=lambda m: None)
    final = run_finals(sw, folder, device)
    write_json(folder / "trial.json", {**t, "label": record["settings"][t["setting"]]["label"], "training": summary,
                                       "final": final, "final_sim_hours": sw.final.sim_hours})
    tune.report({**{k: v for k, v in last.items() if isinstance(v, (int, float, str))},
                 "score": last.get("score", float("nan")), "trial_finished": 1})


def _callback(out: Path, log: Callable[[str], None], total: int):  # noqa: ANN202 - a ray.tune.Callback
    from ray.tune import Callback

    class Status(Callback):
        """The driver's record of trials that end without a trial.json (stopped early, failed)."""

        def on_trial_complete(self, iteration: int, trials: list, trial: Any, **info: Any) -> None:
            tid = trial.config["trial"]
            if trial_state(out, tid) != "finished":
                (out / "trials" / tid).mkdir(parents=True, exist_ok=True)
                write_json(out / "trials" / tid / "status.json",
                           {"status": "stopped", "last_result": _plain(trial.last_result)})
            done = sum(trial_state(out, t.config["trial"]) != "pending" for t in trials)
            log(f"trial {tid}: {trial_state(out, tid)}, score {trial.last_result.get('score')} "
                f"({done}/{total} of this session's trials ended)")

        def on_trial_error(self, iteration: int, trials: list, trial: Any, **info: Any) -> None:
            tid = trial.config["trial"]
            err = str(getattr(trial, "error_file", "") or "see the Ray log")
            (out / "trials" / tid).mkdir(parents=True, exist_ok=True)  # it may have failed before making it
            write_json(out / "trials" / tid / "status.json", {"status": "failed", "error": err})
            log(f"trial {tid}: failed ({err}); --resume starts it again")

    return Status()


def _plain(d: dict) -> dict:
    return {k: v for k, v in (d or {}).items() if isinstance(v, (int, float, str, bool))}


def _select_seeds(sw: SweepConfig, seeds: list[int] | None) -> SweepConfig:
    """``sw`` with only ``seeds`` of its training seeds (all of them when ``seeds`` is None)."""
    if seeds is None:
        return sw
    extra = sorted(set(seeds) - set(sw.seeds))
    if extra or not seeds or len(set(seeds)) != len(seeds):
        raise ValueError(f"--seeds {' '.join(map(str, seeds))}: expected distinct seeds among the spec's "
                         f"{sw.seeds}" + (f" ({extra} are not)" if extra else ""))
    return replace(sw, seeds=[s for s in sw.seeds if s in seeds])


def _check_record(out: Path, path: Path, record: dict, resume: bool) -> None:
    """Refuse to start over an existing sweep, or to resume one whose record differs from ``record``."""
    if path.exists() and not resume:
        raise ValueError(f"{out} already holds a sweep ({path}); pass --resume to continue it, or choose "
                         "another --out")
    if resume:
        if not path.exists():
            raise ValueError(f"--resume: no sweep in {out} (no {SWEEP_RECORD})")
        old = yaml.safe_load(path.read_text(encoding="utf-8"))
        changed = differences(_identity(old), _identity(yaml.safe_load(yaml.safe_dump(record, sort_keys=False))),
                              names=("recorded", "now"))
        if changed:
            shown = "; ".join(c if len(c) <= 160 else c[:157] + "..." for c in changed[:3])
            raise ValueError(f"--resume: the spec differs from the one {out} was started with ({path}): {shown}; "
                             f"only {', '.join(PLACEMENT)} may change (start a new sweep in another --out)")


def _tune(sw: SweepConfig, out: Path, record: dict, pending: list[str], address: str | None, quiet: bool,
          log: Callable[[str], None]) -> None:
    """Run the ``pending`` trials with Ray Tune (on this machine, or joining the cluster at ``address``)."""
    import ray
    from ray import tune

    if address:
        ray.init(address=address, log_to_driver=not quiet)
    else:
        ray.init(num_cpus=os.cpu_count(), num_gpus=None, include_dashboard=False, log_to_driver=not quiet)
    try:
        s = sw.score
        scheduler = None
        if sw.asha is not None:
            from ray.tune.schedulers import ASHAScheduler

            scheduler = ASHAScheduler(grace_period=sw.asha.grace_period, max_t=sw.asha.max_t,
                                      reduction_factor=sw.asha.reduction_factor)
        trainable = tune.with_resources(tune.with_parameters(run_trial, out=str(out), record=record),
                                        {"cpu": sw.resources.cpu, "gpu": sw.resources.gpu})
        tuner = tune.Tuner(
            trainable, param_space=param_space(record, pending),
            tune_config=tune.TuneConfig(metric="score", mode=s.mode, scheduler=scheduler,
                                        max_concurrent_trials=sw.max_concurrent,
                                        trial_name_creator=lambda t: trial_name(record, t.config["trial"]),
                                        trial_dirname_creator=lambda t: trial_dirname(record, t.config["trial"])),
            run_config=tune.RunConfig(name=sw.name, storage_path=str(out / "ray"), verbose=0 if quiet else 1,
                                      callbacks=[_callback(out, log, len(pending))],
                                      failure_config=tune.FailureConfig(max_failures=0)))
        tuner.fit()
    finally:
        ray.shutdown()


def run_sweep(spec_path: str | Path | dict, out: str | Path, address: str | None = None, resume: bool = False,
              quiet: bool = False, log: Callable[[str], None] = print, seeds: list[int] | None = None) -> dict:
    """Run (or continue, ``resume``) the sweep of ``spec_path`` into ``out``; returns
    ``{trial id: state}`` once Ray Tune has ended every trial of this session. ``seeds``: only these
    of the spec's training seeds (recorded as the sweep's seeds)."""
    try:
        import ray  # noqa: F401 - checked here, used by _tune
        from ray import tune  # noqa: F401
    except ImportError:
        raise ValueError("sweep needs Ray Tune: pip install 'mrtanav[ray]'") from None
    sw = _select_seeds(load_sweep(spec_path), seeds)
    out = check_out_folder(out, "--out").resolve()
    with FolderLock(out, "sweep"):
        record = plan(sw)
        path = out / SWEEP_RECORD
        _check_record(out, path, record, resume)
        write_text(path, yaml.safe_dump(record, sort_keys=False))
        pending = [t["id"] for t in record["trials"] if trial_state(out, t["id"]) not in ("finished", "stopped")]
        kept = len(record["trials"]) - len(pending)
        log(f"sweep {sw.name}: {len(record['settings'])} settings x {len(sw.seeds)} seeds = "
            f"{len(record['trials'])} trials" + (f"; {kept} ended earlier, kept" if kept else ""))
        if pending:
            _tune(sw, out, record, pending, address, quiet, log)
        states = {t["id"]: trial_state(out, t["id"]) for t in record["trials"]}
        left = any(v in ("failed", "pending") for v in states.values())
        only = "" if seeds is None else " --seeds " + " ".join(map(str, sw.seeds))
        again = f"; continue with: mrtanav sweep {spec_path} --out {out}{only} --resume" if left and not \
            isinstance(spec_path, dict) else ""
        log("sweep: " + ", ".join(f"{sum(v == k for v in states.values())} {k}"
                                  for k in ("finished", "stopped", "failed", "pending") if k in states.values())
            + f"; report: mrtanav sweep-report {out}" + again)
        return states
