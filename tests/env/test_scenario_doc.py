"""docs/scenarios.md: generated from the config classes, current, its template valid, its gallery complete."""

import dataclasses
import re
import subprocess
import sys

import pytest

from mrtanav.env import scenario_doc
from mrtanav.env.config import ScenarioConfig, load_scenario, scenario_names
from mrtanav.env.scenario_meanings import MEANINGS
from mrtanav.utils.markdown import marker
from mrtanav.utils.yamlio import parse_yaml


def _block(name: str) -> str:
    text = scenario_doc.DOC.read_text(encoding="utf-8")
    begin, end = marker(name, scenario_doc.TOOL)
    return text.split(begin, 1)[1].split(end, 1)[0]


def test_the_page_is_current_and_every_bundled_scenario_has_its_picture():
    docs = scenario_doc.documents()
    assert docs[scenario_doc.DOC] == scenario_doc.DOC.read_text(encoding="utf-8"), \
        "docs/scenarios.md is stale: run python tools/scenario_doc.py --write"
    gallery = _block("scenario-gallery")
    names = scenario_doc.gallery_names()
    assert len(names) == len(scenario_names()) and "random-4" in names
    for name in names:
        assert f"![{name}](scenarios/{name}.png)" in gallery
    assert scenario_doc.missing_pictures() == []
    total = sum(p.stat().st_size for p in scenario_doc.GALLERY.glob("*.png"))
    assert total < 2_000_000, f"the gallery holds {total:,} bytes; keep it under 2 MB"


@pytest.mark.slow  # a fresh interpreter (torch import): about 8 s on a loaded 2-core machine
def test_the_tool_checks_the_page():
    proc = subprocess.run([sys.executable, "tools/scenario_doc.py", "--check"], cwd=scenario_doc.ROOT,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr


def test_a_missing_picture_is_named(tmp_path):
    (tmp_path / "paper.png").write_bytes(b"")
    missing = scenario_doc.missing_pictures(tmp_path)
    assert "paper" not in missing and "warehouse-4" in missing and len(missing) == len(scenario_names()) - 1


def test_every_key_has_exactly_one_meaning_and_its_range_default_and_type():
    keys = {k.path: k for k in scenario_doc.keys()}
    assert not set(MEANINGS) - set(keys), "MEANINGS lists keys that do not exist"
    for path, key in keys.items():
        assert key.meaning, f"{path}: no meaning (add doc= to its spec(...) or a line to MEANINGS)"
    documented = [p for p in MEANINGS if p in keys and keys[p].meaning != MEANINGS[p]]
    assert documented == [], f"{documented}: documented in spec(doc=...) and in MEANINGS"
    assert (keys["n_robots"].type, keys["n_robots"].allowed, keys["n_robots"].default) == ("integer", "[1, 128]", "2")
    assert keys["task.collision_ends"].allowed == '"episode", "robot"'
    assert keys["robot.lin_acc_max"].type == "number or null" and keys["robot.lin_acc_max"].allowed == "[1e-06, inf]"
    assert keys["geometry.boxes"].type == "list of [number, number, number, number]"
    assert "[cx, cy, half_x, half_y]" in keys["geometry.boxes"].meaning
    assert "geometry.movers[].waypoints" in keys and "geometry.movers" not in keys
    table = _block("scenario-keys")
    for path in keys:
        assert f"| `{path}` |" in table


def test_every_section_of_the_config_has_its_table():
    table = _block("scenario-keys")
    for f in dataclasses.fields(ScenarioConfig):
        if f.name in scenario_doc.sections():
            assert f"### {f.name}\n" in table


def test_the_template_is_a_valid_scenario():
    block = _block("scenario-template")
    text = re.search(r"```yaml\n(.*?)```", block, re.S).group(1)
    cfg = load_scenario(parse_yaml(text, "template"))
    assert (cfg.name, cfg.n_robots, cfg.geometry.boxes) == ("my-room", 3, [(0.8, 0.6, 0.4, 0.2)])
    assert cfg.obstacles.boxes == 2 and cfg.obstacles.reachable


def test_the_page_states_the_box_format_and_the_range_of_random_n():
    text = scenario_doc.DOC.read_text(encoding="utf-8")
    lo, hi = scenario_doc.random_n_range()
    assert f"`random-N`, N = {lo}..{hi}" in text
    assert "`[cx, cy, half_x, half_y]`" in text
    load_scenario(f"random-{hi}")
    with pytest.raises(ValueError, match="n_robots"):
        load_scenario(f"random-{hi + 1}")
