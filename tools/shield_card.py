"""The generated block of the action shield's results (issue 34's targets, each policy with and without it).

    python tools/shield_card.py            # print the block
    python tools/shield_card.py --write    # rewrite it in docs/results/shield/README.md
    python tools/shield_card.py --check    # exit 1 if the document differs from the files

Sources: the protocol tables ``docs/results/scale/`` and ``docs/results/worlds/``, to which ``make
shield-tables`` adds the shielded rows (``compare --add``; the finished rows while it runs).
``tests/results/test_shield_card.py`` runs the check; the block is made by ``mrtanav.results.shield``.
"""

from __future__ import annotations

from mrtanav.results import shield
from mrtanav.results.paths import ROOT
from mrtanav.utils.files import generator_main


def main() -> None:
    generator_main(__doc__, shield.documents, shield.targets_block, shield.TOOL, ROOT)


if __name__ == "__main__":
    main()
