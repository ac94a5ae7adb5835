# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
From per-sample results to probabilities.

Mergeable tallies (a chunk's counts, so that a run split over any number of workers adds up to the
same numbers), Wilson score intervals, and angle quantiles from a fine logarithmic histogram.

Probabilities are over the *usable* samples (status ``ok``: a rigid body, ω0 > 0, D ≥ 0);
the unusable ones are counted by reason, never dropped silently.  Intervals are Wilson score
intervals at 95 % (z = 1.959964), which stay inside [0, 1] and are honest at p near 0 or 1.
Angle quantiles are read from a histogram with 2000 logarithmic bins from 1e-9 rad to π
(relative resolution 0.9 %), linear within a bin.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import Any

import numpy as np

from .evaluate import Evaluated
from .model import STATUS

Z95 = 1.959963984540054
ANGLE_EDGES = np.concatenate(([0.0], np.logspace(-9.0, math.log10(math.pi), 2000)))
QUANTILES = (0.5, 0.9, 0.95, 0.99)


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float, float]:
    """
    (p̂, low, high).

    The estimate k/n and its Wilson score interval, low ≤ p̂ ≤ high always (at k = n the upper
    bound is 1 exactly, but centre + half rounds to 1 − ulp, below p̂ = 1: hence the clamp); NaNs
    for n = 0.
    """
    if n <= 0:
        return math.nan, math.nan, math.nan
    p = k / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2.0 * n)) / denom
    half = z * math.sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denom
    return p, min(p, max(0.0, centre - half)), max(p, min(1.0, centre + half))


@dataclass
class Tally:
    """Counts of a set of samples; ``+`` merges two sets."""

    samples: int = 0
    status: np.ndarray = field(default_factory=lambda: np.zeros(len(STATUS), dtype=np.int64))
    counts: np.ndarray = field(
        default_factory=lambda: np.zeros(25, dtype=np.int64)
    )  #: by equilibria count
    continues: int = 0
    stable: int = 0
    angle_hist: np.ndarray = field(
        default_factory=lambda: np.zeros(len(ANGLE_EDGES) - 1, dtype=np.int64)
    )

    @classmethod
    def of(cls, ev: Evaluated) -> Tally:
        ok = ev.count >= 0
        angles = ev.angle_rad[ev.continues]
        hist = np.histogram(np.clip(angles, 0.0, math.pi), bins=ANGLE_EDGES)[0]
        return cls(
            len(ev.count),
            np.bincount(ev.status, minlength=len(STATUS)).astype(np.int64),
            np.bincount(ev.count[ok], minlength=25).astype(np.int64),
            int(ev.continues.sum()),
            int((ev.continues & ev.stable).sum()),
            hist.astype(np.int64),
        )

    def __add__(self, other: Tally) -> Tally:
        return Tally(
            self.samples + other.samples,
            self.status + other.status,
            self.counts + other.counts,
            self.continues + other.continues,
            self.stable + other.stable,
            self.angle_hist + other.angle_hist,
        )

    @property
    def usable(self) -> int:
        return int(self.status[0])

    def angle_quantile(self, q: float) -> float:
        """Return the q-quantile of the continuation's angle (rad), NaN without continuations."""
        total = int(self.angle_hist.sum())
        if total == 0:
            return math.nan
        cum = np.cumsum(self.angle_hist)
        target = q * total
        i = int(np.searchsorted(cum, target, side='left'))
        i = min(i, len(self.angle_hist) - 1)
        before = cum[i - 1] if i > 0 else 0
        inside = self.angle_hist[i]
        frac = 0.0 if inside == 0 else (target - before) / inside
        return float(ANGLE_EDGES[i] + frac * (ANGLE_EDGES[i + 1] - ANGLE_EDGES[i]))


def _prob(k: int, n: int) -> dict[str, Any]:
    p, lo, hi = wilson(k, n)
    return {'p': p, 'low': lo, 'high': hi, 'k': int(k), 'n': int(n)}


def summarize(tally: Tally, nominal_count: int | None, has_target: bool) -> dict[str, Any]:
    """
    JSON-ready summary.

    P(count = k) for every k seen, P(nominal region), P(the target continues), P(it continues and
    is asymptotically stable), angle quantiles (deg).
    """
    n = tally.usable
    out: dict[str, Any] = {
        'samples': tally.samples,
        'usable': n,
        'unusable': {
            STATUS[i]: int(tally.status[i]) for i in range(1, len(STATUS)) if tally.status[i]
        },
        'p_count': {str(k): _prob(int(tally.counts[k]), n) for k in range(25) if tally.counts[k]},
    }
    if nominal_count is not None:
        out['p_region'] = _prob(int(tally.counts[nominal_count]), n)
    if has_target:
        out['p_target_continues'] = _prob(tally.continues, n)
        out['p_target_stable'] = _prob(tally.stable, n)
        out['target_angle_deg'] = {
            f'q{round(q * 100)}': math.degrees(tally.angle_quantile(q)) for q in QUANTILES
        }
    return out
