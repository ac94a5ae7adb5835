# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The advice's lead time (issue 21).

When the target will vanish, stop being stable, or the region change, from the torque's trend — the
node's policy around ``core.forecast``.

* the trend (``core.trend.TorqueTrend``) takes the *accepted* torques at their header stamps
  (s), at most ``SAMPLES_PER_WINDOW`` per window (faster inputs decimated); rejected inputs
  never reach it; a step (a thruster event) restarts it, and so do a clock jump back and a
  renamed body frame (``reset``);
* the forecast runs after the target (a follow-up of the decision, like the margins), within
  ``forecast.budget_ms`` of wall time; its times count from the newest accepted torque's
  stamp; it is recomputed at most every ``forecast.period_s`` of that stamp time while the
  target and the trend stay: in between the last forecast is reused with its times counted
  down by the time elapsed (the extrapolation is the same straight line);
* WARN when the time to losing the target is below ``forecast.warn_s`` (with its interval
  and cause); the classification carries ``Forecast.values()`` (times in keys ending in
  ``_s``, '' = none within the horizon).

The seed 000 path only (a circular orbit, no rotor): the gyrostat and libration paths carry
empty forecast keys.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from ..core.attitude import rotation_angle
from ..core.forecast import Forecast, forecast
from ..core.forecast.result import duration_text
from ..core.trend import TorqueTrend
from ..errors import InputError

if TYPE_CHECKING:
    from .advice import Advice

#: the classification's forecast keys, empty (no forecast)
EMPTY_FORECAST_VALUES: dict[str, str] = dict.fromkeys(
    (
        'time_to_target_loss_s',
        'time_to_target_loss_low_s',
        'time_to_target_loss_high_s',
        'forecast_cause',
        'time_to_region_change_s',
        'time_to_region_change_low_s',
        'time_to_region_change_high_s',
        'forecast_region_now',
        'forecast_region_after',
        'forecast_horizon_s',
        'forecast_complete',
    ),
    '',
)


#: the trend takes at most this many torques per window (``LeadTime.add``)
SAMPLES_PER_WINDOW = 512


@dataclass(frozen=True)
class ForecastConfig:
    """
    ``forecast.*`` parameters.

    The trend's window (s of the node's clock), how far ahead to look (s), the WARN threshold on
    the time to target loss (s), the refresh period (s) and the wall-time budget of one forecast
    (ms).
    """

    enabled: bool = True
    window_s: float = 1800.0
    horizon_s: float = 86_400.0
    warn_s: float = 1800.0
    period_s: float = 120.0
    budget_ms: float = 1000.0


@dataclass(frozen=True, eq=False)
class _Memo:
    t_s: float
    target_dcm: np.ndarray | None
    restarts: int
    key: tuple[bytes, object]  # the inertia's bytes and the engine configuration it was made with
    forecast: Forecast


def _shifted(v: float | None, dt: float) -> float | None:
    return None if v is None else max(0.0, v - dt)


class LeadTime:
    """The trend of the accepted torques and the forecast made from it (module docstring)."""

    def __init__(self, config: ForecastConfig) -> None:
        self.config = config
        self.trend = TorqueTrend(config.window_s)
        self._memo: _Memo | None = None
        self._last_s: float | None = None  # the last torque the trend took
        self._newest_s: float | None = (
            None  # the newest accepted torque (the forecast counts from it)
        )

    def add(self, stamp_s: float, torque: np.ndarray) -> None:
        """
        Take an accepted torque (N·m, body axes) at its stamp (s).

        At most ``SAMPLES_PER_WINDOW`` per window go into the trend (a kHz estimator is decimated:
        the trend is slow, its fit is not worth a refit per message); slower inputs all go in,
        without lag.
        """
        self._newest_s = stamp_s if self._newest_s is None else max(self._newest_s, stamp_s)
        if (
            self._last_s is not None
            and 0.0 <= stamp_s - self._last_s < self.config.window_s / SAMPLES_PER_WINDOW
        ):
            return
        try:
            self.trend.add(stamp_s, torque)
        except InputError:  # older than the newest: the clock went back — start again
            self.reset()
            self.trend.add(stamp_s, torque)
        self._last_s = stamp_s

    def reset(self) -> None:
        self.trend.reset()
        self._memo = None
        self._last_s = None
        self._newest_s = None

    def forecast_for(self, advice: Advice) -> Forecast | None:
        """
        Return the forecast for ``advice`` from the newest accepted torque.

        The torque's stamp is "now": the times count from it.  The forecast is reused while it
        holds; None when there is none to make (disabled, another path, too few samples, no
        drift).
        """
        cfg = self.config
        sol = advice.solution
        ac = advice.config
        if (
            not cfg.enabled
            or ac is None
            or ac.environment is not None
            or getattr(sol, 'abc', None) is None
        ):
            return None
        est = self.trend.estimate()
        if est is None or not np.any(est.rate):
            return None
        if self._newest_s is not None and self._newest_s > est.t_ref_s:
            est = est.shifted(
                self._newest_s
            )  # times count from the newest accepted torque (decimation aside)
        now_s = est.t_ref_s
        target = None if advice.target_index is None else advice.dcm[advice.target_index]
        key = (sol.spacecraft.inertia.tobytes(), ac)
        memo = self._memo
        if (
            memo is not None
            and memo.restarts == self.trend.restarts
            and 0.0 <= now_s - memo.t_s < cfg.period_s
            and _same(memo.target_dcm, target)
            and memo.key[0] == key[0]
            and memo.key[1] is key[1]
        ):
            dt = now_s - memo.t_s
            f = memo.forecast
            return replace(
                f,
                time_to_target_loss_s=_shifted(f.time_to_target_loss_s, dt),
                time_to_target_loss_low_s=_shifted(f.time_to_target_loss_low_s, dt),
                time_to_target_loss_high_s=_shifted(f.time_to_target_loss_high_s, dt),
                time_to_region_change_s=_shifted(f.time_to_region_change_s, dt),
                time_to_region_change_low_s=_shifted(f.time_to_region_change_low_s, dt),
                time_to_region_change_high_s=_shifted(f.time_to_region_change_high_s, dt),
            )
        try:
            f = forecast(
                sol.spacecraft,
                sol.mean_motion,
                est,
                damping=ac.damping,
                horizon_s=cfg.horizon_s,
                target_dcm=target,
                budget_s=cfg.budget_ms / 1e3,
                regions_only=target is None,
            )
        except (InputError, ArithmeticError, ValueError, np.linalg.LinAlgError):
            return None  # advisory: never lose the classification for it
        if f.complete:  # (an incomplete search is not reused: the next decision tries again)
            self._memo = _Memo(
                now_s, None if target is None else target.copy(), self.trend.restarts, key, f
            )
        return f


def with_forecast(advice: Advice, fc: Forecast, warn_s: float) -> Advice:
    """
    ``advice`` carrying ``fc``.

    WARN (if it was OK) when the target is forecast to be lost within ``warn_s``.
    """
    level, message = advice.level, advice.message
    t = fc.time_to_target_loss_s
    from .advice import Level

    if t is None and not fc.complete and advice.target_index is not None:
        # cut by forecast.budget_ms before it could rule out a loss: say so (never a silent OK)
        message += (
            '; the lead-time forecast is incomplete (forecast.budget_ms): a loss of the target'
            ' is not ruled out'
        )
        if level is Level.OK:
            level = Level.WARN
    if t is not None and t < warn_s and advice.target_index is not None:
        lo, hi = fc.time_to_target_loss_low_s, fc.time_to_target_loss_high_s
        interval = f' [{duration_text(lo)}, {duration_text(hi)}]'
        what = 'vanish at a fold' if fc.cause == 'fold' else 'stop being asymptotically stable'
        message += (
            f'; the target is forecast to {what} in {duration_text(t)}{interval} '
            f'(forecast.warn_s = {warn_s:g} s)'
        )
        if level is Level.OK:
            level = Level.WARN
    return replace(advice, level=level, message=message, forecast=fc)


def _same(a: np.ndarray | None, b: np.ndarray | None) -> bool:
    if a is None or b is None:
        return a is None and b is None
    return float(rotation_angle(a, b)) < 1e-2


__all__ = ['EMPTY_FORECAST_VALUES', 'ForecastConfig', 'LeadTime', 'with_forecast']
