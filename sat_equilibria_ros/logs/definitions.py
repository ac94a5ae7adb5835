# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
What rosbag2 (Jazzy) stores about topics and bags, computed the way rosbag2 does.

* message definitions — the complete ``ros2msg`` text of a type (its ``.msg`` and every
  nested type, depth first, each once after a line of 80 ``=`` and ``MSG: pkg/Type``: rosbag2
  ``docs/message_definition_encoding.md``, rosbag2_cpp's ``LocalMessageDefinitionSource``),
  and the ``RIHS01_…`` type description hash of the installed type;
* QoS as ``offered_qos_profiles`` (``YAML::convert<rosbag2_storage::Rosbag2QoS>``);
* the bag metadata (version 9) of ``YAML::convert<rosbag2_storage::BagMetadata>``: the
  ``serialized_metadata`` of the ``"rosbag2"`` record in each MCAP file and the bag
  directory's ``metadata.yaml`` (under ``rosbag2_bagfile_information``).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
import json
import os
from pathlib import Path
import re
import sys
from typing import Any

import yaml

from .untrusted import load_yaml
from ..errors import LogError

PROFILE = 'ros2'
SCHEMA_ENCODING = 'ros2msg'
MESSAGE_ENCODING = 'cdr'
METADATA_VERSION = 9  # rosbag2 Jazzy (QoS enums as strings; rosbag2 PR #1476)


def _version() -> str:
    """
    Return the installed distribution's version.

    From importlib.metadata: no import of the package root.
    """
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version('sat_equilibria_ros')
    except PackageNotFoundError:  # a source tree that was never installed
        return '0+unknown'


LIBRARY = f'sat_equilibria_ros-{_version()}'
_SEPARATOR = '=' * 80

# --------------------------------------------------------------------------------------
# Message definitions
# --------------------------------------------------------------------------------------


def share_directory(package: str) -> Path:
    """
    Return the ``share/<package>`` directory of an installed ROS package.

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
        candidate = Path(prefix) / 'share' / package
        if candidate.is_dir():
            return candidate
    raise LookupError(
        f'ROS package {package!r} not found (AMENT_PREFIX_PATH or {sys.prefix}/share)'
    )


# The field-type regex and the primitive list of rosbag2_cpp's LocalMessageDefinitionSource
# (plus wstring, which is a ROS 2 primitive too).
_FIELD_TYPE = re.compile(r'(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+')
_PRIMITIVES = frozenset(
    {
        'bool',
        'byte',
        'char',
        'float32',
        'float64',
        'int8',
        'uint8',
        'int16',
        'uint16',
        'int32',
        'uint32',
        'int64',
        'uint64',
        'string',
        'wstring',
    }
)
_NAME = re.compile(
    r'^([a-zA-Z][a-zA-Z0-9_]*)/(?:([a-zA-Z][a-zA-Z0-9_]*)/)?([a-zA-Z][a-zA-Z0-9_]*)$'
)


def _split_type(type_name: str) -> tuple[str, str, str]:
    m = _NAME.match(type_name)
    if not m:
        raise ValueError(f'not a ROS message type name: {type_name!r}')
    return m.group(1), m.group(2) or 'msg', m.group(3)


def _msg_text(type_name: str) -> str:
    package, namespace, name = _split_type(type_name)
    path = share_directory(package) / namespace / f'{name}.msg'
    if not path.is_file():
        raise LookupError(f'no .msg definition for {type_name} at {path}')
    return path.read_text(encoding='utf-8')


def _dependencies(text: str, package: str) -> list[str]:
    deps: set[str] = set()
    for m in _FIELD_TYPE.finditer(text):
        t = m.group(1)
        if t in _PRIMITIVES:
            continue
        deps.add(t if '/' in t else f'{package}/{t}')
    return sorted(deps)  # rosbag2 iterates a std::set: lexicographic order


def message_definition(type_name: str) -> str:
    r"""
    Return the complete ``ros2msg`` definition of ``type_name`` (``pkg/msg/Type``).

    Nested types included: the type's own ``.msg`` text first; then, depth first, every
    nested type once, each preceded by ``"\n" + "=" * 80 + "\n" + "MSG: pkg/Type\n"`` (the
    name as the field spells it, package-local names qualified with the package) — the output
    of rosbag2's ``LocalMessageDefinitionSource::get_full_text``.
    """
    seen: set[str] = set()

    def full(name: str, depth: int) -> str:
        if depth <= 0:
            raise RecursionError(f'message definition of {type_name} nests too deep')
        text = _msg_text(name)
        out = text
        for dep in _dependencies(text, _split_type(name)[0]):
            if dep not in seen:
                seen.add(dep)
                out += f'\n{_SEPARATOR}\nMSG: {dep}\n' + full(dep, depth - 1)
        return out

    return full(type_name, 50)


def type_description_hash(type_name: str) -> str:
    """
    Return the ``RIHS01_<sha256>`` hash of the type as installed, or ``""``.

    The hash is read from ``share/<pkg>/msg/<Type>.json``.
    """
    try:
        package, namespace, name = _split_type(type_name)
        data = json.loads(
            (share_directory(package) / namespace / f'{name}.json').read_text(encoding='utf-8')
        )
    except (LookupError, OSError, ValueError):
        return ''
    full_name = f'{package}/{namespace}/{name}'
    for entry in data.get('type_hashes', []):
        if entry.get('type_name') == full_name:
            return str(entry.get('hash_string', ''))
    return ''


def message_type_name(msg_class: type) -> str:
    """``pkg/msg/Type`` of a generated rclpy message class."""
    module = msg_class.__module__.split('.')  # e.g. geometry_msgs.msg._vector3_stamped
    if len(module) < 2 or module[1] not in ('msg', 'srv', 'action'):
        raise TypeError(f'{msg_class!r} is not a generated ROS message class')
    return f'{module[0]}/{module[1]}/{msg_class.__name__}'


# --------------------------------------------------------------------------------------
# QoS
# --------------------------------------------------------------------------------------


def _policy_name(policy: Any) -> str:
    key = getattr(policy, 'short_key', None)  # rclpy: rmw_qos_*_policy_to_str spelling
    return str(key) if key else str(policy.name).lower()


def _time(duration: Any) -> dict[str, int]:
    ns = int(getattr(duration, 'nanoseconds', duration))
    return {'sec': ns // 1_000_000_000, 'nsec': ns % 1_000_000_000}


def qos_profile_dicts(profiles: Any) -> list[dict[str, Any]]:
    """
    Return QoS profiles (one ``rclpy.qos.QoSProfile`` or several) as rosbag2 Jazzy's YAML mappings.

    Keys and order of ``YAML::convert<rosbag2_storage::Rosbag2QoS>::encode``
    (``rosbag2_storage/src/rosbag2_storage/qos.cpp``): policies by their
    ``rmw_qos_*_policy_to_str`` names (``keep_last``, ``reliable``, ``transient_local``,
    ``system_default`` …), durations as ``{sec, nsec}``.  The values are those of the
    profile given (as requested, not as an RMW may resolve defaults).
    """
    if not isinstance(profiles, (list, tuple)):
        profiles = [profiles]
    return [
        {
            'history': _policy_name(p.history),
            'depth': int(p.depth),
            'reliability': _policy_name(p.reliability),
            'durability': _policy_name(p.durability),
            'deadline': _time(p.deadline),
            'lifespan': _time(p.lifespan),
            'liveliness': _policy_name(p.liveliness),
            'liveliness_lease_duration': _time(p.liveliness_lease_duration),
            'avoid_ros_namespace_conventions': bool(p.avoid_ros_namespace_conventions),
        }
        for p in profiles
    ]


def _dump_yaml(data: Any) -> str:
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=False, allow_unicode=True)


def parse_qos_yaml(text: str) -> list[dict[str, Any]]:
    """``offered_qos_profiles`` text back to its list of mappings ([] when empty or not YAML)."""
    try:  # (the text comes from a file: no aliases, bounded, as metadata.yaml)
        qos = load_yaml(text, 'offered_qos_profiles') if text else []
    except LogError:
        return []
    return qos if isinstance(qos, list) else []


def qos_profiles_yaml(profiles: Any) -> str:
    """
    Return the ``offered_qos_profiles`` channel metadata string: a YAML block sequence.

    For example::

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
    """
    Return ``qos_profiles_yaml`` for profiles already in rosbag2's mapping form.

    That is the form ``qos_profile_dicts`` gives.
    """
    return _dump_yaml(dicts).rstrip('\n') if dicts else ''


@dataclass
class TopicSummary:
    """Per-topic facts for the rosbag2 metadata record."""

    topic: str
    type_name: str
    message_encoding: str
    offered_qos_profiles: list[dict[str, Any]]
    type_description_hash: str
    message_count: int


@dataclass
class FileSummary:
    """Per-file facts for the bag metadata: its name in the bag directory, span, count."""

    path: str
    start_ns: int
    end_ns: int
    message_count: int


def bag_metadata(files: Iterable[FileSummary], topics: Iterable[TopicSummary]) -> dict[str, Any]:
    """
    Return the bag metadata (version 9) as rosbag2 writes it.

    Fields and order of ``YAML::convert<rosbag2_storage::BagMetadata>::encode``; chunk
    compression is MCAP-internal, so ``compression_format``/``compression_mode`` are empty as
    rosbag2 writes them for MCAP.
    """
    files = list(files)
    used = [f for f in files if f.message_count]
    start = min((f.start_ns for f in used), default=0)
    end = max((f.end_ns for f in used), default=0)
    return {
        'version': METADATA_VERSION,
        'storage_identifier': 'mcap',
        'duration': {'nanoseconds': max(0, end - start)},
        'starting_time': {'nanoseconds_since_epoch': start},
        'message_count': sum(f.message_count for f in files),
        'topics_with_message_count': [
            {
                'topic_metadata': {
                    'name': t.topic,
                    'type': t.type_name,
                    'serialization_format': t.message_encoding,
                    'offered_qos_profiles': t.offered_qos_profiles,
                    'type_description_hash': t.type_description_hash,
                },
                'message_count': t.message_count,
            }
            for t in topics
        ],
        'compression_format': '',
        'compression_mode': '',
        'relative_file_paths': [f.path for f in files],
        'files': [
            {
                'path': f.path,
                'starting_time': {'nanoseconds_since_epoch': f.start_ns if f.message_count else 0},
                'duration': {
                    'nanoseconds': max(0, f.end_ns - f.start_ns) if f.message_count else 0
                },
                'message_count': f.message_count,
            }
            for f in files
        ],
        'custom_data': {},
        'ros_distro': os.environ.get('ROS_DISTRO') or 'jazzy',
    }


def rosbag2_serialized_metadata(
    file_name: str, topics: Iterable[TopicSummary], message_count: int, start_ns: int, end_ns: int
) -> str:
    """
    Return the ``serialized_metadata`` value of one file's ``"rosbag2"`` MCAP metadata record.

    As ``MCAPStorage::update_metadata`` writes it: that file as a bag of its own, so every
    file of a split bag also opens alone.
    """
    return _dump_yaml(
        bag_metadata([FileSummary(file_name, start_ns, end_ns, message_count)], topics)
    )


def metadata_yaml(files: Iterable[FileSummary], topics: Iterable[TopicSummary]) -> str:
    """
    Return a bag directory's ``metadata.yaml``.

    ``rosbag2_bagfile_information:`` and the metadata (``MetadataIo::write_metadata``).
    """
    return _dump_yaml({'rosbag2_bagfile_information': bag_metadata(files, topics)})
