# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Stability verdicts with error bounds (issue 17.1): no verdict decided by rounding.

The oracle is independent of the package's formulas: ``test/oracles/linearization_mp``
differentiates the full nonlinear equations of motion in mpmath (central differences at
60–80 digits) at the equilibrium polished there.  A decided verdict must agree with it;
where double precision cannot decide, the verdict is ``undecided`` (or decided in higher
precision), never a guess; mirror partners always share one verdict.
"""

from __future__ import annotations

import numpy as np
import pytest
from sat_equilibria_ros.advisor.engine import AdvisorEngine, EngineConfig, Level
from sat_equilibria_ros.core import stability_mp
from sat_equilibria_ros.core.environment import CircularOrbit, TidalEnvironment
from sat_equilibria_ros.core.gyrostat import assess_gyrostat, solve_gyrostat
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.stability import DEFAULT_TOL, Verdict
from sat_equilibria_ros.core.verdicts import (
    balance,
    CODE_MARGINAL,
    CODE_STABLE,
    CODE_UNDECIDED,
    CODE_UNSTABLE,
    eigen_bounds,
    join_mirrors,
    mirror_partners,
    verdict_codes,
)

from ..oracles.linearization_mp import max_real_part_mp

# the hostile review's repro (issue 17): a tilted tensor, a small torque, 500 km, damping 5e-3
SC = Spacecraft.from_tensor(10.2, 11.5, 1.8, 0.05, -0.03, 0.02)
ENV = TidalEnvironment.circular(CircularOrbit.from_altitude(500e3).mean_motion)
TORQUE = np.array([-3.6e-6, 2e-7, 1e-8])
DAMPING = 5e-3


def _agrees(verdict: Verdict, truth: float, tol: float = DEFAULT_TOL) -> bool:
    """
    Check that a decided verdict agrees with the oracle's largest Re λ/ω0.

    An undecided verdict checks nothing (it agrees with any value).
    """
    if verdict is Verdict.ASYMPTOTICALLY_STABLE:
        return truth < -tol
    if verdict is Verdict.UNSTABLE:
        return truth > tol
    if verdict is Verdict.MARGINAL:
        return abs(truth) <= tol
    return True


def _check_solution(sol, damping, dps=60, escalate=4):
    stab = assess_gyrostat(sol, damping, escalate=escalate)
    truths = [
        max_real_part_mp(
            sol.spacecraft.inertia,
            sol.rotor_momentum,
            sol.torque_body,
            ENV.tidal,
            ENV.mean_motion,
            damping,
            R,
            dps=dps,
        )
        for R in sol.equilibria.dcm
    ]
    for i, (v, t) in enumerate(zip(stab.verdicts, truths)):
        lo, hi = stab.interval[i]
        assert _agrees(v, t), (i, v, t, lo, hi)
        assert lo <= t + 1e-12 * max(1.0, abs(t)) and t - 1e-12 * max(1.0, abs(t)) <= hi, (
            i,
            lo,
            t,
            hi,
        )
    partner = mirror_partners(sol.equilibria.dcm)
    assert all(stab.verdicts[i] is stab.verdicts[j] for i, j in enumerate(partner.tolist()))
    return stab, truths


def test_repro_unstable_pair_is_not_called_stable():
    """
    K = (1e6, 6e5, 2e5) N·m·s.

    #6 and #7 were called asymptotically stable (the node published #6); the truth is max Re λ =
    +3.05e-9 ω0, unstable by the ±1e-9 band.
    """
    sol = solve_gyrostat(SC, [1e6, 6e5, 2e5], ENV, TORQUE)
    stab, truths = _check_solution(sol, DAMPING, dps=80)
    unstable_small = [i for i, t in enumerate(truths) if DEFAULT_TOL < t < 1e-8]
    assert len(unstable_small) == 2
    assert all(
        stab.verdicts[i] is Verdict.UNSTABLE for i in unstable_small
    )  # decided in higher precision
    # without the higher precision they are undecided — never stable
    plain = assess_gyrostat(sol, DAMPING, escalate=0)
    assert all(plain.verdicts[i] is Verdict.UNDECIDED for i in unstable_small)
    assert not any(plain.stable_mask[unstable_small])


def test_repro_mirror_pair_gets_one_verdict():
    """
    K = (5e7, 3e7, 1e7).

    A mirror pair got +4.1e-8 / −4.5e-8 (opposite verdicts); the truth for both is −1.08e-10 ω0,
    inside the band: marginal.
    """
    sol = solve_gyrostat(SC, [5e7, 3e7, 1e7], ENV, TORQUE)
    stab, truths = _check_solution(sol, DAMPING, dps=80)
    inside = [i for i, t in enumerate(truths) if abs(t) <= DEFAULT_TOL]
    assert len(inside) >= 2
    assert all(stab.verdicts[i] is Verdict.MARGINAL for i in inside)


@pytest.mark.parametrize('magnitude', [1.0, 1e2, 1e4, 1e5, 1e6, 1e7, 1e8])
def test_sweep_of_rotor_momenta_no_decided_verdict_disagrees(magnitude):
    """
    |k| from 1 to 1e8 N·m·s in seeded random directions.

    Every decided verdict agrees with the high-precision linearization of the nonlinear equations,
    mirror pairs agree.
    """
    rng = np.random.default_rng(int(np.log10(magnitude)) + 17)
    direction = rng.normal(size=3)
    k = magnitude * direction / np.linalg.norm(direction)
    sol = solve_gyrostat(SC, k, ENV, TORQUE)
    assert sol.count > 0
    stab, _ = _check_solution(sol, DAMPING, dps=60)
    # with higher precision available, what remains undecided is at most a pair per budget overrun
    assert stab.undecided_mask.sum() <= max(0, sol.count - 8)


def test_engine_never_targets_an_undecided_equilibrium_and_warns(monkeypatch):
    """
    When higher precision cannot help, the verdict stays undecided.

    Here the higher precision's polish reports failure. The undecided equilibrium is counted
    apart, never the target, WARN with the reason.
    """
    monkeypatch.setattr(stability_mp, 'max_real_part_interval_mp', lambda *a, **k: None)
    engine = AdvisorEngine(EngineConfig(mean_motion=ENV.mean_motion, damping=DAMPING))
    advice = engine.advise(SC, TORQUE, None, np.array([1e6, 6e5, 2e5]))
    assert advice.undecided_count >= 2
    assert advice.target_index is None or not advice.stability.undecided_mask[advice.target_index]
    assert advice.level is Level.WARN and 'undecided' in advice.message
    assert advice.values()['undecided_count'] == str(advice.undecided_count)


# ------------------------------------------------------------------ the bound's machinery


def test_balance_is_an_exact_similarity():
    rng = np.random.default_rng(3)
    A = rng.normal(size=(20, 6, 6)) * np.exp2(rng.integers(-30, 30, size=(20, 1, 6)))
    B, d = balance(A)
    assert np.all(np.log2(d) == np.round(np.log2(d)))  # powers of two: no rounding
    np.testing.assert_array_equal(B, A * d[:, None, :] / d[:, :, None])
    assert np.all(np.linalg.norm(B, axis=(1, 2)) <= np.linalg.norm(A, axis=(1, 2)) * (1 + 1e-12))


def test_bounds_cover_the_true_eigenvalues_of_a_perturbed_matrix():
    """
    The first-order bound covers the eigenvalues' true movement under a perturbation.

    The perturbation has the size claimed (a random E with |E| ≤ F element-wise); the matrices
    are well- and ill-conditioned ones.
    """
    rng = np.random.default_rng(5)
    for scale in (1.0, 1e4, 1e8):
        A = rng.normal(size=(30, 6, 6))
        A[:, 3:, 3:] *= scale
        F = np.full(A.shape, 1e-10)
        ev, b = eigen_bounds(A, F)
        E = rng.uniform(-1, 1, size=A.shape) * F
        moved = np.linalg.eigvals(A + E)
        for i in range(len(A)):
            for lam, bound in zip(ev[i], b[i]):
                assert np.min(np.abs(moved[i] - lam)) <= bound * 1.01 + 1e-300


def test_a_defective_matrix_is_undecided():
    """A Jordan block at −1e-9·0.5 (inside the band's edge region): κ = ∞ to working precision."""
    A = np.zeros((1, 6, 6))
    A[0] = np.diag([-5e-10] * 6) + np.diag([1.0] * 5, 1)
    ev, b = eigen_bounds(A)
    lo, hi = (ev.real - b).max(axis=1), (ev.real + b).max(axis=1)
    assert verdict_codes(lo, hi, DEFAULT_TOL)[0] == CODE_UNDECIDED


def test_verdict_rule_on_intervals():
    lo = np.array([2e-9, -3e-9, -5e-10, -2e-9, 5e-10])
    hi = np.array([3e-9, -2e-9, 5e-10, 5e-10, 2e-9])
    assert verdict_codes(lo, hi, 1e-9).tolist() == [
        CODE_UNSTABLE,
        CODE_STABLE,
        CODE_MARGINAL,
        CODE_UNDECIDED,
        CODE_UNDECIDED,
    ]


def test_mirror_intervals_are_intersected_or_joined():
    lo, hi = np.array([-1.0, -0.5, 0.0]), np.array([1.0, 2.0, 0.1])
    nlo, nhi = join_mirrors(lo, hi, np.array([1, 0, 2]))
    assert nlo.tolist() == [-0.5, -0.5, 0.0] and nhi.tolist() == [1.0, 1.0, 0.1]
    nlo, nhi = join_mirrors(np.array([0.0, 2.0]), np.array([1.0, 3.0]), np.array([1, 0]))
    assert nlo.tolist() == [0.0, 0.0] and nhi.tolist() == [3.0, 3.0]  # disjoint: the union


@pytest.mark.parametrize('point', [None, 'L1', 'L4'])
def test_stiffness_is_the_jacobian_of_the_torque_balance(point):
    """
    The analytic K of stability_error against central differences.

    The differences are those of environment.equilibrium_residual, on random attitudes, a full
    tensor and a rotor.
    """
    from sat_equilibria_ros.core.stability_error import stiffness
    from scipy.spatial.transform import Rotation

    env = ENV if point is None else TidalEnvironment.libration(point)
    rng = np.random.default_rng(11)
    R = Rotation.random(5, random_state=rng).as_matrix()
    k = np.array([0.3, -0.2, 0.5])
    h = 1e-6
    K = stiffness(env, SC.inertia, k, R)
    for j in range(3):
        e = np.zeros(3)
        e[j] = h
        Rp = R @ Rotation.from_rotvec(e).as_matrix()
        Rm = R @ Rotation.from_rotvec(-e).as_matrix()
        fd = (
            env.equilibrium_residual(Rp, SC.inertia, k, TORQUE)
            - env.equilibrium_residual(Rm, SC.inertia, k, TORQUE)
        ) / (2 * h)
        np.testing.assert_allclose(K[:, :, j], fd, rtol=1e-6, atol=1e-8 * np.abs(K).max())
