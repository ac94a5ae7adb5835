# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Lead time (issue 21).

When the target will vanish or lose stability, and when the region will change, along the torque's
extrapolated trend.

``forecast(spacecraft, mean_motion, trend, ...)`` → ``Forecast``; ``forecast_from_samples``
from recorded torques; the trend itself is ``core.trend`` (``TorqueTrend``, ``fit_trend``).
See ``run`` (the method), ``path`` (the crossings), ``interval`` (the bounds) and
docs/forecast.md.
"""

from .result import FOLD, Forecast, STABILITY
from .run import (
    DEFAULT_BUDGET_S,
    DEFAULT_HORIZON_S,
    forecast,
    forecast_from_samples,
    MAX_SAMPLES_IN,
    trend_from_samples,
)

__all__ = [
    'DEFAULT_BUDGET_S',
    'DEFAULT_HORIZON_S',
    'FOLD',
    'MAX_SAMPLES_IN',
    'STABILITY',
    'Forecast',
    'forecast',
    'forecast_from_samples',
    'trend_from_samples',
]
