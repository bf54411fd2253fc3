"""What a target returns: :class:`Result`, its statuses and the rule that pairs a status with its cause.

See :mod:`uavtraj.reproduce._registry` for the JSON contract and :mod:`uavtraj.reproduce._rules` for
the rule that earns each status (:data:`~uavtraj.reproduce._rules.STATUS_RULES`).
:func:`is_timing` names the row columns that hold computation times, the only values of a
row that may differ from machine to machine.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable

from .._atomic import jsonable

__all__ = ["Result", "STATUSES", "CAUSE_MAX", "CAUSE_NAMES", "TIMING_COLUMNS", "check_status", "is_timing"]

#: What kind of result a target is: first the results compared with printed ones, best first, then
#: the kinds that have nothing printed to compare with (the rule of each: ``_rules.STATUS_RULES``).
STATUSES = ("reproduced", "improved", "erratum", "approximate", "differs", "illustrative", "new", "input")
#: What the cause of a status must name (any one of the words, in lower case): an erratum what
#: shows the thesis wrong, an illustrative result why it is a picture, a new one that nothing is
#: printed, an input where it is used.
CAUSE_NAMES = {"erratum": ("verdict", "certificate"), "illustrative": ("picture", "diagram"),
               "new": ("prints no",), "input": ("used",)}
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

    Parameters
    ----------
    status : str
        One of :data:`STATUSES`.
    cause : str
        Empty for ``reproduced``; for every other status a non-empty one-line cause of at
        most :data:`CAUSE_MAX` characters that names what :data:`CAUSE_NAMES` asks of its
        status: ``erratum`` what shows the thesis wrong (a derivation ``verdict`` or a
        computed ``certificate``), ``illustrative`` why it is a ``picture`` or a
        ``diagram``, ``new`` that the thesis ``prints no`` result, ``input`` where it is
        ``used``.
    notes : iterable of str
        At least one note for every status but ``reproduced``.

    Raises
    ------
    ValueError
        Naming what is wrong with the pair.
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
    names = CAUSE_NAMES.get(status, ())
    if names and not any(w in cause.lower() for w in names):
        what = {"erratum": "the derivation verdict or the certificate that shows it",
                "illustrative": "why it is a picture (or a diagram) only",
                "new": "that the thesis prints no result", "input": "where it is used"}[status]
        raise ValueError(f"an {status!r} cause names {what} (one of {', '.join(map(repr, names))}), got {cause!r}")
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
        from ._registry import figure, get

        figs = get(self.target).figures
        return [(f"{self.target}-{i + 1}" if len(figs) > 1 else self.target, figure(self, name)[0])
                for i, (name, _) in enumerate(figs)]

    def figure(self, name: str, ax: Any = None, **kw: Any):
        """Draw the target's figure ``name`` (``"fig_4_9"``) from this result; see :func:`figure`."""
        from ._registry import figure

        return figure(self, name, ax, **kw)


_jsonable = jsonable
