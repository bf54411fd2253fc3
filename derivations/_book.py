r"""Markdown for the book's *Derivations* and *Errata* pages, generated from the verdicts.

Both pages call these functions on :func:`derivations.all_verdicts`, so a verdict added
by any topic module (including ``convention`` verdicts of other chapters) appears
without editing the pages.  The output is MyST Markdown: ``$$...$$`` maths (MathJax) and
no headings (the pages own the headings).  The errata page has one block per verdict (a
``container`` of class ``uavtraj-erratum``): the printed and the corrected forms are
display equations across the text column, long ones broken into lines at their
top-level separators, and the prose wraps.
"""

from __future__ import annotations

import html
import re
from collections import OrderedDict
from typing import Iterable

from ._core import Verdict

__all__ = ["chapter_of", "by_chapter", "derivations_markdown", "errata_markdown", "errata_rows", "errata_counts",
           "summary_markdown", "display_lines", "visible_length", "CHAPTERS", "ERRATA_KINDS"]

#: chapters with a section on the pages; anything else goes under "other"
CHAPTERS = OrderedDict([
    (3, "Chapter 3: optimal control"),
    (4, "Chapter 4: MILP"),
    (5, "Chapter 5: probabilistic planning"),
    (6, "Chapter 6: Voronoi graphs and LCLR"),
    (7, "Chapter 7: cooperative control"),
])
#: the kinds of verdict on the errata page, in the order of its sections
ERRATA_KINDS = ("erratum", "transcription", "convention")
_NUM = re.compile(r"(?<![\d.])([1-8])\.\d")
_TOPIC = re.compile(r"(?:^|_)ch(\d)(?:_|$)")


def chapter_of(v: Verdict) -> int | None:
    """Chapter of a verdict: from its equation number ("3.6.81", "table 3.2"), else its topic ("ch5_disc")."""
    m = _NUM.search(v.equation)
    if m:
        return int(m.group(1))
    m = _TOPIC.search(v.topic)
    return int(m.group(1)) if m else None


def by_chapter(verdicts: Iterable[Verdict], chapter: int | None) -> list[Verdict]:
    """The verdicts of one chapter (``None``: those of no listed chapter).

    Topic modules are ordered by their first numbered equation; within a module the
    verdicts keep the module's own (logical) order.
    """
    vs = list(verdicts)
    keep = [(i, v) for i, v in enumerate(vs)
            if (chapter_of(v) == chapter if chapter is not None else chapter_of(v) not in CHAPTERS)]
    first: dict[str, tuple] = {}
    for _, v in keep:
        k = _sort_key(v.equation)
        if k[0] and (v.topic not in first or k < first[v.topic]):
            first[v.topic] = k
    return [v for _, v in sorted(keep, key=lambda iv: (first.get(iv[1].topic, ((99,), "")), iv[1].topic, iv[0]))]


def _sort_key(eq: str) -> tuple:
    nums = re.findall(r"\d+", eq)
    return tuple(int(n) for n in nums[:3]), eq


def _text(s: str, table: bool = True) -> str:
    """Plain text safe in MyST (and, with ``table``, in a table cell: no ``|``)."""
    s = html.escape(s.replace("\\", "\\\\"), quote=False)
    if table:
        s = s.replace("|", "/")
    s = s.replace("$", r"\$").replace("*", r"\*").replace("_", r"\_").replace("`", r"\`")
    return s.replace("[", r"\[").replace("]", r"\]")


def _inline_math(tex: str) -> str:
    tex = (tex or "").strip().replace("|", r"\vert ").replace("$", r"\$")
    return f"${tex}$" if tex else "(not printed)"


def _display_math(tex: str) -> str:
    tex = (tex or "").strip().replace("$", r"\$")
    return f"$$\n{tex}\n$$" if tex else "(none)"


_BADGE = {"confirmed": "confirmed", "erratum": "**erratum**", "transcription": "*transcription*",
          "convention": "*convention*", "mismatch": "**MISMATCH**"}


def derivations_markdown(verdicts: Iterable[Verdict], chapter: int | None) -> str:
    """One chapter's verdicts: equation, status, printed and derived forms, and how they were checked."""
    out = []
    for v in by_chapter(verdicts, chapter):
        head = f"**({_text(v.equation)})** {_BADGE.get(v.status, v.status)} &nbsp; `{v.topic}`"
        parts = [head]
        if v.printed:
            parts += ["Printed:", _display_math(v.printed)]
        if v.derived and v.derived != v.printed:
            parts += ["Corrected:" if v.status in ERRATA_KINDS else "Derived:", _display_math(v.derived)]
        parts.append(_text(v.detail))
        out.append("\n\n".join(parts))
    if not out:
        return "*No verdicts for this chapter yet.*"
    return "\n\n---\n\n".join(out)


_PARTS = ("Transcription:", "Consequence:")


def _part(detail: str, name: str) -> str:
    """The text of ``detail`` after ``name`` (one of :data:`_PARTS`), up to the next part; "" if absent."""
    i = detail.find(name)
    if i < 0:
        return ""
    rest = detail[i + len(name):]
    ends = [j for j in (rest.find(" " + p) for p in _PARTS if p != name) if j >= 0]
    return rest[:min(ends)].strip() if ends else rest.strip()


def _consequence(detail: str) -> str:
    return _part(detail, "Consequence:") or detail


def errata_rows(verdicts: Iterable[Verdict], kinds: Iterable[str] = ERRATA_KINDS) -> list[Verdict]:
    """The verdicts of the given kinds (all of :data:`ERRATA_KINDS` by default), by chapter and equation."""
    vs = list(verdicts)
    kinds = tuple(kinds)
    out = []
    for ch in [*CHAPTERS, None]:
        out += [v for v in by_chapter(vs, ch) if v.status in kinds]
    return out


#: top-level separators a long display equation is broken at: punctuation followed by a space command (the
#: punctuation ends the line), a bare semicolon, or before ``\iff`` (which starts the next line)
_BREAKS = re.compile(r"([,;:])\s*\\(?:quad|qquad|\ )\s*|(;)\s+|()\s*(?=\\iff(?![a-zA-Z]))")
_OPEN = re.compile(r"\\left(?![a-zA-Z])|\\begin\{|\\\{")
_CLOSE = re.compile(r"\\right(?![a-zA-Z])|\\end\{|\\\}")
_INVISIBLE = re.compile(r"\\(?:left|right|mathrm|text|operatorname|displaystyle|textstyle)(?![a-zA-Z])|[{}^_]|\\[,;:! ]")
_COMMAND = re.compile(r"\\[a-zA-Z]+")


def _group(tex: str, i: int) -> int:
    """Index just past the brace group that starts at ``tex[i] == "{"`` (``len(tex)`` if unclosed)."""
    depth = 0
    while i < len(tex):
        if tex[i] == "\\":
            i += 2
            continue
        depth += {"{": 1, "}": -1}.get(tex[i], 0)
        i += 1
        if depth == 0:
            return i
    return i


def _unfrac(tex: str) -> str:
    r"""``\frac{a}{b}`` (and ``\dfrac``, ``\tfrac``) replaced by the wider of ``a`` and ``b``, innermost too."""
    m = re.search(r"\\[dt]?frac(?![a-zA-Z])\s*\{", tex)
    if not m:
        return tex
    a0 = m.end() - 1
    a1 = _group(tex, a0)
    if a1 >= len(tex) or tex[a1] != "{":
        return tex[:m.start()] + _unfrac(tex[m.end() - 1:])
    b1 = _group(tex, a1)
    num, den = _unfrac(tex[a0 + 1:a1 - 1]), _unfrac(tex[a1 + 1:b1 - 1])
    wide = num if visible_length(num) >= visible_length(den) else den
    return tex[:m.start()] + "{" + wide + "}" + _unfrac(tex[b1:])


def visible_length(tex: str) -> int:
    r"""A rough count of the characters ``tex`` shows across: a command counts one; braces, ``^``, ``_``,
    ``\left``, ``\right``, ``\text`` and spacing commands none; a fraction the wider of its two parts."""
    if "frac" in tex:
        tex = _unfrac(tex)
    return len(_COMMAND.sub("x", _INVISIBLE.sub("", tex)))


def display_lines(tex: str, width: int = 30) -> list[str]:
    r"""``tex`` cut into lines at its top-level separators (``,\quad``, ``;\ ``, ``;``, before ``\iff`` ...).

    Nothing inside braces (also ``\{ ... \}``), ``\left ... \right`` or an environment is cut, and a ``tex``
    that shows at most ``width`` characters (:func:`visible_length`) stays one line.
    Pieces are joined greedily while a line stays within ``width``.

    Parameters
    ----------
    tex : str
        LaTeX of one display equation.
    width : int
        Longest line, in shown characters, that is not cut further.

    Returns
    -------
    list of str
        The lines; ``[tex]`` (stripped) when nothing is cut.
    """
    tex = (tex or "").strip()
    if visible_length(tex) <= width:
        return [tex] if tex else []
    depth, cuts, i = 0, [], 0
    while i < len(tex):
        if depth == 0:
            m = _BREAKS.match(tex, i)
            if m and m.end() > i and i > 0:
                keep = m.group(1) or m.group(2) or ""
                cuts.append((i, keep, m.end()))
                i = m.end()
                continue
        ch = tex[i]
        if ch == "\\":
            m = _OPEN.match(tex, i) or _CLOSE.match(tex, i)
            if m:
                depth += 1 if _OPEN.match(tex, i) else -1
                i = m.end()
                if m.group(0) in ("\\left", "\\right") and i < len(tex):   # the delimiter belongs to it
                    i += 2 if tex[i] == "\\" else 1
                continue
            i += 2
            continue
        depth += {"{": 1, "}": -1}.get(ch, 0)
        i += 1
    if not cuts:
        return [tex]
    pieces, start = [], 0
    for at, keep, end in cuts:
        pieces.append((tex[start:at] + keep).strip())
        start = end
    pieces.append(tex[start:].strip())
    lines: list[str] = []
    for piece in (p for p in pieces if p):
        if lines and visible_length(lines[-1]) + visible_length(piece) + 2 <= width:
            lines[-1] = lines[-1] + r"\quad " + piece
        else:
            lines.append(piece)
    return lines


def _block_math(tex: str) -> str:
    lines = display_lines(tex)
    if not lines:
        return "(not printed)"
    body = lines[0] if len(lines) == 1 else "\\begin{gathered}\n" + " \\\\\n".join(lines) + "\n\\end{gathered}"
    return _display_math(body)


_LABEL = {"erratum": "erratum", "transcription": "transcription", "convention": "convention"}


def _slug(equation: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", equation.lower()).strip("-") or "verdict"


def errata_markdown(verdicts: Iterable[Verdict], kind: str | Iterable[str] | None = None) -> str:
    """The errata page's blocks, one per verdict of ``kind`` (all of :data:`ERRATA_KINDS` when ``None``).

    Each block is a MyST ``container`` of classes ``uavtraj-erratum`` and the kind, holding
    the equation, the kind, the chapter and topic module, the printed and the corrected form
    as display equations (broken into lines by :func:`display_lines`), for a transcription
    the evidence in the thesis' text, and the consequence.
    """
    kinds = ERRATA_KINDS if kind is None else ((kind,) if isinstance(kind, str) else tuple(kind))
    rows = errata_rows(verdicts, kinds)
    if not rows:
        return "*None recorded.*"
    blocks = []
    for v in rows:
        ch = chapter_of(v)
        where = f"chapter {ch}" if ch in CHAPTERS else "other"
        lines = ["```{container} uavtraj-erratum " + _LABEL.get(v.status, v.status),
                 f"**{_text(v.equation, table=False)}** · *{v.status}* · {where}, `{v.topic}`", "",
                 "Printed:", "", _block_math(v.printed), "",
                 "Corrected:", "", _block_math(v.derived), ""]
        why = _part(v.detail, "Transcription:")
        if why:
            lines += [f"*Why a transcription:* {_text(why, table=False)}", ""]
        lines += [f"*Consequence:* {_text(_consequence(v.detail), table=False)}", "```"]
        blocks.append("\n".join(lines))
    return "\n\n".join(blocks)


def errata_counts(verdicts: Iterable[Verdict]) -> str:
    """One sentence: how many errata, transcription artefacts and conventions, of how many checked equations."""
    vs = list(verdicts)
    n = {k: sum(v.status == k for v in vs) for k in ERRATA_KINDS}

    def many(k: int, one: str, more: str) -> str:
        return f"{k} {one if k == 1 else more}"

    return (f"{many(n['erratum'], 'erratum', 'errata')} of the thesis, "
            f"{many(n['transcription'], 'transcription artefact', 'transcription artefacts')} of the text we work "
            f"from and {many(n['convention'], 'unstated convention', 'unstated conventions')}, "
            f"among {len(vs)} checked equations.")


def summary_markdown(verdicts: Iterable[Verdict]) -> str:
    """One line: how many verdicts of each status, and per topic module."""
    from ._core import STATUSES

    vs = list(verdicts)
    counts = OrderedDict((s, sum(v.status == s for v in vs)) for s in STATUSES)
    topics = sorted({v.topic for v in vs})
    return (f"{len(vs)} checked equations: " + ", ".join(f"{n} {s}" for s, n in counts.items())
            + f" (from {len(topics)} topic modules: " + ", ".join(f"`{t}`" for t in topics) + ").")
