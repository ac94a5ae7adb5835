# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The rule of ament_copyright (not on PyPI).

Every source file carries a copyright and license notice — here the SPDX form of the Apache-2.0
license that package.xml and LICENSE declare.
"""

from __future__ import annotations

from pathlib import Path
import subprocess

from .lint_paths import lint_paths

ROOT = Path(__file__).resolve().parents[1]
NOTICE = ('# Copyright ', '# SPDX-License-Identifier: Apache-2.0')


def _sources() -> list[Path]:
    out = subprocess.run(
        ['git', 'ls-files', '*.py', 'scripts/*', 'benchmarks/run', '.ci/run'],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    if out.returncode != 0:
        # (scripts/colcon-test's workspace, without git: the packages as installed, the tree's
        # Python files, and the scripts)
        found: set[Path] = set()
        for path in map(Path, lint_paths()):
            found.update(path.rglob('*.py') if path.is_dir() else [path])
        found.update(p for p in (ROOT / 'scripts').glob('*') if p.is_file())
        found.update(p for p in (ROOT / 'benchmarks' / 'run', ROOT / '.ci' / 'run') if p.is_file())
        return sorted(p for p in found if '__pycache__' not in p.parts)
    return [ROOT / n for n in out.stdout.split() if (ROOT / n).is_file()]


def test_every_source_file_has_a_copyright_and_license_notice():
    missing = []
    for p in _sources():
        head = p.read_text(encoding='utf-8').splitlines()[:4]
        if not (any(line.startswith(NOTICE[0]) for line in head) and NOTICE[1] in head):
            missing.append(str(p))
    assert not missing, f'{len(missing)} files without the notice, e.g. {missing[:10]}'
    assert (ROOT / 'LICENSE').read_text(encoding='utf-8').lstrip().startswith('Apache License')
