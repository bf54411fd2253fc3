r"""Claims about printed equations, and how a claim becomes a :class:`~derivations._core.Verdict`.

A :class:`Claim` holds

* ``printed`` - a SymPy transcription of the equation as the thesis prints it,
* ``test`` - a predicate, built from the equation's *premises* (never from the printed
  form), that a correct expression must pass; it returns ``(ok, note)``,
* optionally ``corrected`` - our correction, which must pass the same test, and
  ``derived`` - the form we derived, shown beside the printed one.

The verdict is ``confirmed`` when the printed form passes, ``erratum`` (or
``convention``, for an unstated assumption of the thesis, or ``transcription``, when the
text around the equation shows that the conversion of the printed thesis lost a
symbol) when it fails and the correction passes, and ``mismatch`` when neither passes:
that is a defect of ours.
:meth:`Claim.verdict` accepts substituted expressions, so a test can feed a
deliberately wrong form and watch the verdict turn to ``mismatch``.

Equality tests (:func:`equal_to`) first evaluate both sides at seeded random points in
40-digit arithmetic (this is what can *refute* an equality), then try to prove it with
``sympy.simplify``; the note says which of the two happened.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any, Callable, Iterable

import mpmath as mp
import numpy as np
import sympy as sp

from ._core import Verdict

__all__ = ["Claim", "KINDS", "equal_to", "holds", "all_of", "perturb", "latex", "sample_points",
           "zero_modulo_relations", "Outcome", "verdicts"]

Outcome = tuple[bool, str]
#: statuses a claim whose printed form fails (and whose correction passes) can have
KINDS = ("erratum", "transcription", "convention")
Expr = Any  # a SymPy expression, Matrix, Eq or tuple of them

_UNSET = object()
#: default sampling interval of a symbol without a given domain
_POSITIVE = (0.3, 2.2)
_REAL = (-2.0, 2.0)


# -- expressions ---------------------------------------------------------------------
def _elements(e: Expr) -> list[sp.Expr]:
    """Flatten a scalar / Eq / Matrix / tuple into a list of scalar expressions."""
    if isinstance(e, (list, tuple)):
        return [x for item in e for x in _elements(item)]
    if isinstance(e, sp.MatrixBase):
        return list(e)
    if isinstance(e, sp.Equality):
        return [e.lhs - e.rhs]
    return [sp.sympify(e)]


def perturb(e: Expr, by: Any = sp.Rational(1, 3)) -> Expr:
    """A deliberately wrong variant of ``e``: ``by`` added to every element (rhs of an Eq), a condition negated."""
    if isinstance(e, tuple):
        return tuple(perturb(x, by) for x in e)
    if isinstance(e, list):
        return [perturb(x, by) for x in e]
    if isinstance(e, sp.MatrixBase):
        return e.applyfunc(lambda x: x + by)
    if isinstance(e, sp.Equality):
        return sp.Eq(e.lhs, e.rhs + by)
    if isinstance(e, (bool, sp.logic.boolalg.Boolean)):
        return sp.Not(e)
    return sp.sympify(e) + by


def latex(e: Expr) -> str:
    """LaTeX of an expression (tuples joined by commas); ``|`` replaced by ``\\vert``.

    The replacement keeps the LaTeX usable inside Markdown tables.
    """
    if e is None:
        return ""
    if isinstance(e, str):
        s = e
    elif isinstance(e, (list, tuple)):
        s = ",\\quad ".join(latex(x) for x in e)
    else:
        s = sp.latex(e)
    return s.replace("\\left|", "\\left\\vert ").replace("\\right|", "\\right\\vert ").replace("|", "\\vert ")


# -- sampling and numeric comparison --------------------------------------------------
def _interval(sym: sp.Symbol, domain: dict) -> tuple[float, float]:
    if sym in domain:
        return domain[sym]
    if sym.name in domain:
        return domain[sym.name]
    return _POSITIVE if sym.is_positive or sym.is_nonnegative else _REAL


def sample_points(symbols: Iterable[sp.Symbol], domain: dict | None = None, n: int = 10,
                  seed: int = 20261213, where: Callable[[dict], bool] | None = None) -> list[dict]:
    """``n`` seeded random points (dicts symbol -> float) inside each symbol's interval.

    ``where`` filters points (e.g. to keep a denominator away from zero); at most
    ``50 n`` draws are made.
    """
    domain = domain or {}
    syms = sorted(set(symbols), key=lambda s: s.name)
    rng = np.random.default_rng(seed)
    pts: list[dict] = []
    for _ in range(50 * n):
        if len(pts) == n:
            break
        pt = {}
        for s in syms:
            lo, hi = _interval(s, domain)
            pt[s] = float(rng.uniform(lo, hi))
        if where is None or where(pt):
            pts.append(pt)
    return pts


@functools.lru_cache(maxsize=4096)
def _mp_function(expr: sp.Expr, syms: tuple[sp.Symbol, ...]) -> Callable:
    return sp.lambdify(syms, expr, modules="mpmath")


def _eval(expr: sp.Expr, syms: tuple[sp.Symbol, ...], pt: dict) -> complex | None:
    f = _mp_function(expr, syms)
    with mp.workdps(40):
        try:
            val = f(*[mp.mpf(pt[s]) for s in syms])
            val = complex(val)
        except (ZeroDivisionError, ValueError, TypeError, OverflowError):
            return None
    if not (math.isfinite(val.real) and math.isfinite(val.imag)):
        return None
    return val


def _numeric_agree(a: list[sp.Expr], b: list[sp.Expr], pts: list[dict], rtol: float) -> tuple[bool, str, int]:
    syms = tuple(sorted(set().union(*[x.free_symbols for x in a + b]) | set().union(*[set(p) for p in pts]),
                        key=lambda s: s.name))
    used = 0
    for pt in pts:
        ok_point = True
        for x, y in zip(a, b):
            vx, vy = _eval(x, syms, pt), _eval(y, syms, pt)
            if vx is None and vy is None:
                ok_point = False
                break
            if vx is None or vy is None:
                where = ", ".join(f"{k}={v:.4g}" for k, v in pt.items())
                return False, f"one side is undefined at {where}", used
            if abs(vx - vy) > rtol * (1.0 + abs(vy)):
                where = ", ".join(f"{k}={v:.4g}" for k, v in pt.items())
                return False, f"the two sides differ at {where} ({_fmt(vx)} vs {_fmt(vy)})", used
        used += ok_point
    return True, "", used


def _fmt(z: complex) -> str:
    return f"{z.real:.6g}" if abs(z.imag) < 1e-30 else f"{z.real:.6g}{z.imag:+.6g}j"


#: differences larger than this (sympy.count_ops) are not handed to sympy.simplify
SIMPLIFY_MAX_OPS = 400


def zero_modulo_relations(e: sp.Expr, *, radicals: Iterable[sp.Expr] = (), angles: Iterable[sp.Expr] = (),
                          opaque: Iterable[sp.Expr] = ()) -> bool:
    r"""Prove ``e == 0`` algebraically.

    Every half-integer power of a base in ``radicals`` becomes a power of a new symbol
    :math:`r` with the relation :math:`r^2 = \text{base}`; :math:`\sin a, \cos a` of each
    angle become symbols with :math:`s^2 + c^2 = 1`.  The numerator of the result is a
    polynomial; it is reduced modulo the relations (their leading terms :math:`r^2, s^2`
    are coprime, so they form a Groebner basis) and ``e`` is zero iff the remainder is.
    Bases in ``opaque`` are first replaced by :math:`r^2` with :math:`r` a free symbol
    (an identity in a free :math:`r` implies the one at :math:`r^2 = \text{base}`; it is
    much faster and is retried with the full relation when it fails).
    Returns ``False`` when some other non-polynomial atom is left.
    """
    e = sp.sympify(e)
    opaque = list(opaque)
    if opaque:
        e2 = e
        for base in opaque:
            R = sp.Dummy("o", positive=True)
            e2 = e2.replace(lambda q, b=base: q.is_Pow and q.base == b and q.exp.is_Rational,
                            lambda q, R=R: R ** (2 * q.exp)).xreplace({base: R**2})
        if zero_modulo_relations(e2, radicals=radicals, angles=angles):
            return True
        radicals = list(radicals) + opaque
    rels, front = [], []
    for a in angles:
        S, C = sp.Dummy("s"), sp.Dummy("c")
        e = sp.expand_trig(e).subs({sp.tan(a): sp.sin(a) / sp.cos(a)}).subs({sp.sin(a): S, sp.cos(a): C})
        rels.append(S**2 + C**2 - 1)
        front += [S, C]
    for base in radicals:
        R = sp.Dummy("r", positive=True)
        e = e.replace(lambda q, b=base: q.is_Pow and q.base == b and q.exp.is_Rational and q.exp.q == 2,
                      lambda q, R=R: R ** (2 * q.exp))
        rels.append(R**2 - base)
        front.insert(0, R)
    num = sp.expand(sp.fraction(sp.together(e))[0])
    if num == 0:
        return True
    rest = sorted(num.free_symbols - set(front), key=lambda q: q.name)
    try:
        poly = sp.Poly(num, *front, *rest)
    except sp.PolynomialError:
        return False
    if not rels:
        return poly.is_zero
    _, r = sp.reduced(poly.as_expr(), rels, *front, *rest, order="lex")
    return r == 0


def _is_zero(e: sp.Expr, simplify: Callable) -> bool:
    """Try to prove ``e == 0``: expand, then ``simplify`` (sympy.simplify only for small ``e``)."""
    e = sp.sympify(e)
    try:
        if e == 0 or sp.expand(e) == 0:
            return True
        if simplify is not sp.simplify:
            r = simplify(e)
            return r is True or r == 0
        if sp.count_ops(e) > SIMPLIFY_MAX_OPS:
            return False
        return sp.cancel(e) == 0 or sp.simplify(e) == 0
    except Exception:  # noqa: BLE001 - a failed simplification is simply "not proven"
        return False


def equal_to(derived: Callable[[], Expr] | Expr, *, domain: dict | None = None, n: int = 10,
             rtol: float = 1e-24, symbolic: bool = True, simplify: Callable = sp.simplify,
             where: Callable[[dict], bool] | None = None, seed: int = 20261213) -> Callable[[Expr], Outcome]:
    """A test "``expr`` equals ``derived``" (elementwise for tuples / matrices / Eqs).

    ``n`` seeded random points in 40-digit arithmetic refute or support the equality
    (relative tolerance ``rtol``); then, unless ``symbolic=False``, ``simplify`` of the
    difference is tried as a proof.  ``domain`` maps symbols (or names) to sampling
    intervals; ``where`` filters points.
    """

    def test(expr: Expr) -> Outcome:
        d = derived() if callable(derived) else derived
        a, b = _elements(expr), _elements(d)
        if len(a) != len(b):
            return False, f"shape differs ({len(a)} vs {len(b)} components)"
        syms = set().union(*[x.free_symbols for x in a + b])
        pts = sample_points(syms, domain, n, seed, where)
        ok, why, used = _numeric_agree(a, b, pts, rtol)
        if not ok:
            return False, why
        if used < max(2, n // 2):
            return False, f"could be evaluated at only {used} of {len(pts)} random points"
        if symbolic and all(_is_zero(x - y, simplify) for x, y in zip(a, b)):
            how = "simplify" if simplify is sp.simplify else getattr(simplify, "__doc__", None) or "simplify"
            return True, f"equal symbolically ({how.strip().splitlines()[0]} of the difference is 0; also at {used} random points)"
        return True, (f"equal at {used} seeded random points to {rtol:.0e} in 40-digit arithmetic"
                      + ("; simplify did not reduce the difference to 0" if symbolic else ""))

    return test


def holds(pred: Callable[[Expr], Outcome | bool], what: str = "") -> Callable[[Expr], Outcome]:
    """Wrap a predicate returning ``bool`` or ``(bool, note)``."""

    def test(expr: Expr) -> Outcome:
        try:
            r = pred(expr)
        except (ZeroDivisionError, ValueError, TypeError, OverflowError) as exc:
            return False, f"{what} fails: {type(exc).__name__}: {exc}"
        if isinstance(r, tuple):
            return bool(r[0]), r[1]
        return bool(r), (what + (" holds" if r else " fails")).strip()

    return test


def all_of(*tests: Callable[[Expr], Outcome]) -> Callable[[Expr], Outcome]:
    """All tests pass; the notes are joined."""

    def test(expr: Expr) -> Outcome:
        notes = []
        for t in tests:
            ok, note = t(expr)
            if not ok:
                return False, note
            notes.append(note)
        return True, "; ".join(n for n in notes if n)

    return test


# -- claims -----------------------------------------------------------------------
@dataclass(frozen=True)
class Claim:
    """One printed equation and the test its premises impose.

    Attributes
    ----------
    equation : str
        Thesis number (``"3.6.81"``) or a label (``"3.3 (radar equation)"``).
    printed : callable
        Returns the SymPy transcription of the printed form.
    test : callable
        ``test(expr) -> (ok, note)``, built from the premises.
    how : str
        What the test does (first part of the verdict's ``detail``).
    corrected : callable, optional
        Returns our corrected form (errata and conventions).
    derived : callable, optional
        Returns the form we derived (shown when the printed form is confirmed).
    consequence : str
        For errata and conventions: what the difference changes.
    kind : str
        Status when the printed form fails and the correction passes:
        ``"erratum"``, ``"transcription"`` or ``"convention"``.
    why : str
        For ``kind="transcription"`` (required there): where the thesis' own text has the
        correct form, the evidence that the conversion, not the author, is at fault.
    display : callable, optional
        Returns ``(printed, derived)`` (expressions or LaTeX strings) to show instead of
        the tested expressions, for forms too long to read.
    """

    equation: str
    printed: Callable[[], Expr]
    test: Callable[[Expr], Outcome]
    how: str
    corrected: Callable[[], Expr] | None = None
    derived: Callable[[], Expr] | None = None
    consequence: str = ""
    kind: str = "erratum"
    display: Callable[[], tuple[Any, Any]] | None = None
    why: str = ""

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}, got {self.kind!r}")
        if (self.kind == "transcription") != bool(self.why):
            raise ValueError(f"{self.equation}: a transcription needs the evidence (why=...), and only a transcription "
                             "has one")

    def verdict(self, printed: Any = _UNSET, corrected: Any = _UNSET) -> Verdict:
        """Judge the claim; ``printed`` / ``corrected`` substitute expressions (for tests).

        The verdict of the unsubstituted claim is cached for the rest of the run.
        """
        if printed is _UNSET and corrected is _UNSET:
            return _cached_verdict(self)
        return self._judge(printed, corrected)

    def _judge(self, printed: Any = _UNSET, corrected: Any = _UNSET) -> Verdict:
        p = self.printed() if printed is _UNSET else printed
        c = (self.corrected() if self.corrected is not None else None) if corrected is _UNSET else corrected
        ok, note = self.test(p)
        shown = self.derived() if self.derived is not None else None
        substituted = printed is not _UNSET or corrected is not _UNSET
        dp, dd = self.display() if (self.display is not None and not substituted) else (None, None)
        if ok:
            return Verdict(self.equation, "confirmed", f"{self.how} Printed form: {note}.", latex(p if dp is None else dp),
                           latex(dd if dd is not None else (shown if shown is not None else p)))
        if c is None:
            return Verdict(self.equation, "mismatch", f"{self.how} Printed form fails: {note}.", latex(p),
                           latex(shown))
        ok_c, note_c = self.test(c)
        if not ok_c:
            return Verdict(self.equation, "mismatch",
                           f"{self.how} Printed form fails ({note}) and so does our correction ({note_c}).",
                           latex(p), latex(c))
        detail = f"{self.how} Printed form fails: {note}. Corrected form: {note_c}."
        if self.why:
            detail += f" Transcription: {self.why}"
        if self.consequence:
            detail += f" Consequence: {self.consequence}"
        return Verdict(self.equation, self.kind, detail, latex(p if dp is None else dp), latex(c if dd is None else dd))


@functools.lru_cache(maxsize=None)
def _cached_verdict(claim: Claim) -> Verdict:
    return claim._judge()


def verdicts(claims: Iterable[Claim]) -> list[Verdict]:
    """Verdicts of a sequence of claims."""
    return [c.verdict() for c in claims]
