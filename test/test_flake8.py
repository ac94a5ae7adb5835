# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The ROS 2 package template's flake8 test: ament_flake8 with its own configuration.

Run in a child interpreter: flake8 checks files in a multiprocessing pool, forked; forked from
this process — which earlier tests left with rclpy's and DDS's threads — its workers can
deadlock on a lock some thread held at the fork (seen: the suite hung there).
"""

import subprocess
import sys

from ament_flake8 import main as ament_flake8_main
import pytest

from .lint_paths import lint_paths

CHILD = (
    'import sys\n'
    f'from {ament_flake8_main.__name__} import main_with_errors\n'
    'rc, errors = main_with_errors(argv=sys.argv[1:])\n'
    "print(f'{len(errors)} findings', *errors, sep='\\n')\n"
    'sys.exit(rc)\n'
)


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    run = subprocess.run(
        [sys.executable, '-c', CHILD, *lint_paths()], capture_output=True, text=True, timeout=600
    )
    found = run.stdout.strip().splitlines()
    assert run.returncode == 0, 'Found code style errors / warnings:\n' + '\n'.join(found[-200:])
    assert '0 findings' in found, run.stdout[-2000:] + run.stderr[-2000:]
