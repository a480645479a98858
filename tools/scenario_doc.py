"""The generated blocks of docs/scenarios.md (every scenario key, the template, the gallery).

    python tools/scenario_doc.py            # print the key tables
    python tools/scenario_doc.py --write    # splice the blocks and redraw docs/scenarios/<name>.png
    python tools/scenario_doc.py --check    # exit 1 if the page is stale or a picture is missing

The blocks are made by ``mrtanav.env.scenario_doc`` from the config classes and the bundled
scenarios; the pictures by ``mrtanav.env.world_plot`` (one plan per bundled scenario, 320 px).
``--check`` compares the page's text and checks that every picture it lists exists (not the
PNG bytes, which depend on the matplotlib version). ``tests/env/test_scenario_doc.py`` runs it.
"""

from __future__ import annotations

import sys

from mrtanav.env import scenario_doc
from mrtanav.utils.files import generator_main


def main() -> None:
    if sys.argv[1:] == ["--write"]:
        scenario_doc.write_gallery()
    if sys.argv[1:] == ["--check"] and (missing := scenario_doc.missing_pictures()):
        raise SystemExit(f"missing pictures (run python {scenario_doc.TOOL} --write): "
                         + ", ".join(f"docs/scenarios/{name}.png" for name in missing))
    generator_main(__doc__, scenario_doc.documents, scenario_doc.preview, scenario_doc.TOOL, scenario_doc.ROOT)


if __name__ == "__main__":
    main()
