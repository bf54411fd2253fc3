"""Re-exports imported on first use, so that ``uavtraj --help`` or a bad option does not load
NetworkX, Shapely, SciPy and HiGHS.

A package lists its re-exports in an ``if TYPE_CHECKING:`` block of relative imports
(readers, type checkers and the registry's import graph see them as ordinary imports) and
ends with ``__getattr__, __dir__ = lazy_exports(__name__, __file__)``::

    from typing import TYPE_CHECKING

    if TYPE_CHECKING:
        from .voronoi import bounded_voronoi

    __getattr__, __dir__ = lazy_exports(__name__, __file__)
"""

from __future__ import annotations

import ast
import importlib
import sys
from pathlib import Path
from typing import Any, Callable

__all__ = ["lazy_exports"]


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def lazy_exports(package: str, init_file: str) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` of ``package``, from the relative imports under its
    ``if TYPE_CHECKING:`` block in ``init_file``."""
    tree = ast.parse(Path(init_file).read_text(encoding="utf-8"))
    where: dict[str, str] = {}
    for node in tree.body:
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            for st in node.body:
                if isinstance(st, ast.ImportFrom) and st.level == 1 and st.module:
                    for a in st.names:
                        where[a.asname or a.name] = st.module

    def __getattr__(name: str) -> Any:
        mod = where.get(name)
        if mod is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{mod}"), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(where))

    return __getattr__, __dir__
