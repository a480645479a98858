"""The generated blocks of the any-n-v1 model card (``mrtanav/pretrained/any-n-v1/MODEL_CARD.md``).

    python tools/any_n_v1_card.py            # print the blocks
    python tools/any_n_v1_card.py --write    # rewrite them in the card
    python tools/any_n_v1_card.py --check    # exit 1 if the card differs from the files

Sources: the training run's ``progress.csv`` and ``quick_eval.csv`` (copied into
``docs/results/any-n-v1/``) and the scale benchmark ``docs/results/scale/family.json`` (``make scale
REFRESH=1``). The targets are issue 12's; each is printed met or missed against the pooled test
result (3 seeds x 2 simulated h). ``tests/results/test_any_n_v1.py`` runs the check; the blocks are
made by ``mrtanav.results.any_n_v1``.
"""

from __future__ import annotations

from mrtanav.results import any_n_v1 as any_n
from mrtanav.results.paths import ROOT
from mrtanav.utils.files import generator_main


def main() -> None:
    generator_main(__doc__, any_n.documents, any_n.preview, any_n.TOOL, ROOT)


if __name__ == "__main__":
    main()
