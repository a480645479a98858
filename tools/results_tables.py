"""The results tables of the README (one headline table), docs/results.md, the model cards and the comparison page.

    python tools/results_tables.py            # print every block
    python tools/results_tables.py --write    # rewrite the marked blocks
    python tools/results_tables.py --check    # exit 1 if a document differs from the results files

Sources: ``docs/results/summary.json`` (``tools/eval_shipped.py``: the shipped policy on each
setting, test seeds) and ``docs/results/comparison{,/random-goals}/summary.json`` (``make
comparison``). Every row names its split and what the policy saw there (``docs/splits.md``), so a
development number cannot pass for a held-out one; ``tests/results/test_shipped.py`` checks that the
documents hold exactly these tables. The tables are made by ``mrtanav.results.shipped``.
"""

from __future__ import annotations

from mrtanav.results import shipped
from mrtanav.results.paths import ROOT
from mrtanav.utils.files import generator_main


def main() -> None:
    generator_main(__doc__, shipped.documents, shipped.preview, shipped.TOOL, ROOT)


if __name__ == "__main__":
    main()
