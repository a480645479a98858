"""Progress output: tqdm bars on a terminal, plain periodic lines off one, nothing when quiet."""

import io
import subprocess
import sys
import threading

import pytest

from mrtanav.utils import progress


@pytest.fixture
def terminal(monkeypatch):
    monkeypatch.setattr(progress, "on_terminal", lambda: True)


def test_phase_with_total_counts_and_quiet_silences(capsys, terminal):
    progress.set_quiet(False)
    with progress.phase("figures", total=3, unit="fig") as bar:
        for _ in range(3):
            bar.update()
        assert bar.n == 3
    err = capsys.readouterr().err
    assert "figures" in err and "3/3" in err
    progress.set_quiet(True)
    try:
        with progress.phase("figures", total=3) as bar:
            bar.update()
        progress.note("hello")
    finally:
        progress.set_quiet(False)
    assert capsys.readouterr().err == ""


def test_phase_without_total_ticks_elapsed(capsys, terminal):
    progress.set_quiet(False)
    with progress.phase("report.html") as bar:
        # the event: a background refresh with at least 1 s elapsed (no sleep decides the verdict; the
        # wait is a hang guard, the refresh comes within 1.5 s)
        seen, real = threading.Event(), bar.refresh

        def counted(*args, **kwargs):
            out = real(*args, **kwargs)
            if bar.format_dict["elapsed"] >= 1.0:
                seen.set()
            return out
        bar.refresh = counted
        assert seen.wait(60), "no background refresh in 60 s"
    err = capsys.readouterr().err
    assert err.count("report.html") >= 3  # opened, refreshed at least once, closed
    assert "00:01" in err


def test_plain_lines_off_a_terminal(monkeypatch):
    """A start line once, a status line only once every_s has passed (a fake clock), an end line
    with the count; no carriage return or escape code."""
    clock = [100.0]
    monkeypatch.setattr(progress.time, "monotonic", lambda: clock[0])
    out = io.StringIO()
    b = progress.PlainBar("eval", total=200, unit="step", file=out, every_s=30)
    for _ in range(10):
        b.update(10)  # no time passes: no line
    clock[0] += 31
    b.update(10)  # 110 steps in 31 s
    b.set_postfix_str("finishing")
    clock[0] += 9
    b.update(90)  # 9 s after the last line: none
    b.close()
    b.close()  # once only
    lines = out.getvalue().splitlines()
    assert lines == ["eval: started (0/200 step)",
                     "eval: 110/200 step (55%), 3.5 step/s, 31 s elapsed",
                     "eval: done, 200/200 step (100%), 5.0 step/s, 40 s elapsed, finishing"]
    quick = io.StringIO()
    progress.PlainBar("writing", file=quick).close()  # an uncounted phase that was quick: one line
    assert quick.getvalue() == "writing: started\n"


def test_a_compare_log_written_to_a_file_is_plain(tmp_path):
    """`mrtanav compare` with stderr to a file: no carriage return, no escape code, and each
    start-up line once per evaluation (two methods x one seed: two)."""
    log = tmp_path / "compare.log"
    with open(log, "w") as fh:
        proc = subprocess.run([sys.executable, "-m", "mrtanav.cli", "compare", "--methods", "random", "nearest-goal",
                               "--scenario", "paper-test", "--sim-hours", "0.005", "--seeds", "0", "--envs", "2",
                               "--out", str(tmp_path / "cmp")], stdout=fh, stderr=subprocess.STDOUT, timeout=600)
    text = log.read_text()
    assert proc.returncode == 0, text[-2000:]
    assert "\r" not in text and "\x1b" not in text
    lines = text.splitlines()
    assert sum("start-up: 2 worlds of paper-test" in ln for ln in lines) == 2, lines
    assert all(a != b for a, b in zip(lines, lines[1:])), "a line repeated"
