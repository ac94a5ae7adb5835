"""What an independent hostile review of the hardening found, each fixed and held here:
a /clock message that killed the node, clock resets that left an old target latched, a
gyrostat solver failure that skipped the failure path, inputs whose order decided whether
they poisoned the state, a rollback that threw good inputs away, parameters that made every
solve fail, a frame id that filled the disk, a renamed frame keeping its old inputs, a target
that never refreshed, and false losses from a second publisher."""

from __future__ import annotations

import os
import random
import subprocess
import sys
import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Vector3Stamped
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock

from msg_adapters import is_no_target, target_from_msg, vector_to_msg
from sat_equilibria_ros.core.attitude import dcm_from_quaternion_xyzw, rotation_angle
from sat_equilibria_ros.ros.qos import PUBLISHER_QOS

from ..ros_harness import Harness, stamp
from .test_node import DAMPING, W0, J, T
from .test_node_hardening import _set_clock, _sim_harness, diagnostics_with, expected_stable, start


@pytest.fixture
def h():
    harness = Harness({"damping": DAMPING, "max_rate_hz": 1000.0})
    yield harness
    harness.close()


def _target_is_stable_for(msg, inertia, torque) -> bool:
    q = target_from_msg(msg)
    return q is not None and float(np.min(rotation_angle(expected_stable(inertia, torque),
                                                          dcm_from_quaternion_xyzw(q)))) < 1e-9


def test_a_negative_clock_message_does_not_kill_the_node_process():
    import rclpy
    from rclpy.node import Node

    domain = random.randint(1, 200)
    env = {**os.environ, "ROS_DOMAIN_ID": str(domain), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    proc = subprocess.Popen([sys.executable, "-m", "sat_equilibria_ros.ros.node", "--ros-args", "-p",
                             "use_sim_time:=true", "-p", f"damping:={DAMPING}"], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx, domain_id=domain)
    node = Node("hostile_clock", context=ctx)
    try:
        clock = node.create_publisher(Clock, "/clock", 10)
        deadline = time.monotonic() + 30
        while clock.get_subscription_count() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        from builtin_interfaces.msg import Time

        for sec in (5, -1, -7, 6):
            clock.publish(Clock(clock=Time(sec=sec)))
            time.sleep(0.2)
        time.sleep(1.0)
        assert proc.poll() is None, proc.stderr.read()[-800:]
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
        proc.terminate()
        proc.wait(timeout=20)
    assert proc.returncode == 0


def test_a_solve_deferred_before_a_clock_reset_still_happens():
    h, clock = _sim_harness(max_rate_hz=1.0)
    try:
        _set_clock(h, clock, 100.0)
        start(h, 99.0, 100.0)
        h.send_torque(T * 1.5, 100.5)  # within the 1 s rate period: deferred
        h.spin_for(0.2)
        assert not h.node.idle
        _set_clock(h, clock, 5.0)  # the simulation restarts before the period is over
        assert h.spin_until(lambda: h.node.idle and _target_is_stable_for(h.received["target_attitude"][-1],
                                                                          J, T * 1.5), timeout=5.0)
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
        assert h.spin_until(lambda: is_no_target(h.received["target_attitude"][-1]), timeout=4.0)
        assert h.spin_until(lambda: h.received["classification"][-1].level == DiagnosticStatus.STALE)
        n = len(h.received["/diagnostics"])
        assert h.spin_until(lambda: any(st.name.endswith("health") for arr in h.received["/diagnostics"][n:]
                                        for st in arr.status), timeout=3.0)
        health = [st for arr in h.received["/diagnostics"] for st in arr.status if st.name.endswith("health")][-1]
        assert all(not kv.value.startswith("-") for kv in health.values if kv.key.endswith("_age_s"))
    finally:
        h.close()


def test_an_uncertified_gyrostat_solve_takes_the_failure_path(h, monkeypatch):
    from dataclasses import replace

    import sat_equilibria_ros.core.gyrostat.direct as direct

    rotor = h.probe.create_publisher(Vector3Stamped, "rotor_momentum", PUBLISHER_QOS)
    assert h.spin_until(lambda: rotor.get_subscription_count() > 0)
    start(h)

    def send_rotor(k, sec):
        msg = Vector3Stamped(vector=vector_to_msg(k))
        msg.header.stamp, msg.header.frame_id = stamp(sec), "base_link"
        rotor.publish(msg)

    send_rotor([0.0, 0.02, 0.0], 3.0)
    assert h.spin_until(lambda: h.received["target_attitude"][-1].header.stamp.sec == 3, timeout=10)
    real = direct.solve_reduced

    def uncertified(*args, **kw):
        y, a, deg, rep = real(*args, **kw)
        return y, a, deg, replace(rep, certified=False, real_complete=False, failed=2)

    monkeypatch.setattr(direct, "solve_reduced", uncertified)
    n = len(h.received["target_attitude"])
    send_rotor([0.0, 0.021, 0.0], 4.0)
    assert h.spin_until(lambda: h.node.solve_failures == 1, timeout=10)
    assert h.spin_until(lambda: len(h.received["target_attitude"]) > n)
    assert is_no_target(h.received["target_attitude"][n])  # the failure withdraws the target
    assert h.spin_until(lambda: diagnostics_with(h, lambda st: st.level == DiagnosticStatus.ERROR
                                                 and "solver failed" in st.message))
    assert any(s.level == DiagnosticStatus.ERROR and "solver failed" in s.message for s in h.received["classification"])
    np.testing.assert_array_equal(h.node.state.rotor.value, [0.0, 0.02, 0.0])  # the failing one is dropped


def test_an_unusable_input_that_came_first_does_not_lock_out_the_good_ones(h):
    rotor = h.probe.create_publisher(Vector3Stamped, "rotor_momentum", PUBLISHER_QOS)
    assert h.spin_until(lambda: rotor.get_subscription_count() > 0)
    msg = Vector3Stamped(vector=vector_to_msg([1e308, 0.0, 0.0]))
    msg.header.stamp, msg.header.frame_id = stamp(0.5), "base_link"
    rotor.publish(msg)  # before any inertia: it cannot be checked yet
    assert h.spin_until(lambda: h.node.received.get("/rotor_momentum") == 1)
    h.send_inertia(J, 1.0)
    for k in range(3):
        h.send_torque(T * (1 + 0.01 * k), 2.0 + k)
    assert h.spin_until(lambda: h.received["target_attitude"]
                        and h.received["target_attitude"][-1].header.stamp.sec == 4)
    assert _target_is_stable_for(h.received["target_attitude"][-1], J, T * 1.02)
    assert h.node.rejected.get("/rotor_momentum") == 1 and not h.node.rejected.get("/disturbance_torque")


def test_a_mean_motion_whose_square_underflows_is_refused_at_set_time(h):
    start(h)
    result = h.node.set_parameters([Parameter("orbit.mean_motion", value=1e-200)])[0]
    assert not result.successful and "ω0²" in result.reason
    # libration.mean_motion is in force with orbit.type libration only: that combination, at once
    result = h.node.set_parameters_atomically([Parameter("libration.mean_motion", value=1e-300),
                                               Parameter("orbit.type", value="libration")])
    assert not result.successful and "ω0²" in result.reason
    assert h.node.engine.config.mean_motion == pytest.approx(W0)


def test_a_megabyte_frame_id_is_quoted_short(h):
    start(h)
    h.send_torque(T, 3.0, frame="x" * 1_000_000)
    assert h.spin_until(lambda: h.node.rejected.get("/disturbance_torque") == 1)
    assert len(h.node.last_rejection) < 600
    assert h.spin_until(lambda: len(h.received["/diagnostics"]) > 2, timeout=4.0)
    assert max(len(kv.value) for arr in h.received["/diagnostics"] for st in arr.status for kv in st.values) < 600


def test_renaming_the_body_frame_drops_the_old_inputs_and_withdraws(h):
    start(h)
    assert h.node.set_parameters([Parameter("body_frame_id", value="sat_body")])[0].successful
    assert h.spin_until(lambda: is_no_target(h.received["target_attitude"][-1]))
    assert not h.node.state.ready
    h.send_inertia(J, 5.0, frame="sat_body")
    h.send_torque(T, 5.0, frame="sat_body")
    assert h.spin_until(lambda: not is_no_target(h.received["target_attitude"][-1]))


def test_a_steady_input_keeps_refreshing_the_target_stamp(h):
    start(h)
    for k in range(3, 8):
        h.send_torque(T, float(k))  # the same value, newer stamps
        assert h.spin_until(lambda: h.received["target_attitude"][-1].header.stamp.sec == k)
    n = len(h.received["target_attitude"])
    h.send_torque(T, 7.0)  # the same message again: nothing new to say
    h.spin_for(0.3)
    assert len(h.received["target_attitude"]) == n


def test_a_publisher_that_comes_and_goes_causes_no_false_losses(h):
    start(h)
    for k in range(30):
        h.send_torque(T * (1 + 1e-4 * k), 3.0 + k * 0.01)
        h.spin_for(0.01)
    other = h.probe.create_publisher(Vector3Stamped, "disturbance_torque", PUBLISHER_QOS)
    assert h.spin_until(lambda: h.node._input_subscriptions["/disturbance_torque"].get_publisher_count() == 2)
    msg = Vector3Stamped(vector=vector_to_msg(T))
    msg.header.stamp, msg.header.frame_id = stamp(3.5), "base_link"
    other.publish(msg)
    h.spin_for(0.2)
    h.probe.destroy_publisher(other)
    assert h.spin_until(lambda: h.node._input_subscriptions["/disturbance_torque"].get_publisher_count() == 1)
    for k in range(30):
        h.send_torque(T * (1 + 1e-4 * k), 4.0 + k * 0.01)
        h.spin_for(0.01)
    assert h.spin_until(lambda: h.node.received["/disturbance_torque"] >= 61, timeout=5.0)
    assert sum(h.node.lost.values()) == 0
