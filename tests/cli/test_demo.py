"""``mrtanav demo`` evaluates the shipped policy, prints Table 3 next to the paper and writes a report."""

from mrtanav.cli import main


def test_demo_writes_a_report(tmp_path, capsys):
    out = tmp_path / "demo"
    assert main(["demo", "--sim-hours", "0.1", "--envs", "8", "--out", str(out), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "| pretrained |" in text and "paper: ours (Elfakharany & Ismail)" in text
    assert "report: " in text and (out / "report.html").is_file() and (out / "results.json").is_file()
