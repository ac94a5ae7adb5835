# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
numba kernels of ``hurwitz`` and ``linearization_rows`` (import through ``kernels.load``).

The very functions of those modules — one source for both paths — compiled for one row at a
time: each is re-bound to globals in which its callees are the compiled ones (numba resolves a
callee by its global name when it compiles), then jitted.  No fastmath (the error bounds need
IEEE arithmetic as written; numba contracts nothing into FMAs without it), numpy's error model
(a division by zero gives inf/NaN, as in numpy, and the row is then undecided): the compiled
codes equal numpy's bit for bit (the tests compare A, F and the codes).

numba's cache checks only the file a function is written in, but the code compiled here comes
from ``hurwitz.py``, ``linearization_rows.py`` and ``verdicts.py`` too (``DEPENDS``):
``kernels.load`` keys every cache index on a hash of that code as loaded (``kernels._fresh``).
"""

from __future__ import annotations

import types
from typing import Any

import numba as nb
import numpy as np

from .. import hurwitz as _h
from .. import linearization_rows as _lr

_OPTIONS: dict[str, Any] = {'cache': True, 'nogil': True, 'error_model': 'numpy'}
_JIT: dict[str, Any] = {}


#: the core modules whose code or constants are compiled here (``kernels._fresh``)
DEPENDS = ('hurwitz', 'linearization_rows', 'verdicts')


def _compiled(module: types.ModuleType, name: str) -> Any:
    """``module.<name>`` jitted, its globals' functions replaced by their jitted forms."""
    fn = getattr(module, name)
    g = dict(fn.__globals__)
    g.update(_JIT)
    bound = types.FunctionType(fn.__code__, g, fn.__name__, fn.__defaults__, fn.__closure__)
    bound.__qualname__ = f'{module.__name__.rsplit(".", 1)[-1]}_{fn.__qualname__}'
    _JIT[name] = nb.njit(**_OPTIONS)(bound)
    return _JIT[name]


# callees first
for _name in ('_qq', '_minor', '_q4q2', 'charpoly', 'shifted', 'hurwitz', '_radius', '_radii'):
    _compiled(_h, _name)
for _name in ('_abs_plus', '_bounds', '_coef', '_coefs', '_intervals', '_side', 'entry'):
    _compiled(_h, _name)
_codes = _compiled(_h, 'codes')
_entry = _JIT['entry']
_compiled(_lr, '_skew3')
_compiled(_lr, '_mm3')
_fill_state = _compiled(_lr, 'fill_state')


@nb.njit(**_OPTIONS)
def _row_codes(E, F, E2, Ea, Eh, tol):  # pragma: no cover - compiled
    """``hurwitz.column_codes`` of one row E, F (6, 6); E2, Ea, Eh scratch (6, 6)."""
    ok = True
    for j in range(6):
        for k in range(6):
            e2, a, h, inside = _entry(E[j, k], F[j, k])
            E2[j, k], Ea[j, k], Eh[j, k] = e2, a, h
            ok = ok and inside
            identity = 1.0 if j + 3 == k else 0.0
            if j < 3 and k >= 3 and not (E[j, k] == identity and F[j, k] == 0.0):
                ok = False
    return _codes(E2, Ea, Eh, tol) if ok else 3


@nb.njit(**_OPTIONS)
def codes_rows(A, F, tol, out):  # pragma: no cover - compiled
    """out[i] = ``hurwitz.certified_codes`` of row i of A (n, 6, 6) with its bound F (n, 6, 6)."""
    E2, Ea, Eh = np.empty((6, 6)), np.empty((6, 6)), np.empty((6, 6))
    for i in range(A.shape[0]):
        out[i] = _row_codes(A[i], F[i], E2, Ea, Eh, tol)


@nb.njit(**_OPTIONS)
def assess_rows(J, Jinv, w0, R, D, tol, out):  # pragma: no cover - compiled
    """
    out[i]: ``stability_many.hurwitz_codes`` of row i, state matrix built in place.

    J (n, 3, 3) symmetrized, Jinv numpy's inverse of it, w0 (n,), R (n, 3, 3) the DCMs, D
    (n, 3, 3) the damping (zeros: none): ``linearization_rows.fill_state`` per row, then the codes.
    """
    E, F = np.empty((6, 6)), np.empty((6, 6))
    E2, Ea, Eh = np.empty((6, 6)), np.empty((6, 6)), np.empty((6, 6))
    T = np.empty((7, 3, 3))
    for i in range(R.shape[0]):
        _fill_state(E, F, T, J[i], Jinv[i], w0[i], R[i], D[i])
        out[i] = _row_codes(E, F, E2, Ea, Eh, tol)


def state_rows(J, Jinv, w0, R, D):
    """(A/ω0, F) (n, 6, 6) by the compiled ``fill_state`` (for the tests: bit for bit numpy's)."""
    return _state_rows(
        np.ascontiguousarray(J),
        np.ascontiguousarray(Jinv),
        np.ascontiguousarray(w0),
        np.ascontiguousarray(R),
        np.ascontiguousarray(D),
    )


@nb.njit(**_OPTIONS)
def _state_rows(J, Jinv, w0, R, D):  # pragma: no cover - compiled
    n = R.shape[0]
    A, F = np.empty((n, 6, 6)), np.empty((n, 6, 6))
    T = np.empty((7, 3, 3))
    for i in range(n):
        _fill_state(A[i], F[i], T, J[i], Jinv[i], w0[i], R[i], D[i])
    return A, F


def warm() -> None:
    """Run the kernels once (compiles, or loads the cache)."""
    A = np.zeros((2, 6, 6))
    A[:, :3, 3:] = np.eye(3)
    A[:, 3:, 3:] = -np.eye(3)
    A[:, 3:, :3] = -np.eye(3)
    codes_rows(A, np.zeros_like(A), 1e-9, np.empty(2, dtype=np.int8))
    J = np.broadcast_to(np.diag([3.0, 2.0, 1.0]), (2, 3, 3)).copy()
    R = np.broadcast_to(np.eye(3), (2, 3, 3)).copy()
    assess_rows(J, np.linalg.inv(J), np.ones(2), R, 0.1 * R, 1e-9, np.empty(2, dtype=np.int8))
