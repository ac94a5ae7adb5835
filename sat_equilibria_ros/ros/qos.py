"""QoS of the advisor's topics (the defaults; each is overridable by ``qos_overrides``)."""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

#: Highest input rate per topic the node is sized for (Hz), and the input queue that holds a
#: burst of a second at that rate while a solve or a file rotation keeps the executor busy.
MAX_INPUT_RATE_HZ = 1000
INPUT_DEPTH = MAX_INPUT_RATE_HZ

#: Inputs: reliable, volatile (a late joiner needs no old torque), a second of burst at 1 kHz.
INPUT_QOS = QoSProfile(depth=INPUT_DEPTH, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)
#: Outputs: the latest decision for late joiners.
LATCHED_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL, history=HistoryPolicy.KEEP_LAST)
DIAGNOSTICS_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)
