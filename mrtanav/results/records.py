"""Typed records of the results files, validated when read.

* :class:`EvalResult`: ``results.json`` of one evaluation (``mrtanav eval --out``), also each
  per-seed row of a comparison's ``summary.json``;
* :class:`PooledRow`: one method on one scenario pooled over seeds (``methods`` of a comparison's
  ``summary.json``, ``rows`` of ``family.json``);
* :class:`ComparisonSummary`: a comparison's ``summary.json`` (``mrtanav compare --out``);
* :class:`ShippedSummary`: ``docs/results/summary.json``, the shipped policy's training record and
  its evaluation on every setting (``tools/ship_policy.py``, ``tools/eval_shipped.py``);
* :class:`FamilyTable`: ``family.json`` (``mrtanav compare --family``), or, while the family is
  still running, the finished scenarios' ``summary.json`` files (``partial``).

``load(path)`` / ``from_json(data, where)`` refuse an unknown key, a missing key or a value of the
wrong type with one line naming the key and the file (:class:`RecordError`). The checks and the
schema of ``results.json`` live with its reader, :mod:`mrtanav.eval.evaluated` (re-exported here). Records keep the
validated mapping and read like it (``record["success_rate"]``), so tables format the stored values.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mrtanav.eval.evaluated import (
    BOOL,
    DICT,
    EVAL_OPTIONAL,
    EVAL_REQUIRED,
    INT,
    LIST,
    NUM,
    STR,
    Kind,
    RecordError,
    check,
    kinds,
    metric_keys,
    read_json,
    scenario_folders,
)
from mrtanav.eval.metrics import METRICS

__all__ = ["BOOL", "DICT", "INT", "LIST", "NUM", "STR", "ComparisonSummary", "EvalResult", "FamilyTable", "Kind",
           "PooledRow", "Record", "RecordError", "ShippedSummary", "check", "read_json"]


@dataclass(frozen=True)
class Record(Mapping[str, Any]):
    """A validated JSON object: reads like the mapping it was made from."""

    data: dict[str, Any]
    where: str = field(default="", compare=False)

    def __getitem__(self, key: str) -> Any:
        return self.data[key]

    def __iter__(self):  # noqa: ANN204
        return iter(self.data)

    def __len__(self) -> int:
        return len(self.data)

    @classmethod
    def from_json(cls, data: Any, where: str | Path = "record") -> Record:
        return cls(cls.validate(data, str(where)), str(where))

    @classmethod
    def load(cls, path: str | Path) -> Record:
        return cls.from_json(read_json(path), path)

    @classmethod
    def validate(cls, data: Any, where: str) -> dict[str, Any]:
        raise NotImplementedError


_EVAL_REQUIRED, _EVAL_OPTIONAL = EVAL_REQUIRED, EVAL_OPTIONAL  # results.json (mrtanav.eval.evaluated)
_POOLED_REQUIRED = {**kinds(method="string", description="string", scenario="string", seeds="list",
                             sim_hours_per_seed="number", episodes="integer", n_goals_input="integer",
                             split="object"), **metric_keys()}
_POOLED_OPTIONAL = {**{f"{m}_seed_std": Kind(NUM, True) for m in METRICS}, **kinds(solved_rate_na="string",
                                                                                   N="integer")}


class EvalResult(Record):
    """``results.json``: one policy, one scenario, one seed."""

    @classmethod
    def validate(cls, data: Any, where: str) -> dict[str, Any]:
        return check(data, _EVAL_REQUIRED, _EVAL_OPTIONAL, where)


class PooledRow(Record):
    """One method on one scenario, pooled over seeds (``makespan_vs_<reference>`` in a family's rows)."""

    @classmethod
    def validate(cls, data: Any, where: str) -> dict[str, Any]:
        return check(data, _POOLED_REQUIRED, _POOLED_OPTIONAL, where, {"makespan_vs_": Kind(NUM, True)})


def _rows(cls: type[Record], rows: Iterable[Any], where: str) -> list[Record]:
    return [cls.from_json(r, f"{where} row {i}") for i, r in enumerate(rows)]


class ComparisonSummary(Record):
    """A comparison's ``summary.json``: pooled rows (``methods``) and every seed's (``per_seed``)."""

    @classmethod
    def validate(cls, data: Any, where: str) -> dict[str, Any]:
        check(data, kinds(scenario="string", sim_hours_per_seed="number", seeds="list", num_envs="integer",
                           methods="list", per_seed="object", metrics="list"), {}, where)
        return {**data, "methods": _rows(PooledRow, data["methods"], f"{where} methods"),
                "per_seed": {m: _rows(EvalResult, rs, f"{where} per_seed {m}") for m, rs in data["per_seed"].items()}}

    def method(self, name: str) -> PooledRow | None:
        return next((r for r in self["methods"] if r["method"] == name), None)


SHIPPED_SETTINGS = ("paper_test", "random_goals", "scale_2", "stage2")
_SETTING = {**kinds(scenario="string", split="object", split_label="string", seeds="list", episodes="integer",
                     sim_seconds="number"), **metric_keys(per_seed=True)}
_AGGREGATED = ("extra_time_paper_s", "extra_distance_paper_m")  # not among tools/eval_shipped.py's KEYS
_SETTING = {k: v for k, v in _SETTING.items() if k.removesuffix("_per_seed") not in _AGGREGATED}


class ShippedSummary(Record):
    """``docs/results/summary.json``: the shipped policy's training and its evaluation per setting."""

    @classmethod
    def validate(cls, data: Any, where: str) -> dict[str, Any]:
        required = kinds(run="string", commit="string", machine="string", training="object",
                          time_to_paper_level="object?", time_to_targets="object?", targets="object",
                          **{k: "object" for k in SHIPPED_SETTINGS})
        check(data, required, kinds(evaluation_commit="string"), where)
        check(data["training"], kinds(iterations="integer", robot_steps="integer", wall_time_s="number",
                                       stage1="object?"), {}, f"{where} training")
        for k in ("time_to_paper_level", "time_to_targets"):
            if data[k] is not None:
                check(data[k], kinds(iteration="integer", robot_steps="integer", wall_time_s="number"), {},
                      f"{where} {k}")
        for k in SHIPPED_SETTINGS:
            check(data[k], _SETTING, {}, f"{where} {k}")
        return data


class FamilyTable(Record):
    """``family.json``, or a partial table read from the finished scenarios (``partial``, ``done``)."""

    @classmethod
    def validate(cls, data: Any, where: str) -> dict[str, Any]:
        check(data, kinds(family="string", scenarios="list", sim_hours_per_seed="number", seeds="list",
                           num_envs="integer", reference="string", skipped="object", rows="list"), {}, where)
        return {**data, "rows": _rows(PooledRow, data["rows"], f"{where} rows"), "partial": False,
                "done": list(data["scenarios"])}

    @classmethod
    def load_partial(cls, path: str | Path, scenarios: Iterable[str], reference: str | None = None
                     ) -> FamilyTable | None:
        """``path`` (family.json) if it exists, else the rows of every scenario of ``scenarios`` whose
        comparison has finished (``<scenario>/summary.json`` beside it), in that order, with
        ``partial`` True and ``done`` the scenarios read; None while none has finished. ``reference``:
        add each row's ``makespan_vs_<reference>`` (family.json has it)."""
        path = Path(path)
        if path.is_file():
            return cls.load(path)
        rows, first, done = [], None, []
        scenarios = list(scenarios)
        folders = scenario_folders(scenarios)  # where the comparison wrote each (a YAML path by its stem)
        for scen in scenarios:
            sub = path.parent / folders[scen] / "summary.json"
            if not sub.is_file():
                continue
            s = ComparisonSummary.load(sub)
            first, ref = first or s, s.method(reference) if reference else None
            for r in s["methods"]:
                extra = {} if reference is None else {f"makespan_vs_{reference}": (
                    r["makespan_s"] / ref["makespan_s"] if ref and ref["makespan_s"] > 0 else float("nan"))}
                rows.append(PooledRow({**r.data, **extra}, r.where))
            done.append(scen)
        if first is None:
            return None
        return cls({"sim_hours_per_seed": first["sim_hours_per_seed"], "seeds": first["seeds"], "rows": rows,
                    "partial": True, "done": done}, str(path))

    def by_scenario_method(self) -> dict[tuple[str, str], PooledRow]:
        return {(r["scenario"], r["method"]): r for r in self["rows"]}


def solved_share(row: Mapping[str, Any]) -> float:
    """A pooled row's solved share: its own where its episodes were kept, else 1 - (collisions +
    time-outs) / 100, which is the same share when a collision ends the episode (``collision_ends:
    episode``, every bundled scenario): an episode then collides, times out or ends with every robot
    parked (docs/metrics.md)."""
    if row.get("solved_rate") is not None:
        return float(row["solved_rate"])
    return 1.0 - (float(row["collision_pct"]) + float(row["timeout_pct"])) / 100.0
