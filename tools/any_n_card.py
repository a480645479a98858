"""The generated blocks of the any-n model card (``mrtanav/pretrained/any-n/MODEL_CARD.md``).

    python tools/any_n_card.py            # print the blocks
    python tools/any_n_card.py --write    # rewrite them in the card
    python tools/any_n_card.py --check    # exit 1 if the card differs from the files
    python tools/any_n_card.py --collect runs/seeds-v6/trials/s0-seed0   # copy the shipped seed's final metrics
    python tools/any_n_card.py --reproduce scale-4 [SEED]   # a plain eval of one test column against its record

The card of the distilled student (issue 36). Its sources are the shipped run's record
(``docs/results/any-n/run/``), the validation evaluations that chose the recipe
(``docs/results/any-n/validation/``), the shipped seed's final evaluations in the three-seed sweep
(``docs/results/any-n/test/``, copied from the sweep's trial folder by ``--collect``: the metrics
only) and the baselines' rows of ``docs/results/scale/family.json``. ``tests/results/test_any_n.py``
runs the check; the blocks are made by ``mrtanav.results.any_n``.
"""

from __future__ import annotations

import sys
from pathlib import Path

from mrtanav.results import any_n
from mrtanav.results.paths import ROOT
from mrtanav.utils.files import generator_main, write_json


def main() -> None:
    if "--collect" in sys.argv:
        i = sys.argv.index("--collect")
        if i + 1 >= len(sys.argv) or not (Path(sys.argv[i + 1]) / "final").is_dir():
            raise SystemExit("--collect TRIAL: a sweep trial folder holding final/ (runs/seeds-v6/trials/s0-seed0)")
        for p in any_n.collect(Path(sys.argv[i + 1])):
            print(p.relative_to(ROOT))
        return
    if "--reproduce" in sys.argv:
        i = sys.argv.index("--reproduce")
        if i + 1 >= len(sys.argv):
            raise SystemExit("--reproduce COLUMN [SEED]: a test column, e.g. scale-4 or dense-8+shield")
        seed = int(sys.argv[i + 2]) if i + 2 < len(sys.argv) and sys.argv[i + 2].isdigit() else 0
        try:
            rec = any_n.reproduce(sys.argv[i + 1], seed)
        except ValueError as e:
            raise SystemExit(str(e)) from None
        write_json(any_n.REPRO, rec)
        print(any_n.reproduce_block())
        return
    generator_main(__doc__, any_n.documents, any_n.preview, any_n.TOOL, ROOT)


if __name__ == "__main__":
    main()
