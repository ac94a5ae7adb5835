# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
What the advisor is told, and how uncertain it is.

A Gaussian model of the torque, the inertia, the orbital rate and the damping, and seeded samples
of it.

Frames and units: body axes throughout; torque N·m (mean and 3×3 covariance, N²·m²);
inertia tensor kg·m²; orbital rate rad/s; damping N·m·s (the scalar D of D·I).

Inertia, one of two forms:

* principal moments with relative sigmas and a misalignment of the principal axes: the
  nominal tensor's principal frame P̄ and moments Ī (``model.Spacecraft``); a sample has
  moments Īₖ(1 + σₖ εₖ) and axes R(δ) P̄, δ a rotation vector with independent N(0, σ²)
  components in body axes (rad), R(δ) by scipy's ``Rotation.from_rotvec``;
* a 6×6 covariance of the tensor entries (ixx, iyy, izz, ixy, ixz, iyz) (kg²·m⁴), as
  geometry_msgs/Inertia orders them; each sample's principal frame from ``numpy.linalg.eigh``.

A sample that is not a rigid body (a principal moment ≤ 0, a triangle inequality broken,
the relative tolerances of ``model.Spacecraft``), or has ω0 ≤ 0 or D < 0, is kept and marked
with its reason (``STATUS``); equal principal moments (no isolated equilibria) are marked
too.  Every random stream is drawn whatever the sigmas (a zero sigma multiplies its draw by
zero), so a sample's torque does not change when, say, the inertia sigma does; a chunk's
samples depend only on (seed, chunk index): the same on one core and on a cluster.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike
from scipy.spatial.transform import Rotation

from ..model import EQUAL_MOMENTS_RTOL, Spacecraft, TRIANGLE_RTOL
from ...errors import InputError

#: sample status codes (``Samples.status``): 0 usable, the others why not
STATUS = (
    'ok',
    'not_positive_definite',
    'triangle_inequality',
    'equal_moments',
    'mean_motion_not_positive',
    'negative_damping',
)
OK, NOT_POSITIVE, TRIANGLE, EQUAL, BAD_RATE, BAD_DAMPING = range(6)


def _matrix(value: ArrayLike, shape: tuple[int, ...], what: str) -> np.ndarray:
    m = np.asarray(value, dtype=float)
    if m.shape != shape or not np.all(np.isfinite(m)):
        raise InputError(
            f'{what} must be a finite array of shape {shape}, got {np.asarray(value).tolist()}'
        )
    return m


def _covariance_root(cov: np.ndarray, what: str) -> np.ndarray:
    """L with L Lᵀ = cov for a symmetric positive semidefinite cov (singular allowed)."""
    scale = float(np.max(np.abs(cov))) if cov.size else 0.0
    if not np.allclose(cov, cov.T, rtol=0.0, atol=1e-12 * scale):
        raise InputError(f'{what} must be symmetric')
    lam, V = np.linalg.eigh(0.5 * (cov + cov.T))
    if lam[0] < -1e-12 * max(scale, 1e-300):
        raise InputError(f'{what} must be positive semidefinite (eigenvalues {lam.tolist()})')
    result: np.ndarray = V * np.sqrt(np.maximum(lam, 0.0))
    return result


def _right(M: np.ndarray, C: np.ndarray) -> np.ndarray:
    """
    M @ C for a stack M (..., k) and a small constant C (k, m).

    One BLAS call on the flattened stack (numpy's batched matmul is slow for such tiny matrices).
    """
    M = np.ascontiguousarray(M)
    result: np.ndarray = np.dot(M.reshape(-1, M.shape[-1]), C).reshape(
        M.shape[:-1] + (C.shape[1],)
    )
    return result


def _sigma(value: float, what: str) -> float:
    v = float(value)
    if not (np.isfinite(v) and v >= 0.0):
        raise InputError(f'{what} must be a finite number ≥ 0, got {value!r}')
    return v


@dataclass(frozen=True, eq=False)
class UncertaintyModel:
    """Gaussian uncertainty of the advisor's inputs (module docstring for frames and units)."""

    inertia: np.ndarray  #: nominal tensor, body axes, kg·m²
    torque_nm: np.ndarray  #: nominal torque, body axes, N·m
    mean_motion: float  #: nominal orbital rate ω0, rad/s
    torque_cov_nm2: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))
    moment_rel_sigma: np.ndarray = field(
        default_factory=lambda: np.zeros(3)
    )  #: of Spacecraft.principal_moments
    misalignment_sigma_rad: float = 0.0
    inertia_cov: np.ndarray | None = (
        None  #: 6×6 of (ixx, iyy, izz, ixy, ixz, iyz), replaces the two above
    )
    mean_motion_sigma: float = 0.0  #: rad/s
    damping: float = 0.0  #: N·m·s
    damping_sigma: float = 0.0  #: N·m·s

    def __post_init__(self) -> None:
        object.__setattr__(self, 'inertia', _matrix(self.inertia, (3, 3), 'inertia'))
        object.__setattr__(self, 'torque_nm', _matrix(self.torque_nm, (3,), 'torque'))
        object.__setattr__(
            self, 'torque_cov_nm2', _matrix(self.torque_cov_nm2, (3, 3), 'torque covariance')
        )
        rel = np.broadcast_to(np.asarray(self.moment_rel_sigma, dtype=float), (3,)).copy()
        if not (np.all(np.isfinite(rel)) and np.all(rel >= 0.0)):
            raise InputError(f'relative sigmas of the moments must be ≥ 0, got {rel.tolist()}')
        object.__setattr__(self, 'moment_rel_sigma', rel)
        for name in ('misalignment_sigma_rad', 'mean_motion_sigma', 'damping', 'damping_sigma'):
            object.__setattr__(self, name, _sigma(getattr(self, name), name.replace('_', ' ')))
        if self.inertia_cov is not None:
            object.__setattr__(
                self, 'inertia_cov', _matrix(self.inertia_cov, (6, 6), 'inertia covariance')
            )
            if np.any(rel) or self.misalignment_sigma_rad:
                raise InputError(
                    'give either the inertia covariance or moment sigmas and misalignment, '
                    'not both'
                )
        if not (np.isfinite(self.mean_motion) and self.mean_motion > 0.0):
            raise InputError(f'mean motion must be > 0 rad/s, got {self.mean_motion!r}')
        object.__setattr__(self, 'mean_motion', float(self.mean_motion))
        Spacecraft(
            self.inertia
        )  # the nominal spacecraft must be a rigid body (InvalidInertia otherwise)
        _covariance_root(self.torque_cov_nm2, 'torque covariance')
        if self.inertia_cov is not None:
            _covariance_root(self.inertia_cov, 'inertia covariance')

    @property
    def spacecraft(self) -> Spacecraft:
        return Spacecraft(self.inertia)

    @property
    def has_torque_uncertainty(self) -> bool:
        return bool(np.any(self.torque_cov_nm2))

    def sample(self, n: int, rng: np.random.Generator) -> Samples:
        """
        N samples (module docstring).

        The draws, in this order: torque (n, 3), inertia (n, 3) moments or (n, 6) entries,
        misalignment (n, 3), orbital rate (n,), damping (n,).
        """
        sc = self.spacecraft
        zT = rng.standard_normal((n, 3))
        zI = rng.standard_normal((n, 6 if self.inertia_cov is not None else 3))
        zR = rng.standard_normal((n, 3))
        zw = rng.standard_normal(n)
        zD = rng.standard_normal(n)
        torque = self.torque_nm + _right(
            zT, _covariance_root(self.torque_cov_nm2, 'torque covariance').T
        )
        # built on first use from the moments and axes (a regions-only run never needs it)
        inertia = None
        if self.inertia_cov is None:
            moments = sc.principal_moments * (1.0 + self.moment_rel_sigma * zI)
            if self.misalignment_sigma_rad:
                R = Rotation.from_rotvec(self.misalignment_sigma_rad * zR).as_matrix()
                frame = _right(R, sc.body_from_principal)
            else:
                frame = np.broadcast_to(sc.body_from_principal, (n, 3, 3))
        else:
            J = sc.inertia
            e = np.array([J[0, 0], J[1, 1], J[2, 2], J[0, 1], J[0, 2], J[1, 2]]) + _right(
                zI, _covariance_root(self.inertia_cov, 'inertia covariance').T
            )
            inertia = np.empty((n, 3, 3))
            for (i, j), col in zip(((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)), range(6)):
                inertia[:, i, j] = inertia[:, j, i] = e[:, col]
            moments, frame = np.linalg.eigh(inertia)
            flip = np.linalg.det(frame) < 0.0
            frame[flip, :, 2] *= -1.0  # a proper rotation (the principal axes are signless)
        mean_motion = self.mean_motion + self.mean_motion_sigma * zw
        damping = self.damping + self.damping_sigma * zD
        return Samples(
            torque,
            inertia,
            moments,
            frame,
            mean_motion,
            damping,
            _status(moments, mean_motion, damping),
        )


def _status(moments: np.ndarray, w0: np.ndarray, damping: np.ndarray) -> np.ndarray:
    A, B, C = moments[:, 0], moments[:, 1], moments[:, 2]
    total = A + B + C
    slack = TRIANGLE_RTOL * np.abs(total)
    tol = EQUAL_MOMENTS_RTOL * np.abs(total)
    status = np.full(len(A), OK, dtype=np.int8)
    equal = (np.abs(A - B) <= tol) | (np.abs(B - C) <= tol) | (np.abs(A - C) <= tol)
    status[equal] = EQUAL
    status[(A > B + C + slack) | (B > A + C + slack) | (C > A + B + slack)] = TRIANGLE
    status[~(moments.min(axis=1) > 0.0)] = NOT_POSITIVE
    status[(status == OK) & ~(w0 > 0.0)] = BAD_RATE
    status[(status == OK) & ~(damping >= 0.0)] = BAD_DAMPING
    return status


@dataclass(frozen=True, eq=False)
class Samples:
    """
    n sampled spacecraft.

    ``torque`` (n, 3) N·m body; ``inertia`` (n, 3, 3) kg·m² body; ``moments`` (n, 3) and ``frame``
    (n, 3, 3) its principal moments and axes (v_body = frame · v_principal, a proper rotation);
    ``mean_motion`` (n,) rad/s; ``damping`` (n,) N·m·s; ``status`` (n,) int8 (``STATUS``).
    """

    torque: np.ndarray
    given_inertia: np.ndarray | None
    moments: np.ndarray
    frame: np.ndarray
    mean_motion: np.ndarray
    damping: np.ndarray
    status: np.ndarray

    def __len__(self) -> int:
        return int(self.status.shape[0])

    @cached_property
    def inertia(self) -> np.ndarray:
        """(n, 3, 3) kg·m², body axes: frame · diag(moments) · frameᵀ (or the sampled tensor)."""
        if self.given_inertia is not None:
            return self.given_inertia
        F, m = self.frame, self.moments
        J = np.empty((len(self), 3, 3))
        for i in range(3):
            for k in range(i, 3):
                J[:, i, k] = J[:, k, i] = (F[:, i, :] * m * F[:, k, :]).sum(axis=1)
        return J

    def abc(self) -> np.ndarray:
        """
        Return the (n, 3) dimensionless torque of seed 000 §2 in each sample's principal axes.

        NaN for samples that are not ``ok``; T_principal / (ω0² (C − B, A − C, B − A)).
        """
        Tp = np.einsum('nji,nj->ni', self.frame, self.torque)
        A, B, C = self.moments[:, 0], self.moments[:, 1], self.moments[:, 2]
        s = (self.mean_motion**2)[:, None] * np.stack((C - B, A - C, B - A), axis=1)
        with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
            abc: np.ndarray = Tp / s
        bad = (self.status != OK) | ~np.isfinite(abc).all(axis=1)
        abc[bad] = np.nan
        return abc
