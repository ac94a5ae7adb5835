# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Property tests (hypothesis) of solve(a, b, c) against the equations themselves."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
from sat_equilibria_ros.core.solve import solve

from ..helpers import abc_of_attitude, same_dcm_sets

coord = st.floats(min_value=-2.2, max_value=2.2, allow_nan=False)
# special values are drawn often: zero, |a| = |b|, simple fractions
special = st.sampled_from([0.0, 0.5, -0.5, 1.0, -1.0, 1.5, -2.0 / 3.0, 2.0 / 3.0])
value = st.one_of(coord, special)


@st.composite
def torques(draw):
    a, b, c = draw(value), draw(value), draw(value)
    if draw(st.booleans()):
        b = draw(st.sampled_from([a, -a]))  # the |a| = |b| special set
    return a, b, c


@settings(max_examples=400, deadline=None)
@given(torques())
def test_count_is_a_multiple_of_four_and_each_dcm_is_an_equilibrium(abc):
    eq = solve(*abc)
    assert eq.count % 4 == 0 and eq.count <= 24
    for D in eq.dcm:
        np.testing.assert_allclose(D @ D.T, np.eye(3), atol=1e-12)
        assert abs(np.linalg.det(D) - 1.0) < 1e-12
        np.testing.assert_allclose(abc_of_attitude(D), abc, atol=1e-10)
    assert eq.count == 0 or eq.residual.max() < 1e-10


def _flip(dcms: np.ndarray, row_y: float, row_z: float) -> np.ndarray:
    out = dcms.copy()
    out[:, 1] *= row_y
    out[:, 2] *= row_z
    out[:, 0] = np.cross(out[:, 1], out[:, 2])  # X = Y × Z stays right-handed
    return out


@settings(max_examples=200, deadline=None)
@given(torques())
def test_sign_flips_of_the_y_and_z_rows_map_equilibria_to_equilibria(abc):
    eq = solve(*abc)
    for sy, sz in ((-1, 1), (1, -1), (-1, -1)):
        assert same_dcm_sets(_flip(eq.dcm, sy, sz), eq.dcm, atol=1e-9)


@settings(max_examples=200, deadline=None)
@given(torques())
def test_body_axis_reflections_are_a_symmetry(abc):
    """
    Conjugating by diag(−1, −1, 1) maps (a, b, c) → (−a, −b, c).

    diag(−1, −1, 1) is a rotation by π about body z.
    """
    a, b, c = abc
    F = np.diag([-1.0, -1.0, 1.0])
    eq = solve(a, b, c)
    mirrored = solve(-a, -b, c)
    assert same_dcm_sets(eq.dcm @ F, mirrored.dcm, atol=1e-9)
