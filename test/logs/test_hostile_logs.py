# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
replay, report and recover on hostile files (issue 9.6).

Every one gives a one-line error and a non-zero exit when the file is unreadable, a warning when a
readable file has nothing to do, and a decompression bomb is stopped at the chunk limit (time and
memory bounded).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
import resource
import subprocess
import sys
import time

from mcap.writer import CompressionType, Writer
import pytest
from rclpy.serialization import serialize_message
from sat_equilibria_ros.errors import LogError
from sat_equilibria_ros.logs import bag
from sat_equilibria_ros.logs.recorder import McapRecorder
from std_msgs.msg import String
import zstandard

from ..ros.test_node import J, T


def run(*args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, '-m', 'sat_equilibria_ros', *args],
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def one_line_error(p: subprocess.CompletedProcess) -> bool:
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    return (
        len(lines) == 1
        and lines[0].startswith('sat-equilibria: error:')
        and 'Traceback' not in p.stderr
    )


@pytest.fixture(scope='module')
def node_log(tmp_path_factory) -> Path:
    """Return a log the node's recorder would write: inertia and torques, in the rosbag2 layout."""
    from geometry_msgs.msg import InertiaStamped, Vector3Stamped
    from msg_adapters import inertia_to_msg, ns_to_stamp, vector_to_msg
    from sat_equilibria_ros.ros.node import INPUT_QOS

    d = tmp_path_factory.mktemp('log')
    rec = McapRecorder(d / 'advisor', flush_period_s=0.0)
    rec.add_topic('/inertia', InertiaStamped, INPUT_QOS)
    rec.add_topic('/disturbance_torque', Vector3Stamped, INPUT_QOS)
    m = InertiaStamped(inertia=inertia_to_msg(J))
    m.header.stamp, m.header.frame_id = ns_to_stamp(1_000_000_000), 'base_link'
    rec.write('/inertia', m, 1_000_000_000)
    for k in range(20):
        t = Vector3Stamped(vector=vector_to_msg(T * (1 + 0.01 * k)))
        t.header.stamp, t.header.frame_id = ns_to_stamp((2 + k) * 1_000_000_000), 'base_link'
        rec.write('/disturbance_torque', t, (2 + k) * 1_000_000_000)
    rec.close()
    return rec.files[0]


def _mcap(
    path: Path,
    topic: str,
    schema_name: str,
    schema_encoding: str,
    message_encoding: str,
    payloads: list[bytes],
    compression=CompressionType.ZSTD,
) -> Path:
    with open(path, 'wb') as f:
        w = Writer(f, compression=compression)
        w.start(profile='ros2', library='test')
        sid = w.register_schema(schema_name, schema_encoding, b'string data\n')
        cid = w.register_channel(topic, message_encoding, sid)
        for i, data in enumerate(payloads):
            w.add_message(cid, log_time=i, publish_time=i, data=data)
        w.finish()
    return path


def test_random_bytes_are_unreadable_one_line_exit_2(tmp_path):
    rnd = tmp_path / 'random.mcap'
    rnd.write_bytes(b'\x00' + os.urandom(4095))
    for args in (
        ('replay', str(rnd)),
        ('report', str(rnd), '--out', str(tmp_path / 'r.png')),
        ('recover', str(rnd), str(tmp_path / 'rec.mcap')),
    ):
        p = run(*args)
        assert p.returncode == 2 and one_line_error(p), (args, p.stderr)
        assert 'not an MCAP file' in p.stderr


def test_an_empty_file_is_a_log_cut_before_its_start_nothing_to_do_said(tmp_path):
    """(kill -9 or a power loss right after the file was created leaves it empty)."""
    empty = tmp_path / 'empty.mcap'
    empty.write_bytes(b'')
    for args in (('replay', str(empty)), ('report', str(empty), '--out', str(tmp_path / 'r.png'))):
        p = run(*args)
        assert p.returncode == 0 and 'empty file' in p.stderr and 'nothing to do' in p.stderr, (
            p.stderr
        )
    p = run('recover', str(empty), str(tmp_path / 'rec.mcap'))
    assert p.returncode == 0 and 'no message could be recovered' in p.stderr


def test_json_encoded_mcap_and_garbage_cdr_are_skipped_with_a_warning_exit_1(tmp_path):
    js = _mcap(
        tmp_path / 'json.mcap',
        '/disturbance_torque',
        'geometry_msgs/msg/Vector3Stamped',
        'jsonschema',
        'json',
        [json.dumps({'vector': {'x': 1}}).encode()] * 3,
    )
    garbage = _mcap(
        tmp_path / 'garbage.mcap',
        '/disturbance_torque',
        'geometry_msgs/msg/Vector3Stamped',
        'ros2msg',
        'cdr',
        [os.urandom(n) for n in (0, 3, 17, 64)],
    )
    for f in (js, garbage):
        for args in (
            ('replay', str(f)),
            ('report', str(f), '--out', str(tmp_path / f'{f.stem}.png')),
        ):
            p = run(*args)
            assert p.returncode == 1, (args, p.stdout, p.stderr)
            assert 'Traceback' not in p.stderr and 'could not be decoded' in p.stderr
            assert 'nothing to do' in p.stderr  # nothing decodable was an input


def test_unrelated_and_truncated_logs_warn_that_there_is_nothing_to_do(tmp_path, node_log):
    other = _mcap(
        tmp_path / 'other.mcap',
        '/chatter',
        'std_msgs/msg/String',
        'ros2msg',
        'cdr',
        [serialize_message(String(data='hello'))] * 5,
    )
    p = run('replay', str(other))
    assert p.returncode == 0 and 'nothing to do' in p.stderr and 'Traceback' not in p.stderr
    data = node_log.read_bytes()
    short = tmp_path / 'short.mcap'
    short.write_bytes(data[:12])  # magic and the start of the header only
    p = run('replay', str(short))
    assert p.returncode == 0 and 'incomplete' in p.stderr and 'nothing to do' in p.stderr
    half = tmp_path / 'half.mcap'
    half.write_bytes(data[: len(data) // 2])
    p = run('replay', str(half))
    assert p.returncode == 0 and 'incomplete' in p.stderr and 'recover' in p.stderr
    assert 'nothing to do' not in p.stderr and 'inputs 0 ' not in p.stdout
    p = run('report', str(half), '--out', str(tmp_path / 'half.png'))
    assert p.returncode == 0 and 'incomplete' in p.stderr


def test_a_complete_node_log_replays_without_warnings(node_log):
    p = run('replay', str(node_log))
    assert p.returncode == 0 and p.stderr == '', p.stderr
    assert 'inputs 21 (0 rejected)' in p.stdout


def _bomb(path: Path, claim: int | None) -> Path:
    """
    Return a chunk of 256 MiB of zeros, zstd-compressed to a few KB.

    ``claim``: the uncompressed size it states (None: the truth).
    """
    from mcap.data_stream import RecordBuilder
    from mcap.opcode import Opcode
    from mcap.records import Chunk, DataEnd, Footer, Header

    payload = b'\0' * (256 * 1024 * 1024)
    compressed = zstandard.ZstdCompressor(level=19).compress(payload)
    del payload
    b = RecordBuilder()
    Header(profile='ros2', library='bomb').write(b)
    Chunk(
        message_start_time=0,
        message_end_time=0,
        uncompressed_size=claim or 256 * 1024 * 1024,
        uncompressed_crc=0,
        compression='zstd',
        data=compressed,
    ).write(b)
    DataEnd(data_section_crc=0).write(b)
    Footer(summary_start=0, summary_offset_start=0, summary_crc=0).write(b)
    path.write_bytes(b'\x89MCAP0\r\n' + b.end() + b'\x89MCAP0\r\n')
    assert Opcode.CHUNK == 0x06
    return path


@pytest.mark.parametrize('claim', [None, 4096])
def test_a_decompression_bomb_is_stopped_at_the_chunk_limit(tmp_path, claim):
    f = _bomb(tmp_path / 'bomb.mcap', claim)
    assert f.stat().st_size < 64 * 1024
    t0 = time.perf_counter()
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    result = bag.scan(f)
    grown_mb = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024
    assert time.perf_counter() - t0 < 5.0
    assert not result.complete and 'chunk' in result.reason and result.message_count == 0
    assert grown_mb < 100, grown_mb  # never the 256 MiB the chunk expands to
    p = run('replay', str(f))
    assert p.returncode == 0 and 'incomplete' in p.stderr and 'nothing to do' in p.stderr


def test_reader_errors_are_log_errors_not_tracebacks(tmp_path):
    f = tmp_path / 'x.mcap'
    f.write_bytes(b'not an mcap at all')
    with pytest.raises(LogError):
        list(bag.read_messages(f))
    garbage = _mcap(
        tmp_path / 'g.mcap',
        '/disturbance_torque',
        'geometry_msgs/msg/Vector3Stamped',
        'ros2msg',
        'cdr',
        [b'\x01\x02'],
    )
    with pytest.raises(LogError, match='cannot decode'):
        list(bag.read_messages(garbage))
    skipped: list[str] = []
    assert list(bag.read_messages(garbage, undecodable=skipped)) == [] and len(skipped) == 1


def test_a_schema_name_from_a_file_imports_nothing_but_ros_messages(tmp_path):
    f = _mcap(
        tmp_path / 'evil.mcap',
        '/disturbance_torque',
        'antigravity/msg/Fly',
        'ros2msg',
        'cdr',
        [b'\0' * 8],
    )
    skipped: list[str] = []
    assert list(bag.read_messages(f, undecodable=skipped)) == []
    assert 'antigravity' not in sys.modules and 'not installed' in skipped[0]
