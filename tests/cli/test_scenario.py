"""mrtanav scenario show|draw: the resolved YAML loads back to the same scenario; draw writes a PNG."""

import pytest
import yaml
from PIL import Image

from mrtanav.cli import main
from mrtanav.cli import scenario as scenario_cmd
from mrtanav.env import world_plot
from mrtanav.env.config import load_scenario
from mrtanav.env.scenario_meanings import TEMPLATE


@pytest.mark.parametrize(("name", "sets", "overrides"),
                         [("paper", [], {}), ("warehouse-4-realistic", [], {}), ("random-3", [], {}),
                          ("dynamic", ["--set", "T_max=60", "--set", "lidar_noise_std=0"],
                           {"T_max": 60, "lidar_noise_std": 0})])
def test_show_prints_yaml_that_loads_back_to_the_resolved_scenario(capsys, name, sets, overrides):
    assert main(["scenario", "show", name, *sets]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"# mrtanav scenario show {name}")
    back = load_scenario(yaml.safe_load(out))
    assert back == load_scenario(name, **overrides)
    if overrides:
        assert back.task.T_max == 60.0 and back.lidar.noise_std == 0.0


def test_show_reads_a_yaml_file_and_writes_every_key(tmp_path, capsys):
    path = tmp_path / "my-room.yaml"
    path.write_text(TEMPLATE)
    assert main(["scenario", "show", str(path)]) == 0
    data = yaml.safe_load(capsys.readouterr().out)
    assert data["geometry"]["boxes"] == [[0.8, 0.6, 0.4, 0.2]] and data["lidar"]["beams"] == 360  # a default
    assert load_scenario(data) == load_scenario(path)


def test_draw_writes_a_png_of_the_expected_size_into_a_missing_folder(tmp_path, capsys):
    out = tmp_path / "new" / "world.png"
    assert main(["scenario", "draw", "stage2", "--out", str(out)]) == 0
    assert "stage2: the plan in" in capsys.readouterr().out
    with Image.open(out) as img:
        assert img.size == (480, 480)
    grid = tmp_path / "grid.png"
    assert main(["scenario", "draw", "clutter-2", "--out", str(grid), "--layouts", "3", "--seed", "2",
                 "--size", "100"]) == 0
    with Image.open(grid) as img:
        assert img.size == (200, 200)  # 3 layouts: 2 columns x 2 rows of 100 px
    assert sorted(p.name for p in tmp_path.iterdir()) == ["grid.png", "new"]  # no temporary file left


def test_bad_names_and_outputs_are_refused_in_one_line(tmp_path, capsys):
    (tmp_path / "afile").write_text("x")
    cases = [(["show", "nowhere"], "unknown scenario 'nowhere'"),
             (["show", "paper", "--set", "T_max=-1"], "task.T_max"),
             (["draw", "nowhere", "--out", str(tmp_path / "w.png")], "unknown scenario 'nowhere'"),
             (["draw", "paper", "--out", str(tmp_path / "w.jpg")], "give a .png file"),
             (["draw", "paper", "--out", str(tmp_path)], "is a folder"),
             (["draw", "paper", "--out", str(tmp_path / "afile" / "w.png")], "exists and is not a folder"),
             ]
    for argv, message in cases:
        assert main(["scenario", *argv]) == 2, argv
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("mrtanav: error: ") and message in err, (argv, err)
    with pytest.raises(SystemExit) as stop:  # a range of argparse: its usage line, then one error line
        main(["scenario", "draw", "paper", "--out", str(tmp_path / "w.png"), "--size", "5000"])
    assert stop.value.code == 2
    assert "--size must be an integer in [64, 4096], got 5000" in capsys.readouterr().err.strip().splitlines()[-1]
    assert not (tmp_path / "w.png").exists()


def test_bad_layouts_are_refused_naming_the_option(capsys):
    for bad in ("17", "-1", "two"):
        with pytest.raises(SystemExit) as exc:
            main(["scenario", "draw", "paper", "--out", "w.png", "--layouts", bad])
        assert exc.value.code == 2 and "--layouts" in capsys.readouterr().err
    assert scenario_cmd.MAX_LAYOUTS == world_plot.MAX_LAYOUTS


def test_an_action_is_required(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["scenario"])
    assert exc.value.code == 2 and "show,draw" in capsys.readouterr().err
