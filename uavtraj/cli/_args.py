"""What every subcommand of ``uavtraj`` shares: the one-line usage error, numeric options with
their range, and the checks of output paths made before any work starts."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from .._atomic import check_destination, probe
from ..errors import ScenarioError

__all__ = ["Parser", "UsageError", "Num", "SEED", "ORIGIN", "writable", "output_dir"]


class UsageError(Exception):
    """Bad usage of the command line: reported by :func:`uavtraj.cli.main` as one line, exit status 2."""


class Parser(argparse.ArgumentParser):
    """argparse that reports bad usage in one line (exit 2) instead of usage + error."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(f"{self.prog}: {message} (see --help)")


class Num:
    """argparse ``type=`` of a numeric option with its range, checked before any work is done.

    Parameters
    ----------
    kind : {int, float}
    lo, hi : float
        The range; ``None`` for no bound on that side (the limits of a size option are
        never ``None``).  ``float`` values must be finite.
    lo_open, hi_open : bool
        Exclude the end points.
    unit : str
        Shown in ``--help`` and in the message, e.g. ``"[km]"``.

    >>> Num(int, 1, 200)("12"), Num(float, 0, 1, lo_open=True).describe()
    (12, 'a number in (0, 1]')
    """

    def __init__(self, kind: type, lo: float | None, hi: float | None, *, lo_open: bool = False,
                 hi_open: bool = False, unit: str = ""):
        if kind not in (int, float):
            raise TypeError(f"kind must be int or float, got {kind!r}")
        self.kind, self.lo, self.hi, self.lo_open, self.hi_open, self.unit = kind, lo, hi, lo_open, hi_open, unit
        self.__name__ = "integer" if kind is int else "number"

    def describe(self) -> str:
        """The range in words and interval notation, e.g. ``"an integer in [1, 200]"``."""
        what = "an integer" if self.kind is int else "a number"
        lo = "-inf" if self.lo is None else f"{self.lo:g}"
        hi = "inf" if self.hi is None else f"{self.hi:g}"
        rng = f"{'(' if self.lo_open or self.lo is None else '['}{lo}, {hi}{')' if self.hi_open or self.hi is None else ']'}"
        return f"{what} in {rng}" + (f" {self.unit}" if self.unit else "")

    def contains(self, v: float) -> bool:
        """Whether ``v`` lies in the range."""
        if not math.isfinite(v):
            return False
        if self.lo is not None and (v < self.lo or (self.lo_open and v == self.lo)):
            return False
        return not (self.hi is not None and (v > self.hi or (self.hi_open and v == self.hi)))

    def __call__(self, text: str) -> int | float:
        try:
            v: int | float = int(text) if self.kind is int else float(text)
        except (ValueError, OverflowError):
            raise argparse.ArgumentTypeError(f"expected {self.describe()}, got {text!r}") from None
        if not self.contains(v):
            raise argparse.ArgumentTypeError(f"expected {self.describe()}, got {text!r}")
        return v

    def __repr__(self) -> str:
        return f"Num({self.describe()})"


#: Seeds of the random generators (numpy's default_rng takes any non-negative integer).
SEED = Num(int, 0, 2**32 - 1)


def ORIGIN(text: str):
    """argparse ``type=`` of ``--origin LAT,LON[,ALT_M]`` [deg, deg, m AMSL] -> :class:`~uavtraj.geodesy.Origin`.

    >>> ORIGIN("52.62,-1.12,120").alt
    120.0
    """
    from ..geodesy import parse_origin

    try:
        return parse_origin(text)
    except ScenarioError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


ORIGIN.__name__ = "origin"


def output_dir(path: str) -> Path:
    """Create directory ``path`` (and parents) for output files; ScenarioError when it cannot be."""
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise ScenarioError("not a directory", str(out))
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ScenarioError(f"cannot create output directory: {e.strerror}", str(out)) from None
    return out


def writable(path: str, suffixes: tuple[str, ...]) -> Path:
    """Output file ``path``, checked before any work: its suffix, its directory, and that it is not a
    device, a directory or a FIFO (:func:`uavtraj._atomic.check_destination`)."""
    p = Path(path)
    if p.suffix.lower() not in suffixes:
        raise ScenarioError(f"unsupported file type {p.suffix or '(none)'!r}; use one of {', '.join(suffixes)}", path)
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.exists():
        raise ScenarioError("directory does not exist", str(parent))
    if not parent.is_dir():
        raise ScenarioError("not a directory", str(parent))
    check_destination(p)
    probe(p)
    return p
