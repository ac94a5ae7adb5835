# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
What an independent hostile review of the hardening found, each fixed and held here.

A /clock message that killed the node, clock resets that left an old target latched, a gyrostat
solver failure that skipped the failure path, inputs whose order decided whether they poisoned the
state, a rollback that threw good inputs away, parameters that made every solve fail, a frame id
that filled the disk, a renamed frame keeping its old inputs, a target that never refreshed, and
false losses from a second publisher.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Vector3Stamped
from msg_adapters import is_no_target, target_from_msg, vector_to_msg
import numpy as np
import pytest
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from sat_equilibria_ros.core.attitude import dcm_from_quaternion_xyzw, rotation_angle
from sat_equilibria_ros.ros.qos import PUBLISHER_QOS

from .test_node import DAMPING, J, T, W0
from .test_node_hardening import _set_clock, _sim_harness, diagnostics_with, expected_stable, start
from ..domains import fresh_domain
from ..ros_harness import Harness, stamp


@pytest.fixture
def h():
    harness = Harness({'damping': DAMPING, 'max_rate_hz': 1000.0})
    yield harness
    harness.close()


def _target_is_stable_for(msg, inertia, torque) -> bool:
    q = target_from_msg(msg)
    return (
        q is not None
        and float(
            np.min(rotation_angle(expected_stable(inertia, torque), dcm_from_quaternion_xyzw(q)))
        )
        < 1e-9
    )


def test_a_negative_clock_message_does_not_kill_the_node_process():
    import rclpy
    from rclpy.node import Node

    domain = fresh_domain()
    env = {
        **os.environ,
        'ROS_DOMAIN_ID': str(domain),
        'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
    }
    proc = subprocess.Popen(
        [
            sys.executable,
            '-m',
            'sat_equilibria_ros.ros.node',
            '--ros-args',
            '-p',
            'use_sim_time:=true',
            '-p',
            f'damping:={DAMPING}',
        ],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx, domain_id=domain)
    node = Node('hostile_clock', context=ctx)
    try:
        clock = node.create_publisher(Clock, '/clock', 10)
        deadline = time.monotonic() + 60
        while clock.get_subscription_count() == 0:
            assert time.monotonic() < deadline and proc.poll() is None, (
                'the node never subscribed to /clock'
            )
            time.sleep(0.05)
        from builtin_interfaces.msg import Time

        # until the node took a negative one (its one line: what is published before its side of
        # discovery completes never reaches it), then a good one; then it goes on: it still advises
        lines = _lines_of(proc.stderr)
        while True:
            for sec in (5, -1, -7):
                clock.publish(Clock(clock=Time(sec=sec)))
            if lines.wait_for('the node goes on', timeout=1.0):
                break
            assert time.monotonic() < deadline and proc.poll() is None, lines.text()[-800:]
        clock.publish(Clock(clock=Time(sec=6)))
        targets = _advice_from(ctx, node, domain)
        assert targets and not is_no_target(targets[-1]) and proc.poll() is None, lines.text()[
            -800:
        ]
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
        proc.terminate()
        proc.wait(timeout=20)
    assert proc.returncode == 0


class _lines_of:
    """The lines of a text stream, read by a thread; ``wait_for`` a line containing a text."""

    def __init__(self, stream) -> None:
        import threading

        self.lines: list[str] = []
        self._new = threading.Condition()
        threading.Thread(target=self._read, args=(stream,), daemon=True).start()

    def _read(self, stream) -> None:
        for line in stream:
            with self._new:
                self.lines.append(line)
                self._new.notify_all()

    def wait_for(self, text: str, timeout: float) -> bool:
        with self._new:
            return self._new.wait_for(
                lambda: any(text in line for line in self.lines), timeout=timeout
            )

    def text(self) -> str:
        return ''.join(self.lines)


def _advice_from(ctx, node, domain: int) -> list:
    """
    Send an inertia and a torque to the node process; return the targets it published.

    The inputs are repeated until it answers (best effort); the targets are those it published
    within a generous deadline.
    """
    from geometry_msgs.msg import InertiaStamped, QuaternionStamped
    from msg_adapters import inertia_to_msg
    from rclpy.executors import SingleThreadedExecutor
    from sat_equilibria_ros.ros.qos import LATCHED_QOS

    got: list = []
    node.create_subscription(QuaternionStamped, 'target_attitude', got.append, LATCHED_QOS)
    p_i = node.create_publisher(InertiaStamped, 'inertia', PUBLISHER_QOS)
    p_t = node.create_publisher(Vector3Stamped, 'disturbance_torque', PUBLISHER_QOS)
    j = InertiaStamped(inertia=inertia_to_msg(J))
    j.header.stamp, j.header.frame_id = stamp(1.0), 'base_link'
    t = Vector3Stamped(vector=vector_to_msg(T))
    t.header.stamp, t.header.frame_id = stamp(2.0), 'base_link'
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    deadline = time.monotonic() + 60
    while not got and time.monotonic() < deadline:
        p_i.publish(j)
        p_t.publish(t)
        retry = time.monotonic() + 1.0
        while not got and time.monotonic() < retry:
            ex.spin_once(timeout_sec=0.05)
    ex.remove_node(node)
    return got


def test_a_solve_deferred_before_a_clock_reset_still_happens():
    h, clock = _sim_harness(max_rate_hz=1.0)
    try:
        _set_clock(h, clock, 100.0)
        start(h, 99.0, 100.0)
        n = h.node.received['/disturbance_torque']
        h.send_torque(T * 1.5, 100.5)  # within the 1 s rate period: deferred
        assert h.spin_until(lambda: h.node.received['/disturbance_torque'] == n + 1)
        assert not h.node.idle
        _set_clock(h, clock, 5.0)  # the simulation restarts before the period is over
        assert h.spin_until(
            lambda: (
                h.node.idle
                and _target_is_stable_for(h.received['target_attitude'][-1], J, T * 1.5)
            )
        )
    finally:
        h.close()


def test_inputs_go_stale_after_a_clock_reset_too():
    h, clock = _sim_harness(stale_timeout_s=5.0)
    try:
        _set_clock(h, clock, 106.0)
        start(h, 106.0, 106.0)
        _set_clock(h, clock, 5.0)  # the simulation restarts, then runs on without inputs
        for t in range(6, 20):
            _set_clock(h, clock, float(t))
            h.spin_for(0.05)
        assert h.spin_until(lambda: is_no_target(h.received['target_attitude'][-1]))
        assert h.spin_until(
            lambda: h.received['classification'][-1].level == DiagnosticStatus.STALE
        )
        n = len(h.received['/diagnostics'])
        assert h.spin_until(
            lambda: any(
                st.name.endswith('health')
                for arr in h.received['/diagnostics'][n:]
                for st in arr.status
            )
        )
        health = [
            st
            for arr in h.received['/diagnostics']
            for st in arr.status
            if st.name.endswith('health')
        ][-1]
        assert all(
            not kv.value.startswith('-') for kv in health.values if kv.key.endswith('_age_s')
        )
    finally:
        h.close()


def test_an_uncertified_gyrostat_solve_takes_the_failure_path(h, monkeypatch):
    from dataclasses import replace

    import sat_equilibria_ros.core.gyrostat.direct as direct

    rotor = h.probe.create_publisher(Vector3Stamped, 'rotor_momentum', PUBLISHER_QOS)
    assert h.spin_until(lambda: rotor.get_subscription_count() > 0)
    start(h)

    def send_rotor(k, sec):
        msg = Vector3Stamped(vector=vector_to_msg(k))
        msg.header.stamp, msg.header.frame_id = stamp(sec), 'base_link'
        rotor.publish(msg)

    send_rotor([0.0, 0.02, 0.0], 3.0)
    assert h.spin_until(
        lambda: h.received['target_attitude'][-1].header.stamp.sec == 3, timeout=10
    )
    real = direct.solve_reduced

    def uncertified(*args, **kw):
        y, a, deg, rep = real(*args, **kw)
        return y, a, deg, replace(rep, certified=False, real_complete=False, failed=2)

    monkeypatch.setattr(direct, 'solve_reduced', uncertified)
    n = len(h.received['target_attitude'])
    send_rotor([0.0, 0.021, 0.0], 4.0)
    assert h.spin_until(lambda: h.node.solve_failures == 1, timeout=10)
    assert h.spin_until(lambda: len(h.received['target_attitude']) > n)
    assert is_no_target(h.received['target_attitude'][n])  # the failure withdraws the target
    assert h.spin_until(
        lambda: diagnostics_with(
            h, lambda st: st.level == DiagnosticStatus.ERROR and 'solver failed' in st.message
        )
    )
    assert any(
        s.level == DiagnosticStatus.ERROR and 'solver failed' in s.message
        for s in h.received['classification']
    )
    np.testing.assert_array_equal(
        h.node.state.rotor.value, [0.0, 0.02, 0.0]
    )  # the failing one is dropped


def test_an_unusable_input_that_came_first_does_not_lock_out_the_good_ones(h):
    rotor = h.probe.create_publisher(Vector3Stamped, 'rotor_momentum', PUBLISHER_QOS)
    assert h.spin_until(lambda: rotor.get_subscription_count() > 0)
    msg = Vector3Stamped(vector=vector_to_msg([1e308, 0.0, 0.0]))
    msg.header.stamp, msg.header.frame_id = stamp(0.5), 'base_link'
    rotor.publish(msg)  # before any inertia: it cannot be checked yet
    assert h.spin_until(lambda: h.node.received.get('/rotor_momentum') == 1)
    h.send_inertia(J, 1.0)
    for k in range(3):
        h.send_torque(T * (1 + 0.01 * k), 2.0 + k)
    assert h.spin_until(
        lambda: (
            h.received['target_attitude']
            and h.received['target_attitude'][-1].header.stamp.sec == 4
        )
    )
    assert _target_is_stable_for(h.received['target_attitude'][-1], J, T * 1.02)
    assert h.node.rejected.get('/rotor_momentum') == 1 and not h.node.rejected.get(
        '/disturbance_torque'
    )


def test_a_mean_motion_whose_square_underflows_is_refused_at_set_time(h):
    start(h)
    result = h.node.set_parameters([Parameter('orbit.mean_motion', value=1e-200)])[0]
    assert not result.successful and 'ω0²' in result.reason
    # libration.mean_motion is in force with orbit.type libration only: that combination, at once
    result = h.node.set_parameters_atomically(
        [
            Parameter('libration.mean_motion', value=1e-300),
            Parameter('orbit.type', value='libration'),
        ]
    )
    assert not result.successful and 'ω0²' in result.reason
    assert h.node.engine.config.mean_motion == pytest.approx(W0)


def test_a_megabyte_frame_id_is_quoted_short(h):
    start(h)
    h.send_torque(T, 3.0, frame='x' * 1_000_000)
    assert h.spin_until(lambda: h.node.rejected.get('/disturbance_torque') == 1)
    assert len(h.node.last_rejection) < 600
    assert h.spin_until(lambda: len(h.received['/diagnostics']) > 2)
    assert (
        max(
            len(kv.value)
            for arr in h.received['/diagnostics']
            for st in arr.status
            for kv in st.values
        )
        < 600
    )


def test_renaming_the_body_frame_drops_the_old_inputs_and_withdraws(h):
    start(h)
    assert h.node.set_parameters([Parameter('body_frame_id', value='sat_body')])[0].successful
    assert h.spin_until(lambda: is_no_target(h.received['target_attitude'][-1]))
    assert not h.node.state.ready
    h.send_inertia(J, 5.0, frame='sat_body')
    h.send_torque(T, 5.0, frame='sat_body')
    assert h.spin_until(lambda: not is_no_target(h.received['target_attitude'][-1]))


def test_a_steady_input_keeps_refreshing_the_target_stamp(h):
    start(h)
    for k in range(3, 8):
        h.send_torque(T, float(k))  # the same value, newer stamps
        assert h.spin_until(lambda: h.received['target_attitude'][-1].header.stamp.sec == k)
    n, taken = len(h.received['target_attitude']), h.node.received['/disturbance_torque']
    h.send_torque(T, 7.0)  # the same message again: nothing new to say
    assert h.spin_until(
        lambda: h.node.received['/disturbance_torque'] == taken + 1 and h.node.idle
    )
    h.spin_for(0.3)  # (a target it would have published would be on its way)
    assert len(h.received['target_attitude']) == n


def test_a_publisher_that_comes_and_goes_causes_no_false_losses(h):
    # (taken: decided on, or superseded by a newer one that arrived in the same turn)
    def taken() -> int:
        return (
            h.node.received['/disturbance_torque'] + h.node.loop.superseded['/disturbance_torque']
        )

    start(h)
    n0 = taken()
    for k in range(30):
        h.send_torque(T * (1 + 1e-4 * k), 3.0 + k * 0.01)
        h.spin_for(0.01)
    other = h.probe.create_publisher(Vector3Stamped, 'disturbance_torque', PUBLISHER_QOS)
    assert h.spin_until(
        lambda: h.node._input_subscriptions['/disturbance_torque'].get_publisher_count() == 2
    )
    msg = Vector3Stamped(vector=vector_to_msg(T))
    msg.header.stamp, msg.header.frame_id = stamp(3.5), 'base_link'
    other.publish(msg)
    assert h.spin_until(lambda: taken() >= n0 + 31)
    h.probe.destroy_publisher(other)
    assert h.spin_until(
        lambda: h.node._input_subscriptions['/disturbance_torque'].get_publisher_count() == 1
    )
    for k in range(30):
        h.send_torque(T * (1 + 1e-4 * k), 4.0 + k * 0.01)
        h.spin_for(0.01)
    assert h.spin_until(lambda: taken() >= n0 + 61), (taken(), n0)
    assert sum(h.node.lost.values()) == 0
