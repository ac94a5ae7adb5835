# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
McapRecorder and bag: rosbag2-compatible MCAP, checked by two independent readers.

- ``rosbags`` (``AnyReader`` on the bare ``.mcap`` path: rosbags' ``rosbag2.Reader`` takes a
  storage file directly, no ``metadata.yaml`` needed) builds its types from the embedded
  ``ros2msg`` definitions and deserializes with its own CDR code; its RIHS01 hash of
  those definitions must equal the installed type hash we store as ``topic_type_hash``.
- ``mcap_ros2.reader.read_ros2_messages`` decodes through the embedded schemas too.
- our ``bag.read_messages`` deserializes with rclpy.

Field values are compared against the rclpy messages that were written.
"""

from __future__ import annotations

import array
import os
from pathlib import Path
import re
import subprocess
import sys
import threading
import warnings

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import (
    InertiaStamped,
    Point,
    Pose,
    PoseArray,
    Quaternion,
    QuaternionStamped,
    Vector3,
    Vector3Stamped,
)
from mcap.reader import make_reader
import numpy as np
import pytest
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosbags.highlevel import AnyReader
from rosbags.interfaces import QosDurability, QosReliability
from sat_equilibria_ros.errors import RecorderError
from sat_equilibria_ros.logs import bag
from sat_equilibria_ros.logs.definitions import share_directory
from sat_equilibria_ros.logs.recorder import McapRecorder, message_definition, qos_profiles_yaml
from std_msgs.msg import Header
import yaml

with warnings.catch_warnings():
    # mcap_ros2.reader warns at import that it is deprecated (its text names mcap_ros1): it is
    # still the documented one-call reader, and the one this test uses as an oracle.
    warnings.simplefilter('ignore', DeprecationWarning)
    from mcap_ros2.reader import read_ros2_messages

ROOT = Path(__file__).resolve().parents[2]

QOS_INPUT = QoSProfile(
    depth=10, reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE
)
QOS_OUTPUT = QoSProfile(
    depth=1,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
    history=HistoryPolicy.KEEP_LAST,
)

TOPICS = {
    '/torque': (Vector3Stamped, QOS_INPUT),
    '/inertia': (InertiaStamped, QOS_INPUT),
    '/attitude': (QuaternionStamped, QOS_INPUT),
    '/equilibria': (PoseArray, QOS_OUTPUT),
    '/status': (DiagnosticStatus, QOS_INPUT),
    '/diagnostics': (DiagnosticArray, QOS_OUTPUT),
}


def _header(i: int) -> Header:
    h = Header(frame_id=f'body_{i}')
    h.stamp.sec, h.stamp.nanosec = 1_700_000_000 + i, (i * 7_919) % 1_000_000_000
    return h


def _status(i: int) -> DiagnosticStatus:
    return DiagnosticStatus(
        level=bytes([i % 4]),
        name=f'solver/{i}',
        message='résidu ≤ 1e-12 N·m',
        hardware_id='sat-1',
        values=[KeyValue(key=f'k{j}', value=str(j * 0.1 + i)) for j in range(i % 3 + 1)],
    )


def sample(topic: str, i: int):
    """Message number ``i`` of ``topic``: every field type of the six types varies with i."""
    x = 1e-7 * (i + 1) * (-1) ** i
    if topic == '/torque':
        return Vector3Stamped(header=_header(i), vector=Vector3(x=x, y=-2.5e-7 + i, z=np.pi * i))
    if topic == '/inertia':
        m = InertiaStamped(header=_header(i))
        m.inertia.m, m.inertia.ixx, m.inertia.ixy, m.inertia.ixz = 12.0 + i, 10.2, 0.05 * i, -0.03
        m.inertia.iyy, m.inertia.iyz, m.inertia.izz = 11.5, 0.02, 1.8 + x
        m.inertia.com = Vector3(x=0.01 * i, y=0.0, z=-0.02)
        return m
    if topic == '/attitude':
        w = np.cos(0.1 * i)
        return QuaternionStamped(
            header=_header(i), quaternion=Quaternion(x=np.sin(0.1 * i), y=0.0, z=0.0, w=w)
        )
    if topic == '/equilibria':
        return PoseArray(
            header=_header(i),
            poses=[
                Pose(
                    position=Point(x=float(k), y=x, z=-float(k)),
                    orientation=Quaternion(x=0.5, y=-0.5, z=0.5, w=0.5),
                )
                for k in range(i % 5)
            ],
        )
    if topic == '/status':
        return _status(i)
    if topic == '/diagnostics':
        return DiagnosticArray(header=_header(i), status=[_status(i + k) for k in range(i % 3)])
    raise KeyError(topic)


def _scalar(v):
    if isinstance(v, (bytes, bytearray)) and len(v) == 1:
        return v[0]  # rclpy gives a `byte` field as bytes of length 1, the others as an int
    if isinstance(v, np.generic):
        return v.item()
    return v


def assert_same(ref, other, where: str = 'msg') -> None:
    """``other`` (any reader's message object) has the field values of rclpy message ``ref``."""
    if hasattr(ref, 'get_fields_and_field_types'):
        for name in ref.get_fields_and_field_types():
            assert_same(getattr(ref, name), getattr(other, name), f'{where}.{name}')
    elif isinstance(ref, (list, tuple, array.array, np.ndarray)):
        ref_items, other_items = list(ref), list(other)
        assert len(ref_items) == len(other_items), where
        for k, (r, o) in enumerate(zip(ref_items, other_items)):
            assert_same(r, o, f'{where}[{k}]')
    else:
        assert _scalar(other) == _scalar(ref), f'{where}: {other!r} != {ref!r}'


def record(prefix: Path, n: int, **kwargs) -> tuple[McapRecorder, dict[tuple[str, int], object]]:
    """Record n messages per topic, interleaved; return the (closed) recorder and what was sent."""
    sent = {}
    with McapRecorder(prefix, **kwargs) as rec:
        for topic, (cls, qos) in TOPICS.items():
            rec.add_topic(topic, cls, qos)
        for i in range(n):
            for k, topic in enumerate(TOPICS):
                msg = sample(topic, i)
                rec.write(
                    topic,
                    msg,
                    log_time_ns=1_000_000_000 * i + k,
                    publish_time_ns=1_000_000_000 * i,
                )
                sent[(topic, i + 1)] = msg  # sequence numbers count from 1 per topic
    return rec, sent


def read_with_rosbags(path: Path) -> dict[tuple[str, int], tuple[str, int, object]]:
    out = {}
    with AnyReader([path]) as reader:
        seq = {}
        for conn, timestamp, raw in reader.messages():
            seq[conn.topic] = seq.get(conn.topic, 0) + 1
            out[(conn.topic, seq[conn.topic])] = (
                conn.msgtype,
                timestamp,
                reader.deserialize(raw, conn.msgtype),
            )
    return out


@pytest.fixture(scope='module')
def recorded(tmp_path_factory):
    rec, sent = record(tmp_path_factory.mktemp('rec') / 'logs' / 'run', n=12, flush_period_s=0.0)
    assert len(rec.files) == 1
    return rec.files[0], sent


def test_file_name_and_close_is_idempotent(tmp_path):
    rec = McapRecorder(tmp_path / 'a' / 'run')
    rec.add_topic('/torque', Vector3Stamped, QOS_INPUT)
    rec.close()
    rec.close()
    (path,) = rec.files
    # a rosbag2 bag directory: DIR/DIR_0.mcap and DIR/metadata.yaml
    assert (
        path == tmp_path / 'a' / 'run' / 'run_0.mcap' and rec.directory == tmp_path / 'a' / 'run'
    )
    assert (rec.directory / 'metadata.yaml').is_file()
    assert bag.scan(path).complete and list(bag.read_messages(path)) == []
    again = McapRecorder(tmp_path / 'a' / 'run')  # never overwrites: DIR_<UTC stamp> instead
    again.close()
    assert re.fullmatch(r'run_\d{8}T\d{6}', again.directory.name)
    assert again.files[0].name == f'{again.directory.name}_0.mcap'
    assert path.is_file() and bag.scan(path).complete
    with pytest.raises(RuntimeError):
        rec.write('/torque', Vector3Stamped(), 0)
    with McapRecorder(tmp_path / 'b') as other:
        other.add_topic('/torque', Vector3Stamped, QOS_INPUT)
        with pytest.raises(KeyError):
            other.write('/unknown', Vector3Stamped(), 0)
        with pytest.raises(TypeError):
            other.write('/torque', PoseArray(), 0)
        with pytest.raises(ValueError):
            other.add_topic('/torque', PoseArray, QOS_INPUT)


def test_rosbags_reads_back_every_field(recorded):
    path, sent = recorded
    got = read_with_rosbags(path)
    assert got.keys() == sent.keys()
    for key, (msgtype, timestamp, msg) in got.items():
        assert (
            msgtype == f'{type(sent[key]).__module__.split(".")[0]}/msg/{type(sent[key]).__name__}'
        )
        assert timestamp == 1_000_000_000 * (key[1] - 1) + list(TOPICS).index(key[0])
        assert_same(sent[key], msg, f'{key}')


def test_rosbags_hash_of_the_embedded_definitions_is_the_installed_type_hash(recorded):
    path, _ = recorded
    with AnyReader([path]) as reader:
        qos = {c.topic: c.ext.offered_qos_profiles for c in reader.connections}
        hashes = {c.msgtype: reader.typestore.hash_rihs01(c.msgtype) for c in reader.connections}
    stored = {t.type_name: t.metadata['topic_type_hash'] for t in bag.list_topics(path)}
    assert set(stored) == set(hashes) and len(stored) == 6
    for type_name, h in hashes.items():
        assert stored[type_name] == h and h.startswith('RIHS01_')
    # rosbags parses the QoS metadata too
    assert qos['/equilibria'][0].durability == QosDurability.TRANSIENT_LOCAL
    assert (
        qos['/equilibria'][0].reliability == QosReliability.RELIABLE
        and qos['/equilibria'][0].depth == 1
    )
    assert qos['/torque'][0].reliability == QosReliability.BEST_EFFORT


def test_mcap_ros2_decodes_with_the_embedded_schemas(recorded):
    path, sent = recorded
    got = {}
    for m in read_ros2_messages(str(path)):
        got[(m.channel.topic, m.sequence_count)] = m
    assert got.keys() == sent.keys()
    for key, m in got.items():
        assert type(sent[key]).__name__ == m.schema.name.split('/')[-1]
        assert_same(sent[key], m.ros_msg, f'{key}')


def test_own_reader_matches(recorded):
    path, sent = recorded
    got = {(m.topic, m.sequence): m for m in bag.read_messages(path)}
    assert got.keys() == sent.keys()
    for key, m in got.items():
        assert type(m.msg) is type(sent[key]) and m.msg == sent[key]
        assert m.publish_time_ns == 1_000_000_000 * (key[1] - 1)
    assert [t.message_count for t in bag.list_topics(path)] == [12] * 6
    assert (
        [m.topic for m in bag.read_messages(path, topics=['/status'], deserialize=False)]
        == ['/status'] * 12
    )


def test_profile_encodings_and_qos_metadata(recorded):
    path, _ = recorded
    with open(path, 'rb') as f:
        reader = make_reader(f)
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
        schemas = summary.schemas
        channels = {c.topic: c for c in summary.channels.values()}
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
    assert {s.encoding for s in schemas.values()} == {'ros2msg'}
    assert {s.name for s in schemas.values()} == {
        'geometry_msgs/msg/Vector3Stamped',
        'geometry_msgs/msg/InertiaStamped',
        'geometry_msgs/msg/QuaternionStamped',
        'geometry_msgs/msg/PoseArray',
        'diagnostic_msgs/msg/DiagnosticStatus',
        'diagnostic_msgs/msg/DiagnosticArray',
    }
    assert set(channels) == set(TOPICS)
    for topic, ch in channels.items():
        assert ch.message_encoding == 'cdr'
        (qos,) = yaml.safe_load(ch.metadata['offered_qos_profiles'])
        want = TOPICS[topic][1]
        assert qos['reliability'] == ('reliable' if want is QOS_OUTPUT else 'best_effort')
        assert qos['durability'] == ('transient_local' if want is QOS_OUTPUT else 'volatile')
        assert qos['history'] == 'keep_last' and qos['depth'] == want.depth
        assert (
            qos['deadline'] == {'sec': 0, 'nsec': 0}
            and qos['avoid_ros_namespace_conventions'] is False
        )
    # the rosbag2 metadata record (MCAPStorage::update_metadata): version 9, counts per topic
    info = yaml.safe_load(metadata['rosbag2']['serialized_metadata'])
    assert (
        info['version'] == 9
        and info['storage_identifier'] == 'mcap'
        and info['message_count'] == 72
    )
    assert {
        t['topic_metadata']['name']: t['message_count'] for t in info['topics_with_message_count']
    } == dict.fromkeys(TOPICS, 12)
    assert info['relative_file_paths'] == [path.name]


def test_definition_is_rosbag2_concatenation():
    text = message_definition('geometry_msgs/msg/Vector3Stamped')
    sep = '\n' + '=' * 80 + '\n'
    parts = text.split(sep)
    assert (
        parts[0] == (share_directory('geometry_msgs') / 'msg' / 'Vector3Stamped.msg').read_text()
    )
    # depth first, dependencies of each type in sorted order, each type once
    assert [p.split('\n', 1)[0] for p in parts[1:]] == [
        'MSG: geometry_msgs/Vector3',
        'MSG: std_msgs/Header',
        'MSG: builtin_interfaces/Time',
    ]
    arr = message_definition('diagnostic_msgs/msg/DiagnosticArray')
    assert arr.count('MSG: ') == 4 and 'MSG: diagnostic_msgs/KeyValue' in arr


def test_qos_yaml_is_the_yaml_cpp_block_sequence():
    text = qos_profiles_yaml(QOS_OUTPUT)
    assert text.splitlines()[:4] == [
        '- history: keep_last',
        '  depth: 1',
        '  reliability: reliable',
        '  durability: transient_local',
    ]
    assert '  deadline:\n    sec: 0\n    nsec: 0' in text and not text.endswith('\n')


def test_truncated_anywhere_yields_a_prefix(tmp_path):
    rec, sent = record(tmp_path / 'run', n=3, flush_period_s=0.0)  # one chunk per message
    full = bag.read_messages(rec.files[0])
    full_keys = [(m.topic, m.sequence) for m in full]
    data = rec.files[0].read_bytes()
    cut = tmp_path / 'cut.mcap'
    previous, some = 0, None
    for size in list(range(0, len(data), max(1, len(data) // 97))) + [len(data) - 1]:
        cut.write_bytes(data[:size])
        got = list(bag.read_messages(cut))  # never raises, whatever the cut
        keys = [(m.topic, m.sequence) for m in got]
        assert keys == full_keys[: len(keys)] and len(keys) >= previous
        previous = len(keys)
        if some is None and 0 < len(keys) < len(full_keys):
            some = size
        assert not bag.scan(cut).complete
    assert previous == len(full_keys)  # the data section is complete well before the summary ends
    # a file system may leave zeros after a power loss: at a record boundary (opcode 0) and
    # inside a chunk (its compressed data no longer decompresses to the size it claims, or
    # does and the CRC fails: whichever check meets the zeros first)
    cut.write_bytes(data[:some])
    boundary = bag.scan(cut).readable_bytes
    zeros = tmp_path / 'zeros.mcap'
    inside = ('opcode 0',) if some == boundary else ('crc', 'decompresses to')
    for end, reasons in ((boundary, ('opcode 0',)), (some, inside)):
        zeros.write_bytes(data[:end] + bytes(4096))
        keys = [(m.topic, m.sequence) for m in bag.read_messages(zeros)]
        assert 0 < len(keys) < len(full_keys) and keys == full_keys[: len(keys)]
        assert any(r in bag.scan(zeros).reason.lower() for r in reasons), bag.scan(zeros).reason


_KILLED_WRITER = r"""
import os, signal, sys, time
sys.path.insert(0, sys.argv[2])
from test.logs.test_recorder import TOPICS, sample
from sat_equilibria_ros.logs.recorder import McapRecorder

# flush_period_s: batch B below must be written within it (a loaded machine)
rec = McapRecorder(sys.argv[1], flush_period_s=1.0)
for topic, (cls, qos) in TOPICS.items():
    rec.add_topic(topic, cls, qos)
for i in range(10):                      # batch A, then an explicit flush
    rec.write("/equilibria", sample("/equilibria", i), 100 + i)
    rec.write("/diagnostics", sample("/diagnostics", i), 100 + i)
rec.flush()
time.sleep(1.1)                          # past flush_period_s: the next write flushes by itself
rec.write("/torque", sample("/torque", 0), 200)
# batch B: within flush_period_s of that flush, not flushed
for i in range(5):
    rec.write("/torque", sample("/torque", i + 1), 300 + i)
print(rec.files[0], flush=True)
os.kill(os.getpid(), signal.SIGKILL)
"""


def test_kill_9_keeps_everything_flushed_and_recover_finishes_the_file(tmp_path):
    proc = subprocess.run(
        [sys.executable, '-c', _KILLED_WRITER, str(tmp_path / 'crash'), str(ROOT)],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=ROOT,
    )
    assert proc.returncode == -9, proc.stderr
    path = Path(proc.stdout.strip())
    status = bag.scan(path)
    assert (
        not status.complete and status.readable_bytes == status.file_bytes
    )  # ends on a record boundary

    expected = [(t, i) for i in range(10) for t in ('/equilibria', '/diagnostics')] + [
        ('/torque', 0)
    ]
    got = list(bag.read_messages(path))
    assert [(m.topic, m.log_time_ns) for m in got] == [(t, 100 + i) for t, i in expected[:-1]] + [
        ('/torque', 200)
    ]
    for m, (topic, i) in zip(got, expected):
        assert m.msg == sample(topic, i)

    out = tmp_path / 'recovered.mcap'
    assert bag.recover(path, out) == len(expected)
    assert bag.scan(out).complete
    with pytest.raises(FileExistsError):
        bag.recover(path, out)
    by_rosbags = read_with_rosbags(out)
    assert len(by_rosbags) == len(expected)
    for (topic, seq), (_, _, msg) in by_rosbags.items():
        i = expected[[k for k, e in enumerate(expected) if e[0] == topic][seq - 1]][1]
        assert_same(sample(topic, i), msg, f'{topic}[{seq}]')
    by_mcap_ros2 = list(read_ros2_messages(str(out)))
    assert len(by_mcap_ros2) == len(expected)
    for m in by_mcap_ros2:
        topic = m.channel.topic
        i = 0 if topic == '/torque' else m.log_time_ns - 100
        assert_same(sample(topic, i), m.ros_msg, topic)
    with open(out, 'rb') as f:  # channel metadata survives recovery
        channels = {c.topic: c for c in make_reader(f).get_summary().channels.values()}
    assert (
        yaml.safe_load(channels['/equilibria'].metadata['offered_qos_profiles'])[0]['durability']
        == 'transient_local'
    )


def test_rotation_splits_into_readable_files_each_message_once(tmp_path):
    limit_mb = 0.03
    rec, sent = record(tmp_path / 'rot', n=150, max_file_mb=limit_mb, flush_period_s=10.0)
    files = rec.files
    assert len(files) >= 3 and [int(p.stem.rsplit('_', 1)[1]) for p in files] == list(
        range(len(files))
    )
    seen: dict[tuple[str, int], object] = {}
    for path in files:
        assert bag.scan(path).complete
        assert path.stat().st_size <= limit_mb * 1024 * 1024
        assert {t.topic for t in bag.list_topics(path)} == set(
            TOPICS
        )  # every channel registered again
        with_rosbags = read_with_rosbags(path)
        with_mcap_ros2 = {
            (m.channel.topic, m.sequence_count): m.ros_msg for m in read_ros2_messages(str(path))
        }
        ours = {(m.topic, m.sequence): m.msg for m in bag.read_messages(path)}
        assert ours.keys() == with_mcap_ros2.keys() and len(with_rosbags) == len(ours)
        for key, msg in ours.items():
            assert key not in seen
            seen[key] = msg
            assert msg == sent[key]
            assert_same(sent[key], with_mcap_ros2[key], f'{key}')
    assert seen.keys() == sent.keys()
    # the rotated recording is ONE bag: rosbag2's layout, read by rosbags from the directory
    from rosbags.rosbag2 import Reader

    meta = yaml.safe_load((rec.directory / 'metadata.yaml').read_text())[
        'rosbag2_bagfile_information'
    ]
    assert meta['version'] == 9 and meta['relative_file_paths'] == [p.name for p in files]
    assert meta['message_count'] == len(sent) == sum(f['message_count'] for f in meta['files'])
    assert {
        t['topic_metadata']['name']: t['message_count'] for t in meta['topics_with_message_count']
    } == {topic: sum(1 for t, _ in sent if t == topic) for topic in TOPICS}
    with Reader(rec.directory) as reader:
        assert reader.message_count == len(sent) and reader.ros_distro == 'jazzy'
        from rosbags.typesys import get_typestore, Stores

        store = get_typestore(Stores.ROS2_JAZZY)
        got = [(c.topic, store.deserialize_cdr(raw, c.msgtype)) for c, _, raw in reader.messages()]
    assert len(got) == len(sent) and {t for t, _ in got} == set(TOPICS)


def test_concurrent_writers(tmp_path):
    rec = McapRecorder(tmp_path / 'mt', flush_period_s=0.001, max_file_mb=0.05)
    rec.add_topic('/torque', Vector3Stamped, QOS_INPUT)
    rec.add_topic('/attitude', QuaternionStamped, QOS_INPUT)

    def work(topic: str) -> None:
        for i in range(150):
            rec.write(topic, sample(topic, i), 10 * i)

    threads = [threading.Thread(target=work, args=(t,)) for t in ('/torque', '/attitude')]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    rec.close()
    got = [(m.topic, m.sequence) for p in rec.files for m in bag.read_messages(p)]
    assert sorted(got) == sorted((t, s) for t in ('/torque', '/attitude') for s in range(1, 151))


def test_flush_thread_makes_data_durable_without_writes(tmp_path):
    rec = McapRecorder(tmp_path / 'th', flush_period_s=0.05, flush_thread=True)
    try:
        rec.add_topic('/torque', Vector3Stamped, QOS_INPUT)
        rec.write('/torque', sample('/torque', 0), 1)
        assert rec.flush_if_due(now=0.0) is False  # not due at an earlier clock reading
        deadline = 0
        while not list(bag.read_messages(rec.files[0])) and deadline < 100:
            threading.Event().wait(0.02)
            deadline += 1
        assert [m.log_time_ns for m in bag.read_messages(rec.files[0])] == [1]
    finally:
        rec.close()
    assert os.path.getsize(rec.files[0]) > 0 and bag.scan(rec.files[0]).complete


def test_two_recorders_starting_at_once_never_share_a_directory(tmp_path):
    for trial in range(30):
        requested = tmp_path / f't{trial}' / 'advisor'
        recs: list = [None, None]
        errors: list = []

        def start(i: int) -> None:
            try:
                recs[i] = McapRecorder(requested)
            except Exception as err:  # pragma: no cover - the failure this test is about
                errors.append(err)

        threads = [threading.Thread(target=start, args=(i,)) for i in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert not errors and recs[0].directory != recs[1].directory
        for r in recs:
            r.close()
            assert [p.name for p in r.files] == [f'{r.directory.name}_0.mcap']


def test_after_a_failed_write_the_metadata_counts_only_what_reached_the_disk(
    tmp_path, monkeypatch
):
    """
    Suspension by a full disk.

    The abandoned file's per-topic counts in metadata.yaml are its flushed messages, equal to what
    a reader finds in it and to the file's total.
    """
    import errno

    import sat_equilibria_ros.logs.mcap_file as mcap_file_module

    from ..ros.test_node_hardening import _FullDisk

    full = [False]
    real_open = open
    monkeypatch.setattr(
        mcap_file_module,
        'open',
        lambda *a, **k: _FullDisk(real_open(*a, **k), full),
        raising=False,
    )
    rec = McapRecorder(tmp_path / 's', flush_period_s=3600.0)
    for topic, (cls, qos) in TOPICS.items():
        rec.add_topic(topic, cls, qos)
    for i in range(10):
        rec.write('/torque', sample('/torque', i), 100 + i)
    rec.flush()
    for i in range(5):  # in the open chunk when the disk fills
        rec.write('/torque', sample('/torque', 10 + i), 200 + i)
        rec.write('/equilibria', sample('/equilibria', i), 200 + i)
    full[0] = True
    with pytest.raises(RecorderError):
        rec.flush()
    assert rec.error is not None and rec.error.errno == errno.ENOSPC
    full[0] = False
    rec.close()
    info = yaml.safe_load((rec.directory / 'metadata.yaml').read_text())[
        'rosbag2_bagfile_information'
    ]
    first = info['files'][0]
    per_topic = {
        t['topic_metadata']['name']: t['message_count'] for t in info['topics_with_message_count']
    }
    assert first['message_count'] == 10 == per_topic['/torque'] + per_topic.get('/equilibria', 0)
    assert per_topic['/torque'] == 10 and per_topic.get('/equilibria', 0) == 0
    assert sum(1 for _ in bag.read_messages(rec.files[0])) == 10
