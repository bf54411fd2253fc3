"""The rule of each status, written once: what an item's own rows must show to earn it.

A status is decided by :func:`decide` from two things:

* the :class:`Facts` of the item (declared once, in :mod:`uavtraj.reproduce._facts`): what the
  thesis prints for it (numbers, a checkable claim, a picture only, a diagram, input data or
  nothing at all), on which inputs we compute it (the printed ones, ones inferred from the
  printed numbers, ones we chose, or other ones: another draw of random scenarios, another
  scenario), whether its values are computation times, and how its own rows are compared;
* the :class:`Evidence` those rows give, measured by the item's comparison (a :class:`Spec`:
  :class:`Columns`, :class:`Claim`, :class:`Ranking`, :class:`SuccessCounts`, :class:`Drawn`,
  :class:`Built` or :class:`TargetVerdict`).

:data:`STATUS_RULES` states each rule in one sentence (the status page prints it); :func:`decide`
is that text as code, clause by clause.  A numbered item of the catalogue gets its own status
(:func:`uavtraj.reproduce._catalogue.item_verdict`), and a target registered under an item's id
sets its status by the same call (:func:`uavtraj.reproduce._facts.rule_status`), so the two
cannot disagree.

>>> decide(Facts("picture", inputs="other", on="30 random threats"), Evidence("drawn")).status
'illustrative'
>>> decide(Facts("numbers"), Evidence("agrees")).status
'reproduced'
>>> decide(Facts("numbers", inputs="assumed", on="the risk model"), Evidence("within", "distance -1 %")).status
'approximate'
>>> decide(Facts("picture", timing=True), Evidence("wrong", "certificate")).status
'illustrative'
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping

from ..errors import TargetError
from ._compare import decimals_of
from ._result import CAUSE_MAX, STATUSES, Result

__all__ = ["STATUS_RULES", "NOT_YET", "PRINTED", "INPUTS", "EVIDENCE", "KENDALL_MIN", "SUCCESS_LEVEL", "Facts",
           "Evidence", "Verdict", "Spec", "Tol", "Columns", "Claim", "Ranking", "SuccessCounts", "Drawn", "Built",
           "TargetVerdict", "decide", "fisher_exact_p", "kendall_tau"]

#: The status of a catalogue item no target computes in this build (never a target's status).
NOT_YET = "not yet"

#: The rule of each status, in the order of :data:`~uavtraj.reproduce.STATUSES` (and of the
#: status page); ``not yet`` applies to catalogue items only.
STATUS_RULES: dict[str, str] = {
    "reproduced": "the same equations and the printed data: every printed number (or claim) the item's own rows "
                  "compare with agrees to its printed precision, and no input is anything but printed",
    "improved": "a better value of the thesis' own objective under the same constraints, with a certificate (a "
                "second method or an optimality check); on an input the thesis does not print only when the "
                "certificate holds whatever that input is",
    "erratum": "the thesis is wrong here, shown by a derivation verdict or a computed certificate that the cause "
               "names; never a computation time or a picture",
    "approximate": "the thesis prints numbers or a checkable claim, some of the inputs are not printed (inferred "
                   "from its numbers, chosen, or another draw of its random scenarios), and the item's own rows "
                   "agree within a stated tolerance (the printed precision, a relative error, a statistical test, "
                   "the claim holding)",
    "differs": "the thesis prints numbers or a claim and the item's own rows do not agree within the stated "
               "tolerance (on the printed inputs: not to the printed precision), or a check of our own fails",
    "illustrative": "the thesis prints a picture only (a diagram, or a figure without numbers or a claim we check), "
                    "or we draw it on other inputs (other seeds, another scenario, a coarser step), or its values "
                    "are computation times, which measure the machine: there is nothing to compare",
    "new": "the thesis proposes it and prints no result: we built it and measured it",
    "input": "parameters or data the thesis gives; the library uses them",
    NOT_YET: "no target computes it in this build (or this profile does not)",
}

#: What the thesis prints for an item (:attr:`Facts.printed`).
PRINTED = ("numbers", "claim", "picture", "diagram", "input", "nothing")
#: The inputs an item is computed on (:attr:`Facts.inputs`).
INPUTS = ("printed", "inferred", "assumed", "other")
#: What an item's own rows show (:attr:`Evidence.kind`).
EVIDENCE = ("agrees", "within", "outside", "better", "wrong", "drawn", "other", "failed", "absent", "built")

#: Smallest Kendall's tau of a measured ranking that counts as agreeing with the printed one: at
#: most two of the ten pairs of five methods in the other order (a random order of five reaches it
#: with probability 14/120 = 0.12, while tau >= 0 is reached by chance with probability 71/120 = 0.59).
KENDALL_MIN = 0.6
#: Significance level of the test of a success count against the printed one (:func:`fisher_exact_p`):
#: a count is outside the scatter of another draw of scenarios when the test rejects equal rates at it.
SUCCESS_LEVEL = 0.05


@dataclass(frozen=True)
class Verdict:
    """A status and its cause, and the clause of the rule that decided it.

    Attributes
    ----------
    status : str
        One of :data:`~uavtraj.reproduce.STATUSES`, or :data:`NOT_YET` for a catalogue item.
    cause : str
        One line (empty for ``reproduced``).
    clause : str
        The clause of :func:`decide` that applied (``"picture only"``, ``"timing"``, ...).
    """

    status: str
    cause: str
    clause: str


@dataclass(frozen=True)
class Evidence:
    """What an item's own rows show against the thesis.

    Attributes
    ----------
    kind : str
        One of :data:`EVIDENCE`: ``agrees`` (to the printed precision; a claim that holds),
        ``within`` (within the stated tolerance, not to the printed precision), ``outside``
        (outside it; a claim that fails), ``better`` (a certified improvement), ``wrong``
        (the thesis shown wrong by a verdict or a certificate), ``drawn`` (a picture, our
        own checks hold), ``other`` (computed on other inputs than the printed ones in this
        profile), ``failed`` (a check of our own fails), ``absent`` (no rows of the item in
        this build), ``built`` (measured, nothing printed).
    detail : str
        The numbers behind it, for the cause.
    cause : str
        A complete cause given by the target's own computation (:class:`TargetVerdict`),
        used as it is.
    """

    kind: str
    detail: str = ""
    cause: str = ""

    def __post_init__(self) -> None:
        if self.kind not in EVIDENCE:
            raise ValueError(f"evidence kind must be one of {EVIDENCE}, got {self.kind!r}")


class Spec:
    """How an item's own rows are compared with the thesis: ``measure(result) -> Evidence``."""

    def measure(self, result: Result) -> Evidence:  # pragma: no cover - every spec overrides it
        raise NotImplementedError


@dataclass(frozen=True)
class Facts:
    """What the status of a numbered item (or a target) rests on.

    Attributes
    ----------
    printed : str
        What the thesis prints for it (:data:`PRINTED`): ``numbers``, a checkable ``claim``,
        a ``picture`` only, a ``diagram`` of a method, ``input`` data, or ``nothing`` (it
        proposes the thing and prints no result).
    inputs : str
        What it is computed on (:data:`INPUTS`): the ``printed`` inputs, inputs ``inferred``
        from the printed numbers (which they reproduce), inputs we chose (``assumed``), or
        ``other`` inputs (another draw of random scenarios, another scenario).
    on : str
        Which inputs, in a phrase for the cause ("the power ratio 2, not printed").
    compare : Spec
        How its own rows are compared (default: :class:`Drawn` for a picture, :class:`Built`
        when nothing is printed, else :class:`TargetVerdict`, the verdict of the target that
        shows it).
    timing : bool
        Its values are computation times.
    independent : str
        Why a certificate holds whatever the inputs the thesis does not print (lets an
        improvement on assumed inputs count).
    """

    printed: str
    inputs: str = "printed"
    on: str = ""
    compare: Spec = field(default=None)  # type: ignore[assignment]
    timing: bool = False
    independent: str = ""

    def __post_init__(self) -> None:
        if self.printed not in PRINTED:
            raise ValueError(f"printed must be one of {PRINTED}, got {self.printed!r}")
        if self.inputs not in INPUTS:
            raise ValueError(f"inputs must be one of {INPUTS}, got {self.inputs!r}")
        if self.inputs != "printed" and not self.on:
            raise ValueError(f"inputs {self.inputs!r} need 'on', the phrase saying which")
        if self.compare is None:
            object.__setattr__(self, "compare", TargetVerdict() if self.printed not in ("picture", "nothing")
                               else (Built() if self.printed == "nothing" else Drawn()))

    def verdict(self, result: Result | None) -> Verdict:
        """The verdict on ``result`` (None: nothing computed), by :func:`decide`."""
        if self.printed in ("diagram", "input"):
            return decide(self, Evidence("drawn"))
        if result is None:
            return decide(self, Evidence("absent", "no target computes it"))
        return decide(self, self.compare.measure(result))


_ON = {"printed": "from the same equations and its printed inputs", "inferred": "on inputs inferred from its numbers",
       "assumed": "on inputs we chose", "other": "on other inputs"}
_NOT_PRINTED = {k: v for k, v in _ON.items() if k != "printed"}
#: The one cause of every item whose values are computation times (a group of its own on the status page).
TIMING_CAUSE = ("a picture of computation times, which measure the machine: drawn from this machine's run, never "
                "compared with the thesis' times")


def _drawn_on(facts: Facts) -> str:
    return _ON[facts.inputs] + (f" ({facts.on})" if facts.on else "")


def _inputs_phrase(facts: Facts) -> str:
    return _NOT_PRINTED[facts.inputs] + f" ({facts.on})"


def _clip(cause: str) -> str:
    return cause if len(cause) <= CAUSE_MAX else cause[: CAUSE_MAX - 3].rstrip() + "..."


def decide(facts: Facts, ev: Evidence) -> Verdict:
    """The status and cause an item earns by :data:`STATUS_RULES`, clause by clause.

    Parameters
    ----------
    facts : Facts
        What the item rests on.
    ev : Evidence
        What its own rows show.

    Returns
    -------
    Verdict
        The first clause that applies decides: input data; a diagram; nothing computed in this
        build (``not yet``); a check of our own that fails (``differs``); nothing printed
        (``new``); computation times (``illustrative``, never an erratum); a picture only
        (``illustrative``); an erratum; an improvement; other inputs in this profile
        (``illustrative``); then the comparison of printed numbers or claims: ``reproduced``
        on the printed inputs to the printed precision, ``approximate`` within the tolerance
        on inputs not printed, ``differs`` otherwise.

    Raises
    ------
    TargetError
        When the evidence cannot go with the facts (a picture has no printed value to agree
        with, an erratum without a verdict or a certificate).
    """
    if facts.printed == "input":
        return Verdict("input", "data the thesis gives, used by " + (facts.on or "the library"), "input")
    if facts.printed == "diagram":
        return Verdict("illustrative", "a diagram of the method: the thesis prints a picture only, with no result "
                                       "to compute", "diagram")
    if ev.kind == "absent":
        return Verdict(NOT_YET, _clip(f"not computed in this build: {ev.detail}"), "absent")
    if ev.kind == "failed":
        return Verdict("differs", _clip(f"a check of our own fails: {ev.detail}"), "own check")
    if facts.printed == "nothing":
        return Verdict("new", _clip("the thesis proposes it and prints no result: we built it and measured it"
                                    + (f" ({facts.on})" if facts.on else "")), "nothing printed")
    if facts.timing:
        return Verdict("illustrative", TIMING_CAUSE, "timing")
    if facts.printed == "picture":
        cause = "the thesis prints a picture only; ours is drawn " + _drawn_on(facts)
        if ev.kind == "other" and ev.detail:
            cause += f"; {ev.detail}"
        return Verdict("illustrative", _clip(cause), "picture only")
    if ev.kind == "drawn":
        raise TargetError(f"a picture was drawn for an item whose thesis prints {facts.printed}: compare its rows")
    if ev.kind == "wrong":
        cause = ev.cause or ev.detail
        if not any(w in cause.lower() for w in ("verdict", "certificate")):
            raise TargetError(f"an erratum needs the verdict or the certificate that shows it, got {cause!r}")
        return Verdict("erratum", _clip(cause), "erratum")
    if ev.kind == "better":
        if facts.inputs in ("printed", "inferred") or facts.independent:
            cause = ev.cause or f"lower than the printed value, certified: {ev.detail}"
            if facts.independent and facts.inputs not in ("printed", "inferred") and facts.independent not in cause:
                cause += f"; {facts.independent}"
            return Verdict("improved", _clip(cause), "improved")
        return Verdict("differs", _clip(f"lower than the printed value {_inputs_phrase(facts)}: not certified for "
                                        "the thesis' own problem"), "improvement on assumed inputs")
    if ev.kind == "other":
        return Verdict("illustrative", _clip(f"{ev.detail}, so its printed numbers are not compared: a picture of "
                                             "this profile's run"), "other inputs in this profile")
    if ev.kind == "built":
        raise TargetError("a result without printed values needs facts that say the thesis prints nothing")
    if ev.kind == "agrees":
        if facts.inputs == "printed":
            return Verdict("reproduced", "", "agrees")
        agrees = ev.detail if facts.printed == "claim" else ("agrees to the printed precision"
                                                             + (f" ({ev.detail})" if ev.detail else ""))
        return Verdict("approximate", _clip(ev.cause or f"{_inputs_phrase(facts)}: {agrees}"),
                       "agrees, inputs not printed")
    if ev.kind == "within":
        if facts.inputs == "printed":
            return Verdict("differs", _clip(f"on the printed inputs, yet not to the printed precision: {ev.detail}"),
                           "same inputs, not to the printed precision")
        return Verdict("approximate", _clip(ev.cause or f"{_inputs_phrase(facts)}: {ev.detail}"), "within tolerance")
    return Verdict("differs", _clip(ev.cause or ev.detail or "outside the stated tolerance"), "outside tolerance")


# -- selecting an item's own rows -------------------------------------------------------------------------------
def _select(rows: list[dict[str, Any]], where: Mapping[str, Any] | None) -> list[dict[str, Any]]:
    if not where:
        return list(rows)
    return [r for r in rows if all(_same(r.get(k), v) for k, v in where.items())]


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, float) or isinstance(b, float):
        try:
            return a is not None and b is not None and math.isclose(float(a), float(b), rel_tol=1e-12)
        except (TypeError, ValueError):
            return False
    return a == b


def _other_inputs(result: Result, rows: list[dict[str, Any]], inputs: Mapping[str, Any] | None) -> str:
    """The inputs that differ from the printed ones (a row column, else a key of the data), as a phrase."""
    out = []
    for k, printed in (inputs or {}).items():
        vals = [r[k] for r in rows if k in r]
        if not vals and k in result.data:
            vals = [result.data[k].item() if hasattr(result.data[k], "item") else result.data[k]]
        bad = sorted({_fmt(v) for v in vals if not _same(v, printed)})
        if bad:
            out.append(f"{k} = {', '.join(bad)} (printed {_fmt(printed)})")
    return f"{result.profile} profile: " + ", ".join(out) if out else ""


@dataclass(frozen=True)
class Tol:
    """A stated tolerance on one column: relative (``rel``, a fraction) or absolute (``abs``, in the column's unit)."""

    rel: float | None = None
    abs: float | None = None
    unit: str = ""

    def holds(self, ours: float, printed: float) -> bool:
        if self.rel is not None and abs(ours - printed) <= self.rel * abs(printed):
            return True
        return self.abs is not None and abs(ours - printed) <= self.abs

    def __str__(self) -> str:
        parts = ([f"a relative {self.rel:g}"] if self.rel is not None else []) + (
            [f"{self.abs:g}{(' ' + self.unit) if self.unit else ''}"] if self.abs is not None else [])
        return " or ".join(parts) if parts else "the printed precision"


def _difference(ours: float, printed: float, tol: Tol) -> str:
    """The difference the tolerance speaks of: in the column's unit for an absolute one, else relative."""
    if tol.rel is None and tol.abs is not None:
        return f" ({ours - printed:+.3g}{(' ' + tol.unit) if tol.unit else ''})"
    if not printed:
        return ""
    rel = ours / printed - 1.0
    return f" ({100 * rel:+.1f} %)" if abs(rel) >= 1e-3 else f" (relative {rel:+.1e})"


def _digits(ours: float, printed: float) -> str:
    """``ours`` with two significant digits more than the printed value has (at least 4)."""
    sig = len(repr(printed).lower().split("e")[0].replace("-", "").replace(".", "").lstrip("0")) or 1
    return f"{ours:.{max(4, sig + 2)}g}"


def _fmt(x: Any) -> str:
    if isinstance(x, bool) or x is None:
        return str(x)
    return f"{x:.6g}" if isinstance(x, float) else str(x)


@dataclass(frozen=True)
class Columns(Spec):
    """Our ``NAME`` against the printed ``NAME_thesis`` on the item's own rows.

    Attributes
    ----------
    tolerance : dict
        Column -> :class:`Tol` (booleans and strings must be equal).
    where : dict, optional
        Column -> value selecting the item's own rows (a printed value names its row well).
    inputs : dict, optional
        Column (or data key) -> the printed input value; a row computed on another value is
        evidence ``other`` (a quick profile's coarser step).
    """

    tolerance: Mapping[str, Tol]
    where: Mapping[str, Any] | None = None
    inputs: Mapping[str, Any] | None = None

    def measure(self, result: Result) -> Evidence:
        rows = _select(result.rows, self.where)
        rows = [r for r in rows if any(r.get(f"{c}_thesis") is not None for c in self.tolerance)]
        if not rows:
            return Evidence("absent", f"{result.target} has no row of it in the {result.profile} profile")
        other = _other_inputs(result, rows, self.inputs)
        if other:
            return Evidence("other", other)
        exact, parts, far = True, [], []
        for r in rows:
            for c, tol in self.tolerance.items():
                ours, printed = r.get(c), r.get(f"{c}_thesis")
                if printed is None:
                    continue
                if isinstance(printed, (bool, str)) or ours is None or isinstance(ours, (bool, str)):
                    same = ours == printed
                    text = f"{c} {_fmt(ours)}" + (" as printed" if same else f" against the printed {printed}")
                    to_print = ok = same
                else:
                    ours, printed = float(ours), float(printed)
                    to_print = abs(ours - printed) <= 0.5 * 10.0 ** -decimals_of(repr(printed)) * (1 + 1e-9)
                    ok = to_print or tol.holds(ours, printed)
                    text = f"{c} {_digits(ours, printed)} vs printed {printed:.12g}{_difference(ours, printed, tol)}"
                exact = exact and to_print
                parts.append(text)
                if not ok:
                    far.append(text)
        tols = "; ".join(f"{c} within {t}" for c, t in self.tolerance.items())
        shown = ", ".join(parts) if len(parts) <= 4 else f"all {len(parts)} printed values"
        if exact:
            return Evidence("agrees", shown)
        if not far:
            return Evidence("within", f"{shown} within the stated tolerance ({tols})")
        return Evidence("outside", f"{', '.join(far[:4])}{' ...' if len(far) > 4 else ''}: {len(far)} of "
                                   f"{len(parts)} printed values outside the stated tolerance ({tols})")


@dataclass(frozen=True)
class Claim(Spec):
    """The thesis' claim, checked on the item's own rows: a row with ``claim`` and ``column`` (True/False/None).

    Attributes
    ----------
    column : str
        The row column that says whether the claim holds (``holds``).
    runs : str
        Row column (or data key) with the number of runs the claim is checked on, for the cause.
    """

    column: str = "holds"
    runs: str = "n"

    def measure(self, result: Result) -> Evidence:
        row = next((r for r in result.rows if "claim" in r and self.column in r), None)
        if row is None:
            return Evidence("absent", f"{result.target} has no claim row in the {result.profile} profile")
        n = result.data.get(self.runs)
        on = f"the study's {int(n)} runs" if n is not None else "our runs"
        ev = f" ({row['evidence']})" if row.get("evidence") else ""
        if row[self.column] is None:
            return Evidence("outside", f"the claim '{row['claim']}' cannot be checked: a method it names is missing")
        if row[self.column]:
            return Evidence("agrees", f"the claim '{row['claim']}' holds in {on}{ev}")
        return Evidence("outside", f"the thesis' claim '{row['claim']}' does not hold in {on}{ev}")


def kendall_tau(a: list[str], b: list[str]) -> float:
    """Kendall's tau of two rankings over their common members (1: the same order, -1: reversed; NaN below two).

    >>> kendall_tau(["a", "b", "c"], ["a", "b", "c"]), kendall_tau(["a", "b", "c"], ["c", "b", "a"])
    (1.0, -1.0)
    """
    common = [m for m in a if m in b]
    n = len(common)
    if n < 2:
        return float("nan")
    pa = {m: i for i, m in enumerate(a)}
    pb = {m: i for i, m in enumerate(b)}
    s = 0
    for i in range(n):
        for j in range(i + 1, n):
            x, y = common[i], common[j]
            s += (1 if pa[x] > pa[y] else -1) * (1 if pb[x] > pb[y] else -1)
    return float(s / (n * (n - 1) / 2))


@dataclass(frozen=True)
class Ranking(Spec):
    """Measured rankings (``ranking``) against the printed ones (``ranking_thesis``), row by row.

    Every measured row (a ``kendall_tau`` that is not None) must reach ``min_tau``; a ranking from
    computation times sits under a timing column and does not count.
    """

    min_tau: float = KENDALL_MIN

    def measure(self, result: Result) -> Evidence:
        measured = [r for r in result.rows if r.get("kendall_tau") is not None and r.get("ranking")]
        if not measured:
            return Evidence("absent", f"{result.target} has no measured ranking")
        taus = {r.get("parameter", "?"): kendall_tau(r["ranking"].split(), r["ranking_thesis"].split())
                for r in measured}
        txt = ", ".join(f"{p.lower()} {t:+.1f}" for p, t in taus.items())
        mean = sum(taus.values()) / len(taus)
        detail = (f"{len(taus)} of {len(result.rows)} rows measured, Kendall's tau against the printed order {txt} "
                  f"(mean {mean:+.2f}; agreement needs {self.min_tau:g} on every row)")
        if all(t >= self.min_tau for t in taus.values()):
            return Evidence("within", detail)
        return Evidence("outside", "the measured rankings do not agree with the printed ones: " + detail)


def fisher_exact_p(k1: int, n1: int, k2: int, n2: int) -> float:
    """Two-sided p-value of Fisher's exact test that ``k1`` of ``n1`` and ``k2`` of ``n2`` share one rate.

    The sum of the hypergeometric probabilities of the tables with the same margins that are no
    more probable than the observed one.

    >>> round(fisher_exact_p(3, 3, 0, 3), 4)
    0.1
    """
    if not (0 <= k1 <= n1 and 0 <= k2 <= n2):
        raise ValueError(f"counts out of range: {k1} of {n1}, {k2} of {n2}")
    k, n = k1 + k2, n1 + n2

    def pmf(x: int) -> float:
        return math.comb(n1, x) * math.comb(n2, k - x) / math.comb(n, k)

    lo, hi = max(0, k - n2), min(k, n1)
    p_obs = pmf(k1)
    return min(1.0, sum(p for p in (pmf(x) for x in range(lo, hi + 1)) if p <= p_obs * (1 + 1e-9)))


@dataclass(frozen=True)
class SuccessCounts(Spec):
    """Success counts (rows ``key``, ``success`` out of ``scenarios``) against the printed ones out of ``out_of``.

    A count is within the scatter of another draw of the scenarios when Fisher's exact test
    (:func:`fisher_exact_p`) does not reject equal success rates at ``level``; it agrees to the
    printed precision when it is the printed count out of the same number of scenarios.

    Attributes
    ----------
    printed : str
        Key of the result's data holding the printed counts, ``{name: count}``.
    out_of : int
        The number of scenarios the printed counts are out of.
    level : float
    key : str
        The column of a row that names what was counted (a method, a variant).
    """

    printed: str
    out_of: int = 100
    level: float = SUCCESS_LEVEL
    key: str = "method"

    def measure(self, result: Result) -> Evidence:
        printed = {str(m): int(k) for m, k in dict(result.data[self.printed]).items()}
        rows = [r for r in result.rows if r.get(self.key) in printed and "success" in r]
        missing = [m for m in printed if m not in {r[self.key] for r in rows}]
        if missing:
            return Evidence("outside", f"not every method is in the study yet (missing: {', '.join(missing)})")
        exact, within, parts, far = True, True, [], []
        for r in rows:
            k, n, K = int(r["success"]), int(r["scenarios"]), printed[r[self.key]]
            p = fisher_exact_p(k, n, K, self.out_of)
            exact = exact and n == self.out_of and k == K
            ok = p >= self.level
            within = within and ok
            text = f"{r[self.key]} {k}/{n} vs {K}/{self.out_of}" + ("" if ok else f" (p = {p:.2g})")
            parts.append(text)
            if not ok:
                far.append(text)
        tol = f"Fisher's exact test at {self.level:g}"
        if exact:
            return Evidence("agrees", ", ".join(parts))
        if within:
            return Evidence("within", f"every success count within the scatter of another draw ({tol}): "
                                      + ", ".join(parts))
        return Evidence("outside", f"success counts beyond the scatter of another draw of scenarios ({tol}): "
                                   + ", ".join(far))


@dataclass(frozen=True)
class Drawn(Spec):
    """A picture drawn from the item's own rows; ``checks`` are our own bounds (column -> largest value).

    Attributes
    ----------
    where : dict, optional
        Column -> value selecting the item's own rows (none: the picture needs no row).
    checks : dict, optional
        Column -> the largest value of a check of our own (a residual, an error).
    inputs : dict, optional
        As in :class:`Columns`: printed input values a profile may change.
    """

    where: Mapping[str, Any] | None = None
    checks: Mapping[str, float] | None = None
    inputs: Mapping[str, Any] | None = None

    def measure(self, result: Result) -> Evidence:
        rows = _select(result.rows, self.where)
        if self.where and not rows:
            return Evidence("absent", f"{result.target} has no row of it in the {result.profile} profile")
        bad = [f"{c} = {float(r[c]):.2g} above {bound:g}" for r in rows for c, bound in (self.checks or {}).items()
               if r.get(c) is not None and not float(r[c]) <= bound]
        if bad:
            return Evidence("failed", "; ".join(bad))
        other = _other_inputs(result, rows, self.inputs)
        return Evidence("other", other) if other else Evidence("drawn")


@dataclass(frozen=True)
class Built(Spec):
    """A result the thesis prints nothing for: built and measured (its rows are the measurements)."""

    def measure(self, result: Result) -> Evidence:
        return Evidence("built", f"{len(result.rows)} rows")


_FROM_STATUS = {"reproduced": "agrees", "improved": "better", "erratum": "wrong", "approximate": "within",
                "differs": "outside", "illustrative": "drawn", "new": "built"}


@dataclass(frozen=True)
class TargetVerdict(Spec):
    """The verdict of the target that shows the item, on the rows it shares with it.

    For an item whose own rows are the target's comparison with the printed values (a table and
    the figures drawn from it, a certificate the target computes): the target's status is the
    evidence and its cause the item's cause.
    """

    def measure(self, result: Result) -> Evidence:
        if result.status not in _FROM_STATUS:
            raise TargetError(f"{result.target}: no evidence from status {result.status!r}")
        return Evidence(_FROM_STATUS[result.status], result.cause, cause=result.cause)


def _check_statuses() -> None:
    missing = set(STATUSES) - set(STATUS_RULES)
    if missing:  # pragma: no cover - a status without a rule is a programming error
        raise RuntimeError(f"statuses without a rule: {sorted(missing)}")


_check_statuses()
