# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 11.

The advisor in a real ROS 2 graph — namespaces with the shipped parameter file, two spacecraft side
by side, a best-effort estimator, QoS overrides, the classification on /diagnostics, the managed
(lifecycle) node driven by ChangeState, and the 3D markers.
"""

from __future__ import annotations

import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import InertiaStamped, QuaternionStamped, Vector3Stamped
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetState
from msg_adapters import inertia_to_msg, is_no_target, target_from_msg, vector_to_msg
from msg_adapters.markers import ARROW, ring_position, TARGET_SCALE, VERDICT_COLOURS
import numpy as np
import pytest
import rclpy
from rclpy.event_handler import PublisherEventCallbacks
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
from sat_equilibria_ros.core.attitude import dcm_from_quaternion_xyzw, rotation_angle
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.solve import solve_dimensional
from sat_equilibria_ros.core.stability import assess_batch, Verdict
from sat_equilibria_ros.logs.bag import read_messages, scan
from sat_equilibria_ros.ros.demo import default_config
from sat_equilibria_ros.ros.lifecycle import LifecycleAdvisor
from sat_equilibria_ros.ros.node import EquilibriumAdvisor, LATCHED_QOS, PUBLISHER_QOS
from visualization_msgs.msg import Marker, MarkerArray

from .test_node import DAMPING, J, T, values, W0
from .test_node_hardening import expected_stable
from ..domains import fresh_domain
from ..ros_harness import Harness, stamp

SHIPPED_DAMPING = 5.0e-3  # config/microsat_500km.yaml


def _latched(node: Node, executor, msg_type, topic: str, timeout: float = 20.0):
    got: list = []
    sub = node.create_subscription(msg_type, topic, got.append, LATCHED_QOS)
    deadline = time.monotonic() + timeout
    while not got and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.02)
    node.destroy_subscription(sub)
    return got[-1] if got else None


def test_the_shipped_file_applies_under_a_namespace_and_the_advisor_advises(tmp_path):
    h = Harness(
        {'mcap.enabled': False},
        namespace='/sat1',
        cli_args=['--ros-args', '--params-file', str(default_config())],
    )
    try:
        assert h.node.get_fully_qualified_name() == '/sat1/equilibrium_advisor'
        assert h.node.get_parameter('damping').value == SHIPPED_DAMPING
        assert h.node.get_parameter('orbit.altitude_m').value == 500000.0
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(lambda: h.received['target_attitude'])
        assert not is_no_target(
            h.received['target_attitude'][-1]
        )  # (with damping 0 nothing would be stable)
    finally:
        h.close()


def test_a_file_keyed_by_the_full_name_applies_too(tmp_path):
    f = tmp_path / 'p.yaml'
    f.write_text(
        '/sat2/equilibrium_advisor:\n  ros__parameters:\n    damping: 0.004\n'
        '    hysteresis_deg: 3.5\n'
    )
    h = Harness({}, namespace='/sat2', cli_args=['--ros-args', '--params-file', str(f)])
    try:
        assert h.node.get_parameter('damping').value == 0.004
        assert h.node.get_parameter('hysteresis_deg').value == 3.5
    finally:
        h.close()


def test_two_advisors_in_two_namespaces_side_by_side():
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx, domain_id=fresh_domain())
    executor = SingleThreadedExecutor(context=ctx)
    params = [Parameter('damping', value=DAMPING), Parameter('max_rate_hz', value=1000.0)]
    advisors = {
        ns: EquilibriumAdvisor(context=ctx, namespace=ns, parameter_overrides=params)
        for ns in ('/sat1', '/sat2')
    }
    probe = Node('probe', context=ctx)
    statuses: list = []
    probe.create_subscription(
        DiagnosticArray, '/diagnostics', lambda m: statuses.extend(m.status), 50
    )
    for n in (*advisors.values(), probe):
        executor.add_node(n)
    try:
        J2 = np.diag([6.0, 9.0, 4.0])
        pubs = {
            ns: (
                probe.create_publisher(InertiaStamped, f'{ns}/inertia', PUBLISHER_QOS),
                probe.create_publisher(Vector3Stamped, f'{ns}/disturbance_torque', PUBLISHER_QOS),
            )
            for ns in advisors
        }
        deadline = time.monotonic() + 30
        while any(p.get_subscription_count() == 0 for ps in pubs.values() for p in ps):
            assert time.monotonic() < deadline, "the advisors' inputs never matched"
            executor.spin_once(timeout_sec=0.02)
        for ns, inertia in (('/sat1', J), ('/sat2', J2)):
            m = InertiaStamped(inertia=inertia_to_msg(inertia))
            m.header.stamp, m.header.frame_id = stamp(1.0), 'base_link'
            pubs[ns][0].publish(m)
            t = Vector3Stamped(vector=vector_to_msg(T))
            t.header.stamp, t.header.frame_id = stamp(2.0), 'base_link'
            pubs[ns][1].publish(t)
        targets = {}
        for ns, inertia in (('/sat1', J), ('/sat2', J2)):
            msg = _latched(probe, executor, QuaternionStamped, f'{ns}/target_attitude')
            assert msg is not None and not is_no_target(msg)
            stable = expected_stable(inertia, T)
            assert (
                float(
                    np.min(rotation_angle(stable, dcm_from_quaternion_xyzw(target_from_msg(msg))))
                )
                < 1e-9
            )
            targets[ns] = target_from_msg(msg)
        assert not np.allclose(targets['/sat1'], targets['/sat2'])  # two spacecraft, two answers
        wanted = {
            f'{ns}/equilibrium_advisor: {what}'
            for ns in advisors
            for what in ('health', 'classification')
        }
        deadline = time.monotonic() + 30
        while not wanted <= {s.name for s in statuses}:
            assert time.monotonic() < deadline, wanted - {s.name for s in statuses}
            executor.spin_once(timeout_sec=0.05)
    finally:
        for n in (*advisors.values(), probe):
            n.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown(context=ctx)


def test_a_best_effort_sensor_data_estimator_connects():
    h = Harness({'damping': DAMPING})
    try:
        torque = h.probe.create_publisher(
            Vector3Stamped, 'disturbance_torque', qos_profile_sensor_data
        )
        inertia = h.probe.create_publisher(InertiaStamped, 'inertia', qos_profile_sensor_data)
        assert h.spin_until(
            lambda: torque.get_subscription_count() > 0 and inertia.get_subscription_count() > 0
        )
        # best effort: what is sent before the node's side of discovery completes is lost
        subs = h.node._input_subscriptions
        assert h.spin_until(
            lambda: (
                subs['/inertia'].get_publisher_count() == 2
                and subs['/disturbance_torque'].get_publisher_count() == 2
            )
        )
        m = InertiaStamped(inertia=inertia_to_msg(J))
        m.header.stamp, m.header.frame_id = stamp(1.0), 'base_link'
        inertia.publish(m)
        for k in range(5):
            t = Vector3Stamped(vector=vector_to_msg(T))
            t.header.stamp, t.header.frame_id = stamp(2.0 + k), 'base_link'
            torque.publish(t)
            h.spin_for(0.05)
        targets = h.received['target_attitude']
        assert h.spin_until(lambda: targets and not is_no_target(targets[-1]))
    finally:
        h.close()


def test_qos_is_set_by_qos_overrides_parameters():
    h = Harness(
        {
            'damping': DAMPING,
            'qos_overrides./disturbance_torque.subscription.reliability': 'reliable',
            'qos_overrides./target_attitude.publisher.depth': 5,
        }
    )
    try:
        sub = h.node._input_subscriptions['/disturbance_torque']
        assert sub.qos_profile.reliability == ReliabilityPolicy.RELIABLE
        assert h.node.pub_target.qos_profile.depth == 5
        # discovery carries reliability (not depth): the graph sees the overridden subscription as
        # reliable
        infos = h.probe.get_subscriptions_info_by_topic('/disturbance_torque')
        assert [
            i.qos_profile.reliability for i in infos if i.node_name == 'equilibrium_advisor'
        ] == [ReliabilityPolicy.RELIABLE]
        # a reliable subscription now refuses a best-effort estimator (incompatible QoS) and takes
        # a reliable one
        refused: list = []
        best_effort = h.probe.create_publisher(
            Vector3Stamped,
            'disturbance_torque',
            QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT),
            event_callbacks=PublisherEventCallbacks(incompatible_qos=refused.append),
        )
        assert h.spin_until(lambda: refused)  # the match was tried, and refused
        assert (
            best_effort.get_subscription_count() == 0
            and h.pub_torque.get_subscription_count() == 1
        )
        # the subscription's QoS in force is the overridden one (a bag records the publishers'
        # offers for the inputs, as rosbag2: test_diagnostics_bag_qos.py)
        sub = h.node._input_subscriptions['/disturbance_torque']
        assert sub.qos_profile.reliability == ReliabilityPolicy.RELIABLE
    finally:
        h.close()


def test_the_classification_is_on_diagnostics_for_diagnostic_tools():
    h = Harness({'damping': DAMPING, 'diagnostics.hardware_id': 'microsat-A'})
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(lambda: h.received['classification'])
        assert h.spin_until(
            lambda: any(
                st.name == '/equilibrium_advisor: classification'
                for arr in h.received['/diagnostics']
                for st in arr.status
            )
        )
        on_diag = [
            st
            for arr in h.received['/diagnostics']
            for st in arr.status
            if st.name == '/equilibrium_advisor: classification'
        ][-1]
        topic = h.received['classification'][-1]
        assert (
            on_diag.hardware_id == 'microsat-A'
            and on_diag.level == topic.level == DiagnosticStatus.OK
        )
        assert values(on_diag) == values(topic) and on_diag.message == topic.message
        # repeated with the 1 Hz health (diagnostic_aggregator marks a silent status stale)
        n = len(h.received['/diagnostics'])
        assert h.spin_until(
            lambda: any(
                st.name.endswith('classification')
                for arr in h.received['/diagnostics'][n:]
                for st in arr.status
            )
        )
        assert all(
            st.hardware_id == 'microsat-A'
            for arr in h.received['/diagnostics']
            for st in arr.status
        )
    finally:
        h.close()


class _Manager:
    """A probe calling the managed advisor's lifecycle services, as a lifecycle manager does."""

    def __init__(self, h: Harness) -> None:
        self.h = h
        self.change = h.probe.create_client(ChangeState, '/equilibrium_advisor/change_state')
        self.get = h.probe.create_client(GetState, '/equilibrium_advisor/get_state')
        assert h.spin_until(
            lambda: self.change.service_is_ready() and self.get.service_is_ready(), timeout=10
        )

    def _call(self, client, request):
        future = client.call_async(request)
        assert self.h.spin_until(future.done, timeout=10)
        return future.result()

    def transition(self, ident: int) -> bool:
        return self._call(
            self.change, ChangeState.Request(transition=Transition(id=ident))
        ).success

    def state(self) -> str:
        return self._call(self.get, GetState.Request()).current_state.label


def test_the_managed_advisor_follows_its_lifecycle(tmp_path):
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
        assert m.state() == 'unconfigured'
        assert h.probe.count_publishers('target_attitude') == 0  # nothing before configure
        # configure refuses parameters that are not usable (and stays unconfigured)
        assert (
            h.node.set_parameters([Parameter('body_frame_id', value=' ')])[0].successful is False
        )
        assert m.transition(Transition.TRANSITION_CONFIGURE) and m.state() == 'inactive'
        assert h.spin_until(lambda: h.pub_torque.get_subscription_count() > 0, timeout=10)
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(lambda: h.node.state.ready)  # taken (and logged) while inactive ...
        h.spin_for(0.3)
        assert not h.received['target_attitude']  # ... but nothing solved or published
        assert m.transition(Transition.TRANSITION_ACTIVATE) and m.state() == 'active'
        assert h.spin_until(
            lambda: h.received['target_attitude']
        )  # the inputs in force, solved at once
        assert not is_no_target(h.received['target_attitude'][-1])
        assert m.transition(Transition.TRANSITION_DEACTIVATE) and m.state() == 'inactive'
        assert h.spin_until(
            lambda: is_no_target(h.received['target_attitude'][-1])
        )  # withdrawn first
        late: list = []
        h.probe.create_subscription(QuaternionStamped, 'target_attitude', late.append, LATCHED_QOS)
        assert h.spin_until(lambda: late) and is_no_target(late[-1])
        assert values(h.received['classification'][-1])['status'] == 'inactive'
        h.send_torque(T * 1.01, 3.0)
        assert h.spin_until(lambda: h.node.state.torque.stamp_ns == 3_000_000_000)  # taken
        h.spin_for(0.3)
        assert is_no_target(h.received['target_attitude'][-1])  # inactive: still nothing
        assert m.transition(Transition.TRANSITION_CLEANUP) and m.state() == 'unconfigured'
        files = sorted((tmp_path / 'lc').glob('*.mcap'))
        assert files and all(scan(f).complete for f in files)  # the log finished cleanly
        assert any(
            x.topic == '/disturbance_torque' and x.msg.header.stamp.sec == 3
            for f in files
            for x in read_messages(f)
        )
        assert m.transition(Transition.TRANSITION_CONFIGURE) and m.transition(
            Transition.TRANSITION_ACTIVATE
        )
        assert m.transition(Transition.TRANSITION_ACTIVE_SHUTDOWN) and m.state() == 'finalized'
    finally:
        h.close()


def test_markers_show_every_equilibrium_and_the_target(tmp_path):
    h = Harness({'damping': DAMPING, 'mcap.enabled': True, 'mcap.path': str(tmp_path / 'mk')})
    try:
        got: list = []
        h.probe.create_subscription(MarkerArray, 'equilibria_markers', got.append, LATCHED_QOS)
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(lambda: got and h.received['target_attitude'])
        markers = got[-1].markers
        assert markers[0].action == Marker.DELETEALL and all(
            mk.header.frame_id == 'orbital' for mk in markers
        )
        sol = solve_dimensional(Spacecraft(J), T, W0)  # independent: the core solver and stability
        batch = assess_batch(
            sol.equilibria.dcm, DAMPING, inertia=sol.spacecraft.inertia, mean_motion=W0
        )
        n = sol.count
        arrows = [mk for mk in markers if mk.ns == 'equilibria']
        spheres = {mk.id: mk for mk in markers if mk.ns == 'verdicts'}
        assert len(arrows) == 3 * n and len(spheres) == n
        for i in range(n):
            p = ring_position(i, n)
            for k in range(3):
                a = next(mk for mk in arrows if mk.id == 10 * i + k)
                tip = np.array([a.points[1].x, a.points[1].y, a.points[1].z])
                np.testing.assert_allclose(
                    tip, p + ARROW * sol.equilibria.dcm[i][:, k], atol=1e-12
                )
            c = spheres[i].color
            assert (c.r, c.g, c.b) == pytest.approx(VERDICT_COLOURS[Verdict(batch.verdicts[i])])
        target = dcm_from_quaternion_xyzw(target_from_msg(h.received['target_attitude'][-1]))
        axes = sorted((mk for mk in markers if mk.ns == 'target'), key=lambda mk: mk.id)
        for k, a in enumerate(axes):
            tip = np.array([a.points[1].x, a.points[1].y, a.points[1].z])
            np.testing.assert_allclose(tip, TARGET_SCALE * target[:, k], atol=1e-9)
        assert any(mk.ns == 'target_label' and mk.text.startswith('TARGET #') for mk in markers)
    finally:
        h.close()
    files = sorted((tmp_path / 'mk').glob('*.mcap'))
    assert any(m.topic == '/equilibria_markers' for f in files for m in read_messages(f))
