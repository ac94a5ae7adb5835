# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Start-up (issue 22).

``import sat_equilibria_ros.core`` (and the package root) loads none of the scale-out, plotting or
ROS stacks, nor numba (the compiled kernels load on first big batch); the root's public API still
resolves, lazily.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = (
    'dask',
    'distributed',
    'matplotlib',
    'pyarrow',
    'zarr',
    'rclpy',
    'numba',
    'mcap',
    'Basilisk',
)


def loaded_after(code: str) -> list[str]:
    probe = f'{code}; import sys, json; print(json.dumps(sorted(sys.modules)))'
    out = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize(
    'code',
    [
        'import sat_equilibria_ros.core',
        'import sat_equilibria_ros',
        'from sat_equilibria_ros.core.solve import solve; solve(0.1, 0, 0)',
        'from sat_equilibria_ros.core.uncertainty import run',
        'from sat_equilibria_ros.core.stability import assess_batch; '
        'from sat_equilibria_ros.core.regions import classify_batch; '
        'from sat_equilibria_ros.core.forecast import forecast',
    ],
)
def test_core_loads_no_heavy_stack(code):
    mods = loaded_after(code)
    assert not [m for m in mods if m.split('.')[0] in HEAVY]
    if code.startswith('import sat_equilibria_ros'):
        assert 'sat_equilibria_ros.advisor' not in mods


def test_the_root_api_resolves_lazily():
    import sat_equilibria_ros as pkg

    for name in pkg.__all__:
        assert getattr(pkg, name) is not None
    assert pkg.solve(0.1, 0.0, 0.0).count == 24
    assert set(pkg.__all__) <= set(dir(pkg))
    with pytest.raises(AttributeError):
        pkg.no_such_name  # noqa: B018
