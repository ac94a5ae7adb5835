# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Naive multistart baseline for the satellite equilibrium system.

Independent of ``sat_equilibria_ros``.  Random rotations (uniform on SO(3))
are used as starting points; the unknowns are the six direction cosines
with the orthonormality constraints (2.2) as extra residuals next to the
torque equations (2.1)::

    a22*a23 - 3*a32*a33 - a = 0
    a23*a21 - 3*a33*a31 - b = 0
    a21*a22 - 3*a31*a32 - c = 0

DCM convention: rows are the orbital axes X, Y, Z expressed in the body
(principal) axes, i.e. row 1 = (a21, a22, a23), row 2 = (a31, a32, a33),
row 0 = X = Y x Z.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

__all__ = ['equilibrium_residual', 'multistart_equilibria', 'dcm_key_sort']


def equilibrium_residual(dcm, a, b, c) -> np.ndarray:
    """Return the 3 torque residuals (2.1) for a DCM (rows X, Y, Z)."""
    dcm = np.asarray(dcm, dtype=float)
    y, z = dcm[..., 1, :], dcm[..., 2, :]
    return np.stack(
        [
            y[..., 1] * y[..., 2] - 3 * z[..., 1] * z[..., 2] - a,
            y[..., 2] * y[..., 0] - 3 * z[..., 2] * z[..., 0] - b,
            y[..., 0] * y[..., 1] - 3 * z[..., 0] * z[..., 1] - c,
        ],
        axis=-1,
    )


def _full_residual(dcm, a, b, c) -> np.ndarray:
    """Torque residuals plus the 6 orthonormality constraints of (2.2)."""
    y, z = dcm[1], dcm[2]
    return np.concatenate(
        [
            equilibrium_residual(dcm, a, b, c),
            [y @ y - 1, z @ z - 1, y @ z],
            dcm[0] - np.cross(y, z),
        ]
    )


def dcm_key_sort(dcms: np.ndarray) -> np.ndarray:
    """Deterministic lexicographic ordering of an (n, 3, 3) stack."""
    dcms = np.asarray(dcms).reshape(-1, 3, 3)
    if len(dcms) == 0:
        return dcms
    flat = np.round(dcms.reshape(len(dcms), 9), 8)
    order = np.lexsort(flat.T[::-1])
    return dcms[order]


def _fun6(x, a, b, c):
    y1, y2, y3, z1, z2, z3 = x
    return np.array(
        [
            y2 * y3 - 3 * z2 * z3 - a,
            y3 * y1 - 3 * z3 * z1 - b,
            y1 * y2 - 3 * z1 * z2 - c,
            y1 * y1 + y2 * y2 + y3 * y3 - 1,
            z1 * z1 + z2 * z2 + z3 * z3 - 1,
            y1 * z1 + y2 * z2 + y3 * z3,
        ]
    )


def _jac6(x, a, b, c):
    y1, y2, y3, z1, z2, z3 = x
    return np.array(
        [
            [0, y3, y2, 0, -3 * z3, -3 * z2],
            [y3, 0, y1, -3 * z3, 0, -3 * z1],
            [y2, y1, 0, -3 * z2, -3 * z1, 0],
            [2 * y1, 2 * y2, 2 * y3, 0, 0, 0],
            [0, 0, 0, 2 * z1, 2 * z2, 2 * z3],
            [z1, z2, z3, y1, y2, y3],
        ]
    )


def multistart_equilibria(a, b, c, n_starts=400, seed=0, tol=1e-10, dedup_tol=1e-6) -> np.ndarray:
    """
    Equilibria found by least squares from ``n_starts`` random rotations.

    Each start is a uniformly random rotation (``Rotation.random``); the
    unknowns are the six direction cosines (a21..a33) and the residuals are
    the three torque equations (2.1) plus the three constraints (2.2), with an
    analytic Jacobian (Levenberg-Marquardt).  Converged points are
    re-orthonormalized, completed with X = Y x Z, kept if the max-norm of all
    residuals is < ``tol`` and deduplicated with max-abs tolerance
    ``dedup_tol`` on the DCM.

    Returns an (n, 3, 3) array of distinct DCMs (rows X, Y, Z in body axes),
    orthonormal with det +1.  This is a *heuristic*: it may miss solutions
    with small basins and is not reliable at degenerate (multiple-root)
    parameter values.
    """
    a, b, c = (float(Fraction(v)) for v in (a, b, c))
    starts = Rotation.random(n_starts, random_state=seed).as_matrix()

    found = []
    for r0 in starts:
        x0 = np.concatenate([r0[1], r0[2]])
        try:
            sol = least_squares(
                _fun6,
                x0,
                jac=_jac6,
                args=(a, b, c),
                method='lm',
                xtol=1e-15,
                ftol=1e-15,
                gtol=1e-15,
                max_nfev=200,
            )
        except Exception:  # pragma: no cover - defensive
            continue
        y, z = sol.x[:3], sol.x[3:]
        dcm = np.array([np.cross(y, z), y, z])
        # polar factor: nearest orthogonal matrix (removes round-off only)
        u, _, vt = np.linalg.svd(dcm)
        dcm = u @ vt
        if np.linalg.det(dcm) < 0:  # impossible for a converged point
            continue
        if np.max(np.abs(_full_residual(dcm, a, b, c))) >= tol:
            continue
        if any(np.max(np.abs(dcm - f)) < dedup_tol for f in found):
            continue
        found.append(dcm)
    if not found:
        return np.zeros((0, 3, 3))
    return dcm_key_sort(np.array(found))
