# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``solve --abc-csv FILE --jsonl`` on two processes (``cli.csv_worker``).

The output is the one-process output byte for byte, whoever answered which chunk: with the real
helper (which is seen to answer chunks, also from a directory holding a stranger ``json.py`` and
package), and with helpers that die, hang, stop reading, answer other lines or garbage, say they
run other code, or never say hello (each is seen to be given a chunk where it could take one,
and is gone afterwards).  An error of the output is raised, not taken for the helper's.  The
helper never outlives the command: a SIGKILL or a Ctrl-C of the command ends it, and so does its
watchdog when its parent is gone while its pipes stay open; a Ctrl-C prints one line.
"""

from __future__ import annotations

import fcntl
import io
import os
from pathlib import Path
import select
import signal
import subprocess
import sys
import threading

import numpy as np
import pytest
from sat_equilibria_ros.cli import csv_rows, csv_worker, jsonl_text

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
    return jsonl_text.chunk_text(csv_rows._ChunkSolver()(rows))


def _exits(pid: int, what: str) -> None:
    """Wait for process ``pid`` (not necessarily a child) to end: its pidfd becomes readable."""
    try:
        fd = os.pidfd_open(pid)
    except ProcessLookupError:
        return  # gone (and reaped) already
    try:
        ready, _, _ = select.select([fd], [], [], DEADLINE_S)
        assert ready, f'no {what} within {DEADLINE_S} s'
    finally:
        os.close(fd)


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


def _run(chunks, wait_for_hello: bool = True, out=None) -> tuple[str, csv_worker.OrderedJsonl]:
    out = io.StringIO() if out is None else out
    ordered = csv_worker.OrderedJsonl(out, _local, use_helper=True)
    try:
        ordered.start()
        assert ordered.helper is not None
        if wait_for_hello:
            assert ordered.helper.idle(wait=DEADLINE_S)  # its hello
        for rows in chunks:
            ordered.add(rows)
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
    text, ordered = _run(chunks)
    assert spy.replies >= 1 and spy.sent == spy.replies  # it answered, and every one came back
    assert text == reference
    assert ordered.helper is None


def test_the_helper_runs_this_code_whatever_the_current_directory_holds(
    chunks_and_reference, monkeypatch, tmp_path
):
    # a json.py and a package of the same name where the command is run: neither is the helper's
    marker = tmp_path / 'ran'
    (tmp_path / 'json.py').write_text(f'open({str(marker)!r}, "w").close()\n')
    (tmp_path / 'sat_equilibria_ros').mkdir()
    (tmp_path / 'sat_equilibria_ros' / '__init__.py').write_text('raise ImportError("stranger")\n')
    monkeypatch.chdir(tmp_path)
    chunks, reference = chunks_and_reference
    spy = _Spy(monkeypatch)
    text, _ = _run(chunks[:4])
    assert (
        spy.replies >= 1
        and text == reference[: len(text)]
        and text == ''.join(_local(rows) for rows in chunks[:4])
    )
    assert not marker.exists()


#: a stand-in helper: says hello (as this code, or as another), then misbehaves
_FAKE = r"""
import signal, struct, sys
mode, hello = sys.argv[1], sys.argv[2]
out, inp = sys.stdout.buffer, sys.stdin.buffer
def frame(data):
    out.write(struct.pack('<Q', len(data)) + data)
    out.flush()
(n,) = struct.unpack('<Q', inp.read(8))
inp.read(n)  # the parent's sys.path
if mode == 'silent':
    signal.pause()  # never a word: killed by the client
frame((hello if mode != 'stranger' else hello.replace('numpy', 'numpi')).encode())
if mode == 'deaf':
    signal.pause()  # never reads again: the client's requests fill the pipe
(n,) = struct.unpack('<Q', inp.read(8))
rows = struct.unpack(f'<{3 * n}d', inp.read(24 * n))
if mode == 'die':
    sys.exit(1)
if mode == 'huge':
    out.write(struct.pack('<Q', 1 << 40))
    out.flush()
if mode == 'not-utf8':
    frame(b'\xff\xfe{"a"')
if mode == 'garbage':
    frame(b'{"garbage": true}\n')
first = '{"a": %r, "b": %r, "c": %r, "count": 0}\n' % rows[:3]
if mode == 'other-rows':  # a line for each row, none of them its rows'
    frame(('{"a": 9.0, "b": 9.0, "c": 9.0, "count": 0}\n' * n).encode())
if mode == 'other-last':  # a line for each row, its first row's first, then that line again
    frame((first * n).encode())
inp.read()  # hangs on: until the client closes its input (or kills it)
"""
_MODES = [
    'die',
    'hang',
    'deaf',
    'huge',
    'not-utf8',
    'garbage',
    'other-rows',
    'other-last',
    'stranger',
    'silent',
]


@pytest.mark.parametrize('mode', _MODES)
def test_a_helper_that_fails_changes_nothing_and_is_gone(chunks_and_reference, mode, monkeypatch):
    chunks = chunks_and_reference[0][:4]
    reference = ''.join(_local(rows) for rows in chunks)
    monkeypatch.setattr(
        csv_worker,
        'worker_argv',
        lambda: [sys.executable, '-c', _FAKE, mode, csv_worker.identity()],
    )
    monkeypatch.setattr(csv_worker, 'REPLY_DEADLINE_S', 2.0)  # a hung one: given up on at 2 s
    spy = _Spy(monkeypatch)
    procs: list[subprocess.Popen] = []
    start = csv_worker.Helper.start

    def keep(cls):
        helper = start()
        procs.append(helper.proc)
        # the smallest pipe (a page): a helper that does not read blocks the first request
        fcntl.fcntl(helper.proc.stdin.fileno(), fcntl.F_SETPIPE_SZ, 4096)
        return helper

    monkeypatch.setattr(csv_worker.Helper, 'start', classmethod(keep))
    if mode in ('stranger', 'silent'):
        out = io.StringIO()
        ordered = csv_worker.OrderedJsonl(out, _local, use_helper=True)
        ordered.start()
        if mode == 'stranger':  # its hello comes and is refused
            with pytest.raises(csv_worker._Gone, match='other code'):
                ordered.helper.idle(wait=DEADLINE_S)
        for rows in chunks:
            ordered.add(rows)
        ordered.finish()
        ordered.close()
        text = out.getvalue()
        assert spy.sent == 0
    else:
        text, ordered = _run(chunks)
        assert spy.sent >= 1 and spy.replies == 0  # it took a chunk and never answered it well
    assert text == reference
    assert ordered.helper is None
    assert len(procs) == 1 and procs[0].poll() is not None  # killed and reaped


class _FailingOut(io.StringIO):
    """An output whose second write fails (a full disk, a non-blocking stdout)."""

    def __init__(self) -> None:
        super().__init__()
        self.writes = 0

    def write(self, text: str) -> int:
        self.writes += 1
        if self.writes == 2:
            raise BlockingIOError(11, 'Resource temporarily unavailable')
        return super().write(text)


def test_an_error_of_the_output_is_raised_not_taken_for_the_helpers(chunks_and_reference):
    chunks, _ = chunks_and_reference
    out = _FailingOut()
    with pytest.raises(BlockingIOError):
        _run(chunks, out=out)
    assert out.getvalue() == _local(chunks[0])  # the first chunk, once, and nothing after it


def test_a_long_file_is_shared_with_the_helper_through_the_command(monkeypatch, tmp_path):
    path = _csv(tmp_path / 'long.csv', _rows(7, 6 * csv_rows.CSV_CHUNK))
    assert path.stat().st_size >= csv_rows.HELPER_BYTES
    monkeypatch.setattr(csv_worker, 'wanted', lambda: True)
    start = csv_worker.OrderedJsonl.start

    def start_and_wait(ordered):  # the helper up before the first chunk: it is sure to take one
        start(ordered)
        assert ordered.helper.idle(wait=DEADLINE_S)

    monkeypatch.setattr(csv_worker.OrderedJsonl, 'start', start_and_wait)
    spy = _Spy(monkeypatch)
    out = io.StringIO()
    assert csv_rows.solve_csv(str(path), out, jsonl=True) == 0
    assert spy.replies >= 1 and spy.sent == spy.replies
    monkeypatch.setattr(csv_worker.OrderedJsonl, 'start', start)
    monkeypatch.setattr(csv_worker, 'wanted', lambda: False)
    one = io.StringIO()
    assert csv_rows.solve_csv(str(path), one, jsonl=True) == 0
    assert out.getvalue() == one.getvalue()


def test_a_stream_or_a_short_file_stays_in_one_process(monkeypatch, tmp_path):
    monkeypatch.setattr(csv_worker, 'wanted', lambda: True)  # two CPUs or not
    starts: list[int] = []
    monkeypatch.setattr(csv_worker.Helper, 'start', classmethod(lambda cls: starts.append(1)))
    rows = _rows(4, 3 * csv_rows.CSV_CHUNK)
    text = 'a,b,c\n' + ''.join(f'{a!r},{b!r},{c!r}\n' for a, b, c in rows)
    assert len(text) >= csv_rows.HELPER_BYTES
    read, write = os.pipe()  # a real pipe as stdin, written by a thread as the command reads

    def feed() -> None:
        with os.fdopen(write, 'wb') as pipe:
            pipe.write(text.encode())

    writer = threading.Thread(target=feed)
    writer.start()
    with os.fdopen(read, 'rb') as stdin:
        monkeypatch.setattr('sys.stdin', io.TextIOWrapper(stdin))
        out = io.StringIO()
        assert csv_rows.solve_csv('-', out, jsonl=True) == 0
    writer.join()
    short = _csv(tmp_path / 'short.csv', rows[:100])
    assert csv_rows.solve_csv(str(short), io.StringIO(), jsonl=True) == 0
    assert starts == [] and out.getvalue().count('\n') == len(rows)


def _csv(path: Path, rows) -> Path:
    path.write_text('a,b,c\n' + ''.join(f'{a!r},{b!r},{c!r}\n' for a, b, c in rows))
    return path


def test_the_command_gives_the_same_bytes_with_and_without_the_helper(tmp_path):
    path = _csv(tmp_path / 'rows.csv', _rows(5, 5000))  # five chunks of 1,024 and a rest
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
    assert two.stdout == one.stdout and two.stdout.count('\n') == 5004


def _helper_of(proc: subprocess.Popen) -> int:
    """
    Return the pid of the helper that the command ``proc`` started.

    A long file's helper is started before the first chunk is answered, so once the command's
    first output has come (waited for, with the deadline) the helper is its one child.
    """
    ready, _, _ = select.select([proc.stdout], [], [], DEADLINE_S)
    assert ready and proc.stdout.read(1), f'no output within {DEADLINE_S} s'
    children = {
        int(c)
        for task in Path(f'/proc/{proc.pid}/task').iterdir()
        for c in (task / 'children').read_text().split()
    }
    (child,) = children
    return child


def _long_command(tmp_path: Path) -> subprocess.Popen:
    """``solve --abc-csv FILE --jsonl`` of a file long enough to be running when it is stopped."""
    path = _csv(tmp_path / 'long.csv', _rows(6, 100 * csv_rows.CSV_CHUNK))
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join(p for p in (str(ROOT), env.get('PYTHONPATH', '')) if p)
    env.pop('SAT_EQUILIBRIA_CSV_WORKER', None)
    return subprocess.Popen(
        [sys.executable, '-m', 'sat_equilibria_ros', 'solve', '--abc-csv', str(path), '--jsonl'],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
        start_new_session=True,  # its own process group, as a shell's foreground job
    )


needs_two_cpus = pytest.mark.skipif(not csv_worker.wanted(), reason='one CPU: no helper')


@needs_two_cpus
def test_the_helper_ends_when_the_command_is_killed(tmp_path):
    proc = _long_command(tmp_path)
    try:
        helper = _helper_of(proc)
        proc.kill()
        proc.wait(timeout=DEADLINE_S)
        _exits(helper, 'end of the helper after its command was killed')
    finally:
        proc.kill()
        proc.communicate()


@needs_two_cpus
def test_ctrl_c_ends_both_with_one_line(tmp_path):
    proc = _long_command(tmp_path)
    try:
        helper = _helper_of(proc)
        os.killpg(proc.pid, signal.SIGINT)  # what a terminal's Ctrl-C does to its foreground job
        _, err = proc.communicate(timeout=DEADLINE_S)
        assert proc.returncode == 130
        assert err.decode() == 'sat-equilibria: interrupted\n'
        _exits(helper, 'end of the helper after Ctrl-C')
    finally:
        proc.kill()
        proc.communicate()


#: a parent that starts a real helper, waits for its hello, leaves its pipes open in a child
#: that lives on, and dies without a word (as on SIGKILL): only the watchdog can end the helper
_ORPHANING_PARENT = r"""
import os, signal
from sat_equilibria_ros.cli import csv_worker
helper = csv_worker.Helper.start()
assert helper.idle(wait=60)  # its hello
keeper = os.fork()
if keeper == 0:  # holds the helper's pipes; not this command's output (its reader waits for EOF)
    null = os.open(os.devnull, os.O_RDWR)
    os.dup2(null, 1)
    os.dup2(null, 2)
    signal.pause()  # until the test kills it
print(helper.proc.pid, keeper, flush=True)
os._exit(0)
"""


def test_the_watchdog_ends_a_helper_whose_parent_died_with_its_pipes_open():
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join(p for p in (str(ROOT), env.get('PYTHONPATH', '')) if p)
    done = subprocess.run(
        [sys.executable, '-c', _ORPHANING_PARENT],
        capture_output=True,
        text=True,
        timeout=DEADLINE_S,
        env=env,
    )
    assert done.returncode == 0, done.stderr
    helper, keeper = map(int, done.stdout.split())
    try:
        _exits(helper, 'end of the orphaned helper')
    finally:
        for pid in (keeper, helper):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
