# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 19 §4.

The advisor inside a user's own Basilisk scenario (examples/advisor_in_basilisk.py):
``AdvisorBridge`` publishes the state, reads the target back as the tracking reference.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

from ..domains import fresh_domain

EXAMPLE = Path(__file__).resolve().parents[2] / 'examples' / 'advisor_in_basilisk.py'


def test_the_example_scenario_flies_to_the_advised_target():
    spec = importlib.util.spec_from_file_location('advisor_in_basilisk', EXAMPLE)
    assert spec is not None and spec.loader is not None
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    bridge, angle = example.run(orbits=0.4, domain_id=fresh_domain())
    assert bridge.targets_heard > 5 and bridge.target_dcm is not None
    assert angle < 0.1  # from ~27° at the start
