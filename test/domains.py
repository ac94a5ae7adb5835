# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
ROS 2 domain ids for tests: one run's tests never share a domain with another's running beside.

Drawn from the system's entropy (not the random module, which a test may have seeded: two runs on
one machine do not draw the same domains in the same order), each pytest-xdist worker from its
own slice of 1-200 (the suite runs on ``-n 2`` workers: two tests running at once never meet in
one domain; test_install_space keeps 201-230 for itself).
"""

from __future__ import annotations

import os
import random

#: the domain ids the suite draws from (ROS 2 on Linux: 0-232 map to distinct ports)
FIRST, LAST = 1, 200


def worker_slice() -> tuple[int, int]:
    """Return the first and last domain id of this pytest-xdist worker (all of them without)."""
    worker = os.environ.get('PYTEST_XDIST_WORKER', '')
    count = int(os.environ.get('PYTEST_XDIST_WORKER_COUNT', '1') or 1)
    index = int(worker[2:]) if worker.startswith('gw') and worker[2:].isdigit() else 0
    width = (LAST - FIRST + 1) // max(count, 1)
    lo = FIRST + (index % max(count, 1)) * width
    return lo, lo + width - 1


def fresh_domain() -> int:
    """Return a domain id for one test or node, in this worker's slice (module docstring)."""
    lo, hi = worker_slice()
    return random.SystemRandom().randint(lo, hi)
