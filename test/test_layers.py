# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The layering of DESIGN.md, enforced.

Core ← advisor ← logs ← ros ← cli (each imports only the layers below it); core and advisor load no
ROS and no mcap, checked in a fresh interpreter after importing every one of their modules.
"""

from __future__ import annotations

import ast
import io
import json
from pathlib import Path
import subprocess
import sys
import tokenize

import pytest
import sat_equilibria_ros

# the package as imported: the source tree, or the install space in scripts/colcon-test's run
PACKAGE = Path(sat_equilibria_ros.__file__).resolve().parent
#: layer → the package's layers it may import (besides itself, errors and the package root)
ALLOWED = {
    'core': set(),
    'advisor': {'core'},
    'scale': {'core'},
    'sim': {'core'},
    'logs': set(),  # the rosbag2/MCAP format only: nothing of the advisor
    'review': {'core', 'advisor', 'logs', 'msg_adapters'},
    'ros': {'core', 'advisor', 'logs', 'msg_adapters', 'sim', 'review'},
    'cli': {'core', 'advisor', 'logs', 'ros', 'scale', 'sim', 'review', 'msg_adapters'},
}
#: the top-level conversions package: messages ⇄ plain values (core types, the loop's decisions)
MSG_ADAPTERS_ALLOWED = {'core', 'advisor'}
#: what ros/ may use of the advisor: the loop, its events and the parameter table — no decision
#: logic
ROS_ADVISOR_MODULES = {
    'sat_equilibria_ros.advisor.loop',
    'sat_equilibria_ros.advisor.events',
    'sat_equilibria_ros.advisor.parameters',
}
FORBIDDEN_RUNTIME = ('rclpy', 'rosidl', 'mcap', 'rosbags', 'builtin_interfaces', 'rcl_interfaces')


def _imports(path: Path, package: str) -> set[str]:
    """Absolute names of the modules ``path`` imports (relative imports resolved)."""
    tree = ast.parse(path.read_text(encoding='utf-8'))
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split('.')[: len(package.split('.')) - node.level + 1]
                mod = '.'.join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ''
            out.add(mod)
            out.update(
                f'{mod}.{a.name}' for a in node.names
            )  # "from .. import x" may name a module
    return out


def _layer_of(module: str) -> str | None:
    parts = module.split('.')
    if parts[0] == 'msg_adapters':
        return 'msg_adapters'
    if parts[0] != 'sat_equilibria_ros' or len(parts) < 2:
        return None
    return parts[1] if parts[1] in ALLOWED else None


@pytest.mark.parametrize('layer', sorted(ALLOWED))
def test_each_layer_imports_only_the_layers_below_it(layer):
    bad = []
    for path in sorted((PACKAGE / layer).rglob('*.py')):
        package = '.'.join(
            path.relative_to(PACKAGE.parent).parts[:-1]
        )  # (of a module and of an __init__)
        for mod in _imports(path, package):
            other = _layer_of(mod)
            if other is not None and other != layer and other not in ALLOWED[layer]:
                bad.append(f'{path.relative_to(PACKAGE)} imports {mod}')
            top = mod.split('.')[0]
            if layer in ('core', 'advisor', 'scale', 'sim') and (
                top.startswith(FORBIDDEN_RUNTIME) or top.endswith('_msgs')
            ):
                bad.append(f'{path.relative_to(PACKAGE)} imports {mod}')
    assert not bad, '\n'.join(bad)


def test_msg_adapters_is_conversions_only():
    bad = []
    root = PACKAGE.parent / 'msg_adapters'
    for path in sorted(root.rglob('*.py')):
        package = '.'.join(path.relative_to(PACKAGE.parent).parts[:-1])
        for mod in _imports(path, package):
            other = _layer_of(mod)
            if other not in (None, 'msg_adapters') and other not in MSG_ADAPTERS_ALLOWED:
                bad.append(f'{path.name} imports {mod}')
            if mod.startswith('sat_equilibria_ros.advisor') and not mod.startswith(
                'sat_equilibria_ros.advisor.events'
            ):
                bad.append(f"{path.name} imports {mod} (only the loop's event types)")
    assert not bad, '\n'.join(bad)


def test_ros_takes_only_the_loop_from_the_advisor():
    """
    ros/ is wiring.

    It drives ``advisor.loop`` and converts; it calls no engine, state or core decision code of its
    own (the Basilisk plant and the demo graph simulate, they do not advise).
    """
    bad = []
    for path in sorted((PACKAGE / 'ros').rglob('*.py')):
        package = '.'.join(path.relative_to(PACKAGE.parent).parts[:-1])
        for mod in _imports(path, package):
            if mod.startswith('sat_equilibria_ros.advisor') and mod.count('.') >= 2:
                base = '.'.join(mod.split('.')[:3])
                if base not in ROS_ADVISOR_MODULES:
                    bad.append(f'{path.relative_to(PACKAGE)} imports {mod}')
    assert not bad, '\n'.join(bad)
    # thin: statements, not lines (the formatter's line breaks aside; 190 today)
    wiring = ast.parse((PACKAGE / 'ros' / 'wiring.py').read_text(encoding='utf-8'))
    assert sum(isinstance(n, ast.stmt) for n in ast.walk(wiring)) < 220


def _fresh_python(code: str) -> subprocess.CompletedProcess:
    """Run ``code`` in a fresh interpreter beside the package (stdout and stderr as text)."""
    return subprocess.run(
        [sys.executable, '-c', code],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=PACKAGE.parent,
    )


def test_core_and_advisor_load_no_ros_and_no_mcap_in_a_fresh_interpreter():
    code = """
import importlib, json, pkgutil, sys
import sat_equilibria_ros, sat_equilibria_ros.core, sat_equilibria_ros.advisor
names = []
for pkg in (sat_equilibria_ros.core, sat_equilibria_ros.advisor):
    for m in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + "."):
        importlib.import_module(m.name)
        names.append(m.name)
print(json.dumps({"imported": names, "modules": sorted(sys.modules)}))
"""
    p = _fresh_python(code)
    assert p.returncode == 0, p.stderr
    result = json.loads(p.stdout)
    assert len(result['imported']) > 20  # every module of both layers was imported
    loaded = [
        m
        for m in result['modules']
        if m.split('.')[0].startswith(FORBIDDEN_RUNTIME)
        or m.split('.')[0].endswith('_msgs')
        or m.split('.')[0] == 'msg_adapters'
    ]
    assert loaded == []


def test_the_solve_command_loads_no_ros():
    code = (
        'import sys\nfrom sat_equilibria_ros.cli import main\n'
        "main(['solve', '--abc', '0.1', '0.2', '0.3', '--json'])\n"
        "print(sorted(m for m in sys.modules if m.startswith(('rclpy', 'mcap'))), "
        'file=sys.stderr)'
    )
    p = _fresh_python(code)
    assert p.returncode == 0 and json.loads(p.stdout)['count'] == 24
    assert p.stderr.strip() == '[]'


def _logical_lines(text: str) -> int:
    """Count the logical lines of a module (statements: the formatter's line breaks aside)."""
    return sum(
        t.type == tokenize.NEWLINE for t in tokenize.generate_tokens(io.StringIO(text).readline)
    )


def test_no_module_of_the_core_is_over_400_lines():
    """
    Keep the core's modules small: at most 310 logical lines (the style's ~400 lines).

    Logical lines (statements), which a formatter's line breaks do not change; before ruff format
    the bound was 420 physical lines. The largest core module today has 306 logical lines
    (core/kernels/_solve_nb.py, 365 lines before ruff format); stability.py, 419 lines then,
    has 249: the new bound is the old one for the dense modules and looser for the airy ones.
    """
    long = {
        str(p.relative_to(PACKAGE)): n
        for p in (PACKAGE / 'core').rglob('*.py')
        if (n := _logical_lines(p.read_text(encoding='utf-8'))) > 310
    }
    assert not long


def test_mypy_checks_every_layer_and_core_and_advisor_strictly():
    """
    Pyproject's [tool.mypy] ``files`` covers each layer (and msg_adapters).

    core/ and advisor/ have the per-module flags of --strict.
    """
    import tomllib

    root = Path(__file__).resolve().parents[1]
    if not (root / 'pyproject.toml').is_file():
        pytest.skip('no pyproject.toml beside the tests (an install space)')
    mypy = tomllib.loads((root / 'pyproject.toml').read_text(encoding='utf-8'))['tool']['mypy']
    files = [Path(f).as_posix().rstrip('/') for f in mypy['files']]
    # (the package under test: in scripts/colcon-test's run the installed one)
    import sat_equilibria_ros

    package = Path(sat_equilibria_ros.__file__).parent
    layers = {p.name for p in package.iterdir() if (p / '__init__.py').is_file()}
    assert layers == set(
        ALLOWED
    )  # a new layer: give it its import rules (and it is checked below)
    wanted = [f'sat_equilibria_ros/{layer}' for layer in sorted(layers)] + ['msg_adapters']
    uncovered = [w for w in wanted if not any(w == f or w.startswith(f + '/') for f in files)]
    assert not uncovered
    strict = {
        m
        for o in mypy['overrides']
        if o.get('disallow_untyped_defs')
        and o.get('disallow_any_generics')
        and o.get('warn_return_any')
        for m in ([o['module']] if isinstance(o['module'], str) else o['module'])
    }
    assert {'sat_equilibria_ros.core.*', 'sat_equilibria_ros.advisor.*'} <= strict
