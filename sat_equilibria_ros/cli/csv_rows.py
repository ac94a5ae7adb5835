# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``solve --abc-csv``.

Every good row answered in order, each bad row reported by line; the rows solved a chunk at a time,
by the scalar solver and, once a long input has made loading it worth while, by ``solve_batch``
on its compiled kernel (the scalar solver's numbers bit for bit: the same output bytes).
"""

from __future__ import annotations

from collections.abc import Iterator
import csv
from dataclasses import dataclass
import io
import itertools
import json
import math
import os
import re
import sys
import time
from typing import BinaryIO, TextIO

import numpy as np

from .records import equilibrium_record
from ..core import kernels
from ..core.attitude import pitch_yaw_roll, quaternions_xyzw
from ..core.solve import EquilibriumSet, solve
from ..core.solve.batch import solve_batch
from ..errors import UsageError

#: Rows of --abc-csv solved together before their attitudes are converted in one call.
CSV_CHUNK = 2048
#: A CSV number: decimal or exponent notation, as a person writes it (not Python's "1_0").
_NUMBER = re.compile(
    r'^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$|^\s*[-+]?(inf|infinity|nan)\s*$', re.I
)


def _number(text: str) -> float:
    if not _NUMBER.match(text):
        raise ValueError(text)
    return float(text)


@dataclass
class _CsvRows:
    """
    Rows of an ``--abc-csv`` stream.

    The good ones as (line, (a, b, c)); each bad one is reported on stderr with its line number and
    counted (the good rows go on).
    """

    bad: int = 0

    def read(
        self, stream: BinaryIO, err: TextIO
    ) -> Iterator[tuple[int, tuple[float, float, float]]]:
        header: list[str] | None = None
        for line_no, raw in enumerate(stream, start=1):
            try:
                text = raw.decode('utf-8')
            except UnicodeDecodeError as exc:
                self._bad(err, line_no, f'not UTF-8 text ({exc.reason} at byte {exc.start})')
                continue
            if line_no == 1:
                text = text.removeprefix('\ufeff')  # a byte-order mark is not part of the header
            if not text.strip():
                continue
            try:
                fields = next(csv.reader([text]))
            except csv.Error as exc:
                self._bad(err, line_no, f'not CSV ({exc})')
                continue
            if header is None:
                header = [f.strip().lower() for f in fields]
                if not {'a', 'b', 'c'} <= set(header):
                    raise UsageError(
                        f'--abc-csv line {line_no}: the header must name the columns a,b,c '
                        f'(got {fields})'
                    )
                twice = sorted({n for n in header if header.count(n) > 1})
                if twice:
                    raise UsageError(
                        f'--abc-csv line {line_no}: the header names {", ".join(twice)} twice'
                    )
                continue
            if len(fields) != len(header):
                self._bad(
                    err,
                    line_no,
                    f'{len(fields)} values for the {len(header)} columns {",".join(header)}',
                )
                continue
            row = dict(zip(header, fields))
            try:
                values = tuple(_number(row[k]) for k in ('a', 'b', 'c'))
            except ValueError:
                self._bad(err, line_no, f'a, b, c must be numbers, got {[row[k] for k in "abc"]}')
                continue
            if not all(math.isfinite(v) for v in values):
                self._bad(err, line_no, f'a, b, c must be finite, got {list(values)}')
                continue
            yield line_no, values  # type: ignore[misc]
        if header is None:
            raise UsageError('--abc-csv: no header line with columns a,b,c')

    def _bad(self, err: TextIO, line_no: int, reason: str) -> None:
        self.bad += 1
        err.write(f'sat-equilibria: --abc-csv line {line_no}: {reason}\n')


def solve_csv(path: str, out: TextIO, jsonl: bool) -> int:
    """
    One result per good row, in order, written as the rows are read (chunks of CSV_CHUNK).

    Exit code 2 at the end if any row was bad.
    """
    try:
        stream = sys.stdin.buffer if path == '-' else open(path, 'rb')
    except OSError as err:
        raise UsageError(f'cannot read --abc-csv {path}: {err.strerror}') from None
    rows = _CsvRows()
    lines_seen = [0]
    with stream:
        if not jsonl:
            out.write(f'{"line":>6} {"a":>12} {"b":>12} {"c":>12} {"count":>6}\n')
        for text in _answers(_chunks(rows.read(stream, sys.stderr), lines_seen), jsonl):
            out.write(text)
    if not lines_seen[0] and not rows.bad:
        sys.stderr.write(
            'sat-equilibria: warning: --abc-csv: a header and no data rows: nothing to do\n'
        )
    if rows.bad:
        out.flush()
        sys.stderr.write(
            f'sat-equilibria: error: --abc-csv: {rows.bad} bad row(s) (reported above by line); '
            f'the good rows were answered\n'
        )
        return 2
    return 0


def _chunks(
    rows: Iterator[tuple[int, tuple[float, float, float]]], seen: list[int]
) -> Iterator[tuple[list[tuple[float, float, float]], list[int]]]:
    """Yield the good rows in chunks of ``CSV_CHUNK``: (a, b, c), line numbers (seen counts)."""
    chunk: list[tuple[float, float, float]] = []
    lines: list[int] = []
    for line, abc in rows:
        seen[0] += 1
        chunk.append(abc)
        lines.append(line)
        if len(chunk) == CSV_CHUNK:
            yield chunk, lines
            chunk, lines = [], []
    if chunk:
        yield chunk, lines


#: JSON lines of more than one chunk are made by this many processes at once, each a chunk at a
#: time, written in order (None: one per CPU this process may use, at most 4).  Their cost is
#: CPython's float repr (json.dumps' text: ~1.9 s of 20,000 rows' 3 s on one core here), which
#: one process runs on one core at a time.
JSONL_WORKERS: int | None = None

_solver = None  # (this process's _ChunkSolver: each worker has its own)


def _chunk_text(rows: list[tuple[float, float, float]], lines: list[int], jsonl: bool) -> str:
    """Return the output text of one chunk (solved by this process's ``_ChunkSolver``)."""
    global _solver
    if _solver is None:
        _solver = _ChunkSolver()
    buf = io.StringIO()
    _write_chunk(_solver(rows), lines, buf, jsonl)
    return buf.getvalue()


def _worker_start() -> None:
    """In a worker: Ctrl-C is this command's to handle (it stops the pool), not the worker's."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _workers() -> int:
    if JSONL_WORKERS is not None:
        return max(1, int(JSONL_WORKERS))
    try:
        n = len(os.sched_getaffinity(0))
    except AttributeError:  # (not Linux)
        n = os.cpu_count() or 1
    return max(1, min(n, 4))


def _answers(
    chunks: Iterator[tuple[list[tuple[float, float, float]], list[int]]], jsonl: bool
) -> Iterator[str]:
    """
    Yield the output text of each chunk, in order.

    In this process (a fresh solver: the scalar solver's budget counts from this run), except JSON
    lines of more than one chunk with more than one worker: then a pool of forked processes makes
    them, at most two chunks per worker ahead of the writing (the memory bounded), while this
    process reads and checks the rows.
    """
    global _solver
    _solver = _ChunkSolver()
    n = _workers() if jsonl else 1
    first = next(chunks, None)
    second = next(chunks, None) if first is not None and n > 1 else None
    if first is None or second is None:  # (at most one chunk, or this process alone)
        if first is not None:
            yield _chunk_text(*first, jsonl)
        for rows, lines in chunks:
            yield _chunk_text(rows, lines, jsonl)
        return
    from collections import deque
    from concurrent.futures import ProcessPoolExecutor
    import multiprocessing

    pool = ProcessPoolExecutor(
        n, mp_context=multiprocessing.get_context('fork'), initializer=_worker_start
    )
    try:
        ahead: deque = deque()
        for rows, lines in itertools.chain([first, second], chunks):
            ahead.append(pool.submit(_chunk_text, rows, lines, jsonl))
            if len(ahead) >= 2 * n:
                yield ahead.popleft().result()
        while ahead:
            yield ahead.popleft().result()
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


#: the scalar solver answers the rows until it has spent this long (s), about what loading the
#: compiled kernel costs (numba's import and its cache: 2-3 s measured here); then the kernel is
#: loaded and answers the rest (a ski rental: with the kernel in numba's cache, never more than
#: about twice the better of the two choices made knowing the row count; a first compile after
#: an install costs 5-10 s more, once; the bytes are the same either way, the kernel being the
#: scalar solver bit for bit)
SCALAR_BUDGET_S = 2.5


@dataclass
class _ChunkSolver:
    """``solve(*row)`` for every row of a chunk (``__call__``), by the cheaper path so far."""

    scalar_s: float = 0.0  # the time the scalar solver has taken so far

    def __call__(self, rows: list[tuple[float, float, float]]) -> list[EquilibriumSet]:
        """
        Solve ``rows``: the scalar solver, or ``solve_batch`` on the compiled kernel.

        The kernel once it is loaded (by this run after ``SCALAR_BUDGET_S`` of scalar solving,
        or by anything before); never the numpy batch path, which equals the scalar solver only
        to rounding (the output prints every digit).
        """
        if not rows:
            return []
        kernel = kernels.for_batch('solve', len(rows))
        if kernel is None and self.scalar_s >= SCALAR_BUDGET_S and len(rows) >= kernels.MIN_POINTS:
            kernel = kernels.load('solve')
        if kernel is None or len(rows) < kernels.MIN_POINTS:
            t = time.perf_counter()
            out = [solve(*abc) for abc in rows]
            self.scalar_s += time.perf_counter() - t
            return out
        a, b, c = np.array(rows, dtype=float).T
        batch = solve_batch(a, b, c)
        dcm = batch.dcm()
        degenerate, residual = batch.degenerate, np.repeat(batch.residual, 4, axis=1)
        counts = batch.count.tolist()
        return [
            EquilibriumSet(
                abc[0],
                abc[1],
                abc[2],
                dcm[i, :k],
                degenerate[i, :k],
                residual[i, :k],
                quadruples=True,
            )
            for i, (abc, k) in enumerate(zip(rows, counts))
        ]


#: one equilibrium of ``records.equilibrium_record`` as ``json.dumps`` writes it (its keys in
#: order, ", " and ": " separators), 17 numbers then true/false
_EQUILIBRIUM = (
    '{"dcm": [[%s, %s, %s], [%s, %s, %s], [%s, %s, %s]], "quaternion_xyzw": [%s, %s, %s, %s], '
    '"pitch_yaw_roll_deg": [%s, %s, %s], "residual": %s, "degenerate": %s}'
)
_ROW = '{"a": %s, "b": %s, "c": %s, "count": %d, "frame": %s, "equilibria": [%s]}'


def _write_chunk(chunk: list[EquilibriumSet], lines: list[int], out: TextIO, jsonl: bool) -> None:
    if not chunk:
        return
    if not jsonl:
        out.write(
            ''.join(
                f'{ln:>6} {e.a:12.6g} {e.b:12.6g} {e.c:12.6g} {e.count:>6}\n'
                for ln, e in zip(lines, chunk)
            )
        )
        return
    dcm = np.concatenate([e.dcm for e in chunk])
    q, pyr = quaternions_xyzw(dcm), pitch_yaw_roll(dcm)
    out.write(''.join(json_lines(chunk, dcm, q, pyr)))


def json_lines(
    chunk: list[EquilibriumSet], dcm: np.ndarray, q: np.ndarray, pyr: np.ndarray
) -> list[str]:
    """
    Return ``json.dumps(equilibrium_record(e, q_e, pyr_e))`` and a newline per ``e`` of ``chunk``.

    The same text, made a chunk at a time: the numbers formatted by ``float.__repr__`` (what
    ``json.dumps`` writes for a finite float) in one pass over an (n, 17) table of every
    equilibrium's DCM, quaternion, angles in degrees and residual; ``dcm``, ``q``, ``pyr``: the
    chunk's equilibria in order (n, 3, 3), (n, 4), (n, 3) rad; each set's a, b, c are floats (as
    ``solve`` and the CSV reader make them).  A chunk with a number that is not finite goes
    through ``json.dumps`` itself (its NaN/Infinity spelling).
    """
    n = dcm.shape[0]
    residual = np.concatenate([np.asarray(e.residual, dtype=float) for e in chunk])
    table = np.concatenate([dcm.reshape(n, 9), q, np.degrees(pyr), residual.reshape(n, 1)], axis=1)
    abc = [(e.a, e.b, e.c) for e in chunk]
    if not (np.isfinite(table).all() and all(math.isfinite(v) for r in abc for v in r)):
        out, start = [], 0
        for e in chunk:
            stop = start + e.count
            out.append(json.dumps(equilibrium_record(e, q[start:stop], pyr[start:stop])) + '\n')
            start = stop
        return out
    texts = list(map(float.__repr__, table.ravel().tolist()))
    flags = ['true' if d else 'false' for e in chunk for d in np.asarray(e.degenerate).tolist()]
    equilibria = [_EQUILIBRIUM % (*texts[17 * i:17 * i + 17], flags[i]) for i in range(n)]
    out, start = [], 0
    for e, (a, b, c) in zip(chunk, abc):
        stop = start + e.count
        head = (float.__repr__(float(a)), float.__repr__(float(b)), float.__repr__(float(c)))
        body = ', '.join(equilibria[start:stop])
        out.append(_ROW % (*head, e.count, json.dumps(e.frame), body) + '\n')
        start = stop
    return out
