# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Tests for the sextic fast path ``sat_equilibria_ros.core.solve.sextic``.

The reference is independent of the module: all 24 complex solutions of the
six-variable system (2.1)+(2.2) by multistart complex Newton, and (with
sympy) the exact a33-eliminant of a lex Groebner basis at rational points.
"""

from __future__ import annotations

import numpy as np
import pytest
from sat_equilibria_ros.core.solve.sextic import (
    _dedup,
    _linear_coefficients,
    sextic_coefficients,
    SexticDegenerate,
    solve_sextic,
)

from tools.derive_sextic import (
    _jacobian,
    _residual,
)  # the system (2.1)+(2.2) and its Jacobian, one definition

RNG_SEED = 20240601


# ------------------------------------------------------------ reference solver
def all_solutions(p: tuple[float, float, float], seed: int = 0) -> np.ndarray:
    """All 24 complex solutions (rows a21..a33) by multistart complex Newton."""
    rng = np.random.default_rng(seed)
    sols: list[np.ndarray] = []
    for _ in range(4):  # rounds of fresh starts until all 24 are found
        w = rng.normal(size=(2000, 6)) + 1j * rng.normal(size=(2000, 6))
        with np.errstate(all='ignore'):
            for _ in range(50):
                J = _jacobian(w)
                ok = np.isfinite(w).all(1) & (np.abs(np.linalg.det(J)) > 1e-12)
                w = w[ok] - np.linalg.solve(J[ok], _residual(w[ok], *p)[..., None])[..., 0]
            w = w[np.isfinite(w).all(1)]
            w = w[np.abs(_residual(w, *p)).max(1) < 1e-12]
        for s in w:
            if all(np.abs(s - t).max() > 1e-6 for t in sols):
                sols.append(s)
        if len(sols) >= 24:
            break
    assert len(sols) == 24, f'reference found {len(sols)} solutions'
    return np.array(sols)


def real_solutions(p: tuple[float, float, float]) -> np.ndarray:
    """Real solutions (m, 6) among :func:`all_solutions`."""
    s = all_solutions(p)
    return s[np.abs(s.imag).max(1) < 1e-8].real


def assert_same_set(R: np.ndarray, ref: np.ndarray) -> None:
    """Check that the DCMs ``R`` (n,3,3) carry exactly the real solutions ``ref`` (m,6)."""
    W = np.concatenate([R[:, 1], R[:, 2]], 1)
    assert len(W) == len(ref)
    for s in ref:
        assert np.abs(W - s).max(1).min() < 1e-9


def solve_or_degenerate(p: tuple[float, float, float]) -> np.ndarray | None:
    """``solve_sextic(*p)``, or None where it raises SexticDegenerate."""
    try:
        return solve_sextic(*p)
    except SexticDegenerate:
        return None


# ------------------------------------------------------------------- tests
def test_coefficients_equal_product_over_numeric_solutions():
    rng = np.random.default_rng(RNG_SEED)
    for _ in range(3):
        p = tuple(rng.uniform(-1.5, 1.5, 3))
        xs = all_solutions(p)[:, 5] ** 2
        roots = []  # each x = a33^2 is shared by exactly a sign quadruple
        while len(xs):
            near = np.abs(xs - xs[0]) < 1e-8
            assert near.sum() == 4
            roots.append(xs[near].mean())
            xs = xs[~near]
        assert len(roots) == 6
        ref = 12.0**6 * np.poly(roots).real
        coef = sextic_coefficients(*p)
        assert coef.shape == (7,)
        np.testing.assert_allclose(coef, ref, rtol=0, atol=1e-9 * np.abs(ref).max())


def test_coefficients_equal_exact_groebner_eliminant():
    sp = pytest.importorskip('sympy')
    A = sp.symbols('a21 a22 a23 a31 a32 a33')
    a21, a22, a23, a31, a32, a33 = A
    for a, b, c in [
        (sp.Rational(2, 7), sp.Rational(-5, 3), sp.Rational(3, 4)),
        (sp.Rational(-9, 5), sp.Rational(1, 6), sp.Rational(-2, 3)),
    ]:
        F = [
            a22 * a23 - 3 * a32 * a33 - a,
            a23 * a21 - 3 * a33 * a31 - b,
            a21 * a22 - 3 * a31 * a32 - c,
            a21**2 + a22**2 + a23**2 - 1,
            a31**2 + a32**2 + a33**2 - 1,
            a21 * a31 + a22 * a32 + a23 * a33,
        ]
        lex = sp.groebner(F, *A, order='grevlex').fglm('lex')
        (elim,) = [g for g in lex.exprs if g.free_symbols == {a33}]
        monic = sp.Poly(elim, a33).monic().all_coeffs()
        assert len(monic) == 13 and all(t == 0 for t in monic[1::2])
        ref = np.array([float(t) for t in monic[::2]])
        coef = sextic_coefficients(float(a), float(b), float(c)) / 12.0**6
        np.testing.assert_allclose(coef, ref, rtol=1e-12, atol=1e-14)


def test_linear_system_is_the_pseudo_remainder_of_printed_23():
    sp = pytest.importorskip('sympy')
    z1, z2, z3, x = sp.symbols('a31 a32 a33 x')
    a, b, c = sp.Rational(3, 7), sp.Rational(-4, 5), sp.Rational(5, 9)
    e2 = (
        144 * z2**2 * z3**2
        + (84 * a - 24 * b * c) * z2 * z3
        + 12 * a**2 * (z2**2 + z3**2)
        + a**2 * c**2
        + a**2 * b**2
        + b**2 * c**2
        - 7 * a * b * c
    )
    e3 = (
        12 * c * z3**3
        + 12 * b * z2 * z3**2
        - b * (c**2 + 12) * z2
        - c * (b**2 + 12) * z3
        + 12 * c * z3 * z2**2
        + 12 * b * z2**3
        + (a * c**2 + a * b**2 - 7 * b * c) * z1
    )
    lin = sp.Poly(sp.expand(sp.prem(e3, e2, z2) / 144), z1, z2)
    C = _linear_coefficients(float(a), float(b), float(c))
    for col, expr in [
        (2, lin.coeff_monomial(z1)),
        (3, lin.coeff_monomial(z2)),
        (5, -lin.coeff_monomial(1) / z3),
    ]:
        ref = sp.Poly(sp.expand(expr).subs(z3, sp.sqrt(x)), x).all_coeffs()[::-1]
        np.testing.assert_allclose(C[: len(ref), col], [float(t) for t in ref], rtol=1e-13)


def test_solve_sextic_matches_reference_solver():
    rng = np.random.default_rng(RNG_SEED + 1)
    counts = set()
    for _ in range(6):
        p = tuple(rng.uniform(-1.2, 1.2, 3))
        R = solve_sextic(*p)
        assert_same_set(R, real_solutions(p))
        counts.add(len(R))
    assert counts <= {0, 8, 16, 24}


def test_dcms_are_rotations_satisfying_equilibrium_equations():
    rng = np.random.default_rng(RNG_SEED + 2)
    seen = set()
    for a, b, c in rng.uniform(-1.5, 1.5, (300, 3)):
        R = solve_sextic(a, b, c)
        seen.add(len(R))
        assert R.shape[1:] == (3, 3) and len(R) % 4 == 0 and len(R) <= 24
        if not len(R):
            continue
        np.testing.assert_allclose(
            R @ R.transpose(0, 2, 1), np.broadcast_to(np.eye(3), R.shape), atol=1e-12
        )
        np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)
        y, z = R[:, 1], R[:, 2]
        res = np.stack(
            [
                y[:, 1] * y[:, 2] - 3 * z[:, 1] * z[:, 2] - a,
                y[:, 2] * y[:, 0] - 3 * z[:, 2] * z[:, 0] - b,
                y[:, 0] * y[:, 1] - 3 * z[:, 0] * z[:, 1] - c,
            ]
        )
        assert np.abs(res).max() < 1e-10
        flat = R.reshape(len(R), 9)
        gaps = np.abs(flat[:, None] - flat[None]).max(-1) + 10 * np.eye(len(R))
        assert gaps.min() > 1e-6  # distinct
    assert seen == {0, 8, 16, 24}


def test_zero_torque_is_degenerate_for_the_sextic_path():
    # P(x) = 12^6 x^4 (x - 1)^2: all 24 equilibria (the body axes along the
    # orbital axes, 6 permutations x 4 signs) sit on multiple roots x = 0, 1.
    np.testing.assert_array_equal(
        sextic_coefficients(0.0, 0.0, 0.0), 12.0**6 * np.array([1, -2, 1, 0, 0, 0, 0])
    )
    ref = real_solutions((0.0, 0.0, 0.0))
    assert len(ref) == 24
    assert set(np.round(ref[:, 5] ** 2, 9)) == {0.0, 1.0}
    with pytest.raises(SexticDegenerate):
        solve_sextic(0.0, 0.0, 0.0)


@pytest.mark.parametrize(
    'p', [(0.4, 0.4, 0.3), (-0.7, 0.7, 0.2), (0.9, 0.9, -0.6), (0.5, -0.5, 0.0), (1.1, 1.1, 0.8)]
)
def test_abs_a_equal_abs_b_raises(p):
    # here P is a perfect square, so the path cannot separate the solutions: it must say so
    with pytest.raises(SexticDegenerate):
        solve_sextic(*p)


@pytest.mark.parametrize(
    'p, valid',
    [
        ((0.0, 0.4, 0.5), True),
        ((0.0, -1.2, 0.3), True),
        ((0.0, 0.8, -0.9), True),
        ((0.0, 0.5, 0.0), False),  # a = c = 0
        ((0.0, 0.3178168305277889, -0.0668103092439432), False),
    ],
)
def test_a_zero_is_correct_or_raises_where_it_must(p, valid):
    # a = 0 is generic for the linear solves, but P can then have a close pair of roots
    # near x = 0 (last case: 3.1319e-6, 3.1324e-6), where the path must raise
    if valid:
        assert_same_set(solve_sextic(*p), real_solutions(p))
    else:
        with pytest.raises(SexticDegenerate):
            solve_sextic(*p)


@pytest.mark.parametrize('p', [(0.3, 0.0, 0.5), (0.5, 0.0, 0.0)])
def test_b_zero_raises(p):
    with pytest.raises(SexticDegenerate):
        solve_sextic(*p)


def test_nonfinite_parameters_rejected():
    with pytest.raises(ValueError):
        solve_sextic(np.nan, 0.1, 0.2)


def test_dedup_drops_repeats_only():
    R = np.stack([np.eye(3), np.eye(3) + 1e-12, -np.eye(3)])
    out = _dedup(R)
    assert len(out) == 2 and np.allclose(out[1], -np.eye(3))


def test_spectral_equilibria_are_roots_of_the_rederived_sextic_not_of_the_printed_one():
    """
    Cross-check of two derivations.

    Every a33² of the spectral solver's equilibria is a root of the re-derived (2.4); the printed
    p4, p5 fail the same check.
    """
    from sat_equilibria_ros.core.solve import solve

    rng = np.random.default_rng(11)
    printed_misses = 0
    for _ in range(60):
        a, b, c = rng.uniform(-1.2, 1.2, 3)
        eq = solve(a, b, c)
        if eq.count == 0:
            continue
        x = eq.dcm[:, 2, 2] ** 2
        P = sextic_coefficients(a, b, c)
        assert np.max(np.abs(np.polyval(P, x))) < 1e-9 * np.max(np.abs(P))
        u, v = a * b, a * a + b * b
        wrong = (
            P.copy()
        )  # the printed p4, p5: +518cuv, no 9u^4; -136c²u² instead of -100c²u²v - 12c²v³
        wrong[4] += 144 * (2 * 518 * c * u * v - 9 * u**4)
        wrong[5] += 24 * (-136 * c * c * u * u + 100 * c * c * u * u * v + 12 * c * c * v**3)
        printed_misses += np.max(np.abs(np.polyval(wrong, x))) > 1e-6 * np.max(np.abs(P))
    assert printed_misses > 20


def test_sextic_path_and_spectral_path_agree_where_the_sextic_is_valid():
    from sat_equilibria_ros.core.solve import solve

    from ..helpers import same_dcm_sets

    rng = np.random.default_rng(12)
    compared = 0
    for _ in range(200):
        a, b, c = rng.uniform(-1.5, 1.5, 3)
        try:
            ref = solve_sextic(a, b, c)
        except SexticDegenerate:
            continue
        assert same_dcm_sets(solve(a, b, c).dcm, ref, atol=1e-9)
        compared += 1
    assert compared > 150
