# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The equilibrium_advisor node, launch-free.

Happy path, each bad-input class, parameter rejection, late joiners; numbers checked against the
core solver called directly.
"""

from __future__ import annotations

import math

from diagnostic_msgs.msg import DiagnosticStatus
import numpy as np
import pytest
from rclpy.parameter import Parameter
from sat_equilibria_ros.advisor.engine import AdvisorEngine, EngineConfig
from sat_equilibria_ros.core.environment import CircularOrbit

from ..ros_harness import Harness

J = np.array([[10.2, 0.05, -0.03], [0.05, 11.5, 0.02], [-0.03, 0.02, 1.8]])
T = np.array([-3.6e-6, 2.0e-7, 1.0e-8])
W0 = CircularOrbit.from_altitude(500e3).mean_motion
DAMPING = 5e-3


@pytest.fixture
def h():
    harness = Harness({'damping': DAMPING, 'max_rate_hz': 1000.0})
    yield harness
    harness.close()


def values(status: DiagnosticStatus) -> dict[str, str]:
    return {kv.key: kv.value for kv in status.values}


def q_of(msg) -> np.ndarray:
    q = msg.quaternion
    return np.array([q.x, q.y, q.z, q.w])


def test_happy_path_publishes_what_the_core_computes(h):
    h.send_inertia(J, 1.0)
    h.send_torque(T, 2.0)
    assert h.spin_until(
        lambda: (
            h.received['target_attitude']
            and h.received['equilibria']
            and h.received['classification']
        )
    )
    expected = AdvisorEngine(EngineConfig(mean_motion=W0, damping=DAMPING)).advise(
        AdvisorEngine.spacecraft(J), T, None
    )
    target = h.received['target_attitude'][-1]
    assert target.header.frame_id == 'orbital'
    assert (target.header.stamp.sec, target.header.stamp.nanosec) == (2, 0)  # newest input used
    np.testing.assert_allclose(q_of(target), expected.target_quaternion_xyzw, atol=1e-12)
    poses = h.received['equilibria'][-1]
    assert len(poses.poses) == expected.solution.count == 24
    assert all(p.position.x == p.position.y == p.position.z == 0.0 for p in poses.poses)
    status = h.received['classification'][-1]
    v = values(status)
    assert status.level == DiagnosticStatus.OK
    assert v['equilibria_count'] == '24' and v['stable_count'] == '4' and v['region'] == 'R24'
    for key in ('a', 'b', 'c', 'target_index', 'target_angle_deg', 'solve_time_us', 'degenerate'):
        assert key in v
    assert float(v['a']) == pytest.approx(expected.solution.abc[0], rel=1e-8)


def test_nothing_but_diagnostics_before_the_first_valid_torque_and_inertia(h):
    h.send_torque(T, 1.0)
    assert h.spin_until(
        lambda: h.received['/diagnostics'] and h.node.received['/disturbance_torque'] == 1
    )
    h.spin_for(0.3)  # (a target it would have published would be on its way)
    assert not h.received['target_attitude'] and not h.received['equilibria']
    assert not h.received['classification']
    health = h.received['/diagnostics'][-1].status[0]
    assert health.level == DiagnosticStatus.WARN and 'inertia' in health.message


def test_attitude_picks_the_nearest_stable_equilibrium(h):
    h.send_inertia(J, 1.0)
    h.send_torque(T, 1.0)
    assert h.spin_until(lambda: h.received['target_attitude'])
    flipped = np.array([0.0, 0.0, 1.0, 0.0])  # 180° about orbital Z: far from the first target
    h.send_attitude(flipped, 3.0)
    assert h.spin_until(
        lambda: any(values(s).get('target_angle_deg') for s in h.received['classification'])
    )
    status = [s for s in h.received['classification'] if values(s).get('target_angle_deg')][-1]
    # independent check: the stable equilibrium nearest to that attitude, from the core
    from sat_equilibria_ros.advisor.tracking import nearest_stable
    from sat_equilibria_ros.core.attitude import dcm_from_quaternion_xyzw

    core = AdvisorEngine(EngineConfig(mean_motion=W0, damping=DAMPING)).advise(
        AdvisorEngine.spacecraft(J), T, None
    )
    index, angle = nearest_stable(
        core.dcm, core.stability.stable_mask, dcm_from_quaternion_xyzw(flipped)
    )
    assert float(values(status)['target_angle_deg']) == pytest.approx(
        math.degrees(angle), abs=1e-6
    )
    target = h.received['target_attitude'][-1]
    np.testing.assert_allclose(q_of(target), core.quaternions_xyzw[index], atol=1e-12)
    assert (target.header.stamp.sec, target.header.stamp.nanosec) == (3, 0)


@pytest.mark.parametrize(
    'bad',
    [
        'nan_torque',
        'inf_inertia',
        'not_positive_definite',
        'triangle',
        'torque_frame',
        'inertia_frame',
        'attitude_frame',
        'older_stamp',
        'bad_quaternion',
    ],
)
def test_bad_inputs_are_rejected_counted_and_the_last_good_state_kept(h, bad):
    h.send_inertia(J, 1.0)
    h.send_torque(T, 2.0)
    assert h.spin_until(lambda: h.received['target_attitude'])
    good_target = q_of(h.received['target_attitude'][-1])
    n_targets = len(h.received['target_attitude'])
    if bad == 'nan_torque':
        h.send_torque([math.nan, 0.0, 0.0], 3.0)
    elif bad == 'inf_inertia':
        h.send_inertia(np.diag([math.inf, 1.0, 1.0]), 3.0)
    elif bad == 'not_positive_definite':
        h.send_inertia(np.diag([10.0, -1.0, 3.0]), 3.0)
    elif bad == 'triangle':
        h.send_inertia(np.diag([1.0, 2.0, 5.0]), 3.0)
    elif bad == 'torque_frame':
        h.send_torque(T * 2, 3.0, frame='map')
    elif bad == 'inertia_frame':
        h.send_inertia(J * 2, 3.0, frame='')
    elif bad == 'attitude_frame':
        h.send_attitude([0.0, 0.0, 0.0, 1.0], 3.0, frame='base_link')
    elif bad == 'older_stamp':
        h.send_torque(T * 2, 1.5)
    elif bad == 'bad_quaternion':
        h.send_attitude([0.0, 0.0, 0.0, 3.0], 3.0)
    assert h.spin_until(lambda: sum(h.node.rejected.values()) == 1)

    def rejection_reported():
        return any(
            st.level == DiagnosticStatus.ERROR and 'rejected' in st.message
            for arr in h.received['/diagnostics']
            for st in arr.status
        )

    assert h.spin_until(rejection_reported)
    # the latched classification still describes the last good state (a late joiner sees OK)
    assert h.received['classification'][-1].level == DiagnosticStatus.OK
    # the last good state is kept: a new attitude re-solves with the kept torque and inertia
    h.send_attitude([0.0, 0.0, 0.0, 1.0], 5.0)
    assert h.spin_until(lambda: len(h.received['target_attitude']) > n_targets)
    engine = AdvisorEngine(EngineConfig(mean_motion=W0, damping=DAMPING))
    np.testing.assert_allclose(
        engine.advise(engine.spacecraft(J), T, None).target_quaternion_xyzw,
        good_target,
        atol=1e-12,
    )
    expected = engine.advise(engine.spacecraft(J), T, np.eye(3)).target_quaternion_xyzw
    np.testing.assert_allclose(q_of(h.received['target_attitude'][-1]), expected, atol=1e-12)
    assert h.spin_until(
        lambda: any(
            kv.key.startswith('rejected:')
            for arr in h.received['/diagnostics']
            for kv in arr.status[0].values
        )
    )


def test_torque_beyond_the_existence_bound_gives_error_and_withdraws_the_target(h):
    """Issue 9.1: "no target" is explicit on the wire, for early and late subscribers alike."""
    from geometry_msgs.msg import QuaternionStamped
    from msg_adapters import is_no_target
    from sat_equilibria_ros.ros.node import LATCHED_QOS

    h.send_inertia(J, 1.0)
    h.send_torque(T, 2.0)
    assert h.spin_until(lambda: h.received['target_attitude'])
    assert not is_no_target(h.received['target_attitude'][-1])
    n_targets = len(h.received['target_attitude'])
    h.send_torque([-1e-3, 0.0, 0.0], 3.0)
    assert h.spin_until(
        lambda: (
            h.received['classification']
            and values(h.received['classification'][-1]).get('equilibria_count') == '0'
        )
    )
    assert h.received['classification'][-1].level == DiagnosticStatus.ERROR
    h.spin_for(0.2)
    # exactly one new message, and it withdraws the target (stamped with the new input)
    assert len(h.received['target_attitude']) == n_targets + 1
    withdrawal = h.received['target_attitude'][-1]
    assert is_no_target(withdrawal) and withdrawal.header.stamp.sec == 3
    late: list = []
    h.probe.create_subscription(QuaternionStamped, 'target_attitude', late.append, LATCHED_QOS)
    assert h.spin_until(lambda: late)
    assert len(late) == 1 and is_no_target(late[0])


def test_parameters_are_validated_on_set(h):
    node = h.node
    cases = [
        (Parameter('orbit.mean_motion', value=-1.0), 'orbit.mean_motion'),
        (Parameter('body_frame_id', value=' '), 'body_frame_id'),
        (Parameter('hysteresis_deg', value=500.0), 'hysteresis_deg'),
        (Parameter('mcap.enabled', value=True), 'mcap.enabled'),
        (Parameter('orbit.altitude_m', value=-7e6), 'orbit.altitude_m'),
    ]
    for param, name in cases:
        before = node.get_parameter(name).value
        result = node.set_parameters([param])[0]
        assert not result.successful and result.reason
        assert node.get_parameter(name).value == before
    assert node.set_parameters([Parameter('orbit.mean_motion', value=1.0e-3)])[0].successful
    assert node.engine.config.mean_motion == 1.0e-3


def test_outputs_are_latched_for_late_joiners():
    h = Harness({'damping': DAMPING})
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(lambda: h.received['target_attitude'])
        from geometry_msgs.msg import QuaternionStamped
        from sat_equilibria_ros.ros.node import LATCHED_QOS

        late: list = []
        h.probe.create_subscription(QuaternionStamped, 'target_attitude', late.append, LATCHED_QOS)
        assert h.spin_until(lambda: late)
        np.testing.assert_array_equal(q_of(late[0]), q_of(h.received['target_attitude'][-1]))
    finally:
        h.close()


def test_topic_names_follow_the_namespace():
    h = Harness({'damping': DAMPING}, namespace='/sat1')
    try:
        names = {n for n, _ in h.node.get_topic_names_and_types()}
        assert {
            '/sat1/disturbance_torque',
            '/sat1/target_attitude',
            '/sat1/classification',
        } <= names
        assert '/diagnostics' in names
    finally:
        h.close()


def test_classification_carries_the_targets_margin(h):
    h.send_inertia(J, 1.0)
    h.send_torque(T, 2.0)
    assert h.spin_until(
        lambda: (
            h.received['classification']
            and values(h.received['classification'][-1]).get('margin_nm')
        )
    )
    v = values(h.received['classification'][-1])
    assert float(v['margin_nm']) > 0 and 'margin_fold_nm' in v and 'margin_stability_nm' in v


def test_rotor_momentum_switches_to_the_gyrostat_solver(h):
    """Seed 001: with a rotor momentum the node publishes the gyrostat's equilibria."""
    from geometry_msgs.msg import Vector3Stamped
    from msg_adapters import vector_to_msg
    from sat_equilibria_ros.core.gyrostat import solve_gyrostat
    from sat_equilibria_ros.core.model import Spacecraft
    from sat_equilibria_ros.ros.node import PUBLISHER_QOS

    from ..ros_harness import stamp

    pub = h.probe.create_publisher(Vector3Stamped, 'rotor_momentum', PUBLISHER_QOS)
    h.spin_until(lambda: pub.get_subscription_count() > 0)
    h.send_inertia(J, 1.0)
    h.send_torque(T, 2.0)
    assert h.spin_until(lambda: h.received['equilibria'])
    k = [0.0, 0.02, 0.0]
    msg = Vector3Stamped(vector=vector_to_msg(k))
    msg.header.stamp, msg.header.frame_id = stamp(3.0), 'base_link'
    pub.publish(msg)
    expected = solve_gyrostat(Spacecraft(J), k, W0, T).count
    assert expected != 24
    assert h.spin_until(lambda: len(h.received['equilibria'][-1].poses) == expected, timeout=10)


def test_libration_parameters_select_the_libration_environment():
    h = Harness({'damping': DAMPING, 'orbit.type': 'libration', 'libration.point': 'L2'})
    try:
        from sat_equilibria_ros.core.environment import TidalEnvironment

        env = h.node.engine.config.environment
        assert isinstance(env, TidalEnvironment) and env.to_dict()['point'] == 'L2'
        assert not h.node.set_parameters([Parameter('libration.point', value='L7')])[0].successful
        assert not h.node.set_parameters([Parameter('orbit.type', value='elliptic')])[0].successful
    finally:
        h.close()


def test_margins_follow_a_damping_change(h):
    """Review finding: a reused margin must not survive a parameter change."""
    from rclpy.parameter import Parameter

    h.send_inertia(J, 1.0)
    h.send_torque(T, 2.0)
    assert h.spin_until(
        lambda: (
            h.received['classification']
            and values(h.received['classification'][-1]).get('margin_stability_nm')
        )
    )
    before = float(values(h.received['classification'][-1])['margin_stability_nm'])
    n = len(h.received['classification'])
    assert h.node.set_parameters([Parameter('damping', value=10 * DAMPING)])[0].successful
    assert h.spin_until(
        lambda: (
            len(h.received['classification']) > n
            and values(h.received['classification'][-1]).get('margin_stability_nm')
        )
    )
    after = float(values(h.received['classification'][-1])['margin_stability_nm'])
    engine = AdvisorEngine(EngineConfig(mean_motion=W0, damping=10 * DAMPING))
    fresh = engine.complete(engine.advise(engine.spacecraft(J), T, None)).margin.stability_nm
    assert after == pytest.approx(fresh, rel=1e-4) and abs(after - before) > 0.1 * before
