"""Temporary files of a writer killed with -9 are removed by the next write of the same file; a
live writer's are left alone."""

import os
import subprocess
import sys

from mrtanav.utils.files import write_text
from mrtanav.utils.lock import remove_dead_writers_temp_files


def _dead_pid() -> int:
    """The PID of a process that has ended (and was reaped)."""
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_a_killed_writers_temp_file_goes_at_the_next_write(tmp_path):
    target = tmp_path / "results.json"
    dead = tmp_path / f".results.json.tmp-{_dead_pid()}"
    dead_suffixed = tmp_path / f".results.json.tmp-{_dead_pid()}.json"
    live = tmp_path / f".results.json.tmp-{os.getppid()}"  # our parent runs: a live writer
    other = tmp_path / f".episodes.csv.tmp-{_dead_pid()}"  # another file's: not ours to remove here
    for p in (dead, dead_suffixed, live, other):
        p.write_text("half-written")
    write_text(target, "{}")
    assert target.read_text() == "{}"
    assert not dead.exists() and not dead_suffixed.exists()
    assert live.exists() and other.exists()
    assert remove_dead_writers_temp_files(tmp_path / "episodes.csv") == [other]
