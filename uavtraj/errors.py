"""Typed errors of uavtraj.

Every error says what is wrong *and* what to change.  The CLI turns any
:class:`UavtrajError` into one line on stderr and exit status 2.
"""

from __future__ import annotations

__all__ = [
    "UavtrajError",
    "ScenarioError",
    "InfeasibleError",
    "NoSolutionError",
    "SolverError",
    "TargetError",
    "Interrupted",
]


class UavtrajError(Exception):
    """Base class of all errors raised deliberately by uavtraj."""


class ScenarioError(UavtrajError, ValueError):
    """Bad input: a scenario, a parameter or a file that cannot be used.

    Parameters
    ----------
    message : str
        What is wrong and what to change.
    field : str, optional
        Dotted path of the offending field, e.g. ``"threats[3].range"``.
        When given, it prefixes the message.
    """

    def __init__(self, message: str, field: str | None = None):
        self.field = field
        super().__init__(f"{field}: {message}" if field else message)


class InfeasibleError(UavtrajError):
    """The problem has no solution that meets its constraints (e.g. a length bound)."""


class NoSolutionError(UavtrajError):
    """The problem is well formed but has no minimiser (say which constraint is missing)."""


class SolverError(UavtrajError):
    """A numerical solver failed in a way that is not a property of the problem."""


class TargetError(UavtrajError, KeyError):
    """An unknown reproduction target id."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""



class Interrupted(UavtrajError):
    """A long run stopped by SIGINT or SIGTERM after saving what had finished.

    The CLI prints the message in one line and exits with status 130.

    Parameters
    ----------
    message : str
        What was saved and how to resume, e.g.
        ``"interrupted: 7 of 15 records saved; rerun the same command to resume"``.
    saved, total : int
        Results kept and results asked for.
    """

    def __init__(self, message: str, saved: int = 0, total: int = 0):
        self.saved = saved
        self.total = total
        super().__init__(message)
