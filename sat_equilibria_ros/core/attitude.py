# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Attitude conventions shared by the solver, the CLI and the node.

A DCM here always has rows = orbital axes X, Y, Z expressed in body axes (seed 000,
table (1.1)): v_orbital = dcm · v_body.  The quaternion of the same rotation is Hamilton,
ordered x, y, z, w, canonical (w ≥ 0); it maps body-frame vectors to orbital-frame vectors.
Orbital frame (seed 000 §1): Z radial outward from the central body, X along the orbital
velocity, Y along the orbit normal.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike


def _rotation() -> Any:
    """
    Scipy's Rotation, imported on first use (scipy.spatial costs ~0.2 s at start-up).

    Any: scipy has no type stubs here.
    """
    from scipy.spatial.transform import Rotation

    return Rotation


#: scipy's intrinsic sequence that reproduces table (1.1): R = R_Y(α) R_Z(β) R_X(γ),
#: pitch α about Y, yaw β about Z, roll γ about X.
EULER_SEQUENCE = 'YZX'


def quaternions_xyzw(dcm: np.ndarray) -> np.ndarray:
    """Hamilton quaternions (x, y, z, w), w ≥ 0, of DCMs of shape (n, 3, 3) → (n, 4)."""
    if len(dcm) == 0:
        return np.empty((0, 4))
    q: np.ndarray = _rotation().from_matrix(dcm).as_quat(canonical=True)
    return q


def pitch_yaw_roll(dcm: np.ndarray) -> np.ndarray:
    """
    Angles α (pitch), β (yaw), γ (roll) of table (1.1), radians, shape (n, 3).

    β ∈ [−π/2, π/2]; at β = ±π/2 (gimbal lock) scipy sets the last angle to zero.
    """
    if len(dcm) == 0:
        return np.empty((0, 3))
    angles: np.ndarray = (
        _rotation().from_matrix(dcm).as_euler(EULER_SEQUENCE, suppress_warnings=True)
    )
    return angles


def dcm_from_quaternion_xyzw(q: np.ndarray) -> np.ndarray:
    """DCM (v_orbital = dcm · v_body) of a Hamilton x, y, z, w quaternion (normalized here)."""
    dcm: np.ndarray = _rotation().from_quat(q).as_matrix()
    return dcm


def rotation_angle(dcm_a: np.ndarray, dcm_b: np.ndarray) -> np.ndarray:
    """
    Angle (rad) of the rotation that takes attitude(s) a to attitude(s) b, broadcasting.

    atan2(|axis part|, cos part) of M = aᵀ b: accurate near 0 and π alike (an arccos of the
    trace loses half the digits near 0: 1e-8 rad of noise between identical attitudes).
    """
    M = np.einsum('...ji,...jk->...ik', dcm_a, dcm_b)
    s = 0.5 * np.sqrt(
        (M[..., 2, 1] - M[..., 1, 2]) ** 2
        + (M[..., 0, 2] - M[..., 2, 0]) ** 2
        + (M[..., 1, 0] - M[..., 0, 1]) ** 2
    )
    c = 0.5 * (np.trace(M, axis1=-2, axis2=-1) - 1.0)
    angle: np.ndarray = np.arctan2(s, c)
    return angle


SKEW_BASIS = np.zeros((3, 9))
for _k, (_i, _j, _sign) in enumerate(
    [(2, 1, 1.0), (1, 2, -1.0), (0, 2, 1.0), (2, 0, -1.0), (1, 0, 1.0), (0, 1, -1.0)]
):
    # component k//2 of v lands at (i, j) with the given sign: [v]× v' = v × v'
    SKEW_BASIS[_k // 2, 3 * _i + _j] = _sign
del _k, _i, _j, _sign


_CYC1, _CYC2 = np.array([1, 2, 0]), np.array([2, 0, 1])


def cross(u: ArrayLike, v: ArrayLike) -> np.ndarray:
    """
    U × v over the last axis (..., 3), broadcast.

    ``np.cross`` without its axis handling (3x faster on the small stacks of the gyrostat's hot
    path; equal to it, tested).
    """
    U, V = np.asarray(u), np.asarray(v)
    if U.shape[-1:] != (3,) or V.shape[-1:] != (3,):
        raise ValueError(
            f'cross of shapes {U.shape} and {V.shape}: the last axis must have length 3'
        )
    w: np.ndarray = U[..., _CYC1] * V[..., _CYC2] - U[..., _CYC2] * V[..., _CYC1]
    return w


def skew(v: ArrayLike) -> np.ndarray:
    """
    [v]× (the cross-product matrix, [v]× u = v × u) for v of shape (..., 3) → (..., 3, 3).

    The package's one skew operator (stability, gyrostat, certificates).
    """
    V = np.asarray(v, dtype=float)
    S: np.ndarray = (V @ SKEW_BASIS).reshape(V.shape[:-1] + (3, 3))
    return S
