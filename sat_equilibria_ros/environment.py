"""Orbital environments.  For now: a circular orbit about one body (seed 000 §1)."""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

from .errors import InputError

#: Earth's gravitational parameter, m³/s² (EGM2008 / WGS-84).
MU_EARTH = 3.986004418e14
#: Earth's equatorial radius, m (WGS-84).
R_EARTH = 6378137.0


def check_mean_motion(mean_motion: float) -> float:
    """ω0 (rad/s) if it is positive and finite and ω0² is a normal float, else ``InputError``.

    ω0² scales every gravity-gradient torque: an ω0 whose square underflows (≲ 1e-154 rad/s)
    or overflows would turn the dimensionless torque into NaN or 0 (silently wrong)."""
    w0 = float(mean_motion)
    if not (math.isfinite(w0) and w0 > 0.0):
        raise InputError(f"mean motion must be a positive finite rad/s value, got {mean_motion!r}")
    if not (math.isfinite(w0 * w0) and w0 * w0 >= sys.float_info.min):
        raise InputError(f"mean motion {w0!r} rad/s is out of range: ω0² = {w0 * w0!r} is not a normal number")
    return w0


@dataclass(frozen=True)
class CircularOrbit:
    """Circular orbit of mean motion ``mean_motion`` ω0 in rad/s."""

    mean_motion: float

    def __post_init__(self) -> None:
        check_mean_motion(self.mean_motion)

    @classmethod
    def from_altitude(cls, altitude_m: float, mu: float = MU_EARTH, body_radius_m: float = R_EARTH) -> "CircularOrbit":
        """ω0 = √(μ / r³), r = body radius + altitude (m); μ in m³/s²."""
        if not (math.isfinite(altitude_m) and altitude_m > -body_radius_m):
            raise InputError(f"altitude must be finite and above the body's centre, got {altitude_m!r} m")
        if not (math.isfinite(mu) and mu > 0.0):
            raise InputError(f"gravitational parameter must be positive, got {mu!r} m^3/s^2")
        r = body_radius_m + altitude_m
        return cls(math.sqrt(mu / r**3))

    @property
    def period_s(self) -> float:
        return 2.0 * math.pi / self.mean_motion
