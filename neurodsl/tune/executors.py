"""Executors: one interface, ``map(fn, args) -> list`` (results in the order of ``args``;
``on_done(i)`` is called as each task finishes, for progress bars).

* :class:`SerialExecutor` — in this process (``--workers 1``; tests).
* :class:`ProcessExecutor` — a local pool of ``workers`` processes (``spawn`` by default), kept
  alive for the whole run so each worker compiles its model once (see :mod:`.evaluate`).
* :class:`DaskExecutor` — a ``dask.distributed`` cluster (``--scheduler tcp://host:8786``); each
  Dask worker process keeps its own compiled model in the same module-level cache.

:func:`make_executor` picks one from ``workers`` / ``scheduler``.
"""

from __future__ import annotations

import os
from typing import Any, Callable, Sequence

__all__ = ["Executor", "SerialExecutor", "ProcessExecutor", "DaskExecutor", "make_executor"]


class Executor:
    workers: int = 1
    description: str = "executor"

    def map(self, fn: Callable, args: Sequence[tuple], on_done: Callable[[int], None] | None = None) -> list:  # pragma: no cover
        raise NotImplementedError

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class SerialExecutor(Executor):
    description = "in-process (1 worker)"

    def map(self, fn, args, on_done=None):
        out = []
        for i, a in enumerate(args):
            out.append(fn(*a))
            if on_done is not None:
                on_done(i)
        return out


class ProcessExecutor(Executor):
    def __init__(self, workers: int | None = None, start_method: str = "spawn"):
        import concurrent.futures as cf
        import multiprocessing as mp

        self.workers = int(workers or os.cpu_count() or 1)
        self._pool = cf.ProcessPoolExecutor(max_workers=self.workers, mp_context=mp.get_context(start_method))
        self.description = f"local process pool ({self.workers} workers, {start_method})"

    def map(self, fn, args, on_done=None):
        import concurrent.futures as cf

        futs = [self._pool.submit(fn, *a) for a in args]
        if on_done is not None:
            index = {f: i for i, f in enumerate(futs)}
            for f in cf.as_completed(futs):
                on_done(index[f])
        return [f.result() for f in futs]

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


class DaskExecutor(Executor):
    """Run on a ``dask.distributed`` scheduler (an address, or an existing ``Client``)."""

    def __init__(self, scheduler: Any):
        from distributed import Client

        if isinstance(scheduler, Client):
            self.client, self._own = scheduler, False
        else:
            self.client, self._own = Client(scheduler, set_as_default=False), True
        info = self.client.scheduler_info()
        self.workers = max(1, sum(int(w.get("nthreads", 1)) for w in info.get("workers", {}).values()))
        self.description = f"dask scheduler {self.client.scheduler.address} ({self.workers} worker threads)"

    def map(self, fn, args, on_done=None):
        from distributed import as_completed

        futs = [self.client.submit(fn, *a, pure=False) for a in args]
        if on_done is not None:
            index = {f.key: i for i, f in enumerate(futs)}
            for f in as_completed(futs):
                on_done(index[f.key])
        return self.client.gather(futs)

    def close(self) -> None:
        if self._own:
            self.client.close()


def make_executor(workers: int | None = None, scheduler: Any = None) -> Executor:
    if scheduler is not None:
        return DaskExecutor(scheduler)
    n = int(workers or os.cpu_count() or 1)
    return SerialExecutor() if n <= 1 else ProcessExecutor(n)
