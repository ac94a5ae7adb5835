# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Compiled (numba) forms of the core's hot batch loops, with the numpy code as the reference.

Every kernel here computes exactly what its numpy twin computes (the tests compare them point
for point); where a compiled fast path is not sure of a point it hands the point back to the
numpy exact path, so the two can never disagree by more than that path's own rounding.

numba is optional and loaded lazily (``import numba`` costs ~0.5 s: never on the way to a
single solve).  ``load(name)`` imports and compiles a kernel module once per process (loaded from
numba's on-disk cache after the first run: ``cache=True``); it returns None — and every
caller then runs numpy — when numba is not installed, when ``SAT_EQUILIBRIA_NUMBA=0``, or when
compilation fails.  ``warm()`` loads and runs every kernel once on a few points (the node calls
it at start so that no compile lands on a first solve).

``warm_in_background()`` does the same in a daemon thread (a long-running process, the
node: call it at start; until it is done a batch call waits for it on the lock, never
compiles twice).  Cost: importing numba ~0.5 s, loading the cached kernels ~0.2 s (both ~2x on
a busy machine); a compile (~2-30 s a module) only on the first run after an install or an
edit.  ``cold(name)`` says beforehand whether a load would compile (``SkiRental``, the sweeps'
and ``solve --abc-csv``'s: they wait longer for it).

The cache (numba's own locator order): ``NUMBA_CACHE_DIR`` if set; else ``__pycache__`` beside
this package if writable; else, where that is read-only (a colcon install space, a system
site-packages), the user cache directory (``~/.cache/numba``); with none writable the kernels
cannot be loaded and numpy runs.  The cache keys on the sources' content and the CPU model.
"""

from __future__ import annotations

from dataclasses import dataclass
import hashlib
import importlib
import os
import threading
from types import CodeType, ModuleType
from typing import Any

import numpy as np

_lock = threading.Lock()
_state: dict[str, ModuleType | None] = {}  # loaded (and warmed), or None: numpy
_prepared: dict[str, ModuleType | None] = {}  # imported with fresh cache keys (``_prepare``)

#: below this many points a batch call runs numpy (the compiled kernel's gain is per point)
MIN_POINTS = 512
#: a batch call loads the kernels itself (numba's import and the cache: ~0.7 s) only from this
#: many points on (the batch tools' chunks: the Monte Carlo's 65,536 samples, an atlas block);
#: smaller calls — a node's boundary search, its Monte Carlo of 1000 samples — use the kernels
#: once something loaded them (``warm()``, ``load()``), never pay for the load themselves
AUTOLOAD_POINTS = 32_768


def enabled() -> bool:
    """
    Return whether the compiled kernels may be used.

    False when ``SAT_EQUILIBRIA_NUMBA`` is 0/false/no/off (the numpy reference path only).
    """
    return os.environ.get('SAT_EQUILIBRIA_NUMBA', '1').strip().lower() not in (
        '0',
        'false',
        'no',
        'off',
    )


_MODULES = {
    'regions': '_regions_nb',
    'solve': '_solve_nb',
    'hurwitz': '_hurwitz_nb',
    'track': '_track_nb',
}


def load(name: str = 'regions') -> ModuleType | None:
    """
    Return the compiled kernels module ``name``, or None (numpy / the scalar solver only).

    ``regions``: the classification count; ``solve``: the scalar solver per point;
    ``hurwitz``: the certified Routh–Hurwitz verdicts (``hurwitz.codes``); ``track``: the
    gyrostat's lockstep path tracker (``gyrostat.tracker.track``) with its endpoints'
    refinement, α-certificates and distinct points (``_endpoints_nb``: double precision, the
    points it cannot decide go back to the long-double path).  See above.
    """
    if not enabled():
        return None
    if name in _state:
        return _state[name]
    with _lock:
        if name not in _state:
            mod = _prepare(name)
            try:
                if mod is not None:
                    mod.warm()  # compiles or loads now: a failure here means numpy, not a crash
            except Exception:  # unable to compile here: numpy stays correct
                mod = None
            _state[name] = mod
    return _state[name]


def cold(name: str) -> bool | None:
    """
    Return whether loading the kernels module ``name`` now would compile all of it.

    True when numba's cache holds none of its functions for the code this process runs (a
    fresh install, an edit: ``load`` then takes a compile, ~26 s for ``track`` here, not the
    ~0.5 s of reading the cache); False when it holds some of them, or the module is loaded
    already.  None when the kernels cannot be used (``SAT_EQUILIBRIA_NUMBA=0``, numba absent
    or failing).  The check imports numba and the module (what ``load`` starts with) and reads
    the cache's indexes, no code; if this numba's cache cannot be read that way, False (the
    cache is taken to be there, as ``load`` assumed before).
    """
    if not enabled():
        return None
    if name in _state:
        return False if _state[name] is not None else None
    with _lock:
        mod = _prepare(name)
    if mod is None:
        return None
    try:
        return not any(_has_cached_code(d) for d in _dispatchers(mod))
    except Exception:
        return False


@dataclass
class SkiRental:
    """
    When a batch path should load the kernels module ``name``: a ski rental on its numpy time.

    ``spend`` the seconds the numpy path took; ``due`` says whether to load now: once
    ``budget_s`` has been spent (about what a load from numba's cache costs), or ``compile_s``
    when the load would be a compile (``cold``: asked once, at the budget).  ``renting``: the
    budget not spent yet.
    """

    name: str
    budget_s: float
    compile_s: float
    spent_s: float = 0.0

    @property
    def renting(self) -> bool:
        return self.spent_s < self.budget_s

    def spend(self, seconds: float) -> None:
        self.spent_s += seconds

    def due(self) -> bool:
        if self.spent_s >= self.budget_s and self.budget_s < self.compile_s and cold(self.name):
            self.budget_s = self.compile_s  # loading is a compile: rent on until it would pay
        return self.spent_s >= self.budget_s


def _prepare(name: str) -> ModuleType | None:
    """
    Import the kernels module ``name`` with fresh cache keys (``_fresh``), once per process.

    None if numba is absent or the module cannot be imported.  The caller holds ``_lock``.
    """
    if name not in _prepared:
        try:
            _prepared[name] = _fresh(importlib.import_module(f'.{_MODULES[name]}', __name__))
        except Exception:  # numba absent, or its cache not of the expected shape
            _prepared[name] = None
    return _prepared[name]


def _dispatchers(mod: ModuleType) -> list[Any]:
    """Return the numba dispatchers of a kernels module (its jitted functions, each once)."""
    from numba.core.registry import CPUDispatcher

    table = list(getattr(mod, '_JIT', {}).values()) + list(vars(mod).values())
    return list({id(d): d for d in table if isinstance(d, CPUDispatcher)}.values())


def _has_cached_code(dispatcher: Any) -> bool:
    """Whether numba's cache index of ``dispatcher`` lists compiled code for this code."""
    cache = getattr(dispatcher, '_cache', None)
    if cache is None or type(cache).__name__ == 'NullCache':
        return False
    return bool(cache._cache_file._load_index())


def code_fingerprint(*modules: ModuleType) -> str:
    """
    Return a hash of the code these modules run in this process (not of the files on disk).

    Every function's and jitted function's code object (``_code_text``: byte code, names,
    constants, nested code), its default arguments and closure cells, a jitted function's
    compile options, explicit signatures and ``locals`` types, and every module-level number
    (numpy scalars included), string, tuple or array, by name (not the module's own dunders:
    ``__cached__`` follows ``PYTHONPYCACHEPREFIX`` and ``-O``).  The same in every process that
    runs the same code (``_canonical``: no text that follows the string hash or an object's
    reference count).
    """
    digest = hashlib.sha256()
    for mod in modules:
        for name, value in sorted(vars(mod).items()):
            if name.startswith('__') and name.endswith('__'):
                continue
            fn = getattr(value, 'py_func', value)
            code = getattr(fn, '__code__', None)
            if code is not None and getattr(value, '__module__', None) == mod.__name__:
                digest.update(f'{name}:{_code_text(code)}'.encode())
                digest.update(_function_text(fn).encode())
                options = getattr(value, 'targetoptions', None)  # a jitted one's (fastmath, ...)
                if options is not None:
                    digest.update(_canonical(options).encode())
                    digest.update(_canonical(getattr(value, 'locals', {})).encode())
                    if not getattr(value, '_can_compile', True):  # explicit signatures only
                        digest.update(_canonical([str(s) for s in value.signatures]).encode())
            elif isinstance(value, (bool, int, float, complex, str, bytes, tuple, np.generic)):
                digest.update(f'{name}={_canonical(value)}'.encode())
            elif isinstance(value, np.ndarray):
                digest.update(name.encode() + value.tobytes() + str(value.dtype).encode())
    return digest.hexdigest()


def _function_text(fn: Any) -> str:
    """Return a function's default arguments and closure cells' contents, as text."""
    cells = []
    for cell in getattr(fn, '__closure__', None) or ():
        try:
            contents = cell.cell_contents
        except ValueError:  # an empty cell
            contents = '<empty>'
        code = getattr(getattr(contents, 'py_func', contents), '__code__', None)
        cells.append(_code_text(code) if code is not None else _canonical(contents))
    return _canonical(
        (getattr(fn, '__defaults__', None), getattr(fn, '__kwdefaults__', None), tuple(cells))
    )


def _code_text(code: CodeType) -> str:
    """
    Return what a code object computes, as text: byte code, names, counts, constants (nested).

    Not ``marshal.dumps``, whose bytes can follow the objects' reference counts (its
    back-references), nor line numbers (numba's own stamp covers the kernel's file).
    """
    parts = [
        code.co_code.hex(),
        repr((code.co_names, code.co_varnames, code.co_freevars, code.co_cellvars)),
        repr((code.co_argcount, code.co_posonlyargcount, code.co_kwonlyargcount, code.co_flags)),
    ]
    for const in code.co_consts:
        parts.append(_code_text(const) if isinstance(const, CodeType) else _canonical(const))
    return '(' + '; '.join(parts) + ')'


def _canonical(value: Any) -> str:
    """
    Return a text of ``value`` that is the same in every process.

    Sets and dicts in sorted order: their ``repr`` follows the string hash, which differs from
    process to process (``fastmath={'nsz', 'arcp', ...}``), and would give a kernel a new cache
    key, hence a compile, in most processes.  A numpy scalar with its type (``np.int64(1)`` is
    not ``np.float32(1)`` to numba) and its value as Python spells it.
    """
    if isinstance(value, dict):
        items = sorted((_canonical(k), _canonical(v)) for k, v in value.items())
        return '{' + ', '.join(f'{k}: {v}' for k, v in items) + '}'
    if isinstance(value, (set, frozenset)):
        return type(value).__name__ + '(' + ', '.join(sorted(map(_canonical, value))) + ')'
    if isinstance(value, (list, tuple)):
        return type(value).__name__ + '(' + ', '.join(map(_canonical, value)) + ')'
    if isinstance(value, np.generic):  # (not numpy's repr: it follows its print options)
        return f'{type(value).__name__}({value.item()!r})'
    return repr(value)


def _fresh(mod: ModuleType) -> ModuleType | None:
    """
    Return the kernel module with its numba caches keyed on the code actually compiled.

    numba's cache checks only the file a function is written in, but a kernel compiles code
    and constants of other core modules too (its ``DEPENDS``).  A hash of all of it as loaded
    in this process (``code_fingerprint``) joins the source stamp of every dispatcher's cache
    index: an index written by other code (an edit, an upgrade, a process that imported the old
    sources) is stale to numba and is recompiled and overwritten, never loaded.  None (numpy
    runs) if this numba's cache does not have the expected shape.
    """
    deps = [importlib.import_module(f'..{d}', __name__) for d in getattr(mod, 'DEPENDS', ())]
    want = code_fingerprint(mod, *deps)
    for d in _dispatchers(mod):
        cache = getattr(d, '_cache', None)
        if cache is None or type(cache).__name__ == 'NullCache':
            continue
        index = getattr(cache, '_cache_file', None)
        if index is None or not hasattr(index, '_source_stamp'):
            return None
        index._source_stamp = (index._source_stamp, want)
    return mod


def loaded(name: str) -> ModuleType | None:
    """Return the kernels module ``name`` if this process has loaded it already, else None."""
    return _state.get(name) if enabled() else None


def for_batch(name: str, points: int) -> ModuleType | None:
    """
    Return the kernels module ``name`` for a batch call of ``points`` points, or None (numpy).

    By ``MIN_POINTS`` and ``AUTOLOAD_POINTS`` above.
    """
    if points < MIN_POINTS or not enabled():
        return None
    if name in _state:
        return _state[name]
    return load(name) if points >= AUTOLOAD_POINTS else None


def warm_in_background() -> threading.Thread:
    """``warm()`` in a daemon thread (started; join it to wait)."""
    thread = threading.Thread(target=warm, name='sat-equilibria-kernels-warm', daemon=True)
    thread.start()
    return thread


def warm() -> bool:
    """Load every compiled kernel and run it once (True if compiled kernels are in use)."""
    ok = True
    for name in _MODULES:
        mod = load(name)
        if mod is None:
            ok = False
        else:
            mod.warm()
    return ok
