# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Orbital environments.

A circular orbit about one body (seed 000 §1) and, for every environment, the rotating frame and
the tidal tensor of its gravity gradient (seed 001).

Frame convention of this package (the same for every environment)
-----------------------------------------------------------------
The *rotating frame* has axes X, Y, Z with Y along the frame's angular velocity (the orbit
normal) — exactly the orbital frame of seed 000 for a circular orbit.  At a libration
point it is the seed's frame re-labelled::

    X = seed y   (along-track),   Y = seed z   (normal, along Ω),   Z = seed x   (G1 → G2)

(right-handed: Z = X × Y).  For a circular orbit about one body (μ → 0, the body at
x' = 1) this is X along the velocity, Y the orbit normal, Z radially outward.  DCMs have
rows = X, Y, Z expressed in body axes (v_frame = R · v_body); ``SEED_FROM_FRAME`` maps

Tidal tensor (derivation from W2 of (1.7) of seed 001)
------------------------------------------------------
MacCullagh's formula for primary i at r_i = |d_i| (d_i from the satellite to G_i) gives
the attitude part of −U_i as (3/2)(μ_i/r_i⁵) d_iᵀ (R J Rᵀ) d_i − (μ_i/(2 r_i³)) tr J.  In
units of Ω² (Ω² a³ = f(m1 + m2)) the sum is (3/2) tr(H R J Rᵀ) − h tr J / 2 with the
symmetric, dimensionless **tidal tensor**

    H = Σ_i μ_i' d_i' d_i'ᵀ / r_i'^5,        h = tr H = Σ_i μ_i' / r_i'^3.

Its entries are the seed's h_α, h_β, h_γ, h_αβ, h_βγ, h_γα of (1.7) (where the printed
"r_1'^3" of h_α must read r_1'^5, as in (2.1)).  The attitude potential of a gyrostat
(rotor momentum k, body axes) at rest in the rotating frame is, in SI units,

    V(R) = ω0² [ (3/2) tr(H R J Rᵀ) − ½ yᵀ J y ] − ω0 k · y,      y = R[1] (seed: γ),

ω0 = Ω the frame rate.  A circular orbit about one body is H = Z Zᵀ (h°_α = 1): V is then
the Jacobi potential of seed 000 and its stationarity is ω0²(y × Jy − 3 z × Jz) + ω0 y × k
= T.  At a point in the plane of the primaries Y is an eigenvector of H (h_βγ = h_γα = 0),
and modulo multiples of I (which only add tr J)

    (3/2) H − ½ Y Yᵀ  ≅  −½ q (Y Yᵀ − 3 h_eff U Uᵀ),

with U the unit eigenvector of the largest in-plane eigenvalue h_u (the *tidal axis*), h_w
the other in-plane eigenvalue, h_Y = Yᵀ H Y:  q = 1 + 3 (h_w − h_Y),  h_eff = (h_u − h_w)/q.
So every environment is the circular-orbit problem with 3 → 3 h_eff, the rate scaled by
q (ω0² → q ω0², ω0 k → ω0 k) and the radial axis Z → U:

* circular orbit:       q = 1,  h_eff = 1,      U = Z;
* collinear L1, L2, L3: q = 1,  h_eff = h°_α,   U = Z (the x axis), (2.1) of seed 001;
* triangular L4, L5:    q = κ1, h_eff = κ,      U = β', (4.3)–(4.5) of seed 001.

Garbled in the transcription and re-derived here (see the functions below): (4.1) must read

Units: rad/s (rates), m, m³/s²; the tidal tensor is dimensionless (units of ω0²).
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
import sys
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .attitude import cross
from .libration import (
    FRAME_FROM_SEED,
    MEAN_MOTION_EARTH_MOON,
    MU_EARTH_MOON,
    point_position,
    SEED_FROM_FRAME,
    tidal_tensor_seed,
)
from ..errors import InputError

#: Earth's gravitational parameter, m³/s² (EGM2008 / WGS-84).
MU_EARTH = 3.986004418e14
#: Earth's equatorial radius, m (WGS-84).
R_EARTH = 6378137.0


def check_mean_motion(mean_motion: float) -> float:
    """
    ω0 (rad/s) if it is positive and finite and ω0² is a normal float, else ``InputError``.

    ω0² scales every gravity-gradient torque: an ω0 whose square underflows (≲ 1e-154 rad/s)
    or overflows would turn the dimensionless torque into NaN or 0 (silently wrong).
    """
    w0 = float(mean_motion)
    if not (math.isfinite(w0) and w0 > 0.0):
        raise InputError(f'mean motion must be a positive finite rad/s value, got {mean_motion!r}')
    if not (math.isfinite(w0 * w0) and w0 * w0 >= sys.float_info.min):
        raise InputError(
            f'mean motion {w0!r} rad/s is out of range: ω0² = {w0 * w0!r} is not a normal number'
        )
    return w0


@dataclass(frozen=True)
class CircularOrbit:
    """Circular orbit of mean motion ``mean_motion`` ω0 in rad/s."""

    mean_motion: float

    def __post_init__(self) -> None:
        check_mean_motion(self.mean_motion)

    @classmethod
    def from_altitude(
        cls, altitude_m: float, mu: float = MU_EARTH, body_radius_m: float = R_EARTH
    ) -> CircularOrbit:
        """ω0 = √(μ / r³), r = body radius + altitude (m); μ in m³/s²."""
        if not (math.isfinite(altitude_m) and altitude_m > -body_radius_m):
            raise InputError(
                f"altitude must be finite and above the body's centre, got {altitude_m!r} m"
            )
        if not (math.isfinite(mu) and mu > 0.0):
            raise InputError(f'gravitational parameter must be positive, got {mu!r} m^3/s^2')
        r = body_radius_m + altitude_m
        w2 = mu / r / r / r  # (r**3 may overflow; this underflows)
        if not w2 > 0.0:
            raise InputError(
                f'altitude {altitude_m!r} m is out of range: the orbital rate underflows'
            )
        return cls(math.sqrt(w2))

    @property
    def period_s(self) -> float:
        return 2.0 * math.pi / self.mean_motion


@dataclass(frozen=True)
class TidalEnvironment:
    """
    A rotating frame and the tidal tensor H of the gravity gradient on a body at rest in it.

    The frame rotates at ω0 (rad/s) about Y; H is in frame components, units of ω0².

    V(R) = ω0² [(3/2) tr(H R J Rᵀ) − ½ yᵀJy] − ω0 k·y (module docstring).  ``reduced``
    gives (q, h_eff, Q): Q rows = X', Y, U (the tidal frame, frame components), with
    (3/2)H − ½YYᵀ ≅ −½ q (YYᵀ − 3 h_eff UUᵀ).
    """

    mean_motion: float
    tidal: np.ndarray
    kind: str = 'circular'
    point: str | None = None
    mass_ratio: float | None = None
    q: float = field(init=False)
    h_eff: float = field(init=False)
    tidal_frame: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        w0 = float(self.mean_motion)
        if not (math.isfinite(w0) and w0 > 0.0):
            raise ValueError(
                f'mean motion must be a positive finite rad/s value, got {self.mean_motion!r}'
            )
        H = np.array(self.tidal, dtype=float)
        if H.shape != (3, 3) or not np.allclose(H, H.T, atol=1e-14 * max(1.0, np.abs(H).max())):
            raise ValueError('tidal tensor must be a symmetric 3x3 matrix')
        H = 0.5 * (H + H.T)
        if abs(H[0, 1]) + abs(H[1, 2]) > 1e-12 * max(1.0, np.abs(H).max()):
            raise ValueError(
                "the frame's rotation axis Y must be an eigenvector of the tidal tensor "
                '(a point in the plane of the primaries)'
            )
        block = H[np.ix_([0, 2], [0, 2])]
        vals, vecs = np.linalg.eigh(block)
        h_w, h_u = float(vals[0]), float(vals[1])
        u = vecs[:, 1]
        # sign: U·X > 0 (β' of section 4 of seed 001 has X = seed-y component cos θ > 0);
        # U = +Z when U ⟂ X (the collinear points, the circular orbit)
        if u[0] < -1e-15 or (abs(u[0]) <= 1e-15 and u[1] < 0):
            u = -u
        U = np.array([u[0], 0.0, u[1]])
        if abs(h_u - h_w) <= 1e-15 and np.abs(H).max() > 0:
            U = np.array([0.0, 0.0, 1.0])
        h_Y = float(H[1, 1])
        q = 1.0 + 3.0 * (h_w - h_Y)
        if not q > 0.0:
            raise ValueError(f'tidal tensor gives a non-positive rate factor q = {q}')
        Y = np.array([0.0, 1.0, 0.0])
        Q = np.array([np.cross(Y, U), Y, U])
        object.__setattr__(self, 'mean_motion', w0)
        object.__setattr__(self, 'tidal', H)
        object.__setattr__(self, 'q', q)
        object.__setattr__(self, 'h_eff', (h_u - h_w) / q)
        object.__setattr__(self, 'tidal_frame', Q)

    @classmethod
    def circular(cls, mean_motion: float) -> TidalEnvironment:
        """Circular orbit about one body: H = Z Zᵀ (h°_α = 1), seed 000's orbital frame."""
        return cls(mean_motion, np.diag([0.0, 0.0, 1.0]), 'circular')

    @classmethod
    def libration(
        cls,
        point: str,
        mass_ratio: float = MU_EARTH_MOON,
        mean_motion: float = MEAN_MOTION_EARTH_MOON,
    ) -> TidalEnvironment:
        """
        Return the environment with the centre of mass at Lk (``point``).

        The primaries have μ = ``mass_ratio``; the frame rate is ``mean_motion``.
        """
        pos = point_position(mass_ratio, point)
        H = FRAME_FROM_SEED @ tidal_tensor_seed(mass_ratio, pos) @ SEED_FROM_FRAME
        return cls(mean_motion, H, 'libration', point, float(mass_ratio))

    # -- physics ------------------------------------------------------------------------

    def potential(
        self, dcm: ArrayLike, inertia: ArrayLike, rotor_momentum: ArrayLike = (0.0, 0.0, 0.0)
    ) -> np.ndarray:
        """V(R) in J (module docstring) for DCMs (n, 3, 3) or (3, 3), body-frame J and k."""
        R = np.asarray(dcm, dtype=float)
        J = np.asarray(inertia, dtype=float)
        k = np.asarray(rotor_momentum, dtype=float)
        w0 = self.mean_motion
        RJR = R @ J @ np.swapaxes(R, -1, -2)
        y = R[..., 1, :]
        V: np.ndarray = w0 * w0 * (
            1.5 * np.einsum('ij,...ij->...', self.tidal, RJR) - 0.5 * RJR[..., 1, 1]
        ) - w0 * (y @ k)
        return V

    def gravity_torque(self, dcm: ArrayLike, inertia: ArrayLike) -> np.ndarray:
        """
        Gravity-gradient torque (N·m, body axes) 3 ω0² vee(J N − N J), N = Rᵀ H R.

        For H = Σ h_i u_i u_iᵀ this is 3 ω0² Σ h_i ũ_i × J ũ_i (ũ_i in body axes): for the
        circular orbit 3 ω0² z × Jz (seed 000 (1.2)).
        """
        R = np.asarray(dcm, dtype=float)
        J = np.asarray(inertia, dtype=float)
        N = np.swapaxes(R, -1, -2) @ self.tidal @ R
        C = J @ N - N @ J
        return (
            3.0
            * self.mean_motion**2
            * np.stack((C[..., 2, 1], C[..., 0, 2], C[..., 1, 0]), axis=-1)
        )

    def equilibrium_residual(
        self,
        dcm: ArrayLike,
        inertia: ArrayLike,
        rotor_momentum: ArrayLike = (0.0, 0.0, 0.0),
        torque: ArrayLike = (0.0, 0.0, 0.0),
    ) -> np.ndarray:
        """
        Torque balance (N·m, body axes) of an attitude at rest in the frame, zero at equilibrium.

        ω0² y × Jy + ω0 y × k − τ_g(R) − T    (Euler's equation with ω = ω0 y, L = Jω + k).
        """
        R = np.asarray(dcm, dtype=float)
        J = np.asarray(inertia, dtype=float)
        y = R[..., 1, :]
        w0 = self.mean_motion
        k = np.asarray(rotor_momentum, dtype=float)
        result: np.ndarray = (
            w0 * w0 * cross(y, y @ J.T)
            + w0 * cross(y, k)
            - self.gravity_torque(R, J)
            - np.asarray(torque, dtype=float)
        )
        return result

    def to_dict(self) -> dict[str, Any]:
        return {
            'kind': self.kind,
            'point': self.point,
            'mass_ratio': self.mass_ratio,
            'mean_motion': self.mean_motion,
            'tidal_tensor': self.tidal.tolist(),
            'q': self.q,
            'h_eff': self.h_eff,
            'tidal_axis': self.tidal_frame[2].tolist(),
        }


#: what takes the place of an environment: itself, a circular orbit, or its mean motion (rad/s)
EnvironmentLike = TidalEnvironment | CircularOrbit | float


def as_environment(environment: EnvironmentLike | None) -> TidalEnvironment:
    """
    Return a TidalEnvironment from itself, a CircularOrbit or a mean motion (rad/s, circular).

    None (a caller given neither an environment nor a mean motion): TypeError.
    """
    if isinstance(environment, TidalEnvironment):
        return environment
    if isinstance(environment, CircularOrbit):
        return TidalEnvironment.circular(environment.mean_motion)
    if environment is None:
        raise TypeError('an environment or a mean motion is needed')
    return TidalEnvironment.circular(float(environment))


def environment(
    orbit_type: str = 'circular',
    *,
    mean_motion: float,
    point: str | None = None,
    mass_ratio: float = MU_EARTH_MOON,
) -> TidalEnvironment:
    """
    Build the environment the node/CLI parameters describe.

    The parameters: ``orbit.type`` (circular | libration), ``libration.point``,
    ``libration.mass_ratio``, ``libration.mean_motion``.
    """
    if orbit_type == 'circular':
        return TidalEnvironment.circular(mean_motion)
    if orbit_type == 'libration':
        if point is None:
            raise ValueError('a libration environment needs a point L1..L5')
        return TidalEnvironment.libration(point, mass_ratio, mean_motion)
    raise ValueError(f"orbit type must be 'circular' or 'libration', got {orbit_type!r}")
