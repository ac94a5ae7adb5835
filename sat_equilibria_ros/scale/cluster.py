"""Where batch work runs: Dask's local threaded scheduler in this process (the default), a
``distributed.LocalCluster`` of K worker processes, or an existing ``distributed`` scheduler
given by its address (a cluster).  Never a home-made pool or protocol.

Every job here is a list of independent chunks whose results are combined in chunk order,
so the answer does not depend on where or in which order the chunks ran.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Where:
    """``workers`` = 0 and no ``scheduler``: this process (threads); ``workers`` = K: a
    LocalCluster of K single-threaded worker processes; ``scheduler``: that cluster's address
    (``tcp://host:8786``)."""

    workers: int = 0
    scheduler: str | None = None

    def describe(self) -> str:
        if self.scheduler:
            return f"the Dask scheduler at {self.scheduler}"
        if self.workers:
            return f"a local Dask cluster of {self.workers} worker processes"
        return f"this process (Dask's threaded scheduler, {os.cpu_count() or 1} threads)"


#: the default: this process
IN_PROCESS = Where()


@contextlib.contextmanager
def dask_client(where: Where) -> Iterator[Any]:
    """A ``distributed.Client`` for ``where`` (closed afterwards), or None for this process."""
    if where.scheduler:
        from distributed import Client

        client = Client(where.scheduler)
        try:
            yield client
        finally:
            client.close()
    elif where.workers > 0:
        from distributed import Client, LocalCluster

        # the dashboard on a free port (two clusters at once must not fight over 8787)
        with _glibc_malloc_defaults(), LocalCluster(n_workers=where.workers, threads_per_worker=1, processes=True,
                                                    dashboard_address=":0") as cluster, Client(cluster) as client:
            yield client
    else:
        yield None


def _glibc_malloc_defaults() -> Any:
    """Worker processes of a LocalCluster started in this context keep glibc's own malloc
    thresholds.  distributed's nannies set MALLOC_TRIM_THRESHOLD_=65536, which also pins the
    mmap threshold at 128 KiB: every temporary array of a batch kernel is then a fresh mmap
    (page faults), ≈ 30 % slower per chunk than in this process (measured on a 50³ atlas
    block).  Workers started by hand for a scheduler need the same in their Dask config."""
    import dask
    import distributed  # noqa: F401  (registers the distributed.* configuration)

    env = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}))
    env.pop("MALLOC_TRIM_THRESHOLD_", None)
    return dask.config.set({"distributed.nanny.pre-spawn-environ": env})


def run_chunks(fn: Callable[..., Any], chunks: Sequence[Any], where: Where = IN_PROCESS, *,
               progress: Callable[[int, int], None] | None = None, **kwargs: Any) -> list[Any]:
    """``[fn(chunk, **kwargs) for chunk in chunks]``, computed where asked; results in chunk
    order.  ``progress(done, total)`` after each finished chunk."""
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
                return list(dask.compute(*tasks, scheduler="threads"))
        from distributed import as_completed

        futures = client.map(fn, chunks, pure=False, **kwargs)
        index = {f.key: i for i, f in enumerate(futures)}
        results: list[Any] = [None] * total
        for n, (future, result) in enumerate(as_completed(futures, with_results=True), start=1):
            results[index[future.key]] = result
            if progress is not None:
                progress(n, total)
        return results
