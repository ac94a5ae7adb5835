# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The damped linearization A/ω0 and its entries' error bound F, entry by entry (issue 22).

The formulas of ``stability.py`` (its module docstring: the equations, the units of ω0) as
``stability_many`` forms them for the Hurwitz verdicts, written once for a row (floats, 3×3
arrays: ``kernels._hurwitz_nb`` compiles this very code) and for columns (every number an
array over the rows: the numpy path), so that both paths do the same IEEE operations in the
same order and give the same A and F bit for bit:

    A/ω0 = [[ −[y]×,                                I              ],
            [ J⁻¹ 3 ([z]×J − [Jz]×)[z]× + D̂ [y]×,   J⁻¹([Jy]× − [y]×J) − D̂ ]],   D̂ = J⁻¹ D / ω0,

y, z the orbital Y and Z axes in body axes (rows 1, 2 of the DCM), J kg·m² (symmetrized),
J⁻¹ numpy's inverse of it (given), D N·m·s in body axes, ω0 rad/s.  F is ``stability_error``'s
bound on the rounding of the entries as they are formed (no offset term: the batch solver's
equilibria are polished), with Frobenius norms (each ≥ the spectral norm):
γ = c ε (1 + ‖J‖‖J⁻¹‖) ‖J⁻¹‖, lower left γ (12 ‖J‖ + ‖D̂‖‖J‖), lower right γ (2 ‖J‖ + ‖D̂‖‖J‖),
upper left c ε, upper right 0 (exactly I).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .verdicts import ENTRY_ROUNDING, EPS

_ENTRY = ENTRY_ROUNDING * EPS


def _skew3(S: Any, v0: Any, v1: Any, v2: Any) -> None:
    """Set S = [v]× (v × u = [v]× u)."""
    S[0, 0] = 0.0 * v0
    S[0, 1] = -v2
    S[0, 2] = v1
    S[1, 0] = v2
    S[1, 1] = 0.0 * v1
    S[1, 2] = -v0
    S[2, 0] = -v1
    S[2, 1] = v0
    S[2, 2] = 0.0 * v2


def _mm3(out: Any, X: Any, Y: Any) -> None:
    """Set out = X Y (3×3; out is neither X nor Y)."""
    for i in range(3):
        for j in range(3):
            out[i, j] = X[i, 0] * Y[0, j] + X[i, 1] * Y[1, j] + X[i, 2] * Y[2, j]


def fill_state(E: Any, F: Any, T: Any, J: Any, Ji: Any, w0: Any, R: Any, D: Any) -> None:
    """
    Set E = A/ω0 and F = its entries' bound (6×6) for one row or for columns (module docstring).

    J, Ji, R (the DCM, rows orbital X, Y, Z), D: 3×3 (or 3×3 of columns); w0 a number (or a
    column); T scratch (7, 3, 3) (or of columns).
    """
    Sy, Sz, SJy, SJz, T1, T2, W = T[0], T[1], T[2], T[3], T[4], T[5], T[6]
    y0, y1, y2 = R[1, 0], R[1, 1], R[1, 2]
    z0, z1, z2 = R[2, 0], R[2, 1], R[2, 2]
    _skew3(Sy, y0, y1, y2)
    _skew3(Sz, z0, z1, z2)
    _skew3(
        SJy,
        J[0, 0] * y0 + J[0, 1] * y1 + J[0, 2] * y2,
        J[1, 0] * y0 + J[1, 1] * y1 + J[1, 2] * y2,
        J[2, 0] * y0 + J[2, 1] * y1 + J[2, 2] * y2,
    )
    _skew3(
        SJz,
        J[0, 0] * z0 + J[0, 1] * z1 + J[0, 2] * z2,
        J[1, 0] * z0 + J[1, 1] * z1 + J[1, 2] * z2,
        J[2, 0] * z0 + J[2, 1] * z1 + J[2, 2] * z2,
    )
    # lower left, gravity gradient: J⁻¹ (3 ([z]×J − [Jz]×) [z]×)  → W
    _mm3(T1, Sz, J)
    for j in range(3):
        for k in range(3):
            T1[j, k] = T1[j, k] - SJz[j, k]
    _mm3(T2, T1, Sz)
    for j in range(3):
        for k in range(3):
            T2[j, k] = 3.0 * T2[j, k]
    _mm3(W, Ji, T2)
    # D̂ = J⁻¹ (D/ω0) → T2 (kept to the end); lower left + D̂ [y]×
    for j in range(3):
        for k in range(3):
            T1[j, k] = D[j, k] / w0
    _mm3(T2, Ji, T1)
    _mm3(T1, T2, Sy)
    for j in range(3):
        for k in range(3):
            E[3 + j, k] = W[j, k] + T1[j, k]
    # lower right: J⁻¹ ([Jy]× − [y]×J) − D̂
    _mm3(T1, Sy, J)
    for j in range(3):
        for k in range(3):
            T1[j, k] = SJy[j, k] - T1[j, k]
    _mm3(W, Ji, T1)
    nJ = 0.0 * w0
    nJi = 0.0 * w0
    nJiD = 0.0 * w0
    for j in range(3):
        for k in range(3):
            E[3 + j, 3 + k] = W[j, k] - T2[j, k]
            E[j, k] = -Sy[j, k]
            E[j, 3 + k] = 1.0 + 0.0 * w0 if j == k else 0.0 * w0
            nJ = nJ + J[j, k] * J[j, k]
            nJi = nJi + Ji[j, k] * Ji[j, k]
            nJiD = nJiD + T2[j, k] * T2[j, k]
    nJ = np.sqrt(nJ)
    nJi = np.sqrt(nJi)
    nD = np.sqrt(nJiD) * nJ
    gamma = _ENTRY * (1.0 + nJ * nJi) * nJi
    f_wp = gamma * (12.0 * nJ + nD)
    f_ww = gamma * (2.0 * nJ + nD)
    for j in range(3):
        for k in range(3):
            F[j, k] = _ENTRY + 0.0 * w0
            F[j, 3 + k] = 0.0 * w0
            F[3 + j, k] = f_wp
            F[3 + j, 3 + k] = f_ww


def state_columns(
    J: np.ndarray, Jinv: np.ndarray, w0: np.ndarray, R: np.ndarray, D: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """
    (A/ω0, F), each (6, 6, n): ``fill_state`` over columns (the numpy path).

    J (n, 3, 3) symmetrized, Jinv numpy's inverse of it, w0 (n,) rad/s, R (n, 3, 3) the DCMs,
    D (n, 3, 3) N·m·s (zeros: none).
    """
    n = len(w0)
    E, F, T = np.empty((6, 6, n)), np.empty((6, 6, n)), np.empty((7, 3, 3, n))

    def cols(M: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(np.asarray(M, dtype=float).transpose(1, 2, 0))

    with np.errstate(all='ignore'):
        fill_state(E, F, T, cols(J), cols(Jinv), np.asarray(w0, dtype=float), cols(R), cols(D))
    return E, F


__all__ = ['fill_state', 'state_columns']
