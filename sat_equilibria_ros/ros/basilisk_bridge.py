# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``AdvisorBridge``: connect a user's own Basilisk scenario to the equilibrium advisor over ROS 2.

A Basilisk Python module — no ZMQ bridge, no second simulator (imports Basilisk).

Inputs (Basilisk messages): ``scStateInMsg`` (SCStatesMsg of the spacecraft) and, optional,
``cmdTorqueInMsg`` (CmdTorqueBodyMsg: the disturbance estimate, body axes, N·m; without it
``torque_nm`` is published).  Every ``publish_period_s`` of simulated time it publishes, on
the given rclpy node: ``attitude`` (orbital frame, Hamilton x y z w of R = C_{O←B},
``sim.frames``), ``disturbance_torque``, ``inertia`` (every ``inertia_period_s``) and, with
``publish_clock``, ``/clock``; it then spins the node's executor without blocking, so the
latest ``target_attitude`` is read back.  Output: ``attRefOutMsg`` (AttRefMsg) — the advised
attitude as a reference frame for ``attTrackingError.attRefInMsg`` (sigma_RN = [B*N],
omega_RN_N = the orbital frame's rate); before the first target it is the current attitude
held in the orbital frame; NO TARGET keeps the last target (the advisor withdrew its advice:
nothing new to steer to).  ``target_dcm`` is the advised R* (None before any).
"""

from __future__ import annotations

from Basilisk.architecture import messaging, sysModel
from geometry_msgs.msg import InertiaStamped, QuaternionStamped, Vector3Stamped
from msg_adapters import (
    inertia_to_msg,
    InvalidMessage,
    ns_to_stamp,
    quaternion_to_msg,
    target_from_msg,
    vector_to_msg,
)
import numpy as np
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from .qos import CLOCK_QOS, LATCHED_QOS, PUBLISHER_QOS
from ..core.attitude import dcm_from_quaternion_xyzw, quaternions_xyzw
from ..sim.frames import (
    attitude_from_bn,
    bn_from_attitude,
    dcm_to_mrp,
    mrp_to_dcm,
    orbital_rate_inertial,
)


class AdvisorBridge(sysModel.SysModel):
    """
    A Basilisk module to add to a task after the spacecraft's state is written.

    Add it with ``scSim.AddModelToTask(task, bridge)``.
    """

    def __init__(
        self,
        node: Node,
        inertia,
        publish_period_s: float = 60.0,
        inertia_period_s: float = 600.0,
        torque_nm=(0.0, 0.0, 0.0),
        body_frame_id: str = 'base_link',
        orbital_frame_id: str = 'orbital',
        publish_clock: bool = True,
        executor=None,
    ) -> None:
        super().__init__()
        self.ModelTag = 'advisorBridge'
        self.node, self.inertia = node, np.asarray(inertia, dtype=float).reshape(3, 3)
        self.period_ns, self.inertia_period_ns = (
            int(publish_period_s * 1e9),
            int(inertia_period_s * 1e9),
        )
        self.torque_nm = np.asarray(torque_nm, dtype=float).reshape(3)
        self.body, self.orbital = body_frame_id, orbital_frame_id
        self.scStateInMsg = messaging.SCStatesMsgReader()
        self.cmdTorqueInMsg = messaging.CmdTorqueBodyMsgReader()
        self.attRefOutMsg = messaging.AttRefMsg()
        self.pub_clock = (
            node.create_publisher(Clock, '/clock', CLOCK_QOS) if publish_clock else None
        )
        self.pub_attitude = node.create_publisher(QuaternionStamped, 'attitude', PUBLISHER_QOS)
        self.pub_torque = node.create_publisher(
            Vector3Stamped, 'disturbance_torque', PUBLISHER_QOS
        )
        self.pub_inertia = node.create_publisher(InertiaStamped, 'inertia', PUBLISHER_QOS)
        node.create_subscription(
            QuaternionStamped, 'target_attitude', self._on_target, LATCHED_QOS
        )
        if executor is None:
            executor = SingleThreadedExecutor(context=node.context)
            executor.add_node(node)
        self.executor = executor
        self.target_dcm: np.ndarray | None = None
        self.targets_heard = 0
        self._hold: np.ndarray | None = None
        self._next_ns = 0
        self._next_inertia_ns = 0

    def _on_target(self, msg: QuaternionStamped) -> None:
        try:
            q = target_from_msg(msg)
        except InvalidMessage as e:
            self.node.get_logger().warning(f'target_attitude ignored: {e}')
            return
        self.targets_heard += 1
        if q is not None:
            self.target_dcm = dcm_from_quaternion_xyzw(q)

    def Reset(self, CurrentSimNanos: int) -> None:
        self._next_ns, self._next_inertia_ns, self._hold = CurrentSimNanos, CurrentSimNanos, None

    def UpdateState(self, CurrentSimNanos: int) -> None:
        s = self.scStateInMsg()
        if not any(s.r_BN_N):
            return  # (no state yet)
        BN = mrp_to_dcm(s.sigma_BN)
        R = attitude_from_bn(BN, s.r_BN_N, s.v_BN_N)
        if CurrentSimNanos >= self._next_ns:
            self._publish(CurrentSimNanos, R)
            self._next_ns = CurrentSimNanos + self.period_ns
        for _ in range(5):
            self.executor.spin_once(timeout_sec=0.0)
        if self.target_dcm is None and self._hold is None:
            self._hold = R
        ref_R = self.target_dcm if self.target_dcm is not None else self._hold
        ref = messaging.AttRefMsgPayload()
        ref.sigma_RN = dcm_to_mrp(bn_from_attitude(ref_R, s.r_BN_N, s.v_BN_N)).tolist()
        ref.omega_RN_N = orbital_rate_inertial(s.r_BN_N, s.v_BN_N).tolist()
        ref.domega_RN_N = [0.0, 0.0, 0.0]  # (a circular orbit: the orbital frame turns uniformly)
        self.attRefOutMsg.write(ref, CurrentSimNanos, self.moduleID)

    def _publish(self, t_ns: int, R: np.ndarray) -> None:
        stamp = ns_to_stamp(int(t_ns))
        if self.pub_clock is not None:
            self.pub_clock.publish(Clock(clock=stamp))
        if t_ns >= self._next_inertia_ns:
            msg = InertiaStamped(inertia=inertia_to_msg(self.inertia))
            msg.header.stamp, msg.header.frame_id = stamp, self.body
            self.pub_inertia.publish(msg)
            self._next_inertia_ns = t_ns + self.inertia_period_ns
        T = (
            np.asarray(self.cmdTorqueInMsg().torqueRequestBody, dtype=float)
            if self.cmdTorqueInMsg.isLinked()
            else self.torque_nm
        )
        tq = Vector3Stamped(vector=vector_to_msg(T))
        tq.header.stamp, tq.header.frame_id = stamp, self.body
        self.pub_torque.publish(tq)
        att = QuaternionStamped(quaternion=quaternion_to_msg(quaternions_xyzw(R[None])[0]))
        att.header.stamp, att.header.frame_id = stamp, self.orbital
        self.pub_attitude.publish(att)


__all__ = ['AdvisorBridge']
