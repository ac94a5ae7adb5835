# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The ROS 2 package template's flake8 test: ament_flake8 with its own configuration."""

from ament_flake8.main import main_with_errors
import pytest

from .lint_paths import lint_paths


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    rc, errors = main_with_errors(argv=lint_paths())
    assert rc == 0, f'Found {len(errors)} code style errors / warnings:\n' + '\n'.join(errors)
