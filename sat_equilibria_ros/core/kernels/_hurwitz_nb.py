# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
numba kernel of ``hurwitz.codes`` (import through ``kernels.load('hurwitz')``, never directly).

The very functions of ``hurwitz`` — one source for both paths — compiled for one row at a time:
each is re-bound to globals in which its callees are the compiled ones (numba resolves a
callee by its global name when it compiles), then jitted.  No fastmath: the error bounds need
IEEE arithmetic as written.
"""

from __future__ import annotations

import types
from typing import Any

import numba as nb
import numpy as np

from .. import hurwitz as _h
from ..verdicts import ENTRY_ROUNDING, EPS

_ENTRY = ENTRY_ROUNDING * EPS

_JIT: dict[str, Any] = {}


def _compiled(name: str) -> Any:
    """``hurwitz.<name>`` jitted, its globals' functions replaced by their jitted forms."""
    fn = getattr(_h, name)
    g = dict(fn.__globals__)
    g.update(_JIT)
    bound = types.FunctionType(fn.__code__, g, fn.__name__, fn.__defaults__, fn.__closure__)
    bound.__qualname__ = f'hurwitz_{fn.__qualname__}'
    _JIT[name] = nb.njit(cache=True, nogil=True)(bound)
    return _JIT[name]


# callees first
_CALLEES = ('_qq', '_minor', '_q4q2', 'charpoly', 'shifted', 'hurwitz', '_radius', '_radii')
for _name in (*_CALLEES, '_abs_plus', '_side'):
    _compiled(_name)
_codes = _compiled('codes')


@nb.njit(cache=True, nogil=True)
def codes_rows(A, F, tol, out):  # pragma: no cover - compiled
    """out[i] = ``hurwitz.codes`` of row i of A (n, 6, 6) with its bound F (n, 6, 6)."""
    Ea = np.empty((6, 6))
    Eh = np.empty((6, 6))
    for i in range(A.shape[0]):
        for j in range(6):
            for k in range(6):
                Ea[j, k] = abs(A[i, j, k])
                Eh[j, k] = Ea[j, k] + F[i, j, k]
        out[i] = _codes(A[i], Ea, Eh, tol)


@nb.njit(cache=True, nogil=True)
def _skew_into(S, v0, v1, v2):  # pragma: no cover - compiled
    S[0, 0], S[0, 1], S[0, 2] = 0.0, -v2, v1
    S[1, 0], S[1, 1], S[1, 2] = v2, 0.0, -v0
    S[2, 0], S[2, 1], S[2, 2] = -v1, v0, 0.0


@nb.njit(cache=True, nogil=True)
def _mm(out, X, Y):  # pragma: no cover - compiled
    """Set out = X Y (3×3)."""
    for i in range(3):
        for j in range(3):
            out[i, j] = X[i, 0] * Y[0, j] + X[i, 1] * Y[1, j] + X[i, 2] * Y[2, j]


@nb.njit(cache=True, nogil=True)
def assess_rows(J, Jinv, w0, R, D, tol, out):  # pragma: no cover - compiled
    """
    out[i]: the verdict code of ``stability_many.state_matrices`` row i by ``hurwitz.codes``.

    J (n, 3, 3) symmetrized, Jinv its inverse (numpy's), w0 (n,), R (n, 3, 3) the DCMs, D
    (n, 3, 3) the damping (zeros: none).  The same formulas as ``state_matrices``, per row
    without temporaries; a non-finite A or F gives 2 (unstable), as there.
    """
    A = np.empty((6, 6))
    F = np.zeros((6, 6))
    Ea = np.empty((6, 6))
    Eh = np.empty((6, 6))
    Sy, Sz, SJy, SJz = np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3))
    T1, T2, JiD = np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3))
    W = np.empty((3, 3))
    for i in range(R.shape[0]):
        Ji, Jn = Jinv[i], J[i]
        y0, y1, y2 = R[i, 1, 0], R[i, 1, 1], R[i, 1, 2]
        z0, z1, z2 = R[i, 2, 0], R[i, 2, 1], R[i, 2, 2]
        _skew_into(Sy, y0, y1, y2)
        _skew_into(Sz, z0, z1, z2)
        _skew_into(
            SJy,
            Jn[0, 0] * y0 + Jn[0, 1] * y1 + Jn[0, 2] * y2,
            Jn[1, 0] * y0 + Jn[1, 1] * y1 + Jn[1, 2] * y2,
            Jn[2, 0] * y0 + Jn[2, 1] * y1 + Jn[2, 2] * y2,
        )
        _skew_into(
            SJz,
            Jn[0, 0] * z0 + Jn[0, 1] * z1 + Jn[0, 2] * z2,
            Jn[1, 0] * z0 + Jn[1, 1] * z1 + Jn[1, 2] * z2,
            Jn[2, 0] * z0 + Jn[2, 1] * z1 + Jn[2, 2] * z2,
        )
        # A_wp = J⁻¹ (3 (Sz J − SJz) Sz) + JiD Sy,  A_ww = J⁻¹ (SJy − Sy J) − JiD
        _mm(T1, Sz, Jn)
        for j in range(3):
            for k in range(3):
                T1[j, k] = T1[j, k] - SJz[j, k]
        _mm(T2, T1, Sz)
        for j in range(3):
            for k in range(3):
                T2[j, k] = 3.0 * T2[j, k]
        _mm(W, Ji, T2)
        for j in range(3):
            for k in range(3):
                T1[j, k] = D[i, j, k] / w0[i]
        _mm(JiD, Ji, T1)
        _mm(T1, JiD, Sy)
        for j in range(3):
            for k in range(3):
                A[3 + j, k] = W[j, k] + T1[j, k]
        _mm(T1, Sy, Jn)
        for j in range(3):
            for k in range(3):
                T2[j, k] = SJy[j, k] - T1[j, k]
        _mm(W, Ji, T2)
        nJ, nJi, nJiD = 0.0, 0.0, 0.0
        for j in range(3):
            for k in range(3):
                A[3 + j, 3 + k] = W[j, k] - JiD[j, k]
                A[j, k] = -Sy[j, k]
                A[j, 3 + k] = 1.0 if j == k else 0.0
                nJ += Jn[j, k] * Jn[j, k]
                nJi += Ji[j, k] * Ji[j, k]
                nJiD += JiD[j, k] * JiD[j, k]
        nJ, nJi = np.sqrt(nJ), np.sqrt(nJi)
        nD = np.sqrt(nJiD) * nJ
        gamma = _ENTRY * (1.0 + nJ * nJi) * nJi
        f_wp = gamma * (12.0 * nJ + nD)
        f_ww = gamma * (2.0 * nJ + nD)
        finite = True
        for j in range(3):
            for k in range(3):
                F[j, k] = _ENTRY
                F[3 + j, k] = f_wp
                F[3 + j, 3 + k] = f_ww
        for j in range(6):
            for k in range(6):
                if not (np.isfinite(A[j, k]) and np.isfinite(F[j, k])):
                    finite = False
                Ea[j, k] = abs(A[j, k])
                Eh[j, k] = Ea[j, k] + F[j, k]
        out[i] = _codes(A, Ea, Eh, tol) if finite else 2


def warm() -> None:
    """Run the kernel once (compiles, or loads the cache)."""
    A = np.zeros((2, 6, 6))
    A[:, :3, 3:] = np.eye(3)
    A[:, 3:, 3:] = -np.eye(3)
    A[:, 3:, :3] = -np.eye(3)
    codes_rows(A, np.zeros_like(A), 1e-9, np.empty(2, dtype=np.int8))
    J = np.broadcast_to(np.diag([3.0, 2.0, 1.0]), (2, 3, 3)).copy()
    R = np.broadcast_to(np.eye(3), (2, 3, 3)).copy()
    assess_rows(J, np.linalg.inv(J), np.ones(2), R, 0.1 * R, 1e-9, np.empty(2, dtype=np.int8))
