# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Start-up as ROS users expect (issue 20.3-4), the node run as a subprocess.

A refused parameter is one line on stderr and exit 1; an integer in a parameter file where a double
is declared starts; --help lists the parameters without starting ROS; the shipped file records
under the ROS home and the start line says where.
"""

from __future__ import annotations

import os
from pathlib import Path
import queue
import signal
import subprocess
import sys
import threading
import time

import pytest
from sat_equilibria_ros.advisor.parameters import PARAMETERS

from ..domains import fresh_domain

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / 'config' / 'microsat_500km.yaml'
NODE = [sys.executable, '-m', 'sat_equilibria_ros.ros.node']
LIFECYCLE = [sys.executable, '-m', 'sat_equilibria_ros.ros.lifecycle']


def _env(tmp_path: Path) -> dict[str, str]:
    env = dict(os.environ)
    env.update(
        ROS_DOMAIN_ID=str(fresh_domain()),
        ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
        ROS_HOME=str(tmp_path / 'ros_home'),
        ROS_LOG_DIR=str(tmp_path / 'ros_log'),
        PYTHONPATH=str(ROOT) + os.pathsep + env.get('PYTHONPATH', ''),
        PYTHONUNBUFFERED='1',
    )
    return env


class Running:
    """A node process whose output lines are read as they come (stderr and stdout merged)."""

    def __init__(self, cmd: list[str], env: dict[str, str], cwd: Path) -> None:
        self.proc = subprocess.Popen(
            cmd, env=env, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
        )
        self.lines: list[str] = []
        self._q: queue.Queue[str | None] = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            self._q.put(line.rstrip('\n'))
        self._q.put(None)

    def wait_for(self, text: str, timeout: float = 60.0) -> str | None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                line = self._q.get(timeout=0.2)
            except queue.Empty:
                continue
            if line is None:
                return None
            self.lines.append(line)
            if text in line:
                return line
        return None

    def stop(self) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
        try:
            return self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return self.proc.wait()


@pytest.mark.parametrize(
    'args',
    [
        ['-p', 'damping:=-1.0'],
        ['-p', 'damping:=abc'],
        ['-p', 'mcap.enabled:=1'],
        ['-p', 'qos_overrides./inertia.subscription.reliability:=bogus'],
    ],
)
def test_a_refused_parameter_is_one_line_and_exit_1(tmp_path, args):
    done = subprocess.run(
        [*NODE, '--ros-args', *args],
        env=_env(tmp_path),
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 1, (done.stdout, done.stderr)
    lines = done.stderr.splitlines()
    assert len(lines) == 1, done.stderr
    assert (
        lines[0].startswith('equilibrium_advisor: cannot start: ')
        and 'Traceback' not in done.stderr
    )
    name = args[1].split(':=')[0]
    assert name.split('.')[-1] in lines[0] or name in lines[0]


def test_an_integer_for_a_double_in_a_parameter_file_starts(tmp_path):
    params = tmp_path / 'params.yaml'
    params.write_text(
        '/**:\n  ros__parameters:\n    damping: 0\n    max_rate_hz: 5\n    hysteresis_deg: 2\n'
    )
    node = Running([*NODE, '--ros-args', '--params-file', str(params)], _env(tmp_path), tmp_path)
    try:
        line = node.wait_for('started /equilibrium_advisor')
        assert line is not None, node.lines
        assert f'parameters from {params}' in line
        assert not any('cannot start' in x or 'Traceback' in x for x in node.lines)
    finally:
        assert node.stop() == 0


@pytest.mark.parametrize('cmd', [NODE, LIFECYCLE])
def test_help_lists_every_parameter_without_starting_ros(tmp_path, cmd):
    done = subprocess.run(
        [*cmd, '--help'],
        env=_env(tmp_path),
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 0 and not done.stderr
    assert done.stdout.startswith('usage: equilibrium_advisor')
    listed = {line.split()[0]: line for line in done.stdout.splitlines() if line.startswith('  ')}
    for name, spec in PARAMETERS.items():
        assert name in listed, name
        assert {bool: 'bool', float: 'double', int: 'integer', str: 'string'}[
            type(spec.default)
        ] in listed[name]
        if spec.bounds is not None:
            assert f'[{spec.bounds[0]:g}, {spec.bounds[1]:g}]' in listed[name]
    assert 'damping' in listed and PARAMETERS['damping'].description in listed['damping']
    assert not (tmp_path / 'ros_home').exists()  # (no ROS start: nothing written)


@pytest.mark.parametrize(
    'cmd, namespace, bag', [(NODE, '', 'advisor'), (LIFECYCLE, '/sat1', 'sat1_advisor')]
)
def test_the_shipped_file_records_under_the_ros_home_and_says_where(tmp_path, cmd, namespace, bag):
    work = tmp_path / 'work'
    work.mkdir()
    env = _env(tmp_path)
    remap = ['-r', f'__ns:={namespace}'] if namespace else []
    node = Running([*cmd, '--ros-args', '--params-file', str(SHIPPED), *remap], env, work)
    try:
        line = node.wait_for('started ')
        assert line is not None, node.lines
        expected = Path(env['ROS_HOME']) / 'sat_equilibria_ros' / bag
        assert f'log {expected}' in line, line
        assert f'parameters from {SHIPPED}' in line and f'namespace {namespace or "/"}' in line
        if cmd is NODE:
            assert (expected / 'metadata.yaml').is_file()
        else:
            assert '(opened at configure)' in line and 'unconfigured' in line
    finally:
        assert node.stop() == 0
    assert not any(work.iterdir()), 'nothing written into the current directory'
