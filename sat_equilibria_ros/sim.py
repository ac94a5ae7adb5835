"""A simulated spacecraft for the demo and tests: the full attitude dynamics, stepped.

Gravity gradient, a constant-over-the-step body torque and a damper on the rate relative
to the orbital frame (``stability.rhs_scaled``: (1.2)–(1.3) of seed 000 in DCM form),
integrated with ``scipy.integrate.solve_ivp`` (DOP853).  No ROS here.
Units: kg·m², N·m, N·m·s, rad/s, s.  The DCM maps body to orbital vectors.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from .stability import DampingModel, rhs_scaled


class SpacecraftSimulator:
    """State: DCM R (v_orbital = R v_body) and absolute body rate ω (rad/s)."""

    def __init__(self, inertia: np.ndarray, mean_motion: float, damping=0.0,
                 initial_dcm: np.ndarray | None = None, initial_omega_rel: np.ndarray | None = None) -> None:
        self.J = np.asarray(inertia, dtype=float)
        self.Jinv = np.linalg.inv(self.J)
        self.w0 = float(mean_motion)
        D = DampingModel.of(damping)
        self.D_hat = None if D.is_zero else D.matrix / self.w0
        self.R = np.eye(3) if initial_dcm is None else np.asarray(initial_dcm, dtype=float).copy()
        rel = np.zeros(3) if initial_omega_rel is None else np.asarray(initial_omega_rel, dtype=float)
        self.omega = self.w0 * self.R[1] + rel  # at rest in the orbital frame plus ω_rel
        self.t = 0.0

    def step(self, torque: np.ndarray, dt: float) -> None:
        """Advance by ``dt`` seconds under the body torque ``torque`` (N·m)."""
        T_hat = np.asarray(torque, dtype=float) / self.w0**2

        def f(_tau, s):
            dR, dW = rhs_scaled(s[:9].reshape(1, 3, 3), s[9:].reshape(1, 3), self.J, self.Jinv, T_hat, self.D_hat)
            return np.concatenate([dR.ravel(), dW.ravel()])

        s0 = np.concatenate([self.R.ravel(), self.omega / self.w0])
        sol = solve_ivp(f, (0.0, dt * self.w0), s0, method="DOP853", rtol=1e-10, atol=1e-12)
        if not sol.success:
            raise RuntimeError(f"attitude integration failed: {sol.message}")
        s = sol.y[:, -1]
        # re-orthonormalize (drift is ~1e-12 per step; keep R a rotation over long runs)
        self.R = Rotation.from_matrix(s[:9].reshape(3, 3)).as_matrix()
        self.omega = s[9:] * self.w0
        self.t += dt

    @property
    def quaternion_xyzw(self) -> np.ndarray:
        return Rotation.from_matrix(self.R).as_quat(canonical=True)
