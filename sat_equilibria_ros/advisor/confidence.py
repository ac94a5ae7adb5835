# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
How sure the advice is, for the node.

The Monte Carlo of ``core.uncertainty`` around the inputs in force, within a time budget.

With the torque sigmas (body axes, N·m, independent), a relative sigma of the principal
moments, a misalignment of the principal axes and a damping sigma (``ConfidenceConfig``), the
classification adds: ``p_region`` (the probability of the current number of equilibria),
``p_target_stable`` (that the target's continuation exists and is asymptotically stable),
each with its 95 % Wilson interval, and ``margin_sigma`` (the Mahalanobis distance from the
torque to the nearest fold under the torque covariance).  The work is bounded: the fold
margin (three steps of a few ms), then chunks of ``CHUNK`` samples (~3 ms each) until
``samples`` are done or ``budget_ms`` of compute is spent (``partial`` then says so, with the
number done); the node runs one step per executor turn (``confidence_steps``).  Chunk i always uses
the same seed (common random numbers): successive updates differ by the inputs, not by the
draws.  Seed 000 only: a circular orbit, no rotor momentum.
"""

from __future__ import annotations

from collections.abc import Generator
from dataclasses import dataclass
import math
import time
from typing import cast, TypeGuard

import numpy as np

from ..core.solve import DimensionalSolution, Status
from ..core.uncertainty.evaluate import Nominal
from ..core.uncertainty.margin import fold_margin_steps
from ..core.uncertainty.model import UncertaintyModel
from ..core.uncertainty.run import Job, run_chunk
from ..core.uncertainty.summary import Tally, wilson

#: samples per chunk (the budget is checked between chunks)
CHUNK = 250


@dataclass(frozen=True)
class ConfidenceConfig:
    torque_sigma_nm: tuple[float, float, float] = (0.0, 0.0, 0.0)  #: body axes, N·m
    moment_rel_sigma: float = 0.0
    misalignment_sigma_deg: float = 0.0
    damping_sigma_nms: float = 0.0
    samples: int = 1000
    budget_ms: float = 50.0
    warn_below: float = 0.95  #: WARN when p_target_stable is below this
    seed: int = 0

    @property
    def enabled(self) -> bool:
        return (
            any(s > 0 for s in self.torque_sigma_nm)
            or self.moment_rel_sigma > 0
            or self.misalignment_sigma_deg > 0
            or self.damping_sigma_nms > 0
        )


@dataclass(frozen=True)
class Confidence:
    """(p, low, high) triples; ``p_target_stable`` None without a target."""

    p_region: tuple[float, float, float]
    p_target_stable: tuple[float, float, float] | None
    margin_sigma: float
    samples: int
    usable: int
    elapsed_ms: float
    partial: bool

    def values(self) -> dict[str, str]:
        f = number_text

        pt = self.p_target_stable or (math.nan, math.nan, math.nan)
        return {
            'p_region': f(self.p_region[0]),
            'p_region_low': f(self.p_region[1]),
            'p_region_high': f(self.p_region[2]),
            'p_target_stable': f(pt[0]),
            'p_target_stable_low': f(pt[1]),
            'p_target_stable_high': f(pt[2]),
            'margin_sigma': f(self.margin_sigma),
            'uncertainty_samples': str(self.samples),
            'uncertainty_ms': f'{self.elapsed_ms:.1f}',
            'uncertainty_partial': str(self.partial).lower(),
        }


def number_text(v: float) -> str:
    """
    Return a number of the classification's key/values.

    ``.6g``; ``inf``/``-inf`` for an infinite one (``margin_sigma`` with no fold within reach);
    ``""`` for none (NaN).

    The one convention for non-finite numbers in the node's outputs: ``advice_values``
    (Float64MultiArray, ``ros/markers.py``) carries them as IEEE doubles (inf stays inf, NaN
    means none), and these strings say the same: ``float("inf")`` reads ``inf`` back, as do
    C's ``strtod`` and numpy, and a string stays valid inside JSON (a bare ``Infinity`` is
    not), so a JSON export of the diagnostics keeps the value.  Never ``""`` for inf: that
    would read as "no value" where the value is "unbounded".
    """
    if math.isnan(v):
        return ''
    if math.isinf(v):
        return 'inf' if v > 0 else '-inf'
    return f'{v:.6g}'


EMPTY_VALUES = dict.fromkeys(
    (
        'p_region',
        'p_region_low',
        'p_region_high',
        'p_target_stable',
        'p_target_stable_low',
        'p_target_stable_high',
        'margin_sigma',
        'uncertainty_samples',
        'uncertainty_ms',
        'uncertainty_partial',
    ),
    '',
)


def applicable(sol: object) -> TypeGuard[DimensionalSolution]:
    """Seed 000 only: an isolated dimensional solution with a dimensionless torque."""
    return (
        isinstance(sol, DimensionalSolution)
        and sol.status is Status.ISOLATED
        and sol.abc is not None
    )


def confidence_steps(
    sol: DimensionalSolution,
    stable: np.ndarray,
    target: int | None,
    damping: float,
    conf: ConfidenceConfig,
) -> Generator[None, None, Confidence]:
    """
    Run the Monte Carlo around ``sol`` (module docstring) step by step, as a generator.

    It yields after each step (the fold margin's three, then each chunk): a node runs one step
    per executor turn, so that an input arriving meanwhile is answered after one step, not
    after the run.  Its return value is the :class:`Confidence`.  ``stable``: the nominal
    stability mask; ``target``: the index of the advised target in ``sol``'s equilibria (None:
    none).  The budget counts the time spent in the steps.
    """
    spent = 0.0
    t = time.perf_counter()
    cov = np.diag(np.square(np.asarray(conf.torque_sigma_nm, dtype=float)))
    model = UncertaintyModel(
        sol.spacecraft.inertia,
        sol.torque_body,
        sol.mean_motion,
        torque_cov_nm2=cov,
        moment_rel_sigma=np.full(3, conf.moment_rel_sigma),
        misalignment_sigma_rad=math.radians(conf.misalignment_sigma_deg),
        damping=damping,
        damping_sigma=conf.damping_sigma_nms,
    )
    margin_steps = fold_margin_steps(model)
    while True:
        try:
            next(margin_steps)
        except StopIteration as done:
            margin = float(done.value)
            break
        spent += time.perf_counter() - t
        yield
        t = time.perf_counter()
    job = Job(
        model,
        Nominal(sol, np.asarray(stable, dtype=bool), target),
        int(conf.seed),
        int(conf.samples),
        CHUNK,
    )
    tally = Tally()
    partial = False
    for chunk in job.chunks():
        if (spent + time.perf_counter() - t) * 1e3 >= conf.budget_ms and tally.samples:
            partial = True
            break
        tally = tally + run_chunk(chunk, job)[0]
        spent += time.perf_counter() - t
        yield
        t = time.perf_counter()
    spent += time.perf_counter() - t
    n = tally.usable
    p_region = wilson(int(tally.counts[sol.count]), n)
    p_target = wilson(tally.stable, n) if target is not None else None
    return Confidence(p_region, p_target, margin, tally.samples, n, spent * 1e3, partial)


def assess_confidence(
    sol: DimensionalSolution,
    stable: np.ndarray,
    target: int | None,
    damping: float,
    conf: ConfidenceConfig,
) -> Confidence:
    """``confidence_steps`` run to the end."""
    steps = confidence_steps(sol, stable, target, damping, conf)
    while True:
        try:
            next(steps)
        except StopIteration as done:
            return cast(Confidence, done.value)  # (confidence_steps' return value)
