# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Test-wide settings: ROS 2 discovery stays on this machine, in a domain of this run's own.

A test that does not choose a domain (the embedded demo, a command that starts a node) gets
this run's: a pytest-xdist worker's own default (test/domains.py), or in one process a domain
drawn from the system's entropy — two runs on one machine (two CI jobs) do not hear each other's
/clock and inputs, as they would on the default domain 0.

Before each test the garbage left by the earlier ones is collected and what survives is frozen
(``gc.freeze``): the suite runs in one process per worker, which holds hundreds of thousands of
objects after a few hundred tests, and a full collection over them stopped every thread for
0.2-0.5 s (measured) — inside a node under test at 2 kHz of input, or a test's deadline.  Each
test's collections then scan only what it made itself, as a node's own process does (the node's
executable freezes its start-up's objects, ``ros.node.run``).

The suite runs on pytest-xdist workers (scripts/test); each worker has its own ROS domains
(test/domains.py).
"""

import gc
import os

from .domains import default_domain, fresh_domain

os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
if os.environ.get('PYTEST_XDIST_WORKER'):
    # a worker: its own default domain, whatever the controller (which imported this file first,
    # before any worker existed) or the caller's environment said
    os.environ['ROS_DOMAIN_ID'] = str(default_domain())
else:
    os.environ.setdefault('ROS_DOMAIN_ID', str(fresh_domain()))


_module: list[object] = [None]


def pytest_configure(config: object) -> None:
    """
    Keep the numpy gyrostat tracker in every test that does not ask for the compiled one.

    A sweep loads the compiled tracker once it has spent ``sweep.TRACKER_BUDGET_S`` on numpy (a
    ski rental); in a test worker that would switch every later test of the worker, the numpy
    tracker's own among them, to the compiled one.  Its tests load it themselves
    (test/core/test_gyrostat_tracker_compiled.py, which also tests the ski rental).
    """
    from sat_equilibria_ros.core.gyrostat import sweep

    sweep.TRACKER_BUDGET_S = float('inf')


def pytest_runtest_setup(item: object) -> None:
    """
    Collect the earlier tests' garbage; freeze what lives on (module docstring).

    At the first test of a module the frozen objects are thawed first and the whole heap is
    collected (once per module, a few tenths of a second): what the earlier modules left —
    their module fixtures, which freezing had kept from the collector — is freed, finalizers
    and all.
    """
    module = getattr(item, 'module', None)
    if module is not _module[0]:
        _module[0] = module
        gc.unfreeze()
    gc.collect()
    gc.freeze()
