# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Frames between Basilisk's inertial states and this package's orbital frame (numpy only).

Basilisk (its naming, ``[XY]`` maps Y-frame components to X-frame components):
``sigma_BN`` ↔ ``[BN]`` (v_B = [BN] v_N), ``omega_BN_B`` the body's inertial rate in body
axes (rad/s), ``r_BN_N`` / ``v_BN_N`` position (m) and velocity (m/s) in the inertial N frame.
Basilisk's Hill frame H (``hillPoint``): rows of ``[HN]`` are i_r (radial outward),
i_θ = i_h × i_r (along-track), i_h (orbit normal).

This package (``core.attitude``): the orbital frame O has X along the orbital velocity
(= i_θ on a circular orbit), Y the orbit normal (= i_h), Z radial outward (= i_r); an
attitude is R = C_{O←B} (rows = orbital X, Y, Z in body axes, v_O = R v_B).  Hence

    [ON] = rows (i_θ, i_h, i_r),   R = [ON] [BN]ᵀ,   [BN] = Rᵀ [ON],   [HO] = C_HO below,

and the reference body frame B* of a target R* seen from the Hill frame is [H B*] = C_HO R*
(Basilisk's ``attTrackingError.sigma_R0R`` with R0 = the Hill frame).
"""

from __future__ import annotations

import numpy as np

#: v_H = C_HO v_O: orbital X = i_θ (Hill row 1), Y = i_h (row 2), Z = i_r (row 0)
C_HO = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def orbital_from_inertial(r_N, v_N) -> np.ndarray:
    """[ON] (rows = orbital X, Y, Z in inertial components) of a position/velocity (m, m/s)."""
    r = np.asarray(r_N, dtype=float).reshape(3)
    v = np.asarray(v_N, dtype=float).reshape(3)
    i_r = r / np.linalg.norm(r)
    h = np.cross(r, v)
    i_h = h / np.linalg.norm(h)
    i_t = np.cross(i_h, i_r)
    return np.array([i_t, i_h, i_r])


def orbital_rate_inertial(r_N, v_N) -> np.ndarray:
    """ω_{O/N} in inertial components (rad/s): (r × v)/|r|² (the orbit's true-anomaly rate)."""
    r = np.asarray(r_N, dtype=float).reshape(3)
    return np.cross(r, np.asarray(v_N, dtype=float).reshape(3)) / float(r @ r)


def attitude_from_bn(BN, r_N, v_N) -> np.ndarray:
    """Return this package's R = C_{O←B} = [ON] [BN]ᵀ from Basilisk's [BN] and the orbit state."""
    return orbital_from_inertial(r_N, v_N) @ np.asarray(BN, dtype=float).T


def bn_from_attitude(R, r_N, v_N) -> np.ndarray:
    """Basilisk's [BN] = Rᵀ [ON] of an attitude R = C_{O←B} at the orbit state (r_N, v_N)."""
    return np.asarray(R, dtype=float).T @ orbital_from_inertial(r_N, v_N)


def hill_from_target(R_target) -> np.ndarray:
    """[H B*] = C_HO R*: the target body frame B* in Hill components (``sigma_R0R``'s DCM)."""
    return C_HO @ np.asarray(R_target, dtype=float)


def omega_relative(omega_BN_B, BN, r_N, v_N) -> np.ndarray:
    """
    ω_rel = ω_{B/N} − [BN] ω_{O/N} (body axes, rad/s).

    The body rate relative to the orbital frame, the rate the damper acts on (``core.stability``:
    ω_rel = ω − ω0 y).
    """
    w_ON_N = orbital_rate_inertial(r_N, v_N)
    return np.asarray(omega_BN_B, dtype=float).reshape(3) - np.asarray(BN, dtype=float) @ w_ON_N


def circular_orbit_state(
    mu: float,
    radius_m: float,
    inclination_rad: float = 0.0,
    raan_rad: float = 0.0,
    argument_of_latitude_rad: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """(r_N, v_N) on a circular orbit of radius ``radius_m`` (m) about a body of μ (m³/s²)."""
    u, i, raan = argument_of_latitude_rad, inclination_rad, raan_rad
    p = np.array([np.cos(u), np.sin(u), 0.0])  # in the orbit plane's perifocal-like frame
    t = np.array([-np.sin(u), np.cos(u), 0.0])
    Rz_O = np.array(
        [[np.cos(raan), -np.sin(raan), 0.0], [np.sin(raan), np.cos(raan), 0.0], [0.0, 0.0, 1.0]]
    )
    Rx_i = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(i), -np.sin(i)], [0.0, np.sin(i), np.cos(i)]])
    M = Rz_O @ Rx_i
    speed = float(np.sqrt(mu / radius_m))
    return M @ p * radius_m, M @ t * speed


def mrp_to_dcm(sigma) -> np.ndarray:
    """
    Basilisk's ``MRP2C``.

    The DCM [BN] of the MRP σ_BN (Schaub & Junkins (3.153)), C = I + (8 [σ×]² − 4 (1 − σ²) [σ×]) /
    (1 + σ²)².
    """
    s = np.asarray(sigma, dtype=float).reshape(3)
    S = np.array([[0.0, -s[2], s[1]], [s[2], 0.0, -s[0]], [-s[1], s[0], 0.0]])
    n2 = float(s @ s)
    return np.eye(3) + (8.0 * S @ S - 4.0 * (1.0 - n2) * S) / (1.0 + n2) ** 2


def dcm_to_mrp(C) -> np.ndarray:
    """
    Basilisk's ``C2MRP`` (shadow set chosen so that |σ| ≤ 1): the MRP of a DCM [BN].

    Basilisk's C(σ) is scipy's active rotation matrix of −σ, hence the sign.
    """
    from scipy.spatial.transform import Rotation

    return -Rotation.from_matrix(np.asarray(C, dtype=float)).as_mrp()
