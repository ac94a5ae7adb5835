"""``python -m sat_equilibria_ros`` = the ``sat-equilibria`` command."""

import sys

from .cli import main

sys.exit(main())
