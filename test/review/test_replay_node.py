# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 18.

A run recorded through a real node — parameter changes (damping, hysteresis,
future_stamp_tolerance_s), a body_frame_id rename, rejected and future-stamped inputs, a region
crossing, a rate limit that defers — replays through the same decision loop with every recorded
decision compared and none different, and the same rejections counted.
"""

from __future__ import annotations

import time

from msg_adapters import is_no_target
import numpy as np
from rclpy.parameter import Parameter
from sat_equilibria_ros.review.replay import replay_offline

from ..ros.test_node import DAMPING, J, T
from ..ros_harness import Harness


def test_a_recorded_run_replays_decision_by_decision(tmp_path):
    h = Harness(
        {
            'damping': DAMPING,
            'max_rate_hz': 10.0,
            'mcap.enabled': True,
            'mcap.path': str(tmp_path / 'run'),
            'stale_timeout_s': 0.0,
        }
    )
    try:
        def now():  # stamps on the node's clock
            return h.node.get_clock().now().nanoseconds / 1e9

        def rejections():
            return sum(h.node.rejected.values())

        h.send_inertia(J, now())
        h.send_torque(T, now())
        assert h.spin_until(lambda: h.received['target_attitude'], timeout=20)
        # a ramp across the 24 → 16 boundary, faster than the rate limit (deferred solves)
        for k in range(40):
            h.send_torque(T * (1.0 + 0.05 * k), now())
            h.spin_for(0.02)
        # rejected inputs: non-finite, wrong frame, far in the future
        # (each taken in a turn of its own: inputs that arrive in one turn are conflated to the
        # newest)
        for k, (value, frame, ahead) in enumerate(
            (([np.nan, 0.0, 0.0], 'base_link', 0.0), (T, 'map', 0.0), (T, 'base_link', 1e5))
        ):
            h.send_torque(value, now() + ahead, frame=frame)
            assert h.spin_until(lambda: rejections() == k + 1)
        for name, value in (
            ('damping', 0.02),
            ('hysteresis_deg', 5.0),
            ('future_stamp_tolerance_s', 0.5),
        ):
            assert h.node.set_parameters([Parameter(name, value=value)])[0].successful
            n = h.node.received['/disturbance_torque']
            h.send_torque(T * 1.5, now())
            assert h.spin_until(
                lambda: h.node.received['/disturbance_torque'] == n + 1 and h.node.idle
            )
        assert h.node.set_parameters([Parameter('body_frame_id', value='body')])[0].successful
        n = h.node.received['/disturbance_torque']
        h.send_torque(T, now())  # still in the old frame: rejected
        assert h.spin_until(
            lambda: h.node.received['/disturbance_torque'] == n + 1 and h.node.idle
        )
        assert "is not body_frame_id 'body'" in h.node.last_rejection
        h.send_inertia(J, now(), frame='body')
        h.send_torque(T * 1.2, now(), frame='body')
        assert h.spin_until(
            lambda: (
                h.node.idle
                and h.received['target_attitude']
                and not is_no_target(h.received['target_attitude'][-1])
            ),
            timeout=20,
        )
        rejected = rejections()
        n = len(h.received['/diagnostics'])  # a health status with the final counts, recorded
        assert h.spin_until(
            lambda: any(
                kv.key == 'rejected_total' and kv.value == str(rejected)
                for arr in h.received['/diagnostics'][n:]
                for st in arr.status
                for kv in st.values
            )
        )
        decisions = h.node.loop.decisions
    finally:
        h.close()
    assert rejected >= 4 and decisions >= 8
    report = replay_offline([tmp_path / 'run'])
    text = report.text()
    assert report.recorded_outputs == decisions, text
    assert report.compared == report.recorded_outputs and report.unmatched == 0, text
    assert report.differences == [], text
    assert report.rejected == rejected == report.recorded_rejected, text
    assert report.changed_counts == [] and report.changed_targets == []
    assert 'differences: 0' in text
    # the same log with another damping: the replay says what changes, and where first
    changed = replay_offline([tmp_path / 'run'], overrides={'damping': 0.0})
    assert changed.changed_targets and changed.differences
    assert 'first divergence at log time' in changed.text()


def test_a_turn_that_sheds_replays_the_same(tmp_path):
    """
    A node behind its inputs sheds the oldest, and the replay of its log sheds the same way.

    The node (300 torques taken in one turn, the oldest 150 NaN) sheds the oldest beyond
    ``events.TURN_MAX`` — logged and counted, neither gated nor decided on —, decides on the
    newest; the replay of its log sheds the inputs logged at that time the same way: the same
    decisions, rejections and shed counts.
    """
    from geometry_msgs.msg import Vector3Stamped
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sat_equilibria_ros.advisor.events import TURN_MAX

    h = Harness(
        {
            'damping': DAMPING,
            'max_rate_hz': 10.0,
            'mcap.enabled': True,
            'mcap.path': str(tmp_path / 'run'),
            'stale_timeout_s': 0.0,
        }
    )
    watcher = Node('watcher', context=h.context)
    seen: list = []
    watcher.create_subscription(
        Vector3Stamped,
        'disturbance_torque',
        seen.append,
        QoSProfile(depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT),
    )
    other = SingleThreadedExecutor(context=h.context)
    other.add_node(watcher)
    try:
        def now():
            return h.node.get_clock().now().nanoseconds / 1e9

        h.send_inertia(J, now())
        h.send_torque(T, now())
        assert h.spin_until(lambda: h.received['target_attitude'] and h.node.idle, timeout=20)
        deadline, sent = time.monotonic() + 30, 1
        while watcher.count_publishers('disturbance_torque') < 1 or len(seen) < 1:  # (matched)
            h.send_torque(T, now())
            sent += 1
            other.spin_once(timeout_sec=0.05)
            assert time.monotonic() < deadline
        assert h.spin_until(
            lambda: h.node.idle and h.node.loop.received['/disturbance_torque'] == sent, timeout=20
        )
        start, received = len(seen), sent
        t0 = now()
        for k in range(300):  # the node does not spin meanwhile: they wait for one turn
            h.send_torque([np.nan, 0.0, 0.0] if k < 150 else T * (1 + 1e-4 * k), t0 + 1e-4 * k)
        deadline = time.monotonic() + 30
        while (
            len(seen) < start + 300 and time.monotonic() < deadline
        ):  # delivered (to the node's reader too)
            other.spin_once(timeout_sec=0.05)
        assert len(seen) == start + 300
        ok = h.spin_until(
            lambda: h.node.idle and h.node.loop.received['/disturbance_torque'] == received + 300,
            timeout=30,
        )
        assert ok, (
            h.node.loop.received,
            received,
            h.node.lost,
            h.node.loop.shed,
            start,
            len(seen),
        )
        shed, rejected = h.node.loop.shed['/disturbance_torque'], sum(h.node.rejected.values())
        n = len(h.received['/diagnostics'])
        assert h.spin_until(
            lambda: any(
                kv.key == 'shed_total' and kv.value == str(shed)
                for arr in h.received['/diagnostics'][n:]
                for st in arr.status
                for kv in st.values
            )
        )
        decisions = h.node.loop.decisions
        in_force = h.node.loop.state.torque.value.copy()
    finally:
        other.remove_node(watcher)
        watcher.destroy_node()
        h.close()
    assert 0 < shed <= 300 - TURN_MAX  # (one turn took more than TURN_MAX of them)
    np.testing.assert_array_equal(in_force, T * (1 + 1e-4 * 299))  # the newest
    if shed == 300 - TURN_MAX:  # (all 300 in one turn: every NaN among the shed)
        assert rejected == 0
    report = replay_offline([tmp_path / 'run'])
    text = report.text()
    assert report.recorded_outputs == decisions and report.differences == [], text
    assert report.rejected == rejected == report.recorded_rejected, text
    # every input that reached the node is in the log: the inertia, the torques before, the 300
    assert report.inputs == 1 + received + 300, text
    assert report.recorded_shed == shed and f'(it fell behind): {shed}' in text, text
