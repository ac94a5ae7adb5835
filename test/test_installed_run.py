# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
In scripts/colcon-test's run the suite must test the install space that ``colcon build`` made.

That run (``SAT_EQUILIBRIA_INSTALLED_RUN=1``) must not test a source tree: the package sources
are removed from that workspace's copy, and this checks that what is imported comes from
``install/``.
"""

from __future__ import annotations

import os
from pathlib import Path
import subprocess
import sys

import pytest

pytestmark = pytest.mark.skipif(
    os.environ.get('SAT_EQUILIBRIA_INSTALLED_RUN') != '1',
    reason="only in scripts/colcon-test's run against the install space",
)


def test_the_packages_under_test_are_the_installed_ones():
    import msg_adapters
    import sat_equilibria_ros

    for mod in (sat_equilibria_ros, msg_adapters):
        assert 'install' in Path(mod.__file__).resolve().parts, mod.__file__


def test_a_subprocess_imports_the_installed_package_too():
    p = subprocess.run(
        [sys.executable, '-c', 'import sat_equilibria_ros; print(sat_equilibria_ros.__file__)'],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert 'install' in Path(p.stdout.strip()).resolve().parts, p.stdout + p.stderr
