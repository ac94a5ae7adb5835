# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The package's exceptions.

One base class, so callers (the CLI, the node) can tell an error of ours, with a reason fit for a
user, from a bug.

* input errors are also ``ValueError`` (they are bad values: an inertia that is not a
  physical tensor, a torque that overflows the dimensionless form, an unreadable log ...);
* ``SolverError`` is a failure of a solver on inputs that passed validation: never to be
  reported as "no equilibria" (the node makes it an ERROR and withdraws its target);
* ``RecorderError`` is a failure to record (a path that cannot be written, a full disk).

The CLI maps every ``SatEquilibriaError`` to a one-line message: exit code 2 for bad input
(``ValueError`` kinds), 3 for a solver failure, 1 for a recording failure.
"""

from __future__ import annotations


class SatEquilibriaError(Exception):
    """Base class of every error this package raises on purpose; the message says why."""


class InputError(SatEquilibriaError, ValueError):
    """An input that cannot be used (the reason is the message)."""


class InvalidInertia(InputError):
    """
    The inertia tensor is not physical.

    It is not symmetric, not positive definite, out of range, ...
    """


class InvalidDamping(InputError):
    """The damping matrix is not finite, symmetric and positive semidefinite, or out of range."""


class UsageError(InputError):
    """Bad command-line input: reported on stderr with exit code 2."""


class LogError(InputError):
    """A log file that cannot be read (not MCAP, damaged beyond the readable part, hostile)."""


class SolverError(SatEquilibriaError, RuntimeError):
    """A solver failed on inputs that passed validation (not "no equilibria")."""


class RecorderError(SatEquilibriaError, RuntimeError):
    """Recording failed or is suspended (unwritable path, full disk); the reason is the message."""


__all__ = [
    'InputError',
    'InvalidDamping',
    'InvalidInertia',
    'LogError',
    'RecorderError',
    'SatEquilibriaError',
    'SolverError',
    'UsageError',
]
