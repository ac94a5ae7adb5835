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


def warn(text: str) -> None:
    sys.stderr.write(f"sat-equilibria: warning: {text}\n")


__all__ = ["NEGATIVE_NUMBER", "UsageError", "finite", "math", "spacecraft_of", "warn"]
