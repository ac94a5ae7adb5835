# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
ROS 2 domain ids for tests: two tests running at once never share a domain.

The ids are those ROS 2 documents as safe on Linux (1-101 and 215-232: their ports stay out of
the ephemeral range 32768-60999).  Each pytest-xdist worker takes every ``count``-th of them
(``worker_pool``): the first is its default domain (``ROS_DOMAIN_ID``, set by test/conftest.py:
the embedded demo, commands that start a node), the others are drawn by ``fresh_domain`` for a
test's own node or graph — from the system's entropy (not the random module, which a test may
have seeded: two runs on one machine do not draw the same domains in the same order).  A
replacement worker (gw2, after a worker crashed) takes the slice of gw(2 mod count), which may be
a live worker's: after a crash two tests may share a domain.
"""

from __future__ import annotations

import os
import random

#: the domain ids the suite uses
SAFE_DOMAINS = tuple(range(1, 102)) + tuple(range(215, 233))


def worker_pool() -> tuple[int, ...]:
    """Return this pytest-xdist worker's domain ids (all of them outside xdist), default first."""
    worker = os.environ.get('PYTEST_XDIST_WORKER', '')
    count = max(int(os.environ.get('PYTEST_XDIST_WORKER_COUNT', '1') or 1), 1)
    index = int(worker[2:]) if worker.startswith('gw') and worker[2:].isdigit() else 0
    return SAFE_DOMAINS[index % count::count]


def default_domain() -> int:
    """Return this worker's default domain id (never drawn by ``fresh_domain``)."""
    return worker_pool()[0]


def fresh_domain() -> int:
    """Return a domain id for one test's node or graph, in this worker's pool (not its default)."""
    return random.SystemRandom().choice(worker_pool()[1:])
