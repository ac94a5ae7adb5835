# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The package as a ROS user gets it.

A real ``colcon build`` of this repository into a temporary workspace, executables found through
the ament index (what ``ros2 run`` does), the node run from the install space under a namespace
with the installed parameter file, and the installed launch file checked as far as it can be
without launch_ros.

``ros2 run PKG EXE`` is ``ros2run.api.get_executable_path``: the prefix of PKG from the ament
index (``AMENT_PREFIX_PATH``, set by ``install/setup.sh``), then ``<prefix>/lib/PKG/EXE``.
"""

from __future__ import annotations

import ast
import json
import os
from pathlib import Path
import shutil
import signal
import subprocess
import sys
import time

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = 'sat_equilibria_ros'

# scripts/colcon-test runs the suite against an install space it built (the package sources
# removed from its copy) and names its workspace: these tests take that one, built by
# `colcon build` as a user's is, rather than building one more (the suite runs once)
INSTALLED_RUN = os.environ.get('SAT_EQUILIBRIA_INSTALLED_RUN') == '1'
BUILT_WORKSPACE = os.environ.get('SAT_EQUILIBRIA_WORKSPACE') if INSTALLED_RUN else None
pytestmark = pytest.mark.skipif(
    INSTALLED_RUN and not BUILT_WORKSPACE,
    reason='an install-space run that names no workspace (SAT_EQUILIBRIA_WORKSPACE)',
)
EXECUTABLES = ('equilibrium_advisor', 'equilibrium_advisor_lifecycle', 'sat-equilibria')


def _copy_sources(dest: Path) -> None:
    """
    Copy the files of a clean clone to ``dest``.

    git's tracked (and unignored new) files, or, outside a git checkout (inside ``colcon test``'s
    copy), the tree without build products.
    """
    listing = subprocess.run(
        ['git', 'ls-files', '-co', '--exclude-standard'], cwd=ROOT, capture_output=True, text=True
    )
    if listing.returncode == 0 and listing.stdout.strip():
        for rel in listing.stdout.splitlines():
            src = ROOT / rel
            if src.is_file():
                (dest / rel).parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(src, dest / rel)
    else:
        shutil.copytree(
            ROOT,
            dest,
            dirs_exist_ok=True,
            ignore=shutil.ignore_patterns(
                '.venv',
                '.git',
                'build',
                'install',
                'log',
                'out',
                '*.egg-info',
                '__pycache__',
                '.*_cache',
            ),
        )


def colcon() -> str:
    exe = Path(sys.executable).parent / 'colcon'
    if not exe.is_file():
        pytest.fail('colcon is not installed in this environment (scripts/setup installs it)')
    return str(exe)


@pytest.fixture(scope='module')
def workspace(tmp_path_factory) -> Path:
    if BUILT_WORKSPACE:
        ws = Path(BUILT_WORKSPACE)
        assert (ws / 'install' / PACKAGE / 'share' / PACKAGE / 'package.xml').is_file(), ws
        return ws
    ws = tmp_path_factory.mktemp('ws')
    _copy_sources(ws / 'src' / PACKAGE)
    env = {
        **os.environ,
        'PATH': f'{Path(sys.executable).parent}{os.pathsep}{os.environ.get("PATH", "")}',
    }
    p = subprocess.run(
        [colcon(), 'build', '--event-handlers', 'console_direct+'],
        cwd=ws,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    return ws


def sourced_env(ws: Path) -> dict[str, str]:
    """Return the environment ``. install/setup.sh`` gives (asked of the script itself)."""
    p = subprocess.run(
        ['sh', '-c', '. ./install/setup.sh && env -0'],
        cwd=ws,
        capture_output=True,
        timeout=60,
        env={
            **os.environ,
            'PATH': f'{Path(sys.executable).parent}{os.pathsep}{os.environ["PATH"]}',
        },
    )
    assert p.returncode == 0, p.stderr
    env = dict(item.split('=', 1) for item in p.stdout.decode().split('\0') if '=' in item)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    return env


def executable_path(env: dict[str, str], executable: str) -> Path:
    """``ros2run.api.get_executable_path``: the ament index of ``env``, then lib/<pkg>/<exe>."""
    code = (
        'from ament_index_python.packages import get_package_prefix; '
        f'print(get_package_prefix({PACKAGE!r}))'
    )
    p = subprocess.run(
        [sys.executable, '-c', code], env=env, capture_output=True, text=True, timeout=60
    )
    assert p.returncode == 0, p.stderr
    path = Path(p.stdout.strip()) / 'lib' / PACKAGE / executable
    assert path.is_file() and os.access(path, os.X_OK), path
    return path


def test_the_build_installs_executables_config_launch_and_the_index_entry(workspace):
    prefix = workspace / 'install' / PACKAGE
    assert (prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / PACKAGE).is_file()
    share = prefix / 'share' / PACKAGE
    for rel in (
        'package.xml',
        'config/microsat_500km.yaml',
        'config/foxglove_layout.json',
        'launch/advisor.launch.py',
    ):
        assert (share / rel).is_file(), rel
    env = sourced_env(workspace)
    for exe in EXECUTABLES:
        assert executable_path(env, exe).parent == prefix / 'lib' / PACKAGE


def test_the_tool_runs_from_the_install_space_not_the_source_tree(workspace, tmp_path):
    env = sourced_env(workspace)
    tool = executable_path(env, 'sat-equilibria')
    args = ['solve', '--abc', '0.1', '0.05', '0.0', '--json']
    p = subprocess.run(
        [str(tool), *args], env=env, cwd=tmp_path, capture_output=True, text=True, timeout=120
    )
    assert p.returncode == 0, p.stderr
    source = subprocess.run(
        [sys.executable, '-m', PACKAGE, *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.stdout == source.stdout and json.loads(p.stdout)['count'] == 24
    where = subprocess.run(
        [sys.executable, '-c', 'import sat_equilibria_ros; print(sat_equilibria_ros.__file__)'],
        env=env,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert Path(where.stdout.strip()).is_relative_to(workspace / 'install'), (
        where.stdout + where.stderr
    )


def test_the_node_runs_from_the_install_space_under_a_namespace_with_the_installed_file(
    workspace, tmp_path
):
    from geometry_msgs.msg import InertiaStamped, QuaternionStamped, Vector3Stamped
    from msg_adapters import inertia_to_msg, is_no_target, vector_to_msg
    import numpy as np
    import rclpy
    from rclpy.node import Node
    from sat_equilibria_ros.logs.bag import scan
    from sat_equilibria_ros.ros.node import LATCHED_QOS, PUBLISHER_QOS

    from .domains import fresh_domain
    from .ros_harness import stamp

    env = sourced_env(workspace)
    domain = fresh_domain()
    env['ROS_DOMAIN_ID'] = str(domain)
    node_exe = executable_path(env, 'equilibrium_advisor')
    config = workspace / 'install' / PACKAGE / 'share' / PACKAGE / 'config' / 'microsat_500km.yaml'
    bag = tmp_path / 'sat1_advisor'
    proc = subprocess.Popen(
        [
            str(node_exe),
            '--ros-args',
            '--params-file',
            str(config),
            '-r',
            '__ns:=/sat1',
            '-p',
            f'mcap.path:={bag}',
        ],
        env=env,
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx, domain_id=domain)
    try:
        probe = Node('probe', namespace='/sat1', context=ctx)
        targets: list = []
        probe.create_subscription(
            QuaternionStamped, 'target_attitude', targets.append, LATCHED_QOS
        )
        pub_t = probe.create_publisher(Vector3Stamped, 'disturbance_torque', PUBLISHER_QOS)
        pub_j = probe.create_publisher(InertiaStamped, 'inertia', PUBLISHER_QOS)
        deadline = time.monotonic() + 60
        k = 0
        while not (targets and not is_no_target(targets[-1])):
            assert time.monotonic() < deadline and proc.poll() is None, (
                'no target from the installed node'
            )
            k += 1
            j = InertiaStamped(inertia=inertia_to_msg(np.diag([10.2, 11.5, 1.8])))
            j.header.stamp, j.header.frame_id = stamp(k), 'base_link'  # the file's body_frame_id
            t = Vector3Stamped(vector=vector_to_msg([-3.6e-6, 2.0e-7, 1.0e-8]))
            t.header.stamp, t.header.frame_id = stamp(k), 'base_link'
            pub_j.publish(j)
            pub_t.publish(t)
            _spin(ctx, probe, 0.3)
        probe.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=30)
    assert proc.returncode == 0, out[-2000:]
    # the file's damping applied (a target exists) and so did its mcap settings, under the
    # namespace
    files = sorted(bag.glob('*.mcap'))
    assert files and (bag / 'metadata.yaml').is_file() and all(scan(f).complete for f in files)


def _spin(ctx, node, seconds: float) -> None:
    from rclpy.executors import SingleThreadedExecutor

    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        ex.spin_once(timeout_sec=0.05)
    ex.remove_node(node)


# -- the launch file (launch_ros is not installable here: what can be checked without it) --------

LAUNCH_IMPORTS = {'os', 'launch', 'launch_ros', 'lifecycle_msgs'}


def _launch_tree(workspace: Path) -> ast.Module:
    path = workspace / 'install' / PACKAGE / 'share' / PACKAGE / 'launch' / 'advisor.launch.py'
    return ast.parse(path.read_text(), str(path))


def _constants(tree: ast.Module) -> dict[str, object]:
    out: dict[str, object] = {}
    for node in tree.body:
        if (
            isinstance(node, ast.Assign)
            and len(node.targets) == 1
            and isinstance(node.targets[0], ast.Name)
        ):
            try:
                out[node.targets[0].id] = ast.literal_eval(node.value)
            except ValueError:
                pass
    return out


def test_the_launch_file_imports_only_launch_and_launch_ros(workspace):
    tree = _launch_tree(workspace)
    roots = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            roots |= {a.name.split('.')[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0
            roots.add(node.module.split('.')[0])
    assert roots <= LAUNCH_IMPORTS, roots - LAUNCH_IMPORTS
    assert any(
        isinstance(n, ast.FunctionDef) and n.name == 'generate_launch_description'
        for n in tree.body
    )


def test_the_launch_file_names_what_the_install_space_has(workspace):
    c = _constants(_launch_tree(workspace))
    prefix = workspace / 'install' / c['PACKAGE']
    assert c['PACKAGE'] == PACKAGE
    for exe in (c['PLAIN_EXECUTABLE'], c['LIFECYCLE_EXECUTABLE']):
        assert (prefix / 'lib' / PACKAGE / exe).is_file(), exe
    assert (prefix / 'share' / PACKAGE).joinpath(*c['DEFAULT_CONFIG']).is_file()
    from sat_equilibria_ros.advisor.parameters import NODE_NAME

    assert c['NODE_NAME'] == NODE_NAME


def test_the_launch_file_declares_the_arguments_of_the_readme(workspace):
    tree = _launch_tree(workspace)
    args = next(
        n
        for n in tree.body
        if isinstance(n, ast.Assign) and getattr(n.targets[0], 'id', '') == 'ARGUMENTS'
    )
    names = [k.value for k in args.value.keys]
    assert names == [
        'namespace',
        'params_file',
        'use_sim_time',
        'log_dir',
        'lifecycle',
        'autostart',
    ]
    readme = (ROOT / 'README.md').read_text()
    assert all(f'{n}:=' in readme for n in ('namespace', 'lifecycle', 'log_dir'))


class _Recorded:
    """
    A stand-in for a launch / launch_ros class.

    Keeps its arguments (keyword-only, as the Jazzy classes take them).
    """

    def __init__(self, *args, **kwargs) -> None:
        self.args, self.kwargs = args, kwargs


class _LaunchConfiguration(_Recorded):
    def perform(self, context) -> str:
        return context[self.args[0]]


def _stub_modules() -> dict[str, object]:
    import types

    names = {
        'launch': ['LaunchDescription'],
        'launch.actions': [
            'DeclareLaunchArgument',
            'EmitEvent',
            'OpaqueFunction',
            'RegisterEventHandler',
        ],
        'launch.events': [],
        'launch.substitutions': ['PathJoinSubstitution'],
        'launch_ros': [],
        'launch_ros.actions': ['LifecycleNode', 'Node'],
        'launch_ros.event_handlers': ['OnStateTransition'],
        'launch_ros.events': [],
        'launch_ros.events.lifecycle': ['ChangeState'],
        'launch_ros.substitutions': ['FindPackageShare'],
    }
    mods: dict[str, object] = {}
    for mod, classes in names.items():
        m = types.ModuleType(mod)
        for c in classes:
            setattr(m, c, type(c, (_Recorded,), {}))
        mods[mod] = m
    mods['launch.substitutions'].LaunchConfiguration = (  # type: ignore[attr-defined]
        _LaunchConfiguration
    )
    mods['launch.events'].matches_action = (  # type: ignore[attr-defined]
        lambda action: ('matches', action)
    )
    return mods


@pytest.mark.parametrize(
    'lifecycle, autostart', [('false', 'true'), ('true', 'true'), ('true', 'false')]
)
def test_the_launch_logic_with_stand_ins_for_launch_ros(
    workspace, monkeypatch, lifecycle, autostart
):
    """
    What the launch file builds for each choice, with recording stand-ins for the launch classes.

    The real ones are not installable; their Jazzy signatures were read from source.
    """
    from lifecycle_msgs.msg import Transition

    for name, mod in _stub_modules().items():
        monkeypatch.setitem(sys.modules, name, mod)
    path = workspace / 'install' / PACKAGE / 'share' / PACKAGE / 'launch' / 'advisor.launch.py'
    scope: dict = {'__name__': 'advisor_launch'}
    exec(compile(path.read_text(), str(path), 'exec'), scope)
    description = scope['generate_launch_description']()
    entities = description.args[0]
    declared = {
        e.kwargs.get('name', e.args[0] if e.args else None)
        for e in entities
        if type(e).__name__ == 'DeclareLaunchArgument'
    }
    assert declared == {
        'namespace',
        'params_file',
        'use_sim_time',
        'log_dir',
        'lifecycle',
        'autostart',
    }
    opaque = next(e for e in entities if type(e).__name__ == 'OpaqueFunction')
    context = {
        'namespace': '/sat1',
        'params_file': '/p.yaml',
        'use_sim_time': 'true',
        'log_dir': '/data/logs',
        'lifecycle': lifecycle,
        'autostart': autostart,
    }
    actions = opaque.kwargs['function'](context)
    node = actions[0]
    assert type(node).__name__ == ('LifecycleNode' if lifecycle == 'true' else 'Node')
    kw = node.kwargs
    assert (
        kw['package'] == PACKAGE
        and kw['name'] == 'equilibrium_advisor'
        and kw['namespace'] == 'sat1'
    )
    assert kw['executable'] == (
        'equilibrium_advisor_lifecycle' if lifecycle == 'true' else 'equilibrium_advisor'
    )
    assert kw['parameters'] == [
        '/p.yaml',
        {'use_sim_time': True},
        {'mcap.enabled': True, 'mcap.path': '/data/logs/sat1_advisor'},
    ]
    if lifecycle == 'true' and autostart == 'true':
        handler, configure = actions[1], actions[2]
        on = handler.args[0].kwargs
        assert on['target_lifecycle_node'] is node and on['goal_state'] == 'inactive'
        assert (
            on['entities'][0].kwargs['event'].kwargs['transition_id']
            == Transition.TRANSITION_ACTIVATE
        )
        assert configure.kwargs['event'].kwargs['transition_id'] == Transition.TRANSITION_CONFIGURE
        assert configure.kwargs['event'].kwargs['lifecycle_node_matcher'] == ('matches', node)
    else:
        assert len(actions) == 1
