"""CONTRIBUTING.md keeps up with the code: its package map names every module of ``uavtraj``."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def mapped_modules(text: str) -> set[str]:
    """Paths named in the first column of the package map; a bare ``name.py`` is in the row's directory."""
    out: set[str] = set()
    for line in text.splitlines():
        if not line.startswith("| `uavtraj/"):
            continue
        first = line.split("|")[1]
        names = re.findall(r"`([^`]+)`", first)
        base = names[0].rpartition("/")[0]
        out.update(n if "/" in n else f"{base}/{n}" for n in names)
    return out


def test_the_package_map_names_every_module():
    mapped = mapped_modules((ROOT / "CONTRIBUTING.md").read_text(encoding="utf-8"))
    modules = {p.relative_to(ROOT).as_posix() for p in (ROOT / "uavtraj").rglob("*.py")}
    assert modules - mapped == set(), "modules missing from the package map of CONTRIBUTING.md"
    assert mapped - modules == set(), "the package map of CONTRIBUTING.md names modules that do not exist"


def test_the_map_reader_resolves_a_row_of_siblings():
    row = "| `uavtraj/cli/scenario.py`, `ocp.py` | one module per subcommand |"
    assert mapped_modules(row) == {"uavtraj/cli/scenario.py", "uavtraj/cli/ocp.py"}
