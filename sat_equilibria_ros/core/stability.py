# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Linear stability of the relative equilibria, with optional damping (seed 000 §1, §4).

Equations of motion (body axes, SI units), seed 000 (1.2)–(1.3) in coordinate-free form
plus a damping torque on the motion relative to the orbital frame:

    J ω̇ = −ω × (J ω) + 3 ω0² z × (J z) + T − D ω_rel,     ω_rel = ω − ω0 y,
    Ṙ   = R [ω_rel]×                          (rows of R = C_{orbital←body}: X, Y, Z),

ω the absolute angular velocity in body axes (rad/s), y = R[1], z = R[2] the orbit normal
and the radial direction in body axes, T the constant body-fixed torque (N·m), D the
damping matrix (N·m·s, body axes).  The kinematics follow from v_orb = R u for a body-fixed
u: d(R u)/dt = (R ω_rel) × (R u) = R [ω_rel]× u; row-wise ẏ = y × ω_rel, ż = z × ω_rel.
An equilibrium has ω = ω0 y, R constant: ω0² [y × (J y) − 3 z × (J z)] = T.

Linearization.  State x = (δφ, δω): R = R0 (I + [δφ]×) to first order (δφ a small rotation
in body axes, δφ ≈ vee(R0ᵀ R)), ω = ω0 y0 + δω (absolute rate).  Then y = y0 + y0 × δφ,
z = z0 + z0 × δφ, ω_rel = δω − ω0 [y0]× δφ, and

    δφ̇ = −ω0 [y0]× δφ + δω
    δω̇ = J⁻¹ { 3 ω0² ([z0]× J − [J z0]×) [z0]× + ω0 D [y0]× } δφ
         + J⁻¹ { ω0 ([J y0]× − [y0]× J) − D } δω.

T enters only through the equilibrium (it is constant in body axes).  Internally the
matrix is evaluated in orbital-rate units (τ = ω0 t, δΩ = δω/ω0), where every entry is
O(1); its eigenvalues are λ/ω0.

Verdicts (``tol`` relative to ω0, default 1e-9): ``unstable`` if some Re λ > tol·ω0;
``asymptotically_stable`` if every Re λ < −tol·ω0; otherwise ``marginal`` (no eigenvalue
to the right of the band, some inside it: the linear test is inconclusive — for the
undamped, torque-free problem these are the linearly stable, Lyapunov-stable Beletsky–Likins
attitudes).  A degenerate (fold) equilibrium has a zero eigenvalue, so it is never
``asymptotically_stable``.  Each verdict is decided on an interval of the largest real part
that bounds the rounding (``verdicts``: the eigensolver's backward error, the entries'
rounding, the equilibrium's residual, each eigenvalue's condition number); where the
interval straddles an edge of the band the verdict is ``undecided`` — unless higher
precision (``stability_mp``, for at most ``escalate`` mirror pairs) decides it.  Mirror
partners (the half-turn about the orbit normal) always share one verdict.

Characteristic polynomial (seed 000 (4.3)): ``charpoly`` holds a0..a6 of the monic
det(μ I − A_u/ω0) of the UNDAMPED linearization in the dimensionless μ = λ/ω0 (a0 = 1;
a1 = 0 always).  With T = 0 the polynomial is even; a3 ≠ 0 or a5 ≠ 0 means instability
of the undamped system (an all-imaginary spectrum has an even polynomial).
"""

from __future__ import annotations

from dataclasses import dataclass
import enum
import functools
from functools import cached_property
import math
from typing import Any, cast, TYPE_CHECKING, TypeAlias

import numpy as np
from numpy.typing import ArrayLike

from .attitude import skew
from .charpoly import _charpoly, _charpoly_fast, _pair_representatives  # noqa: F401 (reference)
from .environment import TidalEnvironment
from .stability_error import entry_error, equilibrium_offset
from .verdicts import decide, ENTRY_ROUNDING, EPS, mirror_partners
from ..errors import InvalidDamping, InvalidInertia, SolverError

if TYPE_CHECKING:
    from .solve.result import EquilibriumSolution, StabilitySource

    DampingLike: TypeAlias = (
        'DampingModel | float | np.ndarray | None'  # what DampingModel.of takes
    )

#: Default half-width of the "imaginary axis" band, relative to ω0.
DEFAULT_TOL = 1e-9
#: Relative tolerance of the damping matrix's symmetry / positive semidefiniteness checks.
DAMPING_RTOL = 1e-12


class Verdict(str, enum.Enum):
    ASYMPTOTICALLY_STABLE = 'asymptotically_stable'
    MARGINAL = 'marginal'
    UNSTABLE = 'unstable'
    #: rounding could decide it (the error bound straddles an edge of the band): never a target
    UNDECIDED = 'undecided'


#: ``verdicts`` codes → Verdict
VERDICT_OF_CODE = (
    Verdict.ASYMPTOTICALLY_STABLE,
    Verdict.MARGINAL,
    Verdict.UNSTABLE,
    Verdict.UNDECIDED,
)
#: mirror pairs decided in higher precision per assessment, at most (~0.1–0.3 s each)
DEFAULT_ESCALATE = 4


@dataclass(frozen=True)
class DampingModel:
    """Damping torque −D ω_rel, D in N·m·s (body axes), symmetric positive semidefinite."""

    matrix: np.ndarray

    def __post_init__(self) -> None:
        D = np.array(self.matrix, dtype=float)
        if D.ndim == 0:
            D = float(D) * np.eye(3)
        if D.shape != (3, 3):
            raise InvalidDamping(f'damping must be a scalar or a 3x3 matrix, got shape {D.shape}')
        if not np.all(np.isfinite(D)):
            raise InvalidDamping('damping has non-finite entries')
        scale = float(np.max(np.abs(D)))
        if not np.allclose(D, D.T, rtol=0.0, atol=DAMPING_RTOL * scale):
            raise InvalidDamping('damping matrix must be symmetric')
        D = 0.5 * (D + D.T)
        if scale > 0.0 and float(np.linalg.eigvalsh(D)[0]) < -DAMPING_RTOL * scale:
            raise InvalidDamping(
                f'damping matrix must be positive semidefinite (eigenvalues '
                f'{np.linalg.eigvalsh(D).tolist()})'
            )
        D.setflags(write=False)
        object.__setattr__(self, 'matrix', D)

    @classmethod
    def of(cls, damping: DampingModel | float | np.ndarray | None) -> DampingModel:
        """Coerce None (no damping), a scalar (D·I) or a 3x3 matrix."""
        if isinstance(damping, DampingModel):
            return damping
        if isinstance(damping, (int, float)) and not isinstance(damping, bool):
            d = float(damping)
            if math.isfinite(d) and d >= 0.0:  # fast path: D·I needs no eigen-check
                model = object.__new__(cls)
                D = d * np.eye(3)
                D.setflags(write=False)
                object.__setattr__(model, 'matrix', D)
                return model
        return cls(np.zeros((3, 3)) if damping is None else np.asarray(damping, dtype=float))

    @property
    def is_zero(self) -> bool:
        return not np.any(self.matrix)


def verdict_of(max_real_part_normalized: float, tol: float = DEFAULT_TOL) -> Verdict:
    """Return the one verdict rule (module docstring): largest Re λ/ω0 against the band ±tol."""
    if max_real_part_normalized > tol:
        return Verdict.UNSTABLE
    return Verdict.ASYMPTOTICALLY_STABLE if max_real_part_normalized < -tol else Verdict.MARGINAL


@dataclass(slots=True, eq=False)
class StabilityResult:
    """
    Linear stability of one equilibrium.

    ``eigenvalues`` (1/s) of the damped linearization, sorted by decreasing real part;
    ``eigenvalues_normalized`` = eigenvalues / ω0.  ``charpoly`` = a0..a6 of the monic
    characteristic polynomial of the UNDAMPED linearization in μ = λ/ω0 (time scaled by ω0).
    """

    index: int
    eigenvalues: np.ndarray
    eigenvalues_normalized: np.ndarray
    max_real_part: float
    max_real_part_normalized: float
    charpoly: np.ndarray
    verdict: Verdict
    #: (lo, hi): the largest Re λ/ω0 lies in it, rounding included (``verdicts``)
    max_real_part_interval: tuple[float, float] = (math.nan, math.nan)

    @property
    def asymptotically_stable(self) -> bool:
        return self.verdict is Verdict.ASYMPTOTICALLY_STABLE

    def to_dict(self) -> dict[str, Any]:
        """JSON-friendly (the CLI's per-equilibrium ``stability`` object)."""
        return {
            'verdict': self.verdict.value,
            'max_real_part_per_s': self.max_real_part,
            'max_real_part_per_w0': self.max_real_part_normalized,
            'max_real_part_interval_per_w0': list(self.max_real_part_interval),
            'eigenvalues_per_w0': [
                [float(e.real), float(e.imag)] for e in self.eigenvalues_normalized
            ],
            'charpoly_undamped': self.charpoly.tolist(),
        }


# --------------------------------------------------------------------------- helpers


def _as_stack(dcm: ArrayLike) -> tuple[np.ndarray, bool]:
    R = np.asarray(dcm, dtype=float)
    if R.shape == (3, 3):
        return R[None], True
    if R.ndim != 3 or R.shape[1:] != (3, 3):
        raise ValueError(f'dcm must have shape (3, 3) or (n, 3, 3), got {R.shape}')
    return R, False


def _inertia(inertia: ArrayLike) -> np.ndarray:
    J = np.asarray(inertia, dtype=float)
    if J.shape != (3, 3) or not np.all(np.isfinite(J)):
        raise InvalidInertia('inertia must be a finite 3x3 tensor')
    J = 0.5 * J + 0.5 * J.T
    if not np.all(np.isfinite(J)):
        raise InvalidInertia('inertia out of range (its symmetrized tensor is not finite)')
    return J


_INERTIA_CACHE: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}
_INERTIA_CACHE_MAX = 64


def _inertia_and_inverse(inertia: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """(J symmetrized, J⁻¹), memoized on the tensor's bytes (a node re-assesses one spacecraft)."""
    J = np.asarray(inertia, dtype=float)
    key = J.tobytes() if J.shape == (3, 3) else b''
    hit = _INERTIA_CACHE.get(key)
    if hit is not None:
        return hit
    J = _inertia(J)
    Jinv = np.linalg.inv(J)
    if not np.all(np.isfinite(Jinv)):
        raise InvalidInertia('inertia out of range (its inverse is not finite)')
    if len(_INERTIA_CACHE) >= _INERTIA_CACHE_MAX:
        _INERTIA_CACHE.clear()
    J.setflags(write=False)
    Jinv.setflags(write=False)
    _INERTIA_CACHE[key] = (J, Jinv)
    return J, Jinv


def _scaled_blocks(
    J: np.ndarray, Jinv: np.ndarray, R: np.ndarray, Dhat: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """
    Blocks of A/ω0 in (δφ, δΩ = δω/ω0), τ = ω0 t; Dhat = D/ω0 (kg·m²) or None.

    Returns (A_pp, A_wp, A_ww) of the damped system (A_pφ-ω block is I), then the
    undamped (A_wp_u, A_ww_u) and [y]×.
    """
    y = R[:, 1, :]
    z = R[:, 2, :]
    Sy, Sz, SJy, SJz = skew(np.stack((y, z, y @ J, z @ J)))
    A_wp_u = Jinv @ (3.0 * ((Sz @ J - SJz) @ Sz))
    A_ww_u = Jinv @ (SJy - Sy @ J)
    if Dhat is None:
        return -Sy, A_wp_u, A_ww_u, A_wp_u, A_ww_u, Sy
    JiD = Jinv @ Dhat
    return -Sy, A_wp_u + JiD @ Sy, A_ww_u - JiD, A_wp_u, A_ww_u, Sy


def _assemble(A_pp: np.ndarray, A_wp: np.ndarray, A_ww: np.ndarray) -> np.ndarray:
    n = A_pp.shape[0]
    A = np.empty((n, 6, 6))
    A[:, :3, :3] = A_pp
    A[:, :3, 3:] = np.eye(3)
    A[:, 3:, :3] = A_wp
    A[:, 3:, 3:] = A_ww
    return A


# --------------------------------------------------------------------------- public API


def linearize(
    inertia: ArrayLike,
    torque: ArrayLike,
    mean_motion: float,
    dcm: ArrayLike,
    damping: DampingLike = None,
) -> np.ndarray:
    """
    State matrix A (SI: δφ in rad, δω in rad/s, time in s) at one or a stack of equilibria.

    ``inertia`` (3x3, kg·m²) and ``dcm`` (rows X, Y, Z in the same axes) share one frame;
    ``torque`` (N·m) enters only through the equilibrium and is not used by the formula
    (it is accepted so that the call states the whole problem).  Returns (6, 6) for one
    DCM, (n, 6, 6) for a stack.
    """
    del torque  # constant in body axes: no first-order term (see the module docstring)
    w0 = float(mean_motion)
    J = _inertia(inertia)
    R, single = _as_stack(dcm)
    D = DampingModel.of(damping)
    A_pp, A_wp, A_ww = _scaled_blocks(
        J, np.linalg.inv(J), R, None if D.is_zero else D.matrix / w0
    )[:3]
    A = _assemble(w0 * A_pp, (w0 * w0) * A_wp, w0 * A_ww)
    return A[0] if single else A


@dataclass(frozen=True, eq=False)
class StabilityBatch:
    """Arrays for a stack of n equilibria (see :class:`StabilityResult` for the meaning)."""

    mean_motion: float
    eigenvalues_normalized: np.ndarray  # (n, 6) complex, λ/ω0, decreasing real part
    max_real_part_normalized: np.ndarray  # (n,)
    verdicts: tuple[Verdict, ...]
    #: undamped A/ω0 of the distinct matrices, (m, 6, 6), or its blocks (A_pp, A_wp, A_ww)
    undamped: np.ndarray | tuple[np.ndarray, np.ndarray, np.ndarray]
    back: np.ndarray | None = None  # (n,) equilibrium → distinct matrix (None: identity)
    #: (n,) gyrostat without torque: the potential has a strict minimum on SO(3) (the
    #: sufficient condition (3.3) of seed 001); None where it is not defined (the core path)
    lagrange_stable: np.ndarray | None = None
    #: (n, 2) the interval (lo, hi) of the largest Re λ/ω0 each verdict was decided on
    interval: np.ndarray | None = None

    @cached_property
    def charpoly(self) -> np.ndarray:
        """
        Coefficients a0..a6 (n, 7) of the undamped characteristic polynomial.

        Computed on first use (the node never needs it; reports do).
        """
        A = _assemble(*self.undamped) if isinstance(self.undamped, tuple) else self.undamped
        cp = _charpoly_fast(A) if len(A) else np.empty((0, 7))
        return cp if self.back is None else cp[self.back]

    @property
    def stable_mask(self) -> np.ndarray:
        return np.array([v is Verdict.ASYMPTOTICALLY_STABLE for v in self.verdicts], dtype=bool)

    @property
    def undecided_mask(self) -> np.ndarray:
        return np.array([v is Verdict.UNDECIDED for v in self.verdicts], dtype=bool)

    def results(self) -> list[StabilityResult]:
        w0 = self.mean_motion
        ev = self.eigenvalues_normalized
        evs = ev * w0
        mr = self.max_real_part_normalized
        cp = self.charpoly
        n = len(ev)
        iv = (
            [tuple(r) for r in self.interval.tolist()]
            if self.interval is not None
            else [(math.nan, math.nan)] * n
        )
        return [
            StabilityResult(*fields)
            for fields in zip(
                range(n),
                list(evs),
                list(ev),
                (mr * w0).tolist(),
                mr.tolist(),
                list(cp),
                self.verdicts,
                iv,
            )
        ]


#: Representative of each member of a sign quadruple (see ``assess_batch``), tiled.
_QUADRUPLE_REP = np.tile(np.array([0, 1, 0, 1]), 6)


def _source(
    source: StabilitySource, inertia: ArrayLike | None, mean_motion: float | None
) -> tuple[np.ndarray, np.ndarray, float, np.ndarray]:
    """(J, J⁻¹, ω0, dcm stack) from a DimensionalSolution, an EquilibriumSet or DCMs."""
    sc = getattr(source, 'spacecraft', None)
    if sc is not None:  # DimensionalSolution (or GyrostatSolution: an EquilibriumSolution)
        sol = cast('EquilibriumSolution', source)
        return (
            *_inertia_and_inverse(sc.inertia),
            float(sol.mean_motion),
            np.asarray(sol.equilibria.dcm, float),
        )
    if inertia is None or mean_motion is None:
        raise ValueError(
            "inertia (in the DCMs' frame) and mean_motion are needed unless a DimensionalSolution "
            'is given'
        )
    dcm = getattr(source, 'dcm', source)
    R = np.asarray(dcm, dtype=float).reshape(-1, 3, 3)
    return (*_inertia_and_inverse(inertia), float(mean_motion), R)


@functools.lru_cache(maxsize=16)
def _circular(mean_motion: float) -> TidalEnvironment:
    """Return the circular environment of ω0 (immutable; a node re-assesses at one ω0)."""
    return TidalEnvironment.circular(mean_motion)


def _check_finite_state_matrix(A: np.ndarray, D: DampingModel, w0: float) -> None:
    """
    Check that the linearization (units of ω0) is finite.

    With inertia and ω0 validated, only a damping D out of proportion (D/(ω0·J) overflowing) can
    make it not so.
    """
    if not np.all(np.isfinite(A)):
        raise InvalidDamping(
            f'damping up to {float(np.max(np.abs(D.matrix))):.3g} N·m·s is out of range for this '
            f'spacecraft and ω0 = {w0:.3g} rad/s: D/(ω0·J) overflows the linearization'
        )


def assess_batch(
    source: StabilitySource,
    damping: DampingLike = None,
    *,
    inertia: ArrayLike | None = None,
    mean_motion: float | None = None,
    tol: float = DEFAULT_TOL,
    quadruples: bool | None = None,
    torque: ArrayLike | None = None,
    escalate: int = DEFAULT_ESCALATE,
) -> StabilityBatch:
    """
    Vectorized stability of every equilibrium of ``source`` (see :func:`assess`).

    ``quadruples``: the stack is made of the solver's sign quadruples (y, z), (−y, z),
    (y, −z), (−y, −z), so members 2, 3 share the matrices of 0, 1 and the pairs need not be
    searched; by default taken from the source (``EquilibriumSet.quadruples``).
    ``torque`` (N·m, the DCMs' frame): the equilibria's torque, for the bound of their
    residual (taken from a DimensionalSolution; without it the attitudes are taken as
    equilibria to a residual of a few ε of the torque balance's terms).  ``escalate``: at most
    this many undecided mirror pairs are decided in higher precision (``stability_mp``).
    """
    if torque is None and getattr(source, 'spacecraft', None) is not None:
        torque = cast('EquilibriumSolution', source).torque_body
    J, Jinv, w0, R = _source(source, inertia, mean_motion)
    n = R.shape[0]
    if n == 0:
        return StabilityBatch(w0, np.empty((0, 6), complex), np.empty(0), (), np.empty((0, 6, 6)))
    D = DampingModel.of(damping)
    if quadruples is None:
        eq = getattr(source, 'equilibria', source)
        quadruples = bool(getattr(eq, 'quadruples', False))
    rep = (
        _QUADRUPLE_REP[:n] + np.repeat(np.arange(0, n, 4), 4)[:n]
        if quadruples and n % 4 == 0
        else _pair_representatives(R)
    )
    first = rep == np.arange(n)
    uniq = np.flatnonzero(first)
    Ru = R[uniq]
    with np.errstate(over='ignore', invalid='ignore'):  # checked just below, with the reason
        A_pp, A_wp, A_ww, A_wp_u, A_ww_u, Sy = _scaled_blocks(
            J, Jinv, Ru, None if D.is_zero else D.matrix / w0
        )
        A = _assemble(A_pp, A_wp, A_ww)
    _check_finite_state_matrix(A, D, w0)
    undamped = A if D.is_zero else (A_pp, A_wp_u, A_ww_u)  # assembled only if a0..a6 are asked for
    env = _circular(w0)
    offset, smin = equilibrium_offset(env, J, None, torque, Ru)
    if (
        torque is None
    ):  # no torque to check the balance against: a residual of a few ε of its terms
        offset = (
            ENTRY_ROUNDING
            * EPS
            * (1.0 + 4.0 * float(np.abs(J).sum()))
            * w0
            * w0
            / np.maximum(smin, 0.0)
        )
        offset[~np.isfinite(offset)] = np.inf
    Dm = None if D.is_zero else D.matrix
    F = entry_error(J, Jinv, w0, env.tidal, None, Dm, offset)
    # mirror partners among the distinct matrices (bitwise ones are merged already)
    partner = mirror_partners(Ru)

    def escalate_one(i: int) -> tuple[float, float] | None:
        from .stability_mp import max_real_part_interval_mp

        return max_real_part_interval_mp(
            env, J, None, torque, Dm, Ru[i], float(smin[i]), float(np.abs(A[i]).max())
        )

    try:
        ev, lo, hi, codes = decide(A, F, partner, tol, escalate_one, escalate)
    except np.linalg.LinAlgError as err:
        raise SolverError(f'eigenvalues of the linearization did not converge: {err}') from None
    back = None
    if len(uniq) < n:
        back = (np.cumsum(first) - 1)[rep]
        ev, lo, hi, codes = ev[back], lo[back], hi[back], codes[back]
    mr = ev[:, 0].real
    verdicts = tuple(VERDICT_OF_CODE[c] for c in codes.tolist())
    return StabilityBatch(
        w0, ev, mr, verdicts, undamped, back, interval=np.stack((lo, hi), axis=1)
    )


def assess(
    source: StabilitySource,
    damping: DampingLike = None,
    *,
    inertia: ArrayLike | None = None,
    mean_motion: float | None = None,
    tol: float = DEFAULT_TOL,
) -> list[StabilityResult]:
    """
    Stability of every equilibrium, one :class:`StabilityResult` each (same order).

    ``source``: a ``DimensionalSolution`` (inertia, ω0 and body-frame DCMs taken from it),
    or an ``EquilibriumSet`` / array of DCMs together with ``inertia`` in the DCMs' frame
    (for a principal-frame set: ``np.diag(principal_moments)``) and ``mean_motion``.
    ``damping``: None, a scalar D (N·m·s, D·I) or a 3x3 matrix / :class:`DampingModel` in
    the DCMs' frame.  One ``np.linalg.eigvals`` call over the (n, 6, 6) stack.
    """
    return assess_batch(
        source, damping, inertia=inertia, mean_motion=mean_motion, tol=tol
    ).results()


__all__ = [
    'DEFAULT_ESCALATE',
    'DEFAULT_TOL',
    'VERDICT_OF_CODE',
    'DampingModel',
    'InvalidDamping',
    'StabilityBatch',
    'StabilityResult',
    'Verdict',
    'assess',
    'assess_batch',
    'linearize',
    'verdict_of',
]
