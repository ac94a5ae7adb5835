"""Compiled (numba) forms of the core's hot batch loops, with the numpy code as the reference.

Every kernel here computes exactly what its numpy twin computes (the tests compare them point
for point); where a compiled fast path is not sure of a point it hands the point back to the
numpy exact path, so the two can never disagree by more than that path's own rounding.

numba is optional and loaded lazily (``import numba`` costs ~0.5 s: never on the way to a
single solve).  ``load()`` imports and compiles the kernels once per process (loaded from
numba's on-disk cache after the first run: ``cache=True``); it returns None — and every
caller then runs numpy — when numba is not installed, when ``SAT_EQUILIBRIA_NUMBA=0``, or when
compilation fails.  ``warm()`` loads and runs every kernel once on a few points (the node calls
it at start so that no compile lands on a first solve).

The cache: numba writes it to ``__pycache__`` beside this package, or, where that is read-only
(a colcon install space, a system site-packages), under the user cache directory
(``~/.cache/numba``); ``NUMBA_CACHE_DIR`` overrides both.
"""

from __future__ import annotations

import os
import threading
from types import ModuleType

_lock = threading.Lock()
_state: dict[str, ModuleType | None] = {}

#: below this many points a batch call runs numpy (the compiled kernel's gain is per point; a
#: call of a few points would otherwise pay numba's import)
MIN_POINTS = 512


def enabled() -> bool:
    """False when ``SAT_EQUILIBRIA_NUMBA`` is 0/false/no/off (the numpy reference path only)."""
    return os.environ.get("SAT_EQUILIBRIA_NUMBA", "1").strip().lower() not in ("0", "false", "no", "off")


def load() -> ModuleType | None:
    """The compiled kernels module (``kernels._regions_nb``), or None (numpy only): see above."""
    if not enabled():
        return None
    if "regions" in _state:
        return _state["regions"]
    with _lock:
        if "regions" not in _state:
            try:
                from . import _regions_nb as mod
            except Exception:  # numba absent or unable to compile here: numpy stays correct
                mod = None  # type: ignore[assignment]
            _state["regions"] = mod
    return _state["regions"]


def warm() -> bool:
    """Load every compiled kernel and run it once (True if compiled kernels are in use)."""
    mod = load()
    if mod is None:
        return False
    mod.warm()
    return True
