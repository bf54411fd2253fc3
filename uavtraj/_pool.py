"""Spawned worker processes for the heavy computations (the study, the reproduction targets).

:class:`LocalPool` runs a function on each item in spawned processes that leave SIGINT to
the main process and are ended, not waited for, on an error or an interrupt;
:func:`pmap` maps over one and returns the results in input order.  The number of
workers of a reproduction target is :func:`uavtraj._env.workers` (``UAVTRAJ_WORKERS``).

>>> pmap(abs, [-2, 1, -3], workers=1)
[2, 1, 3]
"""

from __future__ import annotations

import os
import signal
import threading
import time
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from typing import Any, Callable, Iterator, Sequence

from ._progress import progress

__all__ = ["LocalPool", "pmap", "worker_init", "signals_blocked"]


def worker_init() -> None:
    """Initializer of the worker processes: SIGINT is the main process' business.

    The workers start with SIGINT and SIGTERM blocked (see :meth:`LocalPool.start`), so a
    Ctrl-C to the process group while they import is held; it is dropped here, and
    SIGTERM is unblocked with its default action (the worker ends quietly).  Progress
    bars in a worker lock within the worker only.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    os.environ["UAVTRAJ_QUIET"] = "1"  # the main process draws the one progress bar
    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})
    from tqdm import tqdm

    # A planner's tqdm bar would otherwise make a multiprocessing lock, which the resource
    # tracker reports as leaked when an interrupted run ends the worker.
    tqdm.set_lock(threading.RLock())


@contextmanager
def signals_blocked() -> Iterator[None]:
    """Block SIGINT and SIGTERM in this thread (inherited by the processes it starts)."""
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


class LocalPool:
    """Spawned worker processes (a ProcessPoolExecutor) running ``func`` on each item.

    ``start()`` submits every item; iterating yields the results as they finish; on an
    interrupt ``stop()`` ends the workers and returns the results finished but not yet
    taken; ``close()`` always (it waits for the workers when every item is done, and ends
    them otherwise).  The workers ignore SIGINT (see :func:`worker_init`).

    Parameters
    ----------
    items : list
        Picklable arguments of ``func``, one call each.
    n : int
        Worker processes (at most one per item).
    func : callable
        A module-level (picklable) function of one item.

    Attributes
    ----------
    futs : list of concurrent.futures.Future
        One per item, in the order of ``items``, once started.
    """

    def __init__(self, items: Sequence[Any], n: int, func: Callable[[Any], Any]):
        self.tasks = list(items)
        self.func = func
        self.n = min(n, len(self.tasks))
        self.ex: ProcessPoolExecutor | None = None
        self.futs: list[Future] = []
        self.taken: set[Future] = set()

    def start(self) -> None:
        """Start the workers and submit every item."""
        import multiprocessing as mp

        self.ex = ProcessPoolExecutor(max_workers=self.n, mp_context=mp.get_context("spawn"),
                                      initializer=worker_init)
        with signals_blocked():  # the workers are started by submit
            for t in self.tasks:
                self.futs.append(self.ex.submit(self.func, t))

    def __iter__(self) -> Iterator[Any]:
        for f in as_completed(self.futs):
            self.taken.add(f)
            if isinstance(f.exception(), BrokenProcessPool):
                time.sleep(0.5)  # a signal to the process group ended the workers: let its handler run here
            yield f.result()

    def stop(self) -> list[Any]:
        """End the workers; the results that finished but were not taken by iterating."""
        done = [f for f in self.futs if f not in self.taken and f.done() and not f.cancelled()
                and f.exception() is None]
        self._end()
        return [f.result() for f in done]

    def close(self) -> None:
        """Wait for the workers when every item is done; end them otherwise."""
        if self.ex is None:
            return
        if all(f.done() for f in self.futs):
            self.ex.shutdown(wait=True)
        else:  # an error or an interrupt: nothing more is wanted from the workers
            self._end()

    def _end(self) -> None:
        ex = self.ex
        if ex is None:
            return
        self.ex = None
        # the executor has no public way to end its workers before Python 3.14 (kill_workers)
        procs = list((ex._processes or {}).values())
        manager = ex._executor_manager_thread
        ex.shutdown(wait=False, cancel_futures=True)
        for p in procs:
            try:
                p.kill()
            except (OSError, ValueError):
                pass
        for p in procs:
            p.join(timeout=5)
        if manager is not None:
            manager.join(timeout=5)


def pmap(func: Callable[[Any], Any], items: Sequence[Any], workers: int, desc: str | None = None) -> list[Any]:
    """``[func(x) for x in items]`` on ``workers`` spawned processes, in the order of ``items``.

    One worker or one item runs in this process.  A progress bar (``desc``, default the
    function's name) counts the results taken in order.  An exception of ``func`` is
    raised here and ends the workers; so does an interrupt.

    Parameters
    ----------
    func : callable
        A module-level (picklable) function of one item.
    items : sequence
        Its arguments.
    workers : int
        Processes to use (at most one per item).
    desc : str, optional
        Label of the progress bar.

    Returns
    -------
    list
        ``func(item)`` for each item, in order.
    """
    items = list(items)
    label = func.__name__ if desc is None else desc
    if workers <= 1 or len(items) <= 1:
        out = []
        with progress(len(items), label) as bar:
            for it in items:
                out.append(func(it))
                bar.update(1)
        return out
    pool = LocalPool(items, workers, func)
    try:
        pool.start()
        with progress(len(items), label) as bar:
            out = []
            for f in pool.futs:
                out.append(f.result())
                bar.update(1)
    finally:
        pool.close()
    return out
