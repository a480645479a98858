"""``compare`` writes ``report.html`` beside ``table.md`` (one scenario) and beside ``family.md``
(a family: with links to each scenario's page): self-contained, naming every method, with the
time-out figure; and the markdown of those files is rendered as HTML tables."""

import re

import pytest

from mrtanav.cli import main
from mrtanav.eval.pipeline import compare
from mrtanav.eval.report import markdown_html
from mrtanav.eval.settings import EvalSettings
from mrtanav.eval.tables import terminal_table

METHODS = ["random", "nearest-goal"]


def _settings(out):
    return EvalSettings(sim_hours=0.005, seeds=(0,), num_envs=2, out=out, quiet=True, with_paper=False)


def _images(page):
    return re.findall(r"<figcaption>([^<]*)</figcaption>", page)


@pytest.mark.slow
def test_a_scenario_comparison_writes_report_html_and_prints_a_narrow_table(tmp_path, capsys):
    args = ["compare", "--methods", *METHODS, "--sim-hours", "0.005", "--seeds", "0", "--envs", "2", "--no-paper",
            "--out", str(tmp_path), "--quiet"]
    assert main(args) == 0
    printed = capsys.readouterr().out
    head = next(line for line in printed.splitlines() if line.startswith("| method"))
    assert head == "| method | episodes | success % | solved % | collisions % | timeouts % | extra time s | TAI |"
    assert f"(all columns, with 95% CIs, in {tmp_path / 'table.md'})" in printed
    assert "| random |" in printed and "| nearest-goal |" in printed
    md_head = next(line for line in (tmp_path / "table.md").read_text().splitlines() if line.startswith("| method"))
    assert md_head.count("|") - 1 >= 17 and "Cat. A %" in md_head  # the file keeps every column
    page = (tmp_path / "report.html").read_text()
    for m in METHODS:
        assert f"<td>{m}</td>" in page, m  # a row of the table per method
    assert "<h1>Comparison: 2 methods on paper-test</h1>" in page
    assert "Fig. 5: metrics" in _images(page) and "Time-outs: episodes that timed out" in _images(page)
    assert page.count("data:image/png;base64,") == len(_images(page))
    assert "href='table.md'" in page and "href='summary.json'" in page
    assert not re.search(r"(src|href)=['\"]https?://", page)  # nothing fetched from the network
    assert (tmp_path / "timeouts.png").stat().st_size > 5000


def test_terminal_table_keeps_the_key_columns():
    row = {"method": "x", "episodes": 12, "success_rate": 0.25, "success_rate_ci95": [0.1, 0.4], "solved_rate": 0.5,
           "collision_pct": 60.0, "timeout_pct": 15.0, "extra_time_s": float("nan"), "tai": 0.9,
           "category_a_pct": 3.0}
    lines = terminal_table([row], with_paper=True).splitlines()
    assert lines[2] == "| x | 12 | 25 | 50 | 60 | 15 | - | 0.9 (success < 50%) |"
    assert lines[3].startswith("| paper: ours (Elfakharany & Ismail) | 268 | - | - | 8.96 |")
    assert lines[-1] == "(every column with 95% CIs: pass --out DIR to write table.md)"
    assert "Cat. A" not in lines[0] and "[" not in lines[2]


@pytest.mark.slow
def test_a_family_comparison_writes_report_html_linking_each_scenario(tmp_path):
    compare(METHODS, "paper-test,dense-3", _settings(tmp_path), log=lambda m: None)
    page = (tmp_path / "report.html").read_text()
    for m in METHODS:
        assert f"<code>{m}</code>" in page, m
    for s in ("paper-test", "dense-3"):
        assert f"href='{s}/report.html'" in page and (tmp_path / s / "report.html").is_file()
    assert _images(page) == ["metrics against the number of robots", "time-outs against the number of robots"]
    assert (tmp_path / "family_timeouts.png").stat().st_size > 5000


def test_markdown_of_comparisons_becomes_html():
    md = ("## paper-test: 2 h\n\nCIs in `brackets`.\n\n| method | TAI |\n|---|---:|\n| a | 0.5 (**misleads**) |\n"
          "\nMethods:\n\n* `a`: one\n* `b`: <two>\n")
    got = markdown_html(md)
    assert got.splitlines() == [
        "<h3>paper-test: 2 h</h3>", "<p>CIs in <code>brackets</code>.</p>",
        "<div class='wide'><table><tr><th>method</th><th>TAI</th></tr><tr><td>a</td><td>0.5 (<b>misleads</b>)</td>"
        "</tr></table></div>",
        "<p>Methods:</p>", "<ul><li><code>a</code>: one</li><li><code>b</code>: &lt;two&gt;</li></ul>"]
