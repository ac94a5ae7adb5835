# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
logs/cdr.py: the bytes the recorder writes are the message's exact CDR.

They are byte for byte what rosbags' independent serializer writes, and decode back to the
message with rclpy.

The fault it fixes: with rmw_fastrtps_cpp, ``serialize_message`` of an
rcl_interfaces/msg/ParameterValue is 8 bytes longer than the message, the extra bytes stray
memory, and rosbags refuses it ("CDR message size mismatch").
"""

from __future__ import annotations

import math

from builtin_interfaces.msg import Duration, Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import (
    InertiaStamped,
    Point,
    PoseWithCovariance,
    QuaternionStamped,
    Vector3Stamped,
)
from hypothesis import given, settings
from hypothesis import strategies as st
import pytest
from rcl_interfaces.msg import Parameter, ParameterEvent, ParameterValue
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.typesys import get_typestore, Stores
from sat_equilibria_ros.logs.cdr import cdr_size, needs_walk, serialize
from std_msgs.msg import ColorRGBA, Empty, Float64MultiArray, Header, MultiArrayDimension, String
from visualization_msgs.msg import Marker, MarkerArray

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)


def type_name(msg) -> str:
    mod = type(msg).__module__.split('.')
    return f'{mod[0]}/{mod[1]}/{type(msg).__name__}'


def assert_exact(msg) -> bytes:
    """
    Walk types: rosbags' bytes exactly.

    The others: rclpy's own bytes, whose length is then already the message's (the claim that
    decides which types are walked), and rosbags reads them (its re-serialization has the same
    length; the alignment gaps may differ).
    """
    data = serialize(msg)
    name = type_name(msg)
    decoded = TYPESTORE.deserialize_cdr(data, name)  # rosbags: exact size or it raises
    again = bytes(TYPESTORE.serialize_cdr(decoded, name))
    if needs_walk(type(msg)):
        assert again == data
    else:
        assert len(data) == len(serialize_message(msg)) == len(again)
    assert deserialize_message(data, type(msg)) == msg  # and rclpy reads the same message
    assert cdr_size(msg) == len(data)
    return data


# strings as rclpy takes them: UTF-8 encodable (no lone surrogates), no NUL (see the last test)
texts = st.text(
    st.characters(blacklist_characters='\x00', blacklist_categories=('Cs',)), max_size=12
)
finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
int64 = st.integers(-(2**63), 2**63 - 1)


@st.composite
def parameter_values(draw) -> ParameterValue:
    kind = draw(st.integers(0, 9))
    v = ParameterValue(type=kind)
    if kind == 1:
        v.bool_value = draw(st.booleans())
    elif kind == 2:
        v.integer_value = draw(int64)
    elif kind == 3:
        v.double_value = draw(finite)
    elif kind == 4:
        v.string_value = draw(texts)
    elif kind == 5:
        v.byte_array_value = [bytes([b]) for b in draw(st.lists(st.integers(0, 255), max_size=5))]
    elif kind == 6:
        v.bool_array_value = draw(st.lists(st.booleans(), max_size=5))
    elif kind == 7:
        v.integer_array_value = draw(st.lists(int64, max_size=5))
    elif kind == 8:
        v.double_array_value = draw(st.lists(finite, max_size=5))
    elif kind == 9:
        v.string_array_value = draw(st.lists(texts, max_size=4))
    return v


@st.composite
def parameter_events(draw) -> ParameterEvent:
    params = st.builds(Parameter, name=texts, value=parameter_values())
    return ParameterEvent(
        stamp=Time(sec=draw(st.integers(0, 2**31 - 1)), nanosec=draw(st.integers(0, 999_999_999))),
        node=draw(texts),
        new_parameters=draw(st.lists(params, max_size=3)),
        changed_parameters=draw(st.lists(params, max_size=3)),
        deleted_parameters=draw(st.lists(params, max_size=2)),
    )


@st.composite
def markers(draw) -> Marker:
    points = st.builds(Point, x=finite, y=finite, z=finite)
    colors = st.builds(
        ColorRGBA,
        r=st.floats(0, 1, width=32),
        g=st.floats(0, 1, width=32),
        b=st.floats(0, 1, width=32),
        a=st.floats(0, 1, width=32),
    )
    return Marker(
        header=Header(frame_id=draw(texts)),
        ns=draw(texts),
        id=draw(st.integers(-5, 5)),
        type=draw(st.integers(0, 11)),
        action=draw(st.integers(0, 3)),
        lifetime=Duration(sec=draw(st.integers(0, 9))),
        frame_locked=draw(st.booleans()),
        points=draw(st.lists(points, max_size=4)),
        colors=draw(st.lists(colors, max_size=4)),
        text=draw(texts),
        mesh_resource=draw(texts),
    )


@settings(max_examples=150, deadline=None)
@given(parameter_events())
def test_parameter_events_are_exact(event):
    assert_exact(event)


@settings(max_examples=100, deadline=None)
@given(st.lists(markers(), max_size=5))
def test_marker_arrays_are_exact(ms):
    assert_exact(MarkerArray(markers=ms))


@settings(max_examples=100, deadline=None)
@given(texts, texts, st.lists(st.tuples(texts, texts), max_size=4), st.integers(0, 3))
def test_diagnostics_are_exact(name, message, pairs, level):
    status = DiagnosticStatus(
        level=bytes([level]),
        name=name,
        message=message,
        hardware_id=name[:3],
        values=[KeyValue(key=k, value=v) for k, v in pairs],
    )
    assert_exact(status)
    assert_exact(DiagnosticArray(header=Header(frame_id=message), status=[status, status]))


@settings(max_examples=60, deadline=None)
@given(st.lists(finite, max_size=12), st.lists(texts, max_size=3), texts)
def test_the_node_outputs_and_inputs_are_exact(values, labels, frame):
    assert_exact(
        Float64MultiArray(
            data=values,
            layout=__import__('std_msgs.msg', fromlist=['MultiArrayLayout']).MultiArrayLayout(
                dim=[MultiArrayDimension(label=s, size=1, stride=1) for s in labels],
                data_offset=len(labels),
            ),
        )
    )
    header = Header(frame_id=frame)
    for msg in (
        Vector3Stamped(header=header),
        QuaternionStamped(header=header),
        InertiaStamped(header=header),
        PoseWithCovariance(covariance=[math.pi] * 36),
        String(data=frame),
        Empty(),
    ):
        assert_exact(msg)


@pytest.mark.parametrize(
    'value',
    [
        ParameterValue(type=3, double_value=5e-3),
        ParameterValue(type=4, string_value='base_link'),
        ParameterValue(type=1, bool_value=True),
    ],
)
def test_the_rmw_estimate_is_cut_to_the_message(value):
    """
    The case that made rosbags refuse /parameter_events.

    rclpy's bytes are longer than the message (if a future RMW serializes exactly, ``serialize``
    leaves its bytes as they are).
    """
    raw = serialize_message(value)
    data = assert_exact(value)
    assert raw[: len(data)].startswith(data[:4]) and len(data) <= len(raw)
    event = ParameterEvent(
        node='/sat1/equilibrium_advisor',
        changed_parameters=[Parameter(name='damping', value=value)],
    )
    assert_exact(event)


def test_a_string_with_a_nul_is_sized_where_rclpy_cuts_it():
    data = serialize(String(data='a\x00bc'))
    assert TYPESTORE.deserialize_cdr(data, 'std_msgs/msg/String').data == 'a'
    assert deserialize_message(data, String).data == 'a' and cdr_size(
        String(data='a\x00bc')
    ) == len(data)
    assert_exact(Marker(ns='é', text='日本', header=Header(frame_id='orbital')))


def test_which_types_are_walked():
    assert needs_walk(ParameterEvent) and needs_walk(Float64MultiArray)
    assert (
        not needs_walk(MarkerArray)
        and not needs_walk(DiagnosticArray)
        and not needs_walk(Vector3Stamped)
    )
    # the case that makes Float64MultiArray walked: an empty float64[] is estimated 4 bytes long
    assert (
        len(serialize_message(Float64MultiArray()))
        > cdr_size(Float64MultiArray())
        == len(serialize(Float64MultiArray()))
    )
