# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``sat-equilibria libration``: the inverse problem of seed 001 at a libration point."""

from __future__ import annotations

import argparse
import json
from typing import TextIO

import numpy as np

from .common import add_inertia_arguments, finite, spacecraft_of
from ..errors import UsageError


def add_arguments(sub) -> None:
    lib = sub.add_parser(
        'libration',
        help='seed 001 inverse problem: the rotor momentum that makes an attitude an '
        'equilibrium at a libration point',
        description='Given the body direction to point along the x axis (L1–L3: at the '
        'primaries) or along β′ (L4, L5), and ν0 (kg·m²), the orientations and the '
        'required gyrostatic momentum k (N·m·s, body axes), both signs of λ0.',
    )
    src2 = lib.add_mutually_exclusive_group(required=True)
    add_inertia_arguments(src2)
    lib.add_argument(
        '--direction',
        nargs=3,
        type=finite,
        required=True,
        metavar=('DX', 'DY', 'DZ'),
        help='body direction (body axes) to align',
    )
    lib.add_argument('--nu0', type=finite, required=True, help='ν0 of seed 001 (2.4), kg·m²')
    lib.add_argument('--point', choices=['L1', 'L2', 'L3', 'L4', 'L5'], default='L1')
    lib.add_argument('--mass-ratio', type=finite, default=None, metavar='MU')
    lib.add_argument(
        '--mean-motion',
        type=finite,
        default=None,
        metavar='W0',
        help="primaries' orbital rate, rad/s (default: Earth–Moon)",
    )
    lib.add_argument(
        '--circular', action='store_true', help='a circular orbit about one body instead (h = 1)'
    )
    lib.add_argument('--json', action='store_true')


def run(args: argparse.Namespace, out: TextIO) -> int:
    from ..core.gyrostat import libration_inverse
    from ..core.libration import MU_EARTH_MOON

    sc = spacecraft_of(args)
    if not np.linalg.norm(args.direction) > 0:
        raise UsageError('--direction must be a nonzero vector')
    inertia = sc.inertia
    try:
        record = libration_inverse(
            inertia,
            np.asarray(args.direction) / np.linalg.norm(args.direction),
            args.nu0,
            point=args.point,
            mass_ratio=MU_EARTH_MOON if args.mass_ratio is None else args.mass_ratio,
            mean_motion=args.mean_motion,
            circular=args.circular,
        )
    except ValueError as err:
        raise UsageError(str(err)) from None
    if args.json:
        json.dump(record, out, default=float)
        out.write('\n')
        return 0
    sols = record.get('solutions', [])
    out.write(f'{"circular orbit" if args.circular else args.point}: {len(sols)} solution(s)\n')
    for i, item in enumerate(sols):
        q = item.get('quaternion_xyzw')
        k = item.get('rotor_momentum_nms')
        out.write(
            f'  #{i}: q = {np.round(q, 6).tolist()}  k = {np.round(k, 9).tolist()} N·m·s  '
            f'torque residual {item.get("torque_residual_nm", float("nan")):.2e} N·m\n'
        )
    return 0
