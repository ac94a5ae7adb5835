# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""msg_adapters: ROS messages ⇄ core arrays, with validation."""

from __future__ import annotations

import math

from geometry_msgs.msg import Inertia, Quaternion, Vector3
from msg_adapters import (
    inertia_from_msg,
    inertia_to_msg,
    InvalidMessage,
    quaternion_from_msg,
    quaternion_to_msg,
    vector_from_msg,
    vector_to_msg,
)
import numpy as np
import pytest
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.solve import solve


def test_vector_round_trip_and_rejection():
    v = vector_from_msg(vector_to_msg([1e-7, -2.5e-7, 0.0]))
    np.testing.assert_array_equal(v, [1e-7, -2.5e-7, 0.0])
    with pytest.raises(InvalidMessage, match='non-finite'):
        vector_from_msg(Vector3(x=math.nan, y=0.0, z=0.0), 'torque')


def test_inertia_uses_the_tensor_entries_of_geometry_msgs():
    msg = Inertia(m=12.0, ixx=10.2, ixy=0.05, ixz=-0.03, iyy=11.5, iyz=0.02, izz=1.8)
    J = inertia_from_msg(msg)
    assert J[0, 1] == J[1, 0] == 0.05 and J[2, 1] == 0.02
    Spacecraft(J)  # physical
    np.testing.assert_array_equal(inertia_from_msg(inertia_to_msg(J)), J)
    with pytest.raises(InvalidMessage):
        inertia_from_msg(Inertia(ixx=math.inf, iyy=1.0, izz=1.0))


def test_quaternions_of_the_solver_survive_the_message():
    q = solve(0.2, -0.1, 0.3).quaternions_xyzw[0]
    np.testing.assert_allclose(quaternion_from_msg(quaternion_to_msg(q)), q, atol=1e-15)
    with pytest.raises(InvalidMessage, match='norm'):
        quaternion_from_msg(Quaternion(x=0.0, y=0.0, z=0.0, w=2.0))
