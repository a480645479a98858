"""The model card's recipe table is what the configs say (mrtanav.results.recipe, tools/recipe_table.py)."""

from pathlib import Path

from mrtanav.results import recipe

ROOT = Path(__file__).resolve().parents[2]


def test_model_card_recipe_table_matches_the_configs():
    tool = recipe
    text = tool.CARD.read_text()
    assert tool.spliced(text, tool.render()) == text, "run python tools/recipe_table.py --write"
    rows = {r.split("|")[2].strip(" `"): [c.strip() for c in r.split("|")[3:6]]
            for r in tool.render().splitlines()[2:]}
    assert rows["ppo.c1"] == ["5.0", "0.5", "0.5"] and rows["ppo.adam_eps"] == ["1e-07", "1e-05", "1e-05"]
    assert rows["scenario.goals.E_g"] == ["50", "1", "1"]
