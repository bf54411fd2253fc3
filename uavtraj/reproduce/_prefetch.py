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

__all__ = ["Computed", "compute_all", "expected_time", "schedule"]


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

    def mtime(p) -> float:
        try:
            return p.stat().st_mtime
        except OSError:                 # removed meanwhile (another build replacing its entry)
            return -1.0

    entries = sorted(base.glob(f"{target_id}-*.json"), key=mtime, reverse=True)
    for p in entries:
        if p.name[len(target_id) + 1:-5].isalnum():       # "<id>-<key>.json", not a longer id sharing the prefix
            try:
                return float(json.loads(p.read_text())["provenance"]["elapsed"])
            except (OSError, ValueError, KeyError, TypeError):
                continue
    return float("inf")


def schedule(ids: Sequence[str], profile: str) -> list[tuple[str, ...]]:
    """The batches of :func:`compute_all`: one per group (its targets in the given order) and one per
    other target, longest first by :func:`expected_time`; a batch with a target never computed
    comes first, and among those the ones with a :attr:`~uavtraj.reproduce.Target.heavy` target."""
    groups: dict[str, list[str]] = {}
    for t in ids:
        tgt = get(t)
        groups.setdefault(tgt.group or f"target {tgt.id}", []).append(tgt.id)
    batches = [tuple(g) for g in groups.values()]
    batches.sort(key=lambda b: (-sum(expected_time(t, profile) for t in b), not any(get(t).heavy for t in b)))
    return batches


def _compute_one(target_id: str, profile: str) -> Computed:
    t0 = time.perf_counter()
    try:
        res = run(target_id, profile)
    except Exception as e:  # noqa: BLE001 - reported, and the page that shows the target raises it again
        return Computed(target_id, "failed", time.perf_counter() - t0, f"{type(e).__name__}: {e}")
    return Computed(target_id, res.status, res.elapsed)


def _compute(item: tuple[tuple[str, ...], str]) -> list[Computed]:
    """Worker: compute a group of targets into the cache, one after another (an exception is a ``"failed"`` record)."""
    ids, profile = item
    return [_compute_one(t, profile) for t in ids]


def compute_all(profile: str | None = None, *, jobs: int = 2, ids: Sequence[str] | None = None,
                echo: Callable[[Computed], None] | None = None) -> list[Computed]:
    """Compute every target (or ``ids``) that is not cached, ``jobs`` at a time, into the cache.

    Targets of one :attr:`~uavtraj.reproduce.Target.group` go to one process, in thesis
    order; the groups and the other targets are taken longest first
    (:func:`expected_time`; never computed first).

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
    cached = [t for t in wanted if _cache_paths(t, prof)[0].exists()]
    done = [Computed(t, "cached") for t in cached]
    if echo is not None:
        for c in done:
            echo(c)
    items = [(batch, prof) for batch in schedule([t for t in wanted if t not in cached], prof)]
    out = (_compute(it) for it in items) if jobs == 1 or len(items) <= 1 else None
    pool = None if out is not None else LocalPool(items, jobs, _compute)
    try:
        if pool is not None:
            pool.start()
            out = iter(pool)
        for batch in out:
            for c in batch:
                done.append(c)
                if echo is not None:
                    echo(c)
    finally:
        if pool is not None:
            pool.close()
    return done
