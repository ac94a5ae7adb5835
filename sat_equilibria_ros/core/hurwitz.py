# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Stability verdicts without eigenvectors: the Routh–Hurwitz test, certified (issue 22).

A second, independent way to the verdicts of ``verdicts`` (same codes, same band ±tol in
units of ω0), for the stacks of damped linearizations of ``stability_many``.  It decides from
the characteristic polynomial alone, so it needs no eigenvectors, no condition numbers, no
balancing: a few hundred multiplications per matrix.

**The polynomial.**  The state matrix has the block form A = [[X, I], [P, Q]] (3×3 blocks, the
upper right exactly the identity: θ̇ = ω − [y]×θ).  Multiplying λI − A on the right by
[[I, 0], [λI − X, I]] gives [[0, −I], [(λI − Q)(λI − X) − P, λI − Q]], so

    det(λI − A) = det(λ² I + λ B + C),   B = −(Q + X),   C = Q X − P,

the determinant of a 3×3 matrix of quadratics (the second-order form of the attitude
equations), expanded by cofactors.

**The test.**  The roots of q(μ) = p(μ + σ) are λ − σ.  A real monic polynomial of degree 6
has all its roots in Re μ < 0 iff its Hurwitz determinants Δ1..Δ5 are positive (Δ6 = a6 Δ5;
Gantmacher, The Theory of Matrices II, ch. XV §6); its coefficients are then positive too.  A
polynomial with max Re μ = 0 is a limit of such, so its Δk and coefficients are ≥ 0: one of them
certainly negative puts a root in Re μ > 0.  With σ = −tol and σ = +tol this gives the rule of
``verdicts``:

* asymptotically stable: q(μ) = p(μ − tol) certainly Hurwitz (max Re λ < −tol);
* unstable: q(μ) = p(μ + tol) has a Δk or a coefficient certainly < 0 (max Re λ > tol);
* marginal: p(μ − tol) has one certainly < 0 and p(μ + tol) is certainly Hurwitz;
* undecided otherwise (never stable: ``stability_many`` then asks the eigenvalue bounds).

**The error bound.**  Every stage (coefficients, shift, determinants) is a straight-line
program of +, − and ×.  Let P̃ be the same program with every − a + and every input its
absolute value.  For inputs x known to ±r (element-wise) and computed in floating point,
by induction over the operations (Higham, Accuracy and Stability of Numerical Algorithms,
§3.1, and the product rule |uv − u'v'| ≤ |u||v − v'| + |v'||u − u'|):

    |P(x ± r) − fl(P(x))| ≤ P̃(|x| + r) − P̃(|x|) + γ_d P̃(|x| + r),   γ_d = d ε / (1 − d ε),

d the depth of the program (< 32 for every stage here; ``GAMMA`` takes 64).  So each stage is
run three times — signed on x, and on |x| and |x| + r with the signs all +; ``_radius`` turns
the two absolute runs into the bound (rounded up).  The inputs are the state matrix and its
element-wise error bound F (``stability_many``: the rounding of the entries as they are formed).
A non-finite number anywhere makes the row undecided (NaN compares false both ways).

**Underflow and overflow** would break that bound (an underflowed product later multiplied by
large numbers carries a large error).  So each stage's inputs are first brought into a range
where no product can underflow or overflow, by widening intervals only (always sound): an
input with |x| below LO becomes 0 ± (r + |x|), every radius is at least LO, and a row with an
|x| + r above HI is undecided.  The entries use LO, HI = 2^−150, 2^150: a nonzero entry is then a
multiple of 2^−202, so B and C (sums of entries and of their products) are 0 or ≥ 2^−352 and the
cofactors' products 0 or ≥ 2^−704 — normal numbers, whatever cancels; only the last product of
``charpoly`` (a cofactor times an entry of B or C), followed by sums alone, can underflow, off
by at most a few 2^−1074, which ``TINY`` covers.  Products of at most 6 entries stay below
2^921.  The determinants' coefficients use 2^−200, 2^200 (monomials of degree ≤ 5, constants
≤ 3: between 2^−1000 and 2^1004); the shift needs none (|σ| ≤ 1 only shrinks).  Physical
A/ω0 entries are O(10^±6): nothing is lost there.

The functions below work on a row (floats: ``kernels._hurwitz_nb`` compiles them) and on
columns (``E[i, j]`` an array of rows: the numpy path here) with the same code.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .verdicts import CODE_UNDECIDED, EPS

#: a number: a float (one row, compiled) or an array of rows (the numpy path)
V = Any
#: a polynomial's coefficients, or a few such numbers
Poly = tuple[V, ...]

#: γ_d of the module docstring for d = 64 (every stage's depth is below 32)
GAMMA = 64.0 * EPS / (1.0 - 64.0 * EPS)
#: the rounding of a bound's own computation, upward (a few operations, each ≤ ε/2)
INFLATE = 1.0 + 4.0 * EPS
#: underflow: a rounded operation that underflows is off by at most 2^−1074 (inputs in range:
#: module docstring); every radius carries 2^−1000 of slack for it
TINY = 2.0**-1000
#: the range of the entries (module docstring)
ENTRY_LO, ENTRY_HI = 2.0**-150, 2.0**150
#: the range of the Hurwitz determinants' coefficients (module docstring)
COEF_LO, COEF_HI = 2.0**-200, 2.0**200


def entry(e: V, f: V) -> tuple[V, V, V, V]:
    """
    One input e ± f brought into the entries' range: (e', |e'|, |e'| + f', in range).

    |e| < ``ENTRY_LO`` becomes 0 ± (|f| + |e|); every f' ≥ ``ENTRY_LO`` (rounded up); "in range":
    |e'| + f' ≤ ``ENTRY_HI`` (False for NaN).
    """
    keep = 1.0 * (abs(e) >= ENTRY_LO)
    e2 = e * keep
    f2 = np.maximum((abs(f) + abs(e) * (1.0 - keep)) * INFLATE, ENTRY_LO)
    a = abs(e2)
    h = a + f2
    return e2, a, h, h <= ENTRY_HI


def _coef(q: V, r: V) -> tuple[V, V, V]:
    """``entry`` for one coefficient of the determinants' input: (q', r', in range)."""
    keep = 1.0 * (abs(q) >= COEF_LO)
    q2 = q * keep
    r2 = np.maximum((abs(r) + abs(q) * (1.0 - keep)) * INFLATE, COEF_LO)
    return q2, r2, abs(q2) + r2 <= COEF_HI


def _coefs(q: Poly, r: Poly) -> tuple[Poly, Poly, V]:
    """``_coef`` of 7 coefficients: (q', r', all in range)."""
    a0, r0, k0 = _coef(q[0], r[0])
    a1, r1, k1 = _coef(q[1], r[1])
    a2, r2, k2 = _coef(q[2], r[2])
    a3, r3, k3 = _coef(q[3], r[3])
    a4, r4, k4 = _coef(q[4], r[4])
    a5, r5, k5 = _coef(q[5], r[5])
    a6, r6, k6 = _coef(q[6], r[6])
    ok = k0 & k1 & k2 & k3 & k4 & k5 & k6
    return (a0, a1, a2, a3, a4, a5, a6), (r0, r1, r2, r3, r4, r5, r6), ok


def _qq(p0: V, p1: V, p2: V, q0: V, q1: V, q2: V) -> Poly:
    """(p0 + p1 λ + p2 λ²)(q0 + q1 λ + q2 λ²): 5 coefficients, ascending."""
    return (p0 * q0, p0 * q1 + p1 * q0, p0 * q2 + p1 * q1 + p2 * q0, p1 * q2 + p2 * q1, p2 * q2)


def _minor(
    a0: V, a1: V, a2: V, b0: V, b1: V, b2: V, c0: V, c1: V, c2: V, d0: V, d1: V, d2: V, s: float
) -> Poly:
    """Return A D − B C (s = −1; s = +1: A D + B C) for quadratics A..D: 5 coefficients."""
    u = _qq(a0, a1, a2, d0, d1, d2)
    v = _qq(b0, b1, b2, c0, c1, c2)
    return (u[0] + s * v[0], u[1] + s * v[1], u[2] + s * v[2], u[3] + s * v[3], u[4] + s * v[4])


def _q4q2(r: Poly, q0: V, q1: V, q2: V) -> Poly:
    """Quartic r (5, ascending) times q0 + q1 λ + q2 λ²: 7 coefficients, ascending."""
    return (
        r[0] * q0,
        r[0] * q1 + r[1] * q0,
        r[0] * q2 + r[1] * q1 + r[2] * q0,
        r[1] * q2 + r[2] * q1 + r[3] * q0,
        r[2] * q2 + r[3] * q1 + r[4] * q0,
        r[3] * q2 + r[4] * q1,
        r[4] * q2,
    )


def charpoly(E: Any, s: float) -> Poly:
    """
    Coefficients p0..p6 (ascending) of det(λI − A) (module docstring), A's entries E[i, j].

    s = −1: the polynomial; s = +1 with E = |A| (or |A| + F): its absolute program P̃.
    The upper right block of A is taken as the identity (the caller checks it).
    """
    # B = −(Q + X), C = Q X − P: m_ij(λ) = C_ij + B_ij λ + δ_ij λ²
    b00 = s * (E[3, 3] + E[0, 0])
    b01 = s * (E[3, 4] + E[0, 1])
    b02 = s * (E[3, 5] + E[0, 2])
    b10 = s * (E[4, 3] + E[1, 0])
    b11 = s * (E[4, 4] + E[1, 1])
    b12 = s * (E[4, 5] + E[1, 2])
    b20 = s * (E[5, 3] + E[2, 0])
    b21 = s * (E[5, 4] + E[2, 1])
    b22 = s * (E[5, 5] + E[2, 2])
    c00 = E[3, 3] * E[0, 0] + E[3, 4] * E[1, 0] + E[3, 5] * E[2, 0] + s * E[3, 0]
    c01 = E[3, 3] * E[0, 1] + E[3, 4] * E[1, 1] + E[3, 5] * E[2, 1] + s * E[3, 1]
    c02 = E[3, 3] * E[0, 2] + E[3, 4] * E[1, 2] + E[3, 5] * E[2, 2] + s * E[3, 2]
    c10 = E[4, 3] * E[0, 0] + E[4, 4] * E[1, 0] + E[4, 5] * E[2, 0] + s * E[4, 0]
    c11 = E[4, 3] * E[0, 1] + E[4, 4] * E[1, 1] + E[4, 5] * E[2, 1] + s * E[4, 1]
    c12 = E[4, 3] * E[0, 2] + E[4, 4] * E[1, 2] + E[4, 5] * E[2, 2] + s * E[4, 2]
    c20 = E[5, 3] * E[0, 0] + E[5, 4] * E[1, 0] + E[5, 5] * E[2, 0] + s * E[5, 0]
    c21 = E[5, 3] * E[0, 1] + E[5, 4] * E[1, 1] + E[5, 5] * E[2, 1] + s * E[5, 1]
    c22 = E[5, 3] * E[0, 2] + E[5, 4] * E[1, 2] + E[5, 5] * E[2, 2] + s * E[5, 2]
    # cofactors of the first row: k0 = m11 m22 − m12 m21, k1 = m10 m22 − m12 m20, k2 = ...
    k0 = _minor(c11, b11, 1.0, c12, b12, 0.0, c21, b21, 0.0, c22, b22, 1.0, s)
    k1 = _minor(c10, b10, 0.0, c12, b12, 0.0, c20, b20, 0.0, c22, b22, 1.0, s)
    k2 = _minor(c10, b10, 0.0, c11, b11, 1.0, c20, b20, 0.0, c21, b21, 0.0, s)
    t0 = _q4q2(k0, c00, b00, 1.0)
    t1 = _q4q2(k1, c01, b01, 0.0)
    t2 = _q4q2(k2, c02, b02, 0.0)
    return (
        t0[0] + s * t1[0] + t2[0],
        t0[1] + s * t1[1] + t2[1],
        t0[2] + s * t1[2] + t2[2],
        t0[3] + s * t1[3] + t2[3],
        t0[4] + s * t1[4] + t2[4],
        t0[5] + s * t1[5] + t2[5],
        t0[6] + s * t1[6] + t2[6],
    )


def shifted(p: Poly, sigma: float) -> Poly:
    """
    Coefficients a0..a6 (descending) of q(μ) = p(μ + σ), p ascending (p[6] the leading one).

    Taylor shift by Horner's scheme, unrolled (+ and × by σ only: with |p| and |σ| it is the
    absolute program): pass i = 0..5 adds σ a_{j−1} to a_j for j = 1..6−i, in that order.
    """
    a0, a1, a2, a3, a4, a5, a6 = p[6], p[5], p[4], p[3], p[2], p[1], p[0]
    a1 = a1 + sigma * a0  # pass 0: j = 1..6
    a2 = a2 + sigma * a1
    a3 = a3 + sigma * a2
    a4 = a4 + sigma * a3
    a5 = a5 + sigma * a4
    a6 = a6 + sigma * a5
    a1 = a1 + sigma * a0  # pass 1: j = 1..5
    a2 = a2 + sigma * a1
    a3 = a3 + sigma * a2
    a4 = a4 + sigma * a3
    a5 = a5 + sigma * a4
    a1 = a1 + sigma * a0  # pass 2: j = 1..4
    a2 = a2 + sigma * a1
    a3 = a3 + sigma * a2
    a4 = a4 + sigma * a3
    a1 = a1 + sigma * a0  # pass 3: j = 1..3
    a2 = a2 + sigma * a1
    a3 = a3 + sigma * a2
    a1 = a1 + sigma * a0  # pass 4: j = 1..2
    a2 = a2 + sigma * a1
    a1 = a1 + sigma * a0  # pass 5: j = 1
    return (a0, a1, a2, a3, a4, a5, a6)


def hurwitz(a: Poly, s: float) -> Poly:
    """
    Hurwitz determinants Δ1..Δ5 of the monic sextic a (descending, a[0] = 1).

    Expanded by sympy from the Hurwitz matrix H_ij = a_{2j−i} (1-based; a_k = 0 outside 0..6),
    with every negative term's sign s (s = −1: the determinants; s = +1: their absolute program).
    """
    a1, a2, a3, a4, a5, a6 = a[1], a[2], a[3], a[4], a[5], a[6]
    d2 = a1 * a2 + s * a3
    d3 = s * a1 * a1 * a4 + a1 * a2 * a3 + a1 * a5 + s * a3 * a3
    d4 = (
        a1 * a1 * a2 * a6
        + s * a1 * a1 * a4 * a4
        + s * a1 * a2 * a2 * a5
        + a1 * a2 * a3 * a4
        + s * a1 * a3 * a6
        + 2.0 * a1 * a4 * a5
        + a2 * a3 * a5
        + s * a3 * a3 * a4
        + s * a5 * a5
    )
    d5 = (
        s * a1 * a1 * a1 * a6 * a6
        + 2.0 * a1 * a1 * a2 * a5 * a6
        + a1 * a1 * a3 * a4 * a6
        + s * a1 * a1 * a4 * a4 * a5
        + s * a1 * a2 * a2 * a5 * a5
        + s * a1 * a2 * a3 * a3 * a6
        + a1 * a2 * a3 * a4 * a5
        + s * 3.0 * a1 * a3 * a5 * a6
        + 2.0 * a1 * a4 * a5 * a5
        + a2 * a3 * a5 * a5
        + a3 * a3 * a3 * a6
        + s * a3 * a3 * a4 * a5
        + s * a5 * a5 * a5
    )
    return (a1, d2, d3, d4, d5)


def _radius(lo: V, hi: V) -> V:
    """Return the bound (module docstring) from the absolute runs lo = P̃(|x|), hi = P̃(|x|+r)."""
    return ((hi - lo) + 4.0 * GAMMA * hi) * INFLATE + TINY


def _radii(lo: Poly, hi: Poly) -> Poly:
    """``_radius`` of 7 coefficients."""
    return (
        _radius(lo[0], hi[0]),
        _radius(lo[1], hi[1]),
        _radius(lo[2], hi[2]),
        _radius(lo[3], hi[3]),
        _radius(lo[4], hi[4]),
        _radius(lo[5], hi[5]),
        _radius(lo[6], hi[6]),
    )


def _abs_plus(x: Poly, r: Poly) -> Poly:
    """(|x_k| + r_k) of 7 coefficients; r = 0: the absolute values."""
    return (
        abs(x[0]) + r[0],
        abs(x[1]) + r[1],
        abs(x[2]) + r[2],
        abs(x[3]) + r[3],
        abs(x[4]) + r[4],
        abs(x[5]) + r[5],
        abs(x[6]) + r[6],
    )


_ZERO7 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def _bounds(p: Poly, p_lo: Poly, p_hi: Poly) -> tuple[Poly, Poly]:
    """
    Return (|p|, |p| + r_p): the inputs of the shift's absolute runs, r_p p's radii.

    p, p_lo, p_hi: the three runs of ``charpoly`` (signed, |A|, |A| + F).  The same for both
    shifts: ``codes`` computes them once.
    """
    return _abs_plus(p, _ZERO7), _abs_plus(p, _radii(p_lo, p_hi))


def intervals(p: Poly, p_lo: Poly, p_hi: Poly, sigma: float) -> tuple[Poly, Poly, Poly, Poly, V]:
    """
    Return (q, r_q, Δ, r_Δ, in range) for q(μ) = p(μ + σ).

    Its coefficients (descending) and Hurwitz determinants Δ1..Δ5, each with its radius.
    p, p_lo, p_hi: the three runs of ``charpoly`` (signed, |A|, |A| + F).
    """
    m, h = _bounds(p, p_lo, p_hi)
    return _intervals(p, m, h, sigma)


def _intervals(p: Poly, m: Poly, h: Poly, sigma: float) -> tuple[Poly, Poly, Poly, Poly, V]:
    """``intervals`` from p and its absolute bounds (m, h) = ``_bounds``."""
    q = shifted(p, sigma)
    rq = _radii(shifted(m, abs(sigma)), shifted(h, abs(sigma)))
    q, rq, ok = _coefs(q, rq)
    d = hurwitz(q, -1.0)
    d_lo = hurwitz(_abs_plus(q, _ZERO7), 1.0)
    d_hi = hurwitz(_abs_plus(q, rq), 1.0)
    rd = (
        _radius(d_lo[0], d_hi[0]),
        _radius(d_lo[1], d_hi[1]),
        _radius(d_lo[2], d_hi[2]),
        _radius(d_lo[3], d_hi[3]),
        _radius(d_lo[4], d_hi[4]),
    )
    return q, rq, d, rd, ok


def _side(p: Poly, m: Poly, h: Poly, sigma: float) -> tuple[V, V]:
    """
    (certainly Hurwitz, certainly a root in Re μ > 0) for q(μ) = p(μ + σ).

    p the polynomial, (m, h) its absolute bounds (``_bounds``).
    """
    q, rq, d, rd, ok = _intervals(p, m, h, sigma)
    inside = (q[0] - rq[0] > 0.0) & (q[6] - rq[6] > 0.0)
    outside = (q[0] + rq[0] < 0.0) | (q[6] + rq[6] < 0.0)
    for k in range(1, 6):
        inside = inside & (q[k] - rq[k] > 0.0) & (d[k - 1] - rd[k - 1] > 0.0)
        outside = outside | (q[k] + rq[k] < 0.0) | (d[k - 1] + rd[k - 1] < 0.0)
    return inside & ok, outside & ok


def codes(E: Any, E_abs: Any, E_hi: Any, tol: float) -> V:
    """
    Return the verdict (``verdicts``' numbers: 0 stable, 1 marginal, 2 unstable, 3 undecided).

    From the entries E = A', E_abs = |A'|, E_hi = |A'| + F' brought into range (``entry``; the
    caller makes a row with an entry out of range undecided), 0 ≤ tol ≤ 1.
    """
    p = charpoly(E, -1.0)
    m, h = _bounds(p, charpoly(E_abs, 1.0), charpoly(E_hi, 1.0))
    below_in, below_out = _side(p, m, h, -tol)  # max Re λ < −tol | > −tol
    above_in, above_out = _side(p, m, h, tol)  # max Re λ < tol | > tol
    stable = 1 * below_in
    marginal = 1 * (below_out & above_in)
    unstable = 1 * above_out
    one = (stable + marginal + unstable) == 1  # exclusive (always, with valid bounds)
    return one * (marginal + 2 * unstable) + (1 - one) * 3


def check_tol(tol: float) -> float:
    """Return tol as a float; ValueError unless 0 ≤ tol ≤ 1 (the shift must not grow terms)."""
    t = float(tol)
    if not 0.0 <= t <= 1.0:
        raise ValueError(f'tol {tol!r}: the certified verdicts need 0 <= tol <= 1 (units of w0)')
    return t


def certified_codes(A: ArrayLike, F: ArrayLike | None = None, tol: float = 1e-9) -> np.ndarray:
    """
    Verdict codes (n,) int8 of a stack of state matrices A/ω0 (n, 6, 6), the numpy path.

    F (n, 6, 6) or None: an element-wise bound on the error of A's entries.  A row whose upper
    right block is not exactly the identity, or whose F there is not 0, is undecided (the
    determinant identity needs it); so is one with an entry out of range (module docstring).
    """
    t = check_tol(tol)
    A = np.asarray(A, dtype=float)
    if A.shape[0] == 0:
        return np.empty(0, dtype=np.int8)
    Fm = np.zeros_like(A) if F is None else np.broadcast_to(np.asarray(F, dtype=float), A.shape)
    return column_codes(A.transpose(1, 2, 0), Fm.transpose(1, 2, 0), t)


def column_codes(E: np.ndarray, F: np.ndarray, tol: float) -> np.ndarray:
    """``certified_codes`` of columns E, F (6, 6, n); tol checked (``check_tol``)."""
    with np.errstate(all='ignore'):
        E2, Ea, Eh, ok = entry(E, F)
        out = np.asarray(codes(E2, Ea, Eh, tol)).astype(np.int8)
    ident = (E[:3, 3:] == np.eye(3)[:, :, None]).all(axis=(0, 1)) & (F[:3, 3:] == 0).all(
        axis=(0, 1)
    )
    out[~(ok.all(axis=(0, 1)) & ident)] = CODE_UNDECIDED
    return out


__all__ = [
    'certified_codes',
    'charpoly',
    'check_tol',
    'codes',
    'column_codes',
    'entry',
    'hurwitz',
    'intervals',
    'shifted',
]
