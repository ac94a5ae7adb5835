# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Readers bounded by what they are given (issue 17.2, 17.3).

A small file that expands without bound, hostile bag directories (an alias bomb, a FIFO, non-UTF-8,
wrong types, deep nesting) and absurd numbers in recorded messages. Every reader command (report,
replay, recover, replay --publish) refuses a hostile input in one line with exit 2, in bounded time
and memory; honest recordings of repetitive messages still read.
"""

from __future__ import annotations

import os
from pathlib import Path
import resource
import struct
import subprocess
import sys
import time
import zlib

from mcap.data_stream import RecordBuilder
from mcap.records import Channel, Chunk, DataEnd, Footer, Header, Message, Schema
from mcap.stream_reader import StreamReader
import pytest
from rclpy.serialization import serialize_message
from sat_equilibria_ros.errors import LogError
from sat_equilibria_ros.logs import bag, bagdir
from sat_equilibria_ros.logs.recorder import McapRecorder
import zstandard

from .test_hostile_logs import one_line_error

#: The address space a command may take (its normal peak is ~0.6 GB virtual, 0.15 GB
#: resident): a reader that expands without bound fails against it instead of eating the machine.
_AS_LIMIT = 3 * 1024**3


def run(*args: str, timeout: float = 120) -> tuple[subprocess.CompletedProcess, float]:
    """Return the CLI in a child with an address-space limit; (result, seconds)."""

    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (_AS_LIMIT, _AS_LIMIT))

    t0 = time.perf_counter()
    p = subprocess.run(
        [sys.executable, '-m', 'sat_equilibria_ros', *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        preexec_fn=limit,
    )
    return p, time.perf_counter() - t0


def reader_commands(log: Path, tmp: Path) -> list[tuple[str, ...]]:
    """Every command that reads ``log`` (a file or a bag directory)."""
    recover = (
        ('recover', str(log))
        if log.is_dir()
        else ('recover', str(log), str(tmp / 'recovered.mcap'))
    )
    return [
        ('report', str(log), '--out', str(tmp / 'report.png')),
        ('replay', str(log)),
        recover,
        ('replay', '--publish', '--rate', '1000', str(log)),
    ]


def assert_refused(
    log: Path,
    tmp: Path,
    needle: str,
    commands: list[tuple[str, ...]] | None = None,
    seconds: float = 60,
) -> None:
    for args in commands or reader_commands(log, tmp):
        p, took = run(*args)
        assert p.returncode == 2 and one_line_error(p), (args, p.returncode, p.stderr[-2000:])
        assert needle in p.stderr, (args, p.stderr)
        assert took < seconds, (args, took)


# --- item 2: a small file that expands without bound ------------------------------------------


def _torque_records() -> tuple[bytes, bytes]:
    """
    Return the MCAP records of a /disturbance_torque message and of one more message.

    As a pair: (schema + channel + one message, one more message record).
    """
    from geometry_msgs.msg import Vector3Stamped

    m = Vector3Stamped()
    m.header.frame_id = 'base_link'
    m.vector.x = 1e-6
    data = serialize_message(m)
    head = RecordBuilder()
    Schema(id=1, name='geometry_msgs/msg/Vector3Stamped', encoding='ros2msg', data=b'').write(head)
    Channel(
        id=1, schema_id=1, topic='/disturbance_torque', message_encoding='cdr', metadata={}
    ).write(head)
    one = RecordBuilder()
    Message(channel_id=1, sequence=0, log_time=1, publish_time=1, data=data).write(one)
    record = one.end()
    return head.end() + record, record


def _skippable(n: int) -> bytes:
    """Return a zstd skippable frame of ``n`` >= 8 bytes (ignored by a decompressor)."""
    return struct.pack('<II', 0x184D2A50, n - 8) + b'\0' * (n - 8)


def chunk_bomb(
    path: Path, n_chunks: int = 40, ratio: float | None = None, chunk_bytes: int = 1 << 20
) -> Path:
    """
    Build the issue's repro.

    ``n_chunks`` chunks of ``chunk_bytes`` of identical torque messages, zstd at level 19 (~7000×:
    forty 1 MiB chunks in 8 KB); ``ratio``: padded (a skippable frame) to expand just that many
    times instead.
    """
    first, record = _torque_records()
    body = record * (chunk_bytes // len(record))
    compressed = zstandard.ZstdCompressor(level=19).compress(body)
    if ratio is not None:
        compressed += _skippable(max(8, int(len(body) / ratio) - len(compressed)))
    b = RecordBuilder()
    Header(profile='ros2', library='bomb').write(b)
    for raw, data in [(first, zstandard.ZstdCompressor().compress(first))] + [
        (body, compressed)
    ] * n_chunks:
        Chunk(
            message_start_time=1,
            message_end_time=1,
            uncompressed_size=len(raw),
            uncompressed_crc=zlib.crc32(raw),
            compression='zstd',
            data=data,
        ).write(b)
    DataEnd(data_section_crc=0).write(b)
    Footer(summary_start=0, summary_offset_start=0, summary_crc=0).write(b)
    path.write_bytes(b'\x89MCAP0\r\n' + b.end() + b'\x89MCAP0\r\n')
    return path


def test_forty_highly_compressed_1_mib_chunks_in_8_kb_are_refused_in_one_line(tmp_path):
    """(issue 17.2: 8.6 KB expanding to 39 MiB; report took 25 s and 310 MB, replay > 120 s)."""
    f = chunk_bomb(tmp_path / 'bomb.mcap')
    assert f.stat().st_size < 10_000
    assert_refused(f, tmp_path, 'decompression bomb')


def test_the_refusal_comes_before_anything_is_decompressed(tmp_path):
    from sat_equilibria_ros.review.report import timeline

    f = chunk_bomb(tmp_path / 'bomb.mcap')
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.perf_counter()
    for read in (
        bag.scan,
        bag.list_topics,
        bag.read_metadata,
        lambda p: list(bag.read_messages(p)),
        lambda p: timeline([p]),
    ):
        with pytest.raises(LogError, match='over the limit of 1000×'):
            read(f)
    assert time.perf_counter() - t0 < 5.0
    assert (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024 < 50  # MB


def test_chunks_just_under_the_ratio_limit_meet_the_files_budget(tmp_path):
    """
    Each chunk expands 900× (under the 1000× of a chunk).

    Forty of them, 40 MiB from a 47 KB file, are over the file's budget (200× its size, at least 8
    MiB) and refused at once.
    """
    f = chunk_bomb(tmp_path / 'padded.mcap', ratio=900)
    assert f.stat().st_size < 50_000
    with pytest.raises(LogError, match="the file's"):
        bag.scan(f)
    assert_refused(f, tmp_path, 'decompression bomb', seconds=30)


def test_a_small_file_may_always_expand_to_the_floor(tmp_path):
    """
    Seven 1 MiB chunks at 900× (7 MiB from 8 KB, over 200× the file).

    Under the 8 MiB floor, the file reads.
    """
    f = chunk_bomb(tmp_path / 'small.mcap', n_chunks=7, ratio=900)
    assert 7 * (1 << 20) > bag.MAX_FILE_RATIO * f.stat().st_size
    result = bag.scan(f)
    assert result.complete and result.message_count > 7 * 12_000


def _chunk_ratios(path: Path) -> list[float]:
    with open(path, 'rb') as fh:
        return [
            r.uncompressed_size / len(r.data)
            for r in StreamReader(fh, emit_chunks=True).records
            if isinstance(r, Chunk)
        ]


def _record(directory: Path, topic: str, make, n: int, compression: str = 'zstd') -> Path:
    from sat_equilibria_ros.ros.node import INPUT_QOS

    rec = McapRecorder(directory, flush_period_s=1e9, compression=compression)
    rec.add_topic(topic, type(make(0)), INPUT_QOS)
    for k in range(n):
        rec.write(topic, make(k), 1_000_000_000 + k * 1_000_000)
    rec.close()
    return directory


def _pose_array(k: int):
    from geometry_msgs.msg import Pose, PoseArray
    from msg_adapters import ns_to_stamp

    m = PoseArray(poses=[Pose() for _ in range(24)])
    m.header.stamp, m.header.frame_id = ns_to_stamp(1_000_000_000 + k * 1_000_000), 'orbital'
    return m


def _classification(k: int):
    from diagnostic_msgs.msg import DiagnosticStatus, KeyValue

    values = {
        'status': 'ok',
        'a': '0.1',
        'b': '-0.2',
        'c': '0.05',
        'equilibria_count': '24',
        'stable_count': '2',
        'region': 'r',
        'events': '',
    }
    return DiagnosticStatus(
        name='advisor', message='ok', values=[KeyValue(key=a, value=b) for a, b in values.items()]
    )


@pytest.mark.parametrize('compression', ['zstd', 'lz4'])
def test_the_recorders_most_repetitive_advisor_messages_stay_far_under_the_limits(
    tmp_path, compression
):
    """
    The justification of the limits, measured.

    Constant equilibria (24 poses) and identical classifications, stamps advancing, in ~1 MiB
    chunks: ~120× a chunk and ~50× the file (zstd), a quarter of the limits or less; and every such
    file reads.
    """
    for name, topic, make, n in (
        ('poses', '/equilibria', _pose_array, 4000),
        ('status', '/classification', _classification, 20000),
    ):
        d = _record(tmp_path / f'{name}_{compression}', topic, make, n, compression)
        (f,) = bagdir.bag_files(d)
        ratios = _chunk_ratios(f)
        assert len(ratios) >= 3 and max(ratios) < bag.MAX_CHUNK_RATIO / 4, ratios
        with open(f, 'rb') as fh:
            expanded = sum(
                r.uncompressed_size
                for r in StreamReader(fh, emit_chunks=True).records
                if isinstance(r, Chunk)
            )
        assert expanded / f.stat().st_size < bag.MAX_FILE_RATIO / 2, (expanded, f.stat().st_size)
        result = bag.scan(f)
        assert result.complete and result.message_count == n


def test_an_honest_small_recording_of_large_constant_messages_reads_under_the_floor(tmp_path):
    """
    Constant 10 kB strings compress ~800× a chunk and ~300× over a small file.

    That is over MAX_FILE_RATIO: the floor lets such a file, 5 MB expanded, read.
    """
    from std_msgs.msg import String

    d = _record(tmp_path / 'strings', '/chatter', lambda k: String(data='x' * 10_000), 500)
    (f,) = bagdir.bag_files(d)
    assert bag.MAX_FILE_RATIO * f.stat().st_size < 500 * 10_000 < bag.FILE_FLOOR_BYTES
    result = bag.scan(f)
    assert result.complete and result.message_count == 500
    p, _ = run('report', str(d), '--out', str(tmp_path / 'r.png'))
    assert (
        p.returncode == 0 and 'nothing to do' in p.stderr
    )  # (no advisor inputs: a warning, not an error)


# --- item 3: hostile bag directories -----------------------------------------------------------


@pytest.fixture()
def bag_dir(tmp_path) -> Path:
    """Return a bag directory with one honest file (a few torques) and its metadata."""
    from geometry_msgs.msg import Vector3Stamped

    d = _record(tmp_path / 'bag', '/disturbance_torque', lambda k: Vector3Stamped(), 5)
    assert (d / 'metadata.yaml').is_file() and len(bagdir.bag_files(d)) == 1
    return d


@pytest.fixture()
def unblock_fifos():
    """
    Open for writing, and close at once, any FIFO given to it that a reader is blocked on.

    A reader which opens a FIFO (the bug) then reads an empty file instead of hanging the test
    run. The returned function registers a FIFO.
    """
    import errno
    import threading

    fifos: list[Path] = []
    done = threading.Event()

    def watch() -> None:
        while not done.wait(0.2):
            for fifo in list(fifos):
                try:
                    os.close(
                        os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
                    )  # a reader waits: EOF for it
                except OSError as err:
                    if err.errno not in (errno.ENXIO, errno.ENOENT):
                        raise

    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    yield fifos.append
    done.set()
    thread.join()


def _mkfifo(path: Path, unblock) -> Path:
    os.mkfifo(path)
    unblock(path)
    return path


def _alias_bomb() -> str:
    """Nine levels of nine aliases: 9⁹ ≈ 387 million strings from 1 kB of YAML."""
    lines = [
        'l0: &l0 ["bag_0.mcap", "bag_0.mcap", "bag_0.mcap", "bag_0.mcap", "bag_0.mcap", '
        '"bag_0.mcap", "bag_0.mcap", "bag_0.mcap", "bag_0.mcap"]'
    ]
    for k in range(1, 9):
        lines.append(f'l{k}: &l{k} [' + ', '.join([f'*l{k - 1}'] * 9) + ']')
    lines.append(
        'rosbag2_bagfile_information:\n  version: 9\n  relative_file_paths: ['
        + ', '.join(['*l8'] * 9)
        + ']'
    )
    return '\n'.join(lines) + '\n'


def test_an_alias_bomb_in_metadata_yaml_is_refused_in_one_line(bag_dir, tmp_path):
    """(issue 17.3: report past 1.9 GB and climbing; the same in replay and recover)."""
    (bag_dir / 'metadata.yaml').write_text(_alias_bomb())
    assert_refused(bag_dir, tmp_path, 'alias')


@pytest.mark.parametrize('kind', ['listed', 'unlisted'])
def test_a_fifo_named_like_a_bag_file_is_refused_without_blocking(
    bag_dir, tmp_path, kind, unblock_fifos
):
    """(issue 17.3: a FIFO named *_0.mcap hung report and recover)."""
    _mkfifo(bag_dir / 'bag_7.mcap', unblock_fifos)
    if kind == 'listed':
        meta = bag_dir / 'metadata.yaml'
        meta.write_text(
            meta.read_text().replace(
                'relative_file_paths:\n', 'relative_file_paths:\n  - bag_7.mcap\n'
            )
        )
        assert '- bag_7.mcap' in meta.read_text()
    assert_refused(bag_dir, tmp_path, 'not a regular file (a FIFO)')


def test_fifos_devices_and_directories_are_refused_as_logs_and_as_metadata(
    tmp_path, bag_dir, unblock_fifos
):
    fifo = _mkfifo(tmp_path / 'fifo.mcap', unblock_fifos)
    for bad in (fifo, Path('/dev/zero'), tmp_path):
        with pytest.raises(LogError, match='not a regular file'):
            bag.scan(bad)
    p, _ = run('report', str(fifo), '--out', str(tmp_path / 'r.png'))
    assert p.returncode == 2 and one_line_error(p) and 'FIFO' in p.stderr
    meta = bag_dir / 'metadata.yaml'
    meta.unlink()
    _mkfifo(meta, unblock_fifos)
    assert_refused(bag_dir, tmp_path, 'metadata.yaml: not a regular file')
    meta.unlink()
    meta.symlink_to('/dev/zero')
    with pytest.raises(LogError, match='character device'):
        bagdir.bag_files(bag_dir)


@pytest.mark.parametrize(
    'name, text, needle',
    [
        (
            'non-UTF-8',
            b'rosbag2_bagfile_information:\n  relative_file_paths: [\xff\xfe.mcap]\n',
            'not UTF-8',
        ),
        (
            'an integer',
            b'rosbag2_bagfile_information:\n  relative_file_paths: 5\n',
            'relative_file_paths is int',
        ),
        (
            'numbers in the list',
            b'rosbag2_bagfile_information:\n  relative_file_paths: [bag_0.mcap, 7]\n',
            'holding int',
        ),
        ('a list at the top', b'- rosbag2_bagfile_information\n', 'not a mapping'),
        (
            '100k-deep nesting',
            b'rosbag2_bagfile_information:\n  relative_file_paths: '
            + b'[' * 100_000
            + b']' * 100_000
            + b'\n',
            'nest',
        ),  # (ours, or libyaml's own limit of 1000)
        (
            '40-deep nesting',
            b'rosbag2_bagfile_information:\n  relative_file_paths: '
            + b'[' * 40
            + b']' * 40
            + b'\n',
            'nested more than 32 deep',
        ),
        (
            'not YAML',
            b'rosbag2_bagfile_information: [unclosed\n  relative_file_paths: {\n',
            'not YAML',
        ),
        ('too large', b'# ' + b'x' * (5 * 1024 * 1024) + b'\n', 'larger than'),
    ],
)
def test_malformed_metadata_is_a_one_line_error(bag_dir, tmp_path, name, text, needle):
    """
    Issue 17.3: some of these cases gave tracebacks.

    They were non-UTF-8 metadata, relative_file_paths: 5 and 100k-deep nesting.
    """
    (bag_dir / 'metadata.yaml').write_bytes(text)
    with pytest.raises(LogError, match=needle):
        bagdir.bag_files(bag_dir)
    commands = reader_commands(bag_dir, tmp_path)
    assert_refused(
        bag_dir,
        tmp_path,
        needle,
        commands if name in ('non-UTF-8', '100k-deep nesting') else commands[:1],
    )


def test_deep_nesting_is_refused_before_any_node_is_composed_by_the_pure_python_loader_too(
    monkeypatch,
):
    from sat_equilibria_ros.logs import untrusted
    import yaml

    monkeypatch.setattr(untrusted, '_SafeLoader', yaml.SafeLoader)
    with pytest.raises(LogError, match='nested more than 32 deep'):
        untrusted.load_yaml('[' * 100_000 + ']' * 100_000, 'deep.yaml')
    with pytest.raises(LogError, match='alias'):
        untrusted.load_yaml(_alias_bomb(), 'bomb.yaml')
    assert untrusted.load_yaml('a: [1, b]', 'ok.yaml') == {'a': [1, 'b']}


def test_an_alias_in_a_channels_qos_text_is_not_expanded():
    from sat_equilibria_ros.logs.definitions import parse_qos_yaml

    assert parse_qos_yaml(_alias_bomb()) == []
    assert parse_qos_yaml('- history: keep_last\n  depth: 1\n') == [
        {'history': 'keep_last', 'depth': 1}
    ]


# --- absurd numbers in recorded messages -------------------------------------------------------


def test_a_classification_with_a_309_digit_count_is_skipped_with_a_warning_and_the_report_made(
    tmp_path,
):
    """
    Issue 17: a 309-digit equilibria_count made report produce nothing.

    One classification with such a count was enough.
    """
    from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
    from geometry_msgs.msg import Vector3Stamped
    from msg_adapters import ns_to_stamp
    from sat_equilibria_ros.ros.node import INPUT_QOS

    rec = McapRecorder(tmp_path / 'absurd', flush_period_s=0.0)
    rec.add_topic('/disturbance_torque', Vector3Stamped, INPUT_QOS)
    rec.add_topic('/classification', DiagnosticStatus, INPUT_QOS)
    for k, count in enumerate(('12', '9' * 309, '9' * 5000, '-3', '12')):
        t = Vector3Stamped()
        t.header.stamp = ns_to_stamp((1 + k) * 1_000_000_000)
        t.vector.x = 1e308 if k == 1 else 1e-6
        rec.write('/disturbance_torque', t, (1 + k) * 1_000_000_000)
        values = {
            'status': 'ok',
            'a': '1e309',
            'b': '0.2',
            'c': '-0.1',
            'equilibria_count': count,
            'stable_count': '2',
            'region': 'r',
        }
        rec.write(
            '/classification',
            DiagnosticStatus(values=[KeyValue(key=a, value=b) for a, b in values.items()]),
            (1 + k) * 1_000_000_000 + 500_000_000,
        )
    rec.close()
    out = tmp_path / 'absurd.png'
    p, _ = run('report', str(rec.directory), '--out', str(out))
    assert 'Traceback' not in p.stderr and p.returncode == 1, p.stderr
    assert out.stat().st_size > 0 and 'equilibria 12–12' in out.with_suffix('.txt').read_text()
    assert 'could not be decoded' in p.stderr or 'unusable' in p.stderr
    assert 'equilibria_count' in p.stderr
