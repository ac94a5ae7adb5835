# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The ``sat-equilibria`` command (cli.py), run as a user would: a subprocess."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from sat_equilibria_ros.core.solve import solve


def run(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, '-m', 'sat_equilibria_ros', *args],
        input=stdin,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_solve_abc_json_has_the_documented_fields():
    p = run('solve', '--abc', '0.1', '-0.2', '0.3', '--json')
    assert p.returncode == 0, p.stderr
    rec = json.loads(p.stdout)
    assert {'a', 'b', 'c', 'count', 'equilibria'} <= rec.keys()
    assert rec['count'] == len(rec['equilibria']) == solve(0.1, -0.2, 0.3).count
    item = rec['equilibria'][0]
    assert {
        'dcm',
        'quaternion_xyzw',
        'pitch_yaw_roll_deg',
        'residual',
        'degenerate',
    } <= item.keys()
    D = np.array(item['dcm'])
    np.testing.assert_allclose(D @ D.T, np.eye(3), atol=1e-12)
    assert item['residual'] < 1e-10


def test_readable_table():
    p = run('solve', '--abc', '0', '0', '0')
    assert p.returncode == 0
    assert 'pitch' in p.stdout and len(p.stdout.strip().splitlines()) == 2 + 24


def test_dimensional_entry_and_altitude():
    p = run(
        'solve',
        '--inertia-tensor',
        '10.2',
        '11.5',
        '1.8',
        '0.05',
        '-0.03',
        '0.02',
        '--torque',
        '2e-7',
        '-5e-7',
        '1e-7',
        '--altitude',
        '500000',
        '--json',
    )
    assert p.returncode == 0, p.stderr
    rec = json.loads(p.stdout)
    assert rec['status'] == 'isolated' and rec['count'] == 24
    assert max(e['torque_residual_nm'] for e in rec['equilibria']) < 1e-15
    p2 = run(
        'solve', '--inertia', '10', '12', '3', '--torque', '0', '0', '0', '--mean-motion', '0.0011'
    )
    assert p2.returncode == 0 and '24 isolated' in p2.stdout


def test_csv_sweep_jsonl(tmp_path):
    f = tmp_path / 'sweep.csv'
    rows = [(0.0, 0.0, 0.0), (0.5, 0.0, 0.0), (3.0, 0.0, 0.0), (0.3, 0.3, -0.2)]
    f.write_text('a,b,c\n' + ''.join(f'{a},{b},{c}\n' for a, b, c in rows))
    p = run('solve', '--abc-csv', str(f), '--jsonl')
    assert p.returncode == 0, p.stderr
    recs = [json.loads(line) for line in p.stdout.splitlines()]
    assert [r['count'] for r in recs] == [solve(*r).count for r in rows]
    assert [(r['a'], r['b'], r['c']) for r in recs] == rows


@pytest.mark.parametrize(
    'args, message',
    [
        (('solve', '--abc', '1', '2'), 'expected 3 arguments'),
        (('solve', '--abc', '1', '2', 'inf'), 'finite'),
        (('solve', '--abc', '0', '0', '0', '--torque', '1', '1', '1'), 'go with --inertia'),
        (('solve', '--inertia', '1', '2', '3', '--torque', '0', '0', '0'), '--mean-motion'),
        (
            (
                'solve',
                '--inertia',
                '1',
                '2',
                '5',
                '--torque',
                '0',
                '0',
                '0',
                '--mean-motion',
                '1e-3',
            ),
            'triangle',
        ),
        (
            (
                'solve',
                '--inertia',
                '1',
                '2',
                '2',
                '--torque',
                '0',
                '0',
                '0',
                '--mean-motion',
                '-1',
            ),
            'positive',
        ),
        (('solve', '--abc-csv', '/nonexistent.csv', '--jsonl'), 'cannot read'),
        (('solve', '--abc', '0', '0', '0', '--jsonl'), '--jsonl goes with --abc-csv'),
    ],
)
def test_bad_arguments_exit_2_with_a_message(args, message):
    p = run(*args)
    assert p.returncode == 2
    assert message in p.stderr


def test_bad_csv_row_names_the_line(tmp_path):
    f = tmp_path / 'bad.csv'
    f.write_text('a,b,c\n0,0,0\n1,x,2\n')
    p = run('solve', '--abc-csv', str(f), '--jsonl')
    assert p.returncode == 2 and 'line 3' in p.stderr


def test_damping_adds_stability_and_the_nearest_stable_target():
    """
    Zero torque, damped.

    The 4 classical attitudes (largest axis normal, smallest radial) are the stable ones;
    --attitude picks the one it is nearest to.
    """
    p = run(
        'solve',
        '--inertia',
        '10',
        '12',
        '3',
        '--torque',
        '0',
        '0',
        '0',
        '--mean-motion',
        '1.1e-3',
        '--damping',
        '0.01',
        '--attitude',
        '0',
        '0',
        '1',
        '0',
        '--json',
    )
    assert p.returncode == 0, p.stderr
    rec = json.loads(p.stdout)
    stable = [e for e in rec['equilibria'] if e['stability']['verdict'] == 'asymptotically_stable']
    assert rec['stable_count'] == len(stable) == 4
    for e in stable:
        D = np.array(e['dcm'])
        assert (
            abs(abs(D[1, 1]) - 1) < 1e-12 and abs(abs(D[2, 2]) - 1) < 1e-12
        )  # body y normal, body z radial
    assert rec['target_angle_deg'] < 1e-6  # 180° about body z is itself a classical attitude
    target = rec['equilibria'][rec['target_index']]
    assert target['stability']['verdict'] == 'asymptotically_stable'
    assert all(len(e['stability']['charpoly_undamped']) == 7 for e in rec['equilibria'])


def test_damping_needs_the_spacecraft():
    p = run('solve', '--abc', '0.1', '0.1', '0.1', '--damping', '0.01')
    assert p.returncode == 2 and 'needs the spacecraft' in p.stderr
    p = run(
        'solve',
        '--inertia',
        '10',
        '12',
        '3',
        '--torque',
        '0',
        '0',
        '0',
        '--mean-motion',
        '1e-3',
        '--damping',
        '0.01',
        '--attitude',
        '0',
        '0',
        '0',
        '2',
    )
    assert p.returncode == 2 and 'unit quaternion' in p.stderr


def test_gyrostat_solve_and_the_libration_inverse_problem():
    p = run(
        'solve',
        '--inertia',
        '10',
        '12',
        '3',
        '--rotor-momentum',
        '0',
        '0',
        '1e-5',
        '--libration-point',
        'L1',
        '--json',
    )
    assert p.returncode == 0, p.stderr
    rec = json.loads(p.stdout)
    assert rec['certified'] and rec['count'] % 4 == 0 and 8 <= rec['count'] <= 24
    assert max(e['torque_residual_nm'] for e in rec['equilibria']) < 1e-12
    p = run(
        'solve',
        '--inertia',
        '10',
        '12',
        '3',
        '--rotor-momentum',
        '0',
        '0',
        '0',
        '--mean-motion',
        '1.1e-3',
        '--json',
    )
    assert json.loads(p.stdout)['count'] == 24  # k = 0 on a circular orbit: the core problem
    p = run(
        'libration',
        '--inertia',
        '10',
        '12',
        '3',
        '--direction',
        '1',
        '0',
        '0',
        '--nu0',
        '5',
        '--point',
        'L2',
        '--json',
    )
    assert p.returncode == 0, p.stderr
    sols = json.loads(p.stdout)['solutions']
    assert sols and max(s['torque_residual_nm'] for s in sols) < 1e-12
    assert (
        run('solve', '--inertia', '10', '12', '3', '--rotor-momentum', '0', '0', '1').returncode
        == 2
    )


def test_map_commands(tmp_path):
    out = tmp_path / 'm.png'
    p = run('map', '--a', '-1.5', '--resolution', '201', '--out', str(out))
    assert p.returncode == 0, p.stderr
    assert out.stat().st_size > 5000 and 'with 16' in p.stdout and 'with 8' in p.stdout
    out2 = tmp_path / 't.png'
    p = run(
        'torque-map',
        '--inertia',
        '10.2',
        '11.5',
        '1.8',
        '--altitude',
        '500e3',
        '--axes',
        'x',
        'z',
        '--extent-nm',
        '1.5e-5',
        '--resolution',
        '101',
        '--out',
        str(out2),
    )
    assert p.returncode == 0, p.stderr
    assert 'with 24' in p.stdout and out2.is_file()
    p = run(
        'torque-map',
        '--inertia',
        '10',
        '10',
        '3',
        '--mean-motion',
        '1e-3',
        '--extent-nm',
        '1e-6',
        '--out',
        str(out2),
    )
    assert p.returncode == 2 and 'equal' in p.stderr


# -------------------------------------------------------------------------- issue 9: hostile input


def _one_line_error(p: subprocess.CompletedProcess) -> bool:
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    return len(lines) == 1 and lines[0].startswith('sat-equilibria: error:')


@pytest.mark.parametrize(
    'args, message',
    [
        (
            (
                'solve',
                '--inertia',
                '1e308',
                '1.2e308',
                '0.3e308',
                '--torque',
                '1e-7',
                '0',
                '0',
                '--mean-motion',
                '1e-3',
            ),
            'range',
        ),
        (
            (
                'solve',
                '--inertia',
                '1e308',
                '1.2e308',
                '0.3e308',
                '--torque',
                '1e-7',
                '0',
                '0',
                '--mean-motion',
                '1e-3',
                '--damping',
                '0.01',
            ),
            'range',
        ),
        (
            (
                'solve',
                '--inertia',
                '10',
                '12',
                '3',
                '--torque',
                '0',
                '0',
                '0',
                '--mean-motion',
                '1e-300',
            ),
            'ω0²',
        ),
        (
            (
                'solve',
                '--inertia',
                '10',
                '12',
                '3',
                '--torque',
                '1e-7',
                '0',
                '0',
                '--mean-motion',
                '1e-3',
                '--damping',
                '1e308',
            ),
            'damping',
        ),
        (
            (
                'solve',
                '--inertia',
                '10',
                '12',
                '3',
                '--rotor-momentum',
                '1e308',
                '0',
                '0',
                '--mean-motion',
                '1e-3',
            ),
            'out of range',
        ),
    ],
)
def test_out_of_range_inputs_get_one_clear_line_and_exit_2(args, message):
    p = run(*args)
    assert p.returncode == 2, p.stdout
    assert _one_line_error(p) and message in p.stderr, p.stderr
    assert 'nan' not in p.stdout.lower() and 'no equilibria' not in p.stdout


def test_tiny_but_valid_mean_motion_still_solves_zero_torque_to_24():
    p = run(
        'solve',
        '--inertia',
        '10',
        '12',
        '3',
        '--torque',
        '0',
        '0',
        '0',
        '--mean-motion',
        '1e-150',
        '--json',
    )
    assert p.returncode == 0 and json.loads(p.stdout)['count'] == 24


def test_the_api_rejects_non_finite_abc():
    from sat_equilibria_ros.errors import InputError

    for bad in ((float('nan'), 0, 0), (0, float('inf'), 0)):
        with pytest.raises(InputError, match='finite'):
            solve(*bad)


def test_csv_good_rows_survive_bad_ones_each_bad_row_reported_by_line(tmp_path):
    f = tmp_path / 'mixed.csv'
    good = [(0.1 * k, 0.0, 0.05) for k in range(1500)]
    lines = (
        ['\ufeffa,b,c']
        + [f'{a},{b},{c}' for a, b, c in good[:1000]]
        + ['1,2,3,4', 'x,1,2', '0.1,0.2']
        + [f'{a},{b},{c}' for a, b, c in good[1000:]]
    )
    f.write_text('\n'.join(lines) + '\n', encoding='utf-8')
    p = run('solve', '--abc-csv', str(f), '--jsonl')
    assert p.returncode == 2
    recs = [json.loads(line) for line in p.stdout.splitlines()]
    assert [
        (r['a'], r['b'], r['c']) for r in recs
    ] == good  # every good row, in order, BOM header accepted
    assert [r['count'] for r in recs[:5]] == [solve(*g).count for g in good[:5]]
    for line_no in (1002, 1003, 1004):
        assert f'line {line_no}:' in p.stderr
    assert '4 values for the 3 columns' in p.stderr and '3 bad row(s)' in p.stderr


def test_csv_of_random_bytes_is_reported_not_a_traceback(tmp_path):
    f = tmp_path / 'random.csv'
    f.write_bytes(b'a,b,c\n0,0,0\n' + bytes(range(128, 256)) * 4 + b'\n0.5,0,0\n')
    p = run('solve', '--abc-csv', str(f))
    assert p.returncode == 2 and 'Traceback' not in p.stderr
    assert 'line 3: not UTF-8' in p.stderr
    assert [ln.split()[0] for ln in p.stdout.splitlines()[1:]] == ['2', '4']


def test_an_uncertified_gyrostat_solve_is_a_failure_not_no_equilibria(monkeypatch):
    """A homotopy that closes no certificate gives status 'incomplete', an ERROR in the engine."""
    from sat_equilibria_ros.advisor.engine import AdvisorEngine, EngineConfig
    import sat_equilibria_ros.core.gyrostat.direct as gyrostat
    from sat_equilibria_ros.core.model import Spacecraft
    from sat_equilibria_ros.core.solve import Status
    from sat_equilibria_ros.errors import SolverError

    real = gyrostat.solve_reduced

    def uncertified(*args, **kw):
        y, a, deg, rep = real(*args, **kw)
        from dataclasses import replace

        return y[:0], a[:0], deg[:0], replace(rep, certified=False, real_complete=False, failed=3)

    monkeypatch.setattr(gyrostat, 'solve_reduced', uncertified)
    sc = Spacecraft.from_principal(10, 12, 3)
    sol = gyrostat.solve_gyrostat(sc, [0, 0.02, 0], 1.1e-3)
    assert sol.status is Status.INCOMPLETE and 'completeness NOT proved' in sol.message
    engine = AdvisorEngine(EngineConfig(mean_motion=1.1e-3, damping=0.01))
    with pytest.raises(SolverError, match='completeness NOT proved'):  # the node's failure path
        engine.advise(sc, np.zeros(3), None, np.array([0, 0.02, 0]))
    p = run(
        'solve',
        '--inertia',
        '10',
        '12',
        '3',
        '--rotor-momentum',
        '0',
        '0.02',
        '0',
        '--mean-motion',
        '1.1e-3',
    )
    assert p.returncode == 0  # (the real solver, in a subprocess: certified)
