# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Dimensional entry: inertia tensor (kg·m²), torque (N·m, body axes), circular orbit.

In principal axes the equilibrium conditions are (1.2) of seed 000 at rest in the orbital
frame, ``(I_{k+2} − I_{k+1}) S_{k+1,k+2} = T_k / ω0²`` with ``S = y yᵀ − 3 z zᵀ``.  With
distinct moments this is (2.1) for the dimensionless (a, b, c).  When two moments are
equal the equation of the third axis reads ``0 = T_k``: no equilibrium unless ``T_k = 0``,
and then the matching entry of S is free, so the equilibria form a continuum swept by that
entry; representatives of it are returned.  All three equal: the gravity-gradient torque
vanishes, so every attitude is an equilibrium if T = 0 and none otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np
from numpy.typing import ArrayLike

from .result import equilibrium_residual, EquilibriumSet, Status
from .spectral import solve_spectral, TORQUE_NORM2_MAX
from ..environment import CircularOrbit
from ..model import gravity_gradient_balance, Spacecraft
from ...errors import InputError

#: |T| / (ω0² · max moment) below which a torque component counts as zero.
ZERO_TORQUE_RTOL = 1e-12
#: Samples of the free entry of S used to represent a continuum.
CONTINUUM_SAMPLES = 241
#: At most this many representatives of a continuum are returned.
CONTINUUM_REPRESENTATIVES = 24


@dataclass(frozen=True, eq=False)
class DimensionalSolution:
    """
    Equilibria of a spacecraft; DCMs/quaternions in the user's body frame.

    ``abc`` is None when two principal moments are equal.  ``torque_residual`` is the
    body-frame torque balance of each returned attitude, N·m.
    """

    spacecraft: Spacecraft
    torque_body: np.ndarray
    mean_motion: float
    abc: tuple[float, float, float] | None
    status: Status
    equilibria: EquilibriumSet
    torque_residual: np.ndarray
    message: str

    @property
    def count(self) -> int:
        """Count of isolated equilibria (0 for a continuum, whose members are representatives)."""
        return self.equilibria.count if self.status is Status.ISOLATED else 0


def solve_dimensional(
    spacecraft: Spacecraft, torque_body: ArrayLike, orbit: CircularOrbit | float
) -> DimensionalSolution:
    """Every equilibrium attitude of ``spacecraft`` under gravity gradient + constant torque."""
    w0 = (
        orbit.mean_motion
        if isinstance(orbit, CircularOrbit)
        else CircularOrbit(float(orbit)).mean_motion
    )
    T = np.asarray(torque_body, dtype=float).reshape(3)
    if not np.all(np.isfinite(T)):
        raise InputError(f'torque has non-finite components {T.tolist()}')
    P = spacecraft.body_from_principal
    moments = spacecraft.principal_moments
    equal = spacecraft.equal_moments()
    if not equal:
        a, b, c = spacecraft.dimensionless_torque(T, w0)
        eq = EquilibriumSet(a, b, c, *solve_spectral(a, b, c), quadruples=True).rotated(P)
        if eq.count:
            msg = f'{eq.count} isolated equilibria'
        elif (norm := math.hypot(a, b, c)) > math.sqrt(TORQUE_NORM2_MAX):
            msg = f'no equilibrium: a²+b²+c² = {norm * norm:.6g} exceeds the existence bound 13/3'
        else:
            msg = 'no equilibrium for this torque'
        return _result(spacecraft, T, w0, (a, b, c), Status.ISOLATED, eq, msg)

    T_p = spacecraft.torque_to_principal(T)
    zero = ZERO_TORQUE_RTOL * w0 * w0 * float(np.max(moments))
    if len(equal) == 3:
        if np.all(np.abs(T_p) <= zero):
            eye = np.eye(3)[None]
            eq = EquilibriumSet(
                0.0, 0.0, 0.0, eye @ P.T, np.ones(1, bool), np.zeros(1), 'body', 'symmetric'
            )
            return _result(
                spacecraft,
                T,
                w0,
                None,
                Status.CONTINUUM,
                eq,
                'all principal moments equal and zero torque: every attitude is an equilibrium',
            )
        return _result(
            spacecraft,
            T,
            w0,
            None,
            Status.NONE,
            _empty(),
            'all principal moments equal: no gravity-gradient torque can balance a nonzero torque',
        )
    i, j = equal
    k = 3 - i - j
    if abs(T_p[k]) > zero:
        return _result(
            spacecraft,
            T,
            w0,
            None,
            Status.NONE,
            _empty(),
            f'principal moments {i + 1} and {j + 1} are equal: the torque component '
            f'{T_p[k]:.6g} N·m about principal axis {k + 1} cannot be balanced',
        )
    eq = _continuum(moments, T_p, w0, k).rotated(P)
    if eq.count == 0:
        return _result(
            spacecraft,
            T,
            w0,
            None,
            Status.NONE,
            eq,
            f'principal moments {i + 1} and {j + 1} are equal and no attitude balances the torque',
        )
    return _result(
        spacecraft,
        T,
        w0,
        None,
        Status.CONTINUUM,
        eq,
        f'principal moments {i + 1} and {j + 1} are equal: a continuum of equilibria '
        f'(the free entry of S sweeps it); {eq.count} representatives',
    )


def _continuum(moments: np.ndarray, T_p: np.ndarray, w0: float, k: int) -> EquilibriumSet:
    """Represent of the continuum when the moments other than k are equal."""
    abc = np.zeros(3)
    for m in range(3):
        if m != k:
            diff = moments[(m + 2) % 3] - moments[(m + 1) % 3]
            abc[m] = T_p[m] / (w0 * w0 * diff)
    if not np.all(np.isfinite(abc)):
        return _empty()  # the torque overflows the dimensionless form: far beyond existence
    free_max = math.sqrt(max(TORQUE_NORM2_MAX - float(abc @ abc), 0.0))
    found = []
    for s in np.linspace(-free_max, free_max, CONTINUUM_SAMPLES):
        abc[k] = s
        dcm = solve_spectral(*abc)[0]
        if len(dcm):
            found.append((s, dcm[:4]))  # one sign quadruple per sample is representative
    if not found:
        return _empty()
    n_picks = min(len(found), CONTINUUM_REPRESENTATIVES // 4)
    picks = np.unique(np.linspace(0, len(found) - 1, n_picks).round().astype(int))
    dcm = np.concatenate([found[p][1] for p in picks])
    residuals = np.concatenate(
        [equilibrium_residual(found[p][1], *_with(abc, k, found[p][0])) for p in picks]
    )
    return EquilibriumSet(
        math.nan,
        math.nan,
        math.nan,
        dcm,
        np.ones(len(dcm), bool),
        residuals,
        'principal',
        'continuum',
    )


def _with(abc: np.ndarray, k: int, s: float) -> tuple[float, float, float]:
    v = abc.copy()
    v[k] = s
    return float(v[0]), float(v[1]), float(v[2])


def _empty() -> EquilibriumSet:
    return EquilibriumSet(
        math.nan, math.nan, math.nan, np.empty((0, 3, 3)), np.empty(0, bool), np.empty(0), 'body'
    )


def _result(
    sc: Spacecraft,
    T: np.ndarray,
    w0: float,
    abc: tuple[float, float, float] | None,
    status: Status,
    eq: EquilibriumSet,
    msg: str,
) -> DimensionalSolution:
    res = gravity_gradient_balance(eq.dcm, sc.inertia, T, w0) if eq.count else np.empty((0, 3))
    return DimensionalSolution(sc, T, w0, abc, status, eq, np.linalg.norm(res, axis=1), msg)
