# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Result types shared by every solution path."""

from __future__ import annotations

from dataclasses import dataclass
import enum
from functools import cached_property
from typing import Protocol, TYPE_CHECKING, TypeAlias

import numpy as np

from ..attitude import pitch_yaw_roll, quaternions_xyzw

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from ..model import Spacecraft


def equilibrium_residual(dcm: np.ndarray, a: float, b: float, c: float) -> np.ndarray:
    """
    Per DCM (principal axes): max of |(2.1) of seed 000| and |D·Dᵀ − I|, shape (n,).

    (2.1) says that S = y yᵀ − 3 z zᵀ has the off-diagonals S23 = a, S13 = b, S12 = c.
    """
    if len(dcm) == 0:
        return np.empty(0)
    y, z = dcm[:, 1, :, None], dcm[:, 2, :, None]
    S = y * np.transpose(y, (0, 2, 1)) - 3.0 * (z * np.transpose(z, (0, 2, 1)))
    eq = np.abs(S[:, _ROW, _COL] - (a, b, c)).max(axis=1)
    ortho = np.abs(dcm @ np.transpose(dcm, (0, 2, 1)) - _EYE).max(axis=(1, 2))
    result: np.ndarray = np.maximum(eq, ortho)
    return result


_ROW = np.array([1, 0, 0])
_COL = np.array([2, 2, 1])
_EYE = np.eye(3)


@dataclass(frozen=True, eq=False)
class EquilibriumSet:
    """
    Equilibria for one (a, b, c).

    ``dcm[i]`` has rows = orbital axes X, Y, Z expressed in the axes named by ``frame``
    (``"principal"`` or ``"body"``): v_orbital = dcm[i] · v_frame.  ``degenerate[i]``
    flags an equilibrium where two or more solutions merge (fold/cusp), or a member of a
    continuum.  ``residual[i]`` is the dimensionless residual of (2.1)+(2.2) of seed 000.
    """

    a: float
    b: float
    c: float
    dcm: np.ndarray
    degenerate: np.ndarray
    residual: np.ndarray
    frame: str = 'principal'
    method: str = 'spectral'
    #: True when ``dcm`` is made of sign quadruples (y, z), (−y, z), (y, −z), (−y, −z) in
    #: that order, as the spectral solver emits them (stability uses it to halve its work).
    quadruples: bool = False

    @property
    def count(self) -> int:
        return int(self.dcm.shape[0])

    @cached_property
    def quaternions_xyzw(self) -> np.ndarray:
        """Hamilton (x, y, z, w), w ≥ 0, of v_orbital = R · v_frame, shape (n, 4)."""
        return quaternions_xyzw(self.dcm)

    @cached_property
    def pitch_yaw_roll(self) -> np.ndarray:
        """α, β, γ of table (1.1) of seed 000 for the ``frame`` axes, radians, shape (n, 3)."""
        return pitch_yaw_roll(self.dcm)

    def rotated(self, body_from_principal: np.ndarray) -> EquilibriumSet:
        """
        Return the same equilibria with DCMs re-expressed in body axes.

        P = ``body_from_principal``: v_body = P · v_principal.
        """
        return EquilibriumSet(
            self.a,
            self.b,
            self.c,
            self.dcm @ body_from_principal.T,
            self.degenerate,
            self.residual,
            'body',
            self.method,
            self.quadruples,
        )


class Status(str, enum.Enum):
    """What the equilibrium set of a dimensional problem is."""

    ISOLATED = 'isolated'  #: finitely many equilibria (possibly zero of them: see count)
    CONTINUUM = (
        'continuum'  #: a continuous family (equal principal moments); representatives given
    )
    NONE = 'none'  #: no equilibrium exists
    #: a solver could not prove its list complete (gyrostat homotopy without a certificate):
    #: the listed equilibria exist, others may be missing — an error, never "none"
    INCOMPLETE = 'incomplete'


class EquilibriumSolution(Protocol):
    """
    What every dimensional solve answers with, whichever the solver.

    ``DimensionalSolution`` (seed 000) or the gyrostat's ``GyrostatSolution`` (seed 001) — the
    advisor's contract for a solution (its DCMs in the user's body frame).
    """

    @property
    def spacecraft(self) -> Spacecraft: ...
    @property
    def torque_body(self) -> np.ndarray: ...
    @property
    def mean_motion(self) -> float: ...
    @property
    def status(self) -> Status: ...
    @property
    def equilibria(self) -> EquilibriumSet: ...
    @property
    def torque_residual(self) -> np.ndarray: ...
    @property
    def message(self) -> str: ...
    @property
    def count(self) -> int: ...


#: what ``stability.assess`` and ``assess_batch`` take: a solution (inertia, ω0, body-frame DCMs
#: and torque from it), an ``EquilibriumSet`` or DCMs (with the inertia in their frame and ω0)
StabilitySource: TypeAlias = 'EquilibriumSolution | EquilibriumSet | ArrayLike'
