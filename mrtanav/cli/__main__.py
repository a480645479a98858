"""``python -m mrtanav.cli``: the ``mrtanav`` command."""

import sys

from mrtanav.cli.app import main

sys.exit(main())
