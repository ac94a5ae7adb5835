# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 21: the torque trend (core/trend.py) and the lead-time forecast (core/forecast/).

Single-axis thresholds (checked against core/regions.py and seed 000 §4: on the a axis with
b = c = 0 the count is 24 for |a| < 1/2, 16 up to 3/2, 8 up to 2, 0 beyond; the seed's
bifurcation values a = −1/2 (the 24-regions merge at b = c = 0), −3/2 (the regions meet at
b = c = 0), −2 (4 equilibria at b = c = 0); the count is even in a there since F0 = 70/27 + 2abc).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from sat_equilibria_ros.core.environment import CircularOrbit
from sat_equilibria_ros.core.forecast import (
    Forecast,
    forecast,
    forecast_from_samples,
    trend_from_samples,
)
from sat_equilibria_ros.core.forecast.interval import fieller, t_quantile
from sat_equilibria_ros.core.forecast.path import follow
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.regions import classify_batch
from sat_equilibria_ros.core.solve import solve_dimensional
from sat_equilibria_ros.core.stability import assess_batch, Verdict
from sat_equilibria_ros.core.trend import (
    fit_trend,
    LinearTrend,
    OUTLIER,
    STEP,
    SUSPECT,
    TorqueTrend,
)
from sat_equilibria_ros.errors import InputError
import yaml

W0 = 1.1e-3
DAMPING = 5e-3
CONFIG = Path(__file__).resolve().parents[2] / 'config' / 'microsat_500km.yaml'


def _rotated_spacecraft() -> Spacecraft:
    """Moments 10, 12, 3 kg·m² about axes rotated from the body's (the frames are exercised)."""
    c, s = math.cos(0.3), math.sin(0.3)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ np.array(
        [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
    )
    return Spacecraft(R @ np.diag([10.0, 12.0, 3.0]) @ R.T)


SC = _rotated_spacecraft()


def _ramp_samples(sc: Spacecraft, axis: int, a0: float, rate: float, t: np.ndarray) -> np.ndarray:
    """Body-frame torques whose dimensionless component ``axis`` is a0 + rate·t, the others 0."""
    s = sc.torque_scale(W0)
    P = sc.body_from_principal
    abc = np.zeros((t.shape[0], 3))
    abc[:, axis] = a0 + rate * t
    return (abc * s) @ P.T


# -- the trend ---------------------------------------------------------------------------------


def test_fit_is_exact_on_a_line_and_its_covariance_follows_the_noise():
    t = np.linspace(-50.0, 0.0, 26)
    x = np.stack([1e-6 + 2e-9 * t, -3e-7 + 0 * t, 5e-8 - 1e-10 * t], axis=1)
    est = fit_trend(t, x)
    assert est.t_ref_s == 0.0 and est.dof == 24
    np.testing.assert_allclose(est.value, [1e-6, -3e-7, 5e-8], rtol=1e-12, atol=1e-20)
    np.testing.assert_allclose(est.rate, [2e-9, 0.0, -1e-10], rtol=1e-9, atol=1e-22)
    assert np.all(np.abs(est.covariance) < 1e-36)
    # noise: the rate's standard error is σ/√(Σu²)
    rng = np.random.default_rng(3)
    noisy = fit_trend(t, x + rng.normal(0.0, 1e-9, x.shape))
    su = math.sqrt(float(((t - t.mean()) ** 2).sum()))
    sd = np.sqrt(np.diag(noisy.covariance))
    np.testing.assert_allclose(sd[3:], 1e-9 / su, rtol=0.5)
    moved = noisy.shifted(-10.0)
    np.testing.assert_allclose(moved.value, noisy.at(-10.0))


def test_fit_refuses_unusable_samples():
    t = np.array([0.0, 1.0, 2.0])
    x = np.zeros((3, 3))
    with pytest.raises(InputError, match='at least 3'):
        fit_trend(t[:2], x[:2])
    with pytest.raises(InputError, match='non-decreasing'):
        fit_trend(np.array([0.0, 2.0, 1.0]), x)
    with pytest.raises(InputError, match='finite'):
        fit_trend(t, np.where(np.eye(3, dtype=bool), np.nan, 0.0))
    with pytest.raises(InputError, match='one time'):
        fit_trend(np.zeros(3), x)


def test_stream_window_outlier_and_step():
    rng = np.random.default_rng(7)
    tr = TorqueTrend(window_s=100.0)
    sigma = 1e-9
    for k in range(200):
        t = float(k)
        tr.add(t, [1e-7 + 1e-10 * t, 0.0, 0.0] + rng.normal(0.0, sigma, 3))
    est = tr.estimate()
    assert est is not None and est.n_samples == 101  # the window: t ≥ 199 − 100
    assert abs(est.rate[0] - 1e-10) < 4.0 * math.sqrt(est.covariance[3, 3])
    # one spike: held back, then dropped as an outlier; the trend does not move
    assert tr.add(200.0, [1e-6, 0.0, 0.0]) == SUSPECT
    assert tr.add(201.0, [1e-7 + 1e-10 * 201.0, 0.0, 0.0]) == OUTLIER
    after = tr.estimate()
    assert after is not None and tr.outliers == 1
    assert abs(after.rate[0] - est.rate[0]) < 3 * math.sqrt(est.covariance[3, 3])
    # a step (a thruster event): restarted after STEP_COUNT samples, on the new level
    results = [tr.add(202.0 + k, [5e-7 + 1e-10 * (202.0 + k), 0.0, 0.0]) for k in range(3)]
    assert results == [SUSPECT, SUSPECT, STEP] and tr.restarts == 1 and tr.n_samples == 3
    restarted = tr.estimate()
    assert restarted is not None and restarted.value[0] == pytest.approx(
        5e-7 + 1e-10 * 204.0, rel=1e-9
    )
    with pytest.raises(InputError, match='older'):
        tr.add(100.0, [0.0, 0.0, 0.0])
    tr.reset()
    assert tr.estimate() is None
    with pytest.raises(InputError):
        LinearTrend(window_s=0.0)
    with pytest.raises(InputError):
        tr.add(300.0, [math.inf, 0.0, 0.0])


# -- closed form: single-axis thresholds -------------------------------------------------------


@pytest.mark.parametrize('axis', [0, 1, 2])
@pytest.mark.parametrize(
    'a0, threshold, after',
    [(0.1, 0.5, 'R16'), (0.6, 1.5, 'R8'), (1.6, 2.0, 'R0'), (-0.1, -0.5, 'R16')],
)
def test_ramp_crosses_the_single_axis_thresholds_at_the_known_times(axis, a0, threshold, after):
    rate = math.copysign(1e-4, threshold)  # per second
    t = np.linspace(-100.0, 0.0, 11)
    est = fit_trend(t, _ramp_samples(SC, axis, a0, rate, t))
    f = forecast(SC, W0, est, damping=DAMPING, horizon_s=30_000.0, regions_only=True)
    truth = (threshold - a0) / rate
    assert f.time_to_region_change_s == pytest.approx(truth, rel=1e-6)
    assert (
        f.time_to_region_change_low_s
        <= f.time_to_region_change_s
        <= f.time_to_region_change_high_s
    )
    assert (
        f.time_to_region_change_high_s - f.time_to_region_change_low_s < 1e-6 * truth
    )  # noise-free: a point
    assert f.region_after == after and f.complete


def test_target_loss_at_a_fold_and_by_stability():
    """
    Moments 10, 12, 3 along b.

    The stable targets vanish at the fold b = 3/2 (t = 14000 s); along a they lose asymptotic
    stability at a ≈ 1.478, before the fold at 3/2 (checked independently: the continuation exists
    on both sides, assess_batch changes its verdict).
    """
    sc = Spacecraft.from_principal(10.0, 12.0, 3.0)
    t = np.linspace(-100.0, 0.0, 11)
    est_b = fit_trend(t, _ramp_samples(sc, 1, 0.1, 1e-4, t))
    f = forecast(sc, W0, est_b, damping=DAMPING, horizon_s=30_000.0)
    assert f.target_index is not None and f.cause == 'fold'
    assert f.time_to_target_loss_s == pytest.approx(14_000.0, rel=1e-6)
    assert f.time_to_region_change_s == pytest.approx(4_000.0, rel=1e-6)

    est_a = fit_trend(t, _ramp_samples(sc, 0, 0.1, 1e-4, t))
    f = forecast(sc, W0, est_a, damping=DAMPING, horizon_s=30_000.0)
    assert f.cause == 'stability' and 4_000.0 < f.time_to_target_loss_s < 14_000.0
    t_loss = f.time_to_target_loss_s
    # the continuation from now to just before and just after, independently
    sol0 = solve_dimensional(sc, est_a.value, W0)
    prev, idx = np.asarray(sol0.equilibria.dcm), f.target_index
    for tt in np.linspace(0.0, t_loss * (1 - 1e-6), 400):
        eq = np.asarray(solve_dimensional(sc, est_a.at(tt), W0).equilibria.dcm)
        idx = follow(prev, idx, eq)
        assert idx is not None
        prev = eq
    verdicts = []
    for tt in (t_loss * (1 - 1e-6), t_loss * (1 + 1e-6)):
        eq = np.asarray(solve_dimensional(sc, est_a.at(tt), W0).equilibria.dcm)
        j = follow(prev, idx, eq)
        assert j is not None
        verdicts.append(
            assess_batch(
                eq[j:j + 1], DAMPING, inertia=sc.inertia, mean_motion=W0, torque=est_a.at(tt)
            ).verdicts[0]
        )
    assert (
        verdicts[0] is Verdict.ASYMPTOTICALLY_STABLE
        and verdicts[1] is not Verdict.ASYMPTOTICALLY_STABLE
    )


# -- coverage of the 95 % interval -------------------------------------------------------------


def _noisy_trend(rng: np.random.Generator, sc: Spacecraft, t: np.ndarray, sigma_abc: float):
    x = _ramp_samples(sc, 0, 0.1, 1e-4, t)
    s = sc.torque_scale(W0)
    noise = (rng.normal(0.0, sigma_abc, x.shape) * s) @ sc.body_from_principal.T
    return fit_trend(t, x + noise)


def test_interval_machinery_covers_the_truth_in_95_percent_of_1000_seeded_trends():
    """
    1,000 seeded noisy trends of the ramp a = 0.1 + 1e-4 t (truth: a = 1/2 at 4000 s).

    The 4000 s count from the last sample. Tested: the crossing of each estimated path with the
    fold's tangent plane a = 1/2 (the cheap crossing function) and its Fieller interval
    (``interval.fieller``, the quantile of the trend's n − 2 degrees of freedom) — the full
    forecasts' agreement with this machinery is the next test.
    """
    t = np.linspace(-1000.0, 0.0, 50)
    s = SC.torque_scale(W0)
    normal = SC.body_from_principal @ (np.array([1.0, 0.0, 0.0]) / s)  # ∂a/∂τ_body
    covered = 0
    for seed in range(1000):
        est = _noisy_trend(np.random.default_rng(seed), SC, t, 0.006)
        a_hat, a_rate = float(normal @ est.value), float(normal @ est.rate)
        t_hat = (0.5 - a_hat) / a_rate
        low, high = fieller(
            normal, est.at(t_hat), est.value, est.rate, est.covariance, t_quantile(0.95, est.dof)
        )
        assert low <= t_hat <= high
        covered += low <= 4000.0 <= high
    assert 920 <= covered <= 980, covered


def test_1000_full_forecasts_cover_the_truth_in_95_percent_and_agree_with_the_machinery():
    """
    The same ramp, 1,000 seeded runs of the whole region forecast.

    The forecast: grid, bisection on classify_batch, the fold's closed-form normal, Fieller. Its
    95 % interval covers the truth (4000 s) in 95 ± 3 % of them (~12 ms a forecast).
    """
    t = np.linspace(-1000.0, 0.0, 50)
    covered = 0
    runs = 1000
    for seed in range(runs):
        est = _noisy_trend(np.random.default_rng(10_000 + seed), SC, t, 0.006)
        f = forecast(SC, W0, est, horizon_s=30_000.0, regions_only=True)
        s = SC.torque_scale(W0)
        normal = SC.body_from_principal @ (np.array([1.0, 0.0, 0.0]) / s)
        t_plane = (0.5 - float(normal @ est.value)) / float(normal @ est.rate)
        assert f.time_to_region_change_s == pytest.approx(
            t_plane, rel=2e-3
        )  # the fold: a = 1/2 + O(b², c²)
        covered += f.time_to_region_change_low_s <= 4000.0 <= f.time_to_region_change_high_s
    assert 920 <= covered <= 980, covered


# -- the demo's leak profile -------------------------------------------------------------------


def test_demo_profile_forecast_at_1_5_orbits_puts_the_24_to_16_crossing_at_2_23_orbits():
    params = yaml.safe_load(CONFIG.read_text())
    adv = params['/**']['ros__parameters']
    scp = params['simulated_spacecraft']['ros__parameters']
    ds = params['disturbance_source']['ros__parameters']
    orbit = CircularOrbit.from_altitude(adv['orbit']['altitude_m'], mu=adv['orbit']['mu'])
    period = orbit.period_s
    sc = Spacecraft.from_tensor(*scp['inertia_tensor'])
    T0, T1 = np.array(ds['torque_nm']), np.array(ds['torque_end_nm'])
    ramp = ds['ramp_orbits'] * period

    def leak(t: np.ndarray) -> np.ndarray:  # ros/demo.py DisturbanceSource.torque
        return T0 + (T1 - T0) * np.clip(t / ramp, 0.0, 1.0)[:, None]

    ts = np.arange(0.0, 1.5 * period + 1e-6, 60.0)  # the demo's 60 s steps up to 1.5 orbits
    f = forecast_from_samples(
        sc,
        orbit.mean_motion,
        ts,
        leak(ts),
        window_s=0.5 * period,
        damping=scp['damping'],
        horizon_s=5.0 * period,
    )
    assert f.region_now == 'R24' and f.region_after == 'R16'
    at = (ts[-1] + f.time_to_region_change_s) / period
    assert abs(at - 2.23) <= 0.05 * 2.23
    # and exactly where the profile itself crosses (bisected on the classifier)
    lo, hi = ts[-1], 3.0 * period
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        abc = sc.dimensionless_torque(leak(np.array([mid]))[0], orbit.mean_motion)
        lo, hi = (mid, hi) if int(classify_batch(*abc)) == 24 else (lo, mid)
    assert ts[-1] + f.time_to_region_change_s == pytest.approx(hi, rel=1e-6)


# -- the result's forms, the budget, validation ------------------------------------------------


def test_values_and_json_write_none_consistently():
    t = np.linspace(-100.0, 0.0, 11)
    est = fit_trend(
        t, _ramp_samples(SC, 0, 0.1, 1e-5, t)
    )  # a = 1/2 in 40000 s: beyond a 1000 s horizon
    f = forecast(SC, W0, est, damping=DAMPING, horizon_s=1000.0)
    assert isinstance(f, Forecast) and f.time_to_region_change_s is None and f.region_after is None
    v = f.values()
    assert all(isinstance(x, str) for x in v.values())
    assert v['time_to_region_change_s'] == '' and v['forecast_horizon_s'] == '1000'
    assert all(k.endswith('_s') for k in v if k.startswith('time_to_'))
    assert not any(x in ('inf', 'nan', 'None') for x in v.values())
    d = f.as_dict()
    assert d['time_to_region_change_s'] is None and d['region_now'] == 'R24'


def test_a_tiny_budget_gives_an_incomplete_but_honest_answer():
    t = np.linspace(-100.0, 0.0, 11)
    est = fit_trend(t, _ramp_samples(SC, 0, 0.1, 1e-4, t))
    f = forecast(SC, W0, est, damping=DAMPING, horizon_s=30_000.0, budget_s=1e-9)
    assert not f.complete
    if f.time_to_region_change_s is not None:  # the early end of a bracket holding the truth
        assert f.time_to_region_change_s <= 4000.0 <= f.time_to_region_change_high_s


def test_inputs_are_refused_before_any_work():
    t = np.linspace(-100.0, 0.0, 11)
    x = _ramp_samples(SC, 0, 0.1, 1e-4, t)
    est = fit_trend(t, x)
    for kw in (
        {'horizon_s': 0.0},
        {'horizon_s': math.inf},
        {'budget_s': -1.0},
        {'confidence': 1.0},
        {'target_dcm': np.full((3, 3), np.nan)},
    ):
        with pytest.raises(InputError):
            forecast(SC, W0, est, **kw)
    with pytest.raises(InputError):
        forecast(SC, -1.0, est)
    with pytest.raises(InputError, match='equal'):
        forecast(Spacecraft.from_principal(10.0, 10.0, 3.0), W0, est)
    with pytest.raises(InputError, match='non-decreasing'):
        trend_from_samples(t[::-1], x)
    with pytest.raises(InputError, match='at least 3'):
        trend_from_samples(t[:2], x[:2])
    with pytest.raises(InputError, match='at least 3'):
        trend_from_samples(t, x, window_s=15.0)  # two samples in the last 15 s
    with pytest.raises(InputError, match='finite'):
        trend_from_samples(t, np.where(x == x[3, 0], np.nan, x))
