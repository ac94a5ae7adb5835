# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The centre-of-mass offset from a libration point, (1.10) and (2.13) of seed 001."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..libration import gradient_w2, hessian_w1, point_position, SEED_FROM_FRAME


def com_offset(
    point: str, mass_ratio: float, inertia: ArrayLike, dcm: ArrayLike, mass: float, distance: float
) -> dict[str, Any]:
    """
    First-order (in ε = l²/a²) displacement of the centre of mass from Lk, (1.10) of seed 001.

    Hess(W1)₀ · x'(1) ε = −(1/m) ∇W2(A)/a² with A in kg·m² (ε A' = A/a²), so in metres
    δ = −a⁻¹ m⁻¹ Hess(W1)⁻¹ ∇W2(A); ``dcm`` is the frame DCM (rows X, Y, Z in the axes of
    ``inertia``), ``mass`` kg, ``distance`` a (m).  The gyrostatic term does not depend on the
    position.  At L1–L3 this is (2.13): x'(1) = (∂h/∂x')₀ Σ(3α_s² − 1)A_s' / (2m(1 + 2h⁰)) —
    the printed "1 + h⁰" contradicts the seed's own (2.12), ∂²W1/∂x'² = −1 − 2h⁰ —, y'(1) = 0,
    z'(1) = −λ0 (∂h/∂x')₀/(m h⁰);
    at L4/L5 z'(1) = −(3/2m)(p Σ A_s'α_sγ_s + √3 sign y' Σ A_s'β_sγ_s).
    Returns the offset in seed components (units of a, and m) and in frame components (m).
    """
    pos = point_position(mass_ratio, point)
    J = np.asarray(inertia, float)
    R = np.asarray(dcm, float)
    Rs = SEED_FROM_FRAME @ R  # rows: seed x, y, z in body axes
    N = Rs @ J @ Rs.T
    grad = gradient_w2(mass_ratio, pos, N, float(np.trace(J)))
    Hs = hessian_w1(mass_ratio, pos)
    delta_seed_units = -np.linalg.solve(Hs, grad) / (mass * distance * distance)
    delta_seed_m = delta_seed_units * distance
    return {
        'point': point,
        'offset_seed_units_of_a': delta_seed_units.tolist(),
        'offset_seed_m': delta_seed_m.tolist(),
        'offset_frame_m': (SEED_FROM_FRAME.T @ delta_seed_m).tolist(),
        'gradient_w2': grad.tolist(),
        'hessian_w1': Hs.tolist(),
    }
