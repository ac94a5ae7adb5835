# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Stability verdicts that carry their error bound (issue 17): rounding never decides one.

A verdict compares the largest real part of the linearization's eigenvalues with the band
±tol (units of ω0, ``stability.DEFAULT_TOL``).  The eigenvalues computed in double precision
are the exact eigenvalues of a nearby matrix A + E, where E collects

* the eigensolver's backward error: LAPACK's QR algorithm is backward stable,
  ‖E‖ ≤ p(n) ε ‖B‖ for the balanced matrix B = D⁻¹ A D it works on (LAPACK Users' Guide
  §4.8; ``EIG_BACKWARD`` is p(n) for n = 6, generously);
* the rounding of the matrix entries as they are formed (``entry_error``: an element-wise
  bound from the caller);
* the equilibrium's own error: the attitude satisfies the torque balance only to its
  residual r, so it lies δφ ≲ |r| / σ_min(K) from the true one (K the stiffness of the
  balance), and A moves with it (an element-wise bound from the caller).

To first order an eigenvalue λ_i moves by at most κ_i ‖E‖₂ (κ_i = ‖x_i‖ ‖y_i‖ / |y_iᴴ x_i|,
x, y its right and left eigenvectors; LAPACK's ``EPS·ABNRM/RCONDE`` for ``geevx``).  The
largest real part then lies in [lo, hi] = [max_i (Re λ_i − b_i), max_i (Re λ_i + b_i)], and
the verdict is

* ``unstable``  if lo > tol,
* ``asymptotically_stable`` if hi < −tol,
* ``marginal``  if −tol ≤ lo and hi ≤ tol (certainly inside the band),
* ``undecided`` otherwise: the interval straddles an edge of the band — rounding could
  decide it, so no verdict is given (never a target; ``stability_mp`` may decide it in
  higher precision).

A nearly defective eigenvalue has a huge κ_i: its bound is then large and the verdict
undecided, as it should be (a fold equilibrium's double zero eigenvalue is one).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

EPS = float(np.finfo(float).eps)
#: p(n) of the eigensolver's backward error ‖E‖_F ≤ p(n) ε ‖B‖_F for n = 6 (LAPACK quotes
#: a "modest function of n"; 10·n covers the Hessenberg reduction and the QR sweeps).
EIG_BACKWARD = 60.0
#: The same constant for the entries as they are formed (products and sums of a few terms).
ENTRY_ROUNDING = 16.0
#: Sweeps of the balancing (each scales by powers of two only: exact, so the bound holds after
#: any number; a few sweeps take the 1e8-scaled gyrostat matrices to within a factor ~2 of
#: gebal's norm, more only cost time)
BALANCE_SWEEPS = 4


def balance(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """
    Diagonal balancing of a stack (n, m, m).

    B = D⁻¹ A D with D = diag(d) powers of two, so that each row and column have similar norms
    (LAPACK ``gebal``'s scaling step, the Parlett–Reinsch iteration, vectorized over the stack and
    over the indices — all indices updated at once, each only where it reduces its row and column
    norm by 5 %, as gebal tests; ``scipy.linalg.matrix_balance`` does one matrix per call). Exact
    (powers of two): the bounds stay valid however well it balances.  Returns (B, d).
    """
    B = np.array(A, dtype=float, copy=True)
    n, m = B.shape[0], B.shape[1]
    d = np.ones((n, m))
    off = 1.0 - np.eye(m)
    for _ in range(BALANCE_SWEEPS):
        B2 = B * B * off
        c = np.sqrt(B2.sum(axis=1))  # column norms without the diagonal, (n, m)
        r = np.sqrt(B2.sum(axis=2))  # row norms
        ok = (c > 0) & (r > 0) & np.isfinite(c) & np.isfinite(r)
        with np.errstate(divide='ignore', invalid='ignore'):
            e = np.where(
                ok, np.round(0.5 * np.log2(np.where(ok, r, 1.0) / np.where(ok, c, 1.0))), 0.0
            )
        f = np.exp2(e)
        gain = ok & (e != 0) & (c * f + r / f < 0.95 * (c + r))
        if not gain.any():
            break
        f = np.where(gain, f, 1.0)
        B *= f[:, None, :] / f[:, :, None]  # column j times f_j, row i over f_i
        d *= f
    return B, d


def eigen_bounds(
    A: np.ndarray, entry_error: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """
    Return the eigenvalues of a stack (n, m, m) by decreasing real part, with error bounds.

    For each eigenvalue a first-order bound on its error (module docstring):
    b_i = κ_i (‖D⁻¹ F D‖_F + p ε ‖B‖_F), F the caller's element-wise bound on the error of A's
    entries (None: exact entries).  A matrix whose eigenvectors cannot be inverted (defective
    to working precision) gets infinite bounds.  Returns (eigenvalues (n, m) complex,
    bounds (n, m) ≥ 0).
    """
    A = np.asarray(A, dtype=float)
    B, d = balance(A)
    size = EIG_BACKWARD * EPS * np.sqrt(np.sum(B * B, axis=(1, 2)))
    if entry_error is not None:
        F = np.broadcast_to(np.asarray(entry_error, dtype=float), A.shape)
        scaled = F * d[:, None, :] / d[:, :, None]  # |D⁻¹ F D|_ij = F_ij d_j / d_i
        size = size + np.sqrt(np.sum(scaled * scaled, axis=(1, 2)))
    ev, V = np.linalg.eig(B)
    kappa = np.full(ev.shape, np.inf)
    with np.errstate(all='ignore'):
        try:
            W = np.linalg.inv(V)  # rows: left eigenvectors with y_iᴴ x_i = 1
        except np.linalg.LinAlgError:  # some V exactly singular: those rows get κ = ∞ below
            W = np.linalg.pinv(V)
        k = np.linalg.norm(V, axis=1) * np.linalg.norm(W, axis=2)  # ‖x_i‖ ‖y_i‖ / |y_iᴴ x_i|
        # the inverse of a numerically singular V is not one: check W V = I
        good = np.abs(np.einsum('nij,njk->nik', W, V) - np.eye(A.shape[1])).max(axis=(1, 2)) < 1e-6
    kappa[good] = k[good]
    bound = kappa * size[:, None]
    bound[~np.isfinite(bound)] = np.inf
    order = np.argsort(-ev.real, axis=1, kind='stable')
    rows = np.arange(len(ev))[:, None]
    return ev[rows, order], bound[rows, order]


def real_part_interval(
    eigenvalues: np.ndarray, bounds: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) of the largest real part per row: max (Re λ − b), max (Re λ + b)."""
    re = np.asarray(eigenvalues).real
    if re.shape[-1] == 0:
        return np.full(re.shape[:-1], -np.inf), np.full(re.shape[:-1], -np.inf)
    with np.errstate(invalid='ignore'):
        return (re - bounds).max(axis=-1), (re + bounds).max(axis=-1)


#: verdict codes of the array form (``stability_many``): 0 asymptotically stable, 1 marginal,
#: 2 unstable, 3 undecided
CODE_STABLE, CODE_MARGINAL, CODE_UNSTABLE, CODE_UNDECIDED = 0, 1, 2, 3


def verdict_codes(lo: np.ndarray, hi: np.ndarray, tol: float) -> np.ndarray:
    """Return the rule of the module docstring on intervals [lo, hi] of the largest real part."""
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    code = np.full(lo.shape, CODE_UNDECIDED, dtype=np.int8)
    code[(lo >= -tol) & (hi <= tol)] = CODE_MARGINAL
    code[hi < -tol] = CODE_STABLE
    code[lo > tol] = CODE_UNSTABLE
    code[np.isnan(lo) | np.isnan(hi)] = CODE_UNDECIDED
    return code


def join_mirrors(
    lo: np.ndarray, hi: np.ndarray, partner: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """
    Merge the intervals of mirror partners into one.

    Mirror partners have the same true state matrix (the half-turn about the orbit normal,
    ``stability._pair_representatives``): the true value lies in both intervals, so in their
    intersection; where they do not meet (a bound was too small) the union is taken.
    ``partner[i]`` = i's partner or i.  Both members then get one verdict.
    """
    lo2, hi2 = lo[partner], hi[partner]
    ilo, ihi = np.maximum(lo, lo2), np.minimum(hi, hi2)
    meet = ilo <= ihi
    return np.where(meet, ilo, np.minimum(lo, lo2)), np.where(meet, ihi, np.maximum(hi, hi2))


def mirror_partners(dcm: np.ndarray, atol: float = 1e-7) -> np.ndarray:
    """
    Find each equilibrium's mirror partner.

    partner[i] = j ≠ i with (y_j, z_j) ≈ (y_i, −z_i) (rows 1 and 2 of the DCMs, to
    ``atol``), else i.  O(n²) on the few equilibria of one solve.
    """
    R = np.asarray(dcm, dtype=float).reshape(-1, 3, 3)
    n = len(R)
    partner = np.arange(n)
    if n < 2:
        return partner
    y, z = R[:, 1], R[:, 2]
    dy = np.abs(y[:, None, :] - y[None, :, :]).max(axis=2)
    dz = np.abs(z[:, None, :] + z[None, :, :]).max(axis=2)
    close = (dy <= atol) & (dz <= atol)
    np.fill_diagonal(close, False)
    has = close.any(axis=1)
    partner[has] = close[has].argmax(axis=1)
    # keep only mutual pairs
    mutual = partner[partner] == np.arange(n)
    partner[~mutual] = np.arange(n)[~mutual]
    return partner


def decide(
    A: np.ndarray,
    entry_error: np.ndarray | None,
    partner: np.ndarray,
    tol: float,
    escalate: Callable[[int], tuple[float, float] | None] | None = None,
    budget: int = 0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """
    Return the verdict codes of a stack of state matrices A/ω0 (n, 6, 6) with their bounds.

    ``eigen_bounds`` → intervals of the largest real part → mirror partners joined (``partner``,
    see ``join_mirrors``) → codes; then up to ``budget`` undecided ones (one per mirror pair) are
    handed to ``escalate(i) -> (lo, hi) | None`` (higher precision), whose interval is intersected
    with the double one for i and its partner. Returns (eigenvalues (n, 6), lo (n,), hi (n,), codes
    (n,)).
    """
    ev, b = eigen_bounds(A, entry_error)
    lo, hi = real_part_interval(ev, b)
    lo, hi = join_mirrors(lo, hi, partner)
    codes = verdict_codes(lo, hi, tol)
    if escalate is not None and budget > 0:
        tried: set[int] = set()
        for i in np.flatnonzero(codes == CODE_UNDECIDED).tolist():
            j = int(partner[i])
            if j in tried:
                continue
            if len(tried) >= budget:
                break
            tried.add(i)
            better = escalate(i)
            if better is None:
                continue
            for m in {i, j}:
                nlo, nhi = max(lo[m], better[0]), min(hi[m], better[1])
                lo[m], hi[m] = (nlo, nhi) if nlo <= nhi else better
            codes[[i, j]] = verdict_codes(lo[[i, j]], hi[[i, j]], tol)
    return ev, lo, hi, codes


__all__ = [
    'CODE_MARGINAL',
    'CODE_STABLE',
    'CODE_UNDECIDED',
    'CODE_UNSTABLE',
    'EPS',
    'balance',
    'decide',
    'eigen_bounds',
    'join_mirrors',
    'mirror_partners',
    'real_part_interval',
    'verdict_codes',
]
