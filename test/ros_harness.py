# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Launch-free ROS 2 test harness.

A fresh context per test, an isolated domain id, the node under test and test
publishers/subscribers in one process on one executor.
"""

from __future__ import annotations

from collections import defaultdict
import os
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import InertiaStamped, PoseArray, QuaternionStamped, Vector3Stamped
from msg_adapters import inertia_to_msg, quaternion_to_msg, vector_to_msg
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from sat_equilibria_ros.ros.node import (
    DIAGNOSTICS_QOS,
    EquilibriumAdvisor,
    LATCHED_QOS,
    PUBLISHER_QOS,
)

from .domains import fresh_domain

# discovery stays on this machine
os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')


def stamp(sec: float) -> Time:
    ns = int(round(sec * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


class Harness:
    """Node + a probe node that publishes inputs and collects every output."""

    def __init__(
        self,
        overrides: dict | None = None,
        namespace: str = '',
        domain_id: int | None = None,
        cli_args: list[str] | None = None,
        node_class=EquilibriumAdvisor,
        wait: bool = True,
    ) -> None:
        self.context = rclpy.context.Context()
        self.domain_id = fresh_domain() if domain_id is None else domain_id
        rclpy.init(context=self.context, domain_id=self.domain_id)
        self.executor = SingleThreadedExecutor(context=self.context)
        params = [Parameter(k, value=v) for k, v in (overrides or {}).items()]
        self.node = node_class(
            context=self.context,
            parameter_overrides=params,
            namespace=namespace,
            cli_args=cli_args,
        )
        self.probe = Node('probe', context=self.context, namespace=namespace)
        self.received: dict[str, list] = defaultdict(list)
        self.pub_torque = self.probe.create_publisher(
            Vector3Stamped, 'disturbance_torque', PUBLISHER_QOS
        )
        self.pub_inertia = self.probe.create_publisher(InertiaStamped, 'inertia', PUBLISHER_QOS)
        self.pub_attitude = self.probe.create_publisher(
            QuaternionStamped, 'attitude', PUBLISHER_QOS
        )
        # the outputs are latched with depth 1; the probe keeps a deeper queue so that it counts
        # every message even when two arrive between two of its turns (a depth-1 reader keeps
        # only the newest, as it should for a controller)
        collecting = QoSProfile(
            depth=200,
            reliability=LATCHED_QOS.reliability,
            durability=LATCHED_QOS.durability,
            history=LATCHED_QOS.history,
        )
        for msg_type, topic, qos in (
            (QuaternionStamped, 'target_attitude', collecting),
            (PoseArray, 'equilibria', collecting),
            (DiagnosticStatus, 'classification', collecting),
            (DiagnosticArray, '/diagnostics', DIAGNOSTICS_QOS),
        ):
            self.probe.create_subscription(
                msg_type, topic, lambda m, t=topic: self.received[t].append(m), qos
            )
        self.executor.add_node(self.node)
        self.executor.add_node(self.probe)
        if wait:  # (a managed node has no topics before configure)
            self.spin_until(
                lambda: (
                    self.pub_torque.get_subscription_count() > 0
                    and self.probe.count_publishers('classification') > 0
                ),
                timeout=10.0,
            )

    def spin_until(self, predicate, timeout: float = 20.0) -> bool:
        """
        Spin until ``predicate()`` holds.

        False after ``timeout`` s (generous: a deadline for something that must happen, on a loaded
        machine, not a measure of how fast it does).
        """
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return True
            self.executor.spin_once(timeout_sec=0.01)
        return predicate()

    def spin_for(self, seconds: float) -> None:
        """
        Spin for a fixed time.

        Only to pace inputs or to show that something does *not* happen — after the event that
        would have caused it has been seen to be processed.
        """
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.01)

    def send_torque(self, T, sec: float, frame: str = 'base_link') -> None:
        msg = Vector3Stamped(vector=vector_to_msg(T))
        msg.header.stamp, msg.header.frame_id = stamp(sec), frame
        self.pub_torque.publish(msg)

    def send_inertia(self, J, sec: float, frame: str = 'base_link') -> None:
        msg = InertiaStamped(inertia=inertia_to_msg(J))
        msg.header.stamp, msg.header.frame_id = stamp(sec), frame
        self.pub_inertia.publish(msg)

    def send_attitude(self, q, sec: float, frame: str = 'orbital') -> None:
        msg = QuaternionStamped(quaternion=quaternion_to_msg(q))
        msg.header.stamp, msg.header.frame_id = stamp(sec), frame
        self.pub_attitude.publish(msg)

    def close(self) -> None:
        self.node.close()
        self.executor.shutdown()
        self.node.destroy_node()
        self.probe.destroy_node()
        rclpy.try_shutdown(context=self.context)
