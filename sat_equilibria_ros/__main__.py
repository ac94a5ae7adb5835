# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``python -m sat_equilibria_ros`` = the ``sat-equilibria`` command."""

import sys

from .cli import main

sys.exit(main())
