"""A results table is one file (tests/results/example_table.py): it renders committed records,
judges a target by hand-checkable numbers and splices into exactly its block."""

import json
from pathlib import Path

import pytest

from mrtanav.results.markdown import MarkerError, marker
from tests.mdtable import parse_table
from tests.results.example_table import BLOCK, TOOL, render, seed_rows, spliced


def test_one_row_per_committed_seed_with_the_numbers_of_its_file():
    rows = seed_rows()
    assert [r["seed"] for r in rows] == [0, 1, 2]
    parsed = parse_table(render(rows))
    for row, r in zip(parsed, rows):
        raw = json.loads(Path(r.where).read_text())  # the file itself, not the record
        assert row["episodes"] == str(raw["episodes"])
        assert row["vs the paper"] == ("met" if raw["collision_pct"] <= 8.955 else "**missed**")


def test_it_replaces_exactly_its_block():
    begin, end = marker(BLOCK, TOOL)
    doc = f"# A page\n\nbefore\n{begin}\nold table\n{end}\nafter\n"
    out = spliced(doc, seed_rows())
    assert out.startswith("# A page\n\nbefore\n" + begin + "\n| seed |") and out.endswith(f"{end}\nafter\n")
    assert "old table" not in out and spliced(out, seed_rows()) == out  # regenerating changes nothing
    with pytest.raises(MarkerError, match="appears 0 times"):
        spliced("no markers here", seed_rows())
