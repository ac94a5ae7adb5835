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
from .hurwitz import check_tol, column_codes
from .linearization_rows import state_columns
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


def _damping_rows(damping: ArrayLike | None, n: int) -> np.ndarray | None:
    """None, or the damping as (n, 3, 3) N·m·s: a number or (n,) is D·I, (3, 3) or (n, 3, 3)."""
    if damping is None:
        return None
    D = np.asarray(damping, dtype=float)
    if D.ndim <= 1:
        return np.ascontiguousarray(np.broadcast_to(D, (n,))[:, None, None] * np.eye(3))
    return _rows(D, n, (3, 3))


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

    ``inertia`` (N, 3, 3) or (3, 3) kg·m² and ``dcm`` (N, 3, 3) (rows orbital X, Y, Z) in the same
    body axes; ``mean_motion`` (N,) or a number, rad/s; ``damping`` None, a number or (N,) N·m·s
    (D·I), or (3, 3) or (N, 3, 3) N·m·s in body axes.  The inputs are taken as valid
    (``uncertainty`` checks them per sample).

    ``real_part=False``: the verdicts only (``max_real_part_normalized`` NaN where not computed),
    decided by the certified Routh–Hurwitz test (``hurwitz``: no eigenvectors; compiled where
    ``kernels`` are loaded, the same codes), and by the eigenvalue bounds for the rows it leaves
    undecided — the same rule, two independent proofs, so a verdict is never weaker than the
    eigenvalue path's.
    """
    tol = check_tol(tol)
    R = np.asarray(dcm, dtype=float)
    n = R.shape[0]
    if n == 0:
        return ManyStability(np.empty(0), np.empty(0, dtype=np.int8))
    J = _rows(inertia, n, (3, 3))
    w0 = _rows(mean_motion, n, ())
    D = _damping_rows(damping, n)
    if real_part:
        return _eigenvalue_verdicts(J, w0, R, D, tol)
    code = hurwitz_codes(J, w0, R, D, tol)
    mr = np.full(n, np.nan)
    rows = np.flatnonzero(code == CODE_UNDECIDED)
    if rows.size:  # the eigenvalue bounds for what the Hurwitz test left undecided
        sub = _eigenvalue_verdicts(J[rows], w0[rows], R[rows], None if D is None else D[rows], tol)
        code[rows], mr[rows] = sub.code, sub.max_real_part_normalized
    return ManyStability(mr, code)


def hurwitz_codes(
    J: np.ndarray, w0: np.ndarray, R: np.ndarray, D: np.ndarray | None, tol: float
) -> np.ndarray:
    """
    Return the Hurwitz codes (n,) int8 of ``assess_many``'s rows.

    J (n, 3, 3), w0 (n,), R (n, 3, 3), D (n, 3, 3) or None.

    The state matrices by ``linearization_rows`` and the verdicts by ``hurwitz``: in numpy, or
    by the compiled kernel (the same code) when ``kernels`` has it loaded for this many rows.
    """
    from . import kernels

    t = check_tol(tol)
    Js, Jinv, w, Rc, Dz = hurwitz_inputs(J, w0, R, D)
    kern = kernels.for_batch('hurwitz', len(Rc))
    if kern is None:
        E, F = state_columns(Js, Jinv, w, Rc, Dz)
        return column_codes(E, F, t)
    out = np.empty(len(Rc), dtype=np.int8)
    kern.assess_rows(Js, Jinv, w, Rc, Dz, t, out)
    return out


def hurwitz_inputs(
    inertia: ArrayLike, mean_motion: ArrayLike, dcm: ArrayLike, damping: ArrayLike | None
) -> tuple[np.ndarray, ...]:
    """
    Return (J, J⁻¹, ω0, R, D) as ``linearization_rows`` takes them, each C-contiguous.

    J symmetrized (n, 3, 3), J⁻¹ numpy's inverse of it, ω0 (n,), R (n, 3, 3), D (n, 3, 3)
    (zeros: none), from ``assess_many``'s shapes.
    """
    R = np.ascontiguousarray(dcm, dtype=float)
    n = len(R)
    J = _rows(inertia, n, (3, 3))
    Js = np.ascontiguousarray(0.5 * (J + np.transpose(J, (0, 2, 1))))
    D = _damping_rows(damping, n)
    Dz = np.zeros((n, 3, 3)) if D is None else D
    return Js, np.ascontiguousarray(np.linalg.inv(Js)), _rows(mean_motion, n, ()), R, Dz


@np.errstate(all='ignore')  # an overflowing row is called unstable below, not warned
def _eigenvalue_verdicts(
    J: np.ndarray, w0: np.ndarray, R: np.ndarray, D: np.ndarray | None, tol: float
) -> ManyStability:
    """Return the eigenvalue-bound verdicts (``verdicts.eigen_bounds``) of these rows."""
    n = R.shape[0]
    J = 0.5 * (J + np.transpose(J, (0, 2, 1)))
    Jinv = np.linalg.inv(J)
    y, z = R[:, 1, :], R[:, 2, :]
    Jy, Jz = np.einsum('nij,nj->ni', J, y), np.einsum('nij,nj->ni', J, z)
    Sy, Sz, SJy, SJz = skew(np.stack((y, z, Jy, Jz)))
    A = np.empty((n, 6, 6))
    A[:, :3, :3] = -Sy
    A[:, :3, 3:] = np.eye(3)
    A_wp = Jinv @ (3.0 * ((Sz @ J - SJz) @ Sz))
    A_ww = Jinv @ (SJy - Sy @ J)
    if D is not None:
        JiD = Jinv @ (D / w0[:, None, None])  # D/ω0: the damping in orbital-rate units
        A_wp = A_wp + JiD @ Sy
        A_ww = A_ww - JiD
    A[:, 3:, :3] = A_wp
    A[:, 3:, 3:] = A_ww
    finite = np.isfinite(A).all(axis=(1, 2))
    mr = np.full(n, np.nan)
    code = np.full(
        n, CODE_UNSTABLE, dtype=np.int8
    )  # an overflowing linearization is never called stable
    if finite.any():
        # the entries' rounding per row (stability_error's bound without the offset term: the
        # equilibria here come polished from the batch solver, residual a few ε)
        Jf, Jif = J[finite], Jinv[finite]
        nJ = np.linalg.norm(Jf, 2, axis=(1, 2))
        nJi = np.linalg.norm(Jif, 2, axis=(1, 2))
        nD = 0.0 if D is None else np.linalg.norm(JiD[finite], 2, axis=(1, 2)) * nJ
        gamma = ENTRY_ROUNDING * EPS * (1.0 + nJ * nJi) * nJi
        F = np.zeros((int(finite.sum()), 6, 6))
        F[:, 3:, :3] = (gamma * (12.0 * nJ + nD))[:, None, None]
        F[:, 3:, 3:] = (gamma * (2.0 * nJ + nD))[:, None, None]
        F[:, :3, :3] = ENTRY_ROUNDING * EPS
        try:
            ev, b = eigen_bounds(A[finite], F)
        except np.linalg.LinAlgError as err:
            raise SolverError(
                f'eigenvalues of the linearization did not converge: {err}'
            ) from None
        lo, hi = real_part_interval(ev, b)
        mr[finite] = ev[:, 0].real
        code[finite] = verdict_codes(lo, hi, tol)
    return ManyStability(mr, code)
