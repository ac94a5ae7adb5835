# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Linear stability (analytic Jacobian, verdicts) and the nonlinear model behind it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sat_equilibria_ros.core.attitude import rotation_angle
from sat_equilibria_ros.core.dynamics import attitude_error, rhs, simulate
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.solve import solve, solve_dimensional
from sat_equilibria_ros.core.stability import (
    _charpoly,
    assess,
    assess_batch,
    DampingModel,
    InvalidDamping,
    linearize,
    Verdict,
)
from scipy.spatial.transform import Rotation

W0 = 1.1e-3
MOMENTS = (10.0, 12.0, 3.0)  # A (x), B (y), C (z), kg m²
SC = Spacecraft.from_principal(*MOMENTS)
D_REF = 0.01 * max(MOMENTS) * W0  # N·m·s


def torque_of(a: float, b: float, c: float, moments=MOMENTS, w0: float = W0) -> np.ndarray:
    """Principal-axis torque (N·m) of the dimensionless (a, b, c) of seed 000 §2."""
    A, B, C = moments
    return np.array([a * (C - B), b * (A - C), c * (B - A)]) * w0 * w0


def classical_stable(dcm: np.ndarray) -> np.ndarray:
    """
    Return a mask of the Beletsky–Likins (Lagrange) attitudes of MOMENTS.

    Those have the B-axis (largest) on Y and the C-axis (smallest) on Z.
    """
    return (np.abs(np.abs(dcm[:, 1, 1]) - 1) < 1e-12) & (np.abs(np.abs(dcm[:, 2, 2]) - 1) < 1e-12)


def random_problem(rng):
    P = Rotation.random(random_state=rng).as_matrix()
    moments = rng.uniform(2.0, 10.0, 3)
    moments[2] = rng.uniform(abs(moments[0] - moments[1]) + 0.5, moments[0] + moments[1] - 0.5)
    J = P @ np.diag(moments) @ P.T
    return J, P


# ----------------------------------------------------------------------------- the model itself


def test_rhs_vanishes_at_the_solver_equilibria():
    rng = np.random.default_rng(1)
    J, P = random_problem(rng)
    sc = Spacecraft(J)
    T = P @ torque_of(0.2, -0.3, 0.15, sc.principal_moments)
    sol = solve_dimensional(sc, T, W0)
    assert sol.count > 0
    for R in sol.equilibria.dcm:
        dR, dw = rhs(R, W0 * R[1], J, T, W0, damping=0.3 * W0)
        assert np.abs(dR).max() < 1e-12 * W0
        assert np.abs(dw).max() < 1e-12 * W0 * W0


def jacobi(R, omega, J, w0):
    """
    Return the Jacobi integral ½ ω_relᵀ J ω_rel + (3/2) ω0² zᵀJz − ½ ω0² yᵀJy.

    It is conserved for T = 0, D = 0.
    """
    y, z = R[1], R[2]
    wr = omega - w0 * y
    return 0.5 * wr @ J @ wr + 1.5 * w0**2 * z @ J @ z - 0.5 * w0**2 * y @ J @ y


def test_energy_balance_of_the_rhs():
    """
    dH/dt = T·ω_rel − ω_relᵀ D ω_rel.

    This checks the signs of gyroscopic, gravity, damping, kinematics.
    """
    rng = np.random.default_rng(2)
    for _ in range(5):
        J, _ = random_problem(rng)
        R = Rotation.random(random_state=rng).as_matrix()
        omega = rng.normal(size=3) * W0
        T = rng.normal(size=3) * W0**2
        L = rng.normal(size=(3, 3))
        D = (L @ L.T) * W0
        dR, dw = rhs(R, omega, J, T, W0, D)
        h = 1e-3 / W0
        dH = (
            jacobi(R + h * dR, omega + h * dw, J, W0) - jacobi(R - h * dR, omega - h * dw, J, W0)
        ) / (2 * h)
        wr = omega - W0 * R[1]
        expected = T @ wr - wr @ D @ wr
        assert dH == pytest.approx(expected, rel=1e-6, abs=1e-9 * W0**3 * np.abs(J).max())


# ----------------------------------------------------------------------------- damping model


def test_damping_model_validation():
    assert np.array_equal(DampingModel(2.0).matrix, 2.0 * np.eye(3))
    assert np.array_equal(DampingModel.of(None).matrix, np.zeros((3, 3)))
    assert DampingModel.of(0.5).matrix[1, 1] == 0.5
    DampingModel(np.diag([1.0, 0.0, 2.0]))  # semidefinite is fine
    for bad in (
        -1.0,
        np.nan,
        [[1, 2, 0], [0, 1, 0], [0, 0, 1]],
        np.diag([1.0, -1.0, 1.0]),
        np.eye(2),
    ):
        with pytest.raises(InvalidDamping):
            DampingModel(bad)
    with pytest.raises(InvalidDamping):
        DampingModel.of(-1.0)


# ----------------------------------------------------------------------------- linearization


def fd_jacobian(J, T, w0, R0, D, h=1e-6):
    """Central differences of the full nonlinear RHS along R = R0 exp([δφ]×), ω = ω0 y0 + δω."""
    omega0 = w0 * R0[1]
    A = np.empty((6, 6))
    for k in range(6):
        cols = []
        for s in (1.0, -1.0):
            if k < 3:
                R = R0 @ Rotation.from_rotvec(s * h * np.eye(3)[k]).as_matrix()
                omega = omega0
            else:
                R = R0
                omega = omega0 + s * h * w0 * np.eye(3)[k - 3]
            dR, dw = rhs(R, omega, J, T, w0, D)
            M = R0.T @ dR
            cols.append(
                np.concatenate(
                    [0.5 * np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]]), dw]
                )
            )
        A[:, k] = (cols[0] - cols[1]) / (2 * h * (1.0 if k < 3 else w0))
    return A


def test_analytic_jacobian_matches_finite_differences():
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(6):
        J, P = random_problem(rng)
        sc = Spacecraft(J)
        T = P @ torque_of(*rng.uniform(-0.5, 0.5, 3), sc.principal_moments)
        L = rng.normal(size=(3, 3))
        D = (L @ L.T) * 0.3 * W0 * np.abs(J).max()
        sol = solve_dimensional(sc, T, W0)
        A = linearize(J, T, W0, sol.equilibria.dcm, D)
        assert A.shape == (sol.count, 6, 6)
        scale = np.diag([1.0, 1.0, 1.0, W0, W0, W0])  # compare in orbital-rate units
        for i, R0 in enumerate(sol.equilibria.dcm):
            A_fd = fd_jacobian(J, T, W0, R0, D)
            A_an = np.linalg.inv(scale) @ A[i] @ scale / W0
            A_fd = np.linalg.inv(scale) @ A_fd @ scale / W0
            assert np.abs(A_an - A_fd).max() < 1e-7 * max(1.0, np.abs(A_an).max())
            checked += 1
        assert np.allclose(linearize(J, T, W0, sol.equilibria.dcm[0], D), A[0])
    assert checked >= 40


def test_charpoly_and_eigenvalues_are_consistent():
    rng = np.random.default_rng(4)
    J, P = random_problem(rng)
    sc = Spacecraft(J)
    T = P @ torque_of(0.3, 0.1, -0.2, sc.principal_moments)
    sol = solve_dimensional(sc, T, W0)
    res = assess(sol)  # undamped: charpoly is that of the same matrix
    A = linearize(J, T, W0, sol.equilibria.dcm) / W0
    A[:, :3, 3:] *= W0
    A[:, 3:, :3] /= W0  # orbital-rate units
    ref = _charpoly(A)
    for r in res:
        assert r.charpoly[0] == 1.0
        assert abs(r.charpoly[1]) < 1e-12  # trace zero (seed 000 (4.3): a1 = 0)
        assert np.allclose(r.charpoly, ref[r.index], atol=1e-12)
        assert np.allclose(
            np.sort_complex(np.roots(r.charpoly)),
            np.sort_complex(r.eigenvalues_normalized),
            atol=1e-6,
        )
        assert np.allclose(r.eigenvalues, r.eigenvalues_normalized * W0)
        assert r.max_real_part == pytest.approx(r.eigenvalues.real.max())


def test_assess_accepts_sets_and_arrays():
    sol = solve_dimensional(SC, torque_of(0.1, 0.2, -0.1), W0)
    a = assess(sol, D_REF)
    b = assess(sol.equilibria, D_REF, inertia=SC.inertia, mean_motion=W0)
    c = assess(solve(*sol.abc).dcm, DampingModel(D_REF), inertia=np.diag(MOMENTS), mean_motion=W0)
    assert [r.verdict for r in a] == [r.verdict for r in b] == [r.verdict for r in c]
    assert assess(np.empty((0, 3, 3)), inertia=SC.inertia, mean_motion=W0) == []
    with pytest.raises(ValueError):
        assess(sol.equilibria)


# ----------------------------------------------------------------------------- classical results


def test_zero_torque_beletsky_likins():
    sol = solve_dimensional(SC, np.zeros(3), W0)
    assert sol.count == 24
    classical = classical_stable(sol.equilibria.dcm)
    assert classical.sum() == 4
    undamped = assess(sol)
    for r in undamped:
        assert r.verdict is (Verdict.MARGINAL if classical[r.index] else Verdict.UNSTABLE)
        assert np.abs(r.charpoly[[1, 3, 5]]).max() < 1e-12  # conservative: even polynomial
    # Lagrange region B > A > C: pitch ω² = 3(A−C)/B, roll–yaw μ⁴ + (1 + 3k1 + k1k3) μ² + 4 k1k3
    A, B, C = MOMENTS
    k1, k3 = (B - C) / A, (B - A) / C
    expected = np.polymul([1, 0, 3 * (A - C) / B], [1, 0, 1 + 3 * k1 + k1 * k3, 0, 4 * k1 * k3])
    for r in undamped:
        if classical[r.index]:
            assert np.allclose(r.charpoly, expected, atol=1e-12)
    damped = assess(sol, D_REF)
    stable = np.array([r.verdict is Verdict.ASYMPTOTICALLY_STABLE for r in damped])
    assert np.array_equal(stable, classical)
    assert all(r.verdict is Verdict.UNSTABLE for r in damped if not classical[r.index])
    assert np.array_equal(assess_batch(sol, D_REF).stable_mask, classical)


GENERIC_TORQUES = [
    (0.12, -0.07, 0.05),
    (0.3, 0.2, -0.25),
    (-0.5, 0.1, 0.4),
    (0.05, 0.4, 0.1),
    (0.9, -0.6, 0.3),
]


@pytest.mark.parametrize(
    'abc',
    GENERIC_TORQUES + [(0.1, 0, 0), (0, 0.1, 0), (0, 0, 0.1), (0.1, 0.07, 0), (0.2, 0.2, -0.1)],
)
def test_constant_torque_without_damping_is_never_asymptotically_stable(abc):
    """
    Trace A = 0 (a1 = 0) undamped, so Σ Re λ = 0: no equilibrium can be asymptotically stable.

    Observed (and asserted): for a GENERIC torque every equilibrium is unstable — a3 or a5
    is nonzero (seed 000 §4: then instability), the constant body torque being circulatory
    (flutter).  The planning note's "no equilibrium is linearly stable" is therefore true
    only generically: with the torque along ONE principal axis, the equilibria in which that
    axis lies in the orbital plane (not along the orbit normal) keep an even characteristic
    polynomial (a3 = a5 = 0), and the 4 continuations of the Beletsky–Likins attitudes stay
    marginal (linearly stable) for a torque along the roll (x) or yaw (z) axis; a pitch (y)
    torque makes them flutter.
    """
    sol = solve_dimensional(SC, torque_of(*abc), W0)
    assert sol.count > 0
    res = assess(sol)
    assert not any(r.verdict is Verdict.ASYMPTOTICALLY_STABLE for r in res)
    for r in res:
        assert abs(r.charpoly[1]) < 1e-12
        if r.verdict is Verdict.MARGINAL:
            assert np.abs(r.charpoly[[3, 5]]).max() < 1e-12
        elif np.abs(r.charpoly[[3, 5]]).max() > 1e-9:
            assert r.verdict is Verdict.UNSTABLE
    marginal = sum(r.verdict is Verdict.MARGINAL for r in res)
    single_axis = sum(v != 0 for v in abc) == 1
    if single_axis and abc[1] == 0:
        assert marginal == 4
        near = [r.index for r in res if r.verdict is Verdict.MARGINAL]
        classical = solve_dimensional(SC, np.zeros(3), W0).equilibria.dcm[
            classical_stable(solve_dimensional(SC, np.zeros(3), W0).equilibria.dcm)
        ]
        for i in near:
            assert rotation_angle(classical, sol.equilibria.dcm[i]).min() < 0.2
    else:
        assert marginal == 0


def continuations(sol) -> np.ndarray:
    """Indicate of the 4 equilibria nearest the Beletsky–Likins attitudes (small torque)."""
    zero = solve_dimensional(SC, np.zeros(3), W0).equilibria.dcm
    classical = zero[classical_stable(zero)]
    idx = [int(np.argmin(rotation_angle(sol.equilibria.dcm, R))) for R in classical]
    assert len(set(idx)) == 4
    return np.array(idx)


DAMPING_CEILING = 10.0 * max(MOMENTS) * W0


def critical_damping(sol, idx, hi=DAMPING_CEILING) -> float:
    """
    Return the smallest scalar D (N·m·s) making all equilibria ``idx`` asymptotically stable.

    It is found by bisection.
    """

    def ok(d):
        return all(
            assess_batch(
                sol.equilibria.dcm[idx], d, inertia=SC.inertia, mean_motion=W0
            ).stable_mask
        )

    assert ok(hi)
    lo = 0.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
        if hi - lo < 1e-6 * hi:
            break
    return hi


def test_damping_stabilizes_continuations_and_the_threshold_grows_with_torque():
    direction = np.array([0.6, -0.5, 0.62])
    direction /= np.linalg.norm(direction)
    thresholds = []
    for s in (0.01, 0.03, 0.1, 0.3):
        sol = solve_dimensional(SC, torque_of(*(s * direction)), W0)
        idx = continuations(sol)
        d_star = critical_damping(sol, idx)
        thresholds.append(d_star)
        res = assess(sol, 1.01 * d_star)
        assert all(res[i].verdict is Verdict.ASYMPTOTICALLY_STABLE for i in idx)
        assert not all(
            assess(sol, 0.98 * d_star)[i].verdict is Verdict.ASYMPTOTICALLY_STABLE for i in idx
        )
        # small torque: the reference damping suffices, and only the continuations are stable
        if s <= 0.03:
            ref = assess(sol, D_REF)
            assert sorted(
                r.index for r in ref if r.verdict is Verdict.ASYMPTOTICALLY_STABLE
            ) == sorted(idx.tolist())
    assert all(b > a for a, b in zip(thresholds, thresholds[1:])), thresholds
    # for small torque the threshold is ~ linear in |T|
    assert thresholds[1] / thresholds[0] == pytest.approx(3.0, rel=0.2)


# ---------------------------------------------------------------------------- nonlinear simulation

SIM_TORQUES = (
    GENERIC_TORQUES
    + [(0.2, -0.15, 0.1), (-0.35, -0.3, 0.2), (0.02, 0.03, -0.01)]  # generic
    + [(0.3, 0, 0), (0, -0.3, 0), (0, 0, 0.5)]  # one axis
    + [(0.2, 0.3, 0), (0, 0.25, -0.2), (-0.3, 0, 0.2)]  # one plane
    + [(0.2, 0.2, 0.1), (0.3, -0.3, -0.2), (0.15, 0.15, 0)]  # |a| = |b|
    + [(0, 0, 0), (0.6, 0.5, 0.4), (1.2, 0.2, -0.3)]
)
assert len(SIM_TORQUES) >= 20

D_SIM = 1.0 * max(MOMENTS) * W0  # strong enough that most stable ones decay within 4 orbits


@pytest.mark.parametrize('abc', SIM_TORQUES)
def test_nonlinear_simulation_agrees_with_the_verdicts(abc):
    T = torque_of(*abc)
    sol = solve_dimensional(SC, T, W0)
    if sol.count == 0:
        pytest.skip('no equilibrium')
    R_eq = sol.equilibria.dcm
    # 1) started exactly, every equilibrium stays put over one orbit
    still = simulate(SC.inertia, T, W0, R_eq, D_SIM)
    assert still.success
    assert still.error.max() < 1e-9
    # 2) started 1e-4 rad off: decays if asymptotically stable, grows if unstable
    res = assess(sol, D_SIM)
    sigma = np.array([r.max_real_part_normalized for r in res])
    verdict = [r.verdict for r in res]
    # horizon: the time for a factor 50 predicted by the eigenvalues, at most 4 orbits;
    # rates too slow for that (and marginal cases) are not simulated
    check = np.abs(sigma) >= np.log(50.0) / (8 * math.pi)
    tau = np.where(check, np.log(50.0) / np.maximum(np.abs(sigma), 1e-12), 0.0)
    if not check.any():
        return
    sel = np.flatnonzero(check)
    # three orthogonal perturbation axes per equilibrium (a random set), released at rest in
    # the orbital frame: an unstable mode cannot hide from all three
    rng = np.random.default_rng(sum(int(1000 * v) * 7**k for k, v in enumerate(abc)) % 2**32)
    frames = Rotation.random(len(sel), random_state=rng).as_matrix()  # columns = axes
    dphi = 1e-4 * np.transpose(frames, (0, 2, 1)).reshape(-1, 3)
    eq = np.repeat(sel, 3)
    horizon = tau[sel].max()
    run = simulate(
        SC.inertia, T, W0, R_eq[eq], D_SIM, perturbation=dphi, duration=horizon / W0, n_samples=600
    )
    assert run.success
    assert np.allclose(run.error[:, 0], 1e-4, rtol=1e-6)
    tt = run.t * W0
    for k, i in enumerate(sel):
        err = run.error[3 * k:3 * k + 3]
        window = tt <= tau[i] + 1e-12
        if verdict[i] is Verdict.ASYMPTOTICALLY_STABLE:
            late = window & (tt >= 0.8 * tau[i])
            assert err[:, late].max() < 0.5e-4, (i, sigma[i])
        else:
            assert verdict[i] is Verdict.UNSTABLE
            assert err[:, window].max() > 5e-4, (i, sigma[i])


def test_attitude_error_is_accurate_for_tiny_angles():
    R = Rotation.random(random_state=5).as_matrix()
    for angle in (1e-12, 1e-9, 1e-4, 1.0, 3.0):
        Q = R @ Rotation.from_rotvec(angle * np.array([0.6, 0.0, 0.8])).as_matrix()
        assert attitude_error(R, Q) == pytest.approx(angle, rel=1e-6)


def test_the_quadruple_shortcut_gives_the_same_verdicts_as_the_pair_search():
    """assess_batch's solver-layout shortcut equals the generic bitwise pair search."""
    from sat_equilibria_ros.core.model import Spacecraft
    from sat_equilibria_ros.core.solve import solve_dimensional

    rng = np.random.default_rng(5)
    w0 = 1.1e-3
    for _ in range(20):
        J = np.diag(rng.uniform(2.0, 12.0, 3))
        if max(np.diag(J)) > sum(np.diag(J)) - max(np.diag(J)):
            continue
        sol = solve_dimensional(Spacecraft(J), rng.normal(size=3) * 2e-6, w0)
        fast = assess_batch(sol, 3e-3)
        slow = assess_batch(sol.equilibria.dcm, 3e-3, inertia=J, mean_motion=w0, quadruples=False)
        assert fast.verdicts == slow.verdicts
        np.testing.assert_allclose(
            fast.eigenvalues_normalized, slow.eigenvalues_normalized, atol=1e-12
        )
        np.testing.assert_allclose(fast.charpoly, slow.charpoly, atol=1e-12)
