# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
One MCAP file being written in rosbag2's layout.

chunked, flushed on demand, finished with a rosbag2 metadata record, the summary and the footer
(``McapFile``).
"""

from __future__ import annotations

from dataclasses import dataclass
import os
from pathlib import Path

from mcap.writer import CompressionType, Writer

from .definitions import (
    LIBRARY,
    parse_qos_yaml,
    PROFILE,
    rosbag2_serialized_metadata,
    TopicSummary,
)

_MiB = 1024 * 1024
# Overhead of an MCAP Message record besides its payload: opcode 1, length 8, channel id 2,
# sequence 4, log time 8, publish time 8.
_MESSAGE_RECORD_OVERHEAD = 31


def compression_type(name: str) -> CompressionType:
    """Request chunk compression, falling back to what is importable (zstd → lz4 → none)."""
    order = {'zstd': ['zstd', 'lz4', 'none'], 'lz4': ['lz4', 'zstd', 'none'], 'none': ['none']}
    if name not in order:
        raise ValueError(f"compression must be 'zstd', 'lz4' or 'none', not {name!r}")
    for candidate in order[name]:
        try:
            if candidate == 'zstd':
                import zstandard  # noqa: F401

                return CompressionType.ZSTD
            if candidate == 'lz4':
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
    pending: int = 0  # messages in the open chunk (not on disk yet)


class McapFile:
    """
    One MCAP file being written: chunked, flushed on demand, finished with a rosbag2 record.

    The chunk is closed only by :meth:`flush` or when it reaches ``chunk_size`` bytes
    (uncompressed); after :meth:`flush` the file on disk ends with a complete record.
    Used by :class:`McapRecorder` and by ``bag.recover``.
    """

    def __init__(
        self,
        path: str | Path,
        compression: str = 'zstd',
        chunk_size: int = _MiB,
        library: str = LIBRARY,
        profile: str = PROFILE,
    ):
        self.path = Path(path)
        self.chunk_size = max(1, int(chunk_size))
        self._fh = open(self.path, 'xb')
        try:
            _fsync_directory(self.path.parent)
            # The writer's own chunk limit is out of reach: this class decides when a chunk ends.
            self._writer = Writer(
                self._fh, chunk_size=2**62, compression=compression_type(compression)
            )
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
    def unflushed(self) -> int:
        """Messages in the open chunk: not on disk yet."""
        return self._pending_messages

    @property
    def size_estimate(self) -> int:
        """
        Upper estimate of the finished file's size if it were finished now.

        Bytes written + the pending chunk uncompressed, with its message indexes + what
        :meth:`finish` adds (rosbag2 record, schemas and channels repeated, chunk indexes,
        statistics, summary offsets, footer).
        """
        return self._fh.tell() + self._pending + self._finish_estimate

    def add_schema(self, name: str, encoding: str, data: bytes) -> int:
        key = (encoding, name, bytes(data))
        if key not in self._schemas:
            self._schemas[key] = self._writer.register_schema(
                name=name, encoding=encoding, data=data
            )
            self._pending += 40 + len(name) + len(encoding) + len(data)
            self._finish_estimate += (
                40 + len(name) + len(encoding) + len(data)
            )  # repeated in the summary
        return self._schemas[key]

    def add_channel(
        self,
        topic: str,
        schema_id: int,
        type_name: str,
        message_encoding: str,
        metadata: dict[str, str],
    ) -> int:
        channel_id = self._writer.register_channel(
            topic=topic,
            message_encoding=message_encoding,
            schema_id=schema_id,
            metadata=dict(metadata),
        )
        self.channels[channel_id] = _ChannelInfo(
            topic, type_name, message_encoding, dict(metadata)
        )
        size = 40 + len(topic) + sum(len(k) + len(v) + 8 for k, v in metadata.items())
        self._pending += size
        # repeated in the summary; the rosbag2 record restates name, type, QoS, hash;
        # statistics count
        self._finish_estimate += size + 2 * size + len(type_name) + 300
        return channel_id

    def add_message(
        self,
        channel_id: int,
        log_time_ns: int,
        publish_time_ns: int,
        data: bytes,
        sequence: int = 0,
    ) -> None:
        self._writer.add_message(
            channel_id=channel_id,
            log_time=log_time_ns,
            data=data,
            publish_time=publish_time_ns,
            sequence=sequence & 0xFFFFFFFF,
        )
        if self.message_count == 0:
            self.start_ns = self.end_ns = log_time_ns
        else:
            self.start_ns = min(self.start_ns, log_time_ns)
            self.end_ns = max(self.end_ns, log_time_ns)
        self.message_count += 1
        self.channels[channel_id].count += 1
        self.channels[channel_id].pending += 1
        self._pending += _MESSAGE_RECORD_OVERHEAD + len(data) + 16  # + its message index entry
        if not self._pending_messages:
            self._finish_estimate += 100 + 10 * len(
                self.channels
            )  # the chunk index of a new chunk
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
            for info in self.channels.values():
                info.pending = 0

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        """Return a metadata record (written outside chunks, indexed in the summary)."""
        self._writer.add_metadata(name, dict(data))

    def flush(self, fsync: bool = True) -> None:
        """Close the current chunk, write it out and (by default) fsync the file."""
        self._end_chunk()
        self._fh.flush()
        if fsync:
            os.fsync(self._fh.fileno())

    def topic_summaries(self, flushed_only: bool = False) -> list[TopicSummary]:
        """
        Per channel.

        ``flushed_only``: count only the messages already on disk (the open chunk's are lost when
        the file is abandoned).
        """
        out = []
        for info in self.channels.values():
            out.append(
                TopicSummary(
                    info.topic,
                    info.type_name,
                    info.message_encoding,
                    parse_qos_yaml(info.metadata.get('offered_qos_profiles', '')),
                    info.metadata.get('topic_type_hash', ''),
                    info.count - (info.pending if flushed_only else 0),
                )
            )
        return out

    def finish(self) -> None:
        """Write the rosbag2 metadata record, the summary and the footer; fsync; close."""
        if self.finished:
            return
        self._writer.flush()
        self._writer.add_metadata(
            'rosbag2',
            {
                'serialized_metadata': rosbag2_serialized_metadata(
                    self.path.name,
                    self.topic_summaries(),
                    self.message_count,
                    self.start_ns,
                    self.end_ns,
                )
            },
        )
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
