"""The model card's recipe table is what the configs say (tools/recipe_table.py)."""

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _tool():
    spec = importlib.util.spec_from_file_location("recipe_table", ROOT / "tools" / "recipe_table.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_model_card_recipe_table_matches_the_configs():
    tool = _tool()
    text = tool.CARD.read_text()
    assert tool.splice(text, tool.render()) == text, "run python tools/recipe_table.py --write"
    rows = {r.split("|")[2].strip(" `"): [c.strip() for c in r.split("|")[3:6]]
            for r in tool.render().splitlines()[2:]}
    assert rows["ppo.c1"] == ["5.0", "0.5", "0.5"] and rows["ppo.adam_eps"] == ["1e-07", "1e-05", "1e-05"]
    assert rows["scenario.goals.E_g"] == ["50", "1", "1"]
