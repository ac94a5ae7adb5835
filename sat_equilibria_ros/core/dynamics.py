# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The full nonlinear attitude dynamics, integrated (seed 000 (1.2)–(1.3), seed 001 for a gyrostat).

Equations of motion (body axes, SI units) with a damping torque on the motion relative to
the orbital (rotating) frame:

    J ω̇ = −ω × (J ω + k) + τ_g(R) + T − D ω_rel,     ω_rel = ω − ω0 y,
    Ṙ   = R [ω_rel]×                          (rows of R = C_{orbital←body}: X, Y, Z),

τ_g = 3 ω0² z × (J z) on a circular orbit (seed 000 (1.2)), the tidal torque of
``environment.TidalEnvironment`` in general; k the gyrostat's rotor momentum (seed 001).
``rhs_scaled`` / ``rhs`` / ``simulate``: the rigid body on a circular orbit (the stability
module's linearization is the linear part of these); ``gyrostat_rhs`` adds k and the tidal
tensor; ``SpacecraftSimulator`` steps a spacecraft for the demo and tests.  Integration by
``scipy.integrate.solve_ivp`` (DOP853).  No ROS here.  Units: kg·m², N·m, N·m·s, rad/s, s.
The DCM maps body to orbital vectors.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np
from numpy.typing import ArrayLike
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from .attitude import rotation_angle, skew
from .environment import as_environment, EnvironmentLike
from .stability import _as_stack, _inertia, DampingModel


def rhs_scaled(
    R: np.ndarray,
    Omega: np.ndarray,
    J: np.ndarray,
    Jinv: np.ndarray,
    T_hat: np.ndarray,
    D_hat: np.ndarray | None,
) -> tuple[np.ndarray, np.ndarray]:
    """
    Full nonlinear equations in orbital-rate units τ = ω0 t, Ω = ω/ω0 (stacked).

    R (n, 3, 3) = C_{orbital←body}, Omega (n, 3); T_hat = T/ω0² (kg·m²), D_hat = D/ω0.
    Returns (dR/dτ, dΩ/dτ).
    """
    y = R[:, 1, :]
    z = R[:, 2, :]
    w_rel = Omega - y
    dR = np.cross(R, w_rel[:, None, :])
    torque = -np.cross(Omega, Omega @ J) + 3.0 * np.cross(z, z @ J) + T_hat
    if D_hat is not None:
        torque = torque - w_rel @ D_hat
    return dR, torque @ Jinv


def rhs(
    R: np.ndarray,
    omega: np.ndarray,
    inertia: ArrayLike,
    torque: ArrayLike,
    mean_motion: float,
    damping: DampingModel | float | np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Full nonlinear equations in SI units for one attitude: (Ṙ, ω̇)."""
    w0 = float(mean_motion)
    J = _inertia(inertia)
    D = DampingModel.of(damping)
    dR, dW = rhs_scaled(
        np.asarray(R, float)[None],
        np.asarray(omega, float)[None] / w0,
        J,
        np.linalg.inv(J),
        np.asarray(torque, float) / (w0 * w0),
        None if D.is_zero else D.matrix / w0,
    )
    return w0 * dR[0], (w0 * w0) * dW[0]


#: Rotation angle between attitudes (rad); see ``attitude.rotation_angle``.
attitude_error = rotation_angle


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """
    ``t`` (s, shape (m,)).

    ``error`` attitude error angle (rad) w.r.t. the equilibrium, shape (m,) for one equilibrium or
    (n, m) for a stack; ``dcm``/``omega`` final states.
    """

    t: np.ndarray
    error: np.ndarray
    dcm: np.ndarray
    omega: np.ndarray
    nfev: int
    success: bool
    message: str


def simulate(
    inertia: ArrayLike,
    torque: ArrayLike,
    mean_motion: float,
    equilibrium_dcm: ArrayLike,
    damping: DampingModel | float | np.ndarray | None = None,
    *,
    duration: float | None = None,
    perturbation: ArrayLike | None = None,
    omega_rel: ArrayLike | None = None,
    t_eval: ArrayLike | None = None,
    n_samples: int = 201,
    rtol: float = 1e-11,
    atol: float = 1e-13,
    method: str = 'DOP853',
) -> SimulationResult:
    """
    Integrate the full nonlinear equations from (near) an equilibrium.

    The start is R = R_eq · exp([δφ]×) (``perturbation`` δφ: rotation vector in body axes,
    rad, shape (3,) or (n, 3); default 0) released with ω_rel = ``omega_rel`` (rad/s, body
    axes; default 0, i.e. at rest in the orbital frame).  A stack of equilibria is integrated
    as one system.  ``duration`` defaults to one orbit; states are the 9 DCM entries and ω,
    integrated in orbital-rate units (τ = ω0 t, Ω = ω/ω0) so all of them are O(1).
    """
    w0 = float(mean_motion)
    J = _inertia(inertia)
    Jinv = np.linalg.inv(J)
    R_eq, single = _as_stack(equilibrium_dcm)
    n = R_eq.shape[0]
    D = DampingModel.of(damping)
    D_hat = None if D.is_zero else D.matrix / w0
    T_hat = np.asarray(torque, dtype=float).reshape(3) / (w0 * w0)
    R0 = R_eq.copy()
    if perturbation is not None:
        dphi = np.array(np.broadcast_to(np.asarray(perturbation, dtype=float), (n, 3)))
        R0 = R_eq @ Rotation.from_rotvec(dphi).as_matrix()
    W0 = R0[:, 1, :].copy()
    if omega_rel is not None:
        W0 = W0 + np.broadcast_to(np.asarray(omega_rel, dtype=float), (n, 3)) / w0
    tau_end = 2.0 * math.pi if duration is None else float(duration) * w0
    tau_eval = (
        np.linspace(0.0, tau_end, n_samples)
        if t_eval is None
        else np.asarray(t_eval, dtype=float) * w0
    )

    def f(_tau: float, s: np.ndarray) -> np.ndarray:
        st = s.reshape(n, 12)
        dR, dW = rhs_scaled(st[:, :9].reshape(n, 3, 3), st[:, 9:], J, Jinv, T_hat, D_hat)
        return np.concatenate([dR.reshape(n, 9), dW], axis=1).ravel()

    s0 = np.concatenate([R0.reshape(n, 9), W0], axis=1).ravel()
    sol = solve_ivp(f, (0.0, tau_end), s0, method=method, t_eval=tau_eval, rtol=rtol, atol=atol)
    m = sol.y.shape[1]
    st = sol.y.reshape(n, 12, m)
    R_t = np.moveaxis(st[:, :9, :], 2, 1).reshape(n, m, 3, 3)
    err = attitude_error(R_eq[:, None], R_t)
    R_end = R_t[:, -1] if m else R0
    W_end = st[:, 9:, -1] * w0 if m else W0 * w0
    return SimulationResult(
        sol.t / w0,
        err[0] if single else err,
        R_end[0] if single else R_end,
        W_end[0] if single else W_end,
        int(sol.nfev),
        bool(sol.success),
        sol.message,
    )


def gyrostat_rhs(
    R: ArrayLike,
    omega: ArrayLike,
    inertia: ArrayLike,
    rotor_momentum: ArrayLike,
    environment: EnvironmentLike,
    torque: ArrayLike = (0.0, 0.0, 0.0),
    damping: DampingModel | float | np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """
    Full nonlinear equations (SI) of a gyrostat in the rotating frame.

        J ω̇ = −ω × (J ω + k) + τ_g(R) + T − D ω_rel,   Ṙ = R [ω_rel]×,   ω_rel = ω − ω0 y,

    ω the absolute angular velocity of the body (body axes), τ_g the tidal gravity-gradient
    torque 3 ω0² vee(J N − N J), N = Rᵀ H R (``TidalEnvironment.gravity_torque``).
    """
    env = as_environment(environment)
    R = np.asarray(R, float)
    w = np.asarray(omega, float)
    J = np.asarray(inertia, float)
    k = np.asarray(rotor_momentum, float)
    D = DampingModel.of(damping).matrix
    w_rel = w - env.mean_motion * R[1]
    dR = R @ skew(w_rel)
    tq = -np.cross(w, J @ w + k) + env.gravity_torque(R, J) + np.asarray(torque, float) - D @ w_rel
    return dR, np.linalg.solve(J, tq)


class SpacecraftSimulator:
    """State: DCM R (v_orbital = R v_body) and absolute body rate ω (rad/s)."""

    def __init__(
        self,
        inertia: np.ndarray,
        mean_motion: float,
        damping: DampingModel | float | np.ndarray | None = 0.0,
        initial_dcm: np.ndarray | None = None,
        initial_omega_rel: np.ndarray | None = None,
    ) -> None:
        self.J = np.asarray(inertia, dtype=float)
        self.Jinv = np.linalg.inv(self.J)
        self.w0 = float(mean_motion)
        D = DampingModel.of(damping)
        self.D_hat = None if D.is_zero else D.matrix / self.w0
        self.R = np.eye(3) if initial_dcm is None else np.asarray(initial_dcm, dtype=float).copy()
        rel = (
            np.zeros(3)
            if initial_omega_rel is None
            else np.asarray(initial_omega_rel, dtype=float)
        )
        self.omega = self.w0 * self.R[1] + rel  # at rest in the orbital frame plus ω_rel
        self.t = 0.0

    def step(self, torque: np.ndarray, dt: float) -> None:
        """Advance by ``dt`` seconds under the body torque ``torque`` (N·m)."""
        T_hat = np.asarray(torque, dtype=float) / self.w0**2

        def f(_tau: float, s: np.ndarray) -> np.ndarray:
            dR, dW = rhs_scaled(
                s[:9].reshape(1, 3, 3), s[9:].reshape(1, 3), self.J, self.Jinv, T_hat, self.D_hat
            )
            return np.concatenate([dR.ravel(), dW.ravel()])

        s0 = np.concatenate([self.R.ravel(), self.omega / self.w0])
        sol = solve_ivp(f, (0.0, dt * self.w0), s0, method='DOP853', rtol=1e-10, atol=1e-12)
        if not sol.success:
            raise RuntimeError(f'attitude integration failed: {sol.message}')
        s = sol.y[:, -1]
        # re-orthonormalize (drift is ~1e-12 per step; keep R a rotation over long runs)
        self.R = Rotation.from_matrix(s[:9].reshape(3, 3)).as_matrix()
        self.omega = s[9:] * self.w0
        self.t += dt

    @property
    def quaternion_xyzw(self) -> np.ndarray:
        result: np.ndarray = Rotation.from_matrix(self.R).as_quat(canonical=True)
        return result
