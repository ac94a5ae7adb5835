# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 19: the ``basilisk_plant`` node and the short closed loop (advisor + plant, Basilisk).

The closed loop is the demo's story compressed: the leak ramps over one orbit (crossing the
24 → 16 boundary at ~0.3 orbits), the plant slews to each new target and switches its
controller off; it must then hold within 0.05° of the advised target for 3 orbits, and its
bag directory must replay and report.
"""

from __future__ import annotations

import math
import subprocess
import sys
import time

from geometry_msgs.msg import InertiaStamped, Quaternion, QuaternionStamped, Vector3Stamped
from msg_adapters import (
    inertia_from_msg,
    NO_TARGET_XYZW,
    quaternion_from_msg,
    target_msg,
    vector_from_msg,
)
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rosgraph_msgs.msg import Clock
from sat_equilibria_ros.core.attitude import rotation_angle
from sat_equilibria_ros.review.replay import replay_offline
from sat_equilibria_ros.ros.basilisk_plant import BasiliskPlant, PARAMETERS
from sat_equilibria_ros.ros.demo import default_config
from sat_equilibria_ros.ros.demo_basilisk import (
    default_plant_config,
    HOLD_LIMIT_DEG,
    HOLD_MIN_ORBITS,
    run_demo_basilisk,
)
from sat_equilibria_ros.ros.qos import LATCHED_QOS, PUBLISHER_QOS
from scipy.spatial.transform import Rotation
import yaml

from ..domains import fresh_domain


@pytest.fixture(scope='module')
def closed_loop(tmp_path_factory):
    out = tmp_path_factory.mktemp('basilisk_demo')
    params = yaml.safe_load(default_plant_config().read_text())
    params['/**/basilisk_plant']['ros__parameters']['ramp_orbits'] = 1.0
    plant_file = out / 'plant.yaml'
    plant_file.write_text(yaml.safe_dump(params))
    t0 = time.perf_counter()
    summary = run_demo_basilisk(
        default_config(),
        out,
        orbits=4.6,
        plant_config=plant_file,
        domain_id=fresh_domain(),
    )
    summary.test_wall_s = time.perf_counter() - t0
    return summary


def test_the_closed_loop_retargets_across_the_boundary_and_holds_with_control_off(closed_loop):
    s = closed_loop
    assert any('equilibria 24 → 16' in e for e in s.events), s.events
    assert s.final_count == 16 and s.slews >= 2
    assert (
        s.hold_orbits >= HOLD_MIN_ORBITS
        and s.hold_max_deg is not None
        and s.hold_max_deg < HOLD_LIMIT_DEG
    )
    assert s.held and s.settled
    assert s.real_time_factor is not None and s.real_time_factor > 100


def test_the_closed_loop_log_is_a_bag_directory_that_replay_and_report_take(closed_loop, tmp_path):
    s = closed_loop
    assert s.bag_dir is not None and (s.bag_dir / 'metadata.yaml').is_file()
    assert s.report is not None and s.report.stat().st_size > 10_000
    r = replay_offline([s.bag_dir], tmp_path / 'replayed')
    assert r.rejected == 0 and r.unmatched == 0 and r.compared > 100
    assert r.changed_targets == [] and r.changed_counts == []


@pytest.fixture
def plant():
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx, domain_id=fresh_domain())
    executor = SingleThreadedExecutor(context=ctx)
    overrides = [
        Parameter('torque_bias_nm', value=[1e-7, 0.0, 0.0]),
        Parameter('inertia_error', value=[0.5, 0.0, 0.0, 0.0, 0.0, 0.0]),
        Parameter('output_period_s', value=30.0),
        Parameter('inertia_period_s', value=30.0),
    ]
    node = BasiliskPlant(
        drive=False, context=ctx, namespace='/sat1', parameter_overrides=overrides
    )
    probe = Node('probe', context=ctx, namespace='/sat1')
    got: dict[str, list] = {'attitude': [], 'disturbance_torque': [], 'inertia': [], '/clock': []}
    for msg_type, topic, qos in (
        (QuaternionStamped, 'attitude', PUBLISHER_QOS),
        (Vector3Stamped, 'disturbance_torque', PUBLISHER_QOS),
        (InertiaStamped, 'inertia', PUBLISHER_QOS),
        (Clock, '/clock', QoSProfile(depth=10)),
    ):
        probe.create_subscription(msg_type, topic, got[topic].append, qos)
    pub = probe.create_publisher(QuaternionStamped, 'target_attitude', LATCHED_QOS)
    for n in (node, probe):
        executor.add_node(n)

    def spin_until(predicate, timeout: float = 10.0) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not predicate():
            executor.spin_once(timeout_sec=0.01)
        return predicate()

    assert spin_until(
        lambda: pub.get_subscription_count() > 0 and node.pub_attitude.get_subscription_count() > 0
    )
    yield node, pub, got, spin_until
    executor.shutdown()
    node.destroy_node()
    probe.destroy_node()
    rclpy.try_shutdown(context=ctx)


def test_the_plant_publishes_in_the_advisors_frames_with_the_configured_errors(plant):
    node, _, got, spin_until = plant
    assert node.get_fully_qualified_name() == '/sat1/basilisk_plant'
    node.advance()
    assert spin_until(
        lambda: got['attitude'] and got['disturbance_torque'] and got['inertia'] and got['/clock']
    )
    att = got['attitude'][-1]
    assert att.header.frame_id == 'orbital' and att.header.stamp.sec == 30
    q = quaternion_from_msg(att.quaternion)
    assert q[3] >= 0.0
    # (the plant's DCM is C_{O←B}: the quaternion maps body vectors to orbital ones)
    assert np.allclose(Rotation.from_quat(q).as_matrix(), node.scenario.dcm, atol=1e-12)
    R0 = Rotation.from_euler(
        'YZX', PARAMETERS['initial_pitch_yaw_roll_deg'][0], degrees=True
    ).as_matrix()
    assert float(rotation_angle(R0, node.scenario.dcm)) < math.radians(
        1.0
    )  # 30 s of passive motion
    tq = got['disturbance_torque'][-1]
    assert tq.header.frame_id == 'base_link'
    truth = node.scenario.disturbance.torque_of_t(30.0)
    assert np.allclose(vector_from_msg(tq.vector) - truth, [1e-7, 0.0, 0.0], rtol=0, atol=1e-20)
    J = inertia_from_msg(got['inertia'][-1].inertia)
    assert math.isclose(J[0, 0] - node.inertia[0, 0], 0.5)


def test_no_target_never_slews_a_new_target_does_once(plant):
    node, pub, _, spin_until = plant
    pub.publish(target_msg(None, 1, 'orbital'))  # NO TARGET: the all-zero quaternion
    assert NO_TARGET_XYZW == (0.0, 0.0, 0.0, 0.0)
    assert spin_until(lambda: node.target_stamp_ns == 1)
    assert node.slews == 0 and not node.control_on
    bad = QuaternionStamped(
        quaternion=Quaternion(x=0.0, y=0.0, z=0.0, w=2.0)
    )  # not a unit quaternion
    bad.header.stamp.nanosec = 2
    sub = next(s for s in node.subscriptions if s.topic_name == '/sat1/target_attitude')
    inner, taken = sub.callback, []
    sub.callback = lambda msg: (taken.append(msg.header.stamp.nanosec), inner(msg))
    try:
        pub.publish(bad)
        assert spin_until(lambda: 2 in taken)  # the plant took it ...
    finally:
        sub.callback = inner
    assert node.slews == 0 and node.target_stamp_ns == 1  # ... and ignored it
    q = Rotation.from_euler('YZX', [5.0, 1.0, -2.0], degrees=True).as_quat(canonical=True)
    pub.publish(target_msg(q, 3, 'orbital'))
    assert spin_until(lambda: node.slews == 1) and node.control_on
    pub.publish(target_msg(q, 4, 'orbital'))  # the same target again: no new slew
    assert spin_until(lambda: node.target_stamp_ns == 4) and node.slews == 1
    pub.publish(target_msg(None, 5, 'orbital'))  # withdrawn: the slew in progress is not a new one
    assert (
        spin_until(lambda: node.target_stamp_ns == 5) and node.slews == 1 and node.target is None
    )


def test_without_basilisk_the_plant_says_so_in_one_line():
    code = (
        "import sys\nsys.modules['Basilisk'] = None\n"
        'from sat_equilibria_ros.ros.basilisk_plant import main\nsys.exit(main([]))'
    )
    p = subprocess.run(
        [sys.executable, '-c', code],
        capture_output=True,
        text=True,
        timeout=120,
        env={**__import__('os').environ, 'ROS_DOMAIN_ID': str(fresh_domain())},
    )
    lines = [line for line in p.stdout.splitlines() if line.strip()]
    assert (
        p.returncode == 2
        and len(lines) == 1
        and lines[0].startswith('basilisk_plant: Basilisk cannot be imported')
    )
