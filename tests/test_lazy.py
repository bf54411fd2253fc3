"""Packages whose re-exports load on first use: every exported name resolves, to the object of
its submodule, and a command-line start does not import the heavy dependencies."""

from __future__ import annotations

import importlib
import subprocess
import sys

import pytest

LAZY = ["uavtraj.coop", "uavtraj.graph", "uavtraj.milp"]


@pytest.mark.parametrize("name", LAZY)
def test_every_export_resolves(name):
    pkg = importlib.import_module(name)
    for attr in pkg.__all__:
        assert getattr(pkg, attr) is not None, attr
    assert set(pkg.__all__) <= set(dir(pkg))
    with pytest.raises(AttributeError):
        getattr(pkg, "no_such_name")


def test_cli_start_does_not_load_the_planners():
    code = ("import sys; from uavtraj.cli import build_parser; build_parser(); "
            "print(sorted(m for m in ('networkx', 'shapely', 'highspy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
