# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Damped linear stability of one chosen equilibrium each for N spacecraft at once.

The linearization of ``stability.py`` (its module docstring: the equations, the units of ω0, the
verdict rule) with a different inertia, orbital rate, damping and attitude per row, and one batched
eigen-decomposition over the (N, 6, 6) stack. Row i's eigenvalues equal those of
``assess_batch(dcm[i], damping[i], inertia=inertia[i], mean_motion=mean_motion[i])``; its verdict
is decided on the same kind of interval (``verdicts``), without the residual term (the batch
solver's equilibria are polished) and without the higher-precision escalation: an undecided row
stays undecided and is never counted as stable.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .attitude import skew
from .hurwitz import certified_codes
from .stability import DEFAULT_TOL, Verdict, VERDICT_OF_CODE
from .verdicts import (
    CODE_UNDECIDED,
    CODE_UNSTABLE,
    eigen_bounds,
    ENTRY_ROUNDING,
    EPS,
    real_part_interval,
    verdict_codes,
)
from ..errors import SolverError

#: verdict code → Verdict (``ManyStability.code``; ``verdicts``' codes)
VERDICTS = VERDICT_OF_CODE


@dataclass(frozen=True, eq=False)
class ManyStability:
    """
    Per row.

    The largest Re λ/ω0 of the damped linearization and the verdict code (0 asymptotically stable,
    1 marginal, 2 unstable, 3 undecided — rounding could decide it, never counted as stable:
    ``VERDICTS``), decided on the interval that bounds the rounding (``verdicts``).
    """

    max_real_part_normalized: np.ndarray
    code: np.ndarray

    @property
    def asymptotically_stable(self) -> np.ndarray:
        result: np.ndarray = self.code == 0
        return result

    @property
    def undecided(self) -> np.ndarray:
        result: np.ndarray = self.code == CODE_UNDECIDED
        return result

    def verdicts(self) -> list[Verdict]:
        return [VERDICTS[k] for k in self.code.tolist()]


def _rows(v: ArrayLike, n: int, shape: tuple[int, ...]) -> np.ndarray:
    out = np.broadcast_to(np.asarray(v, dtype=float), (n, *shape))
    return np.ascontiguousarray(out)


def state_matrices(
    inertia: ArrayLike,
    mean_motion: ArrayLike,
    dcm: ArrayLike,
    damping: ArrayLike | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    (A/ω0 (n, 6, 6), its entries' error bound F (n, 6, 6), finite (n,)) of ``assess_many``.

    F bounds the rounding of the entries as they are formed (``stability_error``'s bound without
    the offset term: the equilibria here come polished from the batch solver, residual a few ε),
    with Frobenius norms (each ≥ the spectral norm, so the bound holds; no SVD).  Rows whose A is
    not finite have F = ∞.
    """
    R = np.asarray(dcm, dtype=float)
    n = R.shape[0]
    J = _rows(inertia, n, (3, 3))
    J = 0.5 * (J + np.transpose(J, (0, 2, 1)))
    Jinv = np.linalg.inv(J)
    w0 = _rows(mean_motion, n, ())
    y, z = R[:, 1, :], R[:, 2, :]
    Jy, Jz = np.einsum('nij,nj->ni', J, y), np.einsum('nij,nj->ni', J, z)
    Sy, Sz, SJy, SJz = skew(np.stack((y, z, Jy, Jz)))
    A = np.empty((n, 6, 6))
    A[:, :3, :3] = -Sy
    A[:, :3, 3:] = np.eye(3)
    A_wp = Jinv @ (3.0 * ((Sz @ J - SJz) @ Sz))
    A_ww = Jinv @ (SJy - Sy @ J)
    nD: np.ndarray | float = 0.0
    with np.errstate(all='ignore'):
        nJ = np.sqrt(np.einsum('nij,nij->n', J, J))
        nJi = np.sqrt(np.einsum('nij,nij->n', Jinv, Jinv))
        if damping is not None:
            D = np.asarray(damping, dtype=float)
            D = D[:, None, None] * np.eye(3) if D.ndim == 1 else _rows(D, n, (3, 3))
            JiD = Jinv @ (D / w0[:, None, None])  # D/ω0: the damping in orbital-rate units
            A_wp = A_wp + JiD @ Sy
            A_ww = A_ww - JiD
            nD = np.sqrt(np.einsum('nij,nij->n', JiD, JiD)) * nJ
        A[:, 3:, :3] = A_wp
        A[:, 3:, 3:] = A_ww
        gamma = ENTRY_ROUNDING * EPS * (1.0 + nJ * nJi) * nJi
        F = np.zeros((n, 6, 6))
        F[:, 3:, :3] = (gamma * (12.0 * nJ + nD))[:, None, None]
        F[:, 3:, 3:] = (gamma * (2.0 * nJ + nD))[:, None, None]
        F[:, :3, :3] = ENTRY_ROUNDING * EPS
    finite = np.asarray(np.isfinite(A).all(axis=(1, 2)) & np.isfinite(F).all(axis=(1, 2)))
    F[~finite] = np.inf
    return A, F, finite


def assess_many(
    inertia: ArrayLike,
    mean_motion: ArrayLike,
    dcm: ArrayLike,
    damping: ArrayLike | None = None,
    tol: float = DEFAULT_TOL,
    real_part: bool = True,
) -> ManyStability:
    """
    Stability of the equilibrium ``dcm[i]`` of spacecraft i, for all i at once.

    ``inertia`` (N, 3, 3) kg·m² and ``dcm`` (N, 3, 3) (rows orbital X, Y, Z) in the same body
    axes; ``mean_motion`` (N,) rad/s; ``damping`` None, (N,) N·m·s (D·I) or (N, 3, 3) N·m·s in
    body axes.  The inputs are taken as valid (``uncertainty`` checks them per sample).

    ``real_part=False``: the verdicts only (``max_real_part_normalized`` NaN where not computed),
    decided by the certified Routh–Hurwitz test (``hurwitz``: no eigenvectors; compiled where
    ``kernels`` are loaded), and by the eigenvalue bounds for the rows it leaves undecided — the
    same rule, two independent proofs, so a verdict is never weaker than the eigenvalue path's.
    """
    R = np.asarray(dcm, dtype=float)
    n = R.shape[0]
    if n == 0:
        return ManyStability(np.empty(0), np.empty(0, dtype=np.int8))
    mr = np.full(n, np.nan)
    if not real_part:
        code = _compiled_codes(inertia, mean_motion, R, damping, tol)
        if code is None:
            A, F, finite = state_matrices(inertia, mean_motion, R, damping)
            code = np.full(n, CODE_UNSTABLE, dtype=np.int8)
            code[finite] = certified_codes(A[finite], F[finite], tol)
        rows = np.flatnonzero(code == CODE_UNDECIDED)
        if rows.size:  # the eigenvalue bounds for what the Hurwitz test left undecided
            sub = assess_many(
                _take(inertia, rows, n, (3, 3)),
                _take(mean_motion, rows, n, ()),
                R[rows],
                None if damping is None else _take(damping, rows, n, np.shape(damping)[1:]),
                tol,
            )
            code[rows], mr[rows] = sub.code, sub.max_real_part_normalized
        return ManyStability(mr, code)
    A, F, finite = state_matrices(inertia, mean_motion, R, damping)
    code = np.full(
        n, CODE_UNSTABLE, dtype=np.int8
    )  # an overflowing linearization is never called stable
    if finite.any():
        try:
            ev, b = eigen_bounds(A[finite], F[finite])
        except np.linalg.LinAlgError as err:
            raise SolverError(
                f'eigenvalues of the linearization did not converge: {err}'
            ) from None
        lo, hi = real_part_interval(ev, b)
        mr[finite] = ev[:, 0].real
        code[finite] = verdict_codes(lo, hi, tol)
    return ManyStability(mr, code)


def _take(v: ArrayLike, rows: np.ndarray, n: int, shape: tuple[int, ...]) -> np.ndarray:
    """Rows ``rows`` of v broadcast to (n, *shape)."""
    out: np.ndarray = _rows(v, n, shape)[rows]
    return out


def _compiled_codes(
    inertia: ArrayLike,
    mean_motion: ArrayLike,
    R: np.ndarray,
    damping: ArrayLike | None,
    tol: float,
) -> np.ndarray | None:
    """
    Return the codes of ``hurwitz`` by the compiled kernel (``state_matrices`` fused in).

    None: the kernel is not loaded for this many rows (``kernels.for_batch``): numpy runs.
    """
    from . import kernels

    n = R.shape[0]
    kern = kernels.for_batch('hurwitz', n)
    if kern is None:
        return None
    J = _rows(inertia, n, (3, 3))
    J = 0.5 * (J + np.transpose(J, (0, 2, 1)))
    Jinv = np.linalg.inv(J)
    if damping is None:
        D = np.zeros((n, 3, 3))
    else:
        d = np.asarray(damping, dtype=float)
        D = d[:, None, None] * np.eye(3) if d.ndim == 1 else _rows(d, n, (3, 3))
    out = np.empty(n, dtype=np.int8)
    kern.assess_rows(
        np.ascontiguousarray(J),
        np.ascontiguousarray(Jinv),
        _rows(mean_motion, n, ()),
        np.ascontiguousarray(R),
        np.ascontiguousarray(D),
        float(tol),
        out,
    )
    return out
