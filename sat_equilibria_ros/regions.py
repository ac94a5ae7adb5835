"""Regions of parameter space (seed 000 §3–§4): classification and distance to a fold.

A region is a connected set of (a, b, c) with a fixed number of equilibria (24, 16, 8 or 0).
Its boundaries are folds: a critical value f(θc) of the trigonometric polynomial of
``solve/spectral.py`` crosses zero and a pair of roots (two equilibrium quadruples) appears
or disappears.  To first order the parameter distance to that fold is
|f(θc)| / |∇_(a,b,c) f(θc)| (θc moves too, but f'(θc) = 0 so that is second order).
"""

from __future__ import annotations

import math

from .solve.spectral import TrigPolynomial

#: Step of the central differences of f(θc) with respect to a, b, c.
_H = 1e-6


def region_label(count: int, degenerate: bool) -> str:
    """``R24``, ``R16``, ``R8``, ``R0``; ``fold`` on a boundary (merged equilibria)."""
    return "fold" if degenerate else f"R{count}"


def fold_distance(a: float, b: float, c: float) -> float:
    """First-order dimensionless distance from (a, b, c) to the nearest fold (∞ if none).

    The minimum over the critical points θc of |f(θc)| / |∇f(θc)|, the gradient taken with
    respect to (a, b, c) at fixed θc.  Zero on a fold; for a²+b²+c² > 13/3 the distance to
    the sphere of radius √(13/3) (outside it nothing exists and no fold is reachable but
    through that bound).
    """
    r = math.sqrt(a * a + b * b + c * c)
    poly = TrigPolynomial.from_abc(a, b, c)
    if poly.rho == 0.0:
        return max(r - math.sqrt(13.0 / 3.0), 0.0)
    best = math.inf
    for t in poly.critical_points():
        value = poly.f(t)
        grad = [(TrigPolynomial.from_abc(*_shift(a, b, c, k, _H)).f(t)
                 - TrigPolynomial.from_abc(*_shift(a, b, c, k, -_H)).f(t)) / (2 * _H) for k in range(3)]
        norm = math.sqrt(sum(g * g for g in grad))
        if norm > 1e-9:
            best = min(best, abs(value) / norm)
    if best == math.inf:  # every gradient vanishes (e.g. zero torque): search the axes
        best = _axis_search(a, b, c)
    return best


def _axis_search(a: float, b: float, c: float, reach: float = 2.2) -> float:
    """Smallest step along ±a, ±b, ±c that changes the number of equilibria (an upper
    bound of the distance to the nearest fold), by scanning then bisecting."""
    from .solve.spectral import solve_spectral

    n0 = len(solve_spectral(a, b, c)[0])
    best = math.inf
    steps = [reach * k / 64 for k in range(1, 65)]
    for k in range(3):
        for sign in (1.0, -1.0):
            lo = 0.0
            for t in steps:
                if t >= best:
                    break
                if len(solve_spectral(*_shift(a, b, c, k, sign * t))[0]) != n0:
                    hi = t
                    for _ in range(40):
                        mid = 0.5 * (lo + hi)
                        if len(solve_spectral(*_shift(a, b, c, k, sign * mid))[0]) != n0:
                            hi = mid
                        else:
                            lo = mid
                    best = min(best, hi)
                    break
                lo = t
    return best


def _shift(a: float, b: float, c: float, k: int, h: float) -> tuple[float, float, float]:
    v = [a, b, c]
    v[k] += h
    return v[0], v[1], v[2]
