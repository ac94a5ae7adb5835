# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Sextic fast path for the equilibria (seed 000, Section 2; pure numpy).

Unknowns are the direction cosines of the orbital axes Y and Z in the body
principal axes, ``y = (a21, a22, a23)`` and ``z = (a31, a32, a33)``; the
equilibria solve (2.1) ``a22 a23 - 3 a32 a33 = a``, ``a23 a21 - 3 a33 a31 = b``,
``a21 a22 - 3 a31 a32 = c`` together with (2.2) ``|y| = |z| = 1``, ``y.z = 0``.

Method (that of the seed, with re-derived formulas, see
``docs/sextic_derivation.md`` and ``tools/derive_sextic.py``):

1. real roots ``x`` in [0, 1] of the sextic ``P(x)`` in ``x = a33^2``;
2. ``a33 = +sqrt(x)`` (``-sqrt(x)`` follows from the symmetry ``z -> -z``);
3. ``(a31, a32)`` from a 2x2 *linear* system: the fourth polynomial of (2.3)
   and the pseudo-remainder of the third by the second w.r.t. ``a32``;
4. ``a22^2`` from the first polynomial of (2.3) (``a22 = ±``, i.e. ``y -> -y``);
5. ``a23 = (a + 3 a32 a33)/a22``, ``a21 = (c + 3 a31 a32)/a22`` from (2.1);
6. two Newton steps on the 6x6 system (2.1)+(2.2) (two more if needed),
   a check that no candidate drifted onto another; ``X = Y x Z``.

The path is valid only generically.  Whenever one of its steps is singular or
ill-conditioned (``b = 0``, ``|a| = |b|`` where ``P`` is a perfect square,
folds and other multiple roots of ``P``, ``a33 = 0``, ``a22 = 0``, ...) it
raises :class:`SexticDegenerate` instead of returning a possibly wrong set.
"""

from __future__ import annotations

import numpy as np

__all__ = ['SexticDegenerate', 'sextic_coefficients', 'solve_sextic']

# Tolerances (absolute, the problem is O(1)-scaled for |a|, |b|, |c| <~ 2).
_ROOT_TOL = 1e-7  # |Im x| below this: candidate real root
_DET_TOL = 1e-10  # relative determinant of the 2x2 system
_A22_TOL = 1e-12  # minimum admissible a22^2
_B_TOL = 1e-12  # minimum admissible |b| (division in (2.3)_1)
_NEWTON_STEPS = 2
_RESIDUAL_TOL = 1e-10
_MOVE_TOL = 0.1  # cap on the Newton correction (see _confirm)
_DEDUP_TOL = 1e-8

_POW = np.arange(4)  # powers of x in _linear_coefficients
# sign quadruples applied to w = (y, z): (y, z), (-y, z), (y, -z), (-y, -z)
_SIGNS = np.repeat(np.array([[1.0, 1.0], [-1.0, 1.0], [1.0, -1.0], [-1.0, -1.0]]), 3, axis=1)
_P1, _P2 = np.array([1, 2, 0]), np.array([2, 0, 1])  # cross-product indices


class SexticDegenerate(ArithmeticError):
    """The sextic path is singular at these parameters; use another solver."""


def sextic_coefficients(a: float, b: float, c: float) -> np.ndarray:
    """
    Coefficients ``p0..p6`` (descending powers) of the sextic in ``x = a33^2``.

    Eq. (2.4) of seed 000, re-derived (printed coefficients differ: see
    docs/sextic_derivation.md): in ``p4`` the printed ``+518cuv`` must read
    ``-518cuv`` and a term ``+9u^4`` is missing; in ``p5`` the printed
    ``-136c^2u^2`` must read ``-100c^2u^2v - 12c^2v^3``.  With ``u = ab``,
    ``v = a^2 + b^2``::

        p0 = 12^6,  p1 = -2*12^6,
        p2 = 12^4 (25v - 6u^2 - 28cu + 144),
        p3 = -2*12^3 (8c^2u^2 + u^2v - 24u^2 - 7cuv - 168cu - c^2v^2 + 150v),
        p4 = 12^2 (144v^2 - 51u^2v + 337u^2 + 9u^4 + 28cuv^2 - 28cu^3
                   + 25c^2v^2 + 192c^2u^2 - 518cuv),
        p5 = 24 (12u^2v^2 - 62u^4 - 150u^2v + 3u^4v + 3c^2u^2v^2 + 84cuv^2
                 + 182cu^3 - 7cu^3v - 100c^2u^2v - 12c^2v^3 + 14c^3uv^2),
        p6 = (c^2v^2 + u^2v + 12u^2 - 7cuv)^2.
    """
    u = a * b
    v = a * a + b * b
    u2, v2, c2 = u * u, v * v, c * c
    p2 = 12.0**4 * (25 * v - 6 * u2 - 28 * c * u + 144)
    p3 = (
        -2
        * 12.0**3
        * (8 * c2 * u2 + u2 * v - 24 * u2 - 7 * c * u * v - 168 * c * u - c2 * v2 + 150 * v)
    )
    p4 = 144.0 * (
        144 * v2
        - 51 * u2 * v
        + 337 * u2
        + 9 * u2 * u2
        + 28 * c * u * v2
        - 28 * c * u * u2
        + 25 * c2 * v2
        + 192 * c2 * u2
        - 518 * c * u * v
    )
    p5 = 24.0 * (
        12 * u2 * v2
        - 62 * u2 * u2
        - 150 * u2 * v
        + 3 * u2 * u2 * v
        + 3 * c2 * u2 * v2
        + 84 * c * u * v2
        + 182 * c * u * u2
        - 7 * c * u * u2 * v
        - 100 * c2 * u2 * v
        - 12 * c2 * v * v2
        + 14 * c * c2 * u * v2
    )
    p6 = (c2 * v2 + u2 * v + 12 * u2 - 7 * c * u * v) ** 2
    return np.array([12.0**6, -2 * 12.0**6, p2, p3, p4, p5, p6])


def _linear_coefficients(a: float, b: float, c: float) -> np.ndarray:
    """
    Coefficients (ascending powers of ``x = a33^2``, shape (4, 6)).

    Columns ``m11, m12, m21, m22, r1, r2`` of the 2x2 system
    ``[[m11, m12], [m21, m22]] @ (a31, a32) = a33 * (r1, r2)``.  Row 1 is the
    fourth polynomial of (2.3); row 2 is ``prem((2.3)_3, (2.3)_2, a32) / 144``
    (derived and checked for ideal membership in tools/derive_sextic.py).
    """
    a2, b2, c2 = a * a, b * b, c * c
    k = a * b2 + a * c2 - 7 * b * c
    C = np.zeros((4, 6))
    C[0:2, 0] = a * b2, 12 * a
    C[0:2, 1] = a2 * b, 12 * b
    C[0:3, 2] = k * a2 * a2, 24 * k * a2, 144 * k
    C[:, 3] = (
        -a2 * b * (a2 * b2 + 2 * a2 * c2 + 12 * a2 - 7 * a * b * c + b2 * c2),
        -12
        * (
            7 * a2 * a * c
            + a2 * b2 * b
            + a2 * b * c2
            - 25 * a2 * b
            + 21 * a * b2 * c
            - 3 * b2 * b * c2
        ),
        144 * (a2 * b - 7 * a * c + b * c2 - 12 * b),
        1728 * b,
    )
    C[0, 4] = c * (a2 + b2) - 7 * a * b
    C[:, 5] = (
        2 * a2 * a2 * b2 * c
        + a2 * a2 * c2 * c
        + 12 * a2 * a2 * c
        - 7 * a2 * a * b2 * b
        - 14 * a2 * a * b * c2
        + 2 * a2 * b2 * b2 * c
        + 3 * a2 * b2 * c2 * c
        + 49 * a2 * b2 * c
        - 21 * a * b2 * b * c2
        + 2 * b2 * b2 * c2 * c,
        -12
        * (
            7 * a2 * a * b
            - 5 * a2 * b2 * c
            - a2 * c2 * c
            - 24 * a2 * c
            + 7 * a * b * c2
            - b2 * c2 * c
        ),
        -144 * c * (a2 - b2 - 12),
        -1728 * c,
    )
    return C


# (2.1)+(2.2) as F_r(w) = w^T Q_r w - k_r with w = (a21, a22, a23, a31, a32, a33).
# Terms (row, coefficient, i, j) of the quadratic forms:
_TERMS = [
    (0, 1, 1, 2),
    (0, -3, 4, 5),
    (1, 1, 2, 0),
    (1, -3, 5, 3),
    (2, 1, 0, 1),
    (2, -3, 3, 4),
    (3, 1, 0, 0),
    (3, 1, 1, 1),
    (3, 1, 2, 2),
    (4, 1, 3, 3),
    (4, 1, 4, 4),
    (4, 1, 5, 5),
    (5, 1, 0, 3),
    (5, 1, 1, 4),
    (5, 1, 2, 5),
]
_JT3 = np.zeros((6, 6, 6))  # J(w)[r, col] = sum_s w[s] * _JT3[s, r, col]
for _r, _k, _i, _j in _TERMS:
    _JT3[_j, _r, _i] += _k
    _JT3[_i, _r, _j] += _k
_JT = _JT3.reshape(6, 36)
del _r, _k, _i, _j


def _jacobian(w: np.ndarray) -> np.ndarray:
    """Jacobian (k, 6, 6) of (2.1)+(2.2) at the rows of ``w`` (k, 6)."""
    return (w @ _JT).reshape(-1, 6, 6)


def _residual(w: np.ndarray, a: float, b: float, c: float) -> np.ndarray:
    """Residual (k, 6) of (2.1)+(2.2); F is quadratic so F = J(w) w / 2 - k."""
    result: np.ndarray = 0.5 * (_jacobian(w) @ w[..., None])[..., 0] - np.array(
        [a, b, c, 1.0, 1.0, 0.0]
    )
    return result


def _newton(w: np.ndarray, a: float, b: float, c: float, steps: int) -> np.ndarray:
    """Newton steps on (2.1)+(2.2): ``w <- w/2 + J(w)^{-1} k`` (``F + k`` is a quadratic form)."""
    rhs = np.broadcast_to(np.array([a, b, c, 1.0, 1.0, 0.0]), w.shape)[..., None]
    for _ in range(steps):
        w = 0.5 * w + np.linalg.solve(_jacobian(w), rhs)[..., 0]
    return w


def _real_roots(p: np.ndarray) -> np.ndarray:
    """
    Isolated real roots of ``p`` (p[0] != 0) in [0, 1], ascending.

    A root with ``|Im| < tol`` whose nearest other root is farther than
    ``2 tol`` is real (a non-real one would have its conjugate that close);
    a candidate closer than that to another root means a (near-)multiple root
    and raises :class:`SexticDegenerate`.
    """
    n = len(p) - 1
    comp = np.zeros((n, n))
    comp[0] = -p[1:] / p[0]
    comp[np.arange(1, n), np.arange(n - 1)] = 1.0
    roots = np.linalg.eigvals(comp)
    tol = _ROOT_TOL * np.maximum(1.0, np.abs(roots))
    cand = np.abs(roots.imag) < tol
    if not cand.any():
        return np.empty(0)
    dist = np.abs(roots[cand][:, None] - roots[None, :])
    if (np.sort(dist, axis=1)[:, 1] < 2 * tol[cand]).any():
        raise SexticDegenerate('P(x) has a (near-)multiple real root')
    x = roots[cand].real
    if ((x < -_ROOT_TOL) | (x > 1 + _ROOT_TOL)).any():
        raise SexticDegenerate('isolated real root of P outside [0, 1]')
    return np.sort(np.clip(x, 0.0, 1.0))


def solve_sextic(a: float, b: float, c: float) -> np.ndarray:
    """
    Return all real equilibria by the seed's sextic method, shape ``(n, 3, 3)``.

    Each entry is the DCM ``[[a11, a12, a13], [a21, a22, a23],
    [a31, a32, a33]]`` whose rows are the orbital axes X, Y, Z expressed in
    the body principal axes, with ``X = Y x Z`` (det +1).  Solutions are
    Newton-polished on (2.1)+(2.2) and deduplicated; ``n`` is a multiple of 4
    (sign quadruples ``y -> -y``, ``z -> -z``), at most 24.  Order: ascending
    ``a33^2``, then ``(y, z), (-y, z), (y, -z), (-y, -z)`` with ``a22 > 0``
    in the first.

    Raises ``SexticDegenerate`` where the method is singular (e.g. ``b = 0``,
    ``|a| = |b|``, ``a = c = 0``, folds / multiple roots of ``P``, ``a33 = 0`` or
    ``a22 = 0`` on a solution), ``ValueError`` for non-finite parameters.
    """
    a, b, c = float(a), float(b), float(c)
    if not (np.isfinite(a) and np.isfinite(b) and np.isfinite(c)):
        raise ValueError('parameters must be finite')
    if abs(b) < _B_TOL:
        raise SexticDegenerate('b = 0: a22 is not determined by (2.3)_1')
    x = _real_roots(sextic_coefficients(a, b, c))
    if x.size == 0:
        return np.empty((0, 3, 3))
    z3 = np.sqrt(x)
    m11, m12, m21, m22, r1, r2 = ((x[:, None] ** _POW) @ _linear_coefficients(a, b, c)).T
    det = m11 * m22 - m12 * m21
    scale = np.hypot(m11, m12) * np.hypot(m21, m22)
    if (z3 < 1e-7).any() or (np.abs(det) <= _DET_TOL * scale).any():
        raise SexticDegenerate('linear system for (a31, a32) is singular')
    z1 = z3 * (m22 * r1 - m12 * r2) / det
    z2 = z3 * (m11 * r2 - m21 * r1) / det
    y2sq = (3 * b * z2 * z2 - 12 * z1 * z3 + a * c - 3 * b) / b
    if (y2sq < _A22_TOL).any():
        raise SexticDegenerate('a22 = 0 (or a22^2 < 0) on a candidate')
    y2 = np.sqrt(y2sq)
    w0 = np.stack([(c + 3 * z1 * z2) / y2, y2, (a + 3 * z2 * z3) / y2, z1, z2, z3], -1)
    try:
        w = _newton(w0, a, b, c, _NEWTON_STEPS)
        if not np.abs(_residual(w, a, b, c)).max() < _RESIDUAL_TOL:
            w = _newton(w, a, b, c, 2)  # rare: slow start (clustered roots)
    except np.linalg.LinAlgError as exc:
        raise SexticDegenerate('singular Jacobian while polishing') from exc
    allw = (w[:, None, :] * _SIGNS[None, :, :]).reshape(-1, 6)
    _confirm(w, w0, allw, a, b, c)
    Y, Z = allw[:, :3], allw[:, 3:]
    X = Y[:, _P1] * Z[:, _P2] - Y[:, _P2] * Z[:, _P1]
    return _dedup(np.stack([X, Y, Z], axis=1))


def _confirm(
    w: np.ndarray, w0: np.ndarray, allw: np.ndarray, a: float, b: float, c: float
) -> None:
    """
    Raise unless polishing converged and every candidate kept its identity.

    Each polished base solution must satisfy (2.1)+(2.2) and must have moved
    less than ``_MOVE_TOL`` and less than a quarter of its distance to every
    other candidate (sign variants included), so that Newton cannot silently
    merge two of them.
    """
    if not np.abs(_residual(w, a, b, c)).max() < _RESIDUAL_TOL:
        raise SexticDegenerate('Newton polishing did not converge')
    k = len(w)
    d = np.abs(w[:, None, :] - allw[None, :, :]).max(-1)
    d[np.arange(k), 4 * np.arange(k)] = np.inf
    move = np.abs(w - w0).max(-1)
    if (move > np.minimum(_MOVE_TOL, 0.25 * d.min(1))).any():
        raise SexticDegenerate('Newton polishing moved a candidate too far')


def _dedup(R: np.ndarray) -> np.ndarray:
    """Drop DCMs equal (max-abs) to an earlier one within ``_DEDUP_TOL``."""
    flat = R.reshape(len(R), 9)
    same = np.abs(flat[:, None, :] - flat[None, :, :]).max(-1) < _DEDUP_TOL
    if same.sum() == len(R):  # only the diagonal: nothing to drop
        return R
    keep = ~(same & (np.arange(len(R))[:, None] < np.arange(len(R)))).any(0)
    result: np.ndarray = R[keep]
    return result
