"""The environment variables uavtraj reads, each validated in one place.

A bad value is a :class:`~uavtraj.errors.ScenarioError` naming the variable, never a
silent fall-back to the default.

=================== ============================== ==================================
variable            values                         default
=================== ============================== ==================================
``UAVTRAJ_QUIET``   ``0`` or ``1``                 ``0`` (progress bars on a terminal)
``UAVTRAJ_WORKERS`` integer in [1, 256]            ``2``
``UAVTRAJ_PROFILE`` ``quick`` or ``full``          ``full``
``UAVTRAJ_CACHE``   a directory (created if new)   ``$XDG_CACHE_HOME/uavtraj``
=================== ============================== ==================================
"""

from __future__ import annotations

import os
from pathlib import Path

from .errors import ScenarioError

__all__ = ["env_int", "quiet", "workers", "profile", "check", "WORKERS_RANGE", "PROFILES"]

#: Values of ``UAVTRAJ_PROFILE``.
PROFILES = ("quick", "full")

#: Range of ``UAVTRAJ_WORKERS``.
WORKERS_RANGE = (1, 256)


def env_int(name: str, default: int, lo: int, hi: int) -> int:
    """Integer environment variable ``name`` in [lo, hi]; ``default`` when unset or empty."""
    raw = os.environ.get(name, "").strip()
    if not raw:
        return default
    try:
        v = int(raw)
    except ValueError:
        raise ScenarioError(f"must be an integer in [{lo}, {hi}], got {raw!r}", name) from None
    if not lo <= v <= hi:
        raise ScenarioError(f"must be an integer in [{lo}, {hi}], got {v}", name)
    return v


def workers(default: int = 2) -> int:
    """Worker processes of the heavy reproduction targets (``UAVTRAJ_WORKERS``)."""
    return env_int("UAVTRAJ_WORKERS", default, *WORKERS_RANGE)


def quiet() -> bool:
    """Whether ``UAVTRAJ_QUIET`` asks for no progress bars (``1``; ``0`` or unset: bars on a terminal)."""
    raw = os.environ.get("UAVTRAJ_QUIET", "").strip()
    if raw not in ("", "0", "1"):
        raise ScenarioError(f"must be 0 or 1, got {raw!r}", "UAVTRAJ_QUIET")
    return raw == "1"


def profile() -> str:
    """Fidelity from ``UAVTRAJ_PROFILE`` (``quick`` or ``full``; default ``full``)."""
    prof = os.environ.get("UAVTRAJ_PROFILE", "full").strip() or "full"
    if prof not in PROFILES:
        raise ScenarioError(f"must be one of {PROFILES}, got {prof!r}", "UAVTRAJ_PROFILE")
    return prof


def check() -> None:
    """Validate the variables every command may read (the CLI calls this first)."""
    quiet()
    workers()
    profile()


def cache_root(default: Path) -> Path:
    """``UAVTRAJ_CACHE`` as a directory (``default`` when unset); ScenarioError when it names a file."""
    raw = os.environ.get("UAVTRAJ_CACHE", "")
    p = Path(raw) if raw.strip() else default
    if p.exists() and not p.is_dir():
        field = "UAVTRAJ_CACHE" if raw.strip() else str(p)
        raise ScenarioError(f"must be a directory, but {str(p)!r} is a file", field)
    return p
