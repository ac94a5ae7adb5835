# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Test-wide settings: ROS 2 discovery stays on this machine, in a domain of this run's own.

A test that does not choose a domain (the embedded demo, a command that starts a node) gets
this run's, drawn from the system's entropy: two runs on one machine (two CI jobs) do not hear
each other's /clock and inputs, as they would on the default domain 0.
"""

import os
import random

os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
os.environ.setdefault('ROS_DOMAIN_ID', str(random.SystemRandom().randint(1, 200)))
