"""Shared pieces of the subcommands: number parsing, the spacecraft options, warnings."""

from __future__ import annotations

import argparse
import math
import re
import sys

from ..core.model import Spacecraft
from ..errors import InvalidInertia, UsageError

#: argparse only takes "-1" and "-.5" for negative numbers; torques are written "-5e-7".
NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def spacecraft_of(args: argparse.Namespace) -> Spacecraft:
    """The spacecraft of ``--inertia`` (principal moments) or ``--inertia-tensor`` (entries)."""
    try:
        return (Spacecraft.from_principal(*args.inertia) if args.inertia is not None
                else Spacecraft.from_tensor(*args.inertia_tensor))
    except (InvalidInertia, ValueError) as err:
        raise UsageError(str(err)) from None


def gyrostat_environment(args: argparse.Namespace):
    """The TidalEnvironment of ``--libration-point Lk [--mass-ratio MU] [--mean-motion W0]``
    (default the Earth–Moon primaries) or of a circular orbit (``--mean-motion``/``--altitude``)."""
    from ..core.environment import CircularOrbit, environment
    from ..core.libration import MEAN_MOTION_EARTH_MOON, MU_EARTH_MOON

    try:
        if args.libration_point is not None:
            if args.altitude is not None:
                raise UsageError("--altitude is for a circular orbit; give --mean-motion of the primaries")
            mu = MU_EARTH_MOON if args.mass_ratio is None else args.mass_ratio
            w0 = args.mean_motion if args.mean_motion is not None else MEAN_MOTION_EARTH_MOON
            return environment("libration", mean_motion=w0, point=args.libration_point, mass_ratio=mu)
        if args.mass_ratio is not None:
            raise UsageError("--mass-ratio goes with --libration-point")
        if args.mean_motion is None and args.altitude is None:
            raise UsageError("a circular orbit needs --mean-motion W0 or --altitude H")
        orbit = (CircularOrbit(args.mean_motion) if args.mean_motion is not None
                 else CircularOrbit.from_altitude(args.altitude, mu=args.mu))
        return environment("circular", mean_motion=orbit.mean_motion)
    except ValueError as err:
        raise UsageError(str(err)) from None


def warn(text: str) -> None:
    sys.stderr.write(f"sat-equilibria: warning: {text}\n")


__all__ = ["NEGATIVE_NUMBER", "UsageError", "finite", "gyrostat_environment", "math", "spacecraft_of", "warn"]
