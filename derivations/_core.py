"""Verdict records and their collection across the topic modules of ``derivations``.

A topic module (any module of this package whose name does not start with ``_``)
exposes ``check() -> list[Verdict]``.  :func:`all_verdicts` imports every topic module
and concatenates their verdicts; :func:`cached_verdicts` keeps them on disk, keyed by the
code they come from (the book's three pages that show them read one computation).
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import asdict, dataclass
from typing import Any

__all__ = ["Verdict", "STATUSES", "all_verdicts", "cached_verdicts", "topic_modules"]

#: ``confirmed``: the printed equation follows from its premises.
#: ``erratum``: it does not; ``derived`` holds the correct form.
#: ``transcription``: it does not as the text reads, but the fault is most likely the
#: conversion of the printed thesis to text (a lost or misread exponent), not the author's:
#: the text around it has the correct form, and the verdict's ``detail`` says where;
#: ``derived`` holds the correct form.
#: ``convention``: an unstated convention of the thesis, found and documented.
#: ``mismatch``: a check of ours failed (a defect in this project, never expected).
STATUSES = ("confirmed", "erratum", "transcription", "convention", "mismatch")


@dataclass(frozen=True)
class Verdict:
    """One checked equation.

    Attributes
    ----------
    equation : str
        Thesis number, e.g. ``"3.6.76"`` (or a label for conventions).
    status : str
        One of :data:`STATUSES`.
    detail : str
        What was checked and how; for errata the consequence (after ``Consequence:``), for a
        transcription also the evidence in the thesis' text (after ``Transcription:``).
    printed : str
        LaTeX of the printed form.
    derived : str
        LaTeX of the derived (correct) form.
    topic : str
        Module that produced the verdict.
    """

    equation: str
    status: str
    detail: str
    printed: str = ""
    derived: str = ""
    topic: str = ""

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES}, got {self.status!r}")

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


def topic_modules() -> list[Any]:
    """The topic modules of the package, imported, in name order."""
    import derivations as pkg

    mods = []
    for m in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda m: m.name):
        if not m.name.startswith("_"):
            mods.append(importlib.import_module(f"{pkg.__name__}.{m.name}"))
    return mods


def all_verdicts() -> list[Verdict]:
    """Verdicts of every topic module (``check()`` of each)."""
    out: list[Verdict] = []
    for mod in topic_modules():
        check = getattr(mod, "check", None)
        if check is None:
            continue
        for v in check():
            out.append(v if v.topic else Verdict(**{**v.to_json(), "topic": mod.__name__.split(".")[-1]}))
    return out


def cached_verdicts() -> list[Verdict]:
    """:func:`all_verdicts`, read from the result cache of :mod:`uavtraj.reproduce` when computed before.

    The entry is keyed by the SHA-256 of the source of ``derivations`` and ``uavtraj``
    (whose code some verdicts check) and the SymPy version, so any change to either
    recomputes; it is written through a temporary file and ``os.replace``.
    """
    import hashlib
    import json

    import sympy

    from uavtraj._atomic import atomic_write
    from uavtraj.reproduce._cache import cache_dir, code_fingerprint

    key = hashlib.sha256(f"{code_fingerprint()}|{sympy.__version__}".encode()).hexdigest()[:20]
    path = cache_dir() / "derivations" / f"verdicts-{key}.json"
    try:
        return [Verdict(**v) for v in json.loads(path.read_text(encoding="utf-8"))]
    except (OSError, ValueError, TypeError):   # no entry yet, or a damaged one: compute
        pass
    out = all_verdicts()
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(path, json.dumps([v.to_json() for v in out]))
    return out
