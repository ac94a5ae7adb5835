# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Spacecraft simulators for the ground-simulation graph (DESIGN.md: the ``sim/`` layer).

``frames``: numpy-only conversions between Basilisk's inertial states (N frame: ``sigma_BN``,
``omega_BN_B``, ``r_BN_N``, ``v_BN_N``) and this package's orbital frame and DCM
convention.  ``basilisk_scenario`` / ``basilisk_modules``: the Basilisk plant (spacecraft,
point-mass Earth, gravity gradient, disturbance, damper, slew controller).  Basilisk is
imported only by those two modules, and only when they are imported: importing this
package, or ``frames``, never loads it.  ``require_basilisk()`` turns a missing Basilisk
into one line.
"""

from __future__ import annotations

from ..errors import SatEquilibriaError

#: the Basilisk release this package is tested with (requirements.txt pins it)
BASILISK_VERSION = '2.12.1'


class BasiliskUnavailable(SatEquilibriaError, RuntimeError):
    """Basilisk (the ``bsk`` wheel) cannot be imported; the message says how to get it."""


def require_basilisk() -> str:
    """
    Return the installed Basilisk's version.

    Without one, ``BasiliskUnavailable`` with a one-line reason.
    """
    try:
        from Basilisk.simulation import spacecraft  # noqa: F401
    except Exception as e:  # ImportError, or a broken wheel (OSError of a shared library)
        raise BasiliskUnavailable(
            f'Basilisk cannot be imported ({type(e).__name__}: {e}); install it with '
            f'`.venv/bin/pip install bsk=={BASILISK_VERSION}` or scripts/setup'
        ) from None
    try:
        from importlib.metadata import version

        return version('bsk')
    except Exception:
        return 'unknown'


__all__ = ['BASILISK_VERSION', 'BasiliskUnavailable', 'require_basilisk']
