# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The characteristic polynomial of the linearization's stacks (``stability.py``'s helpers).

Also the search for the matrices that mirror pairs share.
"""

from __future__ import annotations

import numpy as np


def _charpoly_fast(A: np.ndarray) -> np.ndarray:
    """
    Monic characteristic polynomial a0..a6 of a stack (n, 6, 6) from power sums.

    p_k = tr(A^k), k ≤ 6, from A, A², A³ only (tr A⁴ = Σ A²∘A²ᵀ, ...), then Newton's
    identities k a_k = −Σ_{i=1..k} a_{k−i} p_i.  Agrees with Faddeev–LeVerrier and
    numpy.poly to ~1e-14 for the O(1) matrices used here (A/ω0).
    """
    n = A.shape[0]
    A2 = A @ A
    A3 = A2 @ A
    p1, p2, p3 = np.einsum('nii->n', np.concatenate((A, A2, A3))).reshape(3, n)
    p4, p5, p6 = np.einsum(
        'nij,nji->n', np.concatenate((A2, A2, A3)), np.concatenate((A2, A3, A3))
    ).reshape(3, n)
    a1 = -p1
    a2 = -(a1 * p1 + p2) * 0.5
    a3 = -(a2 * p1 + a1 * p2 + p3) / 3.0
    a4 = -(a3 * p1 + a2 * p2 + a1 * p3 + p4) * 0.25
    a5 = -(a4 * p1 + a3 * p2 + a2 * p3 + a1 * p4 + p5) * 0.2
    a6 = -(a5 * p1 + a4 * p2 + a3 * p3 + a2 * p4 + a1 * p5 + p6) / 6.0
    return np.stack((np.ones(n), a1, a2, a3, a4, a5, a6), axis=1)


def _charpoly(M: np.ndarray) -> np.ndarray:
    """
    Return the monic characteristic polynomial (n, 7) of a stack (n, 6, 6).

    Faddeev–LeVerrier: the reference (``_charpoly_fast`` is checked against it).
    """
    n, m = M.shape[0], M.shape[1]
    coeffs = np.empty((n, m + 1))
    coeffs[:, 0] = 1.0
    eye = np.eye(m)
    Mk = np.zeros_like(M)
    for k in range(1, m + 1):
        Mk = M @ Mk + coeffs[:, k - 1, None, None] * eye
        coeffs[:, k] = -np.trace(M @ Mk, axis1=1, axis2=2) / k
    return coeffs


_KEY = np.array(
    [
        0.7548776662466927,
        0.5698402909980532,
        0.3114287634212547,
        0.4301597090019468,
        0.2451223337533073,
        0.1294867652410985,
    ]
)


def _pair_representatives(R: np.ndarray) -> np.ndarray:
    """
    rep[i] = the first j with (y_j, z_j) = (y_i, ±z_i) exactly (bitwise), else i.

    Attitudes related by the half-turn about the orbit normal, (X, Y, Z) → (−X, Y, −Z),
    have the same state matrix (A depends on z only through products z·z), damped or not;
    the solver emits both members of each pair, so eigvals runs on half the stack.
    Candidates are found by a scalar key and then verified entry by entry.
    """
    n = R.shape[0]
    idx = np.arange(n)
    y = R[:, 1, :]
    z = R[:, 2, :]
    zn = z * np.sign(z[idx, np.abs(z).argmax(axis=1)])[:, None]  # sign-normalized: ±z → same
    keyed = np.concatenate((y, zn), axis=1)
    key = keyed @ _KEY
    rep = (key[:, None] == key[None, :]).argmax(axis=0)
    ok = (keyed[rep] == keyed).all(axis=1)
    rep = np.where(ok, rep, idx)
    return np.where(ok[rep], rep[rep], rep)
