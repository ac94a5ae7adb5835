# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The fold margin in sigma.

How many standard deviations of the torque estimate lie between the nominal torque and the nearest
fold surface (where the number of equilibria changes).

The distance is Mahalanobis, √(ΔTᵀ Σ⁻¹ ΔT), under the torque covariance Σ (N²·m², body
axes), computed in the dimensionless (a, b, c) of seed 000 §2 where the folds live:
T_body = P (s ⊙ p), so the covariance of p is Σ_p = S⁻¹ Pᵀ Σ P S⁻¹ (S = diag(s), s the torque
scale ω0² (C − B, A − C, B − A)), and the same distance is √(Δpᵀ Σ_p⁻¹ Δp).  Two estimates,
the smaller is reported:

* the projection onto the folds of the nominal point's critical points
  (``regions.fold_distance`` with ``cov = Σ_p``: minimum-norm Newton steps in that metric,
  exact at convergence; a singular Σ moves only along the directions it has);
* a sampled search: 512 directions u of the unit sphere in whitened coordinates,
  p = p0 + t·L u (L Lᵀ = Σ_p), t in sigma on a grid of 24 steps to ``reach`` (the projected
  distance when there is one: only a boundary nearer than that matters), the first change of
  the count bisected — an upper bound that also catches boundaries where equilibria are born
  (and the zero-torque case, where every gradient of a critical value vanishes) — then
  polished: from the boundary points of the best directions, the same minimum-norm iteration
  started there (``project_to_fold(start=…)``) on the critical point whose value vanishes
  there.

Σ = 0 (no torque uncertainty) gives ∞.  The inertia uncertainty moves (a, b, c) too; it is
not part of this number (it is in the Monte Carlo).
"""

from __future__ import annotations

from collections.abc import Generator
import math

import numpy as np

from .model import _covariance_root, UncertaintyModel
from ..regions import _fibonacci_sphere, classify_batch, fold_distance, project_to_fold
from ..solve.spectral import TrigPolynomial

#: how far (sigma) the sampled search looks, and its grid
REACH_SIGMA = 12.0
_GRID = 24
_DIRECTIONS = _fibonacci_sphere(512)


def abc_covariance(model: UncertaintyModel) -> tuple[np.ndarray, np.ndarray]:
    """(p0, Σ_p): the nominal (a, b, c) and the covariance of (a, b, c) due to the torque."""
    sc = model.spacecraft
    s = sc.torque_scale(model.mean_motion)
    p0 = np.array(sc.dimensionless_torque(model.torque_nm, model.mean_motion))
    P = sc.body_from_principal
    Sinv = np.diag(1.0 / s)
    return p0, Sinv @ P.T @ model.torque_cov_nm2 @ P @ Sinv


def fold_margin_sigma(model: UncertaintyModel, reach: float = REACH_SIGMA) -> float:
    """
    Mahalanobis distance (in sigma) from the nominal torque to the nearest fold (module docstring).

    ∞ without torque uncertainty or when no fold is within ``reach``; NaN when the nominal point is
    beyond the existence bound (no equilibrium, no fold to cross).
    """
    steps = fold_margin_steps(model, reach)
    while True:
        try:
            next(steps)
        except StopIteration as done:
            return float(done.value)


def fold_margin_steps(
    model: UncertaintyModel, reach: float = REACH_SIGMA
) -> Generator[None, None, float]:
    """
    ``fold_margin_sigma`` as a generator.

    It yields between the projection, the sampled search and the polish (a caller can do other work
    in between); its return value (the ``StopIteration`` value) is the margin.
    """
    if not model.has_torque_uncertainty:
        return math.inf
    p0, cov = abc_covariance(model)
    projected = fold_distance(float(p0[0]), float(p0[1]), float(p0[2]), cov=cov)
    if math.isnan(projected):
        return math.nan
    yield
    sampled, boundary = _sampled(p0, cov, min(reach, projected))
    yield
    best = min(projected, sampled)
    for p_star in boundary:
        poly = TrigPolynomial.from_abc(*p_star)
        if poly.rho <= 0.0:
            continue
        crit = poly.critical_points()
        if not crit:
            continue
        theta = min(crit, key=lambda t: abs(poly.f(t)))
        found = project_to_fold(p0, theta, cov=cov, start=p_star, give_up_beyond=best)
        if found is not None:  # a point of a fold surface: its distance bounds the nearest fold's
            best = min(best, found[1])
    return best


def _sampled(
    p0: np.ndarray,
    cov: np.ndarray,
    reach: float,
    seeds: int = 6,
    within: float = 1.1,
    apart_deg: float = 25.0,
) -> tuple[float, list[np.ndarray]]:
    """
    Find the smallest t (sigma) along whitened directions at which the count changes (bisected).

    Also returns boundary points to polish from: the best direction's, then those of up to
    ``seeds`` directions within ``within`` × the best and ``apart_deg`` from each other (other
    sheets of the boundary, e.g. the mirror image, may be nearer than the sampling can tell).
    """
    if not reach > 0.0:
        return math.inf, []
    L = _covariance_root(cov, 'covariance of (a, b, c)')
    dirs = _DIRECTIONS @ L.T  # (512, 3): p-space step per sigma
    n0 = int(classify_batch(*p0))
    ts = reach * np.arange(1, _GRID + 1) / _GRID
    pts = p0[None, None, :] + ts[None, :, None] * dirs[:, None, :]
    changed = classify_batch(pts[..., 0], pts[..., 1], pts[..., 2]) != n0  # (512, grid)
    hit = changed.any(axis=1)
    if not hit.any():
        return math.inf, []
    first = np.where(hit, np.argmax(changed, axis=1), _GRID)
    # bisect every direction whose first change lies within a step of the earliest, together
    idx = np.flatnonzero(first <= first.min() + 1)
    lo = np.where(first[idx] == 0, 0.0, ts[np.maximum(first[idx] - 1, 0)])
    hi = ts[first[idx]].astype(float)
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        pts = p0[None, :] + mid[:, None] * dirs[idx]
        changed_mid = classify_batch(pts[:, 0], pts[:, 1], pts[:, 2]) != n0
        hi = np.where(changed_mid, mid, hi)
        lo = np.where(changed_mid, lo, mid)
    # polish seeds: the nearest, then others within ``within`` × it and ``apart_deg`` apart
    cos_apart = math.cos(math.radians(apart_deg))
    chosen: list[int] = []
    for k in np.argsort(hi, kind='stable'):
        if chosen and hi[k] > within * hi[chosen[0]]:
            break
        if all(float(_DIRECTIONS[idx[k]] @ _DIRECTIONS[idx[c]]) < cos_apart for c in chosen):
            chosen.append(int(k))
            if len(chosen) == seeds:
                break
    return float(hi[chosen[0]]), [p0 + lo[k] * dirs[idx[k]] for k in chosen]
