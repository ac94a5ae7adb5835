# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
rosbag2 bag directories: the files of a recording, and repairing one after a crash.

A bag directory ``DIR/`` holds ``DIR_0.mcap``, ``DIR_1.mcap`` … and ``metadata.yaml``
(``recorder.McapRecorder`` writes it; rosbag2's ``SequentialWriter`` does the same).  The
readers of this package (replay, report, the player) take a directory or files alike
(``log_files``).  After ``kill -9`` the last file has no footer and ``metadata.yaml`` lacks
its counts: ``recover_directory`` finishes every damaged file in place (the damaged
original is kept beside it as ``*.mcap.damaged``) and rewrites ``metadata.yaml`` from what
the files hold.
"""

from __future__ import annotations

import os
from pathlib import Path
import re

from .bag import list_topics, recover, scan
from .definitions import FileSummary, metadata_yaml, parse_qos_yaml, TopicSummary
from .untrusted import load_yaml, MAX_YAML_BYTES, read_regular, regular_file
from ..errors import LogError

METADATA_FILE = 'metadata.yaml'
_INDEX = re.compile(r'_(\d+)\.mcap$')


def is_bag_directory(path: Path) -> bool:
    return path.is_dir() and ((path / METADATA_FILE).is_file() or any(path.glob('*.mcap')))


def listed_files(directory: Path) -> list[str]:
    """
    Return the ``relative_file_paths`` of ``DIR/metadata.yaml`` ([] without one).

    The file is read as untrusted (``untrusted.load_yaml``: bounded, no aliases) and
    type-checked; ``LogError`` for a metadata file that is not a regular file or not
    rosbag2's metadata.
    """
    meta = directory / METADATA_FILE
    if not regular_file(meta, missing_ok=True):
        return []
    doc = load_yaml(read_regular(meta, MAX_YAML_BYTES), str(meta))
    if doc is None:
        return []  # an empty file (a crash while it was written)
    info = doc.get('rosbag2_bagfile_information', {}) if isinstance(doc, dict) else None
    paths = info.get('relative_file_paths', []) if isinstance(info, dict) else None
    if not isinstance(paths, list) or not all(isinstance(p, str) for p in paths):
        what = (
            'rosbag2_bagfile_information is not a mapping'
            if paths is None
            else f'relative_file_paths is {_describe(paths)}, not a list of file names'
        )
        raise LogError(f'{meta}: not a rosbag2 metadata file ({what})')
    return paths


def _describe(value: object) -> str:
    if isinstance(value, list):
        bad = next(p for p in value if not isinstance(p, str))
        return f'a list holding {type(bad).__name__} {str(bad)[:40]!r}'
    return f'{type(value).__name__} {str(value)[:40]!r}'


def bag_files(directory: Path) -> list[Path]:
    """
    Return the MCAP files of a bag directory in order.

    Those ``metadata.yaml`` lists (and exist), then any other ``*.mcap`` (a file the metadata does
    not list yet: a crash), by index. ``LogError`` for one that is not a regular file (a FIFO would
    block the read).
    """
    here = directory.resolve()
    listed: list[Path] = []
    for name in dict.fromkeys(listed_files(directory)):
        p = directory / name
        if Path(os.path.normpath(here / name)).parent == here and regular_file(p, missing_ok=True):
            listed.append(p)  # (a name outside the directory, or missing, is not this bag's)
    others = sorted(
        (p for p in directory.glob('*.mcap') if p not in listed),
        key=lambda p: (int(m.group(1)) if (m := _INDEX.search(p.name)) else 1 << 30, p.name),
    )
    for p in others:
        regular_file(p)
    return listed + others


def log_files(paths: list[Path]) -> list[Path]:
    """Files and bag directories → the MCAP files to read, in order."""
    out: list[Path] = []
    for p in paths:
        if p.is_dir():
            files = bag_files(p)
            if not files:
                raise LogError(f'{p}: a directory without MCAP files (not a bag)')
            out += files
        elif regular_file(p):
            out.append(p)
    return out


def write_metadata(directory: Path) -> Path:
    """
    Rewrite ``DIR/metadata.yaml`` from the complete files of the directory.

    It holds counts, spans, topics with their type hashes and the ``offered_qos_profiles`` of
    their channel in the last file that has one (the recorder writes the offers known when it
    wrote that channel, and its own metadata.yaml says the same).
    """
    files: list[FileSummary] = []
    topics: dict[str, TopicSummary] = {}
    for f in bag_files(directory):
        result = scan(f)
        if not result.complete:
            raise LogError(f'{f}: incomplete ({result.reason}); recover it first')
        infos = list_topics(f)
        start, end = _span(f)
        files.append(FileSummary(f.name, start, end, result.message_count))
        for t in infos:
            qos = parse_qos_yaml(t.metadata.get('offered_qos_profiles', ''))
            s = topics.setdefault(
                t.topic,
                TopicSummary(
                    t.topic,
                    t.type_name,
                    t.message_encoding,
                    qos,
                    t.metadata.get('topic_type_hash', ''),
                    0,
                ),
            )
            s.offered_qos_profiles = (
                qos  # the latest file's: its publishers as known then (as the recorder writes)
            )
            s.message_count += t.message_count
    path = directory / METADATA_FILE
    tmp = directory / (METADATA_FILE + '.tmp')
    tmp.write_text(metadata_yaml(files, topics.values()), encoding='utf-8')
    os.replace(tmp, path)
    return path


def _span(path: Path) -> tuple[int, int]:
    from .bag import read_messages

    times = [m.log_time_ns for m in read_messages(path, deserialize=False)]
    return (min(times), max(times)) if times else (0, 0)


def recover_directory(directory: Path) -> dict[str, int]:
    """
    Finish every incomplete file of a bag directory in place and rewrite ``metadata.yaml``.

    The damaged original is kept as ``<name>.mcap.damaged``.  Returns {file name: messages
    recovered} for the files that needed it.
    """
    repaired: dict[str, int] = {}
    for f in bag_files(directory):
        if scan(f).complete:
            continue
        fixed = f.with_name(f.name + '.recovering')
        fixed.unlink(missing_ok=True)
        repaired[f.name] = recover(f, fixed)
        os.replace(f, f.with_name(f.name + '.damaged'))
        os.replace(fixed, f)
    write_metadata(directory)
    return repaired
