# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Linear stability of a gyrostat's relative equilibria (seed 001 with a damper).

Also the Hessian of its potential on SO(3) (an independent check of the sufficient
conditions).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .direct import GyrostatSolution
from ..attitude import skew
from ..environment import as_environment, EnvironmentLike
from ..stability import (
    DampingModel,
    DEFAULT_ESCALATE,
    DEFAULT_TOL,
    StabilityBatch,
    VERDICT_OF_CODE,
)
from ..stability_error import entry_error, equilibrium_offset
from ..verdicts import decide, mirror_partners
from ...errors import SolverError


def gyrostat_linearize(
    inertia: ArrayLike,
    rotor_momentum: ArrayLike,
    environment: EnvironmentLike,
    dcm: ArrayLike,
    damping: DampingModel | float | np.ndarray | None = None,
) -> np.ndarray:
    """
    State matrix (6x6, SI) in (δφ, δω) at an equilibrium (R = R0(I + [δφ]×), ω = ω0 y0 + δω).

        δφ̇ = −ω0 [y0]× δφ + δω,
        δω̇ = J⁻¹ {3ω0² Σ h_i ([v_i]× J − [J v_i]×)[v_i]× + ω0 D [y0]×} δφ
             + J⁻¹ {ω0 ([J y0]× − [y0]× J) + [k]× − D} δω,

    H = Σ h_i u_i u_iᵀ, v_i = R0ᵀ u_i — stability.py's matrix with the tidal tensor in place of
    zzᵀ and the rotor term [k]× (from −δω × k).
    """
    env = as_environment(environment)
    J = np.asarray(inertia, float)
    R0 = np.asarray(dcm, float)
    k = np.asarray(rotor_momentum, float)
    D = DampingModel.of(damping).matrix
    w0 = env.mean_motion
    y0 = R0[1]
    hv, U = np.linalg.eigh(env.tidal)
    Kg = np.zeros((3, 3))
    for hi, ui in zip(hv, U.T):
        v = R0.T @ ui
        Sv = skew(v)
        Kg += hi * (Sv @ J - skew(J @ v)) @ Sv
    Sy = skew(y0)
    Jinv = np.linalg.inv(J)
    A = np.zeros((6, 6))
    A[:3, :3] = -w0 * Sy
    A[:3, 3:] = np.eye(3)
    A[3:, :3] = Jinv @ (3.0 * w0 * w0 * Kg + w0 * D @ Sy)
    A[3:, 3:] = Jinv @ (w0 * (skew(J @ y0) - Sy @ J) + skew(k) - D)
    return A


def gyrostat_linearize_batch(
    inertia: ArrayLike,
    rotor_momentum: ArrayLike,
    environment: EnvironmentLike,
    dcms: ArrayLike,
    damping: DampingModel | float | np.ndarray | None = None,
) -> np.ndarray:
    """``gyrostat_linearize`` for a stack of equilibria dcms (n, 3, 3) at once → (n, 6, 6)."""
    A0, Jinv, Sy, w0 = _undamped_batch(inertia, rotor_momentum, environment, dcms)
    return _with_damper(A0, Jinv, Sy, w0, damping)


def _undamped_batch(
    inertia: ArrayLike, rotor_momentum: ArrayLike, environment: EnvironmentLike, dcms: ArrayLike
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """
    Build the undamped state matrices (n, 6, 6) of ``gyrostat_linearize``.

    Returns them with what the damper's terms need: (A0, J⁻¹, [y0]× (n, 3, 3), ω0).
    """
    env = as_environment(environment)
    J = np.asarray(inertia, float)
    R0 = np.asarray(dcms, float).reshape(-1, 3, 3)
    n = len(R0)
    w0 = env.mean_motion
    y0 = R0[:, 1]
    hv, U = np.linalg.eigh(env.tidal)
    Kg = np.zeros((n, 3, 3))
    for hi, ui in zip(hv, U.T):
        if hi == 0.0:
            continue
        v = R0.transpose(0, 2, 1) @ ui  # (n, 3): R0ᵀ u_i
        Sv = skew(v)
        Kg += hi * (Sv @ J - skew(v @ J.T)) @ Sv
    Sy = skew(y0)
    Jinv = np.linalg.inv(J)
    A = np.zeros((n, 6, 6))
    A[:, :3, :3] = -w0 * Sy
    A[:, :3, 3:] = np.eye(3)
    A[:, 3:, :3] = Jinv @ (3.0 * w0 * w0 * Kg)
    A[:, 3:, 3:] = Jinv @ (
        w0 * (skew(y0 @ J.T) - Sy @ J) + skew(np.asarray(rotor_momentum, float))
    )
    return A, Jinv, Sy, w0


def _with_damper(
    A0: np.ndarray,
    Jinv: np.ndarray,
    Sy: np.ndarray,
    w0: float,
    damping: DampingModel | float | np.ndarray | None,
) -> np.ndarray:
    """A0 plus the damper's terms J⁻¹ ω0 D [y0]× δφ − J⁻¹ D δω (a new array; A0 if D = 0)."""
    model = DampingModel.of(damping)
    if model.is_zero:
        return A0
    D = model.matrix
    A: np.ndarray = A0.copy()
    A[:, 3:, :3] += Jinv @ (w0 * D @ Sy)
    A[:, 3:, 3:] -= Jinv @ D
    return A


def assess_gyrostat(
    solution: GyrostatSolution,
    damping: DampingModel | float | np.ndarray | None = None,
    tol: float = DEFAULT_TOL,
    escalate: int = DEFAULT_ESCALATE,
) -> StabilityBatch:
    """
    Assess the stability of every equilibrium of ``solution``, as for the rigid body.

    As in ``stability.assess_batch``: the same result type and the one verdict rule, on the
    interval that bounds the rounding (a large rotor momentum makes the entries of A/ω0
    reach 1e8–1e10 while the verdict turns on 1e-9, so double precision often cannot decide
    and ``stability_mp`` does, for at most ``escalate`` mirror pairs).  The eigenvalues/ω0
    are those of ``gyrostat_linearize``; when T = 0, ``lagrange_stable``: V has a strict
    minimum on SO(3) (the sufficient condition (3.3) of seed 001).
    """
    env = solution.environment
    w0 = env.mean_motion
    J = solution.spacecraft.inertia
    k = solution.rotor_momentum
    T = solution.torque_body
    dcms = solution.equilibria.dcm
    n = len(dcms)
    scale = np.concatenate([np.ones(3), np.full(3, w0)])  # (δφ, δω) → (δφ, δΩ = δω/ω0)
    interval = None
    if n:
        A0, Jinv, Sy, _ = _undamped_batch(J, k, env, dcms)
        An = (
            (_with_damper(A0, Jinv, Sy, w0, damping) / w0)
            * scale[None, None, :]
            / scale[None, :, None]
        )
        undamped = (A0 / w0) * scale[None, None, :] / scale[None, :, None]
        model = DampingModel.of(damping)
        Dm = None if model.is_zero else model.matrix
        offset, smin = equilibrium_offset(env, J, k, T, dcms)
        F = entry_error(J, Jinv, w0, env.tidal, k, Dm, offset)

        def escalate_one(i: int) -> tuple[float, float] | None:
            from ..stability_mp import max_real_part_interval_mp

            return max_real_part_interval_mp(
                env, J, k, T, Dm, dcms[i], float(smin[i]), float(np.abs(An[i]).max())
            )

        try:
            ev, lo, hi, codes = decide(An, F, mirror_partners(dcms), tol, escalate_one, escalate)
        except np.linalg.LinAlgError as err:
            raise SolverError(
                f"eigenvalues of the gyrostat's linearization did not converge: {err}"
            ) from None
        interval = np.stack((lo, hi), axis=1)
    else:
        ev, undamped, codes = (
            np.empty((0, 6), complex),
            np.empty((0, 6, 6)),
            np.empty(0, dtype=np.int8),
        )
    mr = ev[:, 0].real.copy() if n else np.empty(0)
    lagrange = None
    if not np.any(T):
        lagrange = np.array(
            [bool(np.all(potential_hessian(J, k, env, R)[0] > 0)) for R in dcms], dtype=bool
        )
    return StabilityBatch(
        w0,
        ev,
        mr,
        tuple(VERDICT_OF_CODE[c] for c in codes.tolist()),
        undamped,
        lagrange_stable=lagrange,
        interval=interval,
    )


def potential_hessian(
    inertia: ArrayLike,
    rotor_momentum: ArrayLike,
    environment: EnvironmentLike,
    dcm: ArrayLike,
    step: float = 1e-4,
) -> tuple[np.ndarray, np.ndarray]:
    """
    Return the eigenvalues and matrix of the Hessian of V (J) on SO(3).

    In the body rotation vector δφ, R = R0 exp([δφ]×), by central differences of V
    (independent of the seed's formulas).
    """
    from scipy.spatial.transform import Rotation

    env = as_environment(environment)
    R0 = np.asarray(dcm, float)
    J = np.asarray(inertia, float)
    k = np.asarray(rotor_momentum, float)

    def V(phi: np.ndarray) -> float:
        return float(env.potential(R0 @ Rotation.from_rotvec(phi).as_matrix(), J, k))

    Hm = np.zeros((3, 3))
    E = np.eye(3) * step
    v0 = V(np.zeros(3))
    for i in range(3):
        for j in range(i, 3):
            if i == j:
                Hm[i, i] = (V(E[i]) - 2 * v0 + V(-E[i])) / step**2
            else:
                d2 = V(E[i] + E[j]) - V(E[i] - E[j]) - V(E[j] - E[i]) + V(-E[i] - E[j])
                Hm[i, j] = Hm[j, i] = d2 / (4 * step**2)
    Hm = 0.5 * (Hm + Hm.T)
    return np.linalg.eigvalsh(Hm), Hm
