# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
ROS message ⇄ plain values.

The only package that knows both (conversions only — it calls nothing of the advisor's state; every
outbound message is built here or in its modules ``markers`` and ``decisions``).

Frames and units are those of the core: vectors in body axes (N·m, N·m·s), inertia
tensors in body axes (kg·m², geometry_msgs/Inertia entry convention), quaternions
Hamilton x y z w mapping body vectors to orbital-frame vectors.  Every ``*_from_msg``
validates and raises ``InvalidMessage`` with a reason: callers (the node) count and report
rejected inputs instead of dying.
"""

from __future__ import annotations

import math

from geometry_msgs.msg import (
    Inertia,
    InertiaStamped,
    Quaternion,
    QuaternionStamped,
    Vector3,
    Vector3Stamped,
)
import numpy as np
from sat_equilibria_ros.errors import InputError


class InvalidMessage(InputError):
    """
    A message whose content cannot be used.

    The text says why (an ``InputError``: the node counts and reports it as a rejected input).
    """


def vector_from_msg(msg: Vector3, what: str = 'vector') -> np.ndarray:
    v = np.array([msg.x, msg.y, msg.z], dtype=float)
    if not np.all(np.isfinite(v)):
        raise InvalidMessage(f'{what} has non-finite components {v.tolist()}')
    return v


def vector_to_msg(v) -> Vector3:
    x, y, z = (float(c) for c in v)
    return Vector3(x=x, y=y, z=z)


def inertia_from_msg(msg: Inertia) -> np.ndarray:
    """
    Return the 3×3 inertia tensor of an ``Inertia`` message.

    The tensor is [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]; m and com are ignored.
    """
    J = np.array(
        [[msg.ixx, msg.ixy, msg.ixz], [msg.ixy, msg.iyy, msg.iyz], [msg.ixz, msg.iyz, msg.izz]],
        dtype=float,
    )
    if not np.all(np.isfinite(J)):
        raise InvalidMessage('inertia has non-finite entries')
    return J


def inertia_to_msg(J, mass: float = 0.0) -> Inertia:
    J = np.asarray(J, dtype=float)
    return Inertia(
        m=float(mass), ixx=J[0, 0], ixy=J[0, 1], ixz=J[0, 2], iyy=J[1, 1], iyz=J[1, 2], izz=J[2, 2]
    )


def quaternion_from_msg(msg: Quaternion) -> np.ndarray:
    """
    Return the unit quaternion (x, y, z, w) of a message.

    Rejects non-finite components or far-from-unit norms (it is not a typo fix).
    """
    q = np.array([msg.x, msg.y, msg.z, msg.w], dtype=float)
    if not np.all(np.isfinite(q)):
        raise InvalidMessage(f'quaternion has non-finite components {q.tolist()}')
    n = float(np.linalg.norm(q))
    if not math.isclose(n, 1.0, abs_tol=1e-3):
        raise InvalidMessage(f'quaternion norm {n:.6g} is not 1')
    return q / n


def quaternion_to_msg(q) -> Quaternion:
    x, y, z, w = (float(c) for c in q)
    return Quaternion(x=x, y=y, z=z, w=w)


def stamp_to_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def ns_to_stamp(ns: int):
    from builtin_interfaces.msg import Time

    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


# ----------------------------------------------------------------------------- the target

#: ``target_attitude`` carrying this quaternion means NO TARGET: the advice was withdrawn
#: (no stable equilibrium, none at all, a solver failure, stale inputs).  It is not a
#: rotation (norm 0), so no controller can mistake it for one; its stamp is that of the
#: decision.  The topic is latched, so a late joiner always gets the latest decision.
NO_TARGET_XYZW = (0.0, 0.0, 0.0, 0.0)


def target_msg(quaternion_xyzw, stamp_ns: int, frame_id: str) -> QuaternionStamped:
    """``target_attitude``: the target's quaternion, or the explicit no-target (``None``)."""
    q = NO_TARGET_XYZW if quaternion_xyzw is None else quaternion_xyzw
    msg = QuaternionStamped(quaternion=quaternion_to_msg(q))
    msg.header.stamp, msg.header.frame_id = ns_to_stamp(stamp_ns), frame_id
    return msg


def is_no_target(msg: QuaternionStamped) -> bool:
    """Check whether a ``target_attitude`` message withdraws the target (all four components 0)."""
    q = msg.quaternion
    return q.x == 0.0 and q.y == 0.0 and q.z == 0.0 and q.w == 0.0


def target_from_msg(msg: QuaternionStamped) -> np.ndarray | None:
    """
    Return the unit target quaternion (x, y, z, w) of a ``target_attitude`` message.

    None when it says "no target"; ``InvalidMessage`` for anything else that is not a unit
    quaternion.

    This is the check a controller downstream makes before steering.
    """
    return None if is_no_target(msg) else quaternion_from_msg(msg.quaternion)


def advice_to_msgs(
    advice, stamp_ns: int, frame_id: str, node_name: str, hardware_id: str | None = None
):
    """
    Build the messages for an ``engine.Advice``.

    Returns (PoseArray of every equilibrium, QuaternionStamped target — the explicit no-target
    when the advice has none —, DiagnosticStatus); stamp = newest input stamp, frame = the
    orbital frame id.
    """
    from geometry_msgs.msg import Pose, PoseArray

    stamp = ns_to_stamp(stamp_ns)
    poses = PoseArray(
        poses=[Pose(orientation=quaternion_to_msg(q)) for q in advice.quaternions_xyzw]
    )
    poses.header.stamp, poses.header.frame_id = stamp, frame_id
    target = target_msg(advice.target_quaternion_xyzw, stamp_ns, frame_id)
    values = {
        **advice.values(),
        'stamp_ns': str(int(stamp_ns)),
    }  # ties it to the target/equilibria stamps
    return (
        poses,
        target,
        classification_msg(int(advice.level), advice.message, values, node_name, hardware_id),
    )


def classification_msg(
    level: int,
    message: str,
    values: dict[str, str],
    node_name: str,
    hardware_id: str | None = None,
):
    """
    Build the DiagnosticStatus named ``<node>: classification``.

    hardware_id: the node's name unless given.

    Level 0 OK, 1 WARN, 2 ERROR, 3 STALE.
    """
    from diagnostic_msgs.msg import DiagnosticStatus, KeyValue

    levels = {
        0: DiagnosticStatus.OK,
        1: DiagnosticStatus.WARN,
        2: DiagnosticStatus.ERROR,
        3: DiagnosticStatus.STALE,
    }
    return DiagnosticStatus(
        level=levels[level],
        name=f'{node_name}: classification',
        message=message,
        hardware_id=hardware_id or node_name,
        values=[KeyValue(key=k, value=v) for k, v in values.items()],
    )


#: The advisor's input topics (relative names) and their message types.
INPUT_TYPES = {
    'disturbance_torque': Vector3Stamped,
    'inertia': InertiaStamped,
    'attitude': QuaternionStamped,
    'rotor_momentum': Vector3Stamped,
}


def input_from_msg(kind: str, msg) -> tuple[np.ndarray, str, int]:
    """
    (plain value, frame id, header stamp ns) of one input message (``INPUT_TYPES``).

    The torque or rotor momentum vector, the 3×3 inertia, the attitude's DCM (v_orbital = R ·
    v_body); ``InvalidMessage`` with the reason when it cannot be converted.
    """
    from sat_equilibria_ros.core.attitude import dcm_from_quaternion_xyzw

    header = msg.header
    stamp = stamp_to_ns(header.stamp)
    if kind == 'disturbance_torque':
        return vector_from_msg(msg.vector, 'torque'), header.frame_id, stamp
    if kind == 'inertia':
        return inertia_from_msg(msg.inertia), header.frame_id, stamp
    if kind == 'attitude':
        return (
            dcm_from_quaternion_xyzw(quaternion_from_msg(msg.quaternion)),
            header.frame_id,
            stamp,
        )
    if kind == 'rotor_momentum':
        return vector_from_msg(msg.vector, 'rotor momentum'), header.frame_id, stamp
    raise InvalidMessage(f'unknown input {kind!r}')


def input_event(kind: str, msg, arrival_ns: int, topic: str = '', superseded: int = 0):
    """
    Return the loop's ``events.Input`` for one input message.

    A message that cannot be converted becomes an ``Input`` with ``invalid`` set (the loop counts
    and reports it).
    """
    from sat_equilibria_ros.advisor.events import Input

    try:
        value, frame_id, stamp = input_from_msg(kind, msg)
    except (InvalidMessage, ValueError, AttributeError, TypeError) as err:
        return Input(
            kind,
            None,
            '',
            0,
            arrival_ns,
            topic,
            invalid=str(err) or type(err).__name__,
            superseded=superseded,
        )
    return Input(kind, value, frame_id, stamp, arrival_ns, topic, superseded=superseded)


__all__ = [
    'INPUT_TYPES',
    'NO_TARGET_XYZW',
    'InvalidMessage',
    'advice_to_msgs',
    'classification_msg',
    'inertia_from_msg',
    'inertia_to_msg',
    'input_event',
    'input_from_msg',
    'is_no_target',
    'ns_to_stamp',
    'quaternion_from_msg',
    'quaternion_to_msg',
    'stamp_to_ns',
    'target_from_msg',
    'target_msg',
    'vector_from_msg',
    'vector_to_msg',
]
