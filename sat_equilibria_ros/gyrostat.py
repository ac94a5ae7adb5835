"""Gyrostat satellite (rotor momentum k, body axes) at rest in a rotating frame: circular orbit
or a libration point of two primaries (seed 001, Rubanovsky; seed 000 for the orbit).

Physics (see ``libration.py`` for the frame and the tidal tensor H).  The attitude potential
is V(R) = ω0² [(3/2) tr(H R J Rᵀ) − ½ yᵀJy] − ω0 k·y ((1.5)–(1.7) of seed 001 in SI units,
W = ω0² q · W2 in the reduced form), and modulo constants

    V = q ω0² · ½ Σ_s (3 h A_s α_s² − A_s γ_s² − 2 k'_s γ_s),     k' = k/(q ω0),

α = the tidal axis U in body axes (the x axis at L1–L3, β' at L4/L5, Z on a circular
orbit), γ = y = the frame's rotation axis in body axes; (q, h) = (1, 1) circular,
(1, h°_α) collinear ((2.1) of seed 001), (κ1, κ) triangular ((4.4), (4.5)).  Its
stationarity, with a constant body torque T as well, is Euler's equation at ω = ω0 y:

    q ω0² (y × Jy − 3h α × Jα) + ω0 y × k = T.                          (*)

Contents
--------
* inverse problem (2.4)–(2.9), (4.8) and the families (2.10), (2.11), (4.9), (4.10):
  ``inverse_problem``, ``family_2_10``, ``family_2_11``, ``libration_inverse`` (JSON-friendly);
* sufficient stability conditions (3.1)–(3.6): ``sufficient_conditions`` (from the second
  variation (3.1) on (3.2)), ``conditions_2_10``, ``conditions_2_11``;
* centre-of-mass offset (1.10), (2.13) and the triangular counterpart: ``com_offset``;
* the DIRECT problem (not in the seeds): every equilibrium for given k (and T) —
  ``solve_gyrostat`` (parameter homotopy from the core solver's 24 equilibria, below; for
  |κ| ≥ ASYMPTOTIC_KAPPA a direct real-completeness certificate, ``_real_certificate``);
* dynamics: ``gyrostat_rhs``, ``gyrostat_linearize``, ``assess_gyrostat``.

Units at the interfaces: kg·m², N·m·s (rotor momentum), N·m, rad/s; ν0 in kg·m² (for L4/L5
in the reduced units of (4.4), i.e. of κ1⁻¹ W2°).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .attitude import quaternions_xyzw
from .environment import CircularOrbit, check_mean_motion
from .errors import InputError
from .libration import (MU_EARTH_MOON, SEED_FROM_FRAME, TidalEnvironment, gradient_w2, hessian_w1,
                        libration_point, point_position)
from .model import Spacecraft
from .solve.result import EquilibriumSet, Status
from .solve.spectral import solve_spectral
from .stability import DEFAULT_TOL, DampingModel, Verdict

# =========================================================================== direct problem
#
# Parameter homotopy for (*) in principal axes.  Unknowns w = (y, z) ∈ C⁶ (z = α, the tidal
# axis).  Dimensionless system (Â = A/s, κ = k/(q ω0 s), τ = T/(q ω0² s)):
#
#     F_i = d_i (y_j y_k − 3h z_j z_k) + y_j κ_k − y_k κ_j − τ_i   (i, j, k) cyclic,
#           d = (Â3 − Â2, Â1 − Â3, Â2 − Â1);   F_4 = y·y − 1, F_5 = z·z − 1, F_6 = y·z.
#
# msolve (test/test_gyrostat.py) gives 24 complex solutions counted with multiplicity at
# generic (A, h, κ, τ) — κ = 0 included, where this is (2.1)+(2.2) of seed 000.  The start
# system is the core problem at a fixed generic point whose 24 solutions are all real
# (``solve_spectral``); every target is reached along the complex arc
#
#     P(t) = P0 + s(t)(P1 − P0),   s(t) = γ t / (1 + (γ − 1) t),   t ∈ [0, 1]
#
# with a fixed random complex γ (the gamma trick): the arc misses the discriminant of the
# family with probability one, so the paths stay nonsingular on [0, 1) and their finite
# endpoints include every isolated solution of the target.  Completeness certificate: the
# number of isolated solutions of any member of the family is at most the generic number
# 24, so 24 distinct nonsingular zeros are all of them; each endpoint is certified to be
# within 2β of a distinct nonsingular zero by Smale's α-theory (below), so the certificate
# does not depend on how well the paths were tracked.  The parameters are
# (A, h, κ, τ) with e = 3 h d formed from them: the segment must stay in this family (with
# e free the generic count is 40).  Tracking: RK4 predictor on dw/dt = −F_w⁻¹ F_t, three
# Newton corrections with a contraction test down to the rounding floor of F (estimated
# per path as |J⁻¹ r|, r = a few ulps of F's terms: it reaches ~1e-10 relative at
# |κ| ~ 1e3 because of the ~|κ|² conditioning there), per-path adaptive steps, vectorized.

_J = np.array([1, 2, 0])
_K = np.array([2, 0, 1])

#: Generic start point (principal moments, h, torque as seed-000 (a, b, c)): 24 real roots.
_START_MOMENTS = np.array([0.9137, 1.2461, 0.8402])
_START_ABC = (0.1173, -0.0821, 0.0637)
_GAMMAS = tuple(complex(math.cos(t), math.sin(t)) for t in (2.113, -1.271, 0.731, -2.437, 1.509, -0.389))
GENERIC_COUNT = 24


def _d(A):
    return A[..., [2, 0, 1]] - A[..., [1, 2, 0]]


@dataclass
class _Params:
    """Parameters along the arc for a stack of paths: each (m, 3) or (m,) complex."""

    d: np.ndarray
    e: np.ndarray
    kap: np.ndarray
    tau: np.ndarray


class _Segment:
    def __init__(self, P0: tuple, P1: tuple, gamma: complex):
        self.A0, self.h0, self.k0, self.t0 = (np.asarray(x, dtype=complex) for x in P0)
        A1, h1, k1, t1 = (np.asarray(x, dtype=complex) for x in P1)
        self.dA, self.dh, self.dk, self.dt = A1 - self.A0, h1 - self.h0, k1 - self.k0, t1 - self.t0
        self.gamma = gamma

    def s(self, t):
        g = self.gamma
        return g * t / (1.0 + (g - 1.0) * t), g / (1.0 + (g - 1.0) * t) ** 2

    def params(self, t) -> tuple[_Params, _Params]:
        """Parameters and their t-derivatives at times t (m,)."""
        s, ds = self.s(np.asarray(t, dtype=float))
        s, ds = s[:, None], ds[:, None]
        A = self.A0 + s * self.dA
        h = self.h0 + s[:, 0] * self.dh
        d = _d(A)
        dd = ds * _d(self.dA)[None, :]
        e = 3.0 * h[:, None] * d
        de = 3.0 * (ds[:, 0, None] * self.dh * d + h[:, None] * dd)
        kap = self.k0 + s * self.dk
        tau = self.t0 + s * self.dt
        return _Params(d, e, kap, tau), _Params(dd, de, ds * self.dk, ds * self.dt)


def _residual(w, P: _Params):
    y, z = w[:, :3], w[:, 3:]
    F = np.empty(w.shape, dtype=w.dtype)
    F[:, :3] = (P.d * y[:, _J] * y[:, _K] - P.e * z[:, _J] * z[:, _K]
                + y[:, _J] * P.kap[:, _K] - y[:, _K] * P.kap[:, _J] - P.tau)
    F[:, 3] = np.sum(y * y, axis=1) - 1.0
    F[:, 4] = np.sum(z * z, axis=1) - 1.0
    F[:, 5] = np.sum(y * z, axis=1)
    return F


def _residual_t(w, dP: _Params):
    """∂F/∂t at fixed w (the constraints do not depend on t)."""
    y, z = w[:, :3], w[:, 3:]
    Ft = np.zeros(w.shape, dtype=complex)
    Ft[:, :3] = (dP.d * y[:, _J] * y[:, _K] - dP.e * z[:, _J] * z[:, _K]
                 + y[:, _J] * dP.kap[:, _K] - y[:, _K] * dP.kap[:, _J] - dP.tau)
    return Ft


#: Relative size of the rounding noise of F, and fixed unit phases for its direction.
_EPS_NOISE = 8.0 * np.finfo(float).eps
_NOISE_PHASES = np.exp(1j * np.array([0.3, 2.9, -1.7, 1.1, -2.6, 0.7]))


def _term_size(w, P: _Params):
    """Per equation, the sum of the moduli of the terms of F (its rounding-error scale)."""
    y, z = np.abs(w[:, :3]), np.abs(w[:, 3:])
    ak, at = np.abs(P.kap), np.abs(P.tau)
    S = np.empty(w.shape)
    S[:, :3] = (np.abs(P.d) * y[:, _J] * y[:, _K] + np.abs(P.e) * z[:, _J] * z[:, _K]
                + y[:, _J] * ak[:, _K] + y[:, _K] * ak[:, _J] + at)
    S[:, 3] = np.sum(y * y, axis=1) + 1.0
    S[:, 4] = np.sum(z * z, axis=1) + 1.0
    S[:, 5] = np.sum(y * z, axis=1)
    return S


def _jacobian(w, P: _Params):
    m = w.shape[0]
    y, z = w[:, :3], w[:, 3:]
    Jm = np.zeros((m, 6, 6), dtype=w.dtype)
    r = np.arange(3)
    Jm[:, r, _J] = P.d * y[:, _K] + P.kap[:, _K]
    Jm[:, r, _K] = P.d * y[:, _J] - P.kap[:, _J]
    Jm[:, r, 3 + _J] = -P.e * z[:, _K]
    Jm[:, r, 3 + _K] = -P.e * z[:, _J]
    Jm[:, 3, :3] = 2.0 * y
    Jm[:, 4, 3:] = 2.0 * z
    Jm[:, 5, :3] = z
    Jm[:, 5, 3:] = y
    return Jm


def _velocity(seg: _Segment, w, t):
    P, dP = seg.params(t)
    return -np.linalg.solve(_jacobian(w, P), _residual_t(w, dP)[..., None])[..., 0]


def _norm(v):
    return np.max(np.abs(v), axis=-1)


@dataclass
class _TrackResult:
    w: np.ndarray        # (m, 6) endpoints (complex)
    reached: np.ndarray  # (m,) bool: tracked to t = 1
    diverged: np.ndarray  # (m,) bool: left every bounded set (solution at infinity)
    t: np.ndarray        # (m,) last accepted t
    steps: int


def _track(seg: _Segment, w0: np.ndarray, *, max_iter: int = 2000, dt0: float = 0.05,
          dt_max: float = 0.2, dt_min: float = 1e-9, big: float = 1e7) -> _TrackResult:
    m = w0.shape[0]
    w = w0.astype(complex).copy()
    t = np.zeros(m)
    dt = np.full(m, dt0)
    active = np.ones(m, bool)
    diverged = np.zeros(m, bool)
    it = 0
    while active.any() and it < max_iter:
        it += 1
        idx = np.flatnonzero(active)
        wi, ti = w[idx], t[idx]
        h = np.minimum(dt[idx], 1.0 - ti)
        hc = h[:, None]
        try:
            k1 = _velocity(seg, wi, ti)
            k2 = _velocity(seg, wi + 0.5 * hc * k1, ti + 0.5 * h)
            k3 = _velocity(seg, wi + 0.5 * hc * k2, ti + 0.5 * h)
            k4 = _velocity(seg, wi + hc * k3, ti + h)
        except np.linalg.LinAlgError:
            k1 = k2 = k3 = k4 = np.full_like(wi, np.nan)
        wp = wi + hc / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        tn = ti + h
        P, _ = seg.params(tn)
        scale = 1.0 + _norm(wp)
        ok = np.all(np.isfinite(wp), axis=1)
        first = None
        last = None
        floor = np.zeros(len(idx))
        for n in range(3):
            wq = np.where(ok[:, None], wp, 0)
            Jm = _jacobian(wq, P)
            F = _residual(wq, P)
            if n == 0:
                # rounding noise of F (a few ulps of its largest terms, fixed pseudo-random
                # phases) mapped through J⁻¹: the level below which Newton cannot converge
                rhs = np.stack([F, _NOISE_PHASES * _EPS_NOISE * _term_size(wq, P)], axis=-1)
            else:
                rhs = F[..., None]
            try:
                sol = np.linalg.solve(Jm, rhs)
            except np.linalg.LinAlgError:
                sol = np.stack([np.linalg.lstsq(Jm[i], rhs[i], rcond=None)[0] for i in range(len(F))])
            delta = sol[..., 0]
            if n == 0:
                floor = _norm(sol[..., 1]) / scale
                floor = np.where(np.isfinite(floor), floor, np.inf)
            wp = wp - delta
            nd = _norm(delta) / scale
            nd = np.where(np.isfinite(nd), nd, np.inf)
            if n == 0:
                first = nd
            else:
                ok &= nd <= 0.5 * last + 1e-13 + floor  # contraction (down to the noise floor)
            last = nd
        ok &= (first < 1e-3) & (last < np.maximum(1e-10, floor)) & (floor < 1e-6)
        # accept / reject
        acc = idx[ok]
        w[acc] = wp[ok]
        t[acc] = tn[ok]
        dt[acc] = np.minimum(dt[acc] * 1.8, dt_max)
        rej = idx[~ok]
        dt[rej] *= 0.4
        done = t >= 1.0
        div = _norm(w) > big
        diverged |= div & active
        active &= ~done & ~div & (dt >= dt_min)
    reached = t >= 1.0
    return _TrackResult(w, reached, diverged, t, it)


# --------------------------------------------------------------------------- endpoint certificate
#
# Smale's α-theory (Blum, Cucker, Shub, Smale, "Complexity and Real Computation", ch. 8;
# Hauenstein & Sottile, alphaCertified, ACM TOMS 38 (2012)).  For x ∈ C⁶ let
#
#     β(x) = ‖Df(x)⁻¹ f(x)‖,   γ(x) = sup_k≥2 ‖Df(x)⁻¹ Dᵏf(x)/k!‖^(1/(k−1)),   α = βγ.
#
# If α < α0 = (13 − 3√17)/4 ≈ 0.1577, Newton's method from x converges quadratically to a
# NONSINGULAR zero ζ with ‖x − ζ‖ ≤ 2β.  f is quadratic, so only k = 2 enters and, with
# M the 6x36 matrix of the (constant) Hessians H_i of f_i as rows,
#
#     ‖Df⁻¹ D²f/2‖ = sup_‖a‖=1 ½ ‖Σ_i (aᴴDf⁻¹)_i H_i‖₂ ≤ ½ ‖Df⁻¹ M‖₂      (Frobenius ≥ spectral).
#
# Two certified points x, x' have distinct zeros if ‖x − x'‖ > 2β + 2β'; the zero of x is
# not real if ‖x − x̄‖ > 4β (else ζ and ζ̄ would both lie within 2β of x), and it is real if
# α < 0.03 and ‖x − x̄‖ < 1/(20γ) (Hauenstein–Sottile: x̄ then converges to the
# same zero, which is therefore its own conjugate).  f(x) is evaluated in extended precision
# (long double) and a bound on its rounding error is added to β.  24 certified, pairwise
# distinct zeros are every isolated solution (no member of the family has more than the
# generic 24), independently of how the paths were tracked.

#: α below which an endpoint is a certified approximate zero: (13 − 3√17)/4.
ALPHA0 = (13.0 - 3.0 * math.sqrt(17.0)) / 4.0
#: α below which the realness test applies (Hauenstein–Sottile).
ALPHA_REAL = 0.03
_LD = np.clongdouble
_EPS_LD = float(np.finfo(np.longdouble).eps)


def _params_ld(A, h, kap, tau) -> _Params:
    """Target parameters in long double (the same floats A, h, κ, τ, rounded less)."""
    A = np.asarray(A, dtype=np.longdouble)[None, :]
    d = _d(A)
    e = 3 * np.longdouble(h) * d
    return _Params(d.astype(_LD), e.astype(_LD), np.asarray(kap, dtype=np.longdouble)[None, :].astype(_LD),
                   np.asarray(tau, dtype=np.longdouble)[None, :].astype(_LD))


def _hessian_rows(P: _Params) -> np.ndarray:
    """M (6, 36): row i = vec of the Hessian of f_i (constant: f is quadratic)."""
    H = np.zeros((6, 6, 6), dtype=complex)
    for i in range(3):
        j, k = _J[i], _K[i]
        H[i, j, k] = H[i, k, j] = P.d[0, i]
        H[i, 3 + j, 3 + k] = H[i, 3 + k, 3 + j] = -P.e[0, i]
    r = np.arange(3)
    H[3, r, r] = 2.0
    H[4, 3 + r, 3 + r] = 2.0
    H[5, r, 3 + r] = H[5, 3 + r, r] = 1.0
    return H.reshape(6, 36)


def _refine(w, Pt: _Params, Pl: _Params, iters: int = 4):
    """Newton with the residual in long double (iterative refinement): returns long double
    points, accurate to about cond·eps_ld instead of cond·eps."""
    x = np.asarray(w).astype(_LD)
    for _ in range(iters):
        Jm = _jacobian(x.astype(complex), _rep(Pt, len(x)))
        F = _residual(x, _rep(Pl, len(x))).astype(complex)
        try:
            delta = np.linalg.solve(Jm, F[..., None])[..., 0]
        except np.linalg.LinAlgError:
            delta = np.stack([np.linalg.lstsq(Jm[i], F[i], rcond=None)[0] for i in range(len(F))])
        x = x - delta.astype(_LD)
    return x


def _rep(P: _Params, m: int) -> _Params:
    return _Params(*(np.repeat(v, m, axis=0) for v in (P.d, P.e, P.kap, P.tau)))


def _alpha(x, Pt: _Params, Pl: _Params):
    """(α, β, γ) per point x (long double (m, 6)) for the target system, β with the rounding
    bound of the extended-precision residual added."""
    m = len(x)
    xd = x.astype(complex)
    Jm = _jacobian(xd, _rep(Pt, m))
    F = _residual(x, _rep(Pl, m)).astype(complex)
    err = 4.0 * _EPS_LD * _term_size(xd, _rep(Pt, m))     # |fl(F) − F| bound (a few ulps)
    try:
        Jinv = np.linalg.inv(Jm)
    except np.linalg.LinAlgError:
        inf = np.full(m, np.inf)
        return inf, inf, inf
    beta = np.linalg.norm((Jinv @ F[..., None])[..., 0], axis=1)
    beta = beta + np.linalg.norm(Jinv, ord=2, axis=(1, 2)) * np.linalg.norm(err, axis=1)
    gamma = 0.5 * np.linalg.norm(Jinv @ _hessian_rows(Pt), ord=2, axis=(1, 2))
    alpha = beta * gamma
    bad = ~np.isfinite(alpha)
    return np.where(bad, np.inf, alpha), np.where(bad, np.inf, beta), np.where(bad, np.inf, gamma)


def _params_at(A, h, kap, tau) -> _Params:
    A = np.asarray(A)[None, :]
    d = _d(A)
    return _Params(d, 3.0 * float(h) * d, np.asarray(kap)[None, :], np.asarray(tau)[None, :])


#: |Im w| below which a homotopy endpoint is real (after Newton polishing).
REAL_TOL = 1e-8
#: Smallest singular value of the 6x6 Jacobian below which an equilibrium is degenerate.
SINGULAR_TOL = 1e-7
#: Real equilibria closer than this (max-abs on y, z) are merged (a fold: flagged degenerate).
MERGE_TOL = 1e-6

_START_CACHE: dict = {}


def _start_system():
    """(P0, w0): the fixed start point and its 24 real solutions (core solver, seed 000)."""
    if not _START_CACHE:
        A0 = _START_MOMENTS
        a, b, c = _START_ABC
        dcm = solve_spectral(a, b, c)[0]
        assert len(dcm) == GENERIC_COUNT
        tau0 = _d(A0) * np.array([a, b, c])
        _START_CACHE["P0"] = (A0, 1.0, np.zeros(3), tau0)
        _START_CACHE["w0"] = np.concatenate([dcm[:, 1], dcm[:, 2]], axis=1)
    return _START_CACHE["P0"], _START_CACHE["w0"]


@dataclass(frozen=True)
class HomotopyReport:
    """How the paths ended: ``finite`` = distinct finite endpoints pooled over the γ tried,
    ``diverged`` went to infinity in the last run (a non-generic target), ``failed`` neither
    (then the next γ is tried and the endpoints pooled).  ``distinct`` = distinct finite
    complex endpoints; ``certified`` = 24 pairwise distinct endpoints, each an α-certified
    approximate zero (α < ALPHA0: a nonsingular zero within 2β) whose zero is certified
    real or non-real (then no isolated solution can be missing, whatever the tracking did).
    ``alpha_certified`` = how many endpoints pass the α test, ``alpha_max`` the largest α,
    ``real_certified`` how many zeros are certified real.  ``steps`` = predictor–corrector
    iterations in all runs.  ``real_complete`` = the returned real equilibria are provably
    all of them (implied by ``certified``; for |κ| ≥ ASYMPTOTIC_KAPPA proved directly by the
    exclusion + Kantorovich certificate, ``method = "asymptotic"``, without the complex
    solutions: then ``certified`` is False and the counts refer to the real solutions)."""

    finite: int
    diverged: int
    failed: int
    distinct: int
    certified: bool
    gamma_index: int
    steps: int
    alpha_certified: int = 0
    alpha_max: float = math.nan
    real_certified: int = 0
    real_complete: bool = False
    method: str = "homotopy"


def solve_reduced(moments, h: float, kappa, tau) -> tuple[np.ndarray, np.ndarray, np.ndarray, HomotopyReport]:
    """All real (y, α) of (*) in principal axes for dimensionless κ = k/(q ω0 s), τ = T/(q ω0² s)
    with moments Â = A/s (any common scale s).  Returns (y (n,3), alpha (n,3), degenerate (n,),
    report).

    Large |κ| (rotor momentum ≫ ω0 × inertia): 16 of the 24 complex solutions grow like |κ|
    (8 with y ≈ |κ| u, u·u = 0, z = O(1); 8 with y ≈ ±i z ≈ |κ| u/(1 + 3h)), where the
    Jacobian has condition ~|κ|²; the corrector accepts Newton down to its rounding floor
    (``_track``), the endpoints are refined with a long-double residual and certified by
    α-theory.  Measured: certified up to |κ| ≈ 5e3–1e4 (0.2 s at 1e3, 0.6–3 s at 1e4).
    For |κ| ≥ ASYMPTOTIC_KAPPA (and whenever the homotopy is not certified) the real
    equilibria are instead found by 8 Newton solves from their large-|κ| limits and proved
    complete by ``_real_certificate`` (``report.real_complete``, ``method = "asymptotic"``;
    ~1–2 ms, valid from |κ| ~ 1e3 to beyond 1e9; ``certified`` is then False because the
    16 large complex solutions are not computed).
    """
    A1 = np.asarray(moments, dtype=float).reshape(3)
    kap = np.asarray(kappa, dtype=float).reshape(3)
    tau = np.asarray(tau, dtype=float).reshape(3)
    if np.linalg.norm(kap) >= ASYMPTOTIC_KAPPA:
        out = _solve_asymptotic(A1, float(h), kap, tau)
        if out is not None:
            return out
    P0, w0 = _start_system()
    P1 = (A1, float(h), kap, tau)
    Pt = _params_at(A1, h, kap, tau)
    Pl = _params_ld(A1, h, kap, tau)
    # Track with γ1; if paths fail (or two paths of one run end at the same certified
    # nonsingular zero: a path jump), track again with the next γ and pool the endpoints
    # (every run's endpoints are solutions of the same target; the union is what counts).
    pooled = np.empty((0, 6), _LD)
    failed = diverged = steps = 0
    gi = 0
    for gi, g in enumerate(_GAMMAS):
        res = _track(_Segment(P0, P1, g), w0)
        steps += res.steps
        failed = int((~res.reached & ~res.diverged).sum())
        diverged = int(res.diverged.sum())
        wr = res.w[res.reached]
        jumped = 0
        if len(wr):
            xr = _refine(wr, Pt, Pl)
            ar = _alpha(xr, Pt, Pl)[0]
            jumped = len(xr[ar < ALPHA0]) - len(_distinct(xr[ar < ALPHA0], relative=True))
            pooled = np.concatenate([pooled, xr])
            pooled = pooled[_distinct(pooled, relative=True)]
        if (failed == 0 and jumped == 0) or len(pooled) >= GENERIC_COUNT:
            break
    x = pooled
    w = x.astype(complex)
    # certificate: α-theory at every distinct endpoint (see above)
    alpha, beta, gam = _alpha(x, Pt, Pl) if len(x) else (np.empty(0),) * 3
    ok = alpha < ALPHA0
    sep = np.linalg.norm(w[:, None, :] - w[None, :, :], axis=2) if len(w) else np.empty((0, 0))
    sep_ok = bool(np.all((sep > 2.0 * (beta[:, None] + beta[None, :])) | np.eye(len(w), dtype=bool)))
    conj = np.linalg.norm(w - w.conj(), axis=1) if len(w) else np.empty(0)
    is_real = (alpha < ALPHA_REAL) & (conj < 1.0 / (20.0 * gam))
    not_real = ok & (conj > 4.0 * beta)
    n_cert = int(ok.sum())
    certified = bool(len(w) == GENERIC_COUNT and n_cert == GENERIC_COUNT and sep_ok and np.all(is_real | not_real))
    if not certified and np.linalg.norm(kap) > 0:
        # the homotopy did not close: the real certificate may still prove the real set
        out = _solve_asymptotic(A1, float(h), kap, tau)
        if out is not None:
            return out
    sv = np.linalg.svd(_jacobian(w, _rep(Pt, len(w))), compute_uv=False)[:, -1] if len(w) else np.empty(0)
    report = HomotopyReport(len(w), diverged, failed, len(w), certified, gi, steps, n_cert,
                            float(alpha.max()) if len(w) else math.nan, int(is_real.sum()), certified)
    # real solutions: polish in real arithmetic, merge coincident ones
    real = np.abs(w.imag).max(axis=1) <= REAL_TOL * (1.0 + np.abs(w).max(axis=1)) if len(w) else np.zeros(0, bool)
    real = (real | is_real) & ~not_real
    wr = w[real].real
    svr = sv[real]
    out, deg = [], []
    for i in range(len(wr)):
        x = _polish_real(wr[i], Pt)
        dup = [j for j, o in enumerate(out) if np.abs(o - x).max() <= MERGE_TOL]
        if dup:
            deg[dup[0]] = True
            continue
        out.append(x)
        deg.append(bool(svr[i] <= SINGULAR_TOL))
    if not out:
        return np.empty((0, 3)), np.empty((0, 3)), np.empty(0, bool), report
    out = np.array(out)
    return out[:, :3], out[:, 3:], np.array(deg, bool), report


def _solve_asymptotic(A, h: float, kap, tau):
    """Large |κ|: the real equilibria and their completeness proof (``_real_certificate``),
    or None if the certificate does not close (then the homotopy is used)."""
    x, ok = _real_certificate(A, h, kap, tau)
    if not ok:
        return None
    m = len(x)
    if m:
        Pt, Pl = _params_at(A, h, kap, tau), _params_ld(A, h, kap, tau)
        alpha = _alpha(x.astype(_LD), Pt, Pl)[0]
        y, z = x[:, :3], x[:, 3:]
        y = y / np.linalg.norm(y, axis=1, keepdims=True)
        z = z - np.sum(z * y, axis=1, keepdims=True) * y
        z = z / np.linalg.norm(z, axis=1, keepdims=True)
    else:
        alpha, y, z = np.empty(0), np.empty((0, 3)), np.empty((0, 3))
    report = HomotopyReport(m, 0, 0, m, False, -1, 0, int(np.sum(alpha < ALPHA0)),
                            float(alpha.max()) if m else math.nan, m, True, "asymptotic")
    return y, z, np.zeros(m, bool), report


def _distinct(w: np.ndarray, relative: bool = False) -> list[int]:
    """Indices of the first of each group of points closer than MERGE_TOL (max-abs; times
    1 + |w| if ``relative``: the complex endpoints grow like |κ|)."""
    keep: list[int] = []
    mag = np.abs(w).max(axis=1) if len(w) else np.empty(0)
    for i in range(len(w)):
        tol = MERGE_TOL * (1.0 + float(mag[i])) if relative else MERGE_TOL
        if all(np.abs(w[i] - w[j]).max() > tol for j in keep):
            keep.append(i)
    return keep


def _polish_real(x: np.ndarray, Pt: _Params) -> np.ndarray:
    x = x.copy()
    for _ in range(4):
        Jm = _jacobian(x[None], Pt)[0].real
        F = _residual(x[None], Pt)[0].real
        step = np.linalg.lstsq(Jm, F, rcond=None)[0]
        x -= step
        if np.abs(step).max() < 1e-16:
            break
    y, z = x[:3], x[3:]
    y = y / np.linalg.norm(y)
    z = z - (z @ y) * y
    return np.concatenate([y, z / np.linalg.norm(z)])


# --------------------------------------------------------------------------- large |κ|: real certificate
#
# Above ~1e4 the 16 large complex solutions (condition ~|κ|²) defeat double-precision
# tracking, but the REAL equilibria stay well conditioned, and for them completeness has a
# direct proof that needs no homotopy.  Let K = |κ|, n = κ/K, a = (max Â − min Â)/2, and let
# (y, z) be any real solution.
#
# (E1) |y × Ây| ≤ |(Â − c)y| ≤ a for unit y (c = the mid-range), likewise for z, so (*) gives
#      |y × n| ≤ δ := (a(1 + 3|h|) + |τ|)/K, hence |y − s n| ≤ δ_y := √2 δ, s = sign(y·n).
# (E2) y·F ≡ −y·(3h z × Âz + τ) exactly, so g(y, z) := 3h y·(z × Âz) + y·τ = 0.  With ẑ the
#      normalized projection of z on n⊥ (|z·n| = |z·(n − s y)| ≤ δ_y, |z − ẑ| ≤ δ_z :=
#      δ_y √(1 + δ_y²)) and z × Âz − ẑ × Âẑ = (z − ẑ) × (Â − c)z + ẑ × (Â − c)(z − ẑ):
#      |g(s n, ẑ)| ≤ η := 3|h| a (δ_y + 2 δ_z) + |τ| δ_y.
# (E3) On the circle ẑ(φ) = cos φ e1 + sin φ e2 ⊥ n, n·(ẑ × Âẑ) = α0 + ρ cos(2φ − φ0)
#      exactly (a quadratic form), so s g(s n, ẑ) = 3h(α0 + ρ cos ψ) + n·τ, ψ = 2φ − φ0, and
#      (E2) confines ψ to {|cos ψ − c| ≤ η'}, c = −(α0 + n·τ/(3h))/ρ, η' = η/(3|h|ρ): if
#      |c| + η' < 1 these are two ψ-arcs, i.e. four φ-arcs of width w each; for each sign s
#      and arc centre φ_r every real solution lies in the ball R_{s,r} of centre (s n, ẑ(φ_r))
#      and radius √(δ_y² + (w/2 + δ_z)²) (if c − η' > 1 or c + η' < −1: no real solution).
# (K)  Newton–Kantorovich in R⁶ (f quadratic: Df is L-Lipschitz with L = (Σ‖H_i‖₂²)^½):
#      at a real point x0 with b ≥ ‖Df(x0)⁻¹‖, η0 ≥ ‖Df(x0)⁻¹ f(x0)‖ (residual in long
#      double plus its rounding bound), hk = b L η0 ≤ ½, f has exactly one zero in the open
#      ball of radius t** = (1 + √(1 − 2hk))/(bL), and it lies within t* = (1 − √(1 − 2hk))/(bL)
#      of x0 (real: the real Newton iterates converge to it).
# So if each R_{s,r} lies inside the t**-ball of its refined point x0 and the eight t*-balls
# are pairwise disjoint, the real solutions are exactly these eight (``real_complete``); the
# complex count is not certified (``certified`` stays False).  Cost: 8 Newton solves.

#: |κ| from which ``solve_reduced`` uses the real certificate instead of the homotopy.
ASYMPTOTIC_KAPPA = 8.0e3
#: Largest |κ| component accepted (msolve-checked up to 1e7; the real certificate's bounds
#: are O(1/|κ|) and its floating-point slack is validated to about this far).
KAPPA_MAX = 1.0e12
#: Safety factor applied to every bound of the real certificate (floating-point slack).
_SAFETY = 1.0 + 1e-6


def _refine_real(x, Pt: _Params, Pl: _Params, iters: int = 6):
    """Real Newton with the residual in long double: (m, 6) long double points."""
    x = np.asarray(x, dtype=np.longdouble)
    for _ in range(iters):
        Jm = _jacobian(x.astype(float).astype(complex), _rep(Pt, len(x))).real
        F = _residual(x.astype(_LD), _rep(Pl, len(x))).real.astype(float)
        x = x - np.linalg.solve(Jm, F[..., None])[..., 0].astype(np.longdouble)
    return x


def _kantorovich(x, Pt: _Params, Pl: _Params):
    """(t*, t**, hk) of (K) at real long-double points x (m, 6); inf/nan where it fails."""
    m = len(x)
    xd = x.astype(float).astype(complex)
    Jm = _jacobian(xd, _rep(Pt, m)).real
    F = _residual(x.astype(_LD), _rep(Pl, m)).real.astype(float)
    err = 4.0 * _EPS_LD * _term_size(xd, _rep(Pt, m))
    Jinv = np.linalg.inv(Jm)
    b = np.linalg.norm(Jinv, ord=2, axis=(1, 2)) * _SAFETY
    eta = (np.linalg.norm((Jinv @ F[..., None])[..., 0], axis=1) + b * np.linalg.norm(err, axis=1)) * _SAFETY
    H = _hessian_rows(Pt).reshape(6, 6, 6).real
    L = float(np.sqrt(np.sum(np.max(np.abs(np.linalg.eigvalsh(H)), axis=1) ** 2))) * _SAFETY
    hk = b * L * eta
    root = np.sqrt(np.clip(1.0 - 2.0 * hk, 0.0, None))
    t1 = np.where(hk <= 0.5, (1.0 - root) / (b * L), np.inf)
    t2 = np.where(hk <= 0.5, (1.0 + root) / (b * L), 0.0)
    return t1, t2, hk


def _real_certificate(A, h: float, kap, tau):
    """The large-|κ| real certificate (E1)–(K) above.  Returns (x (n, 6) float, ok) with ok
    True iff the real solutions are proved to be exactly the n returned; (None, False) if the
    bounds do not close (|κ| too small, |τ| too large, h = 0, ...)."""
    K = float(np.linalg.norm(kap))
    if not (K > 0 and h != 0 and np.all(np.isfinite(kap))):
        return None, False
    n = kap / K
    a = 0.5 * float(A.max() - A.min())
    ah = 3.0 * abs(h)
    delta = (a * (1.0 + ah) + float(np.linalg.norm(tau))) / K * _SAFETY
    if delta >= 0.1:
        return None, False
    dy = math.sqrt(2.0) * delta * _SAFETY
    dz = dy * math.sqrt(1.0 + dy * dy) * _SAFETY
    eta = (ah * a * (dy + 2.0 * dz) + float(np.linalg.norm(tau)) * dy) * _SAFETY
    # orthonormal e1, e2 ⊥ n and the quadratic form n·(ẑ × Âẑ) = −ẑᵀ [n]× Â ẑ on that circle
    e1 = np.cross(n, np.eye(3)[int(np.argmin(np.abs(n)))])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    E = np.stack([e1, e2], axis=1)
    B = -_skew(n) @ np.diag(A)
    B2 = E.T @ (0.5 * (B + B.T)) @ E
    a0 = 0.5 * (B2[0, 0] + B2[1, 1])
    ca, sa = 0.5 * (B2[0, 0] - B2[1, 1]), B2[0, 1]
    rho = math.hypot(ca, sa)
    if rho <= 0:
        return None, False
    phi0 = math.atan2(sa, ca)
    c = -(a0 + float(n @ tau) / (3.0 * h)) / rho
    etap = eta / (3.0 * abs(h) * rho) * _SAFETY + 1e-14 * (1.0 + abs(c))
    if c - etap > 1.0 or c + etap < -1.0:
        return np.empty((0, 6)), True          # |cos ψ| would exceed 1: no real solution
    if abs(c) + etap >= 1.0:
        return None, False
    lo, hi = math.acos(c + etap), math.acos(c - etap)
    width = 0.5 * (hi - lo) * _SAFETY + 1e-15   # φ-width of each arc
    psis = (0.5 * (lo + hi), -0.5 * (lo + hi))
    phis = [(p + phi0) / 2.0 + j * math.pi for p in psis for j in (0, 1)]
    centres = np.array([np.concatenate([s * n, math.cos(p) * e1 + math.sin(p) * e2]) for s in (1.0, -1.0) for p in phis])
    radius = math.sqrt(dy * dy + (0.5 * width + dz) ** 2) * _SAFETY
    Pt, Pl = _params_at(A, h, kap, tau), _params_ld(A, h, kap, tau)
    try:
        x = _refine_real(centres, Pt, Pl)
        t1, t2, _ = _kantorovich(x, Pt, Pl)
    except np.linalg.LinAlgError:
        return None, False
    xd = x.astype(float)
    inside = np.linalg.norm(xd - centres, axis=1) * _SAFETY + radius + 1e-15 < t2
    sep = np.linalg.norm(xd[:, None] - xd[None], axis=2)
    apart = (sep > (t1[:, None] + t1[None, :]) * _SAFETY + 1e-15) | np.eye(len(xd), dtype=bool)
    ok = bool(np.all(np.isfinite(t1)) and np.all(inside) and np.all(apart))
    return xd, ok


@dataclass(frozen=True, eq=False)
class GyrostatSolution:
    """Every equilibrium of a gyrostat in ``environment``; DCMs in the user's body frame.

    ``equilibria.dcm[i]``: rows = rotating-frame axes X, Y, Z in body axes (v_frame = R·v_body);
    ``torque_residual`` (n,) is |Euler's equation (*)| at rest, N·m; ``report`` how the
    homotopy paths ended (``report.certified``: provably no isolated equilibrium missing).
    """

    spacecraft: Spacecraft
    rotor_momentum: np.ndarray
    torque_body: np.ndarray
    environment: TidalEnvironment
    status: Status
    equilibria: EquilibriumSet
    torque_residual: np.ndarray
    report: HomotopyReport
    message: str

    @property
    def count(self) -> int:
        return self.equilibria.count

    @property
    def mean_motion(self) -> float:
        return self.environment.mean_motion

    def to_dict(self) -> dict:
        """JSON-friendly record (the CLI's ``solve --rotor-momentum`` object)."""
        eq = self.equilibria
        q = eq.quaternions_xyzw
        deg = np.degrees(eq.pitch_yaw_roll)
        return {
            "count": self.count, "status": self.status.value, "message": self.message, "frame": "body",
            "method": self.report.method, "certified": self.report.certified,
            "real_complete": self.report.real_complete,
            "homotopy": {"finite": self.report.finite, "diverged": self.report.diverged,
                         "failed": self.report.failed, "distinct_complex": self.report.distinct,
                         "alpha_certified": self.report.alpha_certified, "real_certified": self.report.real_certified},
            "environment": self.environment.to_dict(),
            "principal_moments": self.spacecraft.principal_moments.tolist(),
            "body_from_principal": self.spacecraft.body_from_principal.tolist(),
            "rotor_momentum_nms": self.rotor_momentum.tolist(), "torque_body_nm": self.torque_body.tolist(),
            "mean_motion": self.mean_motion,
            "equilibria": [{"dcm": eq.dcm[i].tolist(), "quaternion_xyzw": q[i].tolist(),
                            "pitch_yaw_roll_deg": deg[i].tolist(), "residual": float(eq.residual[i]),
                            "torque_residual_nm": float(self.torque_residual[i]),
                            "degenerate": bool(eq.degenerate[i])} for i in range(eq.count)],
        }


def as_environment(environment) -> TidalEnvironment:
    """A TidalEnvironment from itself, a CircularOrbit or a mean motion (rad/s, circular)."""
    if isinstance(environment, TidalEnvironment):
        return environment
    if isinstance(environment, CircularOrbit):
        return TidalEnvironment.circular(environment.mean_motion)
    return TidalEnvironment.circular(float(environment))


def reduced_parameters(spacecraft: Spacecraft, rotor_momentum, environment: TidalEnvironment,
                       torque=None) -> tuple[np.ndarray, np.ndarray, float]:
    """(κ, τ, s) of the reduced system: κ = Pᵀk/(q ω0 s), τ = PᵀT/(q ω0² s) in principal axes,
    s = the mean principal moment (kg·m²).  ``InputError`` for non-finite inputs, an ω0 out of
    range, reduced values that overflow, or |κ| beyond ``KAPPA_MAX``."""
    k = np.asarray(rotor_momentum, dtype=float).reshape(3)
    T = np.zeros(3) if torque is None else np.asarray(torque, dtype=float).reshape(3)
    if not (np.all(np.isfinite(k)) and np.all(np.isfinite(T))):
        raise InputError(f"rotor momentum {k.tolist()} N·m·s and torque {T.tolist()} N·m must be finite")
    P = spacecraft.body_from_principal
    s = float(np.mean(spacecraft.principal_moments))
    w0, q = check_mean_motion(environment.mean_motion), environment.q
    with np.errstate(over="ignore"):
        kap = P.T @ k / (q * w0 * s)
        tau = P.T @ T / (q * w0 * w0 * s)
    if not (np.all(np.isfinite(kap)) and np.all(np.isfinite(tau))):
        raise InputError(f"rotor momentum {k.tolist()} N·m·s or torque {T.tolist()} N·m is out of range: the "
                         f"reduced κ = k/(q ω0 Ī) = {kap.tolist()}, τ = T/(q ω0² Ī) = {tau.tolist()} overflow")
    if float(np.max(np.abs(kap))) > KAPPA_MAX:
        raise InputError(f"rotor momentum {k.tolist()} N·m·s is out of range: |κ| = |k|/(q ω0 Ī) = "
                         f"{float(np.linalg.norm(kap)):.3g} exceeds {KAPPA_MAX:g} (certificates not validated beyond)")
    return kap, tau, s


def solve_gyrostat(spacecraft: Spacecraft, rotor_momentum=(0.0, 0.0, 0.0), environment=None, torque=None,
                   *, mean_motion: float | None = None) -> GyrostatSolution:
    """Every equilibrium attitude of a gyrostat (rotor momentum k, N·m·s, body axes) under the
    gravity gradient of ``environment`` (TidalEnvironment, CircularOrbit or ω0 in rad/s) and a
    constant body torque T (N·m): all real solutions of (*).

    With k = 0 on a circular orbit this is the core problem (seed 000) and returns the same
    attitudes as ``solve_dimensional``.  Equal principal moments: the result is whatever the
    homotopy finds (continua are not resolved; such endpoints are flagged degenerate).
    """
    env = as_environment(environment if environment is not None else mean_motion)
    k = np.asarray(rotor_momentum, dtype=float).reshape(3)
    T = np.zeros(3) if torque is None else np.asarray(torque, dtype=float).reshape(3)
    kap, tau, s = reduced_parameters(spacecraft, k, env, T)
    P = spacecraft.body_from_principal
    A = spacecraft.principal_moments
    w0, q, h = env.mean_motion, env.q, env.h_eff
    y, alpha, degenerate, report = solve_reduced(A / s, h, kap, tau)
    n = len(y)
    # tidal-frame DCM (rows X' = Y × U, Y, U) in principal axes, then the frame DCM R = Qᵀ R'
    Rt = np.stack([np.cross(y, alpha), y, alpha], axis=1) if n else np.empty((0, 3, 3))
    R = env.tidal_frame.T @ Rt @ P.T if n else Rt
    res = np.linalg.norm(env.equilibrium_residual(R, spacecraft.inertia, k, T), axis=-1) if n else np.empty(0)
    scale = q * w0 * w0 * s
    ortho = np.abs(R @ np.swapaxes(R, 1, 2) - np.eye(3)).max(axis=(1, 2)) if n else np.empty(0)
    eq = EquilibriumSet(math.nan, math.nan, math.nan, R, degenerate, np.maximum(res / scale, ortho), "body", "homotopy")
    if spacecraft.equal_moments():
        msg = f"{n} equilibria found; two principal moments are equal, continua are not resolved"
    elif report.certified:
        msg = f"{n} isolated equilibria (all 24 complex solutions found and α-certified: complete)"
    elif report.real_complete:
        msg = (f"{n} isolated equilibria (large rotor: real solutions certified complete by the "
               f"exclusion bound and Newton–Kantorovich; complex solutions not computed)")
    else:
        # neither certificate closed: what was found are equilibria, but not provably all of
        # them — a solver failure, never "no equilibrium" (the node makes it an ERROR)
        msg = (f"solver incomplete: {n} equilibria found, completeness NOT proved ({report.distinct} distinct "
               f"complex solutions, {report.diverged} paths at infinity, {report.failed} paths failed)")
        return GyrostatSolution(spacecraft, k, T, env, Status.INCOMPLETE, eq, res, report, msg)
    return GyrostatSolution(spacecraft, k, T, env, Status.ISOLATED if n else Status.NONE, eq, res, report, msg)


# =========================================================================== inverse problem

@dataclass(frozen=True)
class InverseSolution:
    """One equilibrium of the inverse problem (seed 001 (2.4)–(2.8)), principal axes.

    ``alpha`` = the tidal axis in body axes (given), ``gamma`` = the rotation axis Y in body
    axes, ``k_reduced`` = k' of (2.7) (k'' of (4.8) at L4/L5) in kg·m² (the same units as A),
    sigma, lam, nu = the multipliers σ0, λ0, ν0.
    """

    alpha: np.ndarray
    gamma: np.ndarray
    k_reduced: np.ndarray
    sigma: float
    lam: float
    nu: float
    h: float


def lambda_squared(moments, alpha) -> float:
    """λ0² of (2.9) of seed 001: Σ_(123) (A2 − A3)² α2² α3² (= Σ A_s² α_s² − σ0²), ≥ 0."""
    A = np.asarray(moments, float)
    a = np.asarray(alpha, float)
    return float(sum((A[(i + 1) % 3] - A[(i + 2) % 3]) ** 2 * a[(i + 1) % 3] ** 2 * a[(i + 2) % 3] ** 2
                     for i in range(3)))


def inverse_problem(moments, alpha, nu0: float, h: float = 1.0, *, gamma=None,
                    lambda_tol: float = 1e-12) -> list[InverseSolution]:
    """Seed 001 (2.4)–(2.8) (and (4.8) with h = κ): the orientations with the unit body
    direction ``alpha`` (principal axes) along the tidal axis and the rotor moments k' that
    make them equilibria, for the multiplier ν0.

    λ0 ≠ 0: two solutions, λ0 = ±√λ0², γ = λ0⁻¹(σ0 − A)α (2.6), k' = 3λ0 h α + (ν0 − A)γ (2.7);
    they differ by the half-turn about α and k' changes sign.  λ0 = 0 (α a principal axis,
    (2.9)): γ is any unit vector ⊥ α (``gamma``, default the two principal axes ⊥ α, ±) and
    k' = (ν0 − A)γ (2.8).
    """
    A = np.asarray(moments, dtype=float).reshape(3)
    a = np.asarray(alpha, dtype=float).reshape(3)
    a = a / np.linalg.norm(a)
    sigma = float(A @ (a * a))                                   # (2.4)
    lam2 = lambda_squared(A, a)                                 # (2.5), (2.9)
    scale = float(np.max(np.abs(A)))
    out = []
    if lam2 > (lambda_tol * scale) ** 2:
        lam0 = math.sqrt(lam2)
        for lam in (lam0, -lam0):
            g = (sigma - A) * a / lam                           # (2.6)
            k = 3.0 * lam * h * a + (nu0 - A) * g               # (2.7)
            out.append(InverseSolution(a, g, k, sigma, lam, float(nu0), h))
        return out
    if gamma is None:
        i = int(np.argmax(np.abs(a)))
        gammas = []
        for j in range(3):
            if j != i:
                e = np.zeros(3)
                e[j] = 1.0
                gammas += [e, -e]
    else:
        gammas = [np.asarray(gamma, dtype=float).reshape(3)]
    for g in gammas:
        g = g - (g @ a) * a
        g = g / np.linalg.norm(g)
        out.append(InverseSolution(a, g, (nu0 - A) * g, sigma, 0.0, float(nu0), h))  # (2.8)
    return out


def family_2_10(moments, theta: float, nu0: float) -> InverseSolution:
    """(2.10) of seed 001 (and (4.9)): x1 along the tidal axis, γ = (0, sin ϑ, cos ϑ)."""
    A = np.asarray(moments, float)
    g = np.array([0.0, math.sin(theta), math.cos(theta)])
    k = np.array([0.0, (nu0 - A[1]) * math.sin(theta), (nu0 - A[2]) * math.cos(theta)])
    return InverseSolution(np.array([1.0, 0.0, 0.0]), g, k, float(A[0]), 0.0, float(nu0), math.nan)


def family_2_11(moments, theta: float, nu0: float, h: float = 1.0) -> InverseSolution:
    """(2.11) of seed 001 (and (4.10) with h = κ): α = (0, cos ϑ, −sin ϑ), γ = (0, sin ϑ, cos ϑ),

        k2' = [ν0 − A2 − 3(A2 − A3) h cos²ϑ] sin ϑ,   k3' = [ν0 − A3 − 3(A3 − A2) h sin²ϑ] cos ϑ.

    The transcription prints "+3(A2 − A3)" and "+3(A3 − A2)": with those signs (*) fails
    (``test_family_2_11_printed_signs_fail``); (2.7) with λ0 = −Σ A α γ = −(A2 − A3) sin ϑ cos ϑ
    gives the minus signs, i.e. k_i' = [ν0 − A_i − 3h(A_i − A_j) α_i²] γ_i."""
    A = np.asarray(moments, float)
    s, c = math.sin(theta), math.cos(theta)
    a = np.array([0.0, c, -s])
    g = np.array([0.0, s, c])
    k = np.array([0.0, (nu0 - A[1] - 3.0 * (A[1] - A[2]) * h * c * c) * s,
                  (nu0 - A[2] - 3.0 * (A[2] - A[1]) * h * s * s) * c])
    sigma = float(A @ (a * a))
    lam = -float(np.sum(A * a * g))
    return InverseSolution(a, g, k, sigma, lam, float(nu0), h)


def reduced_residual(moments, alpha, gamma, k_reduced, h: float) -> np.ndarray:
    """(*) in reduced units, principal axes: y × Jy − 3h α × Jα + y × k' (zero at equilibrium)."""
    A = np.asarray(moments, float)
    a, g, k = (np.asarray(v, float) for v in (alpha, gamma, k_reduced))
    return np.cross(g, A * g) - 3.0 * h * np.cross(a, A * a) + np.cross(g, k)


def multipliers(moments, alpha, gamma, k_reduced) -> tuple[float, float, float]:
    """σ, λ, ν of (2.2), (2.3) at an equilibrium: σ = Σ A α², λ = −Σ A α γ, ν = Σ A γ² + k'·γ."""
    A = np.asarray(moments, float)
    a, g, k = (np.asarray(v, float) for v in (alpha, gamma, k_reduced))
    return float(A @ (a * a)), float(-np.sum(A * a * g)), float(A @ (g * g) + k @ g)


# =========================================================================== sufficient conditions

def second_variation(moments, alpha, gamma, sigma: float, lam: float, nu: float, h: float) -> np.ndarray:
    """δ²W2* of (3.1) of seed 001 on the manifold (3.2), as a 3x3 matrix K in the basis
    δφ = φ1 α + φ2 β + φ3 γ (β = γ × α) of the tangent rotations: ξ = φ2 γ − φ3 β,
    η = φ1 β − φ2 α.  K = K0 + ν diag(1, 1, 0), K33 = 3h Σ (A_s − σ) β_s² = 3h g0."""
    A = np.asarray(moments, float)
    a, g = np.asarray(alpha, float), np.asarray(gamma, float)
    b = np.cross(g, a)
    Q = np.zeros((6, 6))
    Q[:3, :3] = np.diag(3.0 * h * (A - sigma))
    Q[:3, 3:] = Q[3:, :3] = np.diag(3.0 * lam * h * np.ones(3))
    Q[3:, 3:] = np.diag(nu - A)
    B = np.zeros((6, 3))
    B[:3, 1], B[:3, 2] = g, -b
    B[3:, 0], B[3:, 1] = b, -a
    return B.T @ Q @ B


@dataclass(frozen=True)
class SufficientConditions:
    """(3.3)/(3.4) of seed 001 for one equilibrium: Δ(ν) = g0 ν² + g1 ν + g2 = det K(ν)/(3h);
    ``stable`` ⇔ g0 > 0, 2 g0 ν0 + g1 > 0, Δ(ν0) > 0 ⇔ g0 > 0 and ν0 > ν2 (largest root)."""

    g0: float
    g1: float
    g2: float
    nu0: float
    nu1: float
    nu2: float
    stable: bool
    hessian_eigenvalues: np.ndarray

    def to_dict(self) -> dict:
        return {"g0": self.g0, "g1": self.g1, "g2": self.g2, "nu0": self.nu0, "nu1": self.nu1,
                "nu2": self.nu2, "stable": self.stable, "hessian_eigenvalues": self.hessian_eigenvalues.tolist()}


def sufficient_conditions(moments, alpha, gamma, k_reduced, h: float) -> SufficientConditions:
    """The conditions (3.3)–(3.4) of seed 001 (triangular points: α → β', h → κ, k' → k'').

    g0, g1, g2 are computed as the coefficients of det K(ν)/(3h) (``second_variation``); they
    agree with the printed (3.3) (``seed_g_coefficients``, tested on random cases), but this
    form has no division, so it also covers λ0 = 0 (the families (2.10), (2.11)), where the
    printed g0 = λ0⁻² Π(σ0 − A_s) and β_s0 = λ0⁻¹(...) are 0/0.
    """
    A = np.asarray(moments, float)
    sigma, lam, nu = multipliers(A, alpha, gamma, k_reduced)
    K0 = second_variation(A, alpha, gamma, sigma, lam, 0.0, h)
    c2 = K0[2, 2]
    c1 = K0[0, 0] * K0[2, 2] - K0[0, 2] ** 2 + K0[1, 1] * K0[2, 2] - K0[1, 2] ** 2
    c0 = float(np.linalg.det(K0))
    g0, g1, g2 = c2 / (3.0 * h), c1 / (3.0 * h), c0 / (3.0 * h)
    disc = g1 * g1 - 4.0 * g0 * g2
    if g0 != 0.0 and disc >= 0.0:
        r = math.sqrt(disc)
        nu1, nu2 = sorted(((-g1 - r) / (2 * g0), (-g1 + r) / (2 * g0)))
    else:
        nu1 = nu2 = math.nan
    ev = np.linalg.eigvalsh(K0 + nu * np.diag([1.0, 1.0, 0.0]))
    stable = bool(g0 > 0 and 2 * g0 * nu + g1 > 0 and g0 * nu * nu + g1 * nu + g2 > 0)
    return SufficientConditions(float(g0), float(g1), float(g2), nu, nu1, nu2, stable, ev)


def seed_g_coefficients(moments, alpha, gamma, sigma: float, lam: float, h: float) -> tuple[float, float, float, float]:
    """g0 (both printed forms), g1, g2 of (3.3) of seed 001 exactly as printed (λ0 ≠ 0).

    Σ_(123) is the cyclic sum over (1, 2, 3); β = γ × α.  Note: the printed β_10 =
    λ0⁻¹(A2 − A3) α20 α30 has the wrong sign (γ_i = λ0⁻¹(σ0 − A_i)α_i gives (A3 − A2)); only
    β_s² enters.  Returns (g0 = Σ(A_s − σ0)β_s², g0 = λ0⁻²Π(σ0 − A_s), g1, g2).
    """
    A = np.asarray(moments, float)
    a, g = np.asarray(alpha, float), np.asarray(gamma, float)
    b = np.cross(g, a)
    g0 = float(np.sum((A - sigma) * b * b))
    g0b = float(np.prod(sigma - A) / lam**2)

    def cyc(f):
        return sum(f(i, (i + 1) % 3, (i + 2) % 3) for i in range(3))

    S = cyc(lambda i, j, k: (A[j] - sigma) * (A[k] - sigma) * a[i] ** 2)
    g1 = -g0 * cyc(lambda i, j, k: (A[j] + A[k]) * g[i] ** 2) + 3 * h * S - 3 * h * lam**2
    g2 = (g0 * cyc(lambda i, j, k: A[j] * A[k] * g[i] ** 2) - 3 * h * float(np.sum(A * b * b)) * S
          + 3 * h * lam**2 * (float(A @ (a * a)) - 3 * h * float(np.sum((A - sigma) * g * g))))
    return g0, g0b, float(g1), float(g2)


def conditions_2_10(moments, theta: float, nu0: float, h: float = 1.0) -> tuple[bool, float, float, float]:
    """(3.5) of seed 001 for the family (2.10), completed.  Returns (stable, g0, ν_a, ν_b).

    Printed: g0 = A2 cos ϑ + A3 sin ϑ − A1 > 0, ν0 > ν2 = A2 cos²ϑ + A3 sin²ϑ (the squares of
    g0 are lost in the transcription: g0 = Σ(A_s − σ0)β_s², β = γ × α = (0, cos ϑ, −sin ϑ),
    σ0 = A1).  Expanding (3.1) on (3.2) directly, with δφ = φ1 α + φ2 β + φ3 γ:

        δ²W2* = (ν0 − A2 cos²ϑ − A3 sin²ϑ) φ1²
              + [3h((A2 − A1) sin²ϑ + (A3 − A1) cos²ϑ) + ν0 − A1] φ2²
              + 6h (A3 − A2) sin ϑ cos ϑ φ2 φ3 + 3h g0 φ3²,

    so besides g0 > 0 and ν0 > ν_a = A2 cos²ϑ + A3 sin²ϑ (the printed ν2) it needs
    ν0 > ν_b = A1 − 3h((A2 − A1) sin²ϑ + (A3 − A1) cos²ϑ) + 3h (A3 − A2)² sin²ϑ cos²ϑ / g0,
    which the printed (3.5) omits (the test shows attitudes that satisfy the printed
    conditions and are saddles of W2).
    """
    A = np.asarray(moments, float)
    c2, s2 = math.cos(theta) ** 2, math.sin(theta) ** 2
    g0 = A[1] * c2 + A[2] * s2 - A[0]
    nu_a = A[1] * c2 + A[2] * s2
    nu_b = (A[0] - 3.0 * h * ((A[1] - A[0]) * s2 + (A[2] - A[0]) * c2)
            + (3.0 * h * (A[2] - A[1]) ** 2 * s2 * c2 / g0 if g0 != 0 else math.inf))
    return bool(g0 > 0 and nu0 > nu_a and nu0 > nu_b), g0, nu_a, nu_b


def conditions_2_11(moments, theta: float, nu0: float, h: float = 1.0) -> tuple[bool, float, float, float]:
    """(3.6) of seed 001 for (2.11), α = (0, cos ϑ, −sin ϑ): g0 = A1 − A2 α2² − A3 α3² > 0,
    ν0 > ν1 = A1 + 3h (A2 − A3)² α2² α3² / g0, ν0 > ν2 = A2 α2² + A3 α3² + 3h (A2 − A3)(α2² − α3²).
    Returns (stable, g0, ν1, ν2)."""
    A = np.asarray(moments, float)
    a2, a3 = math.cos(theta) ** 2, math.sin(theta) ** 2
    g0 = A[0] - A[1] * a2 - A[2] * a3
    nu1 = A[0] + 3.0 * h * (A[1] - A[2]) ** 2 * a2 * a3 / g0 if g0 != 0 else math.inf
    nu2 = A[1] * a2 + A[2] * a3 + 3.0 * h * (A[1] - A[2]) * (a2 - a3)
    return bool(g0 > 0 and nu0 > nu1 and nu0 > nu2), g0, nu1, nu2


# =========================================================================== centre-of-mass offset

def com_offset(point: str, mass_ratio: float, inertia, dcm, mass: float, distance: float) -> dict:
    """First-order (in ε = l²/a²) displacement of the centre of mass from Lk, (1.10) of seed 001.

    Hess(W1)₀ · x'(1) ε = −(1/m) ∇W2(A)/a² with A in kg·m² (ε A' = A/a²), so in metres
    δ = −a⁻¹ m⁻¹ Hess(W1)⁻¹ ∇W2(A); ``dcm`` is the frame DCM (rows X, Y, Z in the axes of
    ``inertia``), ``mass`` kg, ``distance`` a (m).  The gyrostatic term does not depend on the
    position.  At L1–L3 this is (2.13): x'(1) = (∂h/∂x')₀ Σ(3α_s² − 1)A_s' / (2m(1 + 2h⁰)) —
    the printed "1 + h⁰" contradicts the seed's own (2.12), ∂²W1/∂x'² = −1 − 2h⁰ —, y'(1) = 0,
    z'(1) = −λ0 (∂h/∂x')₀/(m h⁰); at L4/L5 z'(1) = −(3/2m)(p Σ A_s'α_sγ_s + √3 sign y' Σ A_s'β_sγ_s).
    Returns the offset in seed components (units of a, and m) and in frame components (m).
    """
    pos = point_position(mass_ratio, point)
    J = np.asarray(inertia, float)
    R = np.asarray(dcm, float)
    Rs = SEED_FROM_FRAME @ R                      # rows: seed x, y, z in body axes
    N = Rs @ J @ Rs.T
    grad = gradient_w2(mass_ratio, pos, N, float(np.trace(J)))
    Hs = hessian_w1(mass_ratio, pos)
    delta_seed_units = -np.linalg.solve(Hs, grad) / (mass * distance * distance)
    delta_seed_m = delta_seed_units * distance
    return {"point": point, "offset_seed_units_of_a": delta_seed_units.tolist(),
            "offset_seed_m": delta_seed_m.tolist(),
            "offset_frame_m": (SEED_FROM_FRAME.T @ delta_seed_m).tolist(),
            "gradient_w2": grad.tolist(), "hessian_w1": Hs.tolist()}


# =========================================================================== dynamics

def _skew(v):
    v = np.asarray(v, float)
    S = np.zeros(v.shape[:-1] + (3, 3))
    S[..., 0, 1], S[..., 0, 2], S[..., 1, 2] = -v[..., 2], v[..., 1], -v[..., 0]
    S[..., 1, 0], S[..., 2, 0], S[..., 2, 1] = v[..., 2], -v[..., 1], v[..., 0]
    return S


def gyrostat_rhs(R, omega, inertia, rotor_momentum, environment, torque=(0.0, 0.0, 0.0), damping=None):
    """Full nonlinear equations (SI) of a gyrostat in the rotating frame:

        J ω̇ = −ω × (J ω + k) + τ_g(R) + T − D ω_rel,   Ṙ = R [ω_rel]×,   ω_rel = ω − ω0 y,

    ω the absolute angular velocity of the body (body axes), τ_g the tidal gravity-gradient
    torque 3 ω0² vee(J N − N J), N = Rᵀ H R (``TidalEnvironment.gravity_torque``)."""
    env = as_environment(environment)
    R = np.asarray(R, float)
    w = np.asarray(omega, float)
    J = np.asarray(inertia, float)
    k = np.asarray(rotor_momentum, float)
    D = DampingModel.of(damping).matrix
    w_rel = w - env.mean_motion * R[1]
    dR = R @ _skew(w_rel)
    tq = -np.cross(w, J @ w + k) + env.gravity_torque(R, J) + np.asarray(torque, float) - D @ w_rel
    return dR, np.linalg.solve(J, tq)


def gyrostat_linearize(inertia, rotor_momentum, environment, dcm, damping=None) -> np.ndarray:
    """State matrix (6x6, SI) in (δφ, δω) at an equilibrium (R = R0(I + [δφ]×), ω = ω0 y0 + δω):

        δφ̇ = −ω0 [y0]× δφ + δω,
        δω̇ = J⁻¹ {3ω0² Σ h_i ([v_i]× J − [J v_i]×)[v_i]× + ω0 D [y0]×} δφ
             + J⁻¹ {ω0 ([J y0]× − [y0]× J) + [k]× − D} δω,

    H = Σ h_i u_i u_iᵀ, v_i = R0ᵀ u_i — stability.py's matrix with the tidal tensor in place of
    zzᵀ and the rotor term [k]× (from −δω × k)."""
    env = as_environment(environment)
    J = np.asarray(inertia, float)
    R0 = np.asarray(dcm, float)
    k = np.asarray(rotor_momentum, float)
    D = DampingModel.of(damping).matrix
    w0 = env.mean_motion
    y0 = R0[1]
    hv, U = np.linalg.eigh(env.tidal)
    Kg = np.zeros((3, 3))
    for hi, ui in zip(hv, U.T):
        v = R0.T @ ui
        Sv = _skew(v)
        Kg += hi * (Sv @ J - _skew(J @ v)) @ Sv
    Sy = _skew(y0)
    Jinv = np.linalg.inv(J)
    A = np.zeros((6, 6))
    A[:3, :3] = -w0 * Sy
    A[:3, 3:] = np.eye(3)
    A[3:, :3] = Jinv @ (3.0 * w0 * w0 * Kg + w0 * D @ Sy)
    A[3:, 3:] = Jinv @ (w0 * (_skew(J @ y0) - Sy @ J) + _skew(k) - D)
    return A


def assess_gyrostat(solution: GyrostatSolution, damping=None, tol: float = DEFAULT_TOL) -> list[dict]:
    """Per equilibrium: eigenvalues/ω0 of ``gyrostat_linearize``, the verdict of stability.py's
    rule (unstable / marginal / asymptotically_stable) and, when T = 0, ``lagrange_stable``:
    V has a strict minimum on SO(3) (the sufficient condition (3.3) of seed 001)."""
    env = solution.environment
    w0 = env.mean_motion
    J = solution.spacecraft.inertia
    out = []
    for i, R in enumerate(solution.equilibria.dcm):
        ev = np.linalg.eigvals(gyrostat_linearize(J, solution.rotor_momentum, env, R, damping)) / w0
        ev = ev[np.argsort(-ev.real, kind="stable")]
        mr = float(ev[0].real)
        verdict = Verdict.UNSTABLE if mr > tol else (Verdict.ASYMPTOTICALLY_STABLE if mr < -tol else Verdict.MARGINAL)
        item = {"index": i, "eigenvalues_normalized": [[float(e.real), float(e.imag)] for e in ev],
                "max_real_part_normalized": mr, "verdict": verdict.value}
        if not np.any(solution.torque_body):
            item["lagrange_stable"] = bool(np.all(potential_hessian(J, solution.rotor_momentum, env, R)[0] > 0))
        out.append(item)
    return out


def potential_hessian(inertia, rotor_momentum, environment, dcm, step: float = 1e-4) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues and matrix of the Hessian of V (J) on SO(3) in the body rotation vector δφ,
    R = R0 exp([δφ]×), by central differences of V (independent of the seed's formulas)."""
    from scipy.spatial.transform import Rotation
    env = as_environment(environment)
    R0 = np.asarray(dcm, float)
    J = np.asarray(inertia, float)
    k = np.asarray(rotor_momentum, float)

    def V(phi):
        return float(env.potential(R0 @ Rotation.from_rotvec(phi).as_matrix(), J, k))

    Hm = np.zeros((3, 3))
    E = np.eye(3) * step
    v0 = V(np.zeros(3))
    for i in range(3):
        for j in range(i, 3):
            if i == j:
                Hm[i, i] = (V(E[i]) - 2 * v0 + V(-E[i])) / step**2
            else:
                Hm[i, j] = Hm[j, i] = (V(E[i] + E[j]) - V(E[i] - E[j]) - V(E[j] - E[i]) + V(-E[i] - E[j])) / (4 * step**2)
    Hm = 0.5 * (Hm + Hm.T)
    return np.linalg.eigvalsh(Hm), Hm


# =========================================================================== JSON-friendly entry points

def _spacecraft(inertia) -> Spacecraft:
    if isinstance(inertia, Spacecraft):
        return inertia
    J = np.asarray(inertia, dtype=float)
    if J.shape == (3,):
        return Spacecraft.from_principal(*J)
    if J.shape == (6,):
        return Spacecraft.from_tensor(*J)
    return Spacecraft(J)


def libration_inverse(inertia, direction, nu0: float, *, point: str = "L1", mass_ratio: float = MU_EARTH_MOON,
                      mean_motion: float | None = None, gamma=None, circular: bool = False) -> dict:
    """The inverse problem of seed 001 as a JSON-friendly dict (the CLI ``libration`` command).

    ``inertia``: principal moments (3,), tensor entries (6,: ixx iyy izz ixy ixz iyz) or 3x3,
    kg·m²; ``direction``: the body direction (body axes) to put along the x axis (L1–L3:
    pointing at the primaries), along β' (L4, L5: at the point C) or along the radial Z
    (``circular=True``); ``nu0`` kg·m².  Returns the point data, and per solution the frame
    DCM (rows X, Y, Z in body axes), quaternion, the rotor momentum k (N·m·s, body axes),
    the reduced k' / k'', multipliers, residual and the sufficient conditions.
    """
    sc = _spacecraft(inertia)
    from .libration import MEAN_MOTION_EARTH_MOON
    w0 = float(mean_motion) if mean_motion is not None else MEAN_MOTION_EARTH_MOON
    env = TidalEnvironment.circular(w0) if circular else TidalEnvironment.libration(point, mass_ratio, w0)
    P = sc.body_from_principal
    A = sc.principal_moments
    alpha = P.T @ np.asarray(direction, float)
    sols = inverse_problem(A, alpha, nu0, env.h_eff, gamma=None if gamma is None else P.T @ np.asarray(gamma, float))
    items = []
    for s in sols:
        Rt = np.array([np.cross(s.gamma, s.alpha), s.gamma, s.alpha])   # tidal frame, principal axes
        R = env.tidal_frame.T @ Rt @ P.T                                   # frame DCM, body axes
        k = env.q * w0 * (P @ s.k_reduced)                                 # N·m·s
        res = np.linalg.norm(env.equilibrium_residual(R, sc.inertia, k))
        cond = sufficient_conditions(A, s.alpha, s.gamma, s.k_reduced, env.h_eff)
        items.append({"lambda0": s.lam, "sigma0": s.sigma, "nu0": s.nu, "dcm": R.tolist(),
                      "quaternion_xyzw": quaternions_xyzw(R[None])[0].tolist(),
                      "gamma_principal": s.gamma.tolist(), "alpha_principal": s.alpha.tolist(),
                      "k_reduced": s.k_reduced.tolist(), "rotor_momentum_nms": k.tolist(),
                      "torque_residual_nm": float(res), "sufficient_conditions": cond.to_dict()})
    info = {"circular": True} if circular else libration_point(point, mass_ratio).to_dict()
    return {"point": None if circular else point, "mass_ratio": None if circular else mass_ratio,
            "mean_motion": w0, "q": env.q, "h_eff": env.h_eff, "point_data": info,
            "principal_moments": A.tolist(), "lambda0_zero": len(sols) > 0 and sols[0].lam == 0.0,
            "solutions": items}


__all__ = ["GENERIC_COUNT", "GyrostatSolution", "HomotopyReport", "InverseSolution", "SufficientConditions",
           "as_environment", "assess_gyrostat", "com_offset", "conditions_2_10", "conditions_2_11",
           "family_2_10", "family_2_11", "gyrostat_linearize", "gyrostat_rhs", "inverse_problem",
           "lambda_squared", "libration_inverse", "multipliers", "potential_hessian", "reduced_residual",
           "second_variation", "seed_g_coefficients", "solve_gyrostat", "solve_reduced", "sufficient_conditions"]
