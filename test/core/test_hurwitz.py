# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The certified Routh–Hurwitz verdicts (core/hurwitz.py) against independent oracles.

numpy.poly and numpy.linalg.det for the algebra; mpmath at 60 digits for the error bound (the
exact coefficients and determinants of the very double matrices must lie inside the radii);
the eigenvalue bounds (``verdicts``, the other proof) for the verdicts — on random attitudes
(unstable), damped and undamped axis-aligned equilibria (stable, marginal), and knife edges
where rounding decides (undecided); the compiled kernel point for point against numpy.
"""

from __future__ import annotations

import itertools

import mpmath
import numpy as np
import pytest
from sat_equilibria_ros.core import hurwitz as hz
from sat_equilibria_ros.core import kernels
from sat_equilibria_ros.core import stability_many as sm
from sat_equilibria_ros.core.verdicts import (
    CODE_MARGINAL,
    CODE_STABLE,
    CODE_UNDECIDED,
    CODE_UNSTABLE,
)
from scipy.spatial.transform import Rotation

TOL = 1e-9


def structured(n: int, seed: int) -> np.ndarray:
    """Random (n, 6, 6) with the upper right block exactly I."""
    A = np.random.default_rng(seed).normal(size=(n, 6, 6))
    A[:, :3, 3:] = np.eye(3)
    return A


def columns(values: tuple) -> np.ndarray:
    return np.array(np.broadcast_arrays(*values))


def test_charpoly_and_shift_equal_numpy_poly():
    A = structured(500, 1)
    p = columns(hz.charpoly(A.transpose(1, 2, 0), -1.0))  # (7, n) ascending
    ref = np.array([np.poly(a)[::-1] for a in A]).T
    np.testing.assert_allclose(p, ref, rtol=0, atol=1e-12 * (1 + np.abs(ref).max()))
    assert (p[6] == 1.0).all()
    q = columns(hz.shifted(tuple(p), 0.3))
    ref_q = np.array([np.poly(a - 0.3 * np.eye(6)) for a in A]).T  # roots λ − 0.3
    np.testing.assert_allclose(q, ref_q, rtol=0, atol=1e-11 * (1 + np.abs(ref_q).max()))


def test_hurwitz_determinants_equal_the_hurwitz_matrix_minors():
    a = np.random.default_rng(2).normal(size=(200, 7))
    a[:, 0] = 1.0
    d = columns(hz.hurwitz(tuple(a.T), -1.0))
    for row, dets in zip(a, d.T):
        H = np.zeros((6, 6))
        for i in range(6):
            for j in range(6):
                k = 2 * (j + 1) - (i + 1)
                H[i, j] = row[k] if 0 <= k <= 6 else 0.0
        ref = [np.linalg.det(H[:k, :k]) for k in range(1, 6)]
        np.testing.assert_allclose(dets, ref, rtol=1e-9, atol=1e-10)


def _exact(A: np.ndarray, sigma: float) -> list:
    """Coefficients and Δ1..Δ5 of p(μ + σ) for the double matrix A, at 60 digits."""
    with mpmath.workdps(60):
        M = mpmath.matrix(A.tolist())
        # coefficients of det(μ I − (A − σ I)) via the Faddeev–LeVerrier recursion (exact enough)
        B = M - mpmath.mpf(sigma) * mpmath.eye(6)
        c = [mpmath.mpf(1)]
        Mk = mpmath.zeros(6, 6)
        for k in range(1, 7):
            Mk = B * Mk + c[-1] * mpmath.eye(6)
            c.append(-sum((B * Mk)[i, i] for i in range(6)) / k)
        dets = []
        for k in range(1, 6):
            H = mpmath.zeros(k, k)
            for i in range(k):
                for j in range(k):
                    m = 2 * (j + 1) - (i + 1)
                    H[i, j] = c[m] if 0 <= m <= 6 else 0
            dets.append(mpmath.det(H))
        return c + dets


@pytest.mark.parametrize('sigma', [-TOL, TOL, -0.2])
def test_exact_values_lie_inside_the_radii(sigma):
    """The bound holds: the exact (60-digit) values of the double matrix's q and Δk."""
    A = structured(40, 3)
    A[:, 3:] *= np.random.default_rng(4).uniform(0.1, 30, (40, 1, 1))  # varied scales
    E = A.transpose(1, 2, 0)
    Ea = np.abs(E)
    p = hz.charpoly(E, -1.0)
    r = hz._radii(hz.charpoly(Ea, 1.0), hz.charpoly(Ea, 1.0))
    q = hz.shifted(p, sigma)
    rq = hz._radii(
        hz.shifted(hz._abs_plus(p, hz._ZERO7), abs(sigma)),
        hz.shifted(hz._abs_plus(p, r), abs(sigma)),
    )
    d = hz.hurwitz(q, -1.0)
    d_lo = hz.hurwitz(hz._abs_plus(q, hz._ZERO7), 1.0)
    d_hi = hz.hurwitz(hz._abs_plus(q, rq), 1.0)
    rd = [hz._radius(lo, hi) for lo, hi in zip(d_lo, d_hi)]
    qc, rqc = columns(q), columns(rq)
    dc, rdc = columns(d), columns(tuple(rd))
    worst = 0.0
    for i in range(len(A)):
        exact = _exact(A[i], sigma)
        for k in range(7):
            err = abs(exact[k] - mpmath.mpf(float(qc[k, i])))
            assert err <= rqc[k, i], (i, k, float(err), rqc[k, i])
        for k in range(5):
            err = abs(exact[7 + k] - mpmath.mpf(float(dc[k, i])))
            assert err <= rdc[k, i], (i, k, float(err), rdc[k, i])
            worst = max(worst, float(err / rdc[k, i]))
    assert worst > 1e-6  # the radii are bounds, not vastly loose ones


def _axis_aligned() -> np.ndarray:
    out = []
    for perm in itertools.permutations(range(3)):
        for sg in itertools.product((1, -1), repeat=3):
            M = np.zeros((3, 3))
            for i, k in enumerate(perm):
                M[i, k] = sg[i]
            if np.linalg.det(M) > 0:
                out.append(M)
    return np.array(out)


def _cases(damping: float | None, m: int = 150) -> tuple:
    """Diagonal inertias × the 24 axis-aligned attitudes: all equilibria (no torque)."""
    rng = np.random.default_rng(7)
    J = np.repeat(np.array([np.diag(rng.uniform(1, 20, 3)) for _ in range(m)]), 24, axis=0)
    R = np.tile(_axis_aligned(), (m, 1, 1))
    n = len(R)
    return J, np.full(n, 1e-3), R, None if damping is None else np.full(n, damping)


def _random_attitudes(n: int = 3000) -> tuple:
    rng = np.random.default_rng(11)
    Q = Rotation.random(n, random_state=3).as_matrix()
    J = Q @ (rng.uniform(1, 20, (n, 3))[:, :, None] * np.eye(3)) @ Q.transpose(0, 2, 1)
    R = Rotation.random(n, random_state=4).as_matrix()
    return J, rng.uniform(5e-4, 2e-3, n), R, rng.uniform(0, 0.05, n)


CASES = {
    'undamped equilibria (marginal and unstable)': lambda: _cases(None),
    'damped equilibria (stable and unstable)': lambda: _cases(1e-4),
    'weakly damped equilibria (max Re λ ≈ −1e-6)': lambda: _cases(1e-8),
    'random attitudes and inertias': _random_attitudes,
}


@pytest.mark.parametrize('name', list(CASES))
def test_verdicts_never_contradict_the_eigenvalue_bounds(name):
    J, w0, R, D = CASES[name]()
    eig = sm.assess_many(J, w0, R, D).code
    A, F, finite = sm.state_matrices(J, w0, R, D)
    assert finite.all()
    alone = hz.certified_codes(A, F, TOL)
    both = sm.assess_many(J, w0, R, D, real_part=False).code
    decided = (alone != CODE_UNDECIDED) & (eig != CODE_UNDECIDED)
    assert (alone[decided] == eig[decided]).all()
    # the combination (Hurwitz, then the eigenvalue bounds) is never weaker than either
    assert ((both == eig) | (eig == CODE_UNDECIDED)).all()
    assert ((both == alone) | (alone == CODE_UNDECIDED)).all()
    assert decided.mean() > 0.5  # both methods decide most rows of every set


def test_every_verdict_occurs_and_is_right_on_axis_aligned_equilibria():
    """Diagonal J at rest in the orbital frame: the Lagrange ordering's stability is known."""
    J = np.diag([4.0, 5.0, 3.0])  # B > A > C about orbital X, Y, Z: the stable (Lagrange) one
    R = np.eye(3)[None]
    w0 = np.array([1e-3])
    codes = hz.certified_codes(*sm.state_matrices(J[None], w0, R, None)[:2], TOL)
    assert codes.tolist() == [CODE_MARGINAL]  # undamped: purely imaginary eigenvalues
    codes = hz.certified_codes(*sm.state_matrices(J[None], w0, R, np.array([1e-3]))[:2], TOL)
    assert codes.tolist() == [CODE_STABLE]
    J2 = np.diag([5.0, 4.0, 3.0])  # the pitch axis not the largest: unstable
    codes = hz.certified_codes(*sm.state_matrices(J2[None], w0, R, np.array([1e-3]))[:2], TOL)
    assert codes.tolist() == [CODE_UNSTABLE]


def _diagonal_roots(r1: float, r2: float) -> np.ndarray:
    """Return A = [[0, I], [P, Q]], each axis λ² − q λ − p = (λ − r1)(λ − r2)."""
    A = np.zeros((1, 6, 6))
    A[0, :3, 3:] = np.eye(3)
    A[0, 3:, :3] = np.diag([-r1 * r2, -2.0, -3.0])
    A[0, 3:, 3:] = np.diag([r1 + r2, -3.0, -4.0])
    return A


def test_rounding_never_decides_a_knife_edge():
    """Max Re λ within rounding of −tol or +tol: undecided, never a verdict either way."""
    for edge in (-TOL, TOL):
        A = _diagonal_roots(edge, -1.0)
        assert hz.certified_codes(A, None, TOL).tolist() == [CODE_UNDECIDED]
    # clear of the edges by 0.1 %: decided, each the right way
    assert hz.certified_codes(_diagonal_roots(-1.001 * TOL, -1.0), None, TOL).tolist() == [
        CODE_STABLE
    ]
    assert hz.certified_codes(_diagonal_roots(-0.999 * TOL, -1.0), None, TOL).tolist() == [
        CODE_MARGINAL
    ]
    assert hz.certified_codes(_diagonal_roots(1.001 * TOL, -1.0), None, TOL).tolist() == [
        CODE_UNSTABLE
    ]
    # an entry error as large as the margin: undecided again
    A = _diagonal_roots(-1.001 * TOL, -1.0)
    F = np.zeros_like(A)
    F[:, 3:, :] = 1e-11
    assert hz.certified_codes(A, F, TOL).tolist() == [CODE_UNDECIDED]


def test_non_finite_or_unstructured_rows_are_never_decided():
    A = np.repeat(_diagonal_roots(-0.5, -1.0), 4, axis=0)
    A[1, 4, 4] = np.nan
    A[2, 3, 3] = np.inf
    A[3, 0, 3] = 1.0 + 2.0**-52  # upper right not exactly I
    assert hz.certified_codes(A, None, TOL).tolist() == [CODE_STABLE] + [CODE_UNDECIDED] * 3


mod = kernels.load('hurwitz')
needs_numba = pytest.mark.skipif(mod is None, reason='numba not installed (numpy runs alone)')


@needs_numba
@pytest.mark.parametrize('name', list(CASES))
def test_compiled_equals_numpy_point_for_point(name, monkeypatch):
    J, w0, R, D = CASES[name]()
    A, F, _ = sm.state_matrices(J, w0, R, D)
    ref = hz.certified_codes(A, F, TOL)
    assert mod is not None
    out = np.empty(len(A), dtype=np.int8)
    mod.codes_rows(A, F, TOL, out)
    assert np.array_equal(out, ref)
    # the fused kernel (state matrices built per row) and assess_many through it
    fused = sm._compiled_codes(J, w0, R, D, TOL) if len(R) >= kernels.MIN_POINTS else None
    if fused is not None:
        assert np.array_equal(fused, ref)
    on = sm.assess_many(J, w0, R, D, real_part=False).code
    monkeypatch.setenv('SAT_EQUILIBRIA_NUMBA', '0')
    off = sm.assess_many(J, w0, R, D, real_part=False).code
    assert np.array_equal(on, off)


def test_the_switch_is_read_per_call(monkeypatch):
    monkeypatch.setenv('SAT_EQUILIBRIA_NUMBA', '0')
    assert not kernels.enabled()
    J, w0, R, D = _random_attitudes(600)
    assert sm._compiled_codes(J, w0, R, D, TOL) is None
