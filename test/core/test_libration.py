# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Libration points, seed 001 quantities and the tidal-tensor environment."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sat_equilibria_ros.core.environment import environment, TidalEnvironment
from sat_equilibria_ros.core.libration import (
    collinear_point,
    FRAME_FROM_SEED,
    gradient_w2,
    hessian_w1,
    kappa_triangular,
    libration_point,
    libration_points,
    MU_EARTH_MOON,
    MU_SUN_EARTH,
    p_of_mu,
    POINTS,
    primaries,
    SEED_FROM_FRAME,
    theta_triangular,
    tidal_tensor_seed,
    w1,
    x_C,
)
from sat_equilibria_ros.core.model import gravity_gradient_balance
from scipy.optimize import brentq
from scipy.spatial.transform import Rotation

W0 = 1.1e-3


# ----------------------------------------------------------------------------- positions


def test_earth_moon_published_positions():
    pts = libration_points(MU_EARTH_MOON)
    assert pts['L1'][0] == pytest.approx(0.836915, abs=2e-6)
    assert pts['L2'][0] == pytest.approx(1.155682, abs=2e-6)
    assert pts['L3'][0] == pytest.approx(-1.005063, abs=2e-6)
    assert np.allclose(pts['L4'], [0.5 - MU_EARTH_MOON, math.sqrt(3) / 2, 0])
    assert np.allclose(pts['L5'], [0.5 - MU_EARTH_MOON, -math.sqrt(3) / 2, 0])


def test_sun_earth_published_positions():
    pts = libration_points(MU_SUN_EARTH)
    # Sun–Earth L1/L2 at ≈ 1.5e6 km from the Earth: γ1 = 0.0100109, γ2 = 0.0100782
    # (Richardson 1980)
    assert 1.0 - MU_SUN_EARTH - pts['L1'][0] == pytest.approx(0.0100109, rel=2e-5)
    assert pts['L2'][0] - (1.0 - MU_SUN_EARTH) == pytest.approx(0.0100782, rel=2e-5)


@pytest.mark.parametrize('mu', [MU_EARTH_MOON, MU_SUN_EARTH, 0.1, 0.3, 0.5])
def test_quintic_roots_are_the_stationary_points_of_w1(mu):
    (m1, a1), (m2, a2) = primaries(mu)

    def f(x):
        return -x + m1 * (x - a1) / abs(x - a1) ** 3 + m2 * (x - a2) / abs(x - a2) ** 3

    brackets = {'L1': (a1 + 1e-9, a2 - 1e-9), 'L2': (a2 + 1e-9, 3.0), 'L3': (-3.0, a1 - 1e-9)}
    for name, (lo, hi) in brackets.items():
        assert collinear_point(mu, name) == pytest.approx(brentq(f, lo, hi, xtol=1e-15), abs=1e-12)
    for name, pos in libration_points(mu).items():
        g = [(w1(mu, pos + e) - w1(mu, pos - e)) / 2e-6 for e in np.eye(3) * 1e-6]
        assert np.abs(g).max() < 1e-7, name


def test_bad_mass_ratio():
    for bad in (0.0, -0.1, 0.7, math.nan):
        with pytest.raises(ValueError):
            libration_points(bad)
    with pytest.raises(ValueError):
        libration_point('L6')


# ----------------------------------------------------------------------------- seed quantities


def test_tidal_tensor_entries_are_the_h_of_1_7():
    rng = np.random.default_rng(0)
    mu = 0.2
    (m1, a1), (m2, a2) = primaries(mu)
    for _ in range(5):
        x, y, z = rng.normal(size=3)
        r1, r2 = math.dist((x, y, z), (a1, 0, 0)), math.dist((x, y, z), (a2, 0, 0))
        h1 = m1 / r1**5 + m2 / r2**5
        h2 = m1 * (x - a1) / r1**5 + m2 * (x - a2) / r2**5
        h_alpha = m1 * (x - a1) ** 2 / r1**5 + m2 * (x - a2) ** 2 / r2**5
        expected = np.array(
            [
                [h_alpha, y * h2, z * h2],
                [y * h2, y * y * h1, y * z * h1],
                [z * h2, y * z * h1, z * z * h1],
            ]
        )
        H = tidal_tensor_seed(mu, (x, y, z))
        assert np.allclose(H, expected, atol=1e-14)
        assert np.trace(H) == pytest.approx(m1 / r1**3 + m2 / r2**3)


def test_hessian_w1_and_2_12():
    rng = np.random.default_rng(1)
    mu = MU_EARTH_MOON
    for name in POINTS:
        pos = libration_points(mu)[name] + 0.01 * rng.normal(size=3)
        Hfd = np.empty((3, 3))
        for i, e in enumerate(np.eye(3) * 1e-5):
            Hfd[:, i] = [
                (
                    w1(mu, pos + e + f)
                    - w1(mu, pos + e - f)
                    - w1(mu, pos - e + f)
                    + w1(mu, pos - e - f)
                )
                / 4e-10
                for f in np.eye(3) * 1e-5
            ]
        assert np.allclose(hessian_w1(mu, pos), Hfd, atol=1e-4 * np.abs(Hfd).max())
    for name in ('L1', 'L2', 'L3'):
        lp = libration_point(name, mu)
        assert np.allclose(
            hessian_w1(mu, lp.position), np.diag([-1 - 2 * lp.h0, -1 + lp.h0, lp.h0])
        )
        assert lp.h_alpha == pytest.approx(lp.h0)  # on the x axis h°_α = h⁰
    # the published Earth–Moon c2 = h°_α: 5.1476, 3.1904, 1.0107
    assert [round(libration_point(n).h_alpha, 4) for n in ('L1', 'L2', 'L3')] == [
        5.1476,
        3.1904,
        1.0107,
    ]
    # triangular: −(3/4)(2 ∓ √(1+3p²)) along α', β'
    p = p_of_mu(mu)
    ev = np.linalg.eigvalsh(hessian_w1(mu, libration_points(mu)['L4'])[:2, :2])
    s = math.sqrt(1 + 3 * p * p)
    assert np.allclose(ev, sorted([-0.75 * (2 - s), -0.75 * (2 + s)]))


def test_dh_dx_of_2_12():
    mu = 0.2
    for name in ('L1', 'L2', 'L3'):
        lp = libration_point(name, mu)

        def h(x):
            return sum(m / abs(x - a) ** 3 for m, a in primaries(mu))

        x = lp.position[0]
        assert lp.dh_dx == pytest.approx((h(x + 1e-6) - h(x - 1e-6)) / 2e-6, rel=1e-6)


@pytest.mark.parametrize('mu', [MU_EARTH_MOON, MU_SUN_EARTH, 0.1, 0.25, 0.4999])
@pytest.mark.parametrize('name', ['L4', 'L5'])
def test_triangular_rotation_kappa_and_point_c(mu, name):
    lp = libration_point(name, mu)
    p, th, sgn = lp.p, lp.theta, math.copysign(1, lp.position[1])
    # (4.3): tg 2θ = −√3 p sign y', θ ∈ [−π/6, π/6]
    assert math.tan(2 * th) == pytest.approx(-math.sqrt(3) * p * sgn)
    assert abs(th) <= math.pi / 6 + 1e-12
    H = lp.tidal_seed
    alpha_p = np.array([math.cos(th), math.sin(th), 0])
    beta_p = np.array([-math.sin(th), math.cos(th), 0])
    # α', β' diagonalize H (the α'β' term of D_s vanishes) with β' the larger eigenvalue
    assert abs(alpha_p @ H @ beta_p) < 1e-14
    s = math.sqrt(1 + 3 * p * p)
    assert beta_p @ H @ beta_p == pytest.approx((2 + s) / 4)
    assert alpha_p @ H @ alpha_p == pytest.approx((2 - s) / 4)
    # (4.5) from W2: (3/2)Σ A c Hc − ½ Σ A γ² ≡ κ1 · ½ Σ (3κ A β'² − A γ²) + const
    kap, kap1 = kappa_triangular(mu)
    assert (lp.kappa, lp.kappa1) == (kap, kap1)
    assert 2 * kap * kap1 == pytest.approx(s) and 4 * kap1 == pytest.approx(10 - 3 * s)
    rng = np.random.default_rng(2)
    Jd = np.diag(rng.uniform(1, 3, 3))
    vals = []
    for _ in range(4):
        Rs = Rotation.random(random_state=rng).as_matrix()  # rows seed x, y, z in body
        full = 1.5 * np.trace(H @ Rs @ Jd @ Rs.T) - 0.5 * (Rs[2] @ Jd @ Rs[2])
        bp = beta_p @ Rs
        reduced = kap1 * 0.5 * (3 * kap * bp @ Jd @ bp - Rs[2] @ Jd @ Rs[2])
        vals.append(full - reduced)
    assert np.ptp(vals) < 1e-12
    # point C: the line through the point along β' meets the x axis at x'_C
    t = -lp.position[1] / beta_p[1]
    assert lp.position[0] + t * beta_p[0] == pytest.approx(lp.x_C, abs=1e-12)
    if abs(p) > 1e-3:
        assert lp.x_C == pytest.approx((1 + p * p - s) / (2 * p), abs=1e-12)
    # the environment's reduction finds the same q = κ1, h = κ and tidal axis β'
    env = TidalEnvironment.libration(name, mu, W0)
    assert env.q == pytest.approx(kap1) and env.h_eff == pytest.approx(kap)
    assert np.allclose(SEED_FROM_FRAME @ env.tidal_frame[2], beta_p)


def test_triangular_limits():
    kap, kap1 = kappa_triangular(1e-12)  # p → 1: one primary, the circular orbit
    assert kap == pytest.approx(1, abs=1e-9) and kap1 == pytest.approx(1, abs=1e-9)
    kap, kap1 = kappa_triangular(0.5)  # equal masses: C = G0
    assert kap == pytest.approx(2 / 7) and x_C(0.5) == 0.0
    assert libration_point('L4', 0.5).theta == 0.0
    # x'_C − a1' runs from 0 (p = 1) to 1 (p = −1 is μ = 1, outside; check the monotone trend)
    gc = [x_C(mu) + mu for mu in (1e-9, 0.1, 0.3, 0.5)]
    assert gc[0] == pytest.approx(0, abs=1e-8) and np.all(np.diff(gc) > 0)
    assert theta_triangular(1e-12, 1.0) == pytest.approx(-math.pi / 6)


# ------------------------------------------------------------------ one model for all environments


def test_circular_environment_is_the_core_model():
    rng = np.random.default_rng(3)
    env = TidalEnvironment.circular(W0)
    assert (env.q, env.h_eff) == (1.0, 1.0) and np.array_equal(env.tidal_frame, np.eye(3))
    L = rng.normal(size=(3, 3))
    J = L @ L.T + 3 * np.eye(3)
    T = rng.normal(size=3) * 1e-7
    R = Rotation.random(6, random_state=rng).as_matrix()
    core = gravity_gradient_balance(R, J, T, W0)
    ours = env.equilibrium_residual(R, J, np.zeros(3), T)
    assert np.allclose(ours, core, atol=1e-22)
    y, z = R[:, 1], R[:, 2]
    jac = 1.5 * W0**2 * np.einsum('ni,ij,nj->n', z, J, z) - 0.5 * W0**2 * np.einsum(
        'ni,ij,nj->n', y, J, y
    )
    assert np.allclose(env.potential(R, J), jac, rtol=1e-13)
    again = environment('circular', mean_motion=W0)
    assert again.kind == 'circular' and np.array_equal(again.tidal, env.tidal)


@pytest.mark.parametrize('name', POINTS)
def test_reduction_of_every_environment(name):
    """(3/2) tr(H R J Rᵀ) − ½ yᵀJy − q·½(3h αᵀJα − yᵀJy) is a constant (α = tidal axis in body)."""
    rng = np.random.default_rng(4)
    env = environment('libration', mean_motion=W0, point=name, mass_ratio=MU_EARTH_MOON)
    L = rng.normal(size=(3, 3))
    J = L @ L.T + np.eye(3)
    vals = []
    for R in Rotation.random(5, random_state=rng).as_matrix():
        alpha = env.tidal_frame[2] @ R
        y = R[1]
        red = env.q * 0.5 * (3 * env.h_eff * alpha @ J @ alpha - y @ J @ y) * W0**2
        vals.append(float(env.potential(R, J)) - red)
    assert np.ptp(vals) < 1e-12 * W0**2 * np.abs(J).max()
    if name in ('L1', 'L2', 'L3'):
        assert env.q == 1.0 and env.h_eff == pytest.approx(libration_point(name).h_alpha)
        assert np.allclose(env.tidal_frame, np.eye(3))


def test_gravity_torque_is_minus_the_gradient_of_the_potential():
    rng = np.random.default_rng(5)
    env = TidalEnvironment.libration('L4', 0.2, W0)
    L = rng.normal(size=(3, 3))
    J = L @ L.T + np.eye(3)
    R0 = Rotation.random(random_state=rng).as_matrix()
    k0 = np.zeros(3)
    g = np.array(
        [
            (
                env.potential(R0 @ Rotation.from_rotvec(e).as_matrix(), J, k0)
                - env.potential(R0 @ Rotation.from_rotvec(-e).as_matrix(), J, k0)
            )
            / 2e-6
            for e in np.eye(3) * 1e-6
        ]
    )
    # V = V_g − ½ω0² yᵀJy: −∇V_g = τ_g and −∇(−½ω0² yᵀJy) = −ω0² y × Jy
    y = R0[1]
    assert np.allclose(
        -g,
        env.gravity_torque(R0, J) - W0**2 * np.cross(y, J @ y),
        atol=1e-9 * W0**2 * np.abs(J).max(),
    )


def test_gradient_w2_matches_finite_differences():
    rng = np.random.default_rng(6)
    mu = 0.15
    L = rng.normal(size=(3, 3))
    J = L @ L.T + np.eye(3)
    Rs = Rotation.random(random_state=rng).as_matrix()
    N = Rs @ J @ Rs.T

    def W2pos(P):  # position-dependent part of (1.7): (3/2) tr(H N) − ½ h tr J
        H = tidal_tensor_seed(mu, P)
        return 1.5 * np.trace(H @ N) - 0.5 * np.trace(H) * np.trace(J)

    P = np.array([0.4, 0.7, 0.05])
    g = [(W2pos(P + e) - W2pos(P - e)) / 2e-6 for e in np.eye(3) * 1e-6]
    assert np.allclose(gradient_w2(mu, P, N, np.trace(J)), g, rtol=1e-6, atol=1e-8)


def test_frame_permutation():
    assert np.allclose(FRAME_FROM_SEED @ SEED_FROM_FRAME, np.eye(3))
    assert np.linalg.det(SEED_FROM_FRAME) == pytest.approx(1.0)
    # frame Z = seed x, X = seed y, Y = seed z
    assert np.allclose(SEED_FROM_FRAME @ [0, 0, 1], [1, 0, 0])
    assert np.allclose(SEED_FROM_FRAME @ [1, 0, 0], [0, 1, 0])
