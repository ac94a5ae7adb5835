# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``sat-equilibria atlas``.

The number of equilibria at every voxel of a cube of torques, on Dask, stored as a Zarr array
(``scale/atlas.py``); a JSON summary on stdout.

Dask is imported only when the command runs (``solve`` stays fast and ROS-free).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
import sys
import time
from typing import cast, TextIO

from .common import add_inertia_arguments, check_writable, finite, orbit_of, spacecraft_of
from ..core.environment import MU_EARTH
from ..errors import UsageError

#: = scale.atlas.DEFAULT_EXTENT (not imported: that module loads dask)
DEFAULT_EXTENT = math.sqrt(13.0 / 3.0)
#: the largest |a|, |b|, |c| of a cube: far beyond every equilibrium, far below overflow of
#: a² + b² + c²
MAX_ABC_REACH = 1e100


def add_arguments(sub) -> None:
    p = sub.add_parser(
        'atlas',
        help='number of equilibria on a 3-D grid of (a, b, c) or body torques, stored as Zarr'
        ' (Dask)',
        description='Classify every voxel centre of the (a, b, c) cube [-L, L]^3, or of the'
        ' body-torque cube [-T, T]^3 (N·m) of a spacecraft on a circular orbit, and store the'
        ' counts as a chunked Zarr array of int8 at --out. A JSON summary (volume fraction of each'
        ' count) goes to stdout.',
    )
    p.add_argument(
        '--resolution', type=int, required=True, metavar='R', help='voxels per side (R³ in all)'
    )
    p.add_argument(
        '--extent',
        type=finite,
        default=None,
        metavar='L',
        help='half-width of the (a, b, c) cube (default √(13/3) ≈ 2.082: every equilibrium)',
    )
    src = p.add_mutually_exclusive_group()
    add_inertia_arguments(src, prefix='torque cube: ')
    p.add_argument(
        '--torque-extent',
        type=finite,
        metavar='T_NM',
        help='half-width of the body-torque cube, N·m (with --inertia/--inertia-tensor)',
    )
    rate = p.add_mutually_exclusive_group()
    rate.add_argument(
        '--altitude', type=finite, metavar='H', help='circular orbit altitude above the equator, m'
    )
    rate.add_argument('--mean-motion', type=finite, metavar='W0', help='orbital rate ω0, rad/s')
    p.add_argument(
        '--mu',
        type=finite,
        default=MU_EARTH,
        help='gravitational parameter, m³/s² (default: Earth)',
    )
    p.add_argument(
        '--out', type=Path, required=True, metavar='PATH.zarr', help='the Zarr store to write'
    )
    p.add_argument(
        '--overwrite',
        action='store_true',
        help='replace an earlier atlas at --out (never anything else: another Zarr store, other'
        ' files)',
    )
    p.add_argument(
        '--chunk',
        type=int,
        default=128,
        metavar='N',
        help='edge of a block and of a Zarr chunk (128)',
    )
    where = p.add_mutually_exclusive_group()
    where.add_argument(
        '--workers', type=int, metavar='K', help='a local Dask cluster of K worker processes'
    )
    where.add_argument(
        '--scheduler',
        metavar='ADDRESS',
        help='an existing Dask scheduler (tcp://host:8786); --out on a file system every worker'
        ' shares',
    )
    p.add_argument('--progress', action='store_true', help='a progress line on stderr')


def run(args: argparse.Namespace, out: TextIO) -> int:
    torque = args.inertia is not None or args.inertia_tensor is not None
    orbit = args.altitude is not None or args.mean_motion is not None
    if args.resolution < 2:
        raise UsageError(f'--resolution must be at least 2 voxels per side, got {args.resolution}')
    if args.chunk < 1:
        raise UsageError(f'--chunk must be a positive number of voxels, got {args.chunk}')
    if args.workers is not None and args.workers < 1:
        raise UsageError(f'--workers must be at least 1, got {args.workers}')
    if torque:
        if args.extent is not None:
            raise UsageError(
                '--extent is the half-width of the (a, b, c) cube; a torque cube takes'
                ' --torque-extent'
            )
        if args.torque_extent is None:
            raise UsageError(
                'a torque cube (--inertia/--inertia-tensor) needs --torque-extent T_NM'
            )
        if not orbit:
            raise UsageError('a torque cube needs the orbit: --altitude H or --mean-motion W0')
        if not args.torque_extent > 0:
            raise UsageError(f'--torque-extent must be positive (N·m), got {args.torque_extent:g}')
    else:
        if args.torque_extent is not None or orbit:
            raise UsageError(
                '--torque-extent, --altitude and --mean-motion go with --inertia or'
                ' --inertia-tensor'
            )
        if args.extent is not None and not args.extent > 0:
            raise UsageError(f'--extent must be positive, got {args.extent:g}')

    from ..scale.atlas import (
        AtlasCube,
        build_atlas,
        check_atlas_size,
        check_output,
        MAX_CHUNK,
        MAX_RESOLUTION,
    )
    from ..scale.cluster import check_scheduler_address, Where

    # everything checked before any work or cluster: sizes, memory, the address, the output path
    if args.resolution > MAX_RESOLUTION:
        raise UsageError(
            f'--resolution must be at most {MAX_RESOLUTION} voxels per side, got {args.resolution}'
        )
    if args.chunk > MAX_CHUNK:
        raise UsageError(f'--chunk must be at most {MAX_CHUNK} voxels, got {args.chunk}')
    where = Where(
        workers=args.workers or 0,
        scheduler=None if args.scheduler is None else check_scheduler_address(args.scheduler),
    )
    check_atlas_size(args.resolution, args.chunk, where)
    check_writable(args.out, '--out')
    check_output(args.out.expanduser().absolute(), args.overwrite)
    try:
        if torque:
            w0 = orbit_of(args).mean_motion
            cube = AtlasCube(
                args.resolution,
                cast(float, args.torque_extent),  # (checked above: not None)
                spacecraft_of(args),
                w0,
            )
        else:
            cube = AtlasCube(
                args.resolution, DEFAULT_EXTENT if args.extent is None else args.extent
            )
    except ValueError as err:  # (InputError is one) an orbit or a cube that cannot be
        raise UsageError(str(err)) from None
    if (
        reach := max(cube.abc_reach())
    ) > MAX_ABC_REACH:  # their squares would overflow in the classification
        raise UsageError(
            f'the cube reaches |a|, |b| or |c| = {reach:.3g}, beyond {MAX_ABC_REACH:g}: no'
            f' equilibrium exists beyond a² + b² + c² = 13/3, so a smaller cube holds every one'
        )
    bar = _ProgressLine(sys.stderr) if args.progress else None
    try:
        summary = build_atlas(
            cube, args.out, chunk=args.chunk, where=where, overwrite=args.overwrite, progress=bar
        )
    finally:
        if bar is not None:
            bar.close()
    out.write(json.dumps(summary.to_json()) + '\n')
    return 0


class _ProgressLine:
    """
    A progress line, ``atlas: 37/512 blocks (7%), 12 s``, rewritten in place on a stream.

    It is rewritten at most 5 times a second.
    """

    def __init__(self, stream: TextIO) -> None:
        self.stream, self.t0, self.last, self.drawn = stream, time.monotonic(), -math.inf, False

    def __call__(self, done: int, total: int) -> None:
        now = time.monotonic()
        if done < total and now - self.last < 0.2:
            return
        self.last, self.drawn = now, True
        self.stream.write(
            f'\ratlas: {done}/{total} blocks ({100 * done // total}%), {now - self.t0:.0f} s'
        )
        self.stream.flush()

    def close(self) -> None:
        if self.drawn:
            self.stream.write('\n')
            self.stream.flush()
