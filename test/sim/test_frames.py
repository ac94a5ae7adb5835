# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``sim.frames`` against Basilisk's own conversions, and the lazy import of Basilisk."""

from __future__ import annotations

import subprocess
import sys

from Basilisk.utilities import RigidBodyKinematics as rbk
import numpy as np
from sat_equilibria_ros.sim.frames import (
    attitude_from_bn,
    bn_from_attitude,
    C_HO,
    circular_orbit_state,
    dcm_to_mrp,
    hill_from_target,
    mrp_to_dcm,
    orbital_from_inertial,
)


def test_mrp_conversions_are_basilisks():
    rng = np.random.default_rng(7)
    for _ in range(20):
        s = rng.uniform(-0.9, 0.9, 3) / np.sqrt(3)
        assert np.allclose(mrp_to_dcm(s), rbk.MRP2C(s), atol=1e-15)
        assert np.allclose(dcm_to_mrp(rbk.MRP2C(s)), np.ravel(rbk.C2MRP(rbk.MRP2C(s))), atol=1e-14)


def test_the_orbital_frame_is_basilisks_hill_frame_permuted():
    r, v = circular_orbit_state(3.986004418e14, 6878137.0, 0.9, 0.4, 1.3)
    ON = orbital_from_inertial(r, v)
    assert np.allclose(ON[2], r / np.linalg.norm(r))  # Z radial outward
    assert np.allclose(ON[0], v / np.linalg.norm(v))  # X along the velocity (circular)
    assert np.allclose(ON[1], np.cross(r, v) / np.linalg.norm(np.cross(r, v)))  # Y orbit normal
    HN = np.array([ON[2], ON[0], ON[1]])  # hillPoint's rows i_r, i_θ, i_h
    assert np.allclose(C_HO @ ON, HN)
    R = rbk.MRP2C([0.1, -0.2, 0.3]).T  # some attitude C_{O←B}
    BN = bn_from_attitude(R, r, v)
    assert np.allclose(attitude_from_bn(BN, r, v), R)
    assert np.allclose(hill_from_target(R), HN @ BN.T)  # [H B] = [HN][NB]


def test_importing_the_sim_layer_and_its_frames_loads_no_basilisk():
    code = (
        'import sys, sat_equilibria_ros.sim, sat_equilibria_ros.sim.frames\n'
        "print(sorted(m for m in sys.modules if m.startswith('Basilisk')))"
    )
    p = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and p.stdout.strip() == '[]', p.stderr
