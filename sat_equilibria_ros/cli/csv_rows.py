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
import functools
import json
import math
import os
import re
import stat
import sys
import time
from typing import BinaryIO, TextIO

import numpy as np

from . import csv_worker
from .records import equilibrium_record
from ..core import kernels
from ..core.attitude import pitch_yaw_roll, quaternions_xyzw
from ..core.solve import EquilibriumSet, solve
from ..core.solve.batch import solve_batch
from ..errors import UsageError

#: Rows of --abc-csv solved together before their attitudes are converted in one call (small
#: enough for the two processes of ``csv_worker`` to finish close together).
CSV_CHUNK = 1024
#: an --abc-csv --jsonl file at least this long (bytes; 20-60 a row: a few chunks) starts the
#: helper process of ``csv_worker``
HELPER_BYTES = 128 * CSV_CHUNK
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

    JSON lines of a long input file are shared with a helper process (``csv_worker``: the same
    bytes); a stream (a pipe, a terminal: ``-`` not redirected from a file) is answered in this
    process, each chunk written as soon as its rows are read.
    Exit code 2 at the end if any row was bad.
    """
    try:
        stream = sys.stdin.buffer if path == '-' else open(path, 'rb')
    except OSError as err:
        raise UsageError(f'cannot read --abc-csv {path}: {err.strerror}') from None
    rows = _CsvRows()
    lines_seen = [0]
    solve_chunk = _ChunkSolver()
    ordered = csv_worker.OrderedJsonl(
        out, lambda chunk: chunk_text(solve_chunk(chunk)), jsonl and csv_worker.wanted()
    )
    with stream:
        if not jsonl:
            out.write(f'{"line":>6} {"a":>12} {"b":>12} {"c":>12} {"count":>6}\n')
        chunk: list[tuple[float, float, float]] = []
        lines: list[int] = []
        try:
            if jsonl and _size(stream) >= HELPER_BYTES:
                ordered.start()
            for line, abc in rows.read(stream, sys.stderr):
                lines_seen[0] += 1
                chunk.append(abc)
                lines.append(line)
                if len(chunk) == CSV_CHUNK:
                    if jsonl:
                        ordered.add(chunk)
                    else:
                        _write_table(solve_chunk(chunk), lines, out)
                    chunk, lines = [], []
            if jsonl:
                ordered.add(chunk)
            else:
                _write_table(solve_chunk(chunk), lines, out)
            ordered.finish()
        finally:
            ordered.close()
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
#: a set's record up to its equilibria: a, b, c, count, frame
_ROW_HEAD = '{"a": %s, "b": %s, "c": %s, "count": %s, "frame": %s, "equilibria": ['


@functools.cache
def _row_format(count: int) -> str:
    """Return the %-format of the JSON line of a set of ``count`` equilibria (5 + 18k fields)."""
    return _ROW_HEAD + ', '.join([_EQUILIBRIUM] * count) + ']}\n'


def _size(stream: BinaryIO) -> int:
    """Return the size of ``stream`` in bytes if it is a regular file, else 0 (a pipe, a tty)."""
    try:
        info = os.fstat(stream.fileno())
    except (OSError, ValueError, AttributeError):
        return 0
    return info.st_size if stat.S_ISREG(info.st_mode) else 0


def _write_table(chunk: list[EquilibriumSet], lines: list[int], out: TextIO) -> None:
    out.write(
        ''.join(
            f'{ln:>6} {e.a:12.6g} {e.b:12.6g} {e.c:12.6g} {e.count:>6}\n'
            for ln, e in zip(lines, chunk)
        )
    )


def chunk_text(chunk: list[EquilibriumSet]) -> str:
    """Return the JSON lines of ``chunk``'s sets, in order (``json_text`` on their attitudes)."""
    if not chunk:
        return ''
    dcm = np.concatenate([e.dcm for e in chunk])
    return json_text(chunk, dcm, quaternions_xyzw(dcm), pitch_yaw_roll(dcm))


def finite_reprs(values: np.ndarray) -> np.ndarray:
    """
    Return ``float.__repr__`` of every (finite) value of ``values``, in C order (an object array).

    Each magnitude is formatted once and its negative is ``'-'`` and that text (how ``repr``
    spells a sign, signed zero included): an equilibrium set repeats its numbers up to sign (a
    quadruple's DCMs are sign changes of one another; about a third of a chunk's magnitudes are
    distinct), and the shortest round-trip repr is most of the cost of the JSON lines.
    """
    flat = values.ravel()
    magnitudes, inverse = np.unique(np.abs(flat), return_inverse=True)
    texts = list(map(float.__repr__, magnitudes.tolist()))
    signed = np.array(texts + ['-' + t for t in texts], dtype=object)
    return signed[inverse.ravel() + magnitudes.size * np.signbit(flat)]


def json_text(chunk: list[EquilibriumSet], dcm: np.ndarray, q: np.ndarray, pyr: np.ndarray) -> str:
    """
    Return ``json.dumps(equilibrium_record(e, q_e, pyr_e))`` + newline for each ``e`` of ``chunk``.

    The same text, made a chunk at a time: the numbers formatted by ``float.__repr__`` (what
    ``json.dumps`` writes for a finite float; ``finite_reprs``) over an (n, 17) table of every
    equilibrium's DCM, quaternion, angles in degrees and residual, and the whole chunk one
    %-format (``_row_format`` of each set's count, its fields placed by index); ``dcm``, ``q``,
    ``pyr``: the chunk's equilibria in order (n, 3, 3), (n, 4), (n, 3) rad; each set's a, b, c
    are floats (as ``solve`` and the CSV reader make them).  A chunk with a number that is not
    finite goes through ``json.dumps`` itself (its NaN/Infinity spelling).
    """
    n, sets = dcm.shape[0], len(chunk)
    residual = np.concatenate([np.asarray(e.residual, dtype=float) for e in chunk])
    table = np.concatenate([dcm.reshape(n, 9), q, np.degrees(pyr), residual.reshape(n, 1)], axis=1)
    abc = np.array([(e.a, e.b, e.c) for e in chunk], dtype=float).reshape(sets, 3)
    if not (np.isfinite(table).all() and np.isfinite(abc).all()):
        out, start = [], 0
        for e in chunk:
            stop = start + e.count
            out.append(json.dumps(equilibrium_record(e, q[start:stop], pyr[start:stop])) + '\n')
            start = stop
        return ''.join(out)
    counts = np.array([e.count for e in chunk], dtype=np.int64)
    index = np.arange(sets)
    head = 5 * index + 18 * (np.cumsum(counts) - counts)  # where each set's 5 fields go
    fields = np.empty(5 * sets + 18 * n, dtype=object)
    fields[head[:, None] + np.arange(3)] = finite_reprs(abc).reshape(sets, 3)
    fields[head + 3] = [str(k) for k in counts.tolist()]
    fields[head + 4] = [json.dumps(e.frame) for e in chunk]
    at = 5 * (np.repeat(index, counts) + 1) + 18 * np.arange(n)  # each equilibrium's 18 fields
    fields[at[:, None] + np.arange(17)] = finite_reprs(table).reshape(n, 17)
    degenerate = np.concatenate([np.asarray(e.degenerate, dtype=bool) for e in chunk])
    fields[at + 17] = np.where(degenerate, 'true', 'false').astype(object)
    return ''.join(map(_row_format, counts.tolist())) % tuple(fields.tolist())
