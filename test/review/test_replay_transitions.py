# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Review of issue 18.

The replay is the node across what happens outside the inputs — the NO TARGET before exit, a
lifecycle node's activate/deactivate (it starts inactive) — every recorded decision compared, none
different.
"""

from __future__ import annotations

from lifecycle_msgs.msg import Transition
from msg_adapters import is_no_target
from sat_equilibria_ros.review.replay import replay_offline
from sat_equilibria_ros.ros.lifecycle import LifecycleAdvisor

from ..ros.test_graph import _Manager
from ..ros.test_node import DAMPING, J, T
from ..ros_harness import Harness


def test_the_no_target_at_exit_replays(tmp_path):
    h = Harness(
        {
            'damping': DAMPING,
            'max_rate_hz': 1000.0,
            'mcap.enabled': True,
            'mcap.path': str(tmp_path / 'x'),
        }
    )
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(lambda: h.received['target_attitude'], timeout=20)
        assert h.spin_until(lambda: h.node.idle, timeout=20)
        h.node.withdraw_before_exit()  # what run() does on SIGINT/SIGTERM
        assert h.spin_until(lambda: is_no_target(h.received['target_attitude'][-1]), timeout=20)
    finally:
        h.close()
    report = replay_offline([tmp_path / 'x'])
    assert report.recorded_outputs == 2 and report.compared == 2 and report.differences == [], (
        report.text()
    )


def test_a_lifecycle_run_replays(tmp_path):
    h = Harness(
        {
            'damping': DAMPING,
            'max_rate_hz': 1000.0,
            'mcap.enabled': True,
            'mcap.path': str(tmp_path / 'lc'),
        },
        node_class=LifecycleAdvisor,
        wait=False,
    )
    try:
        m = _Manager(h)
        assert m.transition(Transition.TRANSITION_CONFIGURE)
        assert h.spin_until(lambda: h.pub_torque.get_subscription_count() > 0, timeout=10)
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(
            lambda: h.node.state.ready, timeout=20
        )  # taken while inactive, not decided
        assert m.transition(Transition.TRANSITION_ACTIVATE)
        assert h.spin_until(lambda: h.received['target_attitude'], timeout=20)
        assert m.transition(Transition.TRANSITION_DEACTIVATE)
        assert h.spin_until(lambda: is_no_target(h.received['target_attitude'][-1]), timeout=20)
        h.send_torque(T * 1.01, 3.0)  # inactive: taken, not decided
        assert h.spin_until(lambda: h.node.state.torque.stamp_ns == 3_000_000_000, timeout=20)
        assert m.transition(Transition.TRANSITION_ACTIVATE)  # decided at once on what is in force
        assert h.spin_until(lambda: len(h.received['target_attitude']) == 3, timeout=20)
        assert h.spin_until(lambda: h.node.idle, timeout=20)
        assert m.transition(Transition.TRANSITION_DEACTIVATE)
        assert m.transition(Transition.TRANSITION_CLEANUP)
    finally:
        h.close()
    report = replay_offline([tmp_path / 'lc'])
    assert report.recorded_outputs == 4 and report.compared == 4 and report.differences == [], (
        report.text()
    )
