# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The reduced equilibrium system (*) of a gyrostat in principal axes, and its derivatives.

Unknowns w = (y, z) ∈ C⁶ (y the frame's rotation axis Y, z = α the tidal axis, both in
principal body axes); dimensionless parameters Â = A/s, κ = k/(q ω0 s), τ = T/(q ω0² s):

    F_i = d_i (y_j y_k − 3h z_j z_k) + y_j κ_k − y_k κ_j − τ_i   (i, j, k) cyclic,
          d = (Â3 − Â2, Â1 − Â3, Â2 − Â1);   F_4 = y·y − 1, F_5 = z·z − 1, F_6 = y·z,

which is (*) of ``direct.py`` (seed 001 (2.2)–(2.3) with a constant torque; κ = 0, h = 1 is
(2.1)+(2.2) of seed 000).  Everything here is vectorized over a stack of points (m, 6) and
works in double or extended (long double) complex precision.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

_J = np.array([1, 2, 0])
_K = np.array([2, 0, 1])


def _d(A: np.ndarray) -> np.ndarray:
    result: np.ndarray = A[..., [2, 0, 1]] - A[..., [1, 2, 0]]
    return result


@dataclass
class _Params:
    """Parameters along the arc for a stack of paths: each (m, 3) or (m,) complex."""

    d: np.ndarray
    e: np.ndarray
    kap: np.ndarray
    tau: np.ndarray


def _residual(w: np.ndarray, P: _Params) -> np.ndarray:
    """F at a stack of points w (m, 6); P's arrays (m, 3) or (1, 3) (broadcast)."""
    y, z = w[:, :3], w[:, 3:]
    yJ, yK, zJ, zK = y[:, _J], y[:, _K], z[:, _J], z[:, _K]
    F = np.empty(w.shape, dtype=np.result_type(w, P.d))
    F[:, :3] = P.d * (yJ * yK) - P.e * (zJ * zK) + yJ * P.kap[:, _K] - yK * P.kap[:, _J] - P.tau
    F[:, 3] = np.sum(y * y, axis=1) - 1.0
    F[:, 4] = np.sum(z * z, axis=1) - 1.0
    F[:, 5] = np.sum(y * z, axis=1)
    return F


def _residual_t(w: np.ndarray, dP: _Params) -> np.ndarray:
    """∂F/∂t at fixed w (the constraints do not depend on t)."""
    y, z = w[:, :3], w[:, 3:]
    Ft = np.zeros(w.shape, dtype=complex)
    Ft[:, :3] = (
        dP.d * y[:, _J] * y[:, _K]
        - dP.e * z[:, _J] * z[:, _K]
        + y[:, _J] * dP.kap[:, _K]
        - y[:, _K] * dP.kap[:, _J]
        - dP.tau
    )
    return Ft


def _term_size(w: np.ndarray, P: _Params) -> np.ndarray:
    """Per equation, the sum of the moduli of the terms of F (its rounding-error scale)."""
    y, z = np.abs(w[:, :3]), np.abs(w[:, 3:])
    yJ, yK = y[:, _J], y[:, _K]
    ak = np.abs(P.kap)
    S = np.empty(w.shape)
    S[:, :3] = (
        np.abs(P.d) * (yJ * yK)
        + np.abs(P.e) * (z[:, _J] * z[:, _K])
        + yJ * ak[:, _K]
        + yK * ak[:, _J]
        + np.abs(P.tau)
    )
    S[:, 3] = np.sum(y * y, axis=1) + 1.0
    S[:, 4] = np.sum(z * z, axis=1) + 1.0
    S[:, 5] = np.sum(y * z, axis=1)
    return S


def _jacobian(w: np.ndarray, P: _Params) -> np.ndarray:
    m = w.shape[0]
    y, z = w[:, :3], w[:, 3:]
    Jm = np.zeros((m, 6, 6), dtype=np.result_type(w, P.d))
    r = np.arange(3)
    Jm[:, r, _J] = P.d * y[:, _K] + P.kap[:, _K]
    Jm[:, r, _K] = P.d * y[:, _J] - P.kap[:, _J]
    Jm[:, r, 3 + _J] = -P.e * z[:, _K]
    Jm[:, r, 3 + _K] = -P.e * z[:, _J]
    Jm[:, 3, :3] = 2.0 * y
    Jm[:, 4, 3:] = 2.0 * z
    Jm[:, 5, :3] = z
    Jm[:, 5, 3:] = y
    return Jm


_LD = np.clongdouble
_EPS_LD = float(np.finfo(np.longdouble).eps)


def _params_ld(A: ArrayLike, h: float, kap: ArrayLike, tau: ArrayLike) -> _Params:
    """Target parameters in long double (the same floats A, h, κ, τ, rounded less)."""
    A = np.asarray(A, dtype=np.longdouble)[None, :]
    d = _d(A)
    e = 3 * np.longdouble(h) * d
    return _Params(
        d.astype(_LD),
        e.astype(_LD),
        np.asarray(kap, dtype=np.longdouble)[None, :].astype(_LD),
        np.asarray(tau, dtype=np.longdouble)[None, :].astype(_LD),
    )


def _hessian_rows(P: _Params) -> np.ndarray:
    """M (6, 36): row i = vec of the Hessian of f_i (constant: f is quadratic)."""
    H = np.zeros((6, 6, 6), dtype=complex)
    i = np.arange(3)
    H[i, _J, _K] = H[i, _K, _J] = P.d[0]
    H[i, 3 + _J, 3 + _K] = H[i, 3 + _K, 3 + _J] = -P.e[0]
    H[3, i, i] = 2.0
    H[4, 3 + i, 3 + i] = 2.0
    H[5, i, 3 + i] = H[5, 3 + i, i] = 1.0
    return H.reshape(6, 36)


def _rep(P: _Params, m: int) -> _Params:
    return _Params(*(np.repeat(v, m, axis=0) for v in (P.d, P.e, P.kap, P.tau)))


def _params_at(A: ArrayLike, h: float, kap: ArrayLike, tau: ArrayLike) -> _Params:
    A = np.asarray(A)[None, :]
    d = _d(A)
    return _Params(d, 3.0 * float(h) * d, np.asarray(kap)[None, :], np.asarray(tau)[None, :])
