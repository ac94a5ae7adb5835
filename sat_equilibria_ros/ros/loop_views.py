# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
What the node shows of its decision loop: read-only views for its owner, tests and the demo.

``AdvisorWiring`` takes them in (a mixin, as ``Inputs``, ``Publishing`` and ``ParameterWiring``):
each is the loop's own value, or an empty one while the node has no loop (a lifecycle node not
yet configured).
"""

from __future__ import annotations

from collections import Counter

from ._mixin import NodeMixin


class LoopViews(NodeMixin):
    """The loop's state, engine, counts and latest advice; the node's names (module docstring)."""

    @property
    def state(self):
        return None if self.loop is None else self.loop.state

    @property
    def engine(self):
        return None if self.loop is None else self.loop.engine

    @property
    def active(self) -> bool:
        return self.loop is not None and self.loop.active

    @property
    def rejected(self) -> Counter[str]:
        return Counter() if self.loop is None else self.loop.rejected

    @property
    def received(self) -> Counter[str]:
        return Counter() if self.loop is None else self.loop.received

    @property
    def solve_failures(self) -> int:
        return 0 if self.loop is None else self.loop.solve_failures

    @property
    def last_rejection(self) -> str:
        return '' if self.loop is None else self.loop.last_rejection

    @property
    def last_advice(self):
        return None if self.loop is None else self.loop.last_advice

    @property
    def target_valid(self) -> bool:
        return self.loop is not None and self.loop.target_valid

    @property
    def _confidence_job(self):
        f = None if self.loop is None else self.loop._follow
        return None if f is None else f.job

    @property
    def idle(self) -> bool:
        """
        Whether nothing is pending.

        No input waits in the inbox, no solve is deferred, no follow-up of the latest
        decision is still to come.
        """
        return self.loop is None or (not getattr(self, '_inbox', None) and self.loop.idle)

    @property
    def full_name(self) -> str:
        """Fully qualified name of the node: it names its /diagnostics statuses."""
        return self.get_fully_qualified_name()

    @property
    def hardware_id(self) -> str:
        return str(self._param('diagnostics.hardware_id')) or self.full_name


__all__ = ['LoopViews']
