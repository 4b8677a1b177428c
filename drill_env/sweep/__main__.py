"""``python -m drill_env.sweep``: the command line of :mod:`drill_env.sweep.cli`."""

import sys

from drill_env.sweep.cli import main

sys.exit(main())
