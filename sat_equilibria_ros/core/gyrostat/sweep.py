# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Batch and sweep API of the gyrostat's direct problem.

Many rotor momenta (and torques) for one spacecraft and environment, each point continued from its
neighbour.

``solve_gyrostat_many`` solves the points in the order given, starting each from the
certified complex solutions of the previous point (``solve_gyrostat(..., warm_from=...)``):
along a line or a raster the segment between neighbours is short, so a point costs a few
predictor–corrector steps instead of a path from zero rotor momentum.  Every point is
certified on its own (α-theory at its endpoints, or the large-|κ| real certificate): the
warm start changes how fast the answer is found, never what is proved.  A point whose
neighbour was not certified (or whose warm run does not close) starts cold.

Units: rotor momenta N·m·s and torques N·m, body axes; ``environment`` as for
``solve_gyrostat`` (a TidalEnvironment, a CircularOrbit or ω0 in rad/s).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
import time

import numpy as np
from numpy.typing import ArrayLike

from .direct import GyrostatSolution, solve_gyrostat
from .. import kernels
from ..environment import as_environment, EnvironmentLike, TidalEnvironment
from ..model import Spacecraft

#: seconds of a sweep solved with the numpy tracker after which it loads the compiled one
#: (``kernels.load('track')``: ~0.5 s from numba's cache), a ski rental: a short sweep never
#: pays for the load, a long one solves ~3x faster after it, with the same answers and
#: certificates; the node never sweeps
TRACKER_BUDGET_S = 1.0
#: the same when numba's cache holds none of the tracker (``kernels.cold``: a fresh install, an
#: edit), where loading it is a compile (~26 s measured here): the sweep goes on with numpy
#: until it has spent this long, so that no sweep waits for a compile longer than it ran
TRACKER_COMPILE_S = 30.0


@dataclass(frozen=True, eq=False)
class GyrostatSweep:
    """
    Per point i.

    ``count[i]`` equilibria, ``certified[i]`` (all 24 complex solutions α-certified),
    ``complete[i]`` (the real set proved complete: certified, or the large-|κ| certificate),
    ``status[i]`` (Status value), ``steps[i]`` predictor–corrector steps (0: the large-|κ|
    certificate); ``solutions`` the full answers if kept.
    """

    rotor_momentum: np.ndarray  # (N, 3) N·m·s, body axes
    torque: np.ndarray  # (N, 3) N·m, body axes
    count: np.ndarray  # (N,) int
    certified: np.ndarray  # (N,) bool
    complete: np.ndarray  # (N,) bool
    status: np.ndarray  # (N,) str
    steps: np.ndarray  # (N,) int
    environment: TidalEnvironment
    solutions: list[GyrostatSolution] | None = None

    def __len__(self) -> int:
        return len(self.count)


def solve_gyrostat_many(
    spacecraft: Spacecraft,
    rotor_momenta: ArrayLike,
    environment: EnvironmentLike | None = None,
    torques: ArrayLike | None = None,
    *,
    mean_motion: float | None = None,
    warm: bool = True,
    keep_solutions: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> GyrostatSweep:
    """
    Find every equilibrium at each of N rotor momenta (N, 3) (and torques).

    The torques: (3,) for all or (N, 3).  The points are continued from neighbour to
    neighbour in the order given (``warm=False``: every point from zero rotor momentum, the
    reference).  ``InputError`` for an invalid point, as ``solve_gyrostat``; a point that
    certifies nothing has status "incomplete".
    """
    env = as_environment(environment if environment is not None else mean_motion)
    K = np.atleast_2d(np.asarray(rotor_momenta, dtype=float))
    if K.shape[1:] != (3,):
        raise ValueError(
            f'rotor momenta must be (N, 3) N·m·s, got shape {np.shape(rotor_momenta)}'
        )
    n = len(K)
    T = (
        np.zeros((n, 3))
        if torques is None
        else np.broadcast_to(np.asarray(torques, dtype=float), (n, 3)).copy()
    )
    count = np.zeros(n, int)
    certified = np.zeros(n, bool)
    complete = np.zeros(n, bool)
    status = np.empty(n, dtype=object)
    steps = np.zeros(n, int)
    kept: list[GyrostatSolution] = []
    prev: GyrostatSolution | None = None
    rental = kernels.SkiRental('track', TRACKER_BUDGET_S, TRACKER_COMPILE_S)  # numpy seconds
    for i in range(n):
        start = time.perf_counter()
        sol = solve_gyrostat(spacecraft, K[i], env, T[i], warm_from=prev if warm else None)
        if rental.renting and kernels.loaded('track') is None:
            rental.spend(time.perf_counter() - start)
            if rental.due():
                kernels.load('track')  # None (numpy goes on) without numba or with it off
        count[i], certified[i], complete[i] = (
            sol.count,
            sol.report.certified,
            sol.report.real_complete,
        )
        status[i], steps[i] = sol.status.value, sol.report.steps
        prev = sol if sol.report.certified and sol.report.warm_start is not None else None
        if keep_solutions:
            kept.append(sol)
        if progress is not None:
            progress(i + 1, n)
    return GyrostatSweep(
        K,
        T,
        count,
        certified,
        complete,
        status.astype(str),
        steps,
        env,
        kept if keep_solutions else None,
    )
