# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The extrapolated torque path τ(t) = τ0 + τ̇ t and what happens along it (issue 21, item 2).

With the inertia held at its current value the dimensionless torque of seed 000 §2,
(a, b, c) = (Pᵀ τ) ⊘ s with s = ω0² (C − B, A − C, B − A), is linear in t too:
abc(t) = abc0 + abċ t.  Two things are followed along it, each as "before" / "after" states
found first on a grid (vectorized) and then bracketed and bisected exactly:

* the region: ``classify_batch`` (the certified count of equilibria of (2.1)+(2.2)); the
  region changes at the first t whose count differs from the count now;
* the target: its continuation, the equilibrium nearest the previous one in rotation angle
  when the match is mutual (no other previous equilibrium is nearer to it; as
  ``uncertainty.evaluate``), and that continuation's damped stability.  State 0: it exists and
  is asymptotically stable; 1: it exists and is not (marginal, unstable, or UNDECIDED — the
  verdict's error bound straddles the band: counted as a loss); 2: it has vanished (its root
  of f merged with a neighbour at a fold: the count drops and no equilibrium continues it).

Grid: steps of at most ``STEP_ABC`` in (a, b, c) while the path is inside the existence ball
a² + b² + c² ≤ 13/3 (beyond it there is no equilibrium: the count is 0 and stays 0 once the
path has left).  The grid uses ``solve_batch`` and ``stability_many.assess_many`` to find the
first step whose state changes; the bracket is then bisected with the scalar solver and
``assess_batch`` (escalation off: UNDECIDED is a loss), the continuation carried from the
bracket's early end.  A region crossed within one grid step in and out again (a sliver
thinner than 0.005 along the path, a grazing fold) can be missed.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
import time

import numpy as np
from numpy.typing import NDArray

from ..model import Spacecraft
from ..regions import classify_batch
from ..solve import solve_dimensional
from ..solve.batch import solve_batch
from ..solve.spectral import TORQUE_NORM2_MAX
from ..stability import assess_batch, DampingModel, Verdict
from ..stability_many import assess_many

FloatArray = NDArray[np.float64]

#: largest step of (a, b, c) between grid points inside the existence ball
STEP_ABC = 0.005
#: grid points at least / at most
GRID_MIN, GRID_MAX = 64, 4096
#: bisection: stop at a bracket this narrow relative to its end (or ``ATOL_S``), or after MAX_ITER
RTOL, ATOL_S, MAX_ITER = 1e-9, 1e-12, 200

STABLE, NOT_STABLE, VANISHED = 0, 1, 2


@dataclass(frozen=True, eq=False)
class TorquePath:
    """
    The torque ramp τ(t) = ``torque0`` + ``rate`` · t (N·m, N·m/s, body axes; t in s from now).

    It acts on ``spacecraft`` (inertia held) at ``mean_motion`` ω0 (rad/s) with ``damping``.
    """

    spacecraft: Spacecraft
    mean_motion: float
    torque0: FloatArray
    rate: FloatArray
    damping: DampingModel

    @property
    def scale(self) -> FloatArray:
        """S (principal axes, N·m): T_principal = s ⊙ (a, b, c)."""
        return self.spacecraft.torque_scale(self.mean_motion)

    def torque(self, t: float) -> FloatArray:
        return self.torque0 + self.rate * float(t)

    def abc(self, t: FloatArray) -> FloatArray:
        """(n, 3) dimensionless torque at the times ``t`` (n,)."""
        P = self.spacecraft.body_from_principal
        a0 = (P.T @ self.torque0) / self.scale
        r = (P.T @ self.rate) / self.scale
        return a0[None, :] + np.asarray(t, dtype=float).reshape(-1)[:, None] * r[None, :]

    def ball_interval(self) -> tuple[float, float] | None:
        """[t_in, t_out] of the path inside a²+b²+c² ≤ 13/3, None if it never is (t may be < 0)."""
        a0 = self.abc(np.zeros(1))[0]
        r = self.abc(np.ones(1))[0] - a0
        A, B, C = float(r @ r), float(a0 @ r), float(a0 @ a0) - TORQUE_NORM2_MAX
        if A == 0.0:
            return (-math.inf, math.inf) if C <= 0.0 else None
        disc = B * B - A * C
        if disc < 0.0:
            return None
        root = math.sqrt(disc)
        return (-B - root) / A, (-B + root) / A

    def grid(self, horizon_s: float) -> FloatArray:
        """Time 0 … ≤ horizon (s): fine (``STEP_ABC``) where equilibria can exist."""
        span = self.ball_interval()
        if span is None or span[1] < 0.0:
            return np.array([0.0, horizon_s])
        lo, hi = max(span[0], 0.0), min(span[1] * (1.0 + 1e-9) + 1e-9, horizon_s)
        if hi <= lo:
            return np.array([0.0, horizon_s])
        speed = float(np.linalg.norm(self.abc(np.ones(1))[0] - self.abc(np.zeros(1))[0]))
        n = int(min(max(math.ceil(speed * (hi - lo) / STEP_ABC), GRID_MIN), GRID_MAX))
        fine = np.linspace(lo, hi, n + 1)
        parts = [np.zeros(1)] if lo > 0.0 else []
        parts.append(fine)
        if hi < horizon_s:
            parts.append(np.array([horizon_s]))
        return np.concatenate(parts)


@dataclass
class Bracket:
    """A crossing in (lo, hi] s; ``converged`` when bisected to the tolerance."""

    lo: float
    hi: float
    converged: bool

    @property
    def time_s(self) -> float:
        """Time estimate: the midpoint once converged, else the early end (conservative)."""
        return 0.5 * (self.lo + self.hi) if self.converged else self.lo


def _narrow(lo: float, hi: float) -> bool:
    return hi - lo <= max(RTOL * abs(hi), ATOL_S)


def count_now(path: TorquePath, t: FloatArray) -> NDArray[np.int64]:
    ab = path.abc(t)
    return np.asarray(classify_batch(ab[:, 0], ab[:, 1], ab[:, 2]), dtype=np.int64)


def region_crossing(
    path: TorquePath, grid: FloatArray, deadline: float
) -> tuple[int, Bracket | None]:
    """(count now, the first region change along the path or None within the grid)."""
    counts = count_now(path, grid)
    n0 = int(counts[0])
    changed = np.flatnonzero(counts != n0)
    if changed.size == 0:
        return n0, None
    k = int(changed[0])
    lo, hi = float(grid[k - 1]), float(grid[k])
    for _ in range(MAX_ITER):
        if _narrow(lo, hi) or time.perf_counter() > deadline:
            break
        mid = 0.5 * (lo + hi)
        if int(count_now(path, np.array([mid]))[0]) == n0:
            lo = mid
        else:
            hi = mid
    return n0, Bracket(lo, hi, _narrow(lo, hi))


def count_after(path: TorquePath, t: float) -> int:
    """
    Return the count just past a crossing at ``t``.

    The first probe t·(1 + 2^j·1e-9) (or + 2^j·1e-9 s) off the fold's tolerance band (a multiple of
    8).
    """
    for j in range(40):
        step = (2.0**j) * 1e-9 * max(abs(t), 1.0)
        n = int(count_now(path, np.array([t + step]))[0])
        if n % 8 == 0:
            return n
    return n


def follow(previous: FloatArray, index: int, current: FloatArray) -> int | None:
    """
    Return the index in ``current`` of the continuation of ``previous[index]``, or None.

    The continuation is the nearest in rotation angle, mutually; None: it vanished.
    """
    if current.shape[0] == 0:
        return None
    target = previous[index]
    j = int(np.argmax(np.einsum('nij,ij->n', current, target)))  # max trace(E Rᵀ): least angle
    back = int(np.argmax(np.einsum('nij,ij->n', previous, current[j])))
    return j if back == index else None


def body_equilibria(path: TorquePath, t: FloatArray) -> list[FloatArray]:
    """Every equilibrium (body-frame DCMs, rows orbital X, Y, Z) at each time, batch solver."""
    ab = path.abc(t)
    batch = solve_batch(ab[:, 0], ab[:, 1], ab[:, 2])
    P = path.spacecraft.body_from_principal
    dcm = batch.dcm()
    out = []
    for i, n in enumerate(batch.count.tolist()):
        out.append(dcm[i, :n] @ P.T)  # E_body = E_principal · Pᵀ
    return out


def scalar_state(
    path: TorquePath, t: float, previous: FloatArray, index: int
) -> tuple[int, FloatArray, int | None, bool]:
    """
    (state, equilibria at t, the continuation's index or None, its degenerate flag).

    The scalar solver and ``assess_batch`` (no escalation).
    """
    tau = path.torque(t)
    sol = solve_dimensional(path.spacecraft, tau, path.mean_motion)
    eq = np.asarray(sol.equilibria.dcm, dtype=float)
    j = follow(previous, index, eq) if sol.count else None
    if j is None:
        return VANISHED, eq, None, False
    verdict = assess_batch(
        eq[j:j + 1],
        path.damping,
        inertia=path.spacecraft.inertia,
        mean_motion=path.mean_motion,
        torque=tau,
        escalate=0,
    ).verdicts[0]
    state = STABLE if verdict is Verdict.ASYMPTOTICALLY_STABLE else NOT_STABLE
    return state, eq, j, bool(sol.equilibria.degenerate[j])


@dataclass
class TargetCrossing:
    """
    The target's first loss.

    The bracket, the state just after (1 or 2), the equilibria and continuation index at the
    bracket's early end, and whether it vanishes within ``FOLD_MERGE_RTOL`` after losing stability
    (then the cause is the fold).
    """

    bracket: Bracket
    state_after: int
    lo_equilibria: FloatArray
    lo_index: int
    degenerate_after: bool


def target_crossing(
    path: TorquePath, grid: FloatArray, eq0: FloatArray, index0: int, deadline: float
) -> tuple[TargetCrossing | None, bool]:
    """
    Find the first time along the grid at which the target is no longer asymptotically stable.

    Return (the first time along the grid, bisected, at which the target's continuation is
    not asymptotically stable or is gone — module docstring — or None if it stays within the
    grid; False when the time budget ran out first).  ``eq0`` the equilibria now (body
    frame), ``index0`` the target among them.
    """
    sets = body_equilibria(path, grid)
    prev, idx = eq0, index0
    chain: list[tuple[FloatArray, int]] = []
    vanished_at = None
    for k in range(len(grid)):
        j = follow(prev, idx, sets[k]) if k else idx
        if j is None:
            vanished_at = k
            break
        chain.append((sets[k], j))
        prev, idx = sets[k], j
    m = len(chain)
    codes = assess_many(
        np.broadcast_to(path.spacecraft.inertia, (m, 3, 3)),
        np.full(m, path.mean_motion),
        np.stack([s[i] for s, i in chain]),
        np.broadcast_to(path.damping.matrix, (m, 3, 3)),
    ).code
    bad = np.flatnonzero(codes != 0)
    first = int(bad[0]) if bad.size else vanished_at
    if first is None:
        return None, True
    # confirm on the scalar path (assess_batch) from the grid point before; advance while it is
    # stable
    k = first
    if k == 0:
        state, eq, j, degenerate = scalar_state(path, 0.0, eq0, index0)
        if state != STABLE:  # not stable now: lost at once
            return TargetCrossing(Bracket(0.0, 0.0, True), state, eq0, index0, degenerate), True
        k = 1
    lo_eq, lo_idx = chain[k - 1]
    while True:
        if k >= len(grid):
            return None, True
        if time.perf_counter() > deadline:
            return None, False
        state, eq, j, degenerate = scalar_state(path, float(grid[k]), lo_eq, lo_idx)
        if state != STABLE:
            break
        lo_eq, lo_idx = eq, int(j)  # type: ignore[arg-type]
        k += 1
    lo, hi = float(grid[k - 1]), float(grid[k])
    after, deg_after = state, degenerate
    for _ in range(MAX_ITER):
        if _narrow(lo, hi) or time.perf_counter() > deadline:
            break
        mid = 0.5 * (lo + hi)
        state, eq, j, degenerate = scalar_state(path, mid, lo_eq, lo_idx)
        if state == STABLE:
            lo, lo_eq, lo_idx = mid, eq, int(j)  # type: ignore[arg-type]
        else:
            hi, after, deg_after = mid, state, degenerate
    return TargetCrossing(Bracket(lo, hi, _narrow(lo, hi)), after, lo_eq, lo_idx, deg_after), True


#: the target "vanishes at a fold" when it loses stability and is gone within this relative time
FOLD_MERGE_RTOL = 1e-6


def loss_cause(path: TorquePath, crossing: TargetCrossing) -> str:
    """
    Name the cause of the target's loss: 'fold' or 'stability'.

    'fold' when the continuation is gone just after the loss (or is degenerate there, or is
    gone within ``FOLD_MERGE_RTOL`` of it), else 'stability'.
    """
    if crossing.state_after == VANISHED or crossing.degenerate_after:
        return 'fold'
    t = crossing.bracket.hi
    probe = t + FOLD_MERGE_RTOL * max(abs(t), 1.0)
    state = scalar_state(path, probe, crossing.lo_equilibria, crossing.lo_index)[0]
    return 'fold' if state == VANISHED else 'stability'


__all__ = [
    'ATOL_S',
    'FOLD_MERGE_RTOL',
    'MAX_ITER',
    'NOT_STABLE',
    'RTOL',
    'STABLE',
    'STEP_ABC',
    'VANISHED',
    'Bracket',
    'TargetCrossing',
    'TorquePath',
    'body_equilibria',
    'count_after',
    'count_now',
    'follow',
    'loss_cause',
    'region_crossing',
    'scalar_state',
    'target_crossing',
]
