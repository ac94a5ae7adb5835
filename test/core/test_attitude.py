# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Frame conventions (attitude.py): table (1.1) of seed 000, Hamilton x y z w."""

from __future__ import annotations

import numpy as np
import pytest
from sat_equilibria_ros.core.attitude import (
    cross,
    dcm_from_quaternion_xyzw,
    pitch_yaw_roll,
    quaternions_xyzw,
    rotation_angle,
    skew,
)


def table_1_1(alpha: float, beta: float, gamma: float) -> np.ndarray:
    """Return the direction cosines of (1.1), typed from the seed."""
    ca, sa, cb, sb, cg, sg = (
        np.cos(alpha),
        np.sin(alpha),
        np.cos(beta),
        np.sin(beta),
        np.cos(gamma),
        np.sin(gamma),
    )
    return np.array(
        [
            [ca * cb, sa * sg - ca * sb * cg, sa * cg + ca * sb * sg],
            [sb, cb * cg, -cb * sg],
            [-sa * cb, ca * sg + sa * sb * cg, ca * cg - sa * sb * sg],
        ]
    )


@pytest.mark.parametrize(
    'angles', [(0.3, -0.4, 1.1), (-2.5, 1.2, -0.7), (0.0, 0.0, 0.0), (3.0, -1.5, 2.9)]
)
def test_pitch_yaw_roll_invert_table_1_1(angles):
    D = table_1_1(*angles)
    np.testing.assert_allclose(pitch_yaw_roll(D[None])[0], angles, atol=1e-12)


def test_quaternion_maps_body_vectors_to_orbital_vectors():
    """A yaw of 90° (about orbital Z): body x lies along orbital Y."""
    D = table_1_1(0.0, np.pi / 2, 0.0)
    q = quaternions_xyzw(D[None])[0]
    np.testing.assert_allclose(
        q, [0.0, 0.0, np.sqrt(0.5), np.sqrt(0.5)], atol=1e-15
    )  # Hamilton, w last
    np.testing.assert_allclose(D @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(dcm_from_quaternion_xyzw(q), D, atol=1e-15)


def test_rotation_angle():
    A = table_1_1(0.2, 0.0, 0.0)
    B = table_1_1(0.5, 0.0, 0.0)
    assert rotation_angle(A, B) == pytest.approx(0.3, abs=1e-12)


def test_cross_equals_numpy_and_the_skew_operator():
    rng = np.random.default_rng(4)
    u, v = rng.normal(size=(7, 5, 3)), rng.normal(size=(7, 5, 3))
    assert np.array_equal(cross(u, v), np.cross(u, v))
    assert np.allclose(
        cross(u, v[0, 0]), np.cross(u, v[0, 0]), rtol=0, atol=0
    )  # broadcast a single vector
    assert np.allclose(cross(u, v), (skew(u) @ v[..., None])[..., 0], rtol=1e-15, atol=1e-15)
    with pytest.raises(ValueError, match='length 3'):
        cross(u, np.ones(4))
