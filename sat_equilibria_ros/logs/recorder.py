# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Crash-tolerant MCAP recorder whose files rosbag2 (Jazzy) reads as its own.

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

A recording is a rosbag2 **bag directory** ``DIR/`` (``ros2 bag info/play DIR``,
``rosbags.rosbag2.Reader(DIR)``): files ``DIR/DIR_0.mcap``, ``DIR_1.mcap`` … (rosbag2's
``SequentialWriter::format_storage_uri``) and ``DIR/metadata.yaml`` (version 9: files,
per-topic counts and QoS, duration, start time), written when the bag opens, at every
rotation and at close — so after a crash it lists every file but the counts of the last
one (``bag.recover_directory`` repairs both).  A ``DIR`` that exists and is not empty is
never overwritten (rosbag2 refuses it too): the recording goes to ``DIR_<UTC stamp>``
instead (``directory`` says where).  When a message is to be written and the current file,
finished now, could reach ``max_file_mb`` (written bytes + pending chunk uncompressed + an
upper estimate of the summary and rosbag2 record), that file is finished and the next one
started, with every schema and channel registered again.  So files stay under the limit
unless a single message with the fixed part (schemas, channels) exceeds it.  Each file
also carries its own ``"rosbag2"`` record, so a single file opens alone too.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
import errno
import os
from pathlib import Path
import threading
import time
from typing import Any

from .cdr import serialize
from .definitions import (
    FileSummary,
    message_definition,
    MESSAGE_ENCODING,
    message_type_name,
    metadata_yaml,
    parse_qos_yaml,
    qos_profiles_yaml,
    SCHEMA_ENCODING,
    TopicSummary,
    type_description_hash,
)
from .mcap_file import _MiB, compression_type, McapFile
from ..errors import RecorderError

# --------------------------------------------------------------------------------------
# The recorder
# --------------------------------------------------------------------------------------


@dataclass
class _Topic:
    topic: str
    msg_class: type
    type_name: str
    definition: bytes
    metadata: dict[str, str]  # as the next channel of the topic will carry it
    sequence: int = 0
    channel_id: int | None = field(
        default=None
    )  # in the current file (None: not written there yet)
    deferred: bool = False  # the channel waits for the topic's first message in each file
    written: dict[str, str] | None = None  # the metadata of the latest channel written


class McapRecorder:
    """
    Records ROS messages to a rosbag2 bag directory of MCAP files (module docstring).

    ``directory``: the bag directory (created, with its parents).  ``flush_period_s``: at
    most this long between durable flushes while messages arrive (0 flushes after every
    message).  ``max_file_mb``: size at which the next message starts a new file.
    ``compression``: chunk compression ``"zstd"`` (default), ``"lz4"`` or ``"none"``, falling
    back to what is installed.  ``flush_thread``: also run a daemon timer calling
    :meth:`flush_if_due`, so data reach the disk even when messages stop.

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

    #: errno values after which :meth:`resume` may succeed later (space or the device may come
    #: back).
    RETRYABLE = frozenset(
        {errno.ENOSPC, errno.EDQUOT, errno.EIO, errno.EAGAIN, errno.EINTR, errno.EFBIG}
    )

    def __init__(
        self,
        directory: str | Path,
        flush_period_s: float = 1.0,
        max_file_mb: float = 64.0,
        compression: str = 'zstd',
        flush_thread: bool = False,
    ):
        if not flush_period_s >= 0:
            raise ValueError(f'flush_period_s must be >= 0, got {flush_period_s}')
        if not max_file_mb > 0:
            raise ValueError(f'max_file_mb must be > 0, got {max_file_mb}')
        if not str(directory).strip():
            raise RecorderError('the recording path (mcap.path) is empty')
        self.error: OSError | None = None  # why recording is suspended (None: recording)
        self.dropped = 0  # messages not recorded while suspended
        self.requested = Path(directory)  # the directory asked for (``directory`` may differ)
        self.directory = self.requested
        self.flush_period_s = float(flush_period_s)
        self.max_bytes = int(max_file_mb * _MiB)
        self._chunk_size = max(1024, min(_MiB, self.max_bytes // 4))
        self._compression = compression
        compression_type(compression)  # validate the name now
        self._lock = threading.RLock()
        self._topics: dict[str, _Topic] = {}
        self._files: list[Path] = []
        self._finished: list[
            tuple[FileSummary, dict[str, int]]
        ] = []  # per closed file: summary, counts
        self._file: McapFile | None = None
        self._dirty = False
        self._closed = False
        self._last_flush = time.monotonic()
        self._metadata: dict[str, dict[str, str]] = {}
        taken: list[Path] = []
        while True:
            self.directory = self._new_directory(self.requested, taken)
            try:
                self._open_next_file(claim=True)
                break
            except FileExistsError:  # another recorder, starting at the same moment, claimed it
                taken.append(self.directory)
            except OSError as err:
                raise RecorderError(
                    f'cannot create a recording file in {self.directory}: {err}'
                ) from err
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        if flush_thread:
            self._thread = threading.Thread(
                target=self._flush_loop, name='mcap-flush', daemon=True
            )
            self._thread.start()

    @staticmethod
    def _new_directory(requested: Path, skip: list[Path]) -> Path:
        """
        Create the directory ``requested`` and return it.

        Or ``requested_<UTC stamp>[_n]`` when ``requested`` exists and is not empty (an
        existing bag is never overwritten), or is in ``skip`` (another recorder claimed it
        first: ``__init__`` creates the first file exclusively).
        """
        candidates = [requested]
        stamp = time.strftime('%Y%m%dT%H%M%S', time.gmtime())
        candidates += [
            requested.with_name(f'{requested.name}_{stamp}' + (f'_{n}' if n else ''))
            for n in range(100)
        ]
        for path in candidates:
            if path in skip:
                continue
            try:
                path.mkdir(parents=True, exist_ok=True)
                if not any(path.iterdir()):
                    return path
            except NotADirectoryError as err:
                raise RecorderError(f'cannot create the bag directory {path}: {err}') from err
            except OSError as err:
                raise RecorderError(f'cannot create the bag directory {path}: {err}') from err
        raise RecorderError(f'no free bag directory next to {requested}')

    # -- files -------------------------------------------------------------------------

    @property
    def files(self) -> list[Path]:
        """
        Every file this recorder has created, in order.

        The last one is being written until close.
        """
        with self._lock:
            return list(self._files)

    @property
    def closed(self) -> bool:
        return self._closed

    @property
    def retryable(self) -> bool:
        """Suspended by an error that may pass (see ``RETRYABLE``)."""
        return self.error is not None and self.error.errno in self.RETRYABLE

    def _file_path(self, index: int) -> Path:
        return self.directory / f'{self.directory.name}_{index}.mcap'

    def _open_next_file(self, claim: bool = False) -> None:
        """
        Open the next file.

        ``claim``: the directory's first, created exclusively (no skipping).
        """
        index = len(self._files)
        while (
            not claim and self._file_path(index).exists()
        ):  # (a file of a suspended run, retried)
            index += 1
        path = self._file_path(index)
        file = McapFile(path, compression=self._compression, chunk_size=self._chunk_size)
        try:
            self._file = file
            for topic in self._topics.values():
                topic.channel_id = None
                if not topic.deferred:
                    self._register(topic)
            for name, data in self._metadata.items():
                file.add_metadata(name, data)
            file.flush(fsync=False)  # fail now, not at the first message, if the disk is full
            self._files.append(path)
            self._write_bag_metadata()
        except BaseException:
            file.abandon()
            self._file = None
            if self._files and self._files[-1] == path:
                self._files.pop()
            try:
                path.unlink()  # it holds no message: no half-written file left behind
            except OSError:
                pass
            raise

    def _write_bag_metadata(self) -> None:
        """``metadata.yaml`` of the directory as it stands (atomic: a temporary file renamed)."""
        topics: dict[str, TopicSummary] = {}
        summaries = list(self._finished)
        if self._file is not None:
            s = self._file.topic_summaries()
            summaries.append(
                (
                    FileSummary(
                        self._file.path.name,
                        self._file.start_ns,
                        self._file.end_ns,
                        self._file.message_count,
                    ),
                    {t.topic: t.message_count for t in s},
                )
            )
            for t in s:
                topics.setdefault(t.topic, replace(t, message_count=0))
        for entry in (
            self._topics.values()
        ):  # topics of earlier files (or not written yet); counts summed below
            meta = entry.metadata if entry.written is None else entry.written
            qos = parse_qos_yaml(meta.get('offered_qos_profiles', ''))
            topics.setdefault(
                entry.topic,
                TopicSummary(
                    entry.topic,
                    entry.type_name,
                    MESSAGE_ENCODING,
                    qos,
                    meta.get('topic_type_hash', ''),
                    0,
                ),
            )
            # the QoS of the topic's latest channel, as bagdir.write_metadata reads it from the
            # files
            topics[entry.topic].offered_qos_profiles = qos
        for _, counts in summaries:
            for name, n in counts.items():
                if name in topics:
                    topics[name].message_count += n
        text = metadata_yaml([f for f, _ in summaries], topics.values())
        tmp = self.directory / 'metadata.yaml.tmp'
        with open(tmp, 'w', encoding='utf-8') as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, self.directory / 'metadata.yaml')

    def _fail(self, err: OSError) -> RecorderError:
        """
        Suspend the recording, keeping the file as it is on disk.

        The file is readable up to its last flush; it stays in metadata.yaml with the counts of
        its last listing.  Returns the error to raise.
        """
        self.error = err
        if self._file is not None:
            file = self._file
            file.abandon()
            self.dropped += file.unflushed  # the open chunk never reached the disk
            self._finished.append(
                (
                    FileSummary(
                        file.path.name,
                        file.start_ns,
                        file.end_ns,
                        file.message_count - file.unflushed,
                    ),
                    {t.topic: t.message_count for t in file.topic_summaries(flushed_only=True)},
                )
            )
            self._file = None
        return RecorderError(f'recording suspended: {err}')

    def _suspended(self) -> RecorderError:
        self.dropped += 1
        return RecorderError(f'recording suspended: {self.error}')

    def resume(self) -> bool:
        """
        Start the next file after a failure; True when recording again (or never suspended).

        A new failure keeps the recorder suspended (``error`` updated).
        """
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

    def _register(self, topic: _Topic) -> int:
        assert self._file is not None
        schema_id = self._file.add_schema(topic.type_name, SCHEMA_ENCODING, topic.definition)
        topic.channel_id = self._file.add_channel(
            topic.topic, schema_id, topic.type_name, MESSAGE_ENCODING, topic.metadata
        )
        topic.written = dict(topic.metadata)
        self._dirty = True
        return topic.channel_id

    def _finish_current(self) -> None:
        """Finish the current file (rosbag2 record, summary, footer) and note its counts."""
        file = self._file
        assert file is not None
        for (
            topic
        ) in self._topics.values():  # deferred topics without a message: listed all the same
            if topic.channel_id is None:
                self._register(topic)
        file.finish()
        self._finished.append(
            (
                FileSummary(file.path.name, file.start_ns, file.end_ns, file.message_count),
                {t.topic: t.message_count for t in file.topic_summaries()},
            )
        )
        self._file = None

    def _rotate(self) -> None:
        self._finish_current()
        self._open_next_file()
        self._last_flush = time.monotonic()

    # -- API ---------------------------------------------------------------------------

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        """
        Add a metadata record to this file and to every file a rotation opens.

        For example the recording node's parameters, so a replay can re-solve with them.
        """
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
        """
        Replace what ``add_metadata`` gave, for the files opened by later rotations.

        The current file keeps its record; changes in it are recorded as messages.
        """
        with self._lock:
            self._metadata[name] = dict(data)

    def add_topic(self, topic: str, msg_class: type, qos: Any) -> None:
        """
        Register ``topic`` carrying ``msg_class``, offered with ``qos``.

        ``qos`` is a QoSProfile, a list of them, or the ``offered_qos_profiles`` YAML text as
        another bag recorded it.

        ``qos`` None: the offers are not known yet (a subscription's publishers, as rosbag2
        records them: every publisher's profile) — :meth:`set_offered_qos` gives them as they
        come, and the topic's channel in each file is written at its first message there (or
        when the file is finished), with the offers known then.

        Registering a topic again with the same type is a no-op; with another type, an error.
        """
        type_name = message_type_name(msg_class)
        with self._lock:
            self._check_open()
            known = self._topics.get(topic)
            if known is not None:
                if known.msg_class is not msg_class:
                    raise ValueError(
                        f'topic {topic} already recorded as {known.type_name}, not {type_name}'
                    )
                return
            offered = (
                '' if qos is None else qos if isinstance(qos, str) else qos_profiles_yaml(qos)
            )
            metadata = {
                'offered_qos_profiles': offered,
                'topic_type_hash': type_description_hash(type_name),
            }
            entry = _Topic(
                topic,
                msg_class,
                type_name,
                message_definition(type_name).encode('utf-8'),
                metadata,
                deferred=qos is None,
            )
            self._topics[topic] = entry
            if (
                self._file is not None and not entry.deferred
            ):  # (suspended: registered in the next file at resume)
                try:
                    self._register(entry)
                except OSError as err:
                    raise self._fail(err) from err

    def set_offered_qos(self, topic: str, qos: Any) -> None:
        """
        Set the profiles offered on ``topic``, as known now.

        ``qos`` is a QoSProfile, a list of them, or their YAML text.  The profiles are carried
        by the topic's channels written from now on (for a topic registered with ``qos`` None:
        its channel in the current file too, unless already written there).
        """
        with self._lock:
            entry = self._topics.get(topic)
            if entry is None:
                raise KeyError(f'topic {topic} is not registered (call add_topic first)')
            entry.metadata['offered_qos_profiles'] = (
                qos if isinstance(qos, str) else qos_profiles_yaml(qos)
            )

    def write(
        self, topic: str, msg: Any, log_time_ns: int, publish_time_ns: int | None = None
    ) -> None:
        """Append ``msg`` (a message of the registered class, or its CDR bytes) to ``topic``."""
        if log_time_ns < 0 or (publish_time_ns is not None and publish_time_ns < 0):
            raise ValueError('timestamps must be non-negative nanoseconds')
        with self._lock:
            self._check_open()
            entry = self._topics.get(topic)
            if entry is None:
                raise KeyError(f'topic {topic} is not registered (call add_topic first)')
            if isinstance(msg, (bytes, bytearray, memoryview)):
                data = bytes(msg)
            elif type(msg) is entry.msg_class:
                data = serialize(msg)  # rclpy's bytes, cut to the exact length (cdr.py)
            else:
                raise TypeError(
                    f'topic {topic} records {entry.type_name}, got {type(msg).__name__}'
                )
            if self.error is not None:
                raise self._suspended()
            added = False
            try:
                assert self._file is not None
                if self._file.message_count and self._file.size_estimate >= self.max_bytes:
                    self._rotate()
                channel_id = (
                    entry.channel_id if entry.channel_id is not None else self._register(entry)
                )
                entry.sequence += 1
                self._file.add_message(
                    channel_id,
                    int(log_time_ns),
                    int(log_time_ns if publish_time_ns is None else publish_time_ns),
                    data,
                    entry.sequence,
                )
                added = True
                self._dirty = True
                self.flush_if_due()  # (a failing flush suspends: RecorderError, counted in _fail)
            except OSError as err:
                self.dropped += 0 if added else 1
                raise self._fail(err) from err

    def flush_if_due(self, now: float | None = None) -> bool:
        """
        Flush if ``flush_period_s`` has passed (monotonic clock) since the last flush.

        Return True if it did.
        """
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
            try:
                if self._file is not None:
                    self._finish_current()
                self._write_bag_metadata()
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
            raise RuntimeError('recorder is closed')

    def __enter__(self) -> McapRecorder:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
