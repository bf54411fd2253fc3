"""Registry of thesis targets ("table-3.2", "fig-5.1", "ex-4.9", ...).

A target is a function ``f(profile) -> Result`` registered under the thesis' id.  Its
JSON form (``uavtraj reproduce ID --json``) is the public contract::

    {"target": ID, "title": ..., "rows": [...], "notes": [...], "status": ..., "cause": ...}

Every row holds our value under the thesis' own column name (``J_comp``) and the printed
value under the same name with ``_thesis`` appended (``J_comp_thesis``).  ``status`` says
what kind of result it is, one of :data:`STATUSES` (``reproduced``, ``improved``,
``erratum``, ``approximate``, ``differs``, ``illustrative``, ``new``, ``input``); the rule of
each is written once, in :data:`uavtraj.reproduce.STATUS_RULES`, and applied by
:func:`uavtraj.reproduce.decide` to the facts of the item a target computes
(:data:`uavtraj.reproduce.FACTS`) and the evidence of its own rows.

Every status but ``reproduced`` carries ``cause``: one line saying why (computed numbers
welcome); ``reproduced`` has an empty one.  A target sets both when it builds its result,
with :meth:`Result.set_status` (``res.set_status(*rule_status(target_id, res))`` for a
target whose status follows the rule); :func:`check_status` checks the pair when a result
is built, returned by its target, written to JSON and read from the cache.

Results are cached on disk, keyed by the target id, the profile and a fingerprint of the
installed package's code and data, so a changed input always recomputes and an unchanged
one never does.  Each cache entry records its provenance (version, time, duration).
"""

from __future__ import annotations

import importlib
import pkgutil
import time
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Callable

from .._env import PROFILES
from ..errors import ScenarioError, TargetError
from ..plotting import tidy_legends
from ._cache import _load_cached, _store
from ._result import Result

__all__ = ["PROFILES", "Target", "current_profile", "figure", "get", "register", "run", "targets"]


@dataclass(frozen=True)
class Target:
    """A registered thesis target.

    Attributes
    ----------
    id : str
        Thesis id, ``"table-3.2"``, ``"fig-5.1"``, ``"ex-4.9"``, ...
    title : str
    func : callable
        ``func(profile: str) -> Result``.
    page : str
        Book page (file stem under ``book/``) where the target is shown.
    figures : tuple of (str, callable)
        Named figure adapters ``fn(result, ax=None, **kw) -> (fig, ax)``: each turns the
        target's result into the arguments of a :mod:`uavtraj.plotting` function and draws
        it; :meth:`Result.figures` draws these.
    extra_figures : tuple of (str, callable)
        More adapters (certificates, views beyond the thesis), drawn by name only
        (:func:`figure`).
    heavy : bool
        Minutes rather than seconds at full fidelity.
    group : str
        Targets of one non-empty group share a computation in memory (the study's records,
        the runs of a chapter): :func:`~uavtraj.reproduce.compute_all` computes them one
        after another in one process.
    """

    id: str
    title: str
    func: Callable[[str], Result]
    page: str
    figures: tuple[tuple[str, Callable[..., Any]], ...] = ()
    heavy: bool = False
    extra_figures: tuple[tuple[str, Callable[..., Any]], ...] = ()
    group: str = ""

    @property
    def chapter(self) -> int | None:
        """Thesis chapter of the target (from its id), or None."""
        tail = self.id.split("-", 1)[-1]
        head = tail.split(".")[0]
        return int(head) if head.isdigit() else None


_REGISTRY: dict[str, Target] = {}


def _named(figures: Any) -> tuple[tuple[str, Callable[..., Any]], ...]:
    """``(name, adapter)`` pairs of a mapping ``{name: adapter}`` or of adapters named by ``__name__``."""
    items = figures.items() if hasattr(figures, "items") else ((fn.__name__, fn) for fn in figures)
    return tuple((str(k), fn) for k, fn in items)


def register(id: str, title: str, *, page: str, figures: Any = (), heavy: bool = False,
             extra_figures: Any = (), group: str = "") -> Callable[[Callable[[str], Result]], Callable[[str], Result]]:
    """Decorator registering ``func(profile) -> Result`` as target ``id``.

    ``figures`` and ``extra_figures`` are the target's figure adapters, a mapping
    ``{name: fn}`` or callables named by their ``__name__``; ``fn(result, ax=None, **kw)``
    returns ``(fig, ax)``.  ``group`` names the targets that share a computation (see
    :class:`Target`).
    """

    def deco(func: Callable[[str], Result]) -> Callable[[str], Result]:
        if id in _REGISTRY and _REGISTRY[id].func.__qualname__ != func.__qualname__:
            raise ValueError(f"target {id!r} registered twice")
        _REGISTRY[id] = Target(id=id, title=title, func=func, page=page, figures=_named(figures), heavy=heavy,
                               extra_figures=_named(extra_figures), group=group)
        return func

    return deco


def figure(result: Result, name: str, ax: Any = None, **kw: Any):
    """Draw figure ``name`` of the target of ``result`` from that result.

    Parameters
    ----------
    result : Result
        A result of a registered target (computed or read from the cache).
    name : str
        The figure's name among the target's figures and extra figures (``"fig_4_9"``,
        ``"mesh_refinement"``).
    ax : matplotlib Axes, optional
        Axes to draw into (a pair of axes for the two-panel figures); default a new figure.
    **kw
        Passed to the figure (e.g. ``q1=`` of ``multistart_paths``).

    Returns
    -------
    (fig, ax)

    Raises
    ------
    TargetError
        When the target has no figure of that name (the message lists its figures).
    """
    tgt = get(result.target)
    named = dict(tgt.figures + tgt.extra_figures)
    if name not in named:
        raise TargetError(f"target {result.target!r} has no figure {name!r}; its figures: "
                          f"{', '.join(named) or 'none'}")
    fig, out = named[name](result, ax, **kw)
    if ax is None:          # a figure of its own: no legend over its data or labels
        tidy_legends(fig)
    return fig, out


@lru_cache(maxsize=1)
def _load_all() -> None:
    from uavtraj import reproduce as pkg

    for mod in pkgutil.iter_modules(pkg.__path__):
        if not mod.name.startswith("_"):
            importlib.import_module(f"{pkg.__name__}.{mod.name}")


def _sort_key(tid: str) -> tuple:
    kind, _, num = tid.partition("-")
    parts = tuple(int(p) if p.isdigit() else 10**6 for p in num.replace("-", ".").split("."))
    return (parts, kind, tid)


def targets() -> list[Target]:
    """All registered targets, in thesis order."""
    _load_all()
    return [_REGISTRY[k] for k in sorted(_REGISTRY, key=_sort_key)]


def get(target_id: str) -> Target:
    """The target registered as ``target_id``; :class:`TargetError` if unknown."""
    _load_all()
    try:
        return _REGISTRY[target_id]
    except KeyError:
        close = [t for t in _REGISTRY if target_id.split("-")[-1].split(".")[0] in t]
        hint = f"; similar: {', '.join(sorted(close)[:6])}" if close else ""
        raise TargetError(f"unknown target {target_id!r}{hint} (see `uavtraj reproduce --list`)") from None


def current_profile() -> str:
    """Profile from ``UAVTRAJ_PROFILE`` (``quick`` or ``full``; default ``full``)."""
    from .._env import profile

    return profile()


def run(target_id: str, profile: str | None = None, *, cache: bool = True, force: bool = False) -> Result:
    """Compute (or fetch from the cache) one target.

    Parameters
    ----------
    target_id : str
        Registered id, see :func:`targets`.
    profile : {"quick", "full"}, optional
        Fidelity; default :func:`current_profile`.
    cache : bool
        Read and write the on-disk cache.
    force : bool
        Recompute even when cached.
    """
    tgt = get(target_id)
    prof = profile or current_profile()
    if prof not in PROFILES:
        raise ScenarioError(f"must be one of {PROFILES}, got {prof!r}", "profile")
    if cache and not force:
        hit = _load_cached(target_id, prof)
        if hit is not None:
            return hit
    t0 = time.perf_counter()
    res = tgt.func(prof)
    res.elapsed = time.perf_counter() - t0
    res.profile = prof
    if res.target != target_id:
        raise ValueError(f"target function for {target_id!r} returned a result for {res.target!r}")
    res.check()  # a status changed after the result was built must still carry its cause
    if cache:
        _store(res)
    return res
