# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Shared pieces of the subcommands: number parsing, the spacecraft options, warnings."""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path
import re
import sys
from typing import TYPE_CHECKING

from ..core.model import Spacecraft
from ..errors import InvalidInertia, UsageError

if TYPE_CHECKING:
    from ..core.environment import CircularOrbit

#: argparse only takes "-1" and "-.5" for negative numbers; torques are written "-5e-7".
NEGATIVE_NUMBER = re.compile(r'^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$')


def finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'not a number: {text!r}') from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f'not a finite number: {text!r}')
    return value


#: picture formats that matplotlib's Agg writes without LaTeX or other tools (``savefig`` by
#: suffix)
PICTURE_SUFFIXES = (
    '.png',
    '.pdf',
    '.svg',
    '.svgz',
    '.eps',
    '.ps',
    '.jpg',
    '.jpeg',
    '.tif',
    '.tiff',
    '.webp',
)
#: the largest --seed: numpy's SeedSequence takes any non-negative integer; 128 bits are its
#: entropy
SEED_MAX = 2**128 - 1


def add_inertia_arguments(group, prefix: str = '', tensor: str = 'inertia tensor entries') -> None:
    """
    Add ``--inertia`` (principal moments) and ``--inertia-tensor`` (six entries) to ``group``.

    Both in kg·m², body axes (the tensor as geometry_msgs/Inertia orders it); ``prefix`` starts
    both helps (e.g. 'torque cube: '), ``tensor`` names the tensor's entries in its help.
    """
    group.add_argument(
        '--inertia',
        nargs=3,
        type=finite,
        metavar=('I1', 'I2', 'I3'),
        help=f'{prefix}principal moments about body x, y, z, kg·m²',
    )
    group.add_argument(
        '--inertia-tensor',
        nargs=6,
        type=finite,
        metavar=('IXX', 'IYY', 'IZZ', 'IXY', 'IXZ', 'IYZ'),
        help=f'{prefix}{tensor} in body axes, kg·m² (geometry_msgs/Inertia convention)',
    )


def count(text: str) -> int:
    """
    Parse a whole number, also one written like a float.

    People write sample counts so: ``1e6``, ``2.5e3``.
    """
    text = text.strip()
    try:
        if re.fullmatch(r'[+-]?\d+(_\d+)*', text):
            return int(text)  # (ValueError beyond 4300 digits)
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'not a whole number: {text!r}') from None
    if not math.isfinite(value) or value != math.floor(value):
        raise argparse.ArgumentTypeError(f'not a whole number: {text!r}')
    return int(value)


def seed(text: str) -> int:
    """Return a random seed: a whole number in 0 … 2^128 − 1."""
    try:
        value = int(text) if len(text) <= 100 else -1
    except ValueError:
        raise argparse.ArgumentTypeError(f'not a whole number: {text!r}') from None
    if not 0 <= value <= SEED_MAX:
        raise argparse.ArgumentTypeError(f'a seed is a whole number in 0 … 2^128 − 1, got {text}')
    return value


def check_writable(path: Path, what: str) -> None:
    """
    ``UsageError`` unless ``path`` could be created or replaced.

    Its nearest existing ancestor is a directory this process may write in (checked before any
    work).
    """
    parent = path.expanduser().absolute().parent
    while not parent.exists():
        if parent.is_symlink():
            raise UsageError(f'{what} {path}: {parent} is a broken symbolic link')
        parent = parent.parent
    if not parent.is_dir():
        raise UsageError(f'{what} {path}: {parent} is not a directory')
    if not os.access(parent, os.W_OK | os.X_OK):
        raise UsageError(f'{what} {path}: {parent} is not writable')


def check_picture(path: Path, option: str = '--out') -> None:
    """
    ``UsageError`` unless ``path`` is a picture this command can write, before any work.

    A known suffix (``PICTURE_SUFFIXES``), not a directory, in an existing writable directory.
    """
    if path.suffix.lower() not in PICTURE_SUFFIXES:
        raise UsageError(
            f"{option} {path}: the picture's suffix must be one of {', '.join(PICTURE_SUFFIXES)}"
        )
    if path.is_dir():
        raise UsageError(f'{option} {path} is a directory')
    parent = path.expanduser().absolute().parent
    if not parent.is_dir():
        raise UsageError(f'{option} {path}: no directory {parent}')
    check_writable(path, option)


def spacecraft_of(args: argparse.Namespace) -> Spacecraft:
    """
    Return the spacecraft of ``--inertia`` or ``--inertia-tensor``.

    ``--inertia`` gives the principal moments, ``--inertia-tensor`` the tensor's entries.
    """
    try:
        return (
            Spacecraft.from_principal(*args.inertia)
            if args.inertia is not None
            else Spacecraft.from_tensor(*args.inertia_tensor)
        )
    except (InvalidInertia, ValueError) as err:
        raise UsageError(str(err)) from None


def orbit_of(args: argparse.Namespace) -> CircularOrbit:
    """
    Return the circular orbit of ``--mean-motion W0`` (rad/s) or ``--altitude H`` (m, ``--mu``).

    ``UsageError`` for a rate or an altitude that gives no orbit.
    """
    from ..core.environment import CircularOrbit

    try:
        if args.mean_motion is not None:
            return CircularOrbit(args.mean_motion)
        return CircularOrbit.from_altitude(args.altitude, mu=args.mu)
    except ValueError as err:
        raise UsageError(str(err)) from None


def gyrostat_environment(args: argparse.Namespace):
    """
    Return the TidalEnvironment the arguments give.

    That of ``--libration-point Lk [--mass-ratio MU] [--mean-motion W0]`` (default the
    Earth–Moon primaries) or of a circular orbit (``--mean-motion``/``--altitude``).
    """
    from ..core.environment import environment
    from ..core.libration import MEAN_MOTION_EARTH_MOON, MU_EARTH_MOON

    try:
        if args.libration_point is not None:
            if args.altitude is not None:
                raise UsageError(
                    '--altitude is for a circular orbit; give --mean-motion of the primaries'
                )
            mu = MU_EARTH_MOON if args.mass_ratio is None else args.mass_ratio
            w0 = args.mean_motion if args.mean_motion is not None else MEAN_MOTION_EARTH_MOON
            return environment(
                'libration', mean_motion=w0, point=args.libration_point, mass_ratio=mu
            )
        if args.mass_ratio is not None:
            raise UsageError('--mass-ratio goes with --libration-point')
        if args.mean_motion is None and args.altitude is None:
            raise UsageError('a circular orbit needs --mean-motion W0 or --altitude H')
        return environment('circular', mean_motion=orbit_of(args).mean_motion)
    except ValueError as err:
        raise UsageError(str(err)) from None


def warn(text: str) -> None:
    sys.stderr.write(f'sat-equilibria: warning: {text}\n')


__all__ = [
    'NEGATIVE_NUMBER',
    'PICTURE_SUFFIXES',
    'SEED_MAX',
    'UsageError',
    'check_picture',
    'check_writable',
    'count',
    'finite',
    'gyrostat_environment',
    'math',
    'orbit_of',
    'seed',
    'spacecraft_of',
    'warn',
]
