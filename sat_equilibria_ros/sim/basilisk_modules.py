# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Python Basilisk modules (``sysModel.SysModel`` subclasses) of the plant; imports Basilisk.

* ``TorqueProfile``: the disturbance T(t) (body axes, N·m) as a ``CmdTorqueBodyMsg`` for an
  ``ExtForceTorque`` (held over each task step: Basilisk reads effector inputs once a step).
* ``RateDamper``: this package's damper, −D ω_rel (``core.stability``), ω_rel the body rate
  relative to the orbital frame, from the spacecraft's inertial state (``sim.frames``).
* ``ControlGate``: passes ``mrpFeedback``'s torque while a slew is on and switches it off
  (writes zero) once the tracking error and rate stay below their limits for ``settle_s``;
  the spacecraft is then passive with its damper.

Each module writes its output message at every update of its task (simulated time in ns).
"""

from __future__ import annotations

from collections.abc import Callable
import math

from Basilisk.architecture import messaging, sysModel
import numpy as np

from .frames import mrp_to_dcm, omega_relative

NS = 1e-9


def _write_torque(msg, torque, t_ns: int, module_id: int) -> None:
    payload = messaging.CmdTorqueBodyMsgPayload()
    payload.torqueRequestBody = [float(c) for c in torque]
    msg.write(payload, t_ns, module_id)


class TorqueProfile(sysModel.SysModel):
    """
    Writes ``torque_of_t(t_s)`` (body axes, N·m) to ``cmdTorqueOutMsg`` at every update.

    ``last_torque`` is the truth most recently applied.
    """

    def __init__(self, torque_of_t: Callable[[float], np.ndarray]) -> None:
        super().__init__()
        self.ModelTag = 'disturbanceProfile'
        self.torque_of_t = torque_of_t
        self.cmdTorqueOutMsg = messaging.CmdTorqueBodyMsg()
        self.last_torque = np.asarray(torque_of_t(0.0), dtype=float).reshape(3)

    def Reset(self, CurrentSimNanos: int) -> None:
        self.UpdateState(CurrentSimNanos)

    def UpdateState(self, CurrentSimNanos: int) -> None:
        self.last_torque = np.asarray(self.torque_of_t(CurrentSimNanos * NS), dtype=float).reshape(
            3
        )
        _write_torque(self.cmdTorqueOutMsg, self.last_torque, CurrentSimNanos, self.moduleID)


class RateDamper(sysModel.SysModel):
    """−D ω_rel (N·m, body axes) from ``scStateInMsg``; D (N·m·s) a 3×3 matrix in body axes."""

    def __init__(self, damping_matrix: np.ndarray) -> None:
        super().__init__()
        self.ModelTag = 'rateDamper'
        self.D = np.asarray(damping_matrix, dtype=float).reshape(3, 3)
        self.scStateInMsg = messaging.SCStatesMsgReader()
        self.cmdTorqueOutMsg = messaging.CmdTorqueBodyMsg()

    def Reset(self, CurrentSimNanos: int) -> None:
        self.UpdateState(CurrentSimNanos)

    def UpdateState(self, CurrentSimNanos: int) -> None:
        s = self.scStateInMsg()
        torque = np.zeros(3)
        if any(s.r_BN_N):  # (zero before the spacecraft's first state message, at Reset)
            BN = mrp_to_dcm(s.sigma_BN)
            torque = -(self.D @ omega_relative(s.omega_BN_B, BN, s.r_BN_N, s.v_BN_N))
        _write_torque(self.cmdTorqueOutMsg, torque, CurrentSimNanos, self.moduleID)


class ControlGate(sysModel.SysModel):
    """
    On/off switch between ``mrpFeedback`` and the control ``ExtForceTorque``.

    While ``active``: passes ``torqueInMsg``; switches itself off when the error angle
    4·atan|σ_BR| < ``off_angle_rad`` and |ω_BR| < ``off_rate_rad_s`` have held for
    ``settle_s`` (simulated seconds); off: writes zero.  ``switched_off_s``: simulated time of
    the last switch-off (None while a slew is on or before any).
    """

    def __init__(self, off_angle_rad: float, off_rate_rad_s: float, settle_s: float) -> None:
        super().__init__()
        self.ModelTag = 'controlGate'
        self.off_angle_rad, self.off_rate_rad_s, self.settle_s = (
            off_angle_rad,
            off_rate_rad_s,
            settle_s,
        )
        self.guidInMsg = messaging.AttGuidMsgReader()
        self.torqueInMsg = messaging.CmdTorqueBodyMsgReader()
        self.cmdTorqueOutMsg = messaging.CmdTorqueBodyMsg()
        self.active = False
        self.started_s: float | None = None
        self.switched_off_s: float | None = None
        self._within_since: float | None = None
        self.error_angle_rad = math.nan

    def start(self, t_s: float) -> None:
        self.active, self.started_s, self.switched_off_s, self._within_since = (
            True,
            t_s,
            None,
            None,
        )

    def Reset(self, CurrentSimNanos: int) -> None:
        _write_torque(self.cmdTorqueOutMsg, np.zeros(3), CurrentSimNanos, self.moduleID)

    def UpdateState(self, CurrentSimNanos: int) -> None:
        t = CurrentSimNanos * NS
        torque = np.zeros(3)
        if self.active:
            g = self.guidInMsg()
            self.error_angle_rad = 4.0 * math.atan(float(np.linalg.norm(g.sigma_BR)))
            within = (
                self.error_angle_rad < self.off_angle_rad
                and float(np.linalg.norm(g.omega_BR_B)) < self.off_rate_rad_s
            )
            if not within:
                self._within_since = None
            elif self._within_since is None:
                self._within_since = t
            if self._within_since is not None and t - self._within_since >= self.settle_s:
                self.active, self.switched_off_s = False, t
            else:
                torque = np.asarray(self.torqueInMsg().torqueRequestBody, dtype=float)
        _write_torque(self.cmdTorqueOutMsg, torque, CurrentSimNanos, self.moduleID)


__all__ = ['ControlGate', 'RateDamper', 'TorqueProfile']
