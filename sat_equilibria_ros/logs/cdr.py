# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
CDR bytes of a ROS 2 message exactly as long as the message: rclpy serialization, cut.

``rclpy.serialization.serialize_message`` with rmw_fastrtps_cpp (Jazzy,
``rmw_fastrtps_cpp/src/rmw_serialize.cpp``) sets the buffer length to Fast-CDR's *estimated*
size (``getEstimatedSerializedSize``), not to the size actually serialized.  For most types the
two agree; for some (rcl_interfaces/msg/ParameterValue, so Parameter and ParameterEvent: empty
sequences of 8-byte elements are counted with alignment padding that is never written) the
estimate is up to 8 bytes per such field longer, and the extra bytes are whatever the buffer
held: uninitialised heap memory.  rclpy and mcap-ros2-support read such a message (they stop at
its end); rosbags refuses it ("CDR message size mismatch"), and the log would carry stray
memory.  ``serialize`` cuts the bytes to the message's exact length, computed here from the
type's rosidl introspection (``SLOT_TYPES``) under the rules of plain little-endian CDR
(XCDR1, encapsulation ``00 01 00 00``): each primitive aligned to its size (at most 8) from
the start of the payload; strings a uint32 length (including the NUL), the bytes, a NUL (a
Python string with an embedded NUL is cut there by rclpy, and sized so);
sequences a uint32 count then the elements; arrays their elements; a structure without
members one uint8.  Fast-CDR does not clear the alignment padding either (it too holds stray
bytes); where the walk runs, ``serialize`` zeroes it.

The walk costs ~10 µs a message (~40 µs a visualization Marker), so it runs only for types
whose size rclpy can overstate: those that contain, at any depth, a sequence of 8-byte
primitives (the estimate adds alignment the serializer does not write) or a structure without
members.
Other types keep rclpy's bytes, which are then exactly as long as the message.  The tests
check both against rosbags' serializer (byte for byte where walked, size and value elsewhere).
"""

from __future__ import annotations

import importlib
from typing import Any

_HEADER = 4  # encapsulation: 00 01 (CDR_LE) 00 00 (options)

_BASIC_SIZE = {
    'boolean': 1,
    'octet': 1,
    'char': 1,
    'int8': 1,
    'uint8': 1,
    'int16': 2,
    'uint16': 2,
    'wchar': 2,
    'int32': 4,
    'uint32': 4,
    'float': 4,
    'int64': 8,
    'uint64': 8,
    'double': 8,
    'long double': 16,
}
_SEQUENCES = ('UnboundedSequence', 'BoundedSequence')
_STRINGS = ('UnboundedString', 'BoundedString')


class CdrSizeUnknown(Exception):
    """A member type this module does not size (wide strings); the bytes are kept whole."""


_FIELDS: dict[type, list[tuple[str, Any]]] = {}
_PLAIN: dict[type, bool] = {}
_LAYOUT: dict[tuple[type, int], tuple[int, tuple[tuple[int, int], ...]]] = {}


def _fields(cls: type) -> list[tuple[str, Any]]:
    """(attribute, rosidl type) of each member, in declaration (= serialization) order."""
    cached = _FIELDS.get(cls)
    if cached is None:
        names = [s for s in cls.__slots__ if s != '_check_fields']  # type: ignore[attr-defined]
        cached = _FIELDS[cls] = list(
            zip(names, cls.SLOT_TYPES, strict=True)  # type: ignore[attr-defined]
        )
    return cached


def _class_of(t: Any) -> type:
    """Return the Python message class of a rosidl NamespacedType (``pkg.msg.Name``)."""
    return getattr(importlib.import_module('.'.join(t.namespaces)), t.name)


def _is_plain(cls: type) -> bool:
    """
    Fix layout.

    Only primitives, fixed arrays of them, and plain structures (no string, no sequence), so its
    bytes depend on the start offset modulo 8 alone.
    """
    plain = _PLAIN.get(cls)
    if plain is None:
        plain = True
        for _, t in _fields(cls):
            kind = type(t).__name__
            if kind == 'Array':
                t, kind = t.value_type, type(t.value_type).__name__
            if kind == 'NamespacedType':
                plain = _is_plain(_class_of(t))
            elif kind != 'BasicType':
                plain = False
            if not plain:
                break
        _PLAIN[cls] = plain
    return plain


class _Walk:
    """Offsets through a payload, noting every alignment gap."""

    __slots__ = ('pads',)

    def __init__(self) -> None:
        self.pads: list[tuple[int, int]] = []

    def align(self, pos: int, n: int) -> int:
        gap = (-pos) % (8 if n > 8 else n)
        if gap:
            self.pads.append((pos, pos + gap))
        return pos + gap

    def plain(self, cls: type, msg: Any, pos: int) -> int:
        key = (cls, pos % 8)
        layout = _LAYOUT.get(key)
        if layout is None:  # walked once per class and start offset mod 8, then reused
            w = _Walk()
            end = w.struct(msg, pos % 8, plain_ok=False)
            layout = _LAYOUT[key] = (
                end - pos % 8,
                tuple((a - pos % 8, b - pos % 8) for a, b in w.pads),
            )
        size, pads = layout
        if pads:
            self.pads += [(pos + a, pos + b) for a, b in pads]
        return pos + size

    def value(self, t: Any, value: Any, pos: int) -> int:
        """Offset after ``value`` of rosidl type ``t`` serialized at payload offset ``pos``."""
        kind = type(t).__name__
        if kind == 'BasicType':
            n = _BASIC_SIZE[t.typename]
            return self.align(pos, n) + n
        if kind in _STRINGS:  # rclpy passes a C string: it ends at the first NUL
            pos = self.align(pos, 4) + 4
            b = value.encode('utf-8')
            return pos + (b.find(b'\0') if '\0' in value else len(b)) + 1
        if kind == 'NamespacedType':
            return self.struct(value, pos)
        if kind in _SEQUENCES or kind == 'Array':
            if kind != 'Array':
                pos = self.align(pos, 4) + 4
            vt = t.value_type
            if len(value) == 0:
                return pos
            if type(vt).__name__ == 'BasicType':
                n = _BASIC_SIZE[vt.typename]
                return self.align(pos, n) + len(value) * n
            for item in value:
                pos = self.value(vt, item, pos)
            return pos
        raise CdrSizeUnknown(f'no CDR size rule for {kind}')

    def struct(self, msg: Any, pos: int, plain_ok: bool = True) -> int:
        cls = type(msg)
        if plain_ok and _is_plain(cls):
            return self.plain(cls, msg, pos)
        fields = _fields(cls)
        if not fields:
            return pos + 1  # structure_needs_at_least_one_member: uint8
        for name, t in fields:
            pos = self.value(t, getattr(msg, name), pos)
        return pos


_NEEDS_WALK: dict[type, bool] = {}


def needs_walk(cls: type) -> bool:
    """
    Check whether ``cls`` needs the walk that cuts its CDR to the exact length.

    It does if it contains, at any depth, a sequence of 8- or 16-byte primitives or a
    structure without members (std_msgs/Empty: estimated 4 bytes, serialized 1).
    """
    hit = _NEEDS_WALK.get(cls)
    if hit is None:
        _NEEDS_WALK[cls] = False  # (recursive types: assume no while visiting)
        hit = not _fields(cls)
        for _, t in _fields(cls):
            kind = type(t).__name__
            if kind in _SEQUENCES and type(t.value_type).__name__ == 'BasicType':
                hit = _BASIC_SIZE[t.value_type.typename] >= 8
            elif kind in _SEQUENCES or kind == 'Array':
                vt = t.value_type
                hit = type(vt).__name__ == 'NamespacedType' and needs_walk(_class_of(vt))
            elif kind == 'NamespacedType':
                hit = needs_walk(_class_of(t))
            if hit:
                break
        _NEEDS_WALK[cls] = hit
    return hit


def cdr_size(msg: Any) -> int:
    """Bytes of ``msg`` in CDR, the 4-byte encapsulation header included."""
    return _HEADER + _Walk().struct(msg, 0)


def serialize(msg: Any) -> bytes:
    """
    Serialize ``msg`` as rclpy does, cut to its exact CDR length where the type needs it.

    It is ``rclpy.serialization.serialize_message(msg)``, for the types that need it cut to the
    message's exact CDR length with the alignment padding zeroed (module docstring).  A type
    with a member not sized here (wide strings) is returned as rclpy gives it.
    """
    from rclpy.serialization import serialize_message

    raw = serialize_message(msg)
    if not needs_walk(type(msg)):
        return raw
    walk = _Walk()
    try:
        n = _HEADER + walk.struct(msg, 0)
    except CdrSizeUnknown:
        return raw
    if n > len(raw):  # cannot happen for a correct size rule; keep every byte rclpy gave
        return raw
    out = bytearray(raw[:n])
    for a, b in walk.pads:
        out[_HEADER + a:_HEADER + b] = bytes(b - a)
    return bytes(out)
