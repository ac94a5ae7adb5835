# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Opening and parsing what a log or a bag directory hands us, which may be hostile (issue 17.3).

- :func:`regular_file` / :func:`open_regular` — only regular files are opened: a FIFO, a
  device, a socket or a directory under a log's name is refused from ``os.stat`` (no
  ``open`` that could block or act on a device), and the file opened is checked again by
  ``fstat`` (opened non-blocking, so a file swapped for a FIFO in between cannot hang us);
- :func:`load_yaml` — YAML of bounded size and nesting, without aliases (an alias bomb
  expands a few hundred bytes into gigabytes of nested lists), UTF-8 only.

Every refusal is a one-line ``LogError``.
"""

from __future__ import annotations

import os
from pathlib import Path
import stat
from typing import Any, BinaryIO

import yaml

from ..errors import LogError

__all__ = [
    'MAX_YAML_BYTES',
    'MAX_YAML_DEPTH',
    'load_yaml',
    'open_regular',
    'read_regular',
    'regular_file',
]

#: Largest YAML document read (bytes).  rosbag2's ``metadata.yaml`` takes about 150 bytes a
#: file and 1 kB a topic (with its QoS profiles): 4 MiB is a bag of 10 000 files and 1 000
#: topics with room to spare, and parses in well under a second.
MAX_YAML_BYTES = 4 * 1024 * 1024
#: Deepest nesting of collections accepted.  rosbag2's metadata nests at most 7 deep
#: (information → topics → item → topic_metadata → offered_qos_profiles → item → deadline).
MAX_YAML_DEPTH = 32

_SafeLoader: type = getattr(yaml, 'CSafeLoader', yaml.SafeLoader)


def _one_line(text: object) -> str:
    return ' '.join(str(text).split())


def regular_file(path: str | Path, *, missing_ok: bool = False) -> bool:
    """
    Return True if ``path`` (symbolic links followed) is a regular file.

    False if it does not exist and ``missing_ok``; ``LogError`` otherwise (a FIFO, device, socket,
    directory, a link loop, no permission). Nothing is opened.
    """
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        if missing_ok:
            return False
        raise LogError(f'no such log: {path}') from None
    except OSError as err:
        raise LogError(f'{path}: cannot be read ({err.strerror or err})') from None
    if not stat.S_ISREG(mode):
        raise LogError(f'{path}: not a regular file ({_kind(mode)}): refused')
    return True


def _kind(mode: int) -> str:
    for test, name in (
        (stat.S_ISFIFO, 'a FIFO'),
        (stat.S_ISCHR, 'a character device'),
        (stat.S_ISBLK, 'a block device'),
        (stat.S_ISSOCK, 'a socket'),
        (stat.S_ISDIR, 'a directory'),
    ):
        if test(mode):
            return name
    return 'not a plain file'


def open_regular(path: str | Path) -> BinaryIO:
    """``open(path, "rb")`` for a regular file only (see the module doc); ``LogError`` else."""
    regular_file(path)
    try:
        fd = os.open(
            path, os.O_RDONLY | getattr(os, 'O_NONBLOCK', 0) | getattr(os, 'O_CLOEXEC', 0)
        )
    except OSError as err:
        raise LogError(f'{path}: cannot be read ({err.strerror or err})') from None
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise LogError(f'{path}: not a regular file ({_kind(mode)}): refused')
        os.set_blocking(fd, True)
        return os.fdopen(fd, 'rb')
    except BaseException:
        os.close(fd)
        raise


def read_regular(path: str | Path, max_bytes: int) -> bytes:
    """
    Return the bytes of a regular file of at most ``max_bytes``.

    ``LogError`` for anything else.
    """
    with open_regular(path) as f:
        data = f.read(max_bytes + 1)
    if len(data) > max_bytes:
        raise LogError(f'{path}: larger than {max_bytes} bytes: refused')
    return data


def load_yaml(
    data: bytes | str, what: str, max_bytes: int = MAX_YAML_BYTES, max_depth: int = MAX_YAML_DEPTH
) -> Any:
    """
    Return the safe-loaded YAML document ``data`` (``what`` names it in errors).

    It is refused with a one-line ``LogError`` when over ``max_bytes``, not UTF-8, not YAML,
    nested deeper than ``max_depth`` or using an alias (``*name``).  The events are checked
    before any node is composed, so neither an alias bomb nor a 100 000-deep nesting costs more
    than the text.
    """
    if len(data) > max_bytes:
        raise LogError(f'{what}: larger than {max_bytes} bytes: refused')
    if isinstance(data, bytes):
        try:
            text = data.decode('utf-8')
        except UnicodeDecodeError as err:
            raise LogError(
                f'{what}: not UTF-8 text (byte {err.start}: {_one_line(err.reason)})'
            ) from None
    else:
        text = data
    try:
        depth = 0
        for event in yaml.parse(text, Loader=_SafeLoader):
            if isinstance(event, yaml.AliasEvent):
                raise LogError(
                    f'{what}: a YAML alias (*{_one_line(event.anchor)[:40]}): aliases are refused'
                )
            if isinstance(event, yaml.CollectionStartEvent):
                depth += 1
                if depth > max_depth:
                    raise LogError(f'{what}: nested more than {max_depth} deep: refused')
            elif isinstance(event, yaml.CollectionEndEvent):
                depth -= 1
        return yaml.load(
            text, Loader=_SafeLoader
        )  # (a safe loader; aliases and depth checked above)
    except yaml.YAMLError as err:
        raise LogError(f'{what}: not YAML ({_one_line(err)[:200]})') from None
    except (ValueError, OverflowError, RecursionError) as err:  # e.g. a timestamp out of range
        raise LogError(
            f'{what}: unreadable YAML ({type(err).__name__}: {_one_line(err)[:200]})'
        ) from None
