# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Reading a sequence of logs message by message, noting what is skipped.

Format only: this module knows nothing of the advisor; ``review.reading`` picks the advisor's
topics.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

from .bag import BagMessage, read_messages, ScanResult


@dataclass
class ReadProblems:
    """
    What reading a log met short of failing.

    Undecodable messages (skipped) and files that end without a footer or at damage (read up to
    there).
    """

    undecodable: list[str] = field(default_factory=list)
    incomplete: list[str] = field(default_factory=list)
    foreign: list[str] = field(default_factory=list)  # known topic names with other message types

    def warnings(self) -> list[str]:
        out = [f'{f} (run `sat-equilibria recover` for a finished copy)' for f in self.incomplete]
        if self.undecodable:
            out.append(
                f'{len(self.undecodable)} message(s) could not be decoded and were skipped; '
                f'first: {self.undecodable[0]}'
            )
        if self.foreign:
            out.append(
                f'{len(self.foreign)} message(s) on advisor topic names with another type, '
                f'ignored; first: {self.foreign[0]}'
            )
        return out


def read_logs(files: list[Path], problems: ReadProblems | None = None) -> Iterable[BagMessage]:
    """
    Every message of ``files`` in order.

    Undecodable ones skipped and damaged ends noted in ``problems``; a file that is not MCAP raises
    ``LogError``.
    """
    problems = problems if problems is not None else ReadProblems()
    for f in files:
        result = ScanResult()
        yield from read_messages(f, undecodable=problems.undecodable, scan_result=result)
        if not result.complete:
            problems.incomplete.append(f'{f}: incomplete, {result.reason}')
        if result.orphans:
            problems.undecodable.append(
                f'{f}: {result.orphans} message(s) without a channel record'
            )


__all__ = ['ReadProblems', 'read_logs']
