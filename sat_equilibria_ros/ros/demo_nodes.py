# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The demo's two other nodes (``ros.demo.run_demo``), on simulated time.

``DisturbanceSource`` publishes the true disturbance torque (body axes, N·m), ramping between two
values; ``SimulatedSpacecraft`` integrates the full attitude dynamics (``core.dynamics``) under
that torque, publishes its attitude (Hamilton x y z w of R = C_{O←B}, frame ``orbital``) and
inertia (kg·m²), and steers to each new target it is sent.
"""

from __future__ import annotations

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import InertiaStamped, QuaternionStamped, Vector3Stamped
from msg_adapters import (
    inertia_to_msg,
    ns_to_stamp,
    quaternion_to_msg,
    target_from_msg,
    vector_from_msg,
    vector_to_msg,
)
import numpy as np
from rclpy.node import Node
from rclpy.qos import QoSProfile

from .demo_summary import LEVEL_NAMES
from .qos import INPUT_QOS, LATCHED_QOS, PUBLISHER_QOS
from ..core.attitude import dcm_from_quaternion_xyzw
from ..core.dynamics import SpacecraftSimulator


def stamp(t: float):
    """Return the ROS time of ``t`` simulated seconds."""
    return ns_to_stamp(int(round(t * 1e9)))


class DisturbanceSource(Node):
    """Publishes the (true) disturbance torque, ramping between two values."""

    def __init__(self, torque_start, torque_end, ramp_s: float, frame_id: str, **kw) -> None:
        super().__init__('disturbance_source', **kw)
        self.start, self.end = np.asarray(torque_start), np.asarray(torque_end)
        self.ramp_s, self.frame_id = ramp_s, frame_id
        self.pub = self.create_publisher(Vector3Stamped, 'disturbance_torque', PUBLISHER_QOS)

    def torque(self, t: float) -> np.ndarray:
        s = min(max(t / self.ramp_s, 0.0), 1.0)
        return self.start + (self.end - self.start) * s

    def publish(self, t: float) -> np.ndarray:
        T = self.torque(t)
        msg = Vector3Stamped(vector=vector_to_msg(T))
        msg.header.stamp, msg.header.frame_id = stamp(t), self.frame_id
        self.pub.publish(msg)
        return T


class SimulatedSpacecraft(Node):
    """
    Integrates the attitude under the torque it hears on ``disturbance_torque``.

    Publishes ``inertia`` and ``attitude``; listens to ``target_attitude``.
    """

    def __init__(
        self,
        sim: SpacecraftSimulator,
        inertia: np.ndarray,
        body_frame: str,
        orbital_frame: str,
        **kw,
    ) -> None:
        super().__init__('simulated_spacecraft', **kw)
        self.sim, self.inertia, self.body_frame, self.orbital_frame = (
            sim,
            inertia,
            body_frame,
            orbital_frame,
        )
        self.torque = np.zeros(3)
        self.torque_stamp = -1.0
        self.target: np.ndarray | None = None
        self.target_stamp = -1.0
        self.classifications: list[
            dict
        ] = []  # every classification heard, as key/values + level/message
        self.pub_inertia = self.create_publisher(InertiaStamped, 'inertia', PUBLISHER_QOS)
        self.pub_attitude = self.create_publisher(QuaternionStamped, 'attitude', PUBLISHER_QOS)
        self.create_subscription(Vector3Stamped, 'disturbance_torque', self._on_torque, INPUT_QOS)
        self.create_subscription(
            QuaternionStamped, 'target_attitude', self._on_target, LATCHED_QOS
        )
        # the demo's story needs every classification (a controller needs only the latest): a
        # deeper queue than the latched depth 1, so that a burst (a decision and its updates) is
        # heard whole
        every = QoSProfile(
            depth=100,
            reliability=LATCHED_QOS.reliability,
            durability=LATCHED_QOS.durability,
            history=LATCHED_QOS.history,
        )
        self.create_subscription(
            DiagnosticStatus, 'classification', self._on_classification, every
        )

    def _on_classification(self, msg: DiagnosticStatus) -> None:
        values = {kv.key: kv.value for kv in msg.values}
        values['level'] = LEVEL_NAMES.get(int.from_bytes(msg.level, 'little'), '?')
        values['message'] = msg.message
        self.classifications.append(values)

    @property
    def classified_stamp_ns(self) -> int:
        """Stamp (newest input used) of the last classification of a solve heard, −1 before any."""
        stamps = [int(v['stamp_ns']) for v in self.classifications[-3:] if v.get('stamp_ns')]
        return max(stamps, default=-1)

    def _on_torque(self, msg: Vector3Stamped) -> None:
        self.torque = vector_from_msg(msg.vector)
        self.torque_stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9

    def _on_target(self, msg: QuaternionStamped) -> None:
        q = target_from_msg(msg)  # None: the advisor withdrew its target (hold, do not steer)
        self.target = None if q is None else dcm_from_quaternion_xyzw(q)
        self.target_stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9

    def publish_inertia(self, t: float) -> None:
        msg = InertiaStamped(inertia=inertia_to_msg(self.inertia))
        msg.header.stamp, msg.header.frame_id = stamp(t), self.body_frame
        self.pub_inertia.publish(msg)

    def publish_attitude(self) -> None:
        msg = QuaternionStamped(quaternion=quaternion_to_msg(self.sim.quaternion_xyzw))
        msg.header.stamp, msg.header.frame_id = stamp(self.sim.t), self.orbital_frame
        self.pub_attitude.publish(msg)


__all__ = ['DisturbanceSource', 'SimulatedSpacecraft', 'stamp']
