"""One executor interface for every batch of simulations (campaign, review, report, tune).

``open_executor(None)`` is a local process pool on all cores, with nothing to start;
``open_executor("tcp://HOST:8786")`` sends the same jobs to a running Dask distributed
scheduler. ``map`` always yields results in the order of its inputs, so a batch gives the
same answer on either executor: the jobs are seeded and the simulator is deterministic.
"""

from __future__ import annotations

import ctypes
import itertools
import os
import signal
import sys
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor
from types import TracebackType
from typing import Any, Protocol, Self, TypeVar

from wallspec.spec.errors import Refusal

T = TypeVar("T")
R = TypeVar("R")

DASK_SCHEMES = ("tcp://", "tls://")


class Executor(Protocol):
    """Runs a picklable function over many inputs; results in input order."""

    @property
    def description(self) -> str: ...
    def map(self, fn: Callable[[T], R], items: Iterable[T]) -> Iterator[R]: ...
    def close(self) -> None: ...


class _Closing:
    def __enter__(self) -> Self:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close(wait=exc is None)  # an interrupt or error: drop the queued jobs rather than wait

    def close(self, wait: bool = True) -> None:
        raise NotImplementedError


PR_SET_PDEATHSIG = 1  # prctl(2): a signal for this process when its parent dies


def _start_worker() -> None:
    """Workers leave Ctrl-C to the parent, which stops the batch and reports it once; and they
    end with it, even when it is killed with SIGKILL and cannot stop them (Linux)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
        if os.getppid() == 1:  # the parent died before the call: nobody is left to signal us
            os._exit(1)


class LocalExecutor(_Closing):
    """A process pool on this machine (all cores unless ``workers`` is given)."""

    def __init__(self, workers: int | None = None) -> None:
        self.workers = workers or os.cpu_count() or 1
        self._pool: ProcessPoolExecutor | None = None

    @property
    def description(self) -> str:
        return f"local, {self.workers} processes"

    def map(self, fn: Callable[[T], R], items: Iterable[T]) -> Iterator[R]:
        """Results in input order, with a few jobs per worker in flight: a huge batch is not
        queued whole (which takes seconds, and a Ctrl-C meanwhile could not stop it)."""
        if self._pool is None:  # started on first use: a fully reused batch starts nothing
            self._pool = ProcessPoolExecutor(max_workers=self.workers, initializer=_start_worker)
        return self._windowed(self._pool, fn, iter(items))

    def _windowed(self, pool: ProcessPoolExecutor, fn: Callable[[T], R], items: Iterator[T]) -> Iterator[R]:
        flight: deque[Future[R]] = deque(pool.submit(fn, item) for item in itertools.islice(items, 4 * self.workers))
        try:
            while flight:
                result = flight.popleft().result()
                for item in itertools.islice(items, 1):
                    flight.append(pool.submit(fn, item))
                yield result
        finally:
            for future in flight:
                future.cancel()

    def close(self, wait: bool = True) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=wait, cancel_futures=True)
            self._pool = None


class DaskExecutor(_Closing):
    """A client of a running Dask distributed scheduler; its workers run the jobs."""

    def __init__(self, address: str) -> None:
        from distributed import Client

        self.address = address
        self._client: Any = Client(address, timeout="20s", set_as_default=False)  # type: ignore[no-untyped-call]

    @property
    def description(self) -> str:
        workers = self._client.scheduler_info(n_workers=-1).get("workers", {})
        threads = sum(w.get("nthreads", 1) for w in workers.values())
        return f"dask {self.address}, {len(workers)} workers, {threads} threads"

    def map(self, fn: Callable[[T], R], items: Iterable[T]) -> Iterator[R]:
        futures = self._client.map(fn, list(items), pure=False)
        try:
            for future in futures:
                yield future.result()
        finally:
            self._client.cancel(futures)

    def close(self, wait: bool = True) -> None:
        self._client.close()


class ExecutorUnreachable(Refusal):
    """No Dask scheduler answers at the address given."""


def _scheduler(address: str | None) -> str | None:
    """None for the local pool, else a scheduler address; refuses anything else."""
    if address is None or address in ("", "local"):
        return None
    if address.startswith(DASK_SCHEMES) and ":" in address.split("://", 1)[1]:
        return address
    raise Refusal(
        f"--executor {address}: not an executor", "use 'local' or a Dask scheduler address such as tcp://HOST:8786"
    )


def open_executor(address: str | None = None, workers: int | None = None) -> LocalExecutor | DaskExecutor:
    """The executor for ``--executor``: local (default) or a Dask scheduler address. Commands
    open it and pass it down; nothing below them reads an address.

    Raises Refusal for a malformed address and ExecutorUnreachable when no scheduler answers.
    """
    where = _scheduler(address)
    if where is None:
        return LocalExecutor(workers)
    try:
        return DaskExecutor(where)
    except (OSError, TimeoutError) as e:
        raise ExecutorUnreachable(
            f"--executor {where}: no Dask scheduler answers ({e})", "start one with `dask scheduler`"
        ) from e
