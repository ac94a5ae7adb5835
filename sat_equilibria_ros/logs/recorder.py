"""Crash-tolerant MCAP recorder whose files rosbag2 (Jazzy) reads as its own.

File layout (what rosbag2's MCAP storage plugin writes, ``rosbag2_storage_mcap``):

- header profile ``"ros2"``;
- one schema per message type: name ``pkg/msg/Type``, encoding ``"ros2msg"``, data the
  *complete* message definition — the type's ``.msg`` text, then for every nested type
  (depth first, each once) a line of 80 ``=``, a line ``MSG: pkg/Type`` and its ``.msg``
  text (rosbag2 ``docs/message_definition_encoding.md``; built like rosbag2_cpp's
  ``LocalMessageDefinitionSource``);
- one channel per topic: message encoding ``"cdr"``, metadata ``offered_qos_profiles``
  (YAML sequence of QoS mappings, metadata version 9 spelling — see
  :func:`qos_profiles_yaml`) and ``topic_type_hash`` (``RIHS01_…`` from the installed
  type description, empty if unknown);
- at close, a ``"rosbag2"`` metadata record whose ``serialized_metadata`` is the bag
  metadata (version 9), as ``MCAPStorage::update_metadata`` writes it, then the summary
  section and footer (repeated schemas and channels, chunk and message indexes,
  statistics).

Crash tolerance: messages are collected in a chunk in memory; :meth:`McapRecorder.flush`
(also called from :meth:`~McapRecorder.write` and :meth:`~McapRecorder.flush_if_due` once
``flush_period_s`` has passed since the last one) closes that chunk, hands it and its
message indexes to the OS (which is what survives ``kill -9``) and fsyncs the file
(what survives a power loss or kernel crash).  After a flush the file ends with a
complete record; a later crash leaves it without summary and footer, possibly with a
partly written record at the end: ``sat_equilibria_ros.bag`` reads every complete record
and stops there, and ``bag.recover`` writes a finished, indexed copy.  What was written
after the last flush is lost: at most ``flush_period_s`` of data, provided messages keep
arriving or a timer calls ``flush_if_due`` (``flush_thread=True`` starts such a timer).
A recorder that is never closed leaves the same kind of file.

Files are ``<path_prefix>_<YYYYmmddTHHMMSS>_<index>.mcap``: the UTC time the recorder was
created, and ``index`` = 0, 1, 2 … for the files of that recorder (an index already
taken on disk is skipped).  When a message is to be written and the current file,
finished now, could reach ``max_file_mb`` (written bytes + pending chunk uncompressed +
an upper estimate of the summary and rosbag2 record), that file is finished and the next
one started, with every schema and channel registered again.  So files stay under the
limit unless a single message with the fixed part (schemas, channels) exceeds it.
"""

from __future__ import annotations

import errno
import json
import os
import re
import sys
import threading
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from mcap.writer import CompressionType, Writer

from .. import __version__
from ..errors import RecorderError

__all__ = [
    "McapRecorder",
    "message_definition",
    "message_type_name",
    "qos_profile_dicts",
    "qos_profiles_yaml",
    "rosbag2_serialized_metadata",
    "share_directory",
    "type_description_hash",
]

PROFILE = "ros2"
SCHEMA_ENCODING = "ros2msg"
MESSAGE_ENCODING = "cdr"
METADATA_VERSION = 9  # rosbag2 Jazzy (QoS enums as strings; rosbag2 PR #1476)
LIBRARY = f"sat_equilibria_ros-{__version__}"
_SEPARATOR = "=" * 80

_MiB = 1024 * 1024
# Overhead of an MCAP Message record besides its payload: opcode 1, length 8, channel id 2,
# sequence 4, log time 8, publish time 8.
_MESSAGE_RECORD_OVERHEAD = 31


# --------------------------------------------------------------------------------------
# Message definitions
# --------------------------------------------------------------------------------------

def share_directory(package: str) -> Path:
    """The ``share/<package>`` directory of an installed ROS package.

    ``ament_index_python`` first (needs ``AMENT_PREFIX_PATH``, as in a sourced ROS
    install); otherwise the ament resource index of this Python prefix (the PyPI wheels
    install ``share/ament_index/resource_index/packages/<pkg>`` and ``share/<pkg>`` under
    ``sys.prefix`` without setting the variable).
    """
    try:
        from ament_index_python.packages import get_package_share_directory

        return Path(get_package_share_directory(package))
    except Exception:  # PackageNotFoundError, or EnvironmentError when the variable is unset
        pass
    for prefix in dict.fromkeys((sys.prefix, sys.base_prefix)):
        candidate = Path(prefix) / "share" / package
        if candidate.is_dir():
            return candidate
    raise LookupError(f"ROS package {package!r} not found (AMENT_PREFIX_PATH or {sys.prefix}/share)")


# The field-type regex and the primitive list of rosbag2_cpp's LocalMessageDefinitionSource
# (plus wstring, which is a ROS 2 primitive too).
_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_PRIMITIVES = frozenset({"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
                         "int32", "uint32", "int64", "uint64", "string", "wstring"})
_NAME = re.compile(r"^([a-zA-Z][a-zA-Z0-9_]*)/(?:([a-zA-Z][a-zA-Z0-9_]*)/)?([a-zA-Z][a-zA-Z0-9_]*)$")


def _split_type(type_name: str) -> tuple[str, str, str]:
    m = _NAME.match(type_name)
    if not m:
        raise ValueError(f"not a ROS message type name: {type_name!r}")
    return m.group(1), m.group(2) or "msg", m.group(3)


def _msg_text(type_name: str) -> str:
    package, namespace, name = _split_type(type_name)
    path = share_directory(package) / namespace / f"{name}.msg"
    if not path.is_file():
        raise LookupError(f"no .msg definition for {type_name} at {path}")
    return path.read_text(encoding="utf-8")


def _dependencies(text: str, package: str) -> list[str]:
    deps: set[str] = set()
    for m in _FIELD_TYPE.finditer(text):
        t = m.group(1)
        if t in _PRIMITIVES:
            continue
        deps.add(t if "/" in t else f"{package}/{t}")
    return sorted(deps)  # rosbag2 iterates a std::set: lexicographic order


def message_definition(type_name: str) -> str:
    """Complete ``ros2msg`` definition of ``type_name`` (``pkg/msg/Type``), nested types included.

    The type's own ``.msg`` text first; then, depth first, every nested type once, each
    preceded by ``"\\n" + "=" * 80 + "\\n" + "MSG: pkg/Type\\n"`` (the name as the field
    spells it, package-local names qualified with the package) — the output of rosbag2's
    ``LocalMessageDefinitionSource::get_full_text``.
    """
    seen: set[str] = set()

    def full(name: str, depth: int) -> str:
        if depth <= 0:
            raise RecursionError(f"message definition of {type_name} nests too deep")
        text = _msg_text(name)
        out = text
        for dep in _dependencies(text, _split_type(name)[0]):
            if dep not in seen:
                seen.add(dep)
                out += f"\n{_SEPARATOR}\nMSG: {dep}\n" + full(dep, depth - 1)
        return out

    return full(type_name, 50)


def type_description_hash(type_name: str) -> str:
    """``RIHS01_<sha256>`` of the type as installed (from ``share/<pkg>/msg/<Type>.json``), or ``""``."""
    try:
        package, namespace, name = _split_type(type_name)
        data = json.loads((share_directory(package) / namespace / f"{name}.json").read_text(encoding="utf-8"))
    except (LookupError, OSError, ValueError):
        return ""
    full_name = f"{package}/{namespace}/{name}"
    for entry in data.get("type_hashes", []):
        if entry.get("type_name") == full_name:
            return str(entry.get("hash_string", ""))
    return ""


def message_type_name(msg_class: type) -> str:
    """``pkg/msg/Type`` of a generated rclpy message class."""
    module = msg_class.__module__.split(".")  # e.g. geometry_msgs.msg._vector3_stamped
    if len(module) < 2 or module[1] not in ("msg", "srv", "action"):
        raise TypeError(f"{msg_class!r} is not a generated ROS message class")
    return f"{module[0]}/{module[1]}/{msg_class.__name__}"


# --------------------------------------------------------------------------------------
# QoS
# --------------------------------------------------------------------------------------

def _policy_name(policy: Any) -> str:
    key = getattr(policy, "short_key", None)  # rclpy: rmw_qos_*_policy_to_str spelling
    return str(key) if key else str(policy.name).lower()


def _time(duration: Any) -> dict[str, int]:
    ns = int(getattr(duration, "nanoseconds", duration))
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


def qos_profile_dicts(profiles: Any) -> list[dict[str, Any]]:
    """QoS profiles (one ``rclpy.qos.QoSProfile`` or several) as rosbag2 Jazzy's YAML mappings.

    Keys and order of ``YAML::convert<rosbag2_storage::Rosbag2QoS>::encode``
    (``rosbag2_storage/src/rosbag2_storage/qos.cpp``): policies by their
    ``rmw_qos_*_policy_to_str`` names (``keep_last``, ``reliable``, ``transient_local``,
    ``system_default`` …), durations as ``{sec, nsec}``.  The values are those of the
    profile given (as requested, not as an RMW may resolve defaults).
    """
    if not isinstance(profiles, (list, tuple)):
        profiles = [profiles]
    return [{
        "history": _policy_name(p.history),
        "depth": int(p.depth),
        "reliability": _policy_name(p.reliability),
        "durability": _policy_name(p.durability),
        "deadline": _time(p.deadline),
        "lifespan": _time(p.lifespan),
        "liveliness": _policy_name(p.liveliness),
        "liveliness_lease_duration": _time(p.liveliness_lease_duration),
        "avoid_ros_namespace_conventions": bool(p.avoid_ros_namespace_conventions),
    } for p in profiles]


def _dump_yaml(data: Any) -> str:
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=False, allow_unicode=True)


def qos_profiles_yaml(profiles: Any) -> str:
    """The ``offered_qos_profiles`` channel metadata string: a YAML block sequence, e.g.::

        - history: keep_last
          depth: 1
          reliability: reliable
          durability: transient_local
          deadline:
            sec: 0
            nsec: 0
          ...

    as ``rosbag2_storage::serialize_rclcpp_qos_vector`` (``YAML::Dump``) writes it.
    """
    return qos_profiles_yaml_from_dicts(qos_profile_dicts(profiles))


def qos_profiles_yaml_from_dicts(dicts: list[dict[str, Any]]) -> str:
    """``qos_profiles_yaml`` of profiles already in rosbag2's mapping form (``qos_profile_dicts``)."""
    return _dump_yaml(dicts).rstrip("\n") if dicts else ""


@dataclass
class TopicSummary:
    """Per-topic facts for the rosbag2 metadata record."""

    topic: str
    type_name: str
    message_encoding: str
    offered_qos_profiles: list[dict[str, Any]]
    type_description_hash: str
    message_count: int


def rosbag2_serialized_metadata(file_name: str, topics: Iterable[TopicSummary], message_count: int,
                                start_ns: int, end_ns: int) -> str:
    """The ``serialized_metadata`` value of the ``"rosbag2"`` MCAP metadata record (version 9).

    Fields and order of ``YAML::convert<rosbag2_storage::BagMetadata>::encode``; chunk
    compression is MCAP-internal, so ``compression_format``/``compression_mode`` are empty
    as rosbag2 writes them for its MCAP plugin.
    """
    start = start_ns if message_count else 0
    duration = max(0, end_ns - start_ns) if message_count else 0
    metadata = {
        "version": METADATA_VERSION,
        "storage_identifier": "mcap",
        "duration": {"nanoseconds": duration},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": message_count,
        "topics_with_message_count": [{
            "topic_metadata": {
                "name": t.topic,
                "type": t.type_name,
                "serialization_format": t.message_encoding,
                "offered_qos_profiles": t.offered_qos_profiles,
                "type_description_hash": t.type_description_hash,
            },
            "message_count": t.message_count,
        } for t in topics],
        "compression_format": "",
        "compression_mode": "",
        "relative_file_paths": [file_name],
        "files": [{
            "path": file_name,
            "starting_time": {"nanoseconds_since_epoch": start},
            "duration": {"nanoseconds": duration},
            "message_count": message_count,
        }],
        "custom_data": {},
        "ros_distro": os.environ.get("ROS_DISTRO") or "jazzy",
    }
    return _dump_yaml(metadata)


# --------------------------------------------------------------------------------------
# One MCAP file
# --------------------------------------------------------------------------------------

def _compression(name: str) -> CompressionType:
    """Requested chunk compression, falling back to what is importable (zstd → lz4 → none)."""
    order = {"zstd": ["zstd", "lz4", "none"], "lz4": ["lz4", "zstd", "none"], "none": ["none"]}
    if name not in order:
        raise ValueError(f"compression must be 'zstd', 'lz4' or 'none', not {name!r}")
    for candidate in order[name]:
        try:
            if candidate == "zstd":
                import zstandard  # noqa: F401
                return CompressionType.ZSTD
            if candidate == "lz4":
                import lz4.frame  # noqa: F401
                return CompressionType.LZ4
        except ImportError:
            continue
    return CompressionType.NONE


def _fsync_directory(path: Path) -> None:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


@dataclass
class _ChannelInfo:
    topic: str
    type_name: str
    message_encoding: str
    metadata: dict[str, str]
    count: int = 0


class McapFile:
    """One MCAP file being written: chunked, flushed on demand, finished with a rosbag2 record.

    The chunk is closed only by :meth:`flush` or when it reaches ``chunk_size`` bytes
    (uncompressed); after :meth:`flush` the file on disk ends with a complete record.
    Used by :class:`McapRecorder` and by ``bag.recover``.
    """

    def __init__(self, path: str | Path, compression: str = "zstd", chunk_size: int = _MiB,
                 library: str = LIBRARY, profile: str = PROFILE):
        self.path = Path(path)
        self.chunk_size = max(1, int(chunk_size))
        self._fh = open(self.path, "xb")
        try:
            _fsync_directory(self.path.parent)
            # The writer's own chunk limit is out of reach: this class decides when a chunk ends.
            self._writer = Writer(self._fh, chunk_size=2 ** 62, compression=_compression(compression))
            self._writer.start(profile=profile, library=library)
        except BaseException:  # e.g. ENOSPC on the header: leave no empty file behind
            try:
                self._fh.close()
            except OSError:
                pass
            self.path.unlink(missing_ok=True)
            raise
        self._pending = 0
        self._pending_messages = 0
        # summary offsets, statistics, footer, data end, metadata index, rosbag2 record skeleton
        self._finish_estimate = 1024
        self._schemas: dict[tuple[str, str, bytes], int] = {}
        self.channels: dict[int, _ChannelInfo] = {}
        self.message_count = 0
        self.start_ns = 0
        self.end_ns = 0
        self.finished = False

    @property
    def size_estimate(self) -> int:
        """Upper estimate of the finished file's size if it were finished now.

        Bytes written + the pending chunk uncompressed, with its message indexes + what
        :meth:`finish` adds (rosbag2 record, schemas and channels repeated, chunk indexes,
        statistics, summary offsets, footer).
        """
        return self._fh.tell() + self._pending + self._finish_estimate

    def add_schema(self, name: str, encoding: str, data: bytes) -> int:
        key = (encoding, name, bytes(data))
        if key not in self._schemas:
            self._schemas[key] = self._writer.register_schema(name=name, encoding=encoding, data=data)
            self._pending += 40 + len(name) + len(encoding) + len(data)
            self._finish_estimate += 40 + len(name) + len(encoding) + len(data)  # repeated in the summary
        return self._schemas[key]

    def add_channel(self, topic: str, schema_id: int, type_name: str, message_encoding: str,
                    metadata: dict[str, str]) -> int:
        channel_id = self._writer.register_channel(topic=topic, message_encoding=message_encoding,
                                                   schema_id=schema_id, metadata=dict(metadata))
        self.channels[channel_id] = _ChannelInfo(topic, type_name, message_encoding, dict(metadata))
        size = 40 + len(topic) + sum(len(k) + len(v) + 8 for k, v in metadata.items())
        self._pending += size
        # repeated in the summary; the rosbag2 record restates name, type, QoS, hash; statistics count
        self._finish_estimate += size + 2 * size + len(type_name) + 300
        return channel_id

    def add_message(self, channel_id: int, log_time_ns: int, publish_time_ns: int, data: bytes,
                    sequence: int = 0) -> None:
        self._writer.add_message(channel_id=channel_id, log_time=log_time_ns, data=data,
                                 publish_time=publish_time_ns, sequence=sequence & 0xFFFFFFFF)
        if self.message_count == 0:
            self.start_ns = self.end_ns = log_time_ns
        else:
            self.start_ns = min(self.start_ns, log_time_ns)
            self.end_ns = max(self.end_ns, log_time_ns)
        self.message_count += 1
        self.channels[channel_id].count += 1
        self._pending += _MESSAGE_RECORD_OVERHEAD + len(data) + 16  # + its message index entry
        if not self._pending_messages:
            self._finish_estimate += 100 + 10 * len(self.channels)  # the chunk index of a new chunk
        self._pending_messages += 1
        if self._pending >= self.chunk_size:
            self._end_chunk()

    def _end_chunk(self) -> None:
        # Finishes the chunk, writes it and its message indexes.  mcap's writer keeps a chunk
        # holding schemas/channels but no message in memory: those bytes stay pending.
        self._writer.flush()
        if self._pending_messages:
            self._pending = 0
            self._pending_messages = 0

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        """A metadata record (written outside chunks, indexed in the summary)."""
        self._writer.add_metadata(name, dict(data))

    def flush(self, fsync: bool = True) -> None:
        """Close the current chunk, write it out and (by default) fsync the file."""
        self._end_chunk()
        self._fh.flush()
        if fsync:
            os.fsync(self._fh.fileno())

    def topic_summaries(self) -> list[TopicSummary]:
        out = []
        for info in self.channels.values():
            qos_text = info.metadata.get("offered_qos_profiles", "")
            try:
                qos = yaml.safe_load(qos_text) if qos_text else []
            except yaml.YAMLError:
                qos = []
            out.append(TopicSummary(info.topic, info.type_name, info.message_encoding,
                                    qos if isinstance(qos, list) else [],
                                    info.metadata.get("topic_type_hash", ""), info.count))
        return out

    def finish(self) -> None:
        """Write the rosbag2 metadata record, the summary and the footer; fsync; close."""
        if self.finished:
            return
        self._writer.flush()
        self._writer.add_metadata("rosbag2", {"serialized_metadata": rosbag2_serialized_metadata(
            self.path.name, self.topic_summaries(), self.message_count, self.start_ns, self.end_ns)})
        self._writer.finish()
        self._fh.flush()
        os.fsync(self._fh.fileno())
        self._fh.close()
        self.finished = True

    def abandon(self) -> None:
        """Close the file descriptor as it is (no summary); for error paths."""
        if not self.finished:
            self.finished = True
            try:
                self._fh.close()
            except Exception:
                pass


# --------------------------------------------------------------------------------------
# The recorder
# --------------------------------------------------------------------------------------

@dataclass
class _Topic:
    topic: str
    msg_class: type
    type_name: str
    definition: bytes
    metadata: dict[str, str]
    sequence: int = 0
    channel_id: int = field(default=0)


class McapRecorder:
    """Records ROS messages to rosbag2-compatible MCAP files (see the module docstring).

    ``path_prefix``: files are ``<path_prefix>_<YYYYmmddTHHMMSS>_<index>.mcap`` (parent
    directories are created).  ``flush_period_s``: at most this long between durable
    flushes while messages arrive (0 flushes after every message).  ``max_file_mb``: size
    at which the next message starts a new file.  ``compression``: chunk compression
    ``"zstd"`` (default), ``"lz4"`` or ``"none"``, falling back to what is installed.
    ``flush_thread``: also run a daemon timer calling :meth:`flush_if_due`, so data reach
    the disk even when messages stop.

    Thread-safe: every method takes one lock (executor callbacks may call ``write``
    concurrently).  Usable as a context manager; :meth:`close` is idempotent.

    Failures of the disk (``OSError`` while writing, flushing, rotating: a full disk, an I/O
    error) suspend the recording instead of escaping: the current file is left as it is
    (everything up to its last flush is readable; ``bag.recover`` finishes it), ``error``
    holds the cause, :meth:`write` raises ``RecorderError`` at once and counts the message in
    ``dropped``, and :meth:`resume` (called by the owner, e.g. once a second) starts the next
    file when the cause may pass (``retryable``: no space, quota, I/O error) — so recording
    resumes when space comes back.  An ``OSError`` in the constructor (a path that cannot
    be created) is raised as ``RecorderError``.
    """

    #: errno values after which :meth:`resume` may succeed later (space or the device may come back).
    RETRYABLE = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EIO, errno.EAGAIN, errno.EINTR, errno.EFBIG})

    def __init__(self, path_prefix: str | Path, flush_period_s: float = 1.0, max_file_mb: float = 64.0,
                 compression: str = "zstd", flush_thread: bool = False):
        if not flush_period_s >= 0:
            raise ValueError(f"flush_period_s must be >= 0, got {flush_period_s}")
        if not max_file_mb > 0:
            raise ValueError(f"max_file_mb must be > 0, got {max_file_mb}")
        if not str(path_prefix).strip():
            raise RecorderError("the recording path (mcap.path) is empty")
        self._prefix = Path(path_prefix)
        self.error: OSError | None = None   # why recording is suspended (None: recording)
        self.dropped = 0                     # messages not recorded while suspended
        try:
            self._prefix.parent.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise RecorderError(f"cannot create the directory of {self._prefix}: {err}") from err
        self._stamp = time.strftime("%Y%m%dT%H%M%S", time.gmtime())
        self.flush_period_s = float(flush_period_s)
        self.max_bytes = int(max_file_mb * _MiB)
        self._chunk_size = max(1024, min(_MiB, self.max_bytes // 4))
        self._compression = compression
        _compression(compression)  # validate the name now
        self._lock = threading.RLock()
        self._topics: dict[str, _Topic] = {}
        self._files: list[Path] = []
        self._index = 0
        self._file: McapFile | None = None
        self._dirty = False
        self._closed = False
        self._last_flush = time.monotonic()
        self._metadata: dict[str, dict[str, str]] = {}
        try:
            self._open_next_file()
        except OSError as err:
            raise RecorderError(f"cannot create a recording file at {self._prefix}: {err}") from err
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        if flush_thread:
            self._thread = threading.Thread(target=self._flush_loop, name="mcap-flush", daemon=True)
            self._thread.start()

    # -- files -------------------------------------------------------------------------

    @property
    def files(self) -> list[Path]:
        """Every file this recorder has created, in order (the last one is being written until close)."""
        with self._lock:
            return list(self._files)

    @property
    def closed(self) -> bool:
        return self._closed

    @property
    def retryable(self) -> bool:
        """Suspended by an error that may pass (see ``RETRYABLE``)."""
        return self.error is not None and self.error.errno in self.RETRYABLE

    def _open_next_file(self) -> None:
        while True:
            path = self._prefix.with_name(f"{self._prefix.name}_{self._stamp}_{self._index}.mcap")
            self._index += 1
            try:
                file = McapFile(path, compression=self._compression, chunk_size=self._chunk_size)
                break
            except FileExistsError:
                continue  # another recorder of the same second: take the next index
        try:
            self._file = file
            for topic in self._topics.values():
                self._register(topic)
            for name, data in self._metadata.items():
                file.add_metadata(name, data)
            file.flush(fsync=False)  # fail now, not at the first message, if the disk is full
        except BaseException:
            file.abandon()
            self._file = None
            try:
                path.unlink()  # it holds no message: no half-written file left behind
            except OSError:
                pass
            raise
        self._files.append(path)

    def _fail(self, err: OSError) -> RecorderError:
        """Suspend: keep the file as it is on disk (readable up to its last flush)."""
        self.error = err
        if self._file is not None:
            self._file.abandon()
            self._file = None
        return RecorderError(f"recording suspended: {err}")

    def _suspended(self) -> RecorderError:
        self.dropped += 1
        return RecorderError(f"recording suspended: {self.error}")

    def resume(self) -> bool:
        """Start the next file after a failure; True when recording again (or never suspended).
        A new failure keeps the recorder suspended (``error`` updated)."""
        with self._lock:
            if self.error is None or self._closed:
                return self.error is None
            try:
                self._open_next_file()
            except OSError as err:
                self.error = err
                return False
            self.error = None
            self._last_flush = time.monotonic()
            return True

    def _register(self, topic: _Topic) -> None:
        assert self._file is not None
        schema_id = self._file.add_schema(topic.type_name, SCHEMA_ENCODING, topic.definition)
        topic.channel_id = self._file.add_channel(topic.topic, schema_id, topic.type_name, MESSAGE_ENCODING,
                                                  topic.metadata)
        self._dirty = True

    def _rotate(self) -> None:
        assert self._file is not None
        self._file.finish()
        self._open_next_file()
        self._last_flush = time.monotonic()

    # -- API ---------------------------------------------------------------------------

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        """A metadata record in this file and in every file rotation opens (e.g. the
        recording node's parameters, so a replay can re-solve with them)."""
        with self._lock:
            self._check_open()
            self._metadata[name] = dict(data)
            if self._file is not None:  # (suspended: written into the next file at resume)
                try:
                    self._file.add_metadata(name, dict(data))
                except OSError as err:
                    raise self._fail(err) from err
                self._dirty = True

    def set_metadata_for_rotation(self, name: str, data: dict[str, str]) -> None:
        """Replace what ``add_metadata`` gave for the files opened by later rotations (the
        current file keeps its record; changes in it are recorded as messages)."""
        with self._lock:
            self._metadata[name] = dict(data)

    def add_topic(self, topic: str, msg_class: type, qos: Any) -> None:
        """Register ``topic`` carrying ``msg_class`` offered with ``qos`` (a QoSProfile, a list of
        them, or the ``offered_qos_profiles`` YAML text as another bag recorded it).

        Registering a topic again with the same type is a no-op; with another type, an error.
        """
        type_name = message_type_name(msg_class)
        with self._lock:
            self._check_open()
            known = self._topics.get(topic)
            if known is not None:
                if known.msg_class is not msg_class:
                    raise ValueError(f"topic {topic} already recorded as {known.type_name}, not {type_name}")
                return
            metadata = {"offered_qos_profiles": qos if isinstance(qos, str) else qos_profiles_yaml(qos),
                        "topic_type_hash": type_description_hash(type_name)}
            entry = _Topic(topic, msg_class, type_name, message_definition(type_name).encode("utf-8"), metadata)
            self._topics[topic] = entry
            if self._file is not None:  # (suspended: registered in the next file at resume)
                try:
                    self._register(entry)
                except OSError as err:
                    raise self._fail(err) from err

    def write(self, topic: str, msg: Any, log_time_ns: int, publish_time_ns: int | None = None) -> None:
        """Append ``msg`` (a message of the registered class, or its CDR bytes) to ``topic``."""
        if log_time_ns < 0 or (publish_time_ns is not None and publish_time_ns < 0):
            raise ValueError("timestamps must be non-negative nanoseconds")
        with self._lock:
            self._check_open()
            entry = self._topics.get(topic)
            if entry is None:
                raise KeyError(f"topic {topic} is not registered (call add_topic first)")
            if isinstance(msg, (bytes, bytearray, memoryview)):
                data = bytes(msg)
            elif type(msg) is entry.msg_class:
                from rclpy.serialization import serialize_message

                data = serialize_message(msg)
            else:
                raise TypeError(f"topic {topic} records {entry.type_name}, got {type(msg).__name__}")
            if self.error is not None:
                raise self._suspended()
            try:
                assert self._file is not None
                if self._file.message_count and self._file.size_estimate >= self.max_bytes:
                    self._rotate()
                entry.sequence += 1
                self._file.add_message(entry.channel_id, int(log_time_ns),
                                       int(log_time_ns if publish_time_ns is None else publish_time_ns), data,
                                       entry.sequence)
                self._dirty = True
                self.flush_if_due()
            except OSError as err:
                self.dropped += 1
                raise self._fail(err) from err

    def flush_if_due(self, now: float | None = None) -> bool:
        """Flush if ``flush_period_s`` has passed (monotonic clock) since the last flush; True if it did."""
        with self._lock:
            if self._closed or not self._dirty or self.error is not None:
                return False
            now = time.monotonic() if now is None else now
            if now - self._last_flush < self.flush_period_s:
                return False
            self._flush_locked()
            return True

    def flush(self) -> None:
        """Make everything written so far durable: close the chunk, flush and fsync the file."""
        with self._lock:
            if not self._closed and self.error is None:
                self._flush_locked()

    def _flush_locked(self) -> None:
        assert self._file is not None
        try:
            self._file.flush(fsync=True)
        except OSError as err:
            raise self._fail(err) from err
        self._dirty = False
        self._last_flush = time.monotonic()

    def close(self) -> None:
        """Finish the current file (rosbag2 record, summary, footer). Idempotent."""
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=5.0)
        with self._lock:
            if self._closed:
                return
            self._closed = True
            if self._file is not None:
                try:
                    self._file.finish()
                except OSError as err:
                    raise self._fail(err) from err

    def _flush_loop(self) -> None:
        period = max(self.flush_period_s, 0.01)
        while not self._stop.wait(period):
            try:
                self.flush_if_due()
            except Exception:  # a failing disk must not kill the process from a daemon thread
                pass

    def _check_open(self) -> None:
        if self._closed:
            raise RuntimeError("recorder is closed")

    def __enter__(self) -> McapRecorder:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
