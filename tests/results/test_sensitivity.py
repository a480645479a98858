"""mrtanav.results.sensitivity (tools/sensitivity.py): one point of each sweep, tiny budget (the figure's data path)."""

import pytest

from mrtanav.results import sensitivity


@pytest.mark.slow
def test_points_and_figure(tmp_path):
    pts = [sensitivity.point("hungarian-orca", "clutter-2", "latency_steps", 2, 0.005, 0),
           sensitivity.point("hungarian-orca", "clutter-2", "noise_std", 0.05, 0.005, 0)]
    for p in pts:
        assert p["episodes"] >= 1 and 0.0 <= p["success_rate"] <= 1.0 and p["world"] == "clutter-2"
    sensitivity.figure(pts, tmp_path / "s.png")
    assert (tmp_path / "s.png").stat().st_size > 1000


def test_finished_points_are_read_back(tmp_path, monkeypatch):
    args = [("nearest-goal", "clutter-2", "latency_steps", 1, 0.003, 0), ("nearest-goal", "clutter-2", "noise_std",
                                                                          0.02, 0.003, 0)]
    first = sensitivity.run_points(args, tmp_path)
    assert len(list((tmp_path / "sensitivity-points").glob("*.json"))) == 2
    (tmp_path / "sensitivity-points" / sensitivity.cache_path(tmp_path, *args[1]).name).unlink()  # stopped before it
    ran = []
    real = sensitivity.point
    monkeypatch.setattr(sensitivity, "point", lambda *a: ran.append(a) or real(*a))
    again = sensitivity.run_points(args, tmp_path)
    assert ran == [args[1]] and again == first  # only the missing point ran, with the same numbers
