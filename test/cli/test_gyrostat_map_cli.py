# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``sat-equilibria gyrostat-map`` (issue 13).

PNG + JSON, counts equal to the scalar solver, bad input.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from sat_equilibria_ros.core.environment import TidalEnvironment
from sat_equilibria_ros.core.gyrostat import solve_gyrostat
from sat_equilibria_ros.core.model import Spacecraft


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, '-m', 'sat_equilibria_ros', 'gyrostat-map', *args],
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_gyrostat_map_writes_a_png_and_a_summary(tmp_path):
    png = tmp_path / 'g.png'
    p = run(
        '--inertia',
        '10',
        '12',
        '3',
        '--mean-motion',
        '1.1e-3',
        '--resolution',
        '9',
        '--axes',
        'x',
        'z',
        '--extent-nms',
        '0.05',
        '--fold-iterations',
        '6',
        '--out',
        str(png),
    )
    assert p.returncode == 0, p.stderr
    rec = json.loads(p.stdout)
    assert png.read_bytes()[:4] == b'\x89PNG' and rec['png'] == str(png)
    assert rec['points'] == 81 and rec['not_complete'] == 0 and rec['axes'] == ['x', 'z']
    assert abs(sum(rec['fractions'].values()) - 1.0) < 1e-12
    # the centre of the square is zero rotor momentum: 24 equilibria, and the corner agrees with
    # the solver
    sc, env = Spacecraft.from_principal(10, 12, 3), TidalEnvironment.circular(1.1e-3)
    assert 24 in rec['counts_seen']
    assert solve_gyrostat(sc, [0.05, 0.0, 0.05], env).count in rec['counts_seen']
    assert rec['u_nms'] == [-0.05, 0.05, 9] and rec['folds'] > 0


def test_gyrostat_map_at_a_libration_point(tmp_path):
    p = run(
        '--inertia',
        '10',
        '12',
        '3',
        '--libration-point',
        'L4',
        '--resolution',
        '5',
        '--fold-iterations',
        '0',
        '--out',
        str(tmp_path / 'l4.png'),
    )
    assert p.returncode == 0, p.stderr
    rec = json.loads(p.stdout)
    assert rec['environment']['point'] == 'L4' and rec['folds'] == 0


@pytest.mark.parametrize(
    'args,message',
    [
        (['--resolution', '1'], '--resolution'),
        (['--axes', 'x', 'x'], 'two different body axes'),
        (['--range', '1', '0', '0', '1'], 'U0 < U1'),
        (['--range', '0', '1', '0', '1', '--extent-nms', '1'], 'not both'),
        (['--mass-ratio', '0.1'], '--mass-ratio goes with --libration-point'),
        (['--extent-nms', '-1'], '--extent-nms'),
    ],
)
def test_gyrostat_map_bad_input_is_one_line(args, message, tmp_path):
    p = run(
        '--inertia',
        '10',
        '12',
        '3',
        '--mean-motion',
        '1.1e-3',
        *args,
        '--out',
        str(tmp_path / 'x.png'),
    )
    assert p.returncode == 2 and message in p.stderr and len(p.stderr.strip().splitlines()) == 1, (
        p.stderr
    )
    assert not (tmp_path / 'x.png').exists()


def test_gyrostat_map_needs_an_orbit(tmp_path):
    p = run('--inertia', '10', '12', '3', '--out', str(tmp_path / 'x.png'))
    assert p.returncode == 2 and '--mean-motion' in p.stderr
