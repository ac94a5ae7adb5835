# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The spectral reduction and the certified root finder (sat_equilibria_ros/solve/spectral.py).

Independent references used here: sympy for the reduction identity; the closed-form
solution of a torque along one principal axis (two of a, b, c zero) derived by hand below;
the inverse problem (every attitude is an equilibrium of the torque that (2.1) assigns to
it); the Jacobian of the original 6-variable system at reported fold points.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from sat_equilibria_ros.core.solve import solve
from sat_equilibria_ros.core.solve.spectral import FOLD_TOL, TORQUE_NORM2_MAX, TrigPolynomial
from scipy.spatial.transform import Rotation
import sympy as sp

from ..helpers import abc_of_attitude, contains_dcm, system_jacobian


def test_reduction_identity_symbolic():
    """Det S on the parametrized circle equals the printed f(θ), and tr S, σ2(S) are −2, −3."""
    a, b, c, t = sp.symbols('a b c theta', real=True)
    rho = sp.sqrt(sp.Rational(26, 3) - 2 * (a**2 + b**2 + c**2))
    u = sp.Matrix([1, -1, 0]) / sp.sqrt(2)
    w = sp.Matrix([1, 1, -2]) / sp.sqrt(6)
    d = sp.Matrix([sp.Rational(-2, 3)] * 3) + rho * (sp.cos(t) * u + sp.sin(t) * w)
    S = sp.Matrix([[d[0], c, b], [c, d[1], a], [b, a, d[2]]])
    sigma2 = (S.trace() ** 2 - (S * S).trace()) / 2
    assert sp.simplify(S.trace() + 2) == 0
    assert sp.simplify(sp.expand(sigma2 + 3)) == 0
    F1 = rho * sp.sqrt(sp.Rational(2, 3))
    F3 = rho**3 * sp.Rational(2, 3) ** sp.Rational(3, 2) / 4
    Zr = sp.sqrt(3) / 2 * (a**2 - b**2)
    Zi = c**2 - (a**2 + b**2) / 2
    f = (
        sp.Rational(70, 27)
        + 2 * a * b * c
        + F3 * sp.sin(3 * t)
        - F1 * (Zr * sp.cos(t) - Zi * sp.sin(t))
    )
    diff = sp.expand(sp.expand_trig(S.det() - f))
    assert sp.simplify(diff) == 0


def test_spectrum_of_equilibria_is_1_minus3_0():
    """For any returned equilibrium, S = y yᵀ − 3 z zᵀ has off-diagonals (a, b, c)."""
    eq = solve(0.3, -0.4, 0.25)
    assert eq.count > 0
    for D in eq.dcm:
        S = np.outer(D[1], D[1]) - 3 * np.outer(D[2], D[2])
        np.testing.assert_allclose([S[1, 2], S[0, 2], S[0, 1]], [0.3, -0.4, 0.25], atol=1e-14)


def test_zero_torque_gives_the_24_classical_equilibria():
    """
    Zero torque (a = b = c = 0): the 24 proper signed permutation matrices.

    They put the principal axes along the orbital axes.
    """
    eq = solve(0.0, 0.0, 0.0)
    assert eq.count == 24
    assert not eq.degenerate.any()
    rounded = np.round(eq.dcm).astype(int)
    np.testing.assert_allclose(eq.dcm, rounded, atol=1e-14)
    assert len({m.tobytes() for m in rounded}) == 24
    for m in rounded:
        assert sorted(np.abs(m).sum(axis=0)) == [1, 1, 1] and round(np.linalg.det(m)) == 1


def axis_torque_count(a: float) -> tuple[int, int]:
    """
    Torque along principal x (b = c = 0), by hand: S = diag(d1) ⊕ [[d2, a], [a, d3]].

    d1 is one eigenvalue e of {1, −3, 0}; the 2×2 block carries the other two, λ, μ, and
    has the off-diagonal a iff |a| ≤ |λ − μ|/2, with two diagonal orderings when strict and
    one when equal (the fold).  Half-gaps: e = 1 → 3/2, e = −3 → 1/2, e = 0 → 2.
    Returns (count, degenerate count).
    """
    count = degenerate = 0
    for half_gap in (1.5, 0.5, 2.0):
        if abs(a) < half_gap:
            count += 8
        elif abs(a) == half_gap:
            count += 4
            degenerate += 4
    return count, degenerate


@pytest.mark.parametrize('a', [0.0, 0.1, 0.49, 0.5, 0.51, 1.0, 1.4999, 1.5, 1.7, 2.0, 2.0001, 3.0])
@pytest.mark.parametrize('axis', [0, 1, 2])
@pytest.mark.parametrize('sign', [1.0, -1.0])
def test_torque_along_a_principal_axis_matches_closed_form(a, axis, sign):
    abc = [0.0, 0.0, 0.0]
    abc[axis] = sign * a
    eq = solve(*abc)
    count, degenerate = axis_torque_count(a)
    assert eq.count == count
    assert int(eq.degenerate.sum()) == degenerate
    assert eq.count == 0 or eq.residual.max() < 1e-12


def test_beyond_the_existence_bound_there_is_nothing():
    rng = np.random.default_rng(3)
    for _ in range(200):
        v = rng.normal(size=3)
        v *= math.sqrt(TORQUE_NORM2_MAX) * (1.0 + rng.uniform(1e-9, 1.0)) / np.linalg.norm(v)
        assert solve(*v).count == 0


def test_the_existence_bound_13_3_is_attained():
    """
    ρ = 0 needs d = −2/3 (1,1,1) and abc = −35/27 on a²+b²+c² = 13/3.

    e.g. a = b = √7/3, c = −5/3 (check: 2·7/9 + 25/9 = 13/3, (7/9)(−5/3) = −35/27). One merged
    quadruple.
    """
    a = b = math.sqrt(7.0) / 3.0
    c = -5.0 / 3.0
    eq = solve(a, b, c)
    assert eq.count == 4 and eq.degenerate.all()
    assert eq.residual.max() < 1e-10
    assert solve(a * 1.001, b * 1.001, c * 1.001).count == 0


@pytest.mark.parametrize('seed', range(40))
def test_every_attitude_is_found_for_its_own_torque(seed):
    """Inverse problem: an arbitrary attitude is an equilibrium of the (a, b, c) it defines."""
    R = Rotation.random(random_state=seed).as_matrix()
    a, b, c = abc_of_attitude(R)
    eq = solve(a, b, c)
    assert contains_dcm(eq.dcm, R, atol=1e-9)
    assert eq.residual.max() < 1e-12


def _fold_on_line(a: float, b: float, c_lo: float, c_hi: float) -> float:
    """Bisect c between two counts down to a double-precision neighbourhood of the fold."""
    n_lo = solve(a, b, c_lo).count
    for _ in range(200):
        mid = 0.5 * (c_lo + c_hi)
        if mid in (c_lo, c_hi):
            break
        if solve(a, b, mid).count == n_lo:
            c_lo = mid
        else:
            c_hi = mid
    return c_hi


@pytest.mark.parametrize('a,b', [(0.3, 0.2), (-0.7, 0.4), (1.1, -0.2), (0.05, 0.9)])
def test_fold_points_give_one_degenerate_quadruple(a, b):
    """
    At a fold two equilibria merge.

    Reported once, flagged degenerate, with a singular Jacobian of the original system (2.1)+(2.2);
    on both sides the counts differ by 8.
    """
    cs = np.linspace(-2.0, 2.0, 401)
    counts = [solve(a, b, c).count for c in cs]
    k = next(i for i in range(400) if counts[i] != counts[i + 1])
    c_fold = _fold_on_line(a, b, cs[k], cs[k + 1])
    # walk the last few ulps: some representable c inside the fold band gives the merged root
    hits = []
    for step in range(-64, 65):
        c = c_fold + step * math.ulp(c_fold) * 64
        eq = solve(a, b, c)
        if eq.degenerate.any():
            hits.append(eq)
    assert hits, 'no representable torque near the fold was reported as degenerate'
    eq = hits[len(hits) // 2]
    low, high = sorted([counts[k], counts[k + 1]])
    assert high - low == 8
    assert eq.count == low + 4 and int(eq.degenerate.sum()) == 4
    for D in eq.dcm[eq.degenerate]:
        sv = np.linalg.svd(system_jacobian(D), compute_uv=False)
        assert sv[-1] < 1e-5 * sv[0]
    for D in eq.dcm[~eq.degenerate]:
        sv = np.linalg.svd(system_jacobian(D), compute_uv=False)
        assert sv[-1] > 1e-4 * sv[0]


def test_fold_tolerance_is_tight():
    """Torques 1e-9 from the fold |a| = 1/2 on the x axis: distinct equilibria, not merged."""
    inside = solve(0.5 - 1e-9, 0.0, 0.0)
    assert inside.count == 24 and not inside.degenerate.any()
    outside = solve(0.5 + 1e-9, 0.0, 0.0)
    assert outside.count == 16 and not outside.degenerate.any()
    assert FOLD_TOL <= 1e-12


def test_critical_points_cover_every_zero_of_the_derivative():
    """Dense sampling: every sign change of f' lies next to a reported critical point."""
    rng = np.random.default_rng(7)
    grid = np.linspace(0, 2 * np.pi, 20001)
    for _ in range(100):
        a, b, c = rng.uniform(-1.2, 1.2, 3)
        p = TrigPolynomial.from_abc(a, b, c)
        if p.rho == 0.0:
            continue
        crit = np.array(p.critical_points())
        df = np.array([p.df(t) for t in grid])
        for i in np.nonzero(np.sign(df[:-1]) != np.sign(df[1:]))[0]:
            gap = np.min(np.abs((crit - grid[i] + np.pi) % (2 * np.pi) - np.pi))
            assert gap < 1e-3
