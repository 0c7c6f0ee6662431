"""The models a worker process builds once and reuses: one cache for the tuner's and the
experiments' workers.

Compiling a network or building a closed loop takes seconds, a run should not: a worker keeps what
it built under a key (the tuner's evaluation job, an experiment's network spec) and hands it out
again.  :data:`WORKER_MODELS` is the process's cache; it keeps the :attr:`~WorkerCache.size` most
recently used models and drops the others (their kernels stay cached on disk).
"""

from __future__ import annotations

from collections import OrderedDict
from typing import Any, Callable, Hashable

__all__ = ["WorkerCache", "WORKER_MODELS"]


class WorkerCache:
    """Models by key, the least recently used dropped beyond ``size``."""

    def __init__(self, size: int = 6):
        self.size = int(size)
        self._items: OrderedDict[Hashable, Any] = OrderedDict()

    def get(self, key: Hashable, build: Callable[[], Any]) -> Any:
        """The model under ``key``; ``build()`` makes it the first time (an error is not kept)."""
        if key in self._items:
            self._items.move_to_end(key)
            return self._items[key]
        model = build()
        self._items[key] = model
        while len(self._items) > self.size:
            self._items.popitem(last=False)
        return model

    def clear(self) -> None:
        self._items.clear()

    def __contains__(self, key: Hashable) -> bool:
        return key in self._items

    def __len__(self) -> int:
        return len(self._items)


#: this process's models (a worker's: the tuner's closed loops and networks, the experiments' networks)
WORKER_MODELS = WorkerCache()
