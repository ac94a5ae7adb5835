# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
core/uncertainty against closed forms, the scalar solver, scipy and random rays.

The probabilities against closed forms (a torque along a principal axis with Gaussian sigma on
that axis only: the counts change at |a| = 1/2, 3/2, 2 on the axes, seed 000 §3), the
per-sample results against the scalar solver, zero sigma against the deterministic advice, the
unusable samples counted, the Wilson interval against scipy, the fold margin in sigma against
its closed form and against random rays.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from sat_equilibria_ros.core.attitude import rotation_angle
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.regions import classify_batch
from sat_equilibria_ros.core.solve import solve_dimensional
from sat_equilibria_ros.core.stability import assess_batch
from sat_equilibria_ros.core.uncertainty.evaluate import evaluate, nominal
from sat_equilibria_ros.core.uncertainty.margin import abc_covariance, fold_margin_sigma
from sat_equilibria_ros.core.uncertainty.model import STATUS, UncertaintyModel
from sat_equilibria_ros.core.uncertainty.run import chunk_rng, make_job, monte_carlo
from sat_equilibria_ros.core.uncertainty.summary import Tally, wilson
from sat_equilibria_ros.errors import InputError, InvalidInertia
from scipy.stats import binomtest, norm

W0 = 1.1e-3
MOMENTS = (10.0, 12.0, 3.0)
#: seed 000 §2: T_principal = s ⊙ (a, b, c), s = ω0² (C − B, A − C, B − A)
S = W0**2 * np.array([MOMENTS[2] - MOMENTS[1], MOMENTS[0] - MOMENTS[2], MOMENTS[1] - MOMENTS[0]])


def axis_model(axis: int, p0: float, sigma: float, damping: float = 0.02) -> UncertaintyModel:
    T = np.zeros(3)
    T[axis] = p0 * S[axis]
    cov = np.zeros((3, 3))
    cov[axis, axis] = (sigma * abs(S[axis])) ** 2
    return UncertaintyModel(np.diag(MOMENTS), T, W0, torque_cov_nm2=cov, damping=damping)


def closed_form(p0: float, sigma: float) -> dict[int, float]:
    """P(count = k) for p ~ N(p0, σ²) on an axis: 24 for |p| < 1/2, 16 to 3/2, 8 to 2, 0 beyond."""

    def P(lo, hi):
        return norm.cdf((hi - p0) / sigma) - norm.cdf((lo - p0) / sigma)

    return {
        24: P(-0.5, 0.5),
        16: P(0.5, 1.5) + P(-1.5, -0.5),
        8: P(1.5, 2.0) + P(-2.0, -1.5),
        0: P(2.0, math.inf) + P(-math.inf, -2.0),
    }


@pytest.mark.parametrize('axis, p0, sigma', [(0, 0.4, 0.3), (1, 1.2, 0.45), (2, -1.8, 0.3)])
def test_region_probabilities_match_the_closed_form_on_each_axis(axis, p0, sigma):
    # the thresholds themselves, checked independently on the axis
    line = np.linspace(-2.5, 2.5, 50001)
    pts = np.zeros((3, line.size))
    pts[axis] = line
    n = classify_batch(*pts)
    changes = line[1:][np.diff(n) != 0]
    assert np.allclose(np.abs(changes[::2]), [2.0, 1.5, 0.5, 0.5, 1.5, 2.0], atol=1e-4)
    _, rep = monte_carlo(
        make_job(axis_model(axis, p0, sigma), 200_000, seed=axis, regions_only=True)
    )
    expected = closed_form(p0, sigma)
    for k, p in expected.items():
        got = rep['p_count'].get(str(k), {'k': 0, 'n': rep['usable']})
        lo, hi = wilson(got['k'], got['n'], z=4.0)[1:]  # deterministic seed; a 4-sigma interval
        assert lo <= p <= hi, (k, p, got)
    assert sum(v['p'] for v in rep['p_count'].values()) == pytest.approx(1.0)


def test_fold_margin_in_sigma_on_an_axis_is_the_distance_to_the_threshold():
    for p0, sigma, threshold in (
        (0.4, 0.3, 0.5),
        (-0.3, 0.05, -0.5),
        (1.1, 0.2, 1.5),
        (1.8, 0.5, 2.0),
    ):
        assert fold_margin_sigma(axis_model(0, p0, sigma)) == pytest.approx(
            abs(threshold - p0) / sigma, rel=1e-9
        )
    assert math.isinf(fold_margin_sigma(axis_model(0, 0.4, 0.0)))


def test_fold_margin_in_sigma_is_not_beaten_by_random_rays():
    """Mahalanobis metric with a full covariance: no point nearer (in sigma) changes the count."""
    rng = np.random.default_rng(8)
    A = rng.normal(size=(3, 3))
    cov_t = (A @ A.T) * (3e-7) ** 2
    J = Spacecraft.from_tensor(10.2, 11.5, 1.8, 0.05, -0.03, 0.02).inertia
    for T in ([-3.6e-6, 2e-7, 1e-8], [1e-6, -2e-6, 4e-8], [0.0, 0.0, 0.0]):
        model = UncertaintyModel(J, T, W0, torque_cov_nm2=cov_t)
        d = fold_margin_sigma(model)
        assert math.isfinite(d) and d > 0
        p0, cov = abc_covariance(model)
        L = np.linalg.cholesky(cov)
        u = rng.normal(size=(4000, 3))
        u /= np.linalg.norm(u, axis=1)[:, None]
        n0 = int(classify_batch(*p0))
        inside = p0 + (0.999 * d) * (u @ L.T)
        assert np.all(classify_batch(*inside.T) == n0)
        # and it is tight: the count changes within a slightly larger ellipsoid somewhere
        outside = p0 + (1.05 * d) * (rng.normal(size=(200000, 3)) @ L.T) / 1.0
        radius = np.sqrt(np.einsum('ni,ij,nj->n', outside - p0, np.linalg.inv(cov), outside - p0))
        assert np.any(classify_batch(*outside[radius <= 1.05 * d].T) != n0)


def full_model(**kw) -> UncertaintyModel:
    J = Spacecraft.from_tensor(10.2, 11.5, 1.8, 0.05, -0.03, 0.02).inertia
    args = {
        'torque_cov_nm2': np.diag([3e-6, 1e-6, 1e-6]) ** 2,
        'moment_rel_sigma': [0.01, 0.01, 0.02],
        'misalignment_sigma_rad': 0.01,
        'mean_motion_sigma': 2e-5,
        'damping': 5e-3,
        'damping_sigma': 1e-3,
    }
    args.update(kw)
    return UncertaintyModel(J, [-3.6e-6, 2e-7, 1e-8], W0, **args)


def test_every_sample_agrees_with_the_scalar_solver():
    model = full_model()
    nom = nominal(model)
    assert nom.target is not None
    samples = model.sample(600, chunk_rng(1, 0))
    ev = evaluate(samples, nom)
    checked = 0
    for i in range(len(samples)):
        if samples.status[i] != 0:
            with pytest.raises(InvalidInertia):
                Spacecraft(samples.inertia[i])
            continue
        sc = Spacecraft(samples.inertia[i])
        sol = solve_dimensional(sc, samples.torque[i], samples.mean_motion[i])
        assert sol.count == ev.count[i]
        if not sol.count:
            assert not ev.continues[i]
            continue
        angles = rotation_angle(sol.equilibria.dcm, nom.target_dcm)
        j = int(np.argmin(angles))
        mutual = (
            int(np.argmin(rotation_angle(nom.solution.equilibria.dcm, sol.equilibria.dcm[j])))
            == nom.target
        )
        assert mutual == ev.continues[i]
        if mutual:
            assert abs(angles[j] - ev.angle_rad[i]) < 1e-9
            stable = assess_batch(
                sol.equilibria.dcm[j:j + 1],
                samples.damping[i],
                inertia=sc.inertia,
                mean_motion=samples.mean_motion[i],
            ).stable_mask[0]
            assert stable == ev.stable[i]
            checked += 1
    assert checked > 100 and ev.continues.any() and not ev.continues.all()


def test_zero_sigma_reproduces_the_deterministic_advice():
    model = full_model(
        torque_cov_nm2=np.zeros((3, 3)),
        moment_rel_sigma=0.0,
        misalignment_sigma_rad=0.0,
        mean_motion_sigma=0.0,
        damping_sigma=0.0,
    )
    tally, rep = monte_carlo(make_job(model, 5000, seed=4))
    sol = solve_dimensional(model.spacecraft, model.torque_nm, W0)
    stable = assess_batch(sol, 5e-3).stable_mask
    assert rep['nominal']['count'] == sol.count and rep['p_count'] == {
        str(sol.count): rep['p_region']
    }
    assert rep['p_region']['p'] == 1.0 and rep['usable'] == 5000
    assert stable[rep['nominal']['target_index']]
    assert rep['p_target_continues']['p'] == 1.0 and rep['p_target_stable']['p'] == 1.0
    assert all(v < 1e-6 for v in rep['target_angle_deg'].values())
    assert rep['fold_margin_sigma'] is None  # no torque uncertainty: no finite margin


def test_unusable_samples_are_counted_by_reason_never_dropped():
    model = full_model(moment_rel_sigma=0.05, mean_motion_sigma=4e-4, damping_sigma=4e-3)
    tally, rep = monte_carlo(make_job(model, 20000, seed=2, regions_only=True))
    samples = model.sample(20000, chunk_rng(2, 0))
    expected = {
        STATUS[k]: int(v)
        for k, v in enumerate(np.bincount(samples.status, minlength=6))
        if k and v
    }
    assert rep['unusable'] == expected and set(expected) >= {'triangle_inequality'}
    assert rep['usable'] + sum(expected.values()) == rep['samples'] == 20000
    assert sum(v['k'] for v in rep['p_count'].values()) == rep['usable']


def assert_covariance(samples: np.ndarray, cov: np.ndarray) -> None:
    """
    Each entry of the sample covariance within 5 standard errors of the model's.

    Var(ĉ_ij) = (c_ii c_jj + c_ij²)/n for Gaussian samples.
    """
    n = len(samples)
    err = np.sqrt((np.outer(np.diag(cov), np.diag(cov)) + cov**2) / n)
    assert np.all(np.abs(np.cov(samples.T) - cov) <= 5.0 * err + 1e-300)


def test_sampling_is_seeded_and_has_the_model_covariance():
    model = full_model(misalignment_sigma_rad=0.0)
    a = model.sample(200_000, chunk_rng(7, 3))
    b = model.sample(200_000, chunk_rng(7, 3))
    assert np.array_equal(a.torque, b.torque) and np.array_equal(a.moments, b.moments)
    assert not np.array_equal(a.torque, model.sample(10, chunk_rng(7, 4)).torque[:10])
    assert_covariance(a.torque, model.torque_cov_nm2)
    rel = a.moments / model.spacecraft.principal_moments - 1.0
    assert np.allclose(rel.std(axis=0), model.moment_rel_sigma, rtol=0.02)
    # changing the inertia sigma leaves the torque draws alone
    c = full_model(misalignment_sigma_rad=0.0, moment_rel_sigma=0.03).sample(
        200_000, chunk_rng(7, 3)
    )
    assert np.array_equal(a.torque, c.torque)


def test_the_inertia_covariance_form():
    J = Spacecraft.from_tensor(10.2, 11.5, 1.8, 0.05, -0.03, 0.02).inertia
    cov6 = np.diag([0.05, 0.05, 0.01, 0.002, 0.002, 0.002]) ** 2
    model = UncertaintyModel(J, [-3.6e-6, 2e-7, 1e-8], W0, inertia_cov=cov6, damping=5e-3)
    s = model.sample(100_000, chunk_rng(1, 0))
    entries = np.stack(
        [
            s.inertia[:, 0, 0],
            s.inertia[:, 1, 1],
            s.inertia[:, 2, 2],
            s.inertia[:, 0, 1],
            s.inertia[:, 0, 2],
            s.inertia[:, 1, 2],
        ],
        axis=1,
    )
    assert_covariance(entries, cov6)
    ok = s.status == 0
    assert np.allclose(
        np.einsum('nij,nj,nkj->nik', s.frame[ok][:50], s.moments[ok][:50], s.frame[ok][:50]),
        s.inertia[ok][:50],
    )
    assert np.allclose(np.linalg.det(s.frame), 1.0)
    with pytest.raises(InputError):
        UncertaintyModel(J, [0, 0, 0], W0, inertia_cov=cov6, moment_rel_sigma=0.01)


def test_model_validation():
    J = np.diag(MOMENTS)
    for bad in (
        {'torque_cov_nm2': -np.eye(3)},
        {'torque_cov_nm2': np.array([[1, 2, 0], [0, 1, 0], [0, 0, 1.0]])},
        {'moment_rel_sigma': -0.1},
        {'damping': -1.0},
        {'mean_motion_sigma': math.nan},
    ):
        with pytest.raises(InputError):
            UncertaintyModel(J, [0, 0, 0], W0, **bad)
    with pytest.raises(InputError):
        UncertaintyModel(J, [0, 0, 0], 0.0)
    with pytest.raises(InvalidInertia):
        UncertaintyModel(np.diag([1.0, 1.0, 5.0]), [0, 0, 0], W0)


@pytest.mark.parametrize('k, n', [(0, 10), (3, 10), (10, 10), (123, 1000), (5, 100000)])
def test_wilson_interval_is_scipys(k, n):
    ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method='wilson')
    p, lo, hi = wilson(k, n)
    assert (
        p == k / n
        and lo == pytest.approx(ci.low, abs=1e-12)
        and hi == pytest.approx(ci.high, abs=1e-12)
    )


def test_tallies_merge_and_angle_quantiles_are_read_from_the_histogram():
    model = full_model()
    job = make_job(model, 30000, seed=9, chunk=7000)
    tally, rep = monte_carlo(job)
    parts = [
        Tally.of(evaluate(model.sample(size, chunk_rng(9, i)), job.nominal))
        for i, size in job.chunks()
    ]
    merged = sum(parts, Tally())
    assert np.array_equal(merged.counts, tally.counts) and merged.stable == tally.stable
    angles = np.concatenate(
        [
            evaluate(model.sample(size, chunk_rng(9, i)), job.nominal).angle_rad
            for i, size in job.chunks()
        ]
    )
    angles = angles[np.isfinite(angles)]
    for q in (0.5, 0.9, 0.99):
        assert tally.angle_quantile(q) == pytest.approx(np.quantile(angles, q), rel=0.01)


@pytest.mark.slow
def test_fold_margin_at_zero_torque_is_the_minimum_over_directions():
    """
    Zero nominal torque.

    Every gradient vanishes there, so the margin comes from the sampled search polished by the
    projection. Independent check: Nelder–Mead over the direction of the ray from 300 random
    starts' best, the boundary radius bisected.
    """
    from scipy.optimize import minimize

    rng = np.random.default_rng(8)
    A = rng.normal(size=(3, 3))
    J = Spacecraft.from_tensor(10.2, 11.5, 1.8, 0.05, -0.03, 0.02).inertia
    model = UncertaintyModel(J, [0.0, 0.0, 0.0], W0, torque_cov_nm2=(A @ A.T) * (3e-7) ** 2)
    d = fold_margin_sigma(model)
    p0, cov = abc_covariance(model)
    L = np.linalg.cholesky(cov)
    n0 = int(classify_batch(*p0))

    def radius(v):
        step = L @ (v / np.linalg.norm(v))
        lo, hi = 0.0, 6.0
        for _ in range(55):
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if int(classify_batch(*(p0 + mid * step))) != n0 else (mid, hi)
        return hi

    starts = rng.normal(size=(300, 3))
    starts /= np.linalg.norm(starts, axis=1)[:, None]
    ranked = sorted(starts, key=radius)
    seeds = []  # the best starts of distinct directions: the boundary has several sheets
    for v in ranked:
        if all(v @ w < 0.9 for w in seeds):
            seeds.append(v)
        if len(seeds) == 5:
            break
    nm = min(
        minimize(
            radius,
            v,
            method='Nelder-Mead',
            options={'xatol': 1e-10, 'fatol': 1e-12, 'maxiter': 3000},
        ).fun
        for v in seeds
    )
    assert abs(d - nm) <= 1e-6 * nm, (d, nm)
