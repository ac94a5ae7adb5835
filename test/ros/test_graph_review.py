# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Review findings on the ROS graph (issue 11), each held by a test.

A latched inertia publisher reached through qos_overrides; withdrawals that clear the 3D markers
and the plotted target; NO TARGET before a managed node shuts down from active; nothing recorded
that an inactive node did not publish; no lifecycle publishers leaked and no old values shown
across cleanup/configure; a node that cannot start says so in one line and leaves no unfinished
log; an override that matches no topic is said.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys

from geometry_msgs.msg import InertiaStamped
from lifecycle_msgs.msg import Transition
from msg_adapters import inertia_to_msg, is_no_target
from msg_adapters.markers import VALUE_NAMES
import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sat_equilibria_ros.logs.bag import read_messages, scan
from sat_equilibria_ros.ros.lifecycle import LifecycleAdvisor
from sat_equilibria_ros.ros.node import LATCHED_QOS
from std_msgs.msg import Float64MultiArray
from visualization_msgs.msg import Marker, MarkerArray

from .test_graph import _Manager
from .test_node import DAMPING, J, T, values
from .test_node_review import _lines_of
from ..domains import fresh_domain
from ..ros_harness import Harness, stamp


def test_a_latched_inertia_published_before_the_node_arrives_with_the_overrides():
    """
    Mass properties published once, reliable + transient-local, before the advisor starts.

    A best-effort reader gets no history; with the documented overrides it does.
    """
    context = rclpy.context.Context()
    domain = fresh_domain()
    rclpy.init(context=context, domain_id=domain)
    early = rclpy.create_node('mass_properties', context=context)
    pub = early.create_publisher(
        InertiaStamped,
        'inertia',
        QoSProfile(
            depth=1,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL,
        ),
    )
    msg = InertiaStamped(inertia=inertia_to_msg(J))
    msg.header.stamp, msg.header.frame_id = stamp(1.0), 'base_link'
    pub.publish(msg)
    try:
        h = Harness(
            {
                'damping': DAMPING,
                'qos_overrides./inertia.subscription.reliability': 'reliable',
                'qos_overrides./inertia.subscription.durability': 'transient_local',
            },
            domain_id=domain,
        )
        try:
            h.executor.add_node(early)
            h.send_torque(T, 2.0)
            assert h.spin_until(
                lambda: (
                    h.received['target_attitude']
                    and not is_no_target(h.received['target_attitude'][-1])
                )
            )
            assert h.node.received['/inertia'] == 1
        finally:
            h.executor.remove_node(early)
            h.close()
    finally:
        early.destroy_node()
        rclpy.try_shutdown(context=context)


def _late(h: Harness, msg_type, topic: str):
    got: list = []
    sub = h.probe.create_subscription(msg_type, topic, got.append, LATCHED_QOS)
    assert h.spin_until(lambda: got)
    h.probe.destroy_subscription(sub)
    return got[-1]


def _assert_cleared(h: Harness) -> None:
    markers = _late(h, MarkerArray, 'equilibria_markers').markers
    assert markers[0].action == Marker.DELETEALL
    assert not any(m.ns in ('target', 'equilibria') for m in markers)
    assert any(m.ns == 'target_label' and m.text.startswith('NO TARGET') for m in markers)
    data = dict(zip(VALUE_NAMES, _late(h, Float64MultiArray, 'advice_values').data))
    assert math.isnan(data['target_index']) and math.isnan(data['target_angle_deg'])


def test_a_stale_withdrawal_clears_the_markers_and_the_plotted_target():
    h = Harness({'damping': DAMPING, 'stale_timeout_s': 0.5})
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(lambda: h.received['target_attitude'])
        assert any(m.ns == 'target' for m in _late(h, MarkerArray, 'equilibria_markers').markers)
        assert h.spin_until(lambda: is_no_target(h.received['target_attitude'][-1]))
        _assert_cleared(h)
    finally:
        h.close()


def test_deactivate_and_shutdown_withdraw_and_inactive_records_nothing_unpublished(tmp_path):
    h = Harness(
        {
            'damping': DAMPING,
            'max_rate_hz': 1000.0,
            'mcap.enabled': True,
            'mcap.path': str(tmp_path / 'a'),
        },
        node_class=LifecycleAdvisor,
        wait=False,
    )
    try:
        m = _Manager(h)
        assert m.transition(Transition.TRANSITION_CONFIGURE)
        managed = len(h.node._managed_entities)
        for _ in range(3):  # cleanup/configure cycles leak no lifecycle publishers
            assert m.transition(Transition.TRANSITION_CLEANUP) and m.transition(
                Transition.TRANSITION_CONFIGURE
            )
        assert len(h.node._managed_entities) == managed
        assert h.spin_until(lambda: h.pub_torque.get_subscription_count() > 0, timeout=10)
        # inactive: /diagnostics is not published, so not recorded either (over two of its periods)
        fired: list = []
        slow = {
            t: t.callback for t in h.node.timers if t.timer_period_ns >= 500_000_000
        }  # the 1 Hz health
        for t, inner in slow.items():
            t.callback = lambda t=t, inner=inner: (fired.append(t), inner())
        try:
            assert h.spin_until(lambda: len(fired) >= 2)
        finally:
            for t, inner in slow.items():
                t.callback = inner
        assert m.transition(Transition.TRANSITION_ACTIVATE)
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(lambda: h.received['target_attitude'])
        assert m.transition(Transition.TRANSITION_DEACTIVATE)
        assert h.spin_until(lambda: is_no_target(h.received['target_attitude'][-1]))
        _assert_cleared(h)
        # after cleanup + configure nothing of the old inputs is described
        assert m.transition(Transition.TRANSITION_CLEANUP) and m.transition(
            Transition.TRANSITION_CONFIGURE
        )
        assert h.node.last_advice is None and not h.node.target_valid
        assert m.transition(Transition.TRANSITION_ACTIVATE)
        h.send_inertia(J, 3.0)
        h.send_torque(T, 4.0)
        n = len(h.received['target_attitude'])
        assert h.spin_until(
            lambda: (
                len(h.received['target_attitude']) > n
                and not is_no_target(h.received['target_attitude'][-1])
            )
        )
        # shutdown from active: NO TARGET first, the classification says why
        assert m.transition(Transition.TRANSITION_ACTIVE_SHUTDOWN) and m.state() == 'finalized'
        assert h.spin_until(lambda: is_no_target(h.received['target_attitude'][-1]))
        assert values(h.received['classification'][-1])['status'] == 'shutdown'
    finally:
        h.close()
    files = sorted((tmp_path / 'a').glob('*.mcap'))
    assert files and all(scan(f).complete for f in files)
    first = list(read_messages(files[0]))
    # the first configurations were never active: nothing of the advice was published, so none
    # is recorded (their /diagnostics were published — a monitor sees every lifecycle state —
    # and are recorded as published)
    assert not any(
        x.topic.endswith(('/target_attitude', '/classification', '/equilibria')) for x in first
    )


def _node(*ros_args: str, tmp_path) -> subprocess.CompletedProcess:
    env = {
        **os.environ,
        'ROS_DOMAIN_ID': str(fresh_domain()),
        'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
    }
    return subprocess.run(
        [sys.executable, '-m', 'sat_equilibria_ros.ros.node', '--ros-args', *ros_args],
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
        cwd=tmp_path,
    )


def test_a_node_that_cannot_start_says_so_in_one_line_and_finishes_its_log(tmp_path):
    p = _node(
        '-p',
        'mcap.enabled:=true',
        '-p',
        f'mcap.path:={tmp_path / "bad"}',
        '-p',
        'qos_overrides./disturbance_torque.subscription.reliability:=reliabel',
        tmp_path=tmp_path,
    )
    assert p.returncode == 1
    lines = [x for x in p.stderr.splitlines() if x.startswith('equilibrium_advisor: cannot start')]
    assert len(lines) == 1 and 'Traceback' not in p.stderr, p.stderr
    assert all(scan(f).complete for f in (tmp_path / 'bad').glob('*.mcap'))


def test_an_override_for_a_topic_the_node_does_not_have_is_said(tmp_path):
    import signal

    env = {
        **os.environ,
        'ROS_DOMAIN_ID': str(fresh_domain()),
        'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
    }
    proc = subprocess.Popen(
        [
            sys.executable,
            '-m',
            'sat_equilibria_ros.ros.node',
            '--ros-args',
            '-r',
            '__ns:=/sat1',
            '-p',
            'qos_overrides./disturbance_torque.subscription.reliability:=reliable',
        ],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        cwd=tmp_path,
    )
    said = (
        'qos_overrides./disturbance_torque.subscription.reliability matches no publisher or '
        'subscription'
    )
    try:
        lines = _lines_of(proc.stdout)
        assert lines.wait_for('started ', timeout=120), lines.text()[-800:]
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=30) == 0
    finally:
        proc.kill()
    assert lines.wait_for(said, timeout=10), lines.text()[-800:]
