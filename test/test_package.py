# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
package.xml declares every dependency the code, the launch file and the tests import.

Each is declared by its rosdep key, and nothing they do not import is declared (the imports
are read from the sources with ast, not by hand).
"""

from __future__ import annotations

import ast
from pathlib import Path
import sys
import xml.etree.ElementTree as ET

import msg_adapters
import sat_equilibria_ros

ROOT = Path(__file__).resolve().parents[1]
#: the packages as imported (the source tree, or the install space in scripts/colcon-test's run)
SOURCES = {
    'sat_equilibria_ros': Path(sat_equilibria_ros.__file__).resolve().parent,
    'msg_adapters': Path(msg_adapters.__file__).resolve().parent,
}
LOCAL = {
    'sat_equilibria_ros',
    'msg_adapters',
    'test',
    'tools',
}  # this repository's own (tools/: derivations)
#: rosdep key of each non-ROS module (a ROS package's module is its own key)
MODULE_KEYS = {
    'numpy': 'python3-numpy',
    'scipy': 'python3-scipy',
    'yaml': 'python3-yaml',
    'matplotlib': 'python3-matplotlib',
    'mcap_ros2': 'mcap-ros2-support',
    # brought by mcap-ros2-support: mcap, and mcap's chunk compressors (no keys of their own)
    'mcap': 'mcap-ros2-support',
    'zstandard': 'mcap-ros2-support',
    'lz4': 'mcap-ros2-support',
    'pytest': 'python3-pytest',
    'hypothesis': 'python3-hypothesis',
    'sympy': 'python3-sympy',
    'mpmath': 'python3-mpmath',
    'rosbags': 'python3-rosbags-pip',
}
#: modules without a rosdep key: pinned in requirements.txt and named in a package.xml comment
PIP_ONLY = {
    'dask': 'dask',
    'distributed': 'distributed',
    'pyarrow': 'pyarrow',
    'zarr': 'zarr',
    'Basilisk': 'bsk',
    'numba': 'numba',
    'orjson': 'orjson',
}
ROS_PACKAGES = {
    'rclpy',
    'builtin_interfaces',
    'diagnostic_msgs',
    'geometry_msgs',
    'lifecycle_msgs',
    'rcl_interfaces',
    'rosgraph_msgs',
    'std_msgs',
    'visualization_msgs',
    'ament_index_python',
    'launch',
    'launch_ros',
    'ament_flake8',
    'ament_pep257',
}


def imported_modules(*dirs: str) -> dict[str, set[str]]:
    """Top-level module → files importing it, for every import statement under ``dirs``."""
    found: dict[str, set[str]] = {}
    for d in dirs:
        base = SOURCES.get(d, ROOT / d)
        for path in base.rglob('*.py'):
            for node in ast.walk(ast.parse(path.read_text(), str(path))):
                if isinstance(node, ast.Import):
                    names = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    names = [node.module]
                else:
                    continue
                for n in names:
                    found.setdefault(n.split('.')[0], set()).add(f'{d}/{path.relative_to(base)}')
    return found


def third_party(found: dict[str, set[str]]) -> dict[str, set[str]]:
    return {m: f for m, f in found.items() if m not in sys.stdlib_module_names and m not in LOCAL}


def key_of(module: str) -> str:
    if module in PIP_ONLY:
        return f'pip:{PIP_ONLY[module]}'
    if module in MODULE_KEYS:
        return MODULE_KEYS[module]
    assert module in ROS_PACKAGES, (
        f'{module}: no rosdep key known; add it to MODULE_KEYS and package.xml'
    )
    return module


def declared() -> dict[str, set[str]]:
    """
    Return the package.xml dependencies by tag.

    The pip-only ones (no rosdep key) as ``pip:NAME`` under exec_depend when a package.xml comment
    names them and requirements.txt pins them.
    """
    text = (ROOT / 'package.xml').read_text()
    root = ET.parse(ROOT / 'package.xml').getroot()
    out: dict[str, set[str]] = {}
    for tag in ('depend', 'exec_depend', 'test_depend', 'build_depend'):
        out[tag] = {e.text.strip() for e in root.findall(tag) if e.text}
    comments = ' '.join(c.split('-->')[0] for c in text.split('<!--')[1:])
    pinned = {
        line.split('==')[0].strip().lower()
        for line in (ROOT / 'requirements.txt').read_text().splitlines()
        if '==' in line and not line.lstrip().startswith('#')
    }
    for name in PIP_ONLY.values():
        if name in comments and name.lower() in pinned:
            out['exec_depend'].add(f'pip:{name}')
    return out


def test_every_runtime_import_is_an_exec_dependency():
    deps = declared()
    runtime = deps['exec_depend'] | deps['depend']
    used = third_party(imported_modules('sat_equilibria_ros', 'msg_adapters', 'launch'))
    missing = {m: sorted(f)[:3] for m, f in used.items() if key_of(m) not in runtime}
    assert not missing, f'imported at run time but not an exec_depend in package.xml: {missing}'


def test_every_test_import_is_declared():
    deps = declared()
    available = deps['exec_depend'] | deps['depend'] | deps['test_depend']
    used = third_party(imported_modules('test'))
    missing = {m: sorted(f)[:3] for m, f in used.items() if key_of(m) not in available}
    assert not missing, f'imported by the tests but not declared in package.xml: {missing}'


#: declared though nothing imports them, and why
NOT_IMPORTED = {'ros2launch': 'the `ros2 launch` command that runs launch/advisor.launch.py'}


def test_nothing_declared_is_unused():
    deps = declared()
    used = {
        key_of(m)
        for m in third_party(
            imported_modules('sat_equilibria_ros', 'msg_adapters', 'launch', 'test')
        )
    }
    used |= set(NOT_IMPORTED)
    stale = (deps['exec_depend'] | deps['depend'] | deps['test_depend']) - used
    assert not stale, f'declared in package.xml but imported nowhere: {sorted(stale)}'
