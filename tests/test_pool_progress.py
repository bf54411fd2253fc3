"""The process-pool helper (results in input order, errors raised here) and the progress helper
(silent when not on a terminal or when ``UAVTRAJ_QUIET=1``; a bad value is an error)."""

from __future__ import annotations

import io
import operator

import pytest

from uavtraj._pool import pmap
from uavtraj._progress import progress, show_progress
from uavtraj.errors import ScenarioError


def _slow_square(x: int) -> int:
    import time

    time.sleep(0.05 * (3 - x % 4))  # later items finish first
    return x * x


def _fail_on_three(x: int) -> int:
    if x == 3:
        raise ValueError("three")
    return x


def test_pmap_keeps_the_input_order_on_two_workers():
    items = list(range(8))
    assert pmap(_slow_square, items, workers=2) == [x * x for x in items]


def test_pmap_runs_one_worker_or_one_item_here():
    assert pmap(operator.neg, [1, 2, 3], workers=1) == [-1, -2, -3]
    assert pmap(operator.neg, [4], workers=8) == [-4]
    assert pmap(operator.neg, [], workers=2) == []


def test_pmap_raises_the_error_of_a_worker():
    with pytest.raises(ValueError, match="three"):
        pmap(_fail_on_three, list(range(6)), workers=2)


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_show_progress_needs_a_terminal_and_no_quiet(monkeypatch):
    monkeypatch.setattr("sys.stderr", _Terminal())
    monkeypatch.setenv("UAVTRAJ_QUIET", "0")
    assert show_progress()
    monkeypatch.setenv("UAVTRAJ_QUIET", "1")
    assert not show_progress()
    monkeypatch.setattr("sys.stderr", io.StringIO())
    monkeypatch.setenv("UAVTRAJ_QUIET", "0")
    assert not show_progress()


def test_a_bad_quiet_value_is_an_error_naming_the_variable(monkeypatch):
    monkeypatch.setenv("UAVTRAJ_QUIET", "yes")
    with pytest.raises(ScenarioError, match="UAVTRAJ_QUIET"):
        show_progress()


def test_progress_draws_on_a_terminal_only_when_wanted(monkeypatch):
    term = _Terminal()
    monkeypatch.setattr("sys.stderr", term)
    monkeypatch.setenv("UAVTRAJ_QUIET", "1")
    with progress(3, "quiet") as bar:
        bar.update(3)
    assert term.getvalue() == ""
    monkeypatch.setenv("UAVTRAJ_QUIET", "0")
    with progress(3, "shown", file=term) as bar:
        bar.update(3)
    assert "shown" in term.getvalue()
    assert list(progress(iter("ab"), "items", enabled=False)) == ["a", "b"]
