"""The generated block of the privileged planner's results (issue 33's targets met or missed per row).

    python tools/expert_card.py            # print the block
    python tools/expert_card.py --write    # rewrite it in docs/results/expert/README.md
    python tools/expert_card.py --check    # exit 1 if the document differs from the files

Sources: ``docs/results/expert/scale/`` and ``docs/results/expert/worlds/`` (``make expert-tables``;
the finished rows while it runs). ``tests/results/test_expert_card.py`` runs the check; the block
is made by ``mrtanav.results.expert``.
"""

from __future__ import annotations

from mrtanav.results import expert
from mrtanav.results.paths import ROOT
from mrtanav.utils.files import generator_main


def main() -> None:
    generator_main(__doc__, expert.documents, expert.targets_block, expert.TOOL, ROOT)


if __name__ == "__main__":
    main()
