"""Result types shared by every solution path."""

from __future__ import annotations

import enum
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..attitude import pitch_yaw_roll, quaternions_xyzw


def equilibrium_residual(dcm: np.ndarray, a: float, b: float, c: float) -> np.ndarray:
    """Per DCM (principal axes): max of |(2.1) of seed 000| and |D·Dᵀ − I|, shape (n,)."""
    if len(dcm) == 0:
        return np.empty(0)
    y, z = dcm[:, 1], dcm[:, 2]
    eq = np.abs(np.stack([
        y[:, 1] * y[:, 2] - 3.0 * z[:, 1] * z[:, 2] - a,
        y[:, 2] * y[:, 0] - 3.0 * z[:, 2] * z[:, 0] - b,
        y[:, 0] * y[:, 1] - 3.0 * z[:, 0] * z[:, 1] - c,
    ], axis=1)).max(axis=1)
    ortho = np.abs(dcm @ np.transpose(dcm, (0, 2, 1)) - np.eye(3)).max(axis=(1, 2))
    return np.maximum(eq, ortho)


@dataclass(frozen=True, eq=False)
class EquilibriumSet:
    """Equilibria for one (a, b, c).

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
    frame: str = "principal"
    method: str = "spectral"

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

    def rotated(self, body_from_principal: np.ndarray) -> "EquilibriumSet":
        """The same equilibria with DCMs re-expressed in body axes (v_body = P · v_principal)."""
        return EquilibriumSet(self.a, self.b, self.c, self.dcm @ body_from_principal.T,
                              self.degenerate, self.residual, "body", self.method)


class Status(str, enum.Enum):
    """What the equilibrium set of a dimensional problem is."""

    ISOLATED = "isolated"   #: finitely many equilibria (possibly zero of them: see count)
    CONTINUUM = "continuum"  #: a continuous family (equal principal moments); representatives given
    NONE = "none"            #: no equilibrium exists
