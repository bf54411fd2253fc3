"""The result cache: entries keyed by target, profile and a fingerprint of the code a target imports.

A target's fingerprint hashes its module and every ``uavtraj`` module it imports,
transitively (plotting, the CLI, the catalogue and the display helpers excluded: they
cannot change a result), so an edit to one planner recomputes the targets that use it and
no others.  Each entry is a ``.json`` (rows, notes, status, provenance) and, when the result
has arrays, an ``.npz`` whose hash the ``.json`` records; both are written through a
temporary file and ``os.replace``, so concurrent writers each leave a whole entry.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import platform
import time
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from .._atomic import atomic_write
from ..errors import ScenarioError
from ._result import Result, _jsonable

__all__ = ["cache_dir", "code_fingerprint", "target_fingerprint"]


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
_NOT_RESULT_CODE = ("uavtraj.plotting", "uavtraj.cli", "uavtraj.reproduce._catalogue", "uavtraj.reproduce._display",
                    "uavtraj.reproduce._units")
#: The registry's infrastructure: hashed with its own code; of its imports only the other
#: infrastructure modules are followed (not the package ``__init__``'s re-exports of every chapter).
_LEAVES = ("uavtraj.reproduce._registry", "uavtraj.reproduce._result", "uavtraj.reproduce._cache")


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
        todo.extend(i for i in _imports_of(m) if m not in _LEAVES or i in _LEAVES)
    return sorted(seen | {p for p in parents if not p.startswith(_NOT_RESULT_CODE)})


@lru_cache(maxsize=None)
def target_fingerprint(target_id: str) -> str:
    """SHA-256 over the code a target's result depends on, and the package data.

    The code is the target's module and everything of ``uavtraj`` it imports,
    transitively (plotting and the CLI excluded: they cannot change a result), so an edit
    to one planner recomputes the targets that use it and no others.
    """
    import uavtraj

    from ._registry import get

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
