"""Reading side of the recorder: MCAP files, finished or cut off by ``kill -9``.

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

import importlib
import io
import itertools
import re
import struct
import zlib
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mcap.data_stream import ReadDataStream
from mcap.exceptions import EndOfFile
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, DataEnd, Footer, Header, McapRecord, Message, Metadata, Schema
from mcap.stream_reader import StreamReader

from ..errors import LogError
from .definitions import LIBRARY, share_directory
from .mcap_file import McapFile
from .untrusted import open_regular

__all__ = ["BagMessage", "MAX_CHUNK_BYTES", "ScanResult", "TopicInfo", "list_topics", "read_messages", "recover",
           "scan"]

_MAGIC = b"\x89MCAP0\r\n"
_RECORD_HEAD = struct.Struct("<BQ")
#: Largest decompressed chunk accepted (bytes).  rosbag2 and this package write chunks of
#: about 1 MiB; a chunk that claims or decompresses to more is treated as damage (the read
#: stops there): a small file must not expand to gigabytes in memory.
MAX_CHUNK_BYTES = 64 * 1024 * 1024
#: A chunk above 1 MiB may expand at most this many times (CDR compresses 2–10×; a bomb
#: 1000× and more), and a whole file at most this many times its size (or 256 MiB).
MAX_EXPANSION = 200
_FREE_CHUNK = 1024 * 1024
_FREE_TOTAL = 256 * 1024 * 1024


@dataclass(frozen=True)
class BagMessage:
    """One recorded message."""

    topic: str
    type_name: str          # e.g. "geometry_msgs/msg/Vector3Stamped" (the schema name)
    log_time_ns: int
    msg: Any                # the deserialized ROS message (None if not deserialized)
    raw: bytes              # CDR bytes as recorded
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
    readable_bytes: int = 0     # offset just past the last record that was read
    file_bytes: int = 0
    reason: str = ""            # why the read stopped early ("" when complete)
    message_count: int = 0
    orphans: int = 0            # messages whose channel record is missing (not decodable, skipped)
    profile: str = ""
    library: str = ""


@dataclass
class _State:
    result: ScanResult
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)


def _parse_record(buf: bytes) -> McapRecord | None:
    """Parse one complete record (head + body) with mcap's StreamReader; None for unknown opcodes."""
    reader = StreamReader(io.BytesIO(buf), skip_magic=True, emit_chunks=True)
    try:
        return next(iter(reader.records))
    except (EndOfFile, StopIteration):
        return None  # an opcode mcap does not know: skipped, as the spec asks


def _records(path: str | Path, state: _State) -> Iterator[McapRecord]:
    """Records of the data section (chunks opened), up to the footer or the first damage."""
    res = state.result
    with open_regular(path) as f:  # (a FIFO would block: refused)
        f.seek(0, io.SEEK_END)
        size = res.file_bytes = f.tell()
        f.seek(0)
        magic = f.read(len(_MAGIC))
        if magic != _MAGIC:
            if len(magic) < len(_MAGIC) and _MAGIC.startswith(magic):  # (a file cut before or in the magic)
                res.reason = "empty file" if not magic else "truncated inside the leading magic"
                return
            raise LogError(f"{path}: not an MCAP file (no MCAP magic at its start)")
        res.readable_bytes = f.tell()
        budget = max(_FREE_TOTAL, MAX_EXPANSION * size)  # decompressed bytes this file may hold
        while True:
            start = f.tell()
            head = f.read(_RECORD_HEAD.size)
            if len(head) < _RECORD_HEAD.size:
                res.reason = "end of file without footer" if not head else "truncated record header"
                return
            opcode, length = _RECORD_HEAD.unpack(head)
            if opcode == 0:
                res.reason = f"invalid opcode 0 at offset {start}"
                return
            if length > size - f.tell():
                res.reason = f"record at offset {start} truncated ({size - f.tell()} of {length} bytes)"
                return
            if opcode == _CHUNK_OPCODE and length > MAX_CHUNK_BYTES:
                res.reason = f"chunk at offset {start} is {length} bytes, over the limit of {MAX_CHUNK_BYTES}"
                return
            body = f.read(length)
            try:
                record = _parse_record(head + body)
                if isinstance(record, Chunk):
                    budget -= record.uncompressed_size
                    if budget < 0:
                        raise LogError(f"the chunks expand beyond {MAX_EXPANSION}× the file's size "
                                       "(a decompression bomb?)")
                    inner: Iterable[McapRecord] = _open_chunk(record)
                else:
                    inner = [record] if record else []
            except Exception as exc:  # CRC mismatch, bad compression, malformed fields
                res.reason = f"unreadable record at offset {start}: {type(exc).__name__}: {exc}"
                return
            res.readable_bytes = f.tell()
            records = iter(inner)
            while True:
                try:
                    rec = next(records)
                except StopIteration:
                    break
                except Exception as exc:  # a malformed record inside a chunk whose CRC holds
                    res.reason = f"unreadable record in the chunk at offset {start}: {type(exc).__name__}: {exc}"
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
                    res.reason = ""
                    res.readable_bytes = f.tell()
                else:
                    res.reason = "trailing magic missing after the footer"
                return


_CHUNK_OPCODE = 0x06


def _open_chunk(chunk: Chunk) -> Iterator[McapRecord]:
    """The records of a chunk, decompressed with a hard output limit (``MAX_CHUNK_BYTES``, and
    ``MAX_EXPANSION`` times its compressed size above 1 MiB) whatever the chunk claims,
    CRC-checked, then parsed one record at a time (mcap's record readers)."""
    if chunk.uncompressed_size > MAX_CHUNK_BYTES:
        raise LogError(f"chunk claims {chunk.uncompressed_size} bytes uncompressed, over the limit {MAX_CHUNK_BYTES}")
    if chunk.uncompressed_size > max(_FREE_CHUNK, MAX_EXPANSION * len(chunk.data)):
        raise LogError(f"chunk expands {chunk.uncompressed_size / max(len(chunk.data), 1):.0f}× "
                       f"(over {MAX_EXPANSION}×: a decompression bomb?)")
    data = chunk.data
    if chunk.compression == "zstd":
        import zstandard

        reader = zstandard.ZstdDecompressor().stream_reader(io.BytesIO(data))
        data = reader.read(chunk.uncompressed_size + 1)
    elif chunk.compression == "lz4":
        import lz4.frame

        data = lz4.frame.LZ4FrameDecompressor().decompress(data, max_length=chunk.uncompressed_size + 1)
    # any other compression string is read as uncompressed data, as mcap's own reader does
    if chunk.uncompressed_crc and zlib.crc32(data) != chunk.uncompressed_crc:
        raise LogError(f"chunk CRC mismatch (compression {chunk.compression!r})")
    if len(data) != chunk.uncompressed_size:
        raise LogError(f"chunk decompresses to {'more than ' if len(data) > chunk.uncompressed_size else ''}"
                       f"{len(data)} bytes, not the {chunk.uncompressed_size} it claims")
    return _chunk_records(bytes(data))


def _chunk_records(data: bytes) -> Iterator[McapRecord]:
    """The Schema, Channel and Message records of decompressed chunk data, one at a time (as
    mcap's ``breakup_chunk``, without building the whole list)."""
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


def _raw_messages(records: Iterable[McapRecord], state: _State,
                  on_record: Callable[[McapRecord], None] | None = None) -> Iterator[_Raw]:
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
                state.result.orphans += 1  # a message before (or without) its channel: not decodable
                continue
            yield _Raw(channel, state.schemas.get(channel.schema_id), rec)


_CLASSES: dict[str, type] = {}
#: ``pkg/msg/Type`` (or ``pkg/Type``) as ROS spells interface names; nothing else is imported.
_TYPE_NAME = re.compile(r"^([a-z][a-z0-9_]*)/(?:(msg)/)?([A-Z][A-Za-z0-9]*)$")


def message_class(type_name: str) -> type:
    """The rclpy class of ``pkg/msg/Type`` (rosidl_runtime_py's get_message, or the same import).

    The name comes from a file, so it is checked first: only a ROS message name is imported,
    and only a generated message class (it has rosidl's type support) is returned."""
    cls = _CLASSES.get(type_name)
    if cls is None:
        m = _TYPE_NAME.match(type_name)
        if not m:
            raise LogError(f"not a ROS message type name: {type_name!r}")
        try:  # an installed ROS interface package (its .msg file in the ament index), then import
            if not (share_directory(m.group(1)) / "msg" / f"{m.group(3)}.msg").is_file():
                raise ImportError(type_name)
            module = importlib.import_module(f"{m.group(1)}.msg")
            cls = getattr(module, m.group(3))
        except (ImportError, AttributeError, LookupError):
            raise LogError(f"message type {type_name!r} is not installed") from None
        if not (isinstance(cls, type) and hasattr(cls, "_TYPE_SUPPORT") and hasattr(cls, "get_fields_and_field_types")):
            raise LogError(f"{type_name!r} is not a generated ROS message class")
        _CLASSES[type_name] = cls
    return cls


def read_messages(path: str | Path, topics: Iterable[str] | None = None, deserialize: bool = True,
                  undecodable: list[str] | None = None, scan_result: ScanResult | None = None) -> Iterator[BagMessage]:
    """Messages of ``path`` in file order, also when the file was cut off (see module doc).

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
        type_name = schema.name if schema is not None else ""
        msg = None
        if deserialize:
            try:
                if channel.message_encoding != "cdr" or not type_name:
                    raise LogError(f"encoding {channel.message_encoding!r} with schema {type_name!r} is not ROS CDR")
                msg = deserialize_message(message.data, message_class(type_name))
            except Exception as err:
                text = f"{channel.topic} at log time {message.log_time}: {type(err).__name__}: {err}"
                if undecodable is None:
                    raise LogError(f"{path}: cannot decode {text}") from None
                undecodable.append(text)
                continue
        yield BagMessage(channel.topic, type_name, message.log_time, msg, bytes(message.data),
                         message.publish_time, message.sequence)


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
        out.append(TopicInfo(ch.topic, schema.name if schema else "", ch.message_encoding,
                             schema.encoding if schema else "", dict(ch.metadata), counts.get(cid, 0)))
    return out


def recover(in_path: str | Path, out_path: str | Path, compression: str = "zstd") -> int:
    """Write to ``out_path`` (must not exist) a finished, indexed MCAP file with every readable message.

    Schemas, channels (with their metadata: QoS, type hash), the header's profile, the
    timestamps and sequence numbers are kept; metadata records other than ``rosbag2`` are
    copied; a new ``rosbag2`` record and the summary are written.  Returns the number of
    messages.
    """
    in_path, out_path = Path(in_path), Path(out_path)
    if in_path.resolve() == out_path.resolve():
        raise ValueError("recover needs a different output path")
    state = _State(ScanResult())
    records = _records(in_path, state)
    first = next(records, None)  # the header: its profile goes to the copy
    profile = first.profile if isinstance(first, Header) else ""
    out = McapFile(out_path, compression=compression, library=f"{LIBRARY} recover", profile=profile or "ros2")
    try:
        schema_ids: dict[int, int] = {}
        channel_ids: dict[int, int] = {}
        metadata: list[Metadata] = []

        def on_record(rec: McapRecord) -> None:
            if isinstance(rec, Metadata) and rec.name != "rosbag2":
                metadata.append(rec)

        count = 0
        everything = itertools.chain([first] if first is not None else [], records)
        for raw in _raw_messages(everything, state, on_record):
            ch, schema, msg = raw.channel, raw.schema, raw.message
            if ch.id not in channel_ids:
                sid = 0
                if schema is not None:
                    if schema.id not in schema_ids:
                        schema_ids[schema.id] = out.add_schema(schema.name, schema.encoding, schema.data)
                    sid = schema_ids[schema.id]
                channel_ids[ch.id] = out.add_channel(ch.topic, sid, schema.name if schema else "",
                                                     ch.message_encoding, dict(ch.metadata))
            out.add_message(channel_ids[ch.id], msg.log_time, msg.publish_time, bytes(msg.data), msg.sequence)
            count += 1
        for rec in metadata:
            out.add_metadata(rec.name, dict(rec.metadata))
        out.finish()
    except BaseException:
        out.abandon()
        raise
    return count
