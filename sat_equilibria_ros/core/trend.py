# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Trend of a slowly drifting input.

x(t) ≈ x0 + ẋ (t − t_ref), fitted by weighted least squares over a sliding window of the node's
clock, with its covariance (issue 21, item 1).

Used for the disturbance torque (N·m, body axes, ``TorqueTrend``: dim 3, rate in N·m/s) and,
the same way, for the inertia tensor's entries where they change (``LinearTrend(dim=6)``,
kg·m² and kg·m²/s).  Pure numpy, no clock of its own: the caller passes each accepted
sample's time in seconds (the node: the input's stamp) and feeds only accepted inputs —
rejected ones never reach the trend.

The fit (``fit_trend``): with weights wᵢ (default 1; 1/σᵢ² if known) and centred times
uᵢ = tᵢ − t̄ (t̄ the weighted mean), x = α + β u is solved per component; the estimate is given
at t_ref (the newest sample): x0 = α + β (t_ref − t̄), ẋ = β.  With C = J diag(1/Σw, 1/Σw u²) Jᵀ,
J = [[1, t_ref − t̄], [0, 1]], and the residual covariance Σ = Σ wᵢ rᵢ rᵢᵀ / (n − 2) (noise
common to the samples, correlated across components), the covariance of (x0, ẋ) is
kron(C, Σ): rows/columns ordered x0 (dim), then ẋ (dim).  ``dof`` = n − 2: a linear function
of (x0, ẋ) divided by its estimated standard error is Student-t with n − 2 degrees of freedom
for Gaussian noise (what ``forecast`` uses for its intervals).

The stream (``LinearTrend.add``): samples older than ``window_s`` before the newest are
dropped.  Once ``DETECT_MIN_SAMPLES`` are in the window, each new sample is compared with the
fit's prediction: a component off by more than ``step_sigma`` predictive standard deviations
(noise and fit uncertainty, plus a floor of 1e-9 relative) makes the sample *suspect*; it is
held back, not fitted.  ``step_count`` consecutive suspects deviating the same way are a step
(a thruster event, a valve opening): the window restarts from them (``STEP``).  A suspect
followed by a sample that fits is an outlier and is dropped (``OUTLIER``).  So neither noise
nor a lone bad value moves the trend, and a real step restarts it within ``step_count``
samples.  A sample older than the newest raises ``InputError`` (the loop calls ``reset()`` on
a clock jump back).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
import math

import numpy as np
from numpy.typing import NDArray

from ..errors import InputError

FloatArray = NDArray[np.float64]

#: fewest samples (in the window) for an estimate: two parameters and one degree of freedom
MIN_SAMPLES = 3
#: fewest fitted samples before a new sample is tested against the prediction
DETECT_MIN_SAMPLES = 10
#: a component this many predictive standard deviations off makes a sample suspect
STEP_SIGMA = 6.0
#: this many consecutive suspects deviating the same way are a step: the window restarts
STEP_COUNT = 3
#: at most this many samples are kept (the oldest go first: a shorter effective window)
MAX_SAMPLES = 100_000
#: the predictive standard deviation's floor, relative to the sample's size (rounding)
NOISE_FLOOR_RTOL = 1e-9
#: beyond this many samples the fit used for the test is refreshed every n/REFIT_FRACTION adds
REFIT_FRACTION = 256

#: results of ``LinearTrend.add``
ACCEPTED = 'accepted'
SUSPECT = 'suspect'  # held back: an outlier or the start of a step
OUTLIER = 'outlier'  # accepted; the suspect(s) before it were dropped as outliers
STEP = 'step'  # a step change: the window restarted from the suspects


@dataclass(frozen=True, eq=False)
class TrendEstimate:
    """
    x(t) ≈ value + rate · (t − t_ref_s).

    ``value`` (dim,) at ``t_ref_s`` (s, the newest sample), ``rate`` (dim,) per second,
    ``covariance`` (2·dim, 2·dim) of (value, rate), ``noise_covariance`` (dim, dim) of one
    unit-weight sample, ``n_samples`` fitted over ``span_s`` seconds, ``dof`` = n − 2.
    """

    t_ref_s: float
    value: FloatArray
    rate: FloatArray
    covariance: FloatArray
    noise_covariance: FloatArray
    n_samples: int
    span_s: float
    dof: int

    @property
    def dim(self) -> int:
        return int(self.value.shape[0])

    def at(self, t_s: float) -> FloatArray:
        """Return the extrapolated value at ``t_s`` (s, the samples' clock)."""
        return self.value + self.rate * (float(t_s) - self.t_ref_s)

    def shifted(self, t_ref_s: float) -> TrendEstimate:
        """
        Return the same line referred to ``t_ref_s``.

        value' = value + rate · Δt, covariance through [[I, Δt I], [0, I]].
        """
        dt = float(t_ref_s) - self.t_ref_s
        n = self.dim
        J = np.eye(2 * n)
        J[:n, n:] = dt * np.eye(n)
        return TrendEstimate(
            float(t_ref_s),
            self.at(t_ref_s),
            self.rate.copy(),
            J @ self.covariance @ J.T,
            self.noise_covariance,
            self.n_samples,
            self.span_s,
            self.dof,
        )


def fit_trend(
    t_s: FloatArray, x: FloatArray, weights: FloatArray | None = None, t_ref_s: float | None = None
) -> TrendEstimate:
    """
    Fit a weighted least-squares line through samples ``x`` (n, dim) at times ``t_s`` (n,).

    The line is the module docstring's, referred to ``t_ref_s`` (default the newest sample).
    ``InputError`` unless every value is finite, the times are non-decreasing, n ≥ 3, the
    times span > 0 s and the weights are positive.
    """
    t = np.asarray(t_s, dtype=float).reshape(-1)
    X = np.asarray(x, dtype=float)
    X = X.reshape(t.shape[0], -1) if X.ndim == 1 and t.shape[0] == X.shape[0] else X
    if X.ndim != 2 or X.shape[0] != t.shape[0]:
        raise InputError(f'{t.shape[0]} times but values of shape {X.shape}')
    n = t.shape[0]
    if n < MIN_SAMPLES:
        raise InputError(f'a trend needs at least {MIN_SAMPLES} samples in its window, got {n}')
    if not (np.isfinite(t).all() and np.isfinite(X).all()):
        raise InputError("the samples' times and values must be finite")
    if np.any(np.diff(t) < 0.0):
        raise InputError("the samples' times must be non-decreasing")
    span = float(t[-1] - t[0])
    if not span > 0.0:
        raise InputError(f'the {n} samples share one time: no rate can be estimated')
    w = np.ones(n) if weights is None else np.asarray(weights, dtype=float).reshape(-1)
    if w.shape[0] != n or not (np.isfinite(w).all() and (w > 0.0).all()):
        raise InputError('the weights must be positive and finite, one per sample')
    ref = float(t[-1]) if t_ref_s is None else float(t_ref_s)
    W = float(w.sum())
    t_mean = float(w @ t) / W
    u = t - t_mean
    Suu = float(w @ (u * u))
    alpha = (w @ X) / W
    beta = (w * u) @ X / Suu
    resid = X - alpha[None, :] - u[:, None] * beta[None, :]
    sigma = (resid * w[:, None]).T @ resid / (n - 2)
    sigma = 0.5 * (sigma + sigma.T)
    d = ref - t_mean
    C = np.array([[1.0 / W + d * d / Suu, d / Suu], [d / Suu, 1.0 / Suu]])
    return TrendEstimate(ref, alpha + beta * d, beta, np.kron(C, sigma), sigma, n, span, n - 2)


class LinearTrend:
    """
    The streaming estimator (module docstring).

    ``add`` accepted samples in time order, ``estimate`` the line over the last ``window_s``
    seconds (None with fewer than 3 samples or a zero time span).
    """

    def __init__(
        self,
        window_s: float,
        dim: int = 3,
        *,
        step_sigma: float = STEP_SIGMA,
        step_count: int = STEP_COUNT,
        max_samples: int = MAX_SAMPLES,
        noise_floor: float = 0.0,
    ) -> None:
        if not (math.isfinite(window_s) and window_s > 0.0):
            raise InputError(
                f"the trend's window must be a positive number of seconds, got {window_s!r}"
            )
        if dim < 1 or step_count < 1 or max_samples < MIN_SAMPLES:
            raise InputError('dim ≥ 1, step_count ≥ 1 and max_samples ≥ 3 are needed')
        if not (
            step_sigma > 0.0
            and math.isfinite(step_sigma)
            and noise_floor >= 0.0
            and math.isfinite(noise_floor)
        ):
            raise InputError('step_sigma must be positive and noise_floor ≥ 0, both finite')
        self.window_s = float(window_s)
        self.dim = int(dim)
        self.step_sigma = float(step_sigma)
        self.step_count = int(step_count)
        self.noise_floor = float(noise_floor)
        self._samples: deque[tuple[float, FloatArray, float]] = deque(maxlen=int(max_samples))
        self._pending: list[tuple[float, FloatArray, float]] = []
        self._pending_direction: FloatArray = np.zeros(self.dim)
        self._fit: TrendEstimate | None = None
        self._adds_since_fit = 0
        self.last_t_s = -math.inf
        self.restarts = 0  #: step changes detected (each restarted the window)
        self.outliers = 0  #: suspect samples dropped as outliers

    @property
    def n_samples(self) -> int:
        """Count of samples in the window (suspects held back not counted)."""
        return len(self._samples)

    def reset(self) -> None:
        """Forget everything (a clock jump back, a new spacecraft); the counters stay."""
        self._samples.clear()
        self._pending.clear()
        self._fit = None
        self.last_t_s = -math.inf

    def add(
        self, t_s: float, x: FloatArray | list[float] | tuple[float, ...], weight: float = 1.0
    ) -> str:
        """
        Take one accepted sample at ``t_s`` seconds.

        Returns ``ACCEPTED``, ``SUSPECT`` (held back), ``OUTLIER`` (accepted, the suspects before
        it dropped) or ``STEP`` (restarted).
        """
        t = float(t_s)
        v = np.asarray(x, dtype=float).reshape(-1)
        if v.shape[0] != self.dim:
            raise InputError(f'a sample of this trend has {self.dim} values, got {v.shape[0]}')
        if not (math.isfinite(t) and np.isfinite(v).all()):
            raise InputError('a trend sample must have a finite time and finite values')
        if not (math.isfinite(weight) and weight > 0.0):
            raise InputError(f"a sample's weight must be positive and finite, got {weight!r}")
        if t < self.last_t_s:
            raise InputError(
                f'sample at {t} s is older than the newest ({self.last_t_s} s): reset() the trend '
                'after a clock jump back'
            )
        self.last_t_s = t
        self._expire(t)
        sample = (t, v, float(weight))
        z, direction = self._deviation(t, v, float(weight))
        if z <= self.step_sigma:
            result = ACCEPTED
            if self._pending:
                self.outliers += len(self._pending)
                self._pending.clear()
                result = OUTLIER
            self._append(sample)
            return result
        if self._pending and float(direction @ self._pending_direction) <= 0.0:
            self.outliers += len(
                self._pending
            )  # deviating the other way: the earlier ones were outliers
            self._pending.clear()
        if not self._pending:
            self._pending_direction = direction
        self._pending.append(sample)
        if len(self._pending) >= self.step_count:
            self._samples.clear()
            for s in self._pending:
                self._samples.append(s)
            self._pending.clear()
            self._fit = None
            self.restarts += 1
            return STEP
        return SUSPECT

    def estimate(self) -> TrendEstimate | None:
        """
        Return the line over the window, referred to the newest fitted sample.

        None with fewer than 3 samples or all at one time.
        """
        return self._current_fit(force=True)

    # -- internals -------------------------------------------------------------------------

    def _expire(self, t: float) -> None:
        oldest = t - self.window_s
        while self._samples and self._samples[0][0] < oldest:
            self._samples.popleft()
            self._fit = None
        self._pending = [s for s in self._pending if s[0] >= oldest]

    def _append(self, sample: tuple[float, FloatArray, float]) -> None:
        self._samples.append(sample)
        self._adds_since_fit += 1

    def _current_fit(self, force: bool) -> TrendEstimate | None:
        n = len(self._samples)
        if n < MIN_SAMPLES:
            return None
        stale = self._fit is None or self._adds_since_fit > 0
        if stale and (
            force
            or self._fit is None
            or n <= REFIT_FRACTION
            or self._adds_since_fit * REFIT_FRACTION >= n
        ):
            t = np.fromiter((s[0] for s in self._samples), dtype=float, count=n)
            if t[-1] <= t[0]:
                return None
            X = np.stack([s[1] for s in self._samples])
            w = np.fromiter((s[2] for s in self._samples), dtype=float, count=n)
            self._fit = fit_trend(t, X, w)
            self._adds_since_fit = 0
        return self._fit

    def _deviation(self, t: float, v: FloatArray, weight: float) -> tuple[float, FloatArray]:
        """
        Measure how far a sample deviates from the current fit.

        Returns the largest |residual| / predictive σ over the components, and the residual's
        direction (0 and a zero vector while too few samples are fitted to test).
        """
        if len(self._samples) < DETECT_MIN_SAMPLES:
            return 0.0, np.zeros(self.dim)
        fit = self._current_fit(force=False)
        if fit is None:
            return 0.0, np.zeros(self.dim)
        e = v - fit.at(t)
        h = np.array([1.0, t - fit.t_ref_s])
        n = self.dim
        C = fit.covariance
        # the line's variance at t per component (kron structure: C2[i,j] Σ_kk)
        line_var = np.array([h @ C[np.ix_([k, n + k], [k, n + k])] @ h for k in range(n)])
        noise_var = np.diag(fit.noise_covariance) / weight
        floor = self.noise_floor + NOISE_FLOOR_RTOL * np.maximum(np.abs(v), np.abs(fit.at(t)))
        sd = np.sqrt(np.maximum(line_var, 0.0) + np.maximum(noise_var, 0.0) + floor * floor)
        with np.errstate(divide='ignore', invalid='ignore'):
            z = np.where(sd > 0.0, np.abs(e) / sd, np.where(e != 0.0, np.inf, 0.0))
        return float(np.max(z)), e


class TorqueTrend(LinearTrend):
    """The disturbance torque's trend: N·m in body axes, rate in N·m/s (``LinearTrend``, dim 3)."""

    def __init__(
        self,
        window_s: float,
        *,
        step_sigma: float = STEP_SIGMA,
        step_count: int = STEP_COUNT,
        max_samples: int = MAX_SAMPLES,
        noise_floor: float = 0.0,
    ) -> None:
        super().__init__(
            window_s,
            3,
            step_sigma=step_sigma,
            step_count=step_count,
            max_samples=max_samples,
            noise_floor=noise_floor,
        )


__all__ = [
    'ACCEPTED',
    'DETECT_MIN_SAMPLES',
    'MAX_SAMPLES',
    'MIN_SAMPLES',
    'OUTLIER',
    'STEP',
    'STEP_COUNT',
    'STEP_SIGMA',
    'SUSPECT',
    'LinearTrend',
    'TorqueTrend',
    'TrendEstimate',
    'fit_trend',
]
