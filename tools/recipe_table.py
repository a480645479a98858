"""The shipped policy's recipe against the paper's Table 2, as a table in its model card.

    python tools/recipe_table.py            # print the table
    python tools/recipe_table.py --write    # rewrite the marked block of mrtanav/pretrained/MODEL_CARD.md
    python tools/recipe_table.py --check    # exit 1 if the card differs from the configs

Every value is read from the configs themselves (``configs/paper.yaml`` = Table 2, the stage-1
config in ``docs/results/`` and the shipped ``mrtanav/pretrained/config.yaml``), with the
scenario values resolved, so the card cannot drift from them (``tests/results/test_recipe.py``).
The table is made by ``mrtanav.results.recipe``.
"""

from __future__ import annotations

from mrtanav.results import recipe
from mrtanav.results.paths import ROOT
from mrtanav.utils.files import generator_main


def main() -> None:
    generator_main(__doc__, recipe.documents, recipe.render, recipe.TOOL, ROOT)


if __name__ == "__main__":
    main()
