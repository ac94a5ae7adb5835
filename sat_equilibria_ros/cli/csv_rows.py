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
from dataclasses import dataclass, field
import math
import os
import re
import stat
import sys
import time
from typing import BinaryIO, TextIO

import numpy as np

from . import csv_worker
from .jsonl_text import chunk_text
from ..core import kernels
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
#: about twice the better of the two choices made knowing the row count; the bytes are the same
#: either way, the kernel being the scalar solver bit for bit)
SCALAR_BUDGET_S = 2.5
#: the same when numba's cache holds none of the kernel (``kernels.cold``: a fresh install, an
#: edit), where loading it is a compile (~6 s measured here, numba's import included)
SCALAR_COMPILE_S = 8.0


@dataclass
class _ChunkSolver:
    """``solve(*row)`` for every row of a chunk (``__call__``), by the cheaper path so far."""

    #: the time the scalar solver has taken so far, and when to load the kernel
    rental: kernels.SkiRental = field(
        default_factory=lambda: kernels.SkiRental('solve', SCALAR_BUDGET_S, SCALAR_COMPILE_S)
    )

    def __call__(self, rows: list[tuple[float, float, float]]) -> list[EquilibriumSet]:
        """
        Solve ``rows``: the scalar solver, or ``solve_batch`` on the compiled kernel.

        The kernel once it is loaded (by this run after ``SCALAR_BUDGET_S`` of scalar solving,
        ``SCALAR_COMPILE_S`` if that would compile it, or by anything before); never the numpy
        batch path, which equals the scalar solver only to rounding (the output prints every
        digit).
        """
        if not rows:
            return []
        kernel = kernels.for_batch('solve', len(rows))
        if kernel is None and len(rows) >= kernels.MIN_POINTS and self.rental.due():
            kernel = kernels.load('solve')
        if kernel is None or len(rows) < kernels.MIN_POINTS:
            t = time.perf_counter()
            out = [solve(*abc) for abc in rows]
            self.rental.spend(time.perf_counter() - t)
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
