"""Registry of thesis targets ("table-3.2", "fig-5.1", "ex-4.9", ...).

A target is a function ``f(profile) -> Result`` registered under the thesis' id.  Its
JSON form (``uavtraj reproduce ID --json``) is the public contract::

    {"target": ID, "title": ..., "rows": [...], "notes": [...], "status": ..., "cause": ...}

Every row holds our value under the thesis' own column name (``J_comp``) and the printed
value under the same name with ``_thesis`` appended (``J_comp_thesis``).  ``status`` says
what kind of result it is (:data:`STATUSES`):

* ``reproduced``: agrees with the printed values to their printed precision (for a
  figure without printed numbers: redrawn from the same equations and data);
* ``improved``: a better value of the thesis' own objective under the same constraints,
  with a certificate (our cost is lower and a second method or optimality check holds);
* ``erratum``: the thesis is wrong here, and a derivation verdict (named in the cause) or
  a computed certificate shows it;
* ``approximate``: agrees within a stated tolerance, for a stated reason (inputs the
  thesis does not print, a qualitative claim, ...);
* ``differs``: disagrees and we do not know why (yet); the target's book page carries an
  investigation paragraph.

Every status but ``reproduced`` carries ``cause``: one line saying why (computed numbers
welcome); ``reproduced`` has an empty one.  A target sets both when it builds its result,
``Result(..., status="improved", cause="...")``, or afterwards with
:meth:`Result.set_status`; :func:`check_status` is the rule, applied when a result is
built, returned by its target, written to JSON and read from the cache.

Results are cached on disk, keyed by the target id, the profile and a fingerprint of the
installed package's code and data, so a changed input always recomputes and an unchanged
one never does.  Each cache entry records its provenance (version, time, duration).
"""

from __future__ import annotations

import hashlib
import importlib
import io
import json
import os
import pkgutil
import platform
import time
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable, Iterable

import numpy as np

from .._atomic import atomic_write, jsonable
from ..errors import ScenarioError, TargetError

__all__ = [
    "Result",
    "Target",
    "register",
    "get",
    "targets",
    "run",
    "figure",
    "show",
    "status_rows",
    "catalogue_rows",
    "table",
    "same_to_printed",
    "decimals_of",
    "PROFILES",
    "STATUSES",
    "check_status",
    "is_timing",
    "current_profile",
    "cache_dir",
    "code_fingerprint",
    "target_fingerprint",
]

from .._env import PROFILES  # noqa: E402  (re-exported)
#: What kind of result a target is, best first (see the module docstring).
STATUSES = ("reproduced", "improved", "erratum", "approximate", "differs")
#: Longest cause accepted [characters]: one line on the status page.
CAUSE_MAX = 320
#: Columns that hold computation times [s] (or ratios of them): the only values of a row that may
#: change from run to run or machine to machine.  Every other column is a fact of the
#: computation: no wall-clock limit can change it (see :func:`is_timing`).
TIMING_COLUMNS = frozenset({"solve_time", "elapsed", "wall_time", "search_time", "peak_step_time", "speedup",
                            "total_time_median", "total_time_max", "time_s", "seconds"})
_TIMING_PREFIXES = ("compute_", "step_time_", "solve_time_", "time_per_")
_TIMING_PARTS = ("compute_time", "waypoint_time", "solve_time", "step_time")


def is_timing(column: str) -> bool:
    """Whether a row column holds a computation time (or a ratio of times), not a result.

    Parameters
    ----------
    column : str
        A row key; ``NAME_thesis`` is the printed value of ``NAME``, a timing when ``NAME`` is.

    Returns
    -------
    bool
    """
    name = column[: -len("_thesis")] if column.endswith("_thesis") else column
    return (name in TIMING_COLUMNS or name.startswith(_TIMING_PREFIXES)
            or any(part in name for part in _TIMING_PARTS))


def check_status(status: str, cause: str, notes: Iterable[str] = ()) -> None:
    """Raise ``ValueError`` unless ``status`` and ``cause`` form a valid pair.

    ``status`` must be one of :data:`STATUSES`; ``reproduced`` has no cause (an empty
    string); every other status has a non-empty one-line cause of at most
    :data:`CAUSE_MAX` characters and at least one note.  The cause of ``erratum`` names
    what shows the thesis wrong: a derivation ``verdict`` or a computed ``certificate``.
    """
    if status not in STATUSES:
        raise ValueError(f"status must be one of {STATUSES}, got {status!r}")
    if not isinstance(cause, str):
        raise ValueError(f"cause must be a string, got {type(cause).__name__}")
    if status == "reproduced":
        if cause:
            raise ValueError(f"status 'reproduced' takes no cause, got {cause!r}")
        return
    if not cause.strip():
        raise ValueError(f"status {status!r} needs a one-line cause saying why")
    if len(cause.splitlines()) > 1:
        raise ValueError(f"the cause must be one line, got {cause!r}")
    if len(cause) > CAUSE_MAX:
        raise ValueError(f"the cause must be at most {CAUSE_MAX} characters (one line on the status page), "
                         f"got {len(cause)}: {cause[:60]!r}...")
    if status == "erratum" and not any(w in cause.lower() for w in ("verdict", "certificate")):
        raise ValueError(f"an 'erratum' cause names the derivation verdict or the certificate that shows it, "
                         f"got {cause!r}")
    if not list(notes):
        raise ValueError(f"status {status!r} needs a note saying why")


@dataclass
class Result:
    """Outcome of one reproduction target.

    Attributes
    ----------
    target, title : str
    rows : list of dict
        Our values under the thesis' column names, printed values under ``NAME_thesis``.
    notes : list of str
        What was inferred, chosen or found different, in sentences.
    status : str
        One of :data:`STATUSES`.
    data : dict of ndarray
        Arrays the figures need (not part of the JSON contract).
    profile : str
    elapsed : float
        Compute time [s] of the run that produced the result (0 when unknown).
    cause : str
        One line saying why the status is not ``reproduced`` (empty for ``reproduced``);
        see :func:`check_status`.
    """

    target: str
    title: str
    rows: list[dict[str, Any]]
    notes: list[str] = field(default_factory=list)
    status: str = "reproduced"
    data: dict[str, Any] = field(default_factory=dict)
    profile: str = "full"
    elapsed: float = 0.0
    cause: str = ""

    def __post_init__(self) -> None:
        if self.cause is None:
            self.cause = ""
        self.check()

    def check(self) -> None:
        """Raise ``ValueError`` unless status and cause are valid (:func:`check_status`)."""
        try:
            check_status(self.status, self.cause, self.notes)
        except ValueError as e:
            raise ValueError(f"{self.target}: {e}") from None

    def set_status(self, status: str, cause: str | None = "") -> "Result":
        """Set ``status`` and ``cause`` together (checked; ``cause`` empty for ``reproduced``); returns self."""
        cause = "" if cause is None else cause
        try:
            check_status(status, cause, self.notes)
        except ValueError as e:
            raise ValueError(f"{self.target}: {e}") from None
        self.status, self.cause = status, cause
        return self

    def to_json(self) -> dict[str, Any]:
        """The public JSON object (keys: target, title, rows, notes, status, cause)."""
        self.check()
        return {
            "target": self.target,
            "title": self.title,
            "rows": [{k: _jsonable(v) for k, v in r.items()} for r in self.rows],
            "notes": list(self.notes),
            "status": self.status,
            "cause": self.cause,
        }

    def figures(self) -> list[tuple[str, Any]]:
        """``[(name, matplotlib Figure), ...]`` drawn by the target's figure adapters.

        ``name`` is the target id, numbered ``ID-1``, ``ID-2``, ... when the target has several.
        """
        figs = get(self.target).figures
        return [(f"{self.target}-{i + 1}" if len(figs) > 1 else self.target, fn(self)[0])
                for i, (_, fn) in enumerate(figs)]

    def figure(self, name: str, ax: Any = None, **kw: Any):
        """Draw the target's figure ``name`` (``"fig_4_9"``) from this result; see :func:`figure`."""
        return figure(self, name, ax, **kw)


_jsonable = jsonable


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
    """

    id: str
    title: str
    func: Callable[[str], Result]
    page: str
    figures: tuple[tuple[str, Callable[..., Any]], ...] = ()
    heavy: bool = False
    extra_figures: tuple[tuple[str, Callable[..., Any]], ...] = ()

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
             extra_figures: Any = ()) -> Callable[[Callable[[str], Result]], Callable[[str], Result]]:
    """Decorator registering ``func(profile) -> Result`` as target ``id``.

    ``figures`` and ``extra_figures`` are the target's figure adapters, a mapping
    ``{name: fn}`` or callables named by their ``__name__``; ``fn(result, ax=None, **kw)``
    returns ``(fig, ax)``.
    """

    def deco(func: Callable[[str], Result]) -> Callable[[str], Result]:
        if id in _REGISTRY and _REGISTRY[id].func.__qualname__ != func.__qualname__:
            raise ValueError(f"target {id!r} registered twice")
        _REGISTRY[id] = Target(id=id, title=title, func=func, page=page, figures=_named(figures), heavy=heavy,
                               extra_figures=_named(extra_figures))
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
    return named[name](result, ax, **kw)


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


def cache_dir() -> Path:
    """Result cache: ``$UAVTRAJ_CACHE`` or ``$XDG_CACHE_HOME/uavtraj`` (default ``~/.cache/uavtraj``)."""
    from .._env import cache_root

    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return cache_root(Path(base) / "uavtraj")


@lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """SHA-256 over the source and data files of the installed ``uavtraj`` and ``derivations`` packages.

    The book renders both (the Derivations and Errata pages are generated from the
    verdicts of ``derivations``), so a change in either re-runs its pages.
    """
    import derivations
    import uavtraj

    h = hashlib.sha256(uavtraj.__version__.encode())
    for pkg in (uavtraj, derivations):
        root = Path(pkg.__file__).parent
        for p in sorted(root.rglob("*")):
            if p.is_file() and p.suffix in {".py", ".csv", ".toml", ".json", ".txt"} and "__pycache__" not in p.parts:
                h.update(f"{pkg.__name__}/{p.relative_to(root)}".encode())
                h.update(p.read_bytes())
    return h.hexdigest()


#: Modules whose code cannot change a result: figures are drawn from cached data at display time
#: (``uavtraj.plotting`` imports nothing of the registry; the targets import it for their figure adapters).
_NOT_RESULT_CODE = ("uavtraj.plotting", "uavtraj.cli", "uavtraj.reproduce._catalogue")
#: Infrastructure hashed with its own code, whose imports are not followed.
_LEAVES = ("uavtraj.reproduce._registry",)


@lru_cache(maxsize=None)
def _imports_of(modname: str) -> frozenset[str]:
    """uavtraj modules imported by ``modname`` (parsed, not executed), submodules resolved."""
    import ast

    path = _module_file(modname)
    if path is None:
        return frozenset()
    tree = ast.parse(path.read_text(encoding="utf-8"))
    pkg = modname if path.name == "__init__.py" else modname.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")
                base = base[: len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            found.add(mod)
            found.update(f"{mod}.{a.name}" for a in node.names)
    return frozenset(m for m in found if _module_file(m) is not None)


def _module_file(modname: str) -> Path | None:
    """Source file of a ``uavtraj`` module (``None`` for names that are not modules)."""
    import uavtraj

    parts = modname.split(".")
    if parts[0] != "uavtraj":
        return None
    base = Path(uavtraj.__file__).parent.joinpath(*parts[1:])
    for cand in (base / "__init__.py", base.with_name(base.name + ".py")):
        if cand.is_file():
            return cand
    return None


def _dependencies(modname: str) -> list[str]:
    """The uavtraj modules a module's results depend on: its transitive imports.

    Parent packages (whose ``__init__`` runs first) count with their own code, but their
    re-exports are not followed — a package ``__init__`` that re-exports every planner
    would otherwise make every target depend on every planner.  Plotting, the CLI and the
    catalogue are left out: they cannot change a result.
    """
    seen: set[str] = set()
    parents: set[str] = set()
    todo = [modname]
    while todo:
        m = todo.pop()
        if m in seen or m.startswith(_NOT_RESULT_CODE):
            continue
        seen.add(m)
        parts = m.split(".")
        parents.update(".".join(parts[:i]) for i in range(1, len(parts)))
        if m not in _LEAVES:
            todo.extend(_imports_of(m))
    return sorted(seen | {p for p in parents if not p.startswith(_NOT_RESULT_CODE)})


@lru_cache(maxsize=None)
def target_fingerprint(target_id: str) -> str:
    """SHA-256 over the code a target's result depends on, and the package data.

    The code is the target's module and everything of ``uavtraj`` it imports,
    transitively (plotting and the CLI excluded: they cannot change a result), so an edit
    to one planner recomputes the targets that use it and no others.
    """
    import uavtraj

    h = hashlib.sha256(uavtraj.__version__.encode())
    for m in _dependencies(get(target_id).func.__module__):
        h.update(m.encode())
        h.update(_module_file(m).read_bytes())
    data = Path(uavtraj.__file__).parent / "data"
    for p in sorted(data.rglob("*")) if data.exists() else []:
        if p.is_file():
            h.update(str(p.relative_to(data)).encode())
            h.update(p.read_bytes())
    return h.hexdigest()


def _key(target_id: str, profile: str) -> str:
    return hashlib.sha256(f"{target_id}|{profile}|{target_fingerprint(target_id)}".encode()).hexdigest()[:20]


def _cache_paths(target_id: str, profile: str) -> tuple[Path, Path]:
    # ids contain dots ("fig-5.1"): build the names, never Path.with_suffix
    base = cache_dir() / "reproduce" / profile
    stem = f"{target_id}-{_key(target_id, profile)}"
    return base / f"{stem}.json", base / f"{stem}.npz"


def _load_cached(target_id: str, profile: str) -> Result | None:
    js, npz = _cache_paths(target_id, profile)
    if not js.exists():
        return None
    try:
        blob = json.loads(js.read_text())
        data: dict[str, Any] = {}
        want = blob["provenance"].get("npz_sha256")
        if want is not None:
            raw = npz.read_bytes()
            if hashlib.sha256(raw).hexdigest() != want:
                return None
            with np.load(io.BytesIO(raw), allow_pickle=False) as z:
                data = {k: z[k] for k in z.files}
        elif npz.exists():  # arrays of another writer or of an older format
            return None
        data.update(blob.get("data_json", {}))
        r = blob["result"]
        return Result(target=r["target"], title=r["title"], rows=r["rows"], notes=r["notes"], status=r["status"],
                      cause=r["cause"], data=data, profile=profile, elapsed=blob["provenance"].get("elapsed", 0.0))
    except Exception:  # noqa: BLE001 - a torn, damaged, foreign or older entry (no cause, BadZipFile, ...) is a miss
        return None


def _store(res: Result) -> None:
    js, npz = _cache_paths(res.target, res.profile)
    try:
        js.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ScenarioError(f"cannot create the result cache: {e.strerror} (set UAVTRAJ_CACHE to a writable "
                            "directory)", str(js.parent)) from None
    arrays = {k: np.asarray(v) for k, v in res.data.items() if isinstance(v, np.ndarray)}
    other = {k: _jsonable(v) for k, v in res.data.items() if not isinstance(v, np.ndarray)}
    import uavtraj

    prov = {
        "version": uavtraj.__version__,
        "fingerprint": target_fingerprint(res.target),
        "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        "elapsed": res.elapsed,
        "python": platform.python_version(),
        "numpy": np.__version__,
    }
    # Each file through a unique temporary name and os.replace: two processes storing the same key
    # (pytest-xdist, two book builds) each leave a whole file.  The .json goes last and holds the
    # hash of its arrays, so a reader that meets the .json of one writer and the .npz of another
    # treats the entry as a miss.
    if arrays:
        buf = io.BytesIO()
        np.savez_compressed(buf, **arrays)
        prov["npz_sha256"] = hashlib.sha256(buf.getvalue()).hexdigest()
        atomic_write(npz, buf.getvalue())
    atomic_write(js, json.dumps({"provenance": prov, "result": res.to_json(), "data_json": other}, indent=1))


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


# -- comparisons with printed values ----------------------------------------------------
def _last_place(printed: str) -> int:
    """Power of ten of the last printed digit (``"0.2731"`` -> -4, ``"1.1899e+013"`` -> 9)."""
    mant, _, exp = printed.strip().lower().partition("e")
    dec = len(mant.split(".")[1]) if "." in mant else 0
    return (int(exp) if exp else 0) - dec


def decimals_of(printed: str) -> int:
    """Number of decimals of a printed number (``"0.2731"`` -> 4, ``"1.2e-3"`` -> 4, ``"5e2"`` -> 0)."""
    return max(0, -_last_place(printed))


def same_to_printed(ours: float, printed: str) -> bool:
    """Whether ``ours`` rounds to the printed value at the printed precision.

    >>> same_to_printed(0.273149, "0.2731"), same_to_printed(0.27316, "0.2731")
    (True, False)
    """
    p = float(printed)
    # half a unit in the last printed place, plus floating-point slack
    return abs(ours - p) <= 0.5 * 10.0 ** _last_place(printed) * (1 + 1e-9) + 1e-15 * abs(p)


# -- book helpers ----------------------------------------------------------------------------
def status_rows(profile: str | None = None, *, compute: bool = True) -> list[dict[str, Any]]:
    """One row per target: id, title, status, cause, page, notes (their number), elapsed.

    Computes missing results (cached ones are read); with ``compute=False`` status and
    cause are empty.
    """
    out = []
    for t in targets():
        if compute:
            r = run(t.id, profile)
            status, cause, n_notes, elapsed = r.status, r.cause, len(r.notes), r.elapsed
        else:
            status, cause, n_notes, elapsed = "", "", 0, 0.0
        out.append({"target": t.id, "title": t.title, "status": status, "cause": cause, "page": t.page,
                    "notes": n_notes, "elapsed": elapsed})
    return out


def catalogue_rows(profile: str | None = None, *, compute: bool = True) -> list[dict[str, Any]]:
    """One row per numbered table/figure of thesis chapters 3-7 (see ``_catalogue``).

    Each row: ``id``, ``caption``, ``kind`` (results / illustrative / input), ``target``
    (the registered target that shows it, or ``None``), ``page``, ``anchor`` and
    ``status`` (the target's status, ``"not yet"`` for an unregistered results item,
    ``"illustrative"`` or ``"input"`` otherwise) and ``cause`` (the target's cause for a
    results item, else empty).
    """
    from ._catalogue import catalogue

    _load_all()
    statuses: dict[str, tuple[str, str]] = {}
    out = []
    for item in catalogue():
        cands = [item.id, *item.shown_by]
        tid = next((c for c in cands if c in _REGISTRY), None)
        if tid is not None and tid not in statuses:
            if compute:
                r = run(tid, profile)
                statuses[tid] = (r.status, r.cause)
            else:
                statuses[tid] = ("", "")
        if item.kind == "results":
            status, cause = statuses[tid] if tid else ("not yet", "")
        else:
            status, cause = item.kind, ""
        out.append({"id": item.id, "caption": item.caption, "kind": item.kind, "target": tid,
                     "page": _REGISTRY[tid].page if tid else None,
                     "anchor": f"target-{tid.replace('.', '-')}" if tid else None,
                     "status": status, "cause": cause, "used_by": item.used_by})
    return out


def _ordered_columns(rows: list[dict[str, Any]]) -> list[str]:
    """Every key of ``rows`` in order of appearance, ``NAME_thesis`` right after ``NAME``."""
    cols: list[str] = []
    for r in rows:
        for k in r:
            if k not in cols:
                cols.append(k)
    ordered: list[str] = []
    for c in cols:
        if c.endswith("_thesis") and c[: -len("_thesis")] in cols:
            continue
        ordered.append(c)
        if f"{c}_thesis" in cols:
            ordered.append(f"{c}_thesis")
    return ordered


def _cell(value: Any, spec: str | None) -> str:
    """One ``<td>``: numbers right-aligned (``class="num"``), missing and non-finite values as a dash."""
    import html
    import math

    num = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))
    if value is None or (num and not math.isfinite(float(value))):
        text = "&mdash;"
    elif spec is not None:
        text = html.escape(spec.format(value) if "{" in spec else format(value, spec))
    elif isinstance(value, (float, np.floating)):
        text = f"{float(value):.6g}"
    else:
        text = html.escape(str(value))
    return f'<td class="num">{text}</td>' if num else f"<td>{text}</td>"


def _table_html(rows: list[dict[str, Any]], cols: list[str] | None = None,
                fmt: dict[str, str] | None = None) -> str:
    cols = _ordered_columns(rows) if cols is None else list(cols)
    fmt = fmt or {}
    import html

    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in cols)
    body = "".join("<tr>" + "".join(_cell(r.get(c), fmt.get(c)) for c in cols) + "</tr>" for r in rows)
    return f'<table class="uavtraj-rows"><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'


def table(rows: Iterable[dict[str, Any]], cols: Iterable[str] | None = None, fmt: dict[str, str] | None = None):
    """A table of ``rows`` (dicts) for a notebook or a book page.

    Parameters
    ----------
    rows : iterable of dict
    cols : iterable of str, optional
        Columns in order (default: every key, ``NAME_thesis`` right after ``NAME``).
    fmt : dict, optional
        Per column, a format spec (``".2f"``) or a format string (``"{:.2f}"``); floats
        default to 6 significant digits.

    Returns
    -------
    IPython.display.HTML
        Numbers right-aligned; a missing value, None or a non-finite number is a dash.
    """
    from IPython.display import HTML

    return HTML(_table_html(list(rows), cols, fmt))


def show(target_id: str, profile: str | None = None, *, figures: bool = False, table: bool = True) -> Result:
    """Display a target in a notebook: status, rows (ours beside ``_thesis``), notes.

    Book pages draw the figures in their own cells (so they get captions and labels);
    ``figures=True`` also displays the target's figures here.
    """
    import html

    from IPython.display import HTML, display

    res = run(target_id, profile)
    parts = [f"<p><b>{html.escape(res.target)}</b> &mdash; {html.escape(res.title)} &mdash; "
             f"status: <b>{res.status}</b> (profile {res.profile})"
             + (f"<br>cause: {html.escape(res.cause)}" if res.cause else "") + "</p>"]
    if table and res.rows:
        parts.append(_table_html(res.rows))
    if res.notes:
        parts.append("<ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in res.notes) + "</ul>")
    display(HTML("\n".join(parts)))
    if figures:
        import matplotlib.pyplot as plt

        for _, fig in res.figures():
            display(fig)
            plt.close(fig)
    return res
