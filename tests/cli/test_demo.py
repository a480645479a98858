"""``mrtanav demo`` evaluates the shipped policy, prints Table 3 next to the paper and writes a report."""

from mrtanav.cli import main


def test_demo_writes_a_report(tmp_path, capsys):
    out = tmp_path / "demo"
    assert main(["demo", "--sim-hours", "0.1", "--envs", "8", "--out", str(out), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "| pretrained |" in text and "paper: ours (Elfakharany & Ismail)" in text
    assert "report: " in text and (out / "report.html").is_file() and (out / "results.json").is_file()


def test_demo_replaces_only_its_own_folder(tmp_path, capsys):
    mine = tmp_path / "mine"
    (mine / "figures").mkdir(parents=True)
    (mine / "figures" / "my_plot.png").write_bytes(b"mine")
    (mine / "results.json").write_text("{}")
    args = ["demo", "--sim-hours", "0.005", "--envs", "2", "--quiet"]
    assert main([*args, "--out", str(mine)]) == 2
    assert "not an earlier demo's" in capsys.readouterr().err
    assert (mine / "figures" / "my_plot.png").read_bytes() == b"mine" and (mine / "results.json").read_text() == "{}"
    demo = tmp_path / "demo"
    assert main([*args, "--out", str(demo)]) == 0 and (demo / "report.html").is_file()
    (demo / ".results.json.tmp-999999").write_text("half")  # what a writer killed mid-write leaves
    assert main([*args, "--seed", "1", "--out", str(demo)]) == 0  # a demo's own folder is replaced
    assert not list(demo.glob(".*.tmp-*")) and (demo / "report.html").is_file()


def test_eval_removes_a_killed_writers_temp_files(tmp_path):
    out = tmp_path / "ev"
    out.mkdir()
    (out / ".episodes.csv.tmp-424242").write_text("half")  # the only file: the folder counts as empty
    assert main(["eval", "--policy", "nearest-goal", "--scenario", "paper-test", "--sim-hours", "0.005", "--envs", "2",
                 "--out", str(out), "--quiet"]) == 0
    assert not list(out.glob(".*.tmp-*")) and (out / "results.json").is_file()
