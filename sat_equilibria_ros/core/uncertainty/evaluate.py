# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Per sample: the region, and what happens to the nominal target.

The nominal advice is that of the model's means (``nominal``): all equilibria of the nominal
spacecraft (``solve_dimensional``), their damped stability (``assess_batch``) and the target —
given (the advisor's current target), or the asymptotically stable equilibrium nearest the
current attitude (the identity without one), as ``advisor.tracking`` chooses at start.

For each sample (``evaluate``): its number of equilibria (``solve_batch``, or the count alone
with ``regions.classify_batch``); the target's **continuation**, the sample's equilibrium
nearest the nominal target in rotation angle, which *exists* when the match is mutual (the
nominal equilibrium nearest to it is the target itself: no other nominal equilibrium claims
it); whether it is asymptotically stable with the sample's inertia, rate and damping
(``stability_many.assess_many``); and its angle from the nominal target.  DCMs are body
frame, rows orbital X, Y, Z (v_orbital = R · v_body).
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np
from numpy.typing import ArrayLike

from .model import OK, Samples, UncertaintyModel
from ..attitude import rotation_angle
from ..regions import classify_batch
from ..solve import DimensionalSolution, solve_dimensional, Status
from ..solve.batch import _SIGNS, solve_batch
from ..stability import assess_batch
from ..stability_many import assess_many


@dataclass(frozen=True, eq=False)
class Nominal:
    """
    The advice for the model's means.

    ``solution`` (body-frame DCMs), ``stable`` (n,) mask, ``target`` index into it (None: no stable
    equilibrium) and its DCM.
    """

    solution: DimensionalSolution
    stable: np.ndarray
    target: int | None

    @property
    def count(self) -> int:
        return self.solution.count

    @property
    def target_dcm(self) -> np.ndarray | None:
        return None if self.target is None else self.solution.equilibria.dcm[self.target]


def nominal(
    model: UncertaintyModel,
    attitude_dcm: ArrayLike | None = None,
    target_dcm: ArrayLike | None = None,
) -> Nominal:
    """
    Return the nominal advice (module docstring).

    ``target_dcm``: the target in force (matched to the nearest nominal equilibrium); else the
    stable one nearest ``attitude_dcm`` (identity).
    """
    sol = solve_dimensional(model.spacecraft, model.torque_nm, model.mean_motion)
    if sol.status is not Status.ISOLATED or sol.count == 0:
        return Nominal(sol, np.zeros(sol.equilibria.count, dtype=bool), None)
    stable = assess_batch(sol, model.damping).stable_mask
    R = sol.equilibria.dcm
    if target_dcm is not None:
        angles = rotation_angle(R, np.asarray(target_dcm, dtype=float))
        return Nominal(sol, stable, int(np.argmin(angles)))
    if not stable.any():
        return Nominal(sol, stable, None)
    ref = np.eye(3) if attitude_dcm is None else np.asarray(attitude_dcm, dtype=float)
    angles = np.where(stable, rotation_angle(R, ref), np.inf)
    return Nominal(sol, stable, int(np.argmin(angles)))


@dataclass(frozen=True, eq=False)
class Evaluated:
    """
    Per sample (n,).

    ``status`` (model.STATUS), ``abc`` (n, 3) (NaN unless ok), ``count`` (−1 unless ok),
    ``continues``, ``stable`` (the continuation is asymptotically stable), ``angle_rad`` from the
    nominal target (NaN without a continuation).
    """

    status: np.ndarray
    abc: np.ndarray
    count: np.ndarray
    continues: np.ndarray
    stable: np.ndarray
    angle_rad: np.ndarray


def evaluate(samples: Samples, nom: Nominal | None, regions_only: bool = False) -> Evaluated:
    """
    Region, continuation, stability and angle of every sample (module docstring).

    ``regions_only``: the count alone (``classify_batch``: no attitudes, no stability).
    """
    n = len(samples)
    abc = samples.abc()
    ok = np.flatnonzero((samples.status == OK) & np.isfinite(abc).all(axis=1))
    count = np.full(n, -1, dtype=np.int64)
    continues = np.zeros(n, dtype=bool)
    stable = np.zeros(n, dtype=bool)
    angle = np.full(n, np.nan)
    if regions_only or nom is None or nom.target is None:
        count[ok] = classify_batch(abc[ok, 0], abc[ok, 1], abc[ok, 2])
        return Evaluated(samples.status, abc, count, continues, stable, angle)
    batch = solve_batch(abc[ok, 0], abc[ok, 1], abc[ok, 2])
    count[ok] = batch.count
    target = nom.target_dcm
    assert target is not None
    # trace(E_body R*ᵀ) = trace(E_p M), M = Pᵀ R*ᵀ, for the rows x, y, z of E_p with signs
    P = samples.frame[ok]
    M = np.einsum('nji,kj->nik', P, target)
    x = np.cross(batch.y, batch.z)
    dots = np.stack(
        [np.einsum('nkj,nj->nk', v, M[:, :, i]) for i, v in enumerate((x, batch.y, batch.z))],
        axis=2,
    )
    traces = (dots[:, :, None, :] * _SIGNS[None, None, :, :]).sum(axis=3).reshape(len(ok), 24)
    traces = np.where(np.isnan(traces), -np.inf, traces)
    best = np.argmax(traces, axis=1)
    has = batch.count > 0
    k, m = best // 4, best % 4
    rows = np.arange(len(ok))
    E_p = (
        np.stack((x[rows, k], batch.y[rows, k], batch.z[rows, k]), axis=1) * _SIGNS[m][:, :, None]
    )
    E = np.einsum('nij,nkj->nik', E_p, P)  # E_body = E_p Pᵀ
    # mutual: the nominal equilibrium nearest to E is the target
    nominal_R = nom.solution.equilibria.dcm
    back = np.argmax(
        np.einsum('nij,kij->nk', np.where(has[:, None, None], E, 0.0), nominal_R), axis=1
    )
    cont = has & (back == nom.target)
    idx = ok[cont]
    continues[idx] = True
    # ‖E − R*‖_F = 2√2 sin(θ/2): accurate for small angles (arccos of the trace is not)
    chord = np.sqrt(((E[cont] - target) ** 2).sum(axis=(1, 2))) / (2.0 * math.sqrt(2.0))
    angle[idx] = 2.0 * np.arcsin(np.minimum(chord, 1.0))
    if idx.size:
        s = assess_many(
            samples.inertia[idx],
            samples.mean_motion[idx],
            E[cont],
            samples.damping[idx],
            real_part=False,  # the verdicts only: the certified Hurwitz test (stability_many)
        )
        stable[idx] = s.asymptotically_stable
    return Evaluated(samples.status, abc, count, continues, stable, angle)
