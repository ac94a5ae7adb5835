# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``sat-equilibria demo``: the ground-simulation graph (advisor, disturbance, spacecraft)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TextIO

from .common import check_writable, finite
from ..errors import UsageError

#: the longest demo: 60-second steps of simulated time, a few seconds of wall time per orbit
MAX_ORBITS = 1000.0


def add_arguments(sub) -> None:
    d = sub.add_parser(
        'demo',
        help='the ground-simulation graph: advisor, disturbance source, simulated spacecraft',
        description='Runs the advisor node, a drifting disturbance torque and a simulated'
        ' spacecraft on simulated time, logs to MCAP, writes the review report, prints a summary.',
    )
    d.add_argument(
        '--config', type=Path, help='parameter file (default config/microsat_500km.yaml)'
    )
    d.add_argument(
        '--out', type=Path, help='output directory (default $SAT_EQUILIBRIA_OUT or out/demo)'
    )
    d.add_argument(
        '--orbits',
        type=finite,
        default=12.0,
        help=f'simulated orbits, in (0, {MAX_ORBITS:g}] (default 12)',
    )
    d.add_argument(
        '--plant',
        choices=('embedded', 'basilisk'),
        default='embedded',
        help='the spacecraft simulator: the embedded integrator (default, fast) or Basilisk '
        '(the basilisk_plant node, config/basilisk_plant.yaml)',
    )


def run(args: argparse.Namespace, out: TextIO) -> int:
    if not 0 < args.orbits <= MAX_ORBITS:
        raise UsageError(f'--orbits must be in (0, {MAX_ORBITS:g}], got {args.orbits:g}')
    if args.config is not None and not args.config.is_file():
        raise UsageError(f'--config {args.config}: no such parameter file')
    if args.out is not None:
        if args.out.exists() and not args.out.is_dir():
            raise UsageError(f'--out {args.out} exists and is not a directory')
        check_writable(args.out, '--out')
    from ..ros.demo import main as demo_main  # rclpy only now

    return demo_main(args.config, args.out, args.orbits, plant=args.plant)
