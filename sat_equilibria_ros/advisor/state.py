"""What is in force: the input gate shared by the node and the offline replay (no ROS).

Each input is validated (frame, stamp, values, and the derived quantities of it with the
other inputs in force) before it may replace the one in force; a failed solve puts back the
inputs of the last successful one.  Torque N·m and rotor momentum N·m·s in body axes,
inertia kg·m² in body axes, attitude a DCM body → orbital; stamps and clocks in ns.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..core.model import Spacecraft
from ..errors import InputError
from .engine import Advice, AdvisorEngine


@dataclass
class InputSlot:
    """The last accepted value of one input, its header stamp and its arrival time (ns)."""

    value: Any = None
    stamp_ns: int | None = None
    received_ns: int | None = None


#: Default largest lead of an input's header stamp over the clock of the receiver, s.
FUTURE_TOLERANCE_S = 2.0


class AdvisorState:
    """Input gating shared by the node and the offline replay (no ROS).

    ``offer_*`` validate one input (frame id, stamp, values are already arrays; the input
    together with the others in force must give finite derived quantities — the
    dimensionless torque, the reduced rotor momentum), store it and say whether the advice
    must be recomputed; an ``InputError``/``ValueError`` rejects it and leaves the last good
    state untouched.  Stamps (ns, the header stamps) must not be older than the last
    accepted one of the same input, nor ahead of ``now_ns`` (the receiver's clock: ROS or
    simulated time) by more than ``future_tolerance_ns``; after the clock jumps back (a
    /clock reset, a bag looping) a last stamp that now lies in the future no longer blocks
    the input.  ``advise`` solves; if that fails, ``rollback`` restores the inputs of the
    last successful solve (a failing input never becomes the state).
    Torque: N·m, body axes.  Inertia: kg·m², body axes.  Attitude: DCM body → orbital.
    """

    REQUIRED = ("disturbance_torque", "inertia")

    def __init__(self, engine: AdvisorEngine, body_frame_id: str, orbital_frame_id: str,
                 future_tolerance_ns: int = int(FUTURE_TOLERANCE_S * 1e9)) -> None:
        self.engine = engine
        self.body_frame_id = body_frame_id
        self.orbital_frame_id = orbital_frame_id
        self.future_tolerance_ns = int(future_tolerance_ns)
        self.torque, self.inertia, self.attitude = InputSlot(), InputSlot(), InputSlot()
        self.rotor = InputSlot()  # optional gyrostat rotor momentum, N·m·s, body axes
        self.time_jumps = 0  # times a last stamp was found ahead of the clock (clock reset)
        self._good: dict[str, InputSlot] | None = None  # the inputs of the last successful solve

    @property
    def slots(self) -> dict[str, InputSlot]:
        """Input name (the topic's leaf) → slot."""
        return {"disturbance_torque": self.torque, "inertia": self.inertia, "attitude": self.attitude,
                "rotor_momentum": self.rotor}

    @property
    def ready(self) -> bool:
        """True once a valid torque and a valid inertia have arrived."""
        return self.torque.value is not None and self.inertia.value is not None

    @property
    def newest_stamp_ns(self) -> int:
        return max(s.stamp_ns for s in (self.torque, self.inertia, self.attitude, self.rotor) if s.stamp_ns is not None)

    def stale(self, now_ns: int, timeout_ns: int) -> list[str]:
        """Required inputs (torque, inertia) missing or received more than ``timeout_ns`` before
        ``now_ns`` (``timeout_ns`` ≤ 0: nothing is ever stale, only missing)."""
        out = []
        for name in self.REQUIRED:
            slot = self.slots[name]
            if slot.received_ns is None or (timeout_ns > 0 and now_ns - slot.received_ns > timeout_ns):
                out.append(name)
        return out

    def offer_torque(self, torque: np.ndarray, frame_id: str, stamp_ns: int, now_ns: int = 0) -> bool:
        self._frame(frame_id, self.body_frame_id, "body_frame_id")
        T = np.asarray(torque, dtype=float)
        if self.inertia.value is not None:
            self.engine.check_inputs(self.inertia.value, T, self.rotor.value)
        return self._store(self.torque, T, stamp_ns, now_ns)

    def offer_inertia(self, inertia: np.ndarray, frame_id: str, stamp_ns: int, now_ns: int = 0) -> bool:
        self._frame(frame_id, self.body_frame_id, "body_frame_id")
        sc = self.engine.spacecraft(inertia)
        if self.torque.value is not None:
            self.engine.check_inputs(sc, self.torque.value, self.rotor.value)
        return self._store(self.inertia, sc, stamp_ns, now_ns)

    def offer_attitude(self, dcm: np.ndarray, frame_id: str, stamp_ns: int, now_ns: int = 0) -> bool:
        self._frame(frame_id, self.orbital_frame_id, "orbital_frame_id")
        return self._store(self.attitude, np.asarray(dcm, dtype=float), stamp_ns, now_ns)

    def offer_rotor_momentum(self, momentum: np.ndarray, frame_id: str, stamp_ns: int, now_ns: int = 0) -> bool:
        self._frame(frame_id, self.body_frame_id, "body_frame_id")
        k = np.asarray(momentum, dtype=float)
        if self.inertia.value is not None and self.torque.value is not None:
            self.engine.check_inputs(self.inertia.value, self.torque.value, k)
        return self._store(self.rotor, k, stamp_ns, now_ns)

    def advise(self) -> Advice:
        """Solve with the inputs in force; on success they become the last good state."""
        advice = self.engine.advise(self.inertia.value, self.torque.value, self.attitude.value, self.rotor.value)
        self._good = {name: replace(slot) for name, slot in self.slots.items()}
        return advice

    def rollback(self) -> list[str]:
        """After a failed ``advise``: restore the inputs of the last successful solve (or none).
        Returns the names of the inputs that were put back."""
        changed = []
        for name, slot in self.slots.items():
            good = self._good.get(name, InputSlot()) if self._good is not None else InputSlot()
            if slot.stamp_ns != good.stamp_ns or slot.value is not good.value:
                changed.append(name)
            slot.value, slot.stamp_ns, slot.received_ns = good.value, good.stamp_ns, good.received_ns
        return changed

    @staticmethod
    def _frame(frame_id: str, want: str, parameter: str) -> None:
        if frame_id != want:
            raise InputError(f"frame_id {frame_id!r} is not {parameter} {want!r}")

    def _store(self, slot: InputSlot, value, stamp_ns: int, now_ns: int) -> bool:
        if stamp_ns > now_ns + self.future_tolerance_ns:
            raise InputError(f"stamp {stamp_ns / 1e9:.9f} s is {(stamp_ns - now_ns) / 1e9:.3g} s ahead of the clock "
                             f"({now_ns / 1e9:.9f} s; tolerance {self.future_tolerance_ns / 1e9:g} s)")
        if slot.stamp_ns is not None and stamp_ns < slot.stamp_ns:
            if slot.stamp_ns > now_ns + self.future_tolerance_ns:
                self.time_jumps += 1  # the clock went back (a reset): the old order no longer holds
            else:
                raise InputError(f"stamp {stamp_ns} ns is older than the last accepted {slot.stamp_ns} ns")
        changed = slot.value is None or not _same(slot.value, value)
        slot.value, slot.stamp_ns, slot.received_ns = value, stamp_ns, now_ns
        return changed and self.ready


def _same(a, b) -> bool:
    if isinstance(a, Spacecraft):
        return np.array_equal(a.inertia, b.inertia)
    return np.array_equal(a, b)


