# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Test-only helpers: independent of the solver's internals."""

from __future__ import annotations

import numpy as np

from .oracles.multistart import _jac6


def abc_of_attitude(dcm: np.ndarray) -> tuple[float, float, float]:
    """
    Return the (a, b, c) for which ``dcm`` satisfies (2.1) of seed 000.

    ``dcm`` has the rows X, Y, Z in principal axes.
    """
    y, z = dcm[1], dcm[2]
    return (
        float(y[1] * y[2] - 3 * z[1] * z[2]),
        float(y[2] * y[0] - 3 * z[2] * z[0]),
        float(y[0] * y[1] - 3 * z[0] * z[1]),
    )


def contains_dcm(dcms: np.ndarray, target: np.ndarray, atol: float) -> bool:
    return bool(len(dcms)) and bool(np.min(np.abs(dcms - target).max(axis=(1, 2))) < atol)


def same_dcm_sets(a: np.ndarray, b: np.ndarray, atol: float) -> bool:
    """Equal as sets (order-free), with one-to-one matching under ``atol``."""
    if len(a) != len(b):
        return False
    used = np.zeros(len(b), bool)
    for m in a:
        dist = np.abs(b - m).max(axis=(1, 2))
        dist[used] = np.inf
        j = int(np.argmin(dist))
        if dist[j] >= atol:
            return False
        used[j] = True
    return True


def system_jacobian(dcm: np.ndarray) -> np.ndarray:
    """
    6×6 Jacobian of (2.1)+(2.2) of seed 000 in (a21, a22, a23, a31, a32, a33).

    The multistart oracle's own (one definition for the tests).
    """
    return _jac6(np.concatenate([dcm[1], dcm[2]]), 0.0, 0.0, 0.0).astype(float)
