# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``sat-equilibria map`` and ``torque-map``: region maps (seed 000 Figs. 1–8)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TextIO

from .common import add_inertia_arguments, check_picture, finite, orbit_of, spacecraft_of
from ..core.environment import MU_EARTH
from ..errors import UsageError


def add_arguments(sub) -> None:
    mp = sub.add_parser(
        'map', help='regions of the (b, c) plane at fixed a, like Figs. 1–8 of seed 000'
    )
    mp.add_argument('--a', type=finite, required=True, help='the fixed dimensionless a')
    mp.add_argument(
        '--extent', type=finite, default=2.0, help='half-width of the square (default 2)'
    )
    mp.add_argument(
        '--resolution', type=int, default=801, help='grid points per side (default 801)'
    )
    mp.add_argument('--out', type=Path, default=Path('map.png'))

    tm = sub.add_parser(
        'torque-map', help='regions over two body torque components (N·m) of a spacecraft'
    )
    src3 = tm.add_mutually_exclusive_group(required=True)
    add_inertia_arguments(src3)
    rate3 = tm.add_mutually_exclusive_group(required=True)
    rate3.add_argument('--mean-motion', type=finite, metavar='W0')
    rate3.add_argument('--altitude', type=finite, metavar='H')
    tm.add_argument('--mu', type=finite, default=MU_EARTH)
    tm.add_argument(
        '--torque',
        nargs=3,
        type=finite,
        default=[0.0, 0.0, 0.0],
        metavar=('TX', 'TY', 'TZ'),
        help='body torque, N·m; the two swept components are replaced',
    )
    tm.add_argument(
        '--axes',
        nargs=2,
        choices=['x', 'y', 'z'],
        default=['x', 'y'],
        help='swept body components: horizontal, vertical (default x y)',
    )
    tm.add_argument(
        '--extent-nm', type=finite, required=True, help='half-width of the swept square, N·m'
    )
    tm.add_argument('--resolution', type=int, default=401)
    tm.add_argument('--out', type=Path, default=Path('torque_map.png'))


def run(args: argparse.Namespace, out: TextIO) -> int:
    from ..core.maps import draw_map, draw_torque_map

    check_picture(args.out)  # before the map is computed, not after
    if not 11 <= args.resolution <= 5001:
        raise UsageError('--resolution must be between 11 and 5001')
    if args.command == 'map':
        if not 0 < args.extent <= 100:
            raise UsageError(
                '--extent must be in (0, 100] (nothing exists beyond |a, b, c| > 2.1)'
            )
        regions = draw_map(args.a, str(args.out), extent=args.extent, resolution=args.resolution)
    else:
        sc = spacecraft_of(args)
        if not 0 < args.extent_nm <= 1e12:
            raise UsageError('--extent-nm must be in (0, 1e12] N·m')
        try:
            w0 = orbit_of(args).mean_motion
            i, j = ('xyz'.index(a) for a in args.axes)
            axes = (i, j)
            regions = draw_torque_map(
                sc,
                w0,
                args.torque,
                axes=axes,
                extent_nm=args.extent_nm,
                out_png=str(args.out),
                resolution=args.resolution,
            )
        except ValueError as err:
            raise UsageError(str(err)) from None
    summary = ', '.join(
        f'{n} region(s) with {count}' for count, n in sorted(regions.items(), reverse=True) if n
    )
    out.write(f'{args.out}: {summary or "no region"}\n')
    return 0
