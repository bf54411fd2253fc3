"""Compute many targets at once: the cache filled by a few processes before the book reads it.

The book executes its pages one after another, and most targets run in one process, so on
a machine with several cores a clean build leaves cores idle.  :func:`compute_all` computes
the targets that are not cached yet in ``jobs`` spawned processes, the longest first (the
expected time of a target is the compute time of its newest entry in the cache, of any
version of its code; targets never computed go first), and stores each result in the cache,
where the pages then find it.  The results are those of :func:`~uavtraj.reproduce.run`:
a target computes the same in a worker as in the page.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from typing import Callable, Sequence

from .._pool import LocalPool
from ._cache import _cache_paths, cache_dir
from ._registry import PROFILES, current_profile, get, run, targets
from ..errors import ScenarioError

__all__ = ["Computed", "compute_all", "expected_time"]


@dataclass(frozen=True)
class Computed:
    """One target of :func:`compute_all`.

    Attributes
    ----------
    target : str
    status : str
        The result's status, ``"cached"`` when it was in the cache already, or ``"failed"``.
    elapsed : float
        Compute time of the target [s] (0 when cached).
    error : str
        ``"Type: message"`` of the exception of a failed target, else empty.
    """

    target: str
    status: str
    elapsed: float = 0.0
    error: str = ""


def expected_time(target_id: str, profile: str) -> float:
    """Compute time [s] of the newest cache entry of ``target_id`` in ``profile`` (any code version); inf if none."""
    base = cache_dir() / "reproduce" / profile
    entries = sorted(base.glob(f"{target_id}-*.json"), key=lambda p: p.stat().st_mtime, reverse=True)
    for p in entries:
        if p.name[len(target_id) + 1:-5].isalnum():       # "<id>-<key>.json", not a longer id sharing the prefix
            try:
                return float(json.loads(p.read_text())["provenance"]["elapsed"])
            except (OSError, ValueError, KeyError, TypeError):
                continue
    return float("inf")


def _compute(item: tuple[str, str]) -> Computed:
    """Worker: compute one target into the cache (an exception becomes a ``"failed"`` record)."""
    target_id, profile = item
    t0 = time.perf_counter()
    try:
        res = run(target_id, profile)
    except Exception as e:  # noqa: BLE001 - reported, and the page that shows the target raises it again
        return Computed(target_id, "failed", time.perf_counter() - t0, f"{type(e).__name__}: {e}")
    return Computed(target_id, res.status, res.elapsed)


def compute_all(profile: str | None = None, *, jobs: int = 2, ids: Sequence[str] | None = None,
                echo: Callable[[Computed], None] | None = None) -> list[Computed]:
    """Compute every target (or ``ids``) that is not cached, ``jobs`` at a time, into the cache.

    Parameters
    ----------
    profile : {"quick", "full"}, optional
        Default :func:`~uavtraj.reproduce.current_profile`.
    jobs : int
        Processes (>= 1); 1 computes in this process.
    ids : sequence of str, optional
        Target ids (default: every registered target).
    echo : callable, optional
        Called with each :class:`Computed` as it finishes.

    Returns
    -------
    list of Computed
        In the order the targets finished (cached ones first).

    Raises
    ------
    ScenarioError
        An unknown profile or ``jobs < 1``; :class:`~uavtraj.errors.TargetError` for an unknown id.
    """
    prof = profile or current_profile()
    if prof not in PROFILES:
        raise ScenarioError(f"must be one of {PROFILES}, got {prof!r}", "profile")
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ScenarioError(f"must be a positive integer, got {jobs!r}", "jobs")
    wanted = [get(t).id for t in ids] if ids is not None else [t.id for t in targets()]
    done: list[Computed] = []
    todo: list[str] = []
    for tid in wanted:
        if _cache_paths(tid, prof)[0].exists():
            done.append(Computed(tid, "cached"))
        else:
            todo.append(tid)
    for c in done:
        if echo is not None:
            echo(c)
    todo.sort(key=lambda t: -expected_time(t, prof))      # longest first; never computed (inf) before all
    items = [(t, prof) for t in todo]
    if jobs == 1 or len(items) <= 1:
        for it in items:
            c = _compute(it)
            done.append(c)
            if echo is not None:
                echo(c)
        return done
    pool = LocalPool(items, jobs, _compute)
    try:
        pool.start()
        for c in pool:
            done.append(c)
            if echo is not None:
                echo(c)
    finally:
        pool.close()
    return done
