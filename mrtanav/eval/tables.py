"""The markdown tables of evaluations: Table 3's layout, and how a TAI figure must be read."""

from __future__ import annotations

import math

from mrtanav.eval.paper_table import PAPER_TABLE3, table_columns
from mrtanav.eval.splits import split_label
from mrtanav.utils.markdown import table


def tai_warning(row: dict) -> str | None:
    """Why a TAI figure misleads on its own, or None: Eq. 14 counts only Category B, so TAI stays
    near 1 for a policy whose episodes mostly time out or end in wall (A) / moving-obstacle (C)
    collisions. Warned when success is below 50% or more than half the episodes time out."""
    success, timeouts = row.get("success_rate"), row.get("timeout_pct")
    if success is not None and math.isfinite(success) and success < 0.5:
        return "success < 50%"
    if timeouts is not None and math.isfinite(timeouts) and timeouts > 50.0:
        return "most episodes time out"
    return None


def tai_note(row: dict) -> str:
    """What a TAI figure must be read with: the success rate, and a warning (:func:`tai_warning`)."""
    success = row.get("success_rate")
    if success is None or not math.isfinite(success):
        return ""
    why = tai_warning(row)
    warn = f"; **{why}: TAI alone misleads**" if why else ""
    return f" (at {100 * success:.3g}% success{warn})"


def markdown_table(results: list[dict], with_paper: bool = False) -> str:
    """Table 3's layout (markdown) of result rows; with ``with_paper``, the paper's published rows too."""
    rows = list(results)
    if with_paper:
        rows += [{"method": k, **v} for k, v in PAPER_TABLE3.items()]
    columns = table_columns()
    with_split = any("split" in r for r in rows)  # what the numbers may be read as (docs/splits.md)
    head = ["method", *(label for _, label, _ in columns), *(["split"] if with_split else [])]
    body = [[r.get("method"), *(_cell(r, key, scale) for key, _, scale in columns),
             *([split_label(r["split"]) if "split" in r else "-"] if with_split else [])] for r in rows]
    return "\n".join(table(head, "l" + "r" * len(columns) + ("l" if with_split else ""), body))


def _cell(r: dict, key: str, scale: float) -> str:
    """One figure of a row in Table 3's format, with its CI; why it is missing, or ``-``."""
    v = r.get(key)
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return r.get(f"{key}_na") or "-"  # why it is missing, e.g. "n/a: episodes not kept"
    text = f"{v * scale:.0f}" if key in ("episodes", "episodes_per_2h") else f"{v * scale:.3g}"
    ci = r.get(f"{key}_ci95")
    if ci and all(c is not None and math.isfinite(c) for c in ci) and key != "episodes":
        text += f" [{ci[0] * scale:.3g}, {ci[1] * scale:.3g}]"
    if key == "tai":
        text += tai_note(r)
    return text


# the columns of the terminal table of ``mrtanav compare`` (table.md keeps every column)
TERMINAL_COLUMNS = ("episodes", "success_rate", "solved_rate", "collision_pct", "timeout_pct", "extra_time_s", "tai")


def terminal_table(results: list[dict], with_paper: bool = False, table_md: str | None = None) -> str:
    """A narrow table of result rows for the terminal: method and :data:`TERMINAL_COLUMNS` (values
    without CIs; a TAI that misleads on its own says why), then a line saying where every column is:
    ``table_md`` (the file's path), or how to write it."""
    rows = list(results) + ([{"method": k, **v} for k, v in PAPER_TABLE3.items()] if with_paper else [])
    columns = [(key, label, scale) for key, label, scale in table_columns() if key in TERMINAL_COLUMNS]
    head = ["method", *(label for _, label, _ in columns)]
    body = [[r.get("method"), *(_short(r, key, scale) for key, _, scale in columns)] for r in rows]
    where = (f"all columns, with 95% CIs, in {table_md}" if table_md
             else "every column with 95% CIs: pass --out DIR to write table.md")
    return "\n".join([*table(head, "l" + "r" * len(columns), body), "", f"({where})"])


def _short(r: dict, key: str, scale: float) -> str:
    """One figure of a row without its CI (a TAI with the reason it misleads, if it does), or ``-``."""
    v = r.get(key)
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    text = f"{v * scale:.0f}" if key == "episodes" else f"{v * scale:.3g}"
    why = tai_warning(r) if key == "tai" else None
    return f"{text} ({why})" if why else text
