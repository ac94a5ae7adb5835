# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The JSON lines of ``solve --abc-csv --jsonl``, a chunk of sets at a time.

Each line is ``json.dumps(records.equilibrium_record(e))`` character for character (", " and
": " separators, the keys in order, every float as ``float.__repr__`` spells it), made for a
whole chunk at once: the numbers spelled by ``orjson`` when it is installed (in the range where
it writes what ``repr`` writes, ``finite_reprs``), else by ``float.__repr__``, and placed by one
%-format.
"""

from __future__ import annotations

import functools
import json
import os
from typing import Any

import numpy as np

from .records import equilibrium_record
from ..core.attitude import pitch_yaw_roll, quaternions_xyzw
from ..core.solve import EquilibriumSet

#: where ``float.__repr__`` writes a finite float without an exponent (besides 0): magnitudes in
#: [POSITIONAL_LOW, POSITIONAL_HIGH) (its 'r' format: the decimal exponent from -4 to 15; a
#: double below 1e-4 has a shortest spelling below it, since "0.0001" reads back as 1e-4)
POSITIONAL_LOW, POSITIONAL_HIGH = 1e-4, 1e16


def repr_texts(values: np.ndarray) -> np.ndarray:
    """
    Return ``float.__repr__`` of every value of ``values``, in C order (an object array).

    Each magnitude is formatted once and its negative is ``'-'`` and that text (how ``repr``
    spells a sign, signed zero included): an equilibrium set repeats its numbers up to sign (a
    quadruple's DCMs are sign changes of one another; about a third of a chunk's magnitudes are
    distinct).  The reference of ``finite_reprs``.
    """
    flat = values.ravel()
    magnitudes, inverse = np.unique(np.abs(flat), return_inverse=True)
    texts = list(map(float.__repr__, magnitudes.tolist()))
    signed = np.array(texts + ['-' + t for t in texts], dtype=object)
    return signed[inverse.ravel() + magnitudes.size * np.signbit(flat)]


#: values ``orjson`` must spell as ``float.__repr__`` does before it is used (``_orjson``): the
#: ends of its range, a tie of two shortest spellings, whole numbers, a signed zero, and more
_SELF_CHECK = (
    0.0,
    -0.0,
    1e-4,
    -1e-4,
    1.0000000000000002e-4,
    9999999999999998.0,
    1e15,
    1234567890123456.8,
    2.0**50 + 0.25,
    2.0**50 + 0.75,
    0.1,
    0.30000000000000004,
    1.0,
    -2.5,
    123.456,
    5e-4,
    0.007,
    1 / 3,
    2 / 3,
    4503599627370495.5,
    1.7976931348623157e15,
)


@functools.cache
def _orjson() -> Any:
    """
    Return ``orjson``, or ``None``: then ``float.__repr__`` spells every number.

    ``None`` when it is not installed, with ``SAT_EQUILIBRIA_ORJSON=0``, or when it does not
    spell ``_SELF_CHECK`` exactly as ``float.__repr__`` does (another build or version than
    the one tested: the claim of ``finite_reprs`` is checked here, not assumed).
    """
    if os.environ.get('SAT_EQUILIBRIA_ORJSON', '1').strip().lower() in ('0', 'false', 'no', 'off'):
        return None
    try:
        import orjson

        spelled = orjson.dumps(np.array(_SELF_CHECK), option=orjson.OPT_SERIALIZE_NUMPY).decode(
            'ascii'
        )
    except Exception:  # not installed, or failing
        return None
    if spelled != '[' + ','.join(map(float.__repr__, _SELF_CHECK)) + ']':
        return None
    return orjson


def _exponent_rows(values: np.ndarray) -> np.ndarray:
    """Return the rows of ``values`` (n, m) holding a number that ``repr`` writes with an e."""
    magnitude = np.abs(values)
    outside = ((magnitude < POSITIONAL_LOW) & (magnitude != 0.0)) | (magnitude >= POSITIONAL_HIGH)
    return np.flatnonzero(outside.any(axis=1))


def _orjson_text(orjson: Any, values: np.ndarray) -> str:
    """Return ``orjson``'s compact JSON of the float array ``values`` (nested lists, ASCII)."""
    return orjson.dumps(
        np.ascontiguousarray(values, dtype=np.float64), option=orjson.OPT_SERIALIZE_NUMPY
    ).decode('ascii')


def _doubles(values: np.ndarray) -> np.ndarray:
    """Return float ``values`` as doubles (a float32 would be compared in float32); floats only."""
    values = np.asarray(values)
    if not np.issubdtype(values.dtype, np.floating):
        raise TypeError(
            f'floats are spelled here, not {values.dtype} (json.dumps spells 1, not 1.0)'
        )
    return values.astype(np.float64, copy=False)


def finite_reprs(values: np.ndarray) -> np.ndarray:
    """
    Return ``float.__repr__`` of every finite value of ``values``, in C order (an object array).

    The shortest round-trip spelling is most of the cost of the JSON lines.  With ``orjson``
    installed, it spells the whole array in one call (a Ryu-class shortest round-trip writer,
    about 20 times faster than ``float.__repr__`` here): for 0 and every magnitude in
    [POSITIONAL_LOW, POSITIONAL_HIGH) both write the same text, the shortest digits that read
    back as the same double (the nearest of them to it) in positional notation with a ``.0`` on
    whole numbers and ``-`` on negatives, -0.0 included (``test_csv_batch``: about a million
    values log-uniform over the range, its ends, powers of two and ten, whole numbers, ties).
    The other magnitudes, where ``repr`` writes an exponent (``5e-05``, ``1e+16``) and
    ``orjson`` may spell it otherwise, go through ``repr_texts``; so does everything when
    ``orjson`` is not there (or ``SAT_EQUILIBRIA_ORJSON=0``).  The values must be finite
    (``orjson`` writes ``null`` for the others).  It is ``inner_texts`` of one number a row.
    """
    return np.array(inner_texts(_doubles(values).reshape(-1, 1)), dtype=object)


def inner_texts(values: np.ndarray) -> list[str]:
    """
    Return, for each ``values[j]`` (finite, of shape s), ``json.dumps(values[j].tolist())``.

    Without its ``len(s)`` outer brackets on either side: ``"1.0, 0.0], [0.0, 1.0"`` for the
    unit (2, 2) matrix (s must not be empty).  With ``orjson``, one call spells every number of
    ``values`` and its nested brackets, and its text is cut at the boundaries of the ``values[j]``
    (a row holding a number ``repr`` writes with an exponent is spelled from ``repr_texts``);
    without it, every row from ``repr_texts``.
    """
    values = _doubles(values)
    if values.ndim < 2:
        raise ValueError(f'inner_texts takes rows of arrays (n, ...), got shape {values.shape}')
    n, k = values.shape[0], values.ndim - 1
    if n == 0:
        return []
    flat = values.reshape(n, -1)
    template = json.dumps(np.zeros(values.shape[1:]).tolist()).replace('0.0', '%s')[k:-k]
    orjson = _orjson()
    if orjson is None:
        return _fill(template, repr_texts(flat), n)
    # the compact text, e.g. [[[a,b],[c,d]],[[e,f],[g,h]]]: with ", " for ",", the rows are what
    # lies between k + 1 brackets at either end and split at "]]" ", " "[[" (k of each)
    text = _orjson_text(orjson, values).replace(',', ', ')
    ends = k + 1
    inner = text[ends:-ends].split(']' * k + ', ' + '[' * k)
    if len(inner) != n:  # cannot be: the numbers hold no brackets; the reference then
        return _fill(template, repr_texts(flat), n)
    exponent = _exponent_rows(flat)
    if exponent.size:
        rows = _fill(template, repr_texts(flat[exponent]), exponent.size)
        for j, row in zip(exponent.tolist(), rows):
            inner[j] = row
    return inner


def _fill(template: str, texts: np.ndarray, n: int) -> list[str]:
    """Return ``template`` filled by each of the ``n`` consecutive runs of ``texts`` (one %)."""
    return ('\n'.join([template] * n) % tuple(texts.tolist())).split('\n')


#: one equilibrium of ``records.equilibrium_record`` as ``json.dumps`` writes it (its keys in
#: order, ", " and ": " separators): its DCM, quaternion and angles (``inner_texts``), residual
#: and true/false
_EQUILIBRIUM = (
    '{"dcm": [[%s]], "quaternion_xyzw": [%s], "pitch_yaw_roll_deg": [%s], "residual": %s, '
    '"degenerate": %s}'
)
#: a set's record up to its equilibria: a, b, c, count, frame
_ROW_HEAD = '{"a": %s, "b": %s, "c": %s, "count": %s, "frame": %s, "equilibria": ['


@functools.cache
def _row_format(count: int) -> str:
    """Return the %-format of the JSON line of a set of ``count`` equilibria (5 + 5k fields)."""
    return _ROW_HEAD + ', '.join([_EQUILIBRIUM] * count) + ']}\n'


def chunk_text(chunk: list[EquilibriumSet]) -> str:
    """Return the JSON lines of ``chunk``'s sets, in order (``json_text`` on their attitudes)."""
    if not chunk:
        return ''
    dcm = np.concatenate([e.dcm for e in chunk])
    return json_text(chunk, dcm, quaternions_xyzw(dcm), pitch_yaw_roll(dcm))


def json_text(chunk: list[EquilibriumSet], dcm: np.ndarray, q: np.ndarray, pyr: np.ndarray) -> str:
    """
    Return ``json.dumps(equilibrium_record(e, q_e, pyr_e))`` + newline for each ``e`` of ``chunk``.

    The same text, made a chunk at a time: every equilibrium's DCM, quaternion and angles in
    degrees spelled by ``inner_texts``, its residual and each set's a, b, c by ``finite_reprs``
    (what ``json.dumps`` writes for a finite float: ``float.__repr__``), and the whole chunk one
    %-format (``_row_format`` of each set's count, its fields placed by index); ``dcm``, ``q``,
    ``pyr``: the chunk's equilibria in order (n, 3, 3), (n, 4), (n, 3) rad; each set's a, b, c
    are floats (as ``solve`` and the CSV reader make them).  A chunk with a number that is not
    finite goes through ``json.dumps`` itself (its NaN/Infinity spelling).
    """
    n, sets = dcm.shape[0], len(chunk)
    residual = np.concatenate([np.asarray(e.residual, dtype=float) for e in chunk])
    degrees = np.degrees(pyr)
    abc = np.array([(e.a, e.b, e.c) for e in chunk], dtype=float).reshape(sets, 3)
    if not all(np.isfinite(x).all() for x in (dcm, q, degrees, residual, abc)):
        out, start = [], 0
        for e in chunk:
            stop = start + e.count
            out.append(json.dumps(equilibrium_record(e, q[start:stop], pyr[start:stop])) + '\n')
            start = stop
        return ''.join(out)
    counts = np.array([e.count for e in chunk], dtype=np.int64)
    index = np.arange(sets)
    head = 5 * index + 5 * (np.cumsum(counts) - counts)  # where each set's 5 fields go
    fields = np.empty(5 * sets + 5 * n, dtype=object)
    fields[head[:, None] + np.arange(3)] = finite_reprs(abc).reshape(sets, 3)
    fields[head + 3] = [str(k) for k in counts.tolist()]
    fields[head + 4] = [json.dumps(e.frame) for e in chunk]
    at = 5 * (np.repeat(index, counts) + 1) + 5 * np.arange(n)  # each equilibrium's 5 fields
    fields[at] = inner_texts(dcm.reshape(n, 3, 3))
    fields[at + 1] = inner_texts(q.reshape(n, 4))
    fields[at + 2] = inner_texts(degrees.reshape(n, 3))
    fields[at + 3] = finite_reprs(residual)
    degenerate = np.concatenate([np.asarray(e.degenerate, dtype=bool) for e in chunk])
    fields[at + 4] = np.where(degenerate, 'true', 'false').astype(object)
    return ''.join(map(_row_format, counts.tolist())) % tuple(fields.tolist())
