# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The element-wise error bound on a computed state matrix that ``verdicts.eigen_bounds`` needs.

How wrong can a computed state matrix be?  The bound is for the linearization of
``stability.py`` and ``gyrostat/stability.py`` in units of ω0 (issue 17):

    A/ω0 = [[ −[y]×,                                       I                          ],
            [ J⁻¹(3 Σ h_i([v_i]×J − [Jv_i]×)[v_i]× + D̂[y]×),  J⁻¹(([Jy]× − [y]×J) + [k̂]× − D̂) ]]

(v_i = R0ᵀ u_i, H = Σ h_i u_i u_iᵀ the tidal tensor, D̂ = D/ω0, k̂ = k/ω0; the circular
orbit is H = Z Zᵀ).  Two sources, each bounded per block (every entry of a block is at most
its spectral norm, which the Frobenius norm bounds):

* rounding as the entries are formed: ≲ c ε (1 + κ(J)) ‖J⁻¹‖ ‖N‖ for the lower blocks
  J⁻¹ N (the inverse of J carries κ(J) ε; the products a few ε);
* the equilibrium's offset δφ (radians) from the true equilibrium, which moves every
  entry that depends on the attitude: the upper-left block by δφ, the lower-left by
  ‖J⁻¹‖ (36 ‖H‖ ‖J‖ + ‖D̂‖) δφ, the lower-right by 2 ‖J⁻¹‖ ‖J‖ δφ (each term is at most
  bilinear in unit vectors that move by δφ; the factors are the terms' norms).

δφ comes from the torque balance (``environment.equilibrium_residual``): the residual r
(N·m) plus the rounding of its own evaluation, over the smallest singular value of its
Jacobian K (the static stiffness, N·m/rad, analytic): δφ ≲ |r| / σ_min(K).
Near a fold σ_min → 0 and δφ grows: the verdict becomes undecided there, as it must.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .attitude import skew

if TYPE_CHECKING:
    from .environment import TidalEnvironment
from .verdicts import ENTRY_ROUNDING, EPS


def _norm(M: ArrayLike) -> float:
    """
    Frobenius norm.

    An upper bound of the spectral norm (every bound here stays valid), and cheap (no SVD).
    """
    a = np.asarray(M, dtype=float)
    return float(np.sqrt(np.sum(a * a)))


def equilibrium_offset(
    environment: TidalEnvironment,
    inertia: ArrayLike,
    rotor_momentum: ArrayLike | None,
    torque: ArrayLike | None,
    dcm: ArrayLike,
) -> tuple[np.ndarray, np.ndarray]:
    """
    (δφ, σ_min).

    Δφ (rad, shape (n,)) ≥ the distance of each attitude ``dcm`` (n, 3, 3) from the true
    equilibrium of the torque balance, to first order (module docstring), ∞ where the stiffness is
    singular to working precision; σ_min (N·m/rad) a lower bound of the stiffness's smallest
    singular value.

    The stiffness is analytic (a difference quotient cannot see a soft direction beside a
    large rotor term: its rounding is ε ω0 |k| / h): with R = R0 exp([φ]×) every row moves
    as v → v + [v]× φ, so

        K = ω0² ([y]×J − [Jy]×)[y]× − ω0 [k]×[y]× − 3 ω0² Σ h_i ([v_i]×J − [Jv_i]×)[v_i]×.
    """
    R = np.asarray(dcm, dtype=float).reshape(-1, 3, 3)
    n = len(R)
    if n == 0:
        return np.empty(0), np.empty(0)
    J = np.asarray(inertia, dtype=float)
    k = np.zeros(3) if rotor_momentum is None else np.asarray(rotor_momentum, dtype=float)
    T = np.zeros(3) if torque is None else np.asarray(torque, dtype=float)
    env = environment
    w0 = env.mean_motion
    with np.errstate(all='ignore'):
        r = env.equilibrium_residual(R, J, k, T)  # (n, 3)
        nJ = _norm(J)
        terms = w0 * w0 * nJ * (1.0 + 6.0 * _norm(env.tidal)) + w0 * _norm(k) + _norm(T)
        # rounding of the residual's own evaluation: a few ε of the size of its terms
        slack = ENTRY_ROUNDING * EPS * terms
        K = stiffness(env, J, k, R)
        # σ_min less the error of forming K and of the SVD (a few ε of the terms' size)
        smin = np.linalg.svd(K, compute_uv=False)[:, -1] - 4.0 * slack
        off = (np.linalg.norm(r, axis=1) + slack) / smin
    off[~(smin > 0) | ~np.isfinite(off)] = np.inf
    return off, smin


def stiffness(
    environment: TidalEnvironment,
    inertia: ArrayLike,
    rotor_momentum: ArrayLike | None,
    dcm: ArrayLike,
) -> np.ndarray:
    """
    Return K = ∂r/∂φ (n, 3, 3), N·m/rad, of the torque balance r (``equilibrium_residual``).

    At the attitudes ``dcm`` (n, 3, 3) under R = R0 exp([φ]×) (``equilibrium_offset``'s
    formula).
    """
    R = np.asarray(dcm, dtype=float).reshape(-1, 3, 3)
    J = np.asarray(inertia, dtype=float)
    k = np.zeros(3) if rotor_momentum is None else np.asarray(rotor_momentum, dtype=float)
    w0 = environment.mean_motion
    y = R[:, 1, :]
    Sy, SJy = skew(y), skew(y @ J.T)
    K: np.ndarray = w0 * w0 * (Sy @ J - SJy) @ Sy - w0 * skew(k) @ Sy
    hv, U = _tidal_eig(environment.tidal)
    for hi, ui in zip(hv, U.T):
        if hi == 0.0:
            continue
        v = R.transpose(0, 2, 1) @ ui
        Sv = skew(v)
        K = K - 3.0 * w0 * w0 * hi * (Sv @ J - skew(v @ J.T)) @ Sv
    return K


_TIDAL_EIG: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}


def _tidal_eig(H: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigh of the tidal tensor, memoized (one environment per node)."""
    key = np.asarray(H, dtype=float).tobytes()
    hit = _TIDAL_EIG.get(key)
    if hit is None:
        if len(_TIDAL_EIG) > 32:
            _TIDAL_EIG.clear()
        hit = _TIDAL_EIG[key] = np.linalg.eigh(np.asarray(H, dtype=float))
    return hit


def entry_error(
    inertia: ArrayLike,
    inertia_inverse: ArrayLike,
    mean_motion: float,
    tidal: ArrayLike,
    rotor_momentum: ArrayLike | None,
    damping_matrix: ArrayLike | None,
    offset: np.ndarray,
    eps: float = EPS,
) -> np.ndarray:
    """
    Return the element-wise bound (n, 6, 6) on the error of A/ω0 (module docstring).

    For the equilibria whose offsets δφ are ``offset`` (n,); ``eps`` the unit roundoff of the
    arithmetic the entries were formed in (0: offsets only).
    """
    nJ = _norm(inertia)
    nJi = _norm(inertia_inverse)
    w0 = float(mean_motion)
    nH = _norm(tidal)
    nk = 0.0 if rotor_momentum is None else _norm(rotor_momentum) / w0
    nD = 0.0 if damping_matrix is None else _norm(damping_matrix) / w0
    kappa_J = nJ * nJi
    gamma = ENTRY_ROUNDING * eps * (1.0 + kappa_J) * nJi
    round_wp = gamma * (12.0 * nH * nJ + nD)
    round_ww = gamma * (2.0 * nJ + nk + nD)
    d = np.asarray(offset, dtype=float)[:, None, None]
    F = np.zeros((len(offset), 6, 6))
    F[:, :3, :3] = d * 1.0
    F[:, 3:, :3] = round_wp + d * nJi * (36.0 * nH * nJ + nD)
    F[:, 3:, 3:] = round_ww + d * 2.0 * nJi * nJ
    return F


__all__ = ['entry_error', 'equilibrium_offset', 'stiffness']
