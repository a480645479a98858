"""The generated blocks of the complex-worlds results (issue targets met or missed, per world).

    python tools/worlds_card.py            # print the blocks
    python tools/worlds_card.py --write    # rewrite them in docs/results/worlds/README.md and the card
    python tools/worlds_card.py --check    # exit 1 if a document differs from the files

Sources: the robustness table ``docs/results/worlds/family.json`` (``make worlds REFRESH=1``) and the
``any-n-worlds`` training run copied into ``docs/results/any-n-worlds/``. The shipped policy for the
worlds is ``any-n-worlds`` (mrtanav/pretrained/any-n-worlds); every target is printed met or missed
against the pooled test result (3 seeds x 2 simulated h), and the rows where the privileged ORCA
baseline has the higher success are listed. ``tests/results/test_worlds.py`` runs the check; the
blocks are made by ``mrtanav.results.worlds``.
"""

from __future__ import annotations

from mrtanav.results import worlds
from mrtanav.results.paths import ROOT
from mrtanav.utils.files import generator_main


def main() -> None:
    generator_main(__doc__, worlds.documents, worlds.targets_block, worlds.TOOL, ROOT)


if __name__ == "__main__":
    main()
