# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The files the ROS linters check (test_flake8.py, test_pep257.py, test_copyright.py).

Every Python file of the repository: the two packages as imported — in scripts/colcon-test's
run their sources are removed from the workspace, so the install space's copies, the same
files, are checked — and the rest of the source tree (test/, launch/, tools/, benchmarks/,
examples/, setup.py).
"""

from __future__ import annotations

from pathlib import Path

import msg_adapters
import sat_equilibria_ros

ROOT = Path(__file__).resolve().parents[1]
#: what the package template's linters check besides the two packages
TREE = ('test', 'launch', 'tools', 'benchmarks', 'examples', 'setup.py')


def lint_paths() -> list[str]:
    """Return the directories and files to lint (the packages as imported, then the tree)."""
    packages = [str(Path(m.__file__).resolve().parent) for m in (sat_equilibria_ros, msg_adapters)]
    return packages + [str(ROOT / p) for p in TREE if (ROOT / p).exists()]
