"""``compare --methods ... --out DIR`` never writes into earlier results unless asked."""

import json

import pytest

from mrtanav.cli import main


def test_non_empty_out_needs_overwrite(tmp_path, capsys):
    out = tmp_path / "cmp"
    out.mkdir()
    (out / "table.md").write_text("earlier results\n")
    args = ["compare", "--methods", "random", "--sim-hours", "0.005", "--seeds", "0", "--envs", "2", "--out",
            str(out), "--quiet"]
    assert main(args) == 2
    assert "is not empty; pass --overwrite" in capsys.readouterr().err
    assert (out / "table.md").read_text() == "earlier results\n"
    assert main([*args, "--overwrite"]) == 0
    assert "random" in (out / "table.md").read_text()


@pytest.mark.slow
def test_resume_of_one_scenario_reads_finished_evaluations_back(tmp_path, monkeypatch):
    """``--resume`` on one scenario (not a family) keeps each finished (method, seed) evaluation."""
    import mrtanav.eval.single as single

    out = tmp_path / "cmp"
    args = ["compare", "--methods", "random", "nearest-goal", "--scenario", "dense-3", "--sim-hours", "0.005",
            "--seeds", "0", "--envs", "2", "--out", str(out), "--quiet"]
    assert main(args) == 0
    first = (out / "table.md").read_text()
    ran = []
    real = single.evaluate_one
    monkeypatch.setattr(single, "evaluate_one", lambda spec, *a, **k: ran.append(spec) or real(spec, *a, **k))
    assert main([*args, "--resume"]) == 0
    assert ran == [] and (out / "table.md").read_text() == first  # both read back: the same table
    assert "paper: ours" not in first  # the paper's Table 3 is of paper-test only


def test_paper_rows_beside_paper_test_only(tmp_path, capsys):
    args = ["compare", "--methods", "random", "--sim-hours", "0.005", "--seeds", "0", "--envs", "2", "--quiet"]
    assert main(args) == 0 and "paper: ours (Elfakharany & Ismail)" in capsys.readouterr().out
    assert main([*args, "--no-paper"]) == 0 and "paper: ours" not in capsys.readouterr().out


def test_a_second_compare_into_a_folder_in_use_is_refused(tmp_path, capsys):
    import os

    from mrtanav.utils.lock import FolderLock

    out = tmp_path / "cmp"
    args = ["compare", "--methods", "random", "--scenario", "paper-test", "--sim-hours", "0.005", "--seeds", "0",
            "--envs", "2", "--out", str(out), "--quiet"]
    with FolderLock(out, "compare"):  # another compare (or an eval) writing there
        assert main(args) == 2
        err = capsys.readouterr().err
        assert f"is in use by process {os.getpid()} (compare" in err and "Traceback" not in err
    assert not (out / "table.md").exists()  # the refused compare wrote nothing
    assert main(args) == 0 and (out / "table.md").exists()  # the folder holds only the released lock: empty


@pytest.mark.parametrize("extra, msg", [(["--seeds", "0", "0"], "--seeds names 0 more than once"),
                                        (["--methods", "random", "random"], "--methods names random more than once"),
                                        (["--scenario", ","], "an empty list of scenarios"),
                                        (["--scenario", "scale-2,scale-2"], "names scale-2 more than once")])
def test_duplicates_and_empty_lists_are_refused(tmp_path, capsys, extra, msg):
    args = ["compare", "--methods", "nearest-goal", "--sim-hours", "0.005", "--envs", "2", "--out",
            str(tmp_path / "cmp"), "--quiet"]
    if extra[0] == "--methods":
        args[1:3] = extra
        extra = []
    code = None
    try:
        code = main([*args, *extra])
    except SystemExit as exc:  # argparse refuses a bad --scenario itself
        code = exc.code
    assert code == 2 and msg in capsys.readouterr().err
    assert not (tmp_path / "cmp" / "table.md").exists()


def test_a_row_of_too_few_episodes_is_warned_once_with_the_fix(capsys):
    args = ["compare", "--methods", "random", "nearest-goal", "--sim-hours", "0.003", "--seeds", "0", "--envs", "2",
            "--quiet", "--no-paper"]
    assert main(args) == 0
    err = capsys.readouterr().err
    for method in ("random", "nearest-goal"):
        line = [x for x in err.splitlines() if x.startswith(f"mrtanav: warning: {method} on paper-test: only ")]
        assert len(line) == 1 and "fewer than 30" in line[0] and "raise --sim-hours" in line[0]


def test_overwrite_removes_the_earlier_comparison_and_keeps_other_files(tmp_path, capsys):
    """An earlier compare of random and nearest-goal, then of random alone with --overwrite: no record,
    figure or row of nearest-goal outlives it (a later report would pick it up); a user's file stays."""
    out = tmp_path / "cmp"
    base = ["--sim-hours", "0.005", "--seeds", "0", "--envs", "2", "--out", str(out), "--quiet", "--no-paper"]
    assert main(["compare", "--methods", "random", "nearest-goal", *base]) == 0
    assert (out / "runs" / "nearest-goal-seed0.json").is_file()
    (out / "notes.txt").write_text("mine\n")
    (out / "fig6_collisions_nearest-goal.png").write_bytes(b"earlier")  # as a crashed method's figure would be
    stale = out / "dense-3"  # a family's scenario folder, from an earlier family comparison
    (stale / "runs").mkdir(parents=True)
    (stale / "summary.json").write_text("{}")
    assert main(["compare", "--methods", "random", "nosuchpolicy", *base, "--overwrite"]) == 2
    assert (out / "runs" / "nearest-goal-seed0.json").is_file()  # a bad method removed nothing
    assert main(["compare", "--methods", "random", *base, "--overwrite"]) == 0
    assert sorted(p.name for p in (out / "runs").iterdir()) == ["random-seed0.json", "random-seed0.log.npz"]
    assert not (out / "fig6_collisions_nearest-goal.png").exists() and not stale.exists()
    assert [r["method"] for r in json.loads((out / "summary.json").read_text())["methods"]] == ["random"]
    assert "nearest-goal" not in (out / "table.md").read_text() and (out / "notes.txt").read_text() == "mine\n"


def test_overwrite_with_resume_keeps_the_finished_runs(tmp_path, monkeypatch):
    import mrtanav.eval.single as single

    out = tmp_path / "cmp"
    args = ["compare", "--methods", "random", "--sim-hours", "0.005", "--seeds", "0", "--envs", "2", "--out",
            str(out), "--quiet", "--no-paper"]
    assert main(args) == 0
    ran = []
    real = single.evaluate_one
    monkeypatch.setattr(single, "evaluate_one", lambda spec, *a, **k: ran.append(spec) or real(spec, *a, **k))
    assert main([*args, "--overwrite", "--resume"]) == 0
    assert ran == [] and (out / "runs" / "random-seed0.json").is_file()  # read back, not removed


def test_a_list_of_yaml_paths_writes_each_scenario_inside_out(tmp_path):
    """``--scenario /abs/a.yaml,dense-3``: the YAML's comparison is in ``out/a/``, not ``/abs/a.yaml/``
    (a traceback before: its runs/ was made under the scenario file)."""
    import yaml

    from mrtanav.env.config import load_scenario
    from mrtanav.results.records import FamilyTable
    from mrtanav.utils.config import to_dict

    scen = tmp_path / "worlds" / "a.yaml"
    scen.parent.mkdir()
    scen.write_text(yaml.safe_dump({**to_dict(load_scenario("dense-3")), "name": "a"}))
    out = tmp_path / "cmp"
    assert main(["compare", "--methods", "nearest-goal", "--scenario", f"{scen},dense-3", "--sim-hours", "0.003",
                 "--seeds", "0", "--envs", "2", "--out", str(out), "--quiet"]) == 0
    assert [p.name for p in scen.parent.iterdir()] == ["a.yaml"]  # nothing beside (or under) the scenario file
    assert (out / "a" / "summary.json").is_file() and (out / "dense-3" / "summary.json").is_file()
    assert "a/report.html" in (out / "report.html").read_text()
    (out / "family.json").unlink()  # read back as a family still running: the finished scenarios' folders
    assert FamilyTable.load_partial(out / "family.json", [str(scen), "dense-3"])["done"] == [str(scen), "dense-3"]


@pytest.mark.parametrize("argv, words", [
    (["compare", "--methods", "random", "--add"], "give --methods and --out"),
    (["compare", "--methods", "random", "--out", "X", "--add", "--overwrite"], "choose one"),
])
def test_add_needs_a_folder_and_refuses_overwrite(argv, words, tmp_path, capsys):
    argv = [a.replace("X", str(tmp_path / "x")) for a in argv]
    assert main(argv) != 0
    assert words in capsys.readouterr().err
