"""A training recipe: explicit stages run one after the other, with no manual stops.

A recipe (``mrtanav/configs/recipes/<name>.yaml``, or any YAML path) names its stages in order.
Each stage is an ordinary training config (bundled name or path) with some keys changed
(``set``, dotted keys as in ``--set``), its own budget in robot-steps and its own learning-rate
schedule, and it starts from the weights the previous stage ended with (``init: previous``;
the optimizer starts fresh, as ``--init-from`` does). ``mrtanav train --recipe NAME --out DIR``
runs them all:

* ``DIR/<k>-<stage name>/`` is stage k's run folder: checkpoint, ``policy.safetensors``,
  ``progress.csv``, ``quick_eval.csv``, ``tb/``, as for ``mrtanav train``;
* ``DIR/policy.safetensors`` is the last stage's policy (written once every stage has finished),
  ``DIR/recipe.yaml`` the recipe as run (stages resolved, seed and changed keys included) and
  ``DIR/stages.json`` each stage's iterations, robot-steps and training wall time.

``--resume`` continues where a stopped recipe was: finished stages are kept, the stage that was
running resumes from its checkpoint, and later stages start when it ends. Changing the recipe and
resuming is refused by each stage's own config check (``mrtanav.train.run.prepare``).

The shipped runs were stopped by hand (``docs/results/README.md``); their recipes restate them as
schedules: each stage's budget is where the run was stopped, and its ``ppo.lr_final`` is the
learning rate the run had reached there, so that the stage decays exactly as the stopped run did.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import yaml

from mrtanav.train.checkpoint import CHECKPOINT_NAME, read_checkpoint
from mrtanav.train.config import CONFIG_DIR, TrainConfig, load_train_config, read_train_config_data, set_keys
from mrtanav.train.dagger_run import DAGGER_NAME, check_stage, imitation_config, train_dagger
from mrtanav.utils.config import ConfigError, from_dict, spec, to_dict
from mrtanav.utils.files import atomic_path, check_out_folder, write_json, write_text
from mrtanav.utils.lock import FolderLock
from mrtanav.utils.yamlio import read_yaml_file

RECIPE_DIR = CONFIG_DIR / "recipes"


@dataclass(frozen=True)
class StageConfig:
    """One stage: a training config with some keys changed, trained for ``steps`` robot-steps."""

    name: str = spec(doc="the stage's name (its folder is <k>-<name>)")
    config: str = spec(doc="a bundled training config name or a YAML path (relative to the recipe file)")
    steps: int = spec(range=(1, 10**13), doc="robot-steps of this stage (run.total_steps)")
    set: dict[str, Any] = spec(default_factory=dict, doc="dotted config keys changed for this stage, e.g. ppo.lr")
    init: str = spec("previous", choices=("previous", "none"),
                     doc="previous: start from the previous stage's final weights (not for the first stage); "
                         "none: fresh weights")
    kind: str = spec("ppo", choices=("ppo", "dagger"),
                     doc="ppo: PPO on the config; dagger: distil the privileged expert into the config's student "
                         "(behaviour cloning, then DAgger rounds; mrtanav/train/dagger_run.py)")
    imitation: dict[str, Any] = spec(default_factory=dict,
                                     doc="a dagger stage's ImitationConfig keys (beta0, beta_decay, steps_per_round, "
                                         "epochs, minibatch_size, lr, buffer_size, student_greedy)")

    def __post_init__(self) -> None:
        if not self.name.replace("-", "").replace("_", "").isalnum():
            raise ConfigError(f"name: {self.name!r}: use letters, digits, - and _ only (it names a folder)")


@dataclass(frozen=True)
class RecipeEvalConfig:
    """The quick evaluations of every stage (validation settings only: time to quality)."""

    every: int = spec(10, range=(0, 10**9), doc="iterations between quick evaluations (0 = off)")
    scenario: str = spec("paper-random-goals", doc="a validation scenario (docs/splits.md)")
    sim_hours: float = spec(0.25, range=(1e-3, 1e3))
    num_envs: int = spec(32, range=(1, 100_000), doc="parallel worlds of each quick evaluation")


@dataclass(frozen=True)
class RecipeConfig:
    name: str = spec("custom")
    description: str = spec("")
    stages: list[StageConfig] = spec(default_factory=list, doc="the stages, in order")
    eval: RecipeEvalConfig = field(default_factory=RecipeEvalConfig)
    base_dir: str = spec("", doc="where relative stage config paths are read from (set when loading)")

    def __post_init__(self) -> None:
        if not self.stages:
            raise ConfigError("stages: a recipe needs at least one stage")
        names = [s.name for s in self.stages]
        if len(set(names)) != len(names):
            raise ConfigError(f"stages: stage names must differ, got {names}")

    def stage_config(self, k: int, seed: int | None = None, changes: dict[str, Any] | None = None
                     ) -> TrainConfig:
        """Stage k's validated training config: its ``set`` keys, then ``changes`` (a sweep's
        setting, applied to every stage), its budget and the seed."""
        st = self.stages[k]
        path = Path(st.config)
        if path.suffix and not path.is_absolute() and self.base_dir:
            path = Path(self.base_dir) / path
        data = read_train_config_data(str(path) if path.suffix else st.config)
        data = set_keys(data, {**st.set, **(changes or {})}, f"stages[{k}].set")
        cfg = load_train_config(data).with_run(total_steps=st.steps, seed=seed)
        return replace(cfg, name=f"{self.name}/{st.name}")

    def folder(self, out: Path, k: int) -> Path:
        return out / f"{k + 1}-{self.stages[k].name}"


def recipe_names() -> list[str]:
    return sorted(p.stem for p in RECIPE_DIR.glob("*.yaml"))


def load_recipe(recipe: str | Path | dict) -> RecipeConfig:
    """A bundled recipe name, a YAML path or a mapping, validated (every stage's config too)."""
    if isinstance(recipe, dict):
        data, base = recipe, ""
    else:
        path = Path(recipe)
        if not path.suffix and (RECIPE_DIR / f"{recipe}.yaml").exists():
            path = RECIPE_DIR / f"{recipe}.yaml"
        if not path.is_file():
            raise ConfigError(f"recipe {str(recipe)!r} is neither a file nor a bundled name; bundled: {recipe_names()}")
        data, base = read_yaml_file(path, "recipe"), str(path.resolve().parent)
        data.setdefault("name", path.stem)
    rec = from_dict(RecipeConfig, {**data, "base_dir": data.get("base_dir") or base})
    for k, st in enumerate(rec.stages):
        try:
            cfg = rec.stage_config(k)
            if st.kind == "dagger":
                imitation_config(st.imitation)
                check_stage(cfg)
            elif st.imitation:
                raise ConfigError("imitation: only a dagger stage takes imitation keys")
        except ConfigError as err:
            raise ConfigError(f"stages[{k}] ({rec.stages[k].name}): {err}") from None
    return rec


def _stage_done(folder: Path, steps: int) -> bool:
    ckpt = folder / CHECKPOINT_NAME
    if not (folder / "policy.safetensors").is_file() or not ckpt.is_file():
        return False
    return read_checkpoint(ckpt).counters.robot_steps >= steps


def train_recipe(recipe: str | Path | dict | RecipeConfig, out: str | Path, seed: int | None = None,
                 resume: bool = False, changes: dict[str, Any] | None = None, quiet: bool = False,
                 threads: int | None = None, device: str | None = None,
                 make_hook: Callable[[Path, RecipeEvalConfig], Any] | None = None,
                 log: Callable[[str], None] = print) -> dict:
    """Run every stage of ``recipe`` into ``out`` (see the module doc); returns ``stages.json``'s
    record. ``make_hook(stage_folder, eval_config)`` gives each stage's ``on_iteration`` callback
    (the CLI passes the quick evaluation; training itself does not import the evaluation)."""
    from mrtanav.train.run import TrainError, train

    rec = recipe if isinstance(recipe, RecipeConfig) else load_recipe(recipe)
    out = check_out_folder(out, "--out")
    with FolderLock(out, "recipe"):
        if not resume and any(rec.folder(out, k).exists() for k in range(len(rec.stages))):
            raise TrainError(f"{out} already holds stages of a recipe run; pass --resume to continue it, or choose "
                             "another --out")
        configs = [rec.stage_config(k, seed, changes) for k in range(len(rec.stages))]
        record = {"recipe": rec.name, "description": rec.description, "seed": configs[0].run.seed,
                  "changes": changes or {}, "eval": to_dict(rec.eval),
                  "stages": [{"name": s.name, "folder": rec.folder(out, k).name, "steps": s.steps, "init": s.init,
                              "config": to_dict(configs[k].resolved())} for k, s in enumerate(rec.stages)]}
        write_text(out / "recipe.yaml", yaml.safe_dump(record, sort_keys=False))
        rows = []
        for k, (st, cfg) in enumerate(zip(rec.stages, configs)):
            folder = rec.folder(out, k)
            init = str(rec.folder(out, k - 1) / "policy.safetensors") if st.init == "previous" and k > 0 \
                else None
            if _stage_done(folder, st.steps):
                log(f"stage {k + 1}/{len(rec.stages)} {st.name}: finished earlier, kept")
            else:
                log(f"stage {k + 1}/{len(rec.stages)} {st.name}: {st.steps:,} robot-steps"
                    + (f", from {init}" if init else ""))
                go_on = (folder / CHECKPOINT_NAME).is_file()
                if st.kind == "dagger":
                    dcfg = cfg.with_run(init_from=init, threads=threads, device=device)
                    train_dagger(dcfg, imitation_config(st.imitation), folder,
                                 resume=(folder / DAGGER_NAME).is_file(), quiet=quiet)
                else:
                    hook = make_hook(folder, rec.eval) if make_hook is not None and rec.eval.every else None
                    train(cfg.with_run(init_from=init), folder, resume=go_on, quiet=quiet, on_iteration=hook,
                          threads=threads, device=device)
            c = read_checkpoint(folder / CHECKPOINT_NAME).counters
            rows.append({"stage": st.name, "folder": folder.name, "iterations": c.iteration,
                         "robot_steps": c.robot_steps, "wall_time_s": round(c.wall_time_s, 2)})
        with atomic_path(out / "policy.safetensors") as tmp:
            tmp.write_bytes((rec.folder(out, len(rec.stages) - 1) / "policy.safetensors").read_bytes())
        summary = {"recipe": rec.name, "seed": record["seed"], "changes": record["changes"], "stages": rows,
                   "robot_steps": sum(r["robot_steps"] for r in rows),
                   "wall_time_s": round(sum(r["wall_time_s"] for r in rows), 2)}
        write_json(out / "stages.json", summary)
        return summary


def read_stages(out: str | Path) -> dict:
    """``stages.json`` of a finished recipe run."""
    return json.loads((Path(out) / "stages.json").read_text(encoding="utf-8"))
