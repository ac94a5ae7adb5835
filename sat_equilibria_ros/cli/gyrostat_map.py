# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``sat-equilibria gyrostat-map``.

The number of equilibria over two rotor-momentum components (N·m·s, body axes) of a gyrostat on a
circular orbit or at a libration point (PNG + JSON).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
import sys
import time
from typing import TextIO

from .common import (
    add_inertia_arguments,
    check_picture,
    finite,
    gyrostat_environment,
    spacecraft_of,
)
from ..core.environment import MU_EARTH
from ..errors import SolverError, UsageError


def add_arguments(sub) -> None:
    g = sub.add_parser(
        'gyrostat-map',
        help='regions of a plane of two rotor-momentum components (seed 001 gyrostat)',
        description="Counts of the gyrostat's equilibria over k = base + u e_i + v e_j "
        '(N·m·s, body axes), every point certified, folds located; a PNG '
        'and a JSON summary on stdout.',
    )
    src = g.add_mutually_exclusive_group(required=True)
    add_inertia_arguments(src)
    rate = g.add_mutually_exclusive_group()
    rate.add_argument(
        '--mean-motion',
        type=finite,
        metavar='W0',
        help='orbital rate ω0, rad/s (of the primaries with --libration-point)',
    )
    rate.add_argument('--altitude', type=finite, metavar='H', help='circular orbit altitude, m')
    g.add_argument(
        '--mu',
        type=finite,
        default=MU_EARTH,
        help='gravitational parameter, m³/s² (default: Earth)',
    )
    g.add_argument(
        '--libration-point',
        choices=['L1', 'L2', 'L3', 'L4', 'L5'],
        help='centre of mass at this libration point of two primaries (default: a circular orbit)',
    )
    g.add_argument(
        '--mass-ratio',
        type=finite,
        default=None,
        metavar='MU',
        help="primaries' mass ratio μ = m2/(m1+m2) (default Earth–Moon 0.012150584)",
    )
    g.add_argument(
        '--axes',
        nargs=2,
        choices=['x', 'y', 'z'],
        default=['x', 'y'],
        help='swept body components of the rotor momentum: horizontal, vertical (default x y)',
    )
    g.add_argument(
        '--extent-nms',
        type=finite,
        metavar='K',
        help='half-width of the swept square, N·m·s (default: 6 q ω0 Ī, |κ| ≤ 6)',
    )
    g.add_argument(
        '--range',
        nargs=4,
        type=finite,
        metavar=('U0', 'U1', 'V0', 'V1'),
        help='swept ranges, N·m·s (instead of --extent-nms)',
    )
    g.add_argument(
        '--base',
        nargs=3,
        type=finite,
        default=[0.0, 0.0, 0.0],
        metavar=('KX', 'KY', 'KZ'),
        help='rotor momentum added to every point, N·m·s (its swept components are offsets)',
    )
    g.add_argument(
        '--torque',
        nargs=3,
        type=finite,
        metavar=('TX', 'TY', 'TZ'),
        help='constant body torque, N·m',
    )
    g.add_argument(
        '--resolution',
        type=int,
        default=60,
        help='grid points per side (default 60; even keeps the grid off the principal axes, '
        'where folds sit at round values)',
    )
    g.add_argument(
        '--fold-iterations',
        type=int,
        default=12,
        help='bisections locating each fold on a grid edge (0: none; default 12)',
    )
    g.add_argument(
        '--out',
        type=Path,
        default=Path('gyrostat_map.png'),
        help='the picture (.png, .pdf, .svg, ...; checked before the map is computed)',
    )
    g.add_argument(
        '--progress',
        action=argparse.BooleanOptionalAction,
        default=None,
        help='progress line on stderr (default: on a terminal)',
    )


class _Progress:
    def __init__(self, stream: TextIO) -> None:
        self.stream, self.t0, self.last = stream, time.monotonic(), -math.inf

    def __call__(self, done: int, total: int) -> None:
        now = time.monotonic()
        if done < total and now - self.last < 0.2:
            return
        self.last = now
        self.stream.write(
            f'\rgyrostat-map: {done}/{total} points ({100 * done // total}%),'
            f' {now - self.t0:.0f} s'
        )
        if done == total:
            self.stream.write('\n')
        self.stream.flush()


def run(args: argparse.Namespace, out: TextIO) -> int:
    from ..core.gyrostat.maps import draw_gyrostat_map, gyrostat_map

    check_picture(args.out)  # before the map is computed, not after
    if not 2 <= args.resolution <= 1001:
        raise UsageError('--resolution must be between 2 and 1001')
    if not 0 <= args.fold_iterations <= 60:
        raise UsageError('--fold-iterations must be between 0 and 60')
    if args.axes[0] == args.axes[1]:
        raise UsageError('--axes must name two different body axes')
    if args.range is not None and args.extent_nms is not None:
        raise UsageError('give --range or --extent-nms, not both')
    sc = spacecraft_of(args)
    env = gyrostat_environment(args)
    if equal := sc.equal_moments():
        # the solver's own words (solve --rotor-momentum says them after trying one point): a map
        # would try every point of the plane on the slow general arc and certify none of them
        moments = ', '.join(f'{m:g}' for m in sc.principal_moments)
        raise SolverError(
            f'principal moments {" and ".join(str(i + 1) for i in equal)} are equal'
            f' ({moments} kg·m²): '
            'two principal moments are equal: continua are not resolved, completeness NOT proved '
            '(no map drawn)'
        )
    if args.range is not None:
        u0, u1, v0, v1 = args.range
        if u0 >= u1 or v0 >= v1:
            raise UsageError('--range needs U0 < U1 and V0 < V1')
    else:
        half = (
            args.extent_nms
            if args.extent_nms is not None
            else 6.0 * env.mean_motion * env.q * float(sc.principal_moments.mean())
        )
        if not 0 < half <= 1e12:
            raise UsageError('--extent-nms must be in (0, 1e12] N·m·s')
        u0, u1, v0, v1 = -half, half, -half, half
    show = sys.stderr.isatty() if args.progress is None else args.progress
    gmap = gyrostat_map(
        sc,
        env,
        u_range=(u0, u1),
        v_range=(v0, v1),
        resolution=args.resolution,
        axes=tuple('xyz'.index(a) for a in args.axes),
        base=args.base,
        torque=args.torque,
        fold_iterations=args.fold_iterations,
        progress=_Progress(sys.stderr) if show else None,
    )
    where = env.to_dict()
    place = (
        f'libration point {where["point"]}'
        if where.get('kind') == 'libration'
        else 'circular orbit'
    )
    draw_gyrostat_map(
        gmap,
        str(args.out),
        title=f'gyrostat, {place}: number of equilibria '
        f'(moments {", ".join(f"{m:g}" for m in sc.principal_moments)} kg·m²)',
    )
    summary = gmap.to_dict() | {'png': str(args.out)}
    out.write(json.dumps(summary, indent=2) + '\n')
    if summary['not_complete']:
        sys.stderr.write(
            f'sat-equilibria: warning: {summary["not_complete"]} point(s) not certified complete '
            f'(marked × in the PNG)\n'
        )
    return 0
