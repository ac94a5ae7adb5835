# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Republish a log's recorded inputs on their topics at the recorded timing.

A stand-in for ``ros2 bag play``, so a running advisor can be driven from a log:
``replay --publish``.
"""

from __future__ import annotations

from pathlib import Path
import time

import rclpy
from rclpy.node import Node
from rclpy.publisher import Publisher

from .qos import PUBLISHER_QOS
from ..review.reading import advisor_kind, INPUTS, leaf_kind, read_logs, ReadProblems


def publish(
    files: list[Path],
    rate: float = 1.0,
    namespace: str = '',
    log=print,
    problems: ReadProblems | None = None,
) -> int:
    """
    Republish the recorded inputs at recorded timing / ``rate``; returns the count sent.

    ``problems`` collects undecodable messages and damaged file ends.
    """
    if not rate > 0:
        raise ValueError('rate must be positive')
    rclpy.init()
    node = Node('bag_player', namespace=namespace)
    pubs: dict[str, Publisher] = {}
    sent = 0
    try:
        msgs = [m for m in read_logs(files, problems) if advisor_kind(m, INPUTS, problems)]
        if not msgs:
            return 0
        t0_log, t0_wall = msgs[0].log_time_ns, time.monotonic()
        for m in msgs:
            leaf = leaf_kind(m.topic, INPUTS)
            if leaf is None:  # (never: advisor_kind kept only the inputs)
                continue
            if leaf not in pubs:
                pubs[leaf] = node.create_publisher(type(m.msg), leaf, PUBLISHER_QOS)
                time.sleep(0.2)  # give discovery a moment before the first message
                t0_wall += 0.2
            delay = t0_wall + (m.log_time_ns - t0_log) / 1e9 / rate - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            pubs[leaf].publish(m.msg)
            sent += 1
        log(f'republished {sent} input messages from {len(files)} file(s) at rate {rate:g}')
        return sent
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
