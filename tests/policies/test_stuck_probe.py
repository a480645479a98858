"""tools/stuck_probe.py: what a robot that stands still behind the shield is offered, checked
against the geometry (a parked robot dead ahead inside the clearance: no class that drives forward,
every class that backs away)."""

from __future__ import annotations

import re
import sys

from tests.scripts import load_script

LINE = re.compile(r"nearest d=(?P<d>[\d.]+) bearing=(?P<b>-?[\d.]+) .* forward=(?P<f>\d+) back=(?P<k>\d+) took=")


def test_probe_reports_a_robot_facing_a_parked_one(monkeypatch, capsys) -> None:
    probe = load_script("tools/stuck_probe.py")
    monkeypatch.setattr(sys, "argv", ["stuck_probe.py", "nearest-goal", "dense-8", "--steps", "60", "--hold", "5",
                                      "--max-lines", "1"])
    probe.main()
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 1
    m = LINE.search(lines[0])
    assert m is not None, lines[0]
    d, bearing, forward, back = float(m["d"]), float(m["b"]), int(m["f"]), int(m["k"])
    assert 0.4 < d < 0.44 and abs(bearing) < 0.2  # nearest-goal drove it up to a robot parked on its goal
    assert forward == 0 and back == 8 * 17  # 17 x 17 classes: 8 v-classes back, each with 17 w-classes
