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

This module: the DIRECT problem (not in the seeds) — every equilibrium for given k (and T):
``solve_gyrostat`` (parameter homotopy from the core solver's 24 equilibria, ``homotopy.py``,
with the α-theory certificate of ``certificates.py``; for |κ| ≥ ASYMPTOTIC_KAPPA the direct
real-completeness certificate).  The package's other modules, one section of seed 001 each:
``inverse`` (2.4)–(2.11), (4.8)–(4.10); ``conditions`` (3.1)–(3.6); ``offset`` (1.10),
(2.13); ``stability`` (the linearization with a damper); ``system`` the reduced system.

Units at the interfaces: kg·m², N·m·s (rotor momentum), N·m, rad/s; ν0 in kg·m² (for L4/L5
in the reduced units of (4.4), i.e. of κ1⁻¹ W2°).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from ..environment import TidalEnvironment, as_environment, check_mean_motion
from ..model import Spacecraft
from ..solve.result import EquilibriumSet, Status
from .certificates import ALPHA0, ALPHA_REAL, ASYMPTOTIC_KAPPA, _alpha, _real_certificate, _refine
from .homotopy import _GAMMAS, GENERIC_COUNT, _Segment, _start_system, _track
from .system import _LD, _jacobian, _Params, _params_at, _params_ld, _rep, _residual

#: |Im w| below which a homotopy endpoint is real (after Newton polishing).
REAL_TOL = 1e-8
#: Smallest singular value of the 6x6 Jacobian below which an equilibrium is degenerate.
SINGULAR_TOL = 1e-7
#: Real equilibria closer than this (max-abs on y, z) are merged (a fold: flagged degenerate).
MERGE_TOL = 1e-6
#: Largest |κ| component accepted (msolve-checked up to 1e7; the real certificate's bounds
#: are O(1/|κ|) and its floating-point slack is validated to about this far).
KAPPA_MAX = 1.0e12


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
    for gi, g in enumerate(_GAMMAS):  # noqa: B007 — gi, the γ that closed, goes into the report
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
    found: list[np.ndarray] = []
    deg: list[bool] = []
    for i in range(len(wr)):
        x = _polish_real(wr[i], Pt)
        dup = [j for j, o in enumerate(found) if np.abs(o - x).max() <= MERGE_TOL]
        if dup:
            deg[dup[0]] = True
            continue
        found.append(x)
        deg.append(bool(svr[i] <= SINGULAR_TOL))
    if not found:
        return np.empty((0, 3)), np.empty((0, 3)), np.empty(0, bool), report
    yz = np.array(found)
    return yz[:, :3], yz[:, 3:], np.array(deg, bool), report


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
