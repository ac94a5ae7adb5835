# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
High-precision linearization from the nonlinear equations of motion (independent oracle).

Independent of the package's formulas: the state matrix is the Jacobian, by central
differences in mpmath at 80 digits, of the full rigid-body/gyrostat dynamics

    Ṙ = R [ω_rel]×,  ω_rel = ω − ω0 y,  y = R[1]  (rows of R: the frame axes in body axes),
    J ω̇ = −ω × (J ω + k) + 3 ω0² vee(J N − N J) + T − D ω_rel,   N = Rᵀ H R,

in the coordinates x = (φ, δω), R = R0 exp([φ]×), ω = ω0 y(φ) + δω (so ω_rel = δω), with
φ̇ = J_r(φ)⁻¹ ω_rel (the inverse right Jacobian of SO(3)) and δω̇ = ω̇ − ω0 ẏ, ẏ = y × ω_rel.
The equilibrium is first polished by Newton's method on ω̇ = 0 at ω = ω0 y(φ)
(Jacobian by differences too).  Returns the eigenvalues / ω0.
"""

from __future__ import annotations

import mpmath as mp
import numpy as np

__all__ = ['max_real_part_mp']


def _skew(v):
    return mp.matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def _exp(phi):
    t = mp.sqrt(phi[0] ** 2 + phi[1] ** 2 + phi[2] ** 2)
    S = _skew(phi)
    if t == 0:
        return mp.eye(3)
    return mp.eye(3) + (mp.sin(t) / t) * S + ((1 - mp.cos(t)) / t**2) * S * S


def _jr_inv(phi):
    t = mp.sqrt(phi[0] ** 2 + phi[1] ** 2 + phi[2] ** 2)
    S = _skew(phi)
    if t == 0:
        return mp.eye(3)
    return mp.eye(3) + S / 2 + (1 / t**2 - (1 + mp.cos(t)) / (2 * t * mp.sin(t))) * S * S


class _Problem:
    def __init__(self, inertia, rotor, torque, tidal, w0, damping, dcm):
        self.J = mp.matrix(np.asarray(inertia, float).tolist())
        self.J = (self.J + self.J.T) / 2
        self.Ji = mp.inverse(self.J)
        self.k = mp.matrix([mp.mpf(float(c)) for c in rotor])
        self.T = mp.matrix([mp.mpf(float(c)) for c in torque])
        self.H = mp.matrix(np.asarray(tidal, float).tolist())
        self.w0 = mp.mpf(float(w0))
        self.D = mp.matrix(np.asarray(damping, float).tolist())
        R0 = mp.matrix(np.asarray(dcm, float).tolist())
        for _ in range(6):  # nearest rotation (polar factor)
            R0 = (R0 + mp.inverse(R0).T) / 2
        self.R0 = R0

    def rates(self, phi, dw):
        R = self.R0 * _exp(phi)
        y = mp.matrix([R[1, 0], R[1, 1], R[1, 2]])
        w = self.w0 * y + dw
        wr = w - self.w0 * y
        N = R.T * self.H * R
        C = self.J * N - N * self.J
        g = mp.matrix([C[2, 1], C[0, 2], C[1, 0]])
        L = self.J * w + self.k
        cr = mp.matrix(
            [w[1] * L[2] - w[2] * L[1], w[2] * L[0] - w[0] * L[2], w[0] * L[1] - w[1] * L[0]]
        )
        wdot = self.Ji * (-cr + 3 * self.w0**2 * g + self.T - self.D * wr)
        # the state is δω = ω − ω0 y(φ): its rate is ω̇ − ω0 ẏ, ẏ = y × ω_rel
        # (rows of Ṙ = R[ω_rel]×)
        ydot = mp.matrix(
            [y[1] * wr[2] - y[2] * wr[1], y[2] * wr[0] - y[0] * wr[2], y[0] * wr[1] - y[1] * wr[0]]
        )
        return _jr_inv(phi) * wr, wdot - self.w0 * ydot

    def polish(self, iters=30):
        phi = mp.matrix([0, 0, 0])
        h = mp.mpf(10) ** -30
        for _ in range(iters):
            r = self.rates(phi, mp.matrix([0, 0, 0]))[1]
            if mp.norm(r) < mp.mpf(10) ** (-mp.mp.dps + 15) * self.w0**2:
                break
            K = mp.zeros(3, 3)
            for j in range(3):
                e = mp.matrix([h if i == j else 0 for i in range(3)])
                zero = mp.matrix([0, 0, 0])
                K[:, j] = (self.rates(phi + e, zero)[1] - self.rates(phi - e, zero)[1]) / (2 * h)
            phi = phi - mp.lu_solve(K, r)
        self.R0 = self.R0 * _exp(phi)
        return float(mp.norm(phi))

    def jacobian(self):
        h = mp.mpf(10) ** -30
        A = mp.zeros(6, 6)
        z = mp.matrix([0, 0, 0])
        for j in range(6):
            e = mp.matrix([h if i == j else 0 for i in range(6)])
            p1, w1 = self.rates(mp.matrix([e[0], e[1], e[2]]), mp.matrix([e[3], e[4], e[5]]))
            p2, w2 = self.rates(-mp.matrix([e[0], e[1], e[2]]), -mp.matrix([e[3], e[4], e[5]]))
            for i in range(3):
                A[i, j] = (p1[i] - p2[i]) / (2 * h)
                A[i + 3, j] = (w1[i] - w2[i]) / (2 * h)
        del z
        return A


def max_real_part_mp(
    inertia, rotor_momentum, torque, tidal, mean_motion, damping, dcm, dps: int = 80
) -> float:
    """
    Max Re λ / ω0 of the linearized dynamics at the equilibrium near ``dcm`` (module docstring).

    Inertia kg·m², rotor N·m·s, torque N·m, damping (3x3 or scalar) N·m·s, all in body axes; tidal
    tensor in the frame (circular orbit: diag(0, 0, 1)).
    """
    D = np.asarray(damping, float)
    D = D * np.eye(3) if D.ndim == 0 else D
    with mp.workdps(dps):
        P = _Problem(inertia, rotor_momentum, torque, tidal, mean_motion, D, dcm)
        moved = P.polish()
        if moved > 1e-6:
            raise AssertionError(f"the oracle's polish moved the equilibrium by {moved:.3g} rad")
        A = P.jacobian()
        E = mp.eig(A, left=False, right=False)
        return float(max(mp.re(e) for e in E) / P.w0)
