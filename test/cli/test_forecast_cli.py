# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``sat-equilibria forecast`` (issue 21 item 4).

CSV and bag inputs, JSON lead times, one-line errors with exit 2.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
import subprocess
import sys

import numpy as np
import pytest
from sat_equilibria_ros.cli import forecast as forecast_cli
from sat_equilibria_ros.cli import main
from sat_equilibria_ros.core.forecast import forecast_from_samples
from sat_equilibria_ros.core.model import Spacecraft

W0 = 1.1e-3
BODY = ['--inertia', '10', '12', '3', '--mean-motion', str(W0), '--damping', '5e-3']
SC = Spacecraft.from_principal(10.0, 12.0, 3.0)


def _ramp(n: int = 21, rate: float = 1e-4) -> tuple[np.ndarray, np.ndarray]:
    """Return a = 0.1 + rate·t along x over the last 100 s (a = 1/2 at 4000 s for 1e-4/s)."""
    t = np.linspace(900.0, 1000.0, n)
    s = SC.torque_scale(W0)
    X = np.zeros((n, 3))
    X[:, 0] = (0.1 + rate * (t - 1000.0)) * s[0]
    return t, X


def _write_csv(path: Path, t: np.ndarray, X: np.ndarray, header: str = 't,tx,ty,tz') -> Path:
    rows = [header] + [
        f'{ti!r},{x[0]!r},{x[1]!r},{x[2]!r}' for ti, x in zip(t.tolist(), X.tolist())
    ]
    path.write_text('\n'.join(rows) + '\n')
    return path


def _run_inproc(capsys, *args: str) -> tuple[int, str, str]:
    try:
        code = main(list(args))
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def test_csv_forecast_json_as_a_user_runs_it(tmp_path):
    t, X = _ramp()
    csv_path = _write_csv(tmp_path / 'torque.csv', t, X)
    p = subprocess.run(
        [
            sys.executable,
            '-m',
            'sat_equilibria_ros',
            'forecast',
            *BODY,
            '--torque-csv',
            str(csv_path),
            '--horizon',
            '30000',
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    rec = json.loads(p.stdout)
    for key in (
        'time_to_region_change_s',
        'time_to_region_change_low_s',
        'time_to_region_change_high_s',
        'time_to_target_loss_s',
        'time_to_target_loss_low_s',
        'time_to_target_loss_high_s',
    ):
        assert key in rec
    assert rec['time_to_region_change_s'] == pytest.approx(4000.0, rel=1e-6)
    assert rec['region_now'] == 'R24' and rec['region_after'] == 'R16' and rec['complete'] is True
    assert rec['trend']['rows'] == 21 and rec['trend']['t_ref_s'] == 1000.0
    # the same function in the API
    api = forecast_from_samples(SC, W0, t, X, damping=5e-3, horizon_s=30_000.0)
    assert api.time_to_region_change_s == pytest.approx(rec['time_to_region_change_s'], rel=1e-12)
    assert api.time_to_target_loss_s == rec['time_to_target_loss_s'] and api.cause == rec['cause']


def test_nothing_within_the_horizon_is_null(tmp_path, capsys):
    t, X = _ramp(rate=1e-7)
    code, out, _ = _run_inproc(
        capsys,
        'forecast',
        *BODY,
        '--torque-csv',
        str(_write_csv(tmp_path / 's.csv', t, X)),
        '--horizon',
        '100',
        '--window',
        '50',
    )
    assert code == 0
    rec = json.loads(out)
    assert rec['time_to_region_change_s'] is None and rec['time_to_target_loss_s'] is None
    assert rec['trend']['samples'] == 11  # the last 50 s


@pytest.mark.parametrize(
    'body, message',
    [
        ('t,tx,ty\n0,1,2\n', 'header must be t,tx,ty,tz'),
        ('t,tx,ty,tz\n0,1e-7,0,0\n1,nan,0,0\n2,0,0,0\n', 'line 3'),
        ('t,tx,ty,tz\n0,1e-7,0,0\n1,1e-7,0\n2,0,0,0\n', 'line 3: 3 values'),
        ('t,tx,ty,tz\n0,1e-7,0,0\n2,1e-7,0,0\n1,0,0,0\n', 'line 4: t = 1 s goes back'),
        ('t,tx,ty,tz\n0,1e-7,0,0\n1,1e-7,0,0\n', 'at least 3'),
        ('t,tx,ty,tz\n0,1e-7,0,0\n1,1e-7,0,0\n1e400,0,0,0\n', 'finite'),
        ('', 'no header'),
    ],
)
def test_bad_csv_is_one_line_and_exit_2(tmp_path, capsys, body, message):
    path = tmp_path / 'bad.csv'
    path.write_text(body)
    code, out, err = _run_inproc(capsys, 'forecast', *BODY, '--torque-csv', str(path))
    assert code == 2 and out == ''
    assert len(err.strip().splitlines()) == 1 and message in err, err


def test_bounds_on_rows_and_bytes_and_options(tmp_path, capsys, monkeypatch):
    t, X = _ramp()
    path = _write_csv(tmp_path / 's.csv', t, X)
    monkeypatch.setattr(forecast_cli, 'MAX_ROWS', 5)
    code, _, err = _run_inproc(capsys, 'forecast', *BODY, '--torque-csv', str(path))
    assert code == 2 and 'more than 5 rows' in err
    monkeypatch.setattr(forecast_cli, 'MAX_ROWS', 1_000_000)
    monkeypatch.setattr(forecast_cli, 'MAX_CSV_BYTES', 100)
    code, _, err = _run_inproc(capsys, 'forecast', *BODY, '--torque-csv', str(path))
    assert code == 2 and 'at most 100 are read' in err
    monkeypatch.setattr(forecast_cli, 'MAX_CSV_BYTES', 128 * 1024 * 1024)
    for extra, message in (
        (['--horizon', '-1'], '--horizon must be positive'),
        (['--damping', '-1'], '--damping must be'),
        (['--window', '0'], '--window must be positive'),
    ):
        args = (
            [a for a in BODY if a not in ('--damping', '5e-3')] if '--damping' in extra else BODY
        )
        code, _, err = _run_inproc(capsys, 'forecast', *args, '--torque-csv', str(path), *extra)
        assert (
            code == 2 and message.split(' must')[0] in err and len(err.strip().splitlines()) == 1
        ), err
    code, _, err = _run_inproc(
        capsys,
        'forecast',
        '--inertia',
        '10',
        '10',
        '3',
        '--mean-motion',
        '1e-3',
        '--torque-csv',
        str(path),
    )
    assert code == 2 and 'equal' in err
    code, _, err = _run_inproc(
        capsys, 'forecast', *BODY, '--torque-csv', str(tmp_path / 'missing.csv')
    )
    assert code == 2 and 'no such regular file' in err


def test_bag_of_a_recorded_run(tmp_path, capsys):
    from geometry_msgs.msg import Vector3Stamped
    from msg_adapters import ns_to_stamp, vector_to_msg
    from sat_equilibria_ros.logs.recorder import McapRecorder
    from sat_equilibria_ros.ros.qos import INPUT_QOS

    t, X = _ramp()
    directory = tmp_path / 'run'
    with McapRecorder(directory, flush_period_s=0.0) as rec:
        topic = '/sat1/disturbance_torque'
        rec.add_topic(topic, Vector3Stamped, INPUT_QOS)
        extra = [
            (950.5, [1.0, 0.0, 0.0], 'other_frame'),
            (951.5, [math.nan, 0.0, 0.0], 'base_link'),
            (10.0, [1.0, 0.0, 0.0], 'base_link'),
        ]
        items = [(ti, x, 'base_link') for ti, x in zip(t.tolist(), X.tolist())]
        items = items[:11] + extra + items[11:]
        for k, (ti, x, frame) in enumerate(items):
            msg = Vector3Stamped(vector=vector_to_msg(np.array(x)))
            msg.header.stamp, msg.header.frame_id = ns_to_stamp(int(round(ti * 1e9))), frame
            rec.write(topic, msg, log_time_ns=1_000_000_000 * (k + 1))
    code, out, err = _run_inproc(
        capsys, 'forecast', *BODY, '--bag', str(rec.directory), '--horizon', '30000'
    )
    assert code == 0, err
    rec_json = json.loads(out)
    assert (
        rec_json['trend']['rows'] == 21
    )  # the three the node rejects are skipped, with a warning
    assert '1 another frame' in err and '1 not finite' in err and '1 stamp going back' in err
    assert rec_json['time_to_region_change_s'] == pytest.approx(4000.0, rel=1e-6)
    code, _, err = _run_inproc(capsys, 'forecast', *BODY, '--bag', str(tmp_path / 'nothing'))
    assert code == 2 and len(err.strip().splitlines()) == 1
