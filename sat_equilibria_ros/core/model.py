# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Spacecraft mass model and the dimensionless torque parameters of seed 000 §2.

Frames: the *body* frame is the user's (the frame of the inertia tensor, the torque and
the attitude quaternions); the *principal* frame has its axes along the principal axes of
inertia.  ``body_from_principal`` (a proper rotation, v_body = P · v_principal) is chosen
as the signed permutation-plus-rotation closest to the identity, so a diagonal tensor keeps
its axes: principal x, y, z are body x, y, z with A = Ixx, B = Iyy, C = Izz.
Units: kg·m², N·m, rad/s.

Range: the largest entry of the tensor must lie in [INERTIA_MIN, INERTIA_MAX] kg·m²
(1e-100 … 1e100, from chip-sized to far beyond any structure), so that products of two
tensors and of a tensor with ω0² stay finite; every derived quantity (symmetrized tensor,
principal moments, their sum, the inverse, ω0²·(moment differences), the dimensionless
torque) is checked as well, and a failure raises ``InvalidInertia`` / ``InputError``
with the reason instead of letting an inf or a NaN through.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import itertools
import math
import sys
from typing import TypeVar

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError, InvalidInertia

#: Relative tolerance below which two principal moments are treated as equal.
EQUAL_MOMENTS_RTOL = 1e-9
#: Relative slack allowed in the triangle inequalities (a flat plate has A + B = C).
TRIANGLE_RTOL = 1e-9
#: Range of the largest inertia entry (kg·m²) that the solvers accept (see the module docstring).
INERTIA_MIN, INERTIA_MAX = 1e-100, 1e100


@dataclass(frozen=True)
class Spacecraft:
    """Rigid spacecraft: inertia tensor in body axes (kg·m²) and its principal frame."""

    inertia: np.ndarray
    principal_moments: np.ndarray = field(init=False)
    body_from_principal: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        J = np.array(self.inertia, dtype=float)
        if J.shape != (3, 3):
            raise InvalidInertia(f'inertia must be a 3x3 tensor, got shape {J.shape}')
        if not np.all(np.isfinite(J)):
            raise InvalidInertia('inertia has non-finite entries')
        scale = float(np.max(np.abs(J)))
        if scale == 0.0:
            raise InvalidInertia('inertia must be a nonzero symmetric tensor')
        if not INERTIA_MIN <= scale <= INERTIA_MAX:
            raise InvalidInertia(
                f'inertia entries up to {scale:.3g} kg·m² are outside the supported range '
                f'[{INERTIA_MIN:g}, {INERTIA_MAX:g}] kg·m²'
            )
        if not np.allclose(J, J.T, rtol=0.0, atol=1e-12 * scale):
            raise InvalidInertia('inertia must be a symmetric tensor')
        J = 0.5 * J + 0.5 * J.T  # (not 0.5 (J + Jᵀ): the sum may overflow)
        moments, vectors = np.linalg.eigh(J)
        _finite('principal moments', moments)
        if moments[0] <= 0.0:
            raise InvalidInertia(
                f'inertia is not positive definite (principal moments {moments.tolist()})'
            )
        P, moments = _closest_proper_frame(vectors, moments)
        A, B, C = moments
        slack = TRIANGLE_RTOL * _finite('sum of the principal moments', A + B + C)
        if A > B + C + slack or B > A + C + slack or C > A + B + slack:
            raise InvalidInertia(
                f'principal moments {moments.tolist()} violate the triangle inequalities'
            )
        object.__setattr__(self, 'inertia', J)
        object.__setattr__(self, 'principal_moments', moments)
        object.__setattr__(self, 'body_from_principal', P)

    @classmethod
    def from_principal(cls, A: float, B: float, C: float) -> Spacecraft:
        """Body axes = principal axes, moments A, B, C about x, y, z (kg·m²)."""
        return cls(np.diag([float(A), float(B), float(C)]))

    @classmethod
    def from_tensor(
        cls,
        ixx: float,
        iyy: float,
        izz: float,
        ixy: float = 0.0,
        ixz: float = 0.0,
        iyz: float = 0.0,
    ) -> Spacecraft:
        """
        Tensor entries as in geometry_msgs/Inertia.

        The matrix [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]].
        """
        return cls(np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], dtype=float))

    def equal_moments(self) -> tuple[int, ...]:
        """Indicate (principal axes) of a group of equal moments, () when all differ."""
        A, B, C = self.principal_moments
        tol = EQUAL_MOMENTS_RTOL * (A + B + C)
        if abs(A - B) <= tol and abs(B - C) <= tol:
            return (0, 1, 2)
        for i, j in ((0, 1), (1, 2), (0, 2)):
            if abs(self.principal_moments[i] - self.principal_moments[j]) <= tol:
                return (i, j)
        return ()

    def torque_to_principal(self, torque_body: np.ndarray) -> np.ndarray:
        result: np.ndarray = self.body_from_principal.T @ np.asarray(torque_body, dtype=float)
        return result

    def dimensionless_torque(
        self, torque_body: np.ndarray, mean_motion: float
    ) -> tuple[float, float, float]:
        """
        Return (a, b, c) of seed 000 §2.

        A = T_x/(ω0²(C−B)), b = T_y/(ω0²(A−C)), c = T_z/(ω0²(B−A)).

        ``torque_body`` is the body-frame torque (N·m), converted here to principal axes;
        ω0 the orbital rate (rad/s).  Raises ``InputError`` (a ValueError) when two moments
        are equal (no dimensionless form exists) or when a derived quantity is not finite
        (ω0² underflowing, a torque that overflows the dimensionless form, ...).
        """
        if self.equal_moments():
            raise InputError(
                'two principal moments are equal: the torque has no dimensionless form'
            )
        T = _finite('torque', self.torque_to_principal(torque_body), InputError)
        s = self.torque_scale(mean_motion)
        with np.errstate(over='ignore'):
            abc = T / s
        if not np.all(np.isfinite(abc)):
            raise InputError(
                f'the torque {T.tolist()} N·m overflows the dimensionless form '
                f'a, b, c = T / (ω0² · moment differences) = {abc.tolist()}'
            )
        return float(abc[0]), float(abc[1]), float(abc[2])

    def torque_scale(self, mean_motion: float) -> np.ndarray:
        """
        S = ω0² (C − B, A − C, B − A) in N·m, with T_principal = s ⊙ (a, b, c) (seed 000 §2).

        Raises ``InputError`` if ω0² is not a normal positive number or s is not finite.
        """
        w2 = float(mean_motion) ** 2
        if not (math.isfinite(w2) and w2 >= sys.float_info.min):
            raise InputError(
                f'mean motion {mean_motion!r} rad/s: ω0² = {w2!r} is not a normal positive number'
            )
        A, B, C = self.principal_moments
        s = w2 * np.array([C - B, A - C, B - A])
        return _finite('ω0² · (moment differences)', s, InputError)


_T = TypeVar('_T', bound=ArrayLike)


def _finite(what: str, value: _T, error: type[InputError] = InvalidInertia) -> _T:
    """``value`` if every entry is finite, else ``error`` naming ``what``."""
    if not np.all(np.isfinite(value)):
        raise error(f'{what} not finite ({np.asarray(value).tolist()}): input out of range')
    return value


def _closest_proper_frame(
    vectors: np.ndarray, moments: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Order and sign eigenvectors into the proper rotation with the largest trace."""
    best = None
    for perm in itertools.permutations(range(3)):
        P = vectors[:, perm].copy()
        signs = np.where(np.diagonal(P) < 0.0, -1.0, 1.0)
        P *= signs
        if np.linalg.det(P) < 0.0:
            weakest = int(np.argmin(np.abs(np.diagonal(P))))
            P[:, weakest] *= -1.0
        trace = float(np.trace(P))
        if best is None or trace > best[0] + 1e-12:
            best = (trace, P, moments[list(perm)])
    assert best is not None
    return best[1], np.array(best[2])


def gravity_gradient_balance(
    dcm_body: np.ndarray, inertia_body: np.ndarray, torque_body: np.ndarray, mean_motion: float
) -> np.ndarray:
    """
    Torque residual (N·m) of a relative equilibrium, body axes, shape (n, 3).

    ω0² [y × (J y) − 3 z × (J z)] − T with y, z the orbital Y, Z axes in body axes: the
    body-frame, coordinate-free form of (1.2) at rest in the orbital frame (zero for an
    equilibrium), valid for any inertia tensor J, principal or not.
    """
    y = dcm_body[:, 1, :]
    z = dcm_body[:, 2, :]
    Jy = y @ inertia_body.T
    Jz = z @ inertia_body.T
    w2 = mean_motion * mean_motion
    result: np.ndarray = w2 * (np.cross(y, Jy) - 3.0 * np.cross(z, Jz)) - np.asarray(
        torque_body, dtype=float
    )
    return result
