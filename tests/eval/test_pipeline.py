"""compare(): one entry for a scenario, a list, a family and finished folders; the same tables and
files as the deprecated entry points it replaces."""

import json

import pytest

from mrtanav.eval import run
from mrtanav.eval.comparison import run_comparison
from mrtanav.eval.family import run_family
from mrtanav.eval.parallel import ProcessExecutor
from mrtanav.eval.pipeline import compare
from mrtanav.eval.settings import EvalSettings
from mrtanav.utils.files import json_safe

METHODS = ["nearest-goal", "hungarian-orca"]
SETTINGS = dict(sim_hours=0.004, seeds=(0,), num_envs=2, quiet=True)


def quiet(_: str) -> None:
    pass


def _json(path) -> str:
    """A written JSON file without its timings and provenance."""
    def strip(x):
        if isinstance(x, dict):
            return {k: strip(v) for k, v in x.items() if k not in ("wall_s", "provenance")}
        return [strip(v) for v in x] if isinstance(x, list) else x
    return json.dumps(strip(json.loads(path.read_text())))


@pytest.mark.slow
def test_one_scenario_equals_run_comparison(tmp_path):
    rows: list[dict] = []
    old = run_comparison(METHODS, "dense-3", 0.004, (0,), tmp_path / "old", num_envs=2, log=quiet, rows_out=rows)
    new = compare(METHODS, "dense-3", EvalSettings(**SETTINGS, out=tmp_path / "new"), log=quiet)
    assert new.text == old and json.dumps(json_safe(new.rows)) == json.dumps(json_safe(rows))
    assert (tmp_path / "new" / "table.md").read_bytes() == (tmp_path / "old" / "table.md").read_bytes()
    page = (tmp_path / "new" / "report.html").read_text()  # a report of folders too, naming every method
    assert all(m in page for m in METHODS) and (tmp_path / "new" / "timeouts.png").is_file()
    assert _json(tmp_path / "new" / "summary.json") == _json(tmp_path / "old" / "summary.json")


@pytest.mark.slow
def test_a_list_equals_run_family(tmp_path):
    old = run_family(METHODS, "dense-3,clutter-2", 0.004, (0,), tmp_path / "old", num_envs=2, log=quiet)
    new = compare(METHODS, ["dense-3", "clutter-2"], EvalSettings(**SETTINGS, out=tmp_path / "new"), log=quiet)
    assert new.text == old == (tmp_path / "new" / "family.md").read_text()
    assert _json(tmp_path / "new" / "family.json") == _json(tmp_path / "old" / "family.json")
    for scen in ("dense-3", "clutter-2"):
        new_md, old_md = (tmp_path / side / scen / "table.md" for side in ("new", "old"))
        assert new_md.read_bytes() == old_md.read_bytes()


@pytest.mark.slow
def test_a_family_equals_run_family():
    old = run_family(["nearest-goal"], "dense", 0.002, (0,), None, num_envs=2, log=quiet)
    new = compare(["nearest-goal"], "dense", EvalSettings(**{**SETTINGS, "sim_hours": 0.002}), log=quiet)
    assert new.text == old and [r["N"] for r in new.rows] == [3, 4, 6, 8]


@pytest.mark.slow
def test_finished_folders_equal_run_compare(tmp_path):
    dirs = []
    for spec in METHODS:
        run.evaluate(spec, "paper-test", 0.005, tmp_path / spec, num_envs=2)
        dirs.append(tmp_path / spec)
    old = run.compare(dirs, out=tmp_path / "old", with_paper=False)
    new = compare(dirs, None, EvalSettings(out=tmp_path / "new", with_paper=False))
    assert new.text == old and [r["method"] for r in new.rows] == METHODS
    assert (tmp_path / "new" / "table.md").read_bytes() == (tmp_path / "old" / "table.md").read_bytes()


def test_refusals(tmp_path):
    with pytest.raises(ValueError, match="give at least one method"):
        compare([], "paper-test", EvalSettings(**SETTINGS))
    with pytest.raises(ValueError, match="--jobs needs --out"):
        compare(METHODS, "paper-test", EvalSettings(**SETTINGS), executor=ProcessExecutor(2))
    with pytest.raises(ValueError, match="names dense-3 more than once"):
        compare(METHODS, ["dense-3", "dense-3"], EvalSettings(**SETTINGS))
    with pytest.raises(ValueError, match="unknown policy|not a policy|nonsense"):
        compare(["nonsense-policy"], "paper-test", EvalSettings(**SETTINGS, out=tmp_path))
    assert not (tmp_path / "runs").exists()  # refused before anything ran
