# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The ROS 2 package template's pep257 test: ament_pep257 with its "ament" convention."""

from ament_pep257.main import main
import pytest

from .lint_paths import lint_paths


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    rc = main(argv=lint_paths())
    assert rc == 0, 'Found code style errors / warnings'
