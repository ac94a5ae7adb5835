# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Verdicts that double precision cannot decide, decided in higher precision (mpmath).

Used for the few equilibria whose double-precision interval of the largest real part
straddles an edge of the band (``verdicts``): typically a gyrostat with a rotor momentum so
large that the state matrix's entries reach 1e8–1e10 ω0 while the verdict turns on 1e-9 ω0
(issue 17).  The inputs (J, k, T, D, ω0, the tidal tensor) are taken as exact; then

1. the equilibrium is polished by Newton's method on the torque balance
   (``environment.equilibrium_residual``, here in mpmath) in R = R0 exp([φ]×), with the
   Jacobian by central differences at a step of 10^(−dps/3);
2. the state matrix A/ω0 of ``stability_error``'s formula is formed at that attitude;
3. ``mpmath.eig`` gives the eigenvalues with left and right eigenvectors, hence each
   eigenvalue's condition number κ_i, and the bound b_i = κ_i (c·10^(−dps) ‖A‖_F + the
   entry error of the polished equilibrium), as in double precision.

The working precision grows with the matrix's scale: dps = 30 + log10 of its largest
entry.  A result is again an interval (lo, hi) of the largest real part; the caller
applies the same verdict rule.  Cost: ~0.1–0.3 s per equilibrium (6×6 at 40–50 digits).
"""

from __future__ import annotations

import math
from typing import Any, TYPE_CHECKING

import mpmath
import numpy as np
from numpy.typing import ArrayLike

from .stability_error import entry_error

if TYPE_CHECKING:
    from .environment import TidalEnvironment


def _skew(v: Any) -> Any:
    return mpmath.matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def _rodrigues(phi: Any) -> Any:
    """exp([φ]×) in mpmath (Rodrigues' formula)."""
    t = mpmath.sqrt(sum(p * p for p in phi))
    S = _skew(phi)
    if t == 0:
        return mpmath.eye(3)
    return mpmath.eye(3) + (mpmath.sin(t) / t) * S + ((1 - mpmath.cos(t)) / (t * t)) * (S * S)


def _row(R: Any, i: int) -> list[Any]:
    return [R[i, 0], R[i, 1], R[i, 2]]


def _cross(a: Any, b: Any) -> list[Any]:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _residual(R: Any, J: Any, k: Any, T: Any, H: Any, w0: Any) -> list[Any]:
    """ω0² y × Jy + ω0 y × k − 3 ω0² vee(J N − N J) − T, N = Rᵀ H R (environment's form)."""
    y = _row(R, 1)
    Jy = list(J * mpmath.matrix(y))
    N = R.T * H * R
    C = J * N - N * J
    g = [C[2, 1], C[0, 2], C[1, 0]]
    a = _cross(y, Jy)
    b = _cross(y, k)
    return [w0 * w0 * a[i] + w0 * b[i] - 3 * w0 * w0 * g[i] - T[i] for i in range(3)]


def _state_matrix(R: Any, J: Any, Jinv: Any, k: Any, H: Any, D: Any, w0: Any) -> Any:
    """A/ω0 (6×6, mpmath) at attitude R: the formula of ``gyrostat_linearize`` / stability.py."""
    Hs, U = mpmath.eigsy(H)
    y = _row(R, 1)
    Sy = _skew(y)
    Kg = mpmath.zeros(3, 3)
    for i in range(3):
        if Hs[i] == 0:
            continue
        u = mpmath.matrix([U[0, i], U[1, i], U[2, i]])
        v = R.T * u
        Sv = _skew([v[0], v[1], v[2]])
        Jv = J * v
        Kg += Hs[i] * ((Sv * J - _skew([Jv[0], Jv[1], Jv[2]])) * Sv)
    Dh = D / w0
    Jy = J * mpmath.matrix(y)
    lower_left = Jinv * (3 * Kg + Dh * Sy)
    lower_right = Jinv * (
        (_skew([Jy[0], Jy[1], Jy[2]]) - Sy * J) + _skew([c / w0 for c in k]) - Dh
    )
    A = mpmath.zeros(6, 6)
    for i in range(3):
        for j in range(3):
            A[i, j] = -Sy[i, j]
            A[i, j + 3] = 1 if i == j else 0
            A[i + 3, j] = lower_left[i, j]
            A[i + 3, j + 3] = lower_right[i, j]
    return A


def max_real_part_interval_mp(
    environment: TidalEnvironment,
    inertia: ArrayLike,
    rotor_momentum: ArrayLike | None,
    torque: ArrayLike | None,
    damping_matrix: ArrayLike | None,
    dcm: ArrayLike,
    stiffness_smin: float,
    scale: float,
) -> tuple[float, float] | None:
    """
    Return (lo, hi) of the largest Re λ/ω0 at the equilibrium near ``dcm`` (module docstring).

    None when the polish does not converge.  ``stiffness_smin``: σ_min of the torque
    balance's Jacobian (N·m/rad, from double precision; it only scales the offset bound);
    ``scale``: the largest entry of A/ω0 (sets the working precision).
    """
    dps = int(30 + max(0.0, math.log10(max(scale, 1.0))))
    with mpmath.workdps(dps):
        mpf = mpmath.mpf
        w0 = mpf(environment.mean_motion)
        J = mpmath.matrix(np.asarray(inertia, float).tolist())
        J = (J + J.T) / 2
        H = mpmath.matrix(np.asarray(environment.tidal, float).tolist())
        k = [
            mpf(float(c))
            for c in (np.zeros(3) if rotor_momentum is None else np.asarray(rotor_momentum, float))
        ]
        T = [mpf(float(c)) for c in (np.zeros(3) if torque is None else np.asarray(torque, float))]
        Dm = np.zeros((3, 3)) if damping_matrix is None else np.asarray(damping_matrix, float)
        D = mpmath.matrix(Dm.tolist())
        R0 = mpmath.matrix(np.asarray(dcm, float).tolist())
        # R0 is orthonormal only to ~1e-16: re-orthonormalize it (polar factor, Newton's iteration)
        for _ in range(4):
            R0 = (R0 + mpmath.inverse(R0).T) / 2
        size = float(
            w0 * w0 * mpmath.mnorm(J, 1) * 4 + w0 * sum(abs(c) for c in k) + sum(abs(c) for c in T)
        )
        phi = [mpf(0)] * 3
        h = mpf(10) ** (-dps // 3)
        target = size * 10.0 ** (-dps + 8)
        converged = False
        for _ in range(12):
            R = R0 * _rodrigues(phi)
            r = _residual(R, J, k, T, H, w0)
            norm_r = mpmath.sqrt(sum(c * c for c in r))
            if norm_r <= target:
                converged = True
                break
            Kc = mpmath.zeros(3, 3)
            for j in range(3):
                e = [h if i == j else 0 for i in range(3)]
                rp = _residual(R0 * _rodrigues([phi[i] + e[i] for i in range(3)]), J, k, T, H, w0)
                rm = _residual(R0 * _rodrigues([phi[i] - e[i] for i in range(3)]), J, k, T, H, w0)
                for i in range(3):
                    Kc[i, j] = (rp[i] - rm[i]) / (2 * h)
            step = mpmath.lu_solve(Kc, mpmath.matrix(r))
            phi = [phi[i] - step[i] for i in range(3)]
            if float(mpmath.sqrt(sum(p * p for p in phi))) > 1e-6:
                return None  # wandered off: not this equilibrium's basin
        if not converged:
            return None
        Jinv = mpmath.inverse(J)
        A = _state_matrix(R, J, Jinv, k, H, D, w0)
        E, EL, ER = mpmath.eig(A, left=True, right=True)
        offset = float(norm_r) / stiffness_smin if stiffness_smin > 0 else math.inf
        # the entry error of the polished attitude: the offset terms of stability_error (the
        # rounding terms there are double precision's, far above this precision's: dropped)
        F = entry_error(
            np.asarray(inertia, float),
            np.linalg.inv(np.asarray(inertia, float)),
            float(w0),
            environment.tidal,
            rotor_momentum,
            Dm,
            np.array([offset]),
            eps=0.0,
        )[0]
        size_e = 60 * mpf(10) ** (-dps) * mpmath.mnorm(A, 'f') + mpf(float(np.linalg.norm(F)))
        lo, hi = -math.inf, -math.inf
        for i in range(6):
            x = ER[:, i]
            yl = EL[i, :]
            dot = abs(sum(yl[j] * x[j] for j in range(6)))
            nx = mpmath.sqrt(sum(abs(x[j]) ** 2 for j in range(6)))
            ny = mpmath.sqrt(sum(abs(yl[j]) ** 2 for j in range(6)))
            b = nx * ny / dot * size_e if dot > 0 else mpmath.inf
            re = mpmath.re(E[i])
            lo, hi = max(lo, float(re - b)), max(hi, float(re + b))
        return lo, hi


__all__ = ['max_real_part_interval_mp']
