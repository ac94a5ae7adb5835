# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
What is in force: the input gate shared by the node and the offline replay (no ROS).

Each input is validated (frame, stamp, values, and the derived quantities of it with the
other inputs in force) before it may replace the one in force; a failed solve drops the
input that made it fail and keeps the others.  Torque N·m and rotor momentum N·m·s in body
axes, inertia kg·m² in body axes, attitude a DCM body → orbital; stamps and clocks in ns.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .engine import Advice, AdvisorEngine
from ..core.model import Spacecraft
from ..errors import InputError

#: Longest frame id (characters) quoted in a rejection (a hostile one may be megabytes).
QUOTE_MAX = 64


@dataclass
class InputSlot:
    """
    One input: its last accepted value, header stamp and arrival time, and a checked flag.

    The arrival time is in ns, when an input with a newer stamp last arrived: a repeated message
    does not make it fresh.  ``checked``: whether it has been checked together with an inertia
    (torque, rotor momentum).
    """

    value: Any = None
    stamp_ns: int | None = None
    received_ns: int | None = None
    checked: bool = False


#: Default largest lead of an input's header stamp over the clock of the receiver, s.
FUTURE_TOLERANCE_S = 2.0


def _quote(text: str) -> str:
    return (
        repr(text)
        if len(text) <= QUOTE_MAX
        else repr(text[:QUOTE_MAX]) + f'… ({len(text)} characters)'
    )


class AdvisorState:
    """
    Input gating shared by the node and the offline replay (no ROS).

    ``offer_*`` validate one input and store it; they return True when the advice must be
    recomputed (a value changed, or an input came with a newer stamp: the advice's stamp
    follows the newest input, so a steady state keeps being re-advised — cheaply, the solve
    is reused); an ``InputError``/``ValueError`` rejects the input and leaves the state
    untouched.  Rules:

    * frames: torque, inertia, rotor momentum in ``body_frame_id``, attitude in
      ``orbital_frame_id``;
    * stamps (header stamps, ns) not older than the last accepted one of the same input,
      and not ahead of ``now_ns`` (the receiver's clock: ROS or simulated time) by more than
      ``future_tolerance_ns``; ``clock_jumped_back(now_ns)`` (a /clock reset, a bag looping)
      re-bases the arrival times on the new clock and releases the stamp order;
    * derived quantities: a torque and a rotor momentum are checked with the inertia in
      force (dimensionless torque, reduced momentum); one that arrived before any inertia is
      checked when the inertia comes — if that fails, the unchecked input is dropped (it was
      never usable) and reported through ``take_dropped``, while an inertia that fails with
      inputs already checked against another inertia is rejected;
    * ``advise`` solves; when it raises, ``isolate_failure`` finds the input that made it
      fail (the newest first, reverting one at a time) and drops only that one.
    """

    REQUIRED = ('disturbance_torque', 'inertia')

    def __init__(
        self,
        engine: AdvisorEngine,
        body_frame_id: str,
        orbital_frame_id: str,
        future_tolerance_ns: int = int(FUTURE_TOLERANCE_S * 1e9),
    ) -> None:
        self.engine = engine
        self.body_frame_id = body_frame_id
        self.orbital_frame_id = orbital_frame_id
        self.future_tolerance_ns = int(future_tolerance_ns)
        self.torque, self.inertia, self.attitude = InputSlot(), InputSlot(), InputSlot()
        self.rotor = InputSlot()  # optional gyrostat rotor momentum, N·m·s, body axes
        self.time_jumps = 0  # times the clock was found to have gone back
        self._good: dict[str, InputSlot] | None = None  # the inputs of the last successful solve
        self._dropped: list[tuple[str, str]] = []

    @property
    def slots(self) -> dict[str, InputSlot]:
        """Input name (the topic's leaf) → slot."""
        return {
            'disturbance_torque': self.torque,
            'inertia': self.inertia,
            'attitude': self.attitude,
            'rotor_momentum': self.rotor,
        }

    @property
    def ready(self) -> bool:
        """Check whether a valid torque and a valid inertia are in force."""
        return self.torque.value is not None and self.inertia.value is not None

    @property
    def newest_stamp_ns(self) -> int:
        return max((s.stamp_ns for s in self.slots.values() if s.stamp_ns is not None), default=0)

    def stale(self, now_ns: int, timeout_ns: int) -> list[str]:
        """
        Return the required inputs (torque, inertia) that are missing or stale.

        Stale: not renewed (no newer stamp) for more than ``timeout_ns`` before ``now_ns``
        (``timeout_ns`` ≤ 0: nothing is ever stale, only missing).
        """
        out = []
        for name in self.REQUIRED:
            slot = self.slots[name]
            if slot.received_ns is None or (
                timeout_ns > 0 and now_ns - slot.received_ns > timeout_ns
            ):
                out.append(name)
        return out

    def take_dropped(self) -> list[tuple[str, str]]:
        """
        Return (input name, reason) of the inputs in force dropped since the last call.

        Those are an unchecked torque or rotor momentum that the new inertia cannot be used
        with, or a failing input.
        """
        out, self._dropped = self._dropped, []
        return out

    # ----------------------------------------------------------------- offers
    def offer(self, kind: str, value: Any, frame_id: str, stamp_ns: int, now_ns: int = 0) -> bool:
        """``offer_<kind>`` by input name (``events.INPUT_KINDS``)."""
        if kind == 'disturbance_torque':
            return self.offer_torque(value, frame_id, stamp_ns, now_ns)
        if kind == 'inertia':
            return self.offer_inertia(value, frame_id, stamp_ns, now_ns)
        if kind == 'attitude':
            return self.offer_attitude(value, frame_id, stamp_ns, now_ns)
        if kind == 'rotor_momentum':
            return self.offer_rotor_momentum(value, frame_id, stamp_ns, now_ns)
        raise InputError(f'unknown input {kind!r}')

    def offer_torque(
        self, torque: np.ndarray, frame_id: str, stamp_ns: int, now_ns: int = 0
    ) -> bool:
        self._frame(frame_id, self.body_frame_id, 'body_frame_id')
        T = np.asarray(torque, dtype=float)
        self._check_stamp(self.torque, stamp_ns, now_ns)
        checked = self.inertia.value is not None
        if checked:
            self.engine.check_inputs(
                self.inertia.value, T, self.rotor.value if self.rotor.checked else None
            )
        return self._store(self.torque, T, stamp_ns, now_ns, checked)

    def offer_rotor_momentum(
        self, momentum: np.ndarray, frame_id: str, stamp_ns: int, now_ns: int = 0
    ) -> bool:
        self._frame(frame_id, self.body_frame_id, 'body_frame_id')
        k = np.asarray(momentum, dtype=float)
        self._check_stamp(self.rotor, stamp_ns, now_ns)
        checked = self.inertia.value is not None
        if checked:
            self.engine.check_inputs(
                self.inertia.value, self.torque.value if self.torque.checked else np.zeros(3), k
            )
        return self._store(self.rotor, k, stamp_ns, now_ns, checked)

    def offer_inertia(
        self, inertia: np.ndarray, frame_id: str, stamp_ns: int, now_ns: int = 0
    ) -> bool:
        self._frame(frame_id, self.body_frame_id, 'body_frame_id')
        sc = self.engine.spacecraft(inertia)
        self._check_stamp(self.inertia, stamp_ns, now_ns)
        zero = np.zeros(3)
        for name, slot in (('disturbance_torque', self.torque), ('rotor_momentum', self.rotor)):
            if slot.value is None:
                continue
            torque = slot.value if name == 'disturbance_torque' else zero
            rotor = slot.value if name == 'rotor_momentum' else None
            try:
                self.engine.check_inputs(sc, torque, rotor)
            except InputError as err:
                if slot.checked:
                    raise  # it was fine with the inertia before: this inertia is the odd one
                self._drop(name, slot, f'never usable: {err}')
        changed = self._store(self.inertia, sc, stamp_ns, now_ns, True)
        for slot in (self.torque, self.rotor):
            slot.checked = slot.value is not None
        return changed

    def offer_attitude(
        self, dcm: np.ndarray, frame_id: str, stamp_ns: int, now_ns: int = 0
    ) -> bool:
        self._frame(frame_id, self.orbital_frame_id, 'orbital_frame_id')
        self._check_stamp(self.attitude, stamp_ns, now_ns)
        return self._store(self.attitude, np.asarray(dcm, dtype=float), stamp_ns, now_ns, True)

    # ----------------------------------------------------------------- solving
    def advise(self) -> Advice:
        """Solve with the inputs in force; on success they become the last good state."""
        advice = self.engine.advise(
            self.inertia.value, self.torque.value, self.attitude.value, self.rotor.value
        )
        self._good = {name: replace(slot) for name, slot in self.slots.items()}
        return advice

    def isolate_failure(self, error: Exception) -> list[str]:
        """
        After ``advise`` raised: drop the input that makes it fail, keep the others.

        The inputs changed since the last good solve are reverted one at a time, the newest
        first; the first whose revert lets the solve succeed (or leaves nothing to solve) is
        the culprit and stays reverted.  If none is, every changed input is reverted (the last
        good state).  Returns the names dropped (also reported by ``take_dropped``).
        """
        good = self._good or {}
        changed = [
            n
            for n, s in self.slots.items()
            if s.stamp_ns != good.get(n, InputSlot()).stamp_ns
            or s.value is not good.get(n, InputSlot()).value
        ]
        changed.sort(key=lambda n: self.slots[n].received_ns or 0, reverse=True)
        for name in changed:
            slot = self.slots[name]
            current = replace(slot)
            self._restore(slot, good.get(name, InputSlot()))
            if not self.ready:
                self._dropped.append((name, f'the solver failed on it: {error}'))
                return [name]
            try:
                self.advise()
            except Exception:  # not this one: put it back, try the next
                self._restore(slot, current)
                continue
            self._dropped.append((name, f'the solver failed on it: {error}'))
            return [name]
        for name in changed:
            self._restore(self.slots[name], good.get(name, InputSlot()))
        self._dropped += [
            (n, f'reverted to the last good state after a solver failure: {error}')
            for n in changed
        ]
        return changed

    def drop_body_frame_inputs(self, reason: str) -> list[str]:
        """
        Drop the inputs given in the body frame (torque, inertia, rotor momentum).

        After a change of ``body_frame_id`` they no longer describe the named frame.
        """
        return [
            n
            for n, s in (
                ('disturbance_torque', self.torque),
                ('inertia', self.inertia),
                ('rotor_momentum', self.rotor),
            )
            if s.value is not None and self._drop(n, s, reason)
        ]

    def drop_attitude(self, reason: str) -> list[str]:
        """Drop the attitude (after a change of ``orbital_frame_id``)."""
        return (
            ['attitude']
            if self.attitude.value is not None and self._drop('attitude', self.attitude, reason)
            else []
        )

    def clock_jumped_back(self, now_ns: int) -> None:
        """
        Note that the receiver's clock went back (or changed kind).

        Arrival times later than ``now_ns`` are re-based to it (ages count from the jump), the
        stamp order is released.
        """
        self.time_jumps += 1
        for slot in self.slots.values():
            if slot.received_ns is not None and slot.received_ns > now_ns:
                slot.received_ns = now_ns
            if slot.stamp_ns is not None:
                slot.stamp_ns = min(slot.stamp_ns, now_ns)

    # ----------------------------------------------------------------- internals
    @staticmethod
    def _frame(frame_id: str, want: str, parameter: str) -> None:
        if frame_id != want:
            raise InputError(f'frame_id {_quote(frame_id)} is not {parameter} {_quote(want)}')

    def _check_stamp(self, slot: InputSlot, stamp_ns: int, now_ns: int) -> None:
        if stamp_ns > now_ns + self.future_tolerance_ns:
            raise InputError(
                f'stamp {stamp_ns / 1e9:.9f} s is {(stamp_ns - now_ns) / 1e9:.3g} s ahead of the'
                f' clock ({now_ns / 1e9:.9f} s; tolerance {self.future_tolerance_ns / 1e9:g} s)'
            )
        if slot.stamp_ns is not None and stamp_ns < slot.stamp_ns:
            if slot.stamp_ns > now_ns + self.future_tolerance_ns:
                self.time_jumps += (
                    1  # the clock went back (a reset): the old order no longer holds
                )
            else:
                raise InputError(
                    f'stamp {stamp_ns} ns is older than the last accepted {slot.stamp_ns} ns'
                )

    def _store(
        self,
        slot: InputSlot,
        value: Spacecraft | np.ndarray,
        stamp_ns: int,
        now_ns: int,
        checked: bool,
    ) -> bool:
        changed = slot.value is None or not _same(slot.value, value)
        newer = slot.stamp_ns is None or stamp_ns > slot.stamp_ns
        if changed or newer:  # (the same message again does not make the input fresh)
            slot.received_ns = now_ns
        slot.value, slot.stamp_ns, slot.checked = value, stamp_ns, checked
        return (changed or newer) and self.ready

    def _drop(self, name: str, slot: InputSlot, reason: str) -> bool:
        self._restore(slot, InputSlot())
        self._dropped.append((name, reason))
        return True

    @staticmethod
    def _restore(slot: InputSlot, source: InputSlot) -> None:
        slot.value, slot.stamp_ns, slot.received_ns, slot.checked = (
            source.value,
            source.stamp_ns,
            source.received_ns,
            source.checked,
        )


def _same(a: Any, b: Any) -> bool:  # (two values of one slot: Spacecraft or arrays)
    if isinstance(a, Spacecraft):
        return np.array_equal(a.inertia, b.inertia)
    return np.array_equal(a, b)
