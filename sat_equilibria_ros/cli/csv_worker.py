# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``solve --abc-csv FILE --jsonl`` on two cores: a second process answers some of the chunks.

The JSON lines of a chunk cost about as much as its solve (the shortest round-trip spelling of
every number, ``jsonl_text``; three times without orjson), so a long input file is shared with one
helper process running the very code of this one: this interpreter with its flags, this process's
``sys.path`` (``-P``: not the current directory, unless this process's own path has it), and the
same package, numpy and scipy (files and versions, checked by its first message). The output is the
same bytes in the same order: the chunks are written in input order whoever answered them.

What the helper can never do:

* write to the terminal or the output: its stdout is a pipe to this process, its stderr is
  discarded, and it runs in a session of its own (a Ctrl-C or a hang-up reaches this process
  only, which then says ``interrupted`` once);
* outlive this process: it exits at the end of its input (this process closes the pipe, or
  dies), and a watchdog thread ends it when its parent is gone, whatever it is doing; this
  process kills it on any way out;
* lose or change a chunk: whatever goes wrong with it (it fails to start, dies, stops reading or
  answering for ``REPLY_DEADLINE_S``, answers with the wrong rows' lines or garbage, runs other
  code), its chunks are answered here and the rest of the input too; the output does not change.

The protocol, both ways length-prefixed (8-byte little-endian unsigned): this process gives its
``sys.path`` (JSON), the helper says who it is (``identity``, JSON), then answers each request
of n rows (n, then 3n little-endian float64 a, b, c) with that chunk's JSON lines (UTF-8), in
order.  At most ``DEPTH`` chunks are at the helper at once; this process holds at most
``HOLD_MAX`` of its own answered chunks behind them.

``SAT_EQUILIBRIA_CSV_WORKER=0`` turns the helper off (one process); it is also off with fewer
than two CPUs to run on (affinity or a cgroup's quota).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
import json
import os
from pathlib import Path
import queue
import select
import struct
import subprocess
import sys
import threading
import time
from typing import IO, TextIO

import numpy as np

from ..scale.cluster import cpus

#: the most rows one request may carry (a chunk is ``csv_rows.CSV_CHUNK``)
MAX_ROWS = 1 << 20
#: the longest wait for the helper to take a request or give a reply (s); past it, it is killed
#: and its chunks answered here
REPLY_DEADLINE_S = 60.0
#: this process's own answered chunks held behind those at the helper, at most
HOLD_MAX = 8
#: chunks at the helper at once, at most (two: it answers one while the other is on its way)
DEPTH = 2
#: a bound on one row's JSON line (24 equilibria of about 600 bytes each, and the row's own keys)
REPLY_BYTES_PER_ROW = 1 << 16
_LENGTH = struct.Struct('<Q')
#: the package directory this process imported (what the helper must have imported too)
PACKAGE = str(Path(__file__).resolve().parents[1])
#: the helper's program: this process's sys.path (JSON, the first frame on its stdin), then
#: ``main(parent pid)``
_BOOT = (
    'import json, struct, sys; i = sys.stdin.buffer; '
    '(n,) = struct.unpack("<Q", i.read(8)); sys.path[:] = json.loads(i.read(n)); '
    'from sat_equilibria_ros.cli.csv_worker import main; sys.exit(main(int(sys.argv[1])))'
)


def worker_argv() -> list[str]:
    """Return the helper's command line: this interpreter and its flags, ``-P``, ``_BOOT``."""
    flags: list[str] = getattr(subprocess, '_args_from_interpreter_flags', list)()
    return [sys.executable, *flags, '-P', '-c', _BOOT, str(os.getpid())]


def _sys_path() -> bytes:
    """Return this process's ``sys.path`` as the helper's first frame (JSON)."""
    return json.dumps([p for p in sys.path if isinstance(p, str)]).encode('ascii')


def identity() -> str:
    """Return who runs this code: the package, interpreter, numpy and scipy (files, versions)."""
    import scipy

    return json.dumps(
        [
            PACKAGE,
            sys.executable,
            sys.version,
            np.__file__,
            np.__version__,
            scipy.__file__,
            scipy.__version__,
        ]
    )


def wanted() -> bool:
    """Whether to use a helper: not turned off, and at least two CPUs to run on."""
    if os.environ.get('SAT_EQUILIBRIA_CSV_WORKER', '1').strip() == '0':
        return False
    return cpus() >= 2


class _Gone(Exception):
    """The helper cannot be used any more (dead, hung, lying, or not this code)."""


def _head(row: tuple[float, float, float]) -> str:
    """Return how the JSON line of the row (a, b, c) begins."""
    a, b, c = map(float.__repr__, row)
    return f'{{"a": {a}, "b": {b}, "c": {c}, '


@dataclass
class Helper:
    """
    The client's side of one helper process.

    A thread reads its replies as they come (so that it never waits on a full pipe), each checked
    against the size its request allows; the client takes them in order.
    """

    proc: subprocess.Popen[bytes]
    limits: deque[int] = field(default_factory=deque)  # each awaited reply's largest size
    frames: queue.Queue[bytes | None] = field(default_factory=queue.Queue)  # None: it is gone
    sent: deque[list[tuple[float, float, float]]] = field(default_factory=deque)  # in order
    hello: bool = False  # its first message (who it is) read and checked
    reader: threading.Thread | None = None

    @classmethod
    def start(cls) -> Helper | None:
        """Start a helper, or ``None`` if it cannot be started."""
        if not sys.executable:  # an embedded interpreter: no program to start
            return None
        try:
            proc = subprocess.Popen(
                worker_argv(),
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
                bufsize=0,
                start_new_session=True,
            )
        except (OSError, ValueError):
            return None
        assert proc.stdin is not None
        os.set_blocking(proc.stdin.fileno(), False)  # every write has a deadline (``_push``)
        helper = cls(proc)
        helper.limits.append(1 << 16)  # the hello
        helper.reader = threading.Thread(target=helper._read_frames, daemon=True)
        helper.reader.start()
        try:
            path = _sys_path()
            helper._push(_LENGTH.pack(len(path)) + path)
        except _Gone:
            helper.close()
            return None
        return helper

    def _push(self, payload: bytes) -> None:
        """Write ``payload`` to the helper's input, waiting at most ``REPLY_DEADLINE_S``."""
        assert self.proc.stdin is not None
        fd, view, done = self.proc.stdin.fileno(), memoryview(payload), 0
        poll = select.poll()
        poll.register(fd, select.POLLOUT)
        deadline = time.monotonic() + REPLY_DEADLINE_S
        while done < len(view):
            left = deadline - time.monotonic()
            if left <= 0 or not poll.poll(left * 1000.0):
                raise _Gone('the helper does not take its input')
            try:
                done += os.write(fd, view[done:])
            except BlockingIOError:
                continue
            except OSError as err:  # BrokenPipeError: it died
                raise _Gone(str(err)) from None

    def _read_frames(self) -> None:
        stream = self.proc.stdout
        assert stream is not None
        try:
            while True:
                head = _read_exact(stream, _LENGTH.size)
                (n,) = _LENGTH.unpack(head) if head is not None else (-1,)
                if n < 0 or not self.limits or n > self.limits.popleft():
                    return  # its output ended, or a reply larger than it can be
                data = _read_exact(stream, n)
                if data is None:
                    return
                self.frames.put(data)
        except (OSError, ValueError):
            return
        finally:
            self.frames.put(None)

    def _take(self, timeout: float) -> bytes | None:
        """Take the next frame (``None`` if there is none yet and ``timeout`` is 0)."""
        try:
            frame = self.frames.get(timeout=timeout) if timeout else self.frames.get_nowait()
        except queue.Empty:
            if timeout:
                raise _Gone('no reply in time') from None
            return None
        if frame is None:
            self.frames.put(None)  # gone for good: every later take says so too
            raise _Gone('the helper closed its output')
        return frame

    def idle(self, wait: float = 0.0) -> bool:
        """
        Whether the helper can take a chunk now: it said hello (it runs this code), has room.

        ``wait``: seconds to wait for the hello if it has not come yet (0: not at all); past them,
        the helper is gone.
        """
        if not self.hello:
            said = self._take(wait)
            if said is None:
                return False
            if said.decode('utf-8', 'replace') != identity():
                raise _Gone('the helper runs other code (another package, numpy or scipy)')
            self.hello = True
        return len(self.sent) < DEPTH

    def send(self, rows: list[tuple[float, float, float]]) -> None:
        """Give the helper one chunk (waiting at most ``REPLY_DEADLINE_S`` for it to take it)."""
        data = np.asarray(rows, dtype='<f8').reshape(len(rows), 3).tobytes()
        self.limits.append(REPLY_BYTES_PER_ROW * len(rows))
        self.sent.append(rows)
        self._push(_LENGTH.pack(len(rows)) + data)

    def reply(self, wait: bool) -> str | None:
        """
        Return the JSON lines of the oldest chunk at the helper.

        ``None`` if it is not answered yet and not ``wait``; waiting, at most ``REPLY_DEADLINE_S``.
        The reply must be that chunk's: a line for each row, the first and last with its rows'
        a, b, c.
        """
        frame = self._take(REPLY_DEADLINE_S if wait else 0.0)
        if frame is None:
            return None
        rows = self.sent.popleft()
        try:
            text = frame.decode('utf-8')
        except UnicodeDecodeError:
            raise _Gone('a reply that is not UTF-8') from None
        last = text.rfind('\n', 0, len(text) - 1) + 1
        if not (
            text.endswith('\n')
            and text.count('\n') == len(rows)
            and text.startswith(_head(rows[0]))
            and text.startswith(_head(rows[-1]), last)
        ):
            raise _Gone('a reply that is not the lines of its rows')
        return text

    def close(self) -> None:
        """End the helper: close its input, kill it, reap it and its reader."""
        try:
            if self.proc.stdin is not None:
                self.proc.stdin.close()
        except OSError:
            pass
        self.proc.kill()
        self.proc.wait()
        if self.reader is not None:
            self.reader.join(timeout=REPLY_DEADLINE_S)
        if self.proc.stdout is not None:
            self.proc.stdout.close()


@dataclass
class OrderedJsonl:
    """
    The JSON lines of a run's chunks, written in input order, some answered by a helper.

    ``local(rows)`` answers a chunk in this process.  ``start`` the helper (a long input), ``add``
    each chunk in order, then ``finish``; ``close`` in any case (it ends the helper).  An error
    of the output (``out.write``) is raised, never taken for the helper's.
    """

    out: TextIO
    local: Callable[[list[tuple[float, float, float]]], str]
    use_helper: bool = True
    helper: Helper | None = None
    #: the chunks not written yet, in order: a text answered here, or rows at the helper
    todo: deque[str | list[tuple[float, float, float]]] = field(default_factory=deque)

    def start(self) -> None:
        """Start the helper (if it is to be used and not started yet)."""
        if self.use_helper and self.helper is None:
            self.helper = Helper.start()

    def add(self, rows: list[tuple[float, float, float]]) -> None:
        """Answer ``rows`` (one chunk, the next in input order) here or at the helper."""
        if not rows:
            return
        sent = False
        if self.helper is not None:
            try:
                if self.helper.idle():
                    self.helper.send(rows)
                    sent = True
            except (_Gone, OSError, ValueError):
                self._drop()
        if sent:
            self.todo.append(rows)
            self._write(wait=False)
            return
        self.todo.append(self.local(rows))
        held = sum(isinstance(item, str) for item in self.todo)
        self._write(wait=held >= HOLD_MAX)

    def finish(self) -> None:
        """Write the chunks still out (those at the helper, those held behind them)."""
        self._write(wait=True)

    def close(self) -> None:
        """End the helper, if there is one (after ``finish``, or on an error: nothing written)."""
        self._drop()

    def _write(self, wait: bool) -> None:
        """Write the answered front of ``todo``; ``wait``: all of it, waiting for the helper."""
        while self.todo:
            item = self.todo[0]
            if isinstance(item, list):
                text = None
                if self.helper is not None:
                    try:
                        text = self.helper.reply(wait)
                    except (_Gone, OSError, ValueError):
                        self._drop()
                if text is None and self.helper is not None:
                    return  # not answered yet (and not waiting)
                item = self.local(item) if text is None else text
            self.out.write(item)
            self.todo.popleft()

    def _drop(self) -> None:
        """Stop using the helper: from now on every chunk is answered here."""
        if self.helper is not None:
            self.helper.close()
            self.helper = None


def _read_exact(stream: IO[bytes], n: int) -> bytes | None:
    """``n`` bytes of ``stream`` (a pipe may give them in parts), or ``None`` at its end first."""
    parts, got = [], 0
    while got < n:
        part = stream.read(min(n - got, 1 << 20))
        if not part:
            return None
        parts.append(part)
        got += len(part)
    return b''.join(parts)


def _watch(parent: int) -> None:
    """End this process as soon as its parent (pid ``parent``) is gone."""
    while os.getppid() == parent:
        time.sleep(0.2)
    os._exit(0)


def main(parent: int) -> int:
    """Run the helper: hello, then a chunk's JSON lines for each request, until its input ends."""
    threading.Thread(target=_watch, args=(parent,), daemon=True).start()
    from .csv_rows import _ChunkSolver
    from .jsonl_text import chunk_text

    inp, out = sys.stdin.buffer, sys.stdout.buffer

    def frame(payload: bytes) -> None:
        out.write(_LENGTH.pack(len(payload)) + payload)
        out.flush()

    solve_chunk = _ChunkSolver()
    try:
        chunk_text(solve_chunk([(0.1, 0.02, 0.03)]))  # imports and first calls before the hello
        frame(identity().encode('utf-8'))
        while True:
            head = _read_exact(inp, _LENGTH.size)
            if head is None:
                return 0
            (n,) = _LENGTH.unpack(head)
            data = _read_exact(inp, 24 * n) if 0 < n <= MAX_ROWS else None
            if data is None:
                return 1
            values = np.frombuffer(data, dtype='<f8').reshape(n, 3).tolist()
            frame(chunk_text(solve_chunk([(a, b, c) for a, b, c in values])).encode('utf-8'))
    except (BrokenPipeError, KeyboardInterrupt):
        return 0
