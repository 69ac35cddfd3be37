"""``python -m dem_twin.bench ...``: the same as ``dem-twin bench ...``."""

import sys

from . import main

sys.exit(main(sys.argv[1:]))
