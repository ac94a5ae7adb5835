# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Where batch work runs.

Dask's local threaded scheduler in this process (the default), a ``distributed.LocalCluster`` of K
worker processes, or an existing ``distributed`` scheduler given by its address (a cluster). Never
a home-made pool or protocol.

Every job here is a list of independent chunks whose results are combined in chunk order,
so the answer does not depend on where or in which order the chunks ran.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
import contextlib
from dataclasses import dataclass
import os
from pathlib import Path
from typing import Any

from ..errors import InputError

#: the schemes of ``distributed``'s comm backends that reach another process (not ``inproc``)
SCHEMES = ('tcp', 'tls', 'ws', 'wss', 'ucx')
#: resident memory of this process before any work (Python, numpy, dask), bytes (measured ≈ 110 MB)
CLIENT_BASE_BYTES = 200 * 2**20
#: resident memory of one idle LocalCluster worker process (nanny and worker), bytes (measured
#: ≈ 150 MB)
WORKER_BASE_BYTES = 200 * 2**20


@dataclass(frozen=True)
class Where:
    """
    ``workers`` = 0 and no ``scheduler``.

    This process (threads); ``workers`` = K: a LocalCluster of K single-threaded worker processes;
    ``scheduler``: that cluster's address (``tcp://host:8786``).
    """

    workers: int = 0
    scheduler: str | None = None

    def describe(self) -> str:
        if self.scheduler:
            return f'the Dask scheduler at {self.scheduler}'
        if self.workers:
            return f'a local Dask cluster of {self.workers} worker processes'
        return f"this process (Dask's threaded scheduler, {os.cpu_count() or 1} threads)"


#: the default: this process
IN_PROCESS = Where()


def threads() -> int:
    """
    Return the threads of Dask's threaded scheduler in this process, without importing dask.

    That is its ``CPU_COUNT``: the CPUs this process may run on.
    """
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def _quota(directory: Path, v2: bool) -> float | None:
    """Return the CPU quota of one cgroup directory (CPUs), or ``None`` if it sets none."""
    try:
        if v2:  # cpu.max: "quota period" or "max period"
            quota, period = (directory / 'cpu.max').read_text().split()
        else:
            quota = (directory / 'cpu.cfs_quota_us').read_text().strip()
            period = (directory / 'cpu.cfs_period_us').read_text().strip()
        if quota in ('max', '-1') or float(period) <= 0:
            return None
        return float(quota) / float(period)
    except (OSError, ValueError):
        return None


def cpus(
    cgroup: Path = Path('/proc/self/cgroup'), root: Path = Path('/sys/fs/cgroup')
) -> float:
    """
    Return the CPUs this process may use: its affinity, and its cgroup's CPU quota if any.

    The quota is the smallest of this process's cgroup and its ancestors' (``cgroup``: the
    process's cgroup file; cgroup v2, and v1's ``cpu`` controller wherever it is mounted under
    ``root``).
    """
    cpus: float = threads()  # the affinity
    try:
        lines = cgroup.read_text().splitlines()
    except OSError:
        return cpus
    for line in lines:
        _, controllers, where = line.split(':', 2) if line.count(':') >= 2 else ('', '', '')
        if controllers == '':
            v2, mounts = True, [root]
        elif 'cpu' in controllers.split(','):
            v2, mounts = False, [root / controllers, root / 'cpu', root / 'cpu,cpuacct']
        else:
            continue
        parts = [p for p in where.split('/') if p]
        for mount in mounts:
            for depth in range(len(parts), -1, -1):
                quota = _quota(mount.joinpath(*parts[:depth]), v2)
                if quota is not None:
                    cpus = min(cpus, quota)
    return cpus


def memory_bytes() -> int:
    """
    Return the memory this process may use, in bytes.

    That is the physical memory, or less if a cgroup (v2 or v1) limits it.
    """
    try:
        total = os.sysconf('SC_PHYS_PAGES') * os.sysconf('SC_PAGE_SIZE')
    except (AttributeError, OSError, ValueError):
        total = 8 * 2**30
    for limit in ('/sys/fs/cgroup/memory.max', '/sys/fs/cgroup/memory/memory.limit_in_bytes'):
        try:
            text = Path(limit).read_text().strip()
        except OSError:
            continue
        if text.isdigit() and 0 < int(text) < total:
            total = int(text)
    return int(total)


def memory_budget() -> int:
    """
    Return what one run may ask for.

    Half of ``memory_bytes`` (the other half for the system and whatever else runs; a run beyond it
    would swap or be killed, so it is refused instead).
    """
    return memory_bytes() // 2


def size_text(n: float) -> str:
    """Bytes in binary units, three significant digits (``1.5 GiB``)."""
    for unit in ('B', 'KiB', 'MiB', 'GiB', 'TiB', 'PiB'):
        if abs(n) < 1024 or unit == 'PiB':
            return f'{n:.0f} {unit}' if unit == 'B' else f'{n:.3g} {unit}'
        n /= 1024
    return f'{n:.3g} EiB'  # not reached


def check_memory(needed: float, what: str, budget: int | None = None) -> None:
    """
    Raise ``InputError`` if ``needed`` bytes exceed the budget (``memory_budget`` unless given).

    The error names ``what``, the estimate and the limit.
    """
    limit = memory_budget() if budget is None else budget
    if needed > limit:
        raise InputError(
            f'{what} needs about {size_text(needed)} of memory, more than the limit of '
            f"{size_text(limit)} (half of this machine's memory)"
        )


def run_threads(n_tasks: int, task_bytes: int, work_bytes: int, budget: int | None = None) -> int:
    """
    How many of ``n_tasks`` tasks this process runs at once.

    One per CPU (``threads``), fewer if that many (each ``work_bytes`` while it runs,
    ``task_bytes`` each in the client all along) would exceed the budget; at least one.
    """
    limit = memory_budget() if budget is None else budget
    fit = (limit - CLIENT_BASE_BYTES - n_tasks * task_bytes) // max(1, work_bytes)
    return int(max(1, min(threads(), n_tasks, fit)))


def check_run_memory(
    what: str,
    n_tasks: int,
    task_bytes: int,
    work_bytes: int,
    where: Where,
    budget: int | None = None,
) -> None:
    """
    ``InputError`` unless a run of ``n_tasks`` tasks fits the memory budget.

    This process holds every task (``task_bytes`` each: its graph entry, its result) and, unless a
    scheduler runs them elsewhere, the tasks in evaluation (``work_bytes`` each; one at least here
    — ``run_threads`` says how many —, one per worker process of a local cluster). On a scheduler's
    cluster each worker must hold one task at least.
    """
    client = CLIENT_BASE_BYTES + n_tasks * task_bytes
    if where.scheduler:
        check_memory(client, what, budget)
        check_memory(work_bytes, f'one task of {what} on a worker', budget)
    elif where.workers:
        check_memory(
            client + where.workers * (WORKER_BASE_BYTES + work_bytes),
            f'{what} on {where.workers} local worker processes',
            budget,
        )
    else:
        check_memory(client + work_bytes, what, budget)


def check_scheduler_address(address: str) -> str:
    """
    Check the address of a ``distributed`` scheduler before any connection is tried.

    The address is ``[scheme://]host:port`` (scheme ``tcp`` when omitted, as ``distributed``
    reads it; an IPv6 host in brackets); it is returned as given, and ``InputError`` says what is
    wrong with a bad one.
    """
    text = address.strip()
    scheme, sep, rest = text.partition('://')
    if not sep:
        scheme, rest = 'tcp', text
    bad = f'scheduler address {address!r}'
    if scheme not in SCHEMES:
        raise InputError(
            f'{bad}: the scheme must be one of {", ".join(SCHEMES)} (tcp://host:8786)'
        )
    if rest.startswith('['):
        host, close, tail = rest[1:].partition(']')
        if not close or not tail.startswith(':'):
            raise InputError(f'{bad}: an IPv6 host needs brackets and a port ([::1]:8786)')
        port = tail[1:]
    else:
        host, colon, port = rest.rpartition(':')
        if not colon:
            raise InputError(f'{bad}: no port (tcp://host:8786)')
        if ':' in host:
            raise InputError(f'{bad}: an IPv6 host needs brackets ([::1]:8786)')
    if not host or any(ch.isspace() or ch in '/?#@[]' for ch in host):
        raise InputError(f'{bad}: not a host name or address')
    if not (port.isascii() and port.isdigit() and 1 <= int(port) <= 65535):
        raise InputError(f'{bad}: the port must be a number in 1 … 65535')
    return text


@contextlib.contextmanager
def dask_client(where: Where) -> Iterator[Any]:
    """
    Yield a ``distributed.Client`` for ``where``, or None for this process.

    The client is closed afterwards.
    """
    if where.scheduler:
        from distributed import Client

        check_scheduler_address(where.scheduler)
        try:
            client = Client(where.scheduler)
        except OSError as err:  # (TimeoutError too) a scheduler that does not answer
            raise InputError(
                f'cannot reach the Dask scheduler at {where.scheduler}: {err}'
            ) from None
        try:
            yield client
        finally:
            client.close()
    elif where.workers > 0:
        from distributed import Client, LocalCluster

        # the dashboard on a free port (two clusters at once must not fight over 8787)
        with (
            _glibc_malloc_defaults(),
            LocalCluster(
                n_workers=where.workers,
                threads_per_worker=1,
                processes=True,
                dashboard_address=':0',
            ) as cluster,
            Client(cluster) as client,
        ):
            yield client
    else:
        yield None


def _glibc_malloc_defaults() -> Any:
    """
    Return a context whose LocalCluster workers keep glibc's own malloc thresholds.

    The worker processes of a LocalCluster started in this context keep them.  distributed's
    nannies set MALLOC_TRIM_THRESHOLD_=65536, which also pins the mmap threshold at 128 KiB:
    every temporary array of a batch kernel is then a fresh mmap (page faults), ≈ 30 % slower
    per chunk than in this process (measured on a 50³ atlas block).  Workers started by hand for
    a scheduler need the same in their Dask config.
    """
    import dask
    import distributed  # noqa: F401  (registers the distributed.* configuration)

    env = dict(dask.config.get('distributed.nanny.pre-spawn-environ', {}))
    env.pop('MALLOC_TRIM_THRESHOLD_', None)
    return dask.config.set({'distributed.nanny.pre-spawn-environ': env})


def run_chunks(
    fn: Callable[..., Any],
    chunks: Sequence[Any],
    where: Where = IN_PROCESS,
    *,
    progress: Callable[[int, int], None] | None = None,
    max_threads: int | None = None,
    **kwargs: Any,
) -> list[Any]:
    """
    ``[fn(chunk, **kwargs) for chunk in chunks]``, computed where asked; results in chunk order.

    ``progress(done, total)`` after each finished chunk.  ``max_threads``: at most that many chunks
    at once in this process (a memory bound; default one per CPU).
    """
    total = len(chunks)
    with dask_client(where) as client:
        if client is None:
            import dask
            from dask.diagnostics import Callback

            tasks = [dask.delayed(fn, pure=False)(chunk, **kwargs) for chunk in chunks]
            keys = {t.key for t in tasks}
            done = [0]

            def _posttask(key, result, dsk, state, worker_id):
                if key not in keys:
                    return
                done[0] += 1
                if progress is not None:
                    progress(done[0], total)

            with Callback(posttask=_posttask):
                return list(dask.compute(*tasks, scheduler='threads', num_workers=max_threads))
        from distributed import as_completed

        futures = client.map(fn, chunks, pure=False, **kwargs)
        index = {f.key: i for i, f in enumerate(futures)}
        results: list[Any] = [None] * total
        for n, (future, result) in enumerate(as_completed(futures, with_results=True), start=1):
            results[index[future.key]] = result
            if progress is not None:
                progress(n, total)
        return results
