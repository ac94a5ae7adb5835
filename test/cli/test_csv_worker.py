# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``solve --abc-csv --jsonl`` on two processes (``cli.csv_worker``).

The output is the one-process output byte for byte, whoever answered which chunk: with the real
helper (which is seen to answer chunks), and with helpers that die, hang, answer garbage or
another package's hello, or never say hello (each is seen to be given a chunk where it could
take one, and is gone afterwards).  The helper never outlives the command: a SIGKILL or a Ctrl-C
of the command ends it too, and a Ctrl-C prints one line.
"""

from __future__ import annotations

import io
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from sat_equilibria_ros.cli import csv_rows, csv_worker

from .process import ROOT, run_cli

#: generous: a busy machine starts a Python with numpy and scipy in well under this
DEADLINE_S = 60.0


def _rows(seed: int, n: int) -> list[tuple[float, float, float]]:
    rng = np.random.default_rng(seed)
    rows = [tuple(p) for p in rng.uniform(-1.5, 1.5, (n, 3)).tolist()]
    return rows + [(0.0, -0.0, 0.0), (2.1, 0.0, 0.0), (1e300, 0.0, 0.0), (1e-12, -1e-12, 1e-12)]


def _chunks(rows, size: int):
    return [rows[i:i + size] for i in range(0, len(rows), size)]


def _local(rows) -> str:
    return csv_rows.chunk_text(csv_rows._ChunkSolver()(rows))


def _wait(predicate, what: str, deadline_s: float = DEADLINE_S) -> None:
    end = time.monotonic() + deadline_s
    while not predicate():
        assert time.monotonic() < end, f'no {what} within {deadline_s} s'
        time.sleep(0.01)


class _Spy:
    """Count the chunks sent to helpers and the replies taken from them."""

    def __init__(self, monkeypatch) -> None:
        self.sent = 0
        self.replies = 0
        send, reply = csv_worker.Helper.send, csv_worker.Helper.reply

        def spy_send(helper, rows):
            self.sent += 1
            send(helper, rows)

        def spy_reply(helper, wait):
            text = reply(helper, wait)
            self.replies += text is not None
            return text

        monkeypatch.setattr(csv_worker.Helper, 'send', spy_send)
        monkeypatch.setattr(csv_worker.Helper, 'reply', spy_reply)


def _run(chunks, wait_for_hello: bool) -> tuple[str, csv_worker.OrderedJsonl]:
    out = io.StringIO()
    ordered = csv_worker.OrderedJsonl(out, _local, use_helper=True)
    try:
        ordered.start()
        assert ordered.helper is not None
        if wait_for_hello:
            helper = ordered.helper
            _wait(lambda: helper.hello or helper.idle(), "helper's hello")
        for i, rows in enumerate(chunks):
            ordered.add(rows, more=i + 1 < len(chunks))
        ordered.finish()
    finally:
        ordered.close()
    return out.getvalue(), ordered


@pytest.fixture(scope='module')
def chunks_and_reference():
    chunks = _chunks(_rows(3, 1500), 150)
    return chunks, ''.join(_local(rows) for rows in chunks)


def test_the_real_helper_answers_chunks_and_the_bytes_are_one_processes(
    chunks_and_reference, monkeypatch
):
    chunks, reference = chunks_and_reference
    spy = _Spy(monkeypatch)
    text, ordered = _run(chunks, wait_for_hello=True)
    assert spy.replies >= 1 and spy.sent == spy.replies  # it answered, and every one came back
    assert text == reference
    assert ordered.helper is None


#: a stand-in helper: says hello (the real package's, or another's), then misbehaves
_FAKE = r"""
import struct, sys, time
mode, package = sys.argv[1], sys.argv[2]
out, inp = sys.stdout.buffer, sys.stdin.buffer
def frame(data):
    out.write(struct.pack('<Q', len(data)) + data)
    out.flush()
if mode == 'silent':
    time.sleep(3600)
frame((package if mode != 'stranger' else '/elsewhere/sat_equilibria_ros').encode())
(n,) = struct.unpack('<Q', inp.read(8))
inp.read(24 * n)
if mode == 'die':
    sys.exit(1)
if mode == 'hang':
    time.sleep(3600)
if mode == 'huge':
    out.write(struct.pack('<Q', 1 << 40))
    out.flush()
    time.sleep(3600)
if mode == 'not-utf8':
    frame(b'\xff\xfe{"a"')
    time.sleep(3600)
time.sleep(3600)
"""


@pytest.mark.parametrize('mode', ['die', 'hang', 'huge', 'not-utf8', 'stranger', 'silent'])
def test_a_helper_that_fails_changes_nothing_and_is_gone(chunks_and_reference, mode, monkeypatch):
    chunks, reference = chunks_and_reference
    chunks = chunks[:4]
    reference_4 = ''.join(_local(rows) for rows in chunks)
    assert reference.startswith(reference_4)
    monkeypatch.setattr(
        csv_worker, 'worker_argv', lambda: [sys.executable, '-c', _FAKE, mode, csv_worker.PACKAGE]
    )
    monkeypatch.setattr(csv_worker, 'REPLY_DEADLINE_S', 2.0)  # the hung one: given up on at 2 s
    spy = _Spy(monkeypatch)
    procs: list[subprocess.Popen] = []
    start = csv_worker.Helper.start

    def keep(cls):
        helper = start()
        procs.append(helper.proc)
        return helper

    monkeypatch.setattr(csv_worker.Helper, 'start', classmethod(keep))
    if mode in ('stranger', 'silent'):
        out = io.StringIO()
        ordered = csv_worker.OrderedJsonl(out, _local, use_helper=True)
        ordered.start()
        if mode == 'stranger':  # its hello is there and is refused: the helper is dropped
            _wait(lambda: not ordered.helper.frames.empty(), "stranger's hello")
        for i, rows in enumerate(chunks):
            ordered.add(rows, more=i + 1 < len(chunks))
        ordered.finish()
        ordered.close()
        text = out.getvalue()
        assert spy.sent == 0
    else:
        text, ordered = _run(chunks, wait_for_hello=True)
        assert spy.sent >= 1 and spy.replies == 0  # it took a chunk and never answered it
    assert text == reference_4
    assert ordered.helper is None
    assert len(procs) == 1 and procs[0].poll() is not None  # killed and reaped


def test_short_input_stays_in_one_process(monkeypatch):
    starts: list[int] = []
    monkeypatch.setattr(csv_worker.Helper, 'start', classmethod(lambda cls: starts.append(1)))
    out = io.StringIO()
    ordered = csv_worker.OrderedJsonl(out, _local, use_helper=True)
    rows = _rows(4, 50)
    ordered.add(rows, more=False)  # one chunk: the whole input
    ordered.finish()
    ordered.close()
    assert starts == [] and out.getvalue() == _local(rows)


def test_the_command_gives_the_same_bytes_with_and_without_the_helper(tmp_path):
    rows = _rows(5, 5000)  # five chunks of 1,024 and a rest
    path = tmp_path / 'rows.csv'
    path.write_text('a,b,c\n' + ''.join(f'{a!r},{b!r},{c!r}\n' for a, b, c in rows))
    two = run_cli('solve', '--abc-csv', str(path), '--jsonl', timeout=300)
    one = run_cli(
        'solve',
        '--abc-csv',
        str(path),
        '--jsonl',
        timeout=300,
        env={'SAT_EQUILIBRIA_CSV_WORKER': '0'},
    )
    assert two.returncode == 0 and one.returncode == 0, (two.stderr, one.stderr)
    assert two.stderr == '' and one.stderr == ''
    assert two.stdout == one.stdout and two.stdout.count('\n') == len(rows)


def _helper_of(pid: int) -> int:
    """Return the pid of the helper that the command ``pid`` started (waits for it)."""
    children: list[int] = []

    def found() -> bool:
        for task in Path(f'/proc/{pid}/task').iterdir():
            text = (task / 'children').read_text().split()
            children.extend(int(c) for c in text)
        return bool(children)

    _wait(found, 'helper process')
    (child,) = set(children)
    return child


def _gone(pid: int) -> bool:
    try:
        state = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()[0]
    except FileNotFoundError:
        return True
    return state == 'Z'  # a zombie has exited (its parent, gone, no longer reaps it here)


def _command_with_open_input() -> subprocess.Popen:
    """``solve --abc-csv - --jsonl`` with two chunks given and its input left open (it waits)."""
    env = dict(
        os.environ,
        PYTHONPATH=os.pathsep.join(p for p in (str(ROOT), os.environ.get('PYTHONPATH', '')) if p),
    )
    env.pop('SAT_EQUILIBRIA_CSV_WORKER', None)
    proc = subprocess.Popen(
        [sys.executable, '-m', 'sat_equilibria_ros', 'solve', '--abc-csv', '-', '--jsonl'],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
        start_new_session=True,  # its own process group, as a shell's foreground job
    )
    rows = _rows(6, 2 * csv_rows.CSV_CHUNK)
    assert proc.stdin is not None
    proc.stdin.write(('a,b,c\n' + ''.join(f'{a!r},{b!r},{c!r}\n' for a, b, c in rows)).encode())
    proc.stdin.flush()
    return proc


@pytest.mark.skipif(not csv_worker.wanted(), reason='one CPU: no helper')
def test_the_helper_ends_when_the_command_is_killed():
    proc = _command_with_open_input()
    try:
        helper = _helper_of(proc.pid)
        proc.kill()
        proc.wait(timeout=DEADLINE_S)
        _wait(lambda: _gone(helper), 'end of the helper after its command was killed')
    finally:
        proc.kill()
        proc.communicate()


@pytest.mark.skipif(not csv_worker.wanted(), reason='one CPU: no helper')
def test_ctrl_c_ends_both_with_one_line():
    proc = _command_with_open_input()
    try:
        helper = _helper_of(proc.pid)
        os.killpg(proc.pid, signal.SIGINT)  # what a terminal's Ctrl-C does to its foreground job
        _, err = proc.communicate(timeout=DEADLINE_S)
        assert proc.returncode == 130
        assert err.decode() == 'sat-equilibria: interrupted\n'
        _wait(lambda: _gone(helper), 'end of the helper after Ctrl-C')
    finally:
        proc.kill()
        proc.communicate()
