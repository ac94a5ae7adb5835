# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
QoS of the advisor's topics (the defaults; each is overridable by ``qos_overrides``).

Inputs default to BEST_EFFORT so that both kinds of publisher connect: a best-effort
subscription matches reliable and best-effort publishers (a reliable one would refuse a
``qos_profile_sensor_data`` estimator), and losses are counted (``lost:<topic>``).  A
best-effort, volatile reader receives no history: an inertia published once, latched
(reliable, transient-local), before the advisor starts needs the reader made reliable and
transient-local by ``qos_overrides`` (see config/microsat_500km.yaml) — which then refuses
volatile publishers, so it cannot be the default.  Outputs
are reliable and transient-local (latched: a late joiner gets the latest decision).
"""

from __future__ import annotations

import copy

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSPolicyKind, QoSProfile, ReliabilityPolicy
from rclpy.qos_overriding_options import QoSOverridingOptions

#: Highest input rate per topic the node is sized for (Hz), and the input queue that holds a
#: burst of a second at that rate while a solve or a file rotation keeps the executor busy.
MAX_INPUT_RATE_HZ = 1000
INPUT_DEPTH = MAX_INPUT_RATE_HZ

#: Inputs: best effort (accepts reliable and best-effort publishers), volatile (a late joiner
#: needs no old torque), a second of burst at 1 kHz.
INPUT_QOS = QoSProfile(
    depth=INPUT_DEPTH,
    reliability=ReliabilityPolicy.BEST_EFFORT,
    durability=DurabilityPolicy.VOLATILE,
    history=HistoryPolicy.KEEP_LAST,
)
#: Outputs: the latest decision for late joiners.
LATCHED_QOS = QoSProfile(
    depth=1,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
    history=HistoryPolicy.KEEP_LAST,
)
#: What a typical estimator offers (reliable, volatile): the harness, the demo and the player
#: use it.
PUBLISHER_QOS = QoSProfile(
    depth=INPUT_DEPTH,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
    history=HistoryPolicy.KEEP_LAST,
)
DIAGNOSTICS_QOS = QoSProfile(
    depth=10,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
    history=HistoryPolicy.KEEP_LAST,
)

#: /clock of a simulation (the demo, the Basilisk plant): reliable, volatile, the last 10
CLOCK_QOS = QoSProfile(depth=10)


def overridable() -> QoSOverridingOptions:
    """
    Return the QoS overriding options of every publisher and subscription of the advisor.

    Each takes ``qos_overrides./<topic>.<entity>.<policy>`` parameters (read-only, set at
    start: a parameter file or ``-p``) for these policies.
    """
    return QoSOverridingOptions(
        policy_kinds=(
            QoSPolicyKind.HISTORY,
            QoSPolicyKind.DEPTH,
            QoSPolicyKind.RELIABILITY,
            QoSPolicyKind.DURABILITY,
        )
    )


def fresh(profile: QoSProfile) -> QoSProfile:
    """Return a copy (rclpy applies the overrides to the profile object it is given)."""
    return copy.copy(profile)
