import threading

from mrtanav.utils import progress


def test_phase_with_total_counts_and_quiet_silences(capsys):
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


def test_phase_without_total_ticks_elapsed(capsys):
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
