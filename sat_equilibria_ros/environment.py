"""Orbital environments.  For now: a circular orbit about one body (seed 000 §1)."""

from __future__ import annotations

import math
from dataclasses import dataclass

#: Earth's gravitational parameter, m³/s² (EGM2008 / WGS-84).
MU_EARTH = 3.986004418e14
#: Earth's equatorial radius, m (WGS-84).
R_EARTH = 6378137.0


@dataclass(frozen=True)
class CircularOrbit:
    """Circular orbit of mean motion ``mean_motion`` ω0 in rad/s."""

    mean_motion: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mean_motion) and self.mean_motion > 0.0):
            raise ValueError(f"mean motion must be a positive finite rad/s value, got {self.mean_motion!r}")

    @classmethod
    def from_altitude(cls, altitude_m: float, mu: float = MU_EARTH, body_radius_m: float = R_EARTH) -> "CircularOrbit":
        """ω0 = √(μ / r³), r = body radius + altitude (m); μ in m³/s²."""
        if not (math.isfinite(altitude_m) and altitude_m > -body_radius_m):
            raise ValueError(f"altitude must be finite and above the body's centre, got {altitude_m!r} m")
        if not (math.isfinite(mu) and mu > 0.0):
            raise ValueError(f"gravitational parameter must be positive, got {mu!r} m^3/s^2")
        r = body_radius_m + altitude_m
        return cls(math.sqrt(mu / r**3))

    @property
    def period_s(self) -> float:
        return 2.0 * math.pi / self.mean_motion
