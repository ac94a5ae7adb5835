# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``forecast``: lead times from a torque trend.

``forecast_from_samples``: the same from recorded torque samples (issue 21, items 2 and 4).

Along τ(t) = τ0 + τ̇ t (the trend, inertia held at its current value) the forecast finds, each
as the first crossing along the path (``path``: a grid, then bracket and bisect to 1e-9
relative in time), (a) the time the target is lost — it vanishes at a fold or stops being
asymptotically stable — and (b) the time the region (the number of equilibria, seed 000
§3–§4) changes, and gives each an interval from the trend's covariance (``interval``:
Fieller on the boundary's tangent plane).  The work stops at ``budget_s`` of wall time: the
region first (milliseconds), then the target (a scalar solve and assessment per bisection
step, ~4 ms each), then the intervals.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numpy.typing import NDArray

from .interval import fieller, fold_normal, stability_normal, t_quantile
from .path import Bracket, count_after, loss_cause, region_crossing, target_crossing, TorquePath
from .result import FOLD, Forecast
from ..attitude import rotation_angle
from ..environment import check_mean_motion
from ..model import Spacecraft
from ..regions import region_label
from ..solve import EquilibriumSolution, solve_dimensional, Status
from ..stability import assess_batch, DampingModel
from ..trend import MIN_SAMPLES, TorqueTrend, TrendEstimate
from ...errors import InputError

FloatArray = NDArray[np.float64]

#: default horizon (s) and wall-time budget (s)
DEFAULT_HORIZON_S = 86_400.0
DEFAULT_BUDGET_S = 2.0
#: the most samples ``forecast_from_samples`` takes
MAX_SAMPLES_IN = 1_000_000


def _matrix(value: object, what: str) -> FloatArray | None:
    if value is None:
        return None
    m = np.asarray(value, dtype=float)
    if m.shape != (3, 3) or not np.isfinite(m).all():
        raise InputError(f'{what} must be a finite 3x3 DCM')
    return m


def _check(trend: TrendEstimate, horizon_s: float, budget_s: float, confidence: float) -> None:
    if trend.value.shape != (3,) or trend.rate.shape != (3,) or trend.covariance.shape != (6, 6):
        raise InputError('the torque trend must have 3 values, 3 rates and a 6x6 covariance')
    if not (
        np.isfinite(trend.value).all()
        and np.isfinite(trend.rate).all()
        and np.isfinite(trend.covariance).all()
    ):
        raise InputError('the torque trend has non-finite values')
    if not (math.isfinite(horizon_s) and horizon_s > 0.0):
        raise InputError(f'the horizon must be a positive number of seconds, got {horizon_s!r}')
    if not (math.isfinite(budget_s) and budget_s > 0.0):
        raise InputError(f'the time budget must be a positive number of seconds, got {budget_s!r}')
    if not 0.0 < confidence < 1.0:
        raise InputError(f'the confidence must lie in (0, 1), got {confidence!r}')


def _choose_target(
    path: TorquePath,
    eq0: FloatArray,
    target_dcm: FloatArray | None,
    attitude_dcm: FloatArray | None,
    solution: EquilibriumSolution,
) -> int | None:
    """
    Choose the target equilibrium as ``advisor.tracking`` does at start; None: none.

    The target in force (the equilibrium nearest it), else the asymptotically stable one
    nearest the attitude (identity).
    """
    if eq0.shape[0] == 0:
        return None
    if target_dcm is not None:
        return int(np.argmin(rotation_angle(eq0, target_dcm)))
    stable = assess_batch(solution, path.damping).stable_mask
    if not stable.any():
        return None
    ref = np.eye(3) if attitude_dcm is None else attitude_dcm
    return int(np.argmin(np.where(stable, rotation_angle(eq0, ref), np.inf)))


def _bounds(
    path: TorquePath,
    trend: TrendEstimate,
    bracket: Bracket,
    normal: FloatArray | None,
    q: float,
    horizon_s: float,
) -> tuple[float, float | None, float | None]:
    """
    (time, low, high).

    The Fieller interval (the time itself without a normal), holding the time and, unconverged, the
    bracket; a high beyond the horizon is None.
    """
    t = bracket.time_s
    low, high = t, t
    if normal is not None and t > 0.0:
        low, high = fieller(normal, path.torque(t), path.torque0, path.rate, trend.covariance, q)
    low, high = min(low, bracket.lo, t), max(high, bracket.hi, t)
    return t, max(low, 0.0), (high if high <= horizon_s else None)


def forecast(
    spacecraft: Spacecraft,
    mean_motion: float,
    trend: TrendEstimate,
    *,
    damping: object = None,
    horizon_s: float = DEFAULT_HORIZON_S,
    target_dcm: object = None,
    attitude_dcm: object = None,
    budget_s: float = DEFAULT_BUDGET_S,
    confidence: float = 0.95,
    regions_only: bool = False,
) -> Forecast:
    """
    Lead times along the extrapolated torque (module docstring; ``Forecast`` for the fields).

    ``trend``: the body-frame torque trend (N·m, N·m/s, its 6×6 covariance; times from its
    ``t_ref_s``); ``spacecraft`` (inertia held) at ``mean_motion`` ω0 (rad/s); ``damping``
    (N·m·s: None, D or a 3×3 matrix in body axes); ``target_dcm`` the target in force (body
    frame, rows orbital X, Y, Z), else the stable equilibrium nearest ``attitude_dcm``
    (identity); ``horizon_s`` how far to look (s); ``budget_s`` wall time (s).  Raises
    ``InputError`` for any input that cannot be used, before the work starts.
    ``regions_only``: the region change alone (no target: its fields None; much faster).
    """
    start = time.perf_counter()
    _check(trend, float(horizon_s), float(budget_s), float(confidence))
    w0 = check_mean_motion(mean_motion)
    D = DampingModel.of(damping)  # type: ignore[arg-type]
    target_m, attitude_m = _matrix(target_dcm, 'target_dcm'), _matrix(attitude_dcm, 'attitude_dcm')
    if spacecraft.equal_moments():
        raise InputError('two principal moments are equal: no isolated equilibria to forecast')
    spacecraft.dimensionless_torque(trend.value, w0)  # overflowing torques raise here
    deadline = start + float(budget_s)
    path = TorquePath(spacecraft, w0, trend.value.copy(), trend.rate.copy(), D)
    sol0 = solve_dimensional(spacecraft, trend.value, w0)
    if sol0.status is not Status.ISOLATED:
        raise InputError(f'no isolated equilibria now: {sol0.message}')
    eq0 = np.asarray(sol0.equilibria.dcm, dtype=float)
    region_now = region_label(sol0.count, bool(np.any(sol0.equilibria.degenerate)))
    q = t_quantile(confidence, trend.dof if trend.dof > 0 else None)
    grid = path.grid(float(horizon_s))
    complete = True

    _, region = region_crossing(path, grid, deadline)
    rc: tuple[float, float | None, float | None] | None = None
    region_after = None
    if region is not None:
        complete &= region.converged
        region_after = region_label(n := count_after(path, region.time_s), n % 8 != 0)
        normal = fold_normal(path, region.time_s) if time.perf_counter() < deadline else None
        rc = _bounds(path, trend, region, normal, q, float(horizon_s))

    index = None if regions_only else _choose_target(path, eq0, target_m, attitude_m, sol0)
    tl: tuple[float, float | None, float | None] | None = None
    cause = None
    if index is not None:
        crossing, searched = target_crossing(path, grid, eq0, index, deadline)
        complete &= searched
        if crossing is not None:
            complete &= crossing.bracket.converged
            cause = loss_cause(path, crossing)
            lo_dcm = crossing.lo_equilibria[crossing.lo_index]
            normal = None
            if time.perf_counter() < deadline and crossing.bracket.hi > 0.0:
                normal = (
                    fold_normal(path, crossing.bracket.time_s, lo_dcm)
                    if cause == FOLD
                    else stability_normal(
                        path, crossing.bracket.lo, crossing.lo_equilibria, crossing.lo_index
                    )
                )
            tl = _bounds(path, trend, crossing.bracket, normal, q, float(horizon_s))
    tl_t, tl_low, tl_high = tl if tl is not None else (None, None, None)
    rc_t, rc_low, rc_high = rc if rc is not None else (None, None, None)
    return Forecast(
        horizon_s=float(horizon_s),
        time_to_target_loss_s=tl_t,
        time_to_target_loss_low_s=tl_low,
        time_to_target_loss_high_s=tl_high,
        cause=cause,
        time_to_region_change_s=rc_t,
        time_to_region_change_low_s=rc_low,
        time_to_region_change_high_s=rc_high,
        region_now=region_now,
        region_after=region_after,
        target_index=index,
        confidence=float(confidence),
        complete=complete,
        elapsed_s=time.perf_counter() - start,
        trend=trend,
    )


def trend_from_samples(
    t_s: object, torques_nm: object, window_s: float | None = None
) -> tuple[TrendEstimate, TorqueTrend]:
    """
    Estimate the trend of body-frame torque samples (N·m) at times ``t_s`` (s, non-decreasing).

    The samples are streamed through ``TorqueTrend`` (a step restarts it, outliers are dropped)
    over the last ``window_s`` seconds (default: all).  ``InputError`` for anything unusable:
    more than ``MAX_SAMPLES_IN`` rows, non-finite values, times going back, fewer than 3
    samples in the window, a zero time span.
    """
    t = np.asarray(t_s, dtype=float).reshape(-1)
    X = np.asarray(torques_nm, dtype=float)
    if t.shape[0] > MAX_SAMPLES_IN:
        raise InputError(f'{t.shape[0]} samples: at most {MAX_SAMPLES_IN} are taken')
    if X.shape != (t.shape[0], 3):
        raise InputError(
            f'torques must be (n, 3) N·m for the {t.shape[0]} times, got shape {X.shape}'
        )
    if not (np.isfinite(t).all() and np.isfinite(X).all()):
        raise InputError('the times and torques must be finite')
    if np.any(np.diff(t) < 0.0):
        i = int(np.flatnonzero(np.diff(t) < 0.0)[0])
        raise InputError(
            f'the times must be non-decreasing: sample {i + 1} at {t[i + 1]!r} s '
            f'follows {t[i]!r} s'
        )
    if window_s is not None and not (math.isfinite(window_s) and window_s > 0.0):
        raise InputError(f'the window must be a positive number of seconds, got {window_s!r}')
    if t.shape[0] < MIN_SAMPLES:
        raise InputError(f'a trend needs at least {MIN_SAMPLES} samples, got {t.shape[0]}')
    span = float(t[-1] - t[0])
    window = float(window_s) if window_s is not None else 2.0 * span + 1.0
    keep = t >= t[-1] - window
    tt, XX = t[keep], X[keep]
    trend = TorqueTrend(window, max_samples=max(int(tt.shape[0]), MIN_SAMPLES))
    for ti, xi in zip(tt.tolist(), XX):
        trend.add(ti, xi)
    est = trend.estimate()
    if est is None:
        raise InputError(
            f'{trend.n_samples} usable sample(s) in the window of {window:g} s '
            f'(after a step restart or over one instant): a trend needs at least '
            f'{MIN_SAMPLES} at two times or more'
        )
    return est, trend


def forecast_from_samples(
    spacecraft: Spacecraft,
    mean_motion: float,
    t_s: object,
    torques_nm: object,
    *,
    window_s: float | None = None,
    damping: object = None,
    horizon_s: float = DEFAULT_HORIZON_S,
    target_dcm: object = None,
    attitude_dcm: object = None,
    budget_s: float = DEFAULT_BUDGET_S,
    confidence: float = 0.95,
) -> Forecast:
    """
    ``forecast`` on the trend of recorded torques (``trend_from_samples``).

    Times in the result are from the newest sample.
    """
    est, _ = trend_from_samples(t_s, torques_nm, window_s)
    return forecast(
        spacecraft,
        mean_motion,
        est,
        damping=damping,
        horizon_s=horizon_s,
        target_dcm=target_dcm,
        attitude_dcm=attitude_dcm,
        budget_s=budget_s,
        confidence=confidence,
    )


__all__ = [
    'DEFAULT_BUDGET_S',
    'DEFAULT_HORIZON_S',
    'MAX_SAMPLES_IN',
    'forecast',
    'forecast_from_samples',
    'trend_from_samples',
]
