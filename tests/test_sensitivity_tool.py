"""tools/sensitivity.py: one point of each sweep, tiny budget (the figure's data path)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))

import sensitivity  # noqa: E402


def test_points_and_figure(tmp_path):
    pts = [sensitivity.point("hungarian-orca", "clutter-2", "latency_steps", 2, 0.005, 0),
           sensitivity.point("hungarian-orca", "clutter-2", "noise_std", 0.05, 0.005, 0)]
    for p in pts:
        assert p["episodes"] >= 1 and 0.0 <= p["success_rate"] <= 1.0 and p["world"] == "clutter-2"
    sensitivity.figure(pts, tmp_path / "s.png")
    assert (tmp_path / "s.png").stat().st_size > 1000
