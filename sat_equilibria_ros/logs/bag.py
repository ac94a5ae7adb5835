# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Reading side of the recorder: MCAP files, finished or cut off by ``kill -9``.

The file is read sequentially, one record at a time: this module frames each record
itself (opcode, length) and stops at the first one that is not complete in the file, or
whose content does not parse (a chunk whose CRC or compression fails, a zero opcode as
left by a file system after a power loss).  Each complete record is parsed by mcap's
``StreamReader``, chunks are opened with mcap's ``breakup_chunk`` (CRC checked).  So a
file without summary and footer yields every message of every complete chunk, in file
order, and the iteration ends cleanly instead of raising.

- :func:`read_messages` — the messages, deserialized (``rclpy.serialization``);
- :func:`list_topics` — topics, types, encodings, channel metadata, message counts;
- :func:`recover` — a finished, indexed copy of everything readable;
- :func:`scan` — whether a file is complete and how much of it is readable.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
import importlib
import io
import itertools
from pathlib import Path
import re
import struct
from typing import Any, BinaryIO
import zlib

from mcap.data_stream import ReadDataStream
from mcap.exceptions import EndOfFile
from mcap.opcode import Opcode
from mcap.records import (
    Channel,
    Chunk,
    DataEnd,
    Footer,
    Header,
    McapRecord,
    Message,
    Metadata,
    Schema,
)
from mcap.stream_reader import StreamReader

from .definitions import LIBRARY, share_directory
from .mcap_file import McapFile
from .untrusted import open_regular
from ..errors import LogError

__all__ = [
    'BagMessage',
    'CHUNK_FLOOR_BYTES',
    'FILE_FLOOR_BYTES',
    'MAX_CHUNK_BYTES',
    'MAX_CHUNK_RATIO',
    'MAX_FILE_RATIO',
    'ScanResult',
    'TopicInfo',
    'list_topics',
    'read_messages',
    'recover',
    'scan',
]

_MAGIC = b'\x89MCAP0\r\n'
_RECORD_HEAD = struct.Struct('<BQ')
#: Largest decompressed chunk accepted (bytes).  rosbag2 and this package write chunks of
#: about 1 MiB; a chunk that claims or decompresses to more is treated as damage (the read
#: stops there): a small file must not expand to gigabytes in memory.
MAX_CHUNK_BYTES = 64 * 1024 * 1024
#: Expansion limits, so that what a read costs (time and memory) is bounded by the bytes on
#: disk (issue 17.2).  Measured on this package's recorder (zstd, ~1 MiB chunks, stamps
#: advancing): Vector3Stamped 7.7× per chunk (3× over the file, the message indexes are not
#: compressed), DiagnosticStatus with ten key/values 49× (14×), a constant 24-pose PoseArray
#: 120× (48×), constant 1 kB strings 150× (42×), constant 10 kB strings 800× (317×); lz4
#: about half of zstd.  A chunk of zeros compresses 5 000–30 000× (1 MiB to 40–200 bytes).
#:
#: * every chunk may expand at most ``MAX_CHUNK_RATIO`` times its compressed size (above
#:   ``CHUNK_FLOOR_BYTES``, which any chunk may hold: a flush of a few messages, a single
#:   blank image): 1000× is above every honest chunk measured and below any bomb;
#: * the chunks of a file together at most ``MAX_FILE_RATIO`` times the file's size, or
#:   ``FILE_FLOOR_BYTES`` for a small file: 200× is four times the most any advisor log
#:   measured reaches over a whole file (48×); the floor (8 recorder chunks) lets a short
#:   honest recording of highly repetitive messages read whatever its ratio, and bounds
#:   what a tiny hostile file can cost (a few seconds of ``report``).
#:
#: The claims of every chunk are summed before anything is read (a file over either limit
#: is refused at once with a ``LogError``); each chunk is then decompressed with a hard
#: output limit of what it claims.
MAX_CHUNK_RATIO = 1000
CHUNK_FLOOR_BYTES = 64 * 1024
MAX_FILE_RATIO = 200
FILE_FLOOR_BYTES = 8 * 1024 * 1024


@dataclass(frozen=True)
class BagMessage:
    """One recorded message."""

    topic: str
    type_name: str  # e.g. "geometry_msgs/msg/Vector3Stamped" (the schema name)
    log_time_ns: int
    msg: Any  # the deserialized ROS message (None if not deserialized)
    raw: bytes  # CDR bytes as recorded
    publish_time_ns: int = 0
    sequence: int = 0


@dataclass(frozen=True)
class TopicInfo:
    topic: str
    type_name: str
    message_encoding: str
    schema_encoding: str
    metadata: dict[str, str]
    message_count: int


@dataclass
class ScanResult:
    """What a sequential read found: ``complete`` iff the footer was reached."""

    complete: bool = False
    readable_bytes: int = 0  # offset just past the last record that was read
    file_bytes: int = 0
    reason: str = ''  # why the read stopped early ("" when complete)
    message_count: int = 0
    orphans: int = 0  # messages whose channel record is missing (not decodable, skipped)
    profile: str = ''
    library: str = ''


@dataclass
class _State:
    result: ScanResult
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)


def _parse_record(buf: bytes) -> McapRecord | None:
    """
    Parse one complete record (head + body) with mcap's StreamReader.

    Return None for an unknown opcode.
    """
    reader = StreamReader(io.BytesIO(buf), skip_magic=True, emit_chunks=True)
    try:
        return next(iter(reader.records))
    except (EndOfFile, StopIteration):
        return None  # an opcode mcap does not know: skipped, as the spec asks


def _records(path: str | Path, state: _State) -> Iterator[McapRecord]:
    """Record of the data section (chunks opened), up to the footer or the first damage."""
    res = state.result
    with open_regular(path) as f:  # (a FIFO would block: refused)
        f.seek(0, io.SEEK_END)
        size = res.file_bytes = f.tell()
        f.seek(0)
        magic = f.read(len(_MAGIC))
        if magic != _MAGIC:
            if len(magic) < len(_MAGIC) and _MAGIC.startswith(
                magic
            ):  # (a file cut before or in the magic)
                res.reason = 'empty file' if not magic else 'truncated inside the leading magic'
                return
            raise LogError(f'{path}: not an MCAP file (no MCAP magic at its start)')
        res.readable_bytes = f.tell()
        _check_expansion(path, f, size)
        f.seek(len(_MAGIC))
        while True:
            start = f.tell()
            head = f.read(_RECORD_HEAD.size)
            if len(head) < _RECORD_HEAD.size:
                res.reason = (
                    'end of file without footer' if not head else 'truncated record header'
                )
                return
            opcode, length = _RECORD_HEAD.unpack(head)
            if opcode == 0:
                res.reason = f'invalid opcode 0 at offset {start}'
                return
            if length > size - f.tell():
                res.reason = (
                    f'record at offset {start} truncated ({size - f.tell()} of {length} bytes)'
                )
                return
            if opcode == _CHUNK_OPCODE and length > MAX_CHUNK_BYTES:
                res.reason = (
                    f'chunk at offset {start} is {length} bytes, '
                    f'over the limit of {MAX_CHUNK_BYTES}'
                )
                return
            body = f.read(length)
            try:
                record = _parse_record(head + body)
            except Exception as exc:  # malformed fields
                res.reason = f'unreadable record at offset {start}: {type(exc).__name__}: {exc}'
                return
            if isinstance(record, Chunk):
                _check_ratio(
                    path, start, record.uncompressed_size, len(record.data)
                )  # (checked before, too)
            try:
                inner: Iterable[McapRecord] = (
                    _open_chunk(record)
                    if isinstance(record, Chunk)
                    else [record]
                    if record
                    else []
                )
            except Exception as exc:  # CRC mismatch, bad compression
                res.reason = f'unreadable record at offset {start}: {type(exc).__name__}: {exc}'
                return
            res.readable_bytes = f.tell()
            records = iter(inner)
            while True:
                try:
                    rec = next(records)
                except StopIteration:
                    break
                except Exception as exc:  # a malformed record inside a chunk whose CRC holds
                    res.reason = (
                        f'unreadable record in the chunk at offset {start}: '
                        f'{type(exc).__name__}: {exc}'
                    )
                    return
                if isinstance(rec, Schema):
                    state.schemas[rec.id] = rec
                elif isinstance(rec, Channel):
                    state.channels[rec.id] = rec
                elif isinstance(rec, Header):
                    res.profile, res.library = rec.profile, rec.library
                elif isinstance(rec, Message):
                    res.message_count += 1
                yield rec
            if isinstance(record, Footer):
                if f.read(len(_MAGIC)) == _MAGIC:
                    res.complete = True
                    res.reason = ''
                    res.readable_bytes = f.tell()
                else:
                    res.reason = 'trailing magic missing after the footer'
                return


_CHUNK_OPCODE = 0x06
_CHUNK_HEAD = struct.Struct('<QQQII')  # start, end, uncompressed size, crc, compression length


def _check_ratio(path: str | Path, offset: int, claimed: int, compressed: int) -> None:
    """``LogError`` for a chunk that expands over ``MAX_CHUNK_RATIO`` (above the floor)."""
    if (
        claimed > max(CHUNK_FLOOR_BYTES, MAX_CHUNK_RATIO * compressed)
        and claimed <= MAX_CHUNK_BYTES
    ):
        raise LogError(
            f'{path}: the chunk at offset {offset} expands {claimed / max(compressed, 1):.0f}× '
            f'({compressed} bytes to {claimed}), over the limit of {MAX_CHUNK_RATIO}×: '
            'a decompression bomb? (refused)'
        )


def _check_expansion(path: str | Path, f: BinaryIO, size: int) -> None:
    """
    Refuse (``LogError``) a file whose chunks claim to decompress to too much.

    Too much: more than ``MAX_FILE_RATIO`` times the file's size (or ``FILE_FLOOR_BYTES``)
    for all its chunks together, or over ``MAX_CHUNK_RATIO`` for one chunk.  The check is a
    pass over the record heads that reads only the fixed fields of each chunk, before any data.

    It frames records as ``_records`` does and stops where that read would (truncation, an
    opcode 0, a chunk over ``MAX_CHUNK_BYTES``, fields that do not fit the record: damage,
    reported by the read itself).  A chunk decompresses to at most what it claims, so the
    claims bound what the read can cost.
    """
    budget = max(FILE_FLOOR_BYTES, MAX_FILE_RATIO * size)
    total = 0
    offset = f.seek(len(_MAGIC))
    while True:
        head = f.read(_RECORD_HEAD.size)
        if len(head) < _RECORD_HEAD.size:
            return
        opcode, length = _RECORD_HEAD.unpack(head)
        end = offset + _RECORD_HEAD.size + length
        if opcode == 0 or end > size or (opcode == _CHUNK_OPCODE and length > MAX_CHUNK_BYTES):
            return
        if opcode == _CHUNK_OPCODE:
            fields = f.read(_CHUNK_HEAD.size)
            if len(fields) < _CHUNK_HEAD.size:
                return
            _, _, claimed, _, compression_length = _CHUNK_HEAD.unpack(fields)
            fixed = (
                _CHUNK_HEAD.size + compression_length + 8
            )  # ... then the records' length, the records
            if fixed > length:
                return
            f.seek(compression_length, io.SEEK_CUR)
            compressed = struct.unpack('<Q', f.read(8))[0]
            if compressed > length - fixed or claimed > MAX_CHUNK_BYTES:
                return
            _check_ratio(path, offset, claimed, compressed)
            total += claimed
            if total > budget:
                raise LogError(
                    f'{path}: its chunks expand to more than {budget} bytes, over the limit of '
                    f"{MAX_FILE_RATIO}× the file's {size} bytes "
                    f'(or {FILE_FLOOR_BYTES >> 20} MiB): '
                    'a decompression bomb? (refused)'
                )
        offset = f.seek(end)


def _open_chunk(chunk: Chunk) -> Iterator[McapRecord]:
    """
    Return the records of a chunk, decompressed with a hard output limit and CRC-checked.

    The limit is what the chunk claims, at most ``MAX_CHUNK_BYTES``; the records are then
    parsed one at a time (mcap's record readers).
    """
    if chunk.uncompressed_size > MAX_CHUNK_BYTES:
        raise LogError(
            f'chunk claims {chunk.uncompressed_size} bytes uncompressed, '
            f'over the limit {MAX_CHUNK_BYTES}'
        )
    data = chunk.data
    if chunk.compression == 'zstd':
        import zstandard

        reader = zstandard.ZstdDecompressor().stream_reader(io.BytesIO(data))
        data = reader.read(chunk.uncompressed_size + 1)
    elif chunk.compression == 'lz4':
        import lz4.frame

        data = lz4.frame.LZ4FrameDecompressor().decompress(
            data, max_length=chunk.uncompressed_size + 1
        )
    # any other compression string is read as uncompressed data, as mcap's own reader does
    if chunk.uncompressed_crc and zlib.crc32(data) != chunk.uncompressed_crc:
        raise LogError(f'chunk CRC mismatch (compression {chunk.compression!r})')
    if len(data) != chunk.uncompressed_size:
        raise LogError(
            f'chunk decompresses to {"more than " if len(data) > chunk.uncompressed_size else ""}'
            f'{len(data)} bytes, not the {chunk.uncompressed_size} it claims'
        )
    return _chunk_records(bytes(data))


def _chunk_records(data: bytes) -> Iterator[McapRecord]:
    """
    Yield the Schema, Channel and Message records of decompressed chunk data, one at a time.

    As mcap's ``breakup_chunk`` does, without building the whole list.
    """
    stream = ReadDataStream(io.BytesIO(data))
    end = len(data)
    while stream.count < end:
        opcode = stream.read1()
        length = stream.read8()
        if opcode == Opcode.CHANNEL:
            yield Channel.read(stream)
        elif opcode == Opcode.MESSAGE:
            yield Message.read(stream, length)
        elif opcode == Opcode.SCHEMA:
            yield Schema.read(stream)
        else:
            stream.read(length)  # an unknown record inside a chunk: skipped


@dataclass(frozen=True)
class _Raw:
    channel: Channel
    schema: Schema | None
    message: Message


def _raw_messages(
    records: Iterable[McapRecord],
    state: _State,
    on_record: Callable[[McapRecord], None] | None = None,
) -> Iterator[_Raw]:
    """Messages with their channel and schema; ``on_record`` sees every data-section record."""
    in_data = True
    for rec in records:
        if isinstance(rec, DataEnd):
            in_data = False  # the summary repeats schemas/channels; no messages follow
        if on_record is not None and in_data:
            on_record(rec)
        if isinstance(rec, Message):
            channel = state.channels.get(rec.channel_id)
            if channel is None:
                state.result.orphans += (
                    1  # a message before (or without) its channel: not decodable
                )
                continue
            yield _Raw(channel, state.schemas.get(channel.schema_id), rec)


_CLASSES: dict[str, type] = {}
#: ``pkg/msg/Type`` (or ``pkg/Type``) as ROS spells interface names; nothing else is imported.
_TYPE_NAME = re.compile(r'^([a-z][a-z0-9_]*)/(?:(msg)/)?([A-Z][A-Za-z0-9]*)$')


def message_class(type_name: str) -> type:
    """
    Return the rclpy class of ``pkg/msg/Type``.

    As rosidl_runtime_py's get_message finds it, or by the same import.  The name comes from
    a file, so it is checked first: only a ROS message name is imported, and only a generated
    message class (it has rosidl's type support) is returned.
    """
    cls = _CLASSES.get(type_name)
    if cls is None:
        m = _TYPE_NAME.match(type_name)
        if not m:
            raise LogError(f'not a ROS message type name: {type_name!r}')
        try:  # an installed ROS interface package (its .msg file in the ament index), then import
            if not (share_directory(m.group(1)) / 'msg' / f'{m.group(3)}.msg').is_file():
                raise ImportError(type_name)
            module = importlib.import_module(f'{m.group(1)}.msg')
            cls = getattr(module, m.group(3))
        except (ImportError, AttributeError, LookupError):
            raise LogError(f'message type {type_name!r} is not installed') from None
        if not (
            isinstance(cls, type)
            and hasattr(cls, '_TYPE_SUPPORT')
            and hasattr(cls, 'get_fields_and_field_types')
        ):
            raise LogError(f'{type_name!r} is not a generated ROS message class')
        _CLASSES[type_name] = cls
    return cls


def read_messages(
    path: str | Path,
    topics: Iterable[str] | None = None,
    deserialize: bool = True,
    undecodable: list[str] | None = None,
    scan_result: ScanResult | None = None,
) -> Iterator[BagMessage]:
    """
    Messages of ``path`` in file order, also when the file was cut off (see module doc).

    ``topics``: only these.  ``deserialize=False`` leaves ``msg`` None (raw CDR only).  A
    message that cannot be deserialized (not CDR, an unknown type, bytes that are not its
    type's CDR) raises ``LogError``, unless ``undecodable`` is a list: then it is skipped and
    a one-line description appended.  ``scan_result``, if given, is filled in as the read
    goes (complete or not, why it stopped).  A file that is not MCAP raises ``LogError``.
    """
    from rclpy.serialization import deserialize_message

    wanted = None if topics is None else set(topics)
    state = _State(scan_result if scan_result is not None else ScanResult())
    for raw in _raw_messages(_records(path, state), state):
        channel, schema, message = raw.channel, raw.schema, raw.message
        if wanted is not None and channel.topic not in wanted:
            continue
        type_name = schema.name if schema is not None else ''
        msg = None
        if deserialize:
            try:
                if channel.message_encoding != 'cdr' or not type_name:
                    raise LogError(
                        f'encoding {channel.message_encoding!r} with schema {type_name!r} '
                        'is not ROS CDR'
                    )
                msg = deserialize_message(message.data, message_class(type_name))
            except Exception as err:
                text = (
                    f'{channel.topic} at log time {message.log_time}: {type(err).__name__}: {err}'
                )
                if undecodable is None:
                    raise LogError(f'{path}: cannot decode {text}') from None
                undecodable.append(text)
                continue
        yield BagMessage(
            channel.topic,
            type_name,
            message.log_time,
            msg,
            bytes(message.data),
            message.publish_time,
            message.sequence,
        )


def read_metadata(path: str | Path) -> dict[str, dict[str, str]]:
    """Metadata records of ``path`` by name (also from a truncated file)."""
    from mcap.records import Metadata

    out: dict[str, dict[str, str]] = {}
    for rec in _records(path, _State(ScanResult())):
        if isinstance(rec, Metadata):
            out[rec.name] = dict(rec.metadata)
    return out


def scan(path: str | Path) -> ScanResult:
    """Read the whole file once: complete or not, readable bytes, message count, why it stopped."""
    state = _State(ScanResult())
    for _ in _records(path, state):
        pass
    return state.result


def list_topics(path: str | Path) -> list[TopicInfo]:
    """Topics of ``path`` (in channel order) with message counts, by a sequential read."""
    state = _State(ScanResult())
    counts: dict[int, int] = {}
    for raw in _raw_messages(_records(path, state), state):
        counts[raw.channel.id] = counts.get(raw.channel.id, 0) + 1
    out = []
    for cid, ch in sorted(state.channels.items()):
        schema = state.schemas.get(ch.schema_id)
        out.append(
            TopicInfo(
                ch.topic,
                schema.name if schema else '',
                ch.message_encoding,
                schema.encoding if schema else '',
                dict(ch.metadata),
                counts.get(cid, 0),
            )
        )
    return out


def recover(in_path: str | Path, out_path: str | Path, compression: str = 'zstd') -> int:
    """
    Write a finished, indexed MCAP file with every readable message to ``out_path``.

    ``out_path`` must not exist.  Schemas, channels (with their metadata: QoS, type hash), the
    header's profile, the timestamps and sequence numbers are kept; metadata records other
    than ``rosbag2`` are copied; a new ``rosbag2`` record and the summary are written.
    Returns the number of messages.
    """
    in_path, out_path = Path(in_path), Path(out_path)
    if in_path.resolve() == out_path.resolve():
        raise ValueError('recover needs a different output path')
    state = _State(ScanResult())
    records = _records(in_path, state)
    first = next(records, None)  # the header: its profile goes to the copy
    profile = first.profile if isinstance(first, Header) else ''
    out = McapFile(
        out_path, compression=compression, library=f'{LIBRARY} recover', profile=profile or 'ros2'
    )
    try:
        schema_ids: dict[int, int] = {}
        channel_ids: dict[int, int] = {}
        metadata: list[Metadata] = []

        def on_record(rec: McapRecord) -> None:
            if isinstance(rec, Metadata) and rec.name != 'rosbag2':
                metadata.append(rec)

        count = 0
        everything = itertools.chain([first] if first is not None else [], records)
        for raw in _raw_messages(everything, state, on_record):
            ch, schema, msg = raw.channel, raw.schema, raw.message
            if ch.id not in channel_ids:
                sid = 0
                if schema is not None:
                    if schema.id not in schema_ids:
                        schema_ids[schema.id] = out.add_schema(
                            schema.name, schema.encoding, schema.data
                        )
                    sid = schema_ids[schema.id]
                channel_ids[ch.id] = out.add_channel(
                    ch.topic,
                    sid,
                    schema.name if schema else '',
                    ch.message_encoding,
                    dict(ch.metadata),
                )
            out.add_message(
                channel_ids[ch.id], msg.log_time, msg.publish_time, bytes(msg.data), msg.sequence
            )
            count += 1
        for rec in metadata:
            out.add_metadata(rec.name, dict(rec.metadata))
        out.finish()
    except BaseException:
        out.abandon()
        raise
    return count
