"""mrtanav.env.world_plot: sampled layouts are the environment's, pictures have the asked size."""

import numpy as np
import pytest
from PIL import Image

from mrtanav.env.config import load_scenario
from mrtanav.env.world_plot import check_layouts, sample_layouts, save_world


def test_sampled_layouts_are_seeded_and_hold_the_random_obstacles():
    cfg = load_scenario("clutter-2")
    a, b = sample_layouts(cfg, 2, 3), sample_layouts(cfg, 2, 3)
    assert all(np.array_equal(x.starts, y.starts) and np.array_equal(x.circles, y.circles) for x, y in zip(a, b))
    assert not np.array_equal(sample_layouts(cfg, 1, 4)[0].goals, a[0].goals)
    for lay in a:
        assert lay.starts.shape == (2, 3) and lay.goals.shape == (2, 2)
        assert len(lay.circles) == cfg.obstacles.count and len(lay.boxes) == cfg.obstacles.boxes
        ar = cfg.geometry.arena
        assert (np.abs(lay.starts[:, :2]) < ar.xmax).all()


@pytest.mark.parametrize(("name", "layouts", "size", "expected"),
                         [("paper", 0, 160, (160, 160)), ("warehouse-2", 3, 100, (200, 200)),
                          ("dynamic", 1, 120, (120, 120))])
def test_a_picture_has_the_asked_size(tmp_path, name, layouts, size, expected):
    path = save_world(load_scenario(name), tmp_path / "w.png", layouts, 0, size)
    with Image.open(path) as img:
        assert img.size == expected and img.format == "PNG"
    assert [p.name for p in tmp_path.iterdir()] == ["w.png"]  # written atomically: no temporary left


def test_bad_layouts_are_refused():
    for bad in (-1, 17, 2.0, True):
        with pytest.raises(ValueError, match="layouts"):
            check_layouts(bad, "layouts")
