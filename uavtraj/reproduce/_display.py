"""Display of targets for notebooks and book pages: status rows, the catalogue, tables, :func:`show`, and the
status report (:func:`status_report`: counts per status and chapter, a filter, each cause once per group)."""

from __future__ import annotations

import html
import re
from typing import Any, Iterable

import numpy as np

from ._registry import _REGISTRY, Target, _load_all, run, targets
from ._result import STATUSES, Result
from ._rules import NOT_YET, STATUS_RULES
from ._units import header

__all__ = ["caption_values", "catalogue_rows", "show", "status_counts", "status_report", "status_rows", "table"]


def caption_values(res: Result, **values: Any) -> None:
    """Glue numbers of a result for the captions of its figures (MyST-NB ``glue``, not displayed).

    Each value is glued under ``"TARGET/NAME"``; a caption writes it with the role
    ``{glue:text}`TARGET/NAME:FORMAT```, so the number it prints is the one the result holds
    (the book's tests check every glued value against the rows and data of its target).

    Parameters
    ----------
    res : Result
        The result the figure draws.
    **values
        ``NAME=value``: numbers (or short strings) read from ``res``; NumPy scalars and
        0-d arrays are glued as the Python number they hold, so that the role can format them.
    """
    from myst_nb import glue

    for name, value in values.items():
        if isinstance(value, (np.generic, np.ndarray)):
            if np.ndim(value) != 0:
                raise TypeError(f"caption value {name!r} must be a scalar, got an array of shape {np.shape(value)}")
            value = np.asarray(value).item()
        glue(f"{res.target}/{name}", value, display=False)


def _target_chapter(t: Target) -> int | None:
    """Thesis chapter of a target: from its id (``fig-4.2``, ``ch7-mission``), else that of a target on its page."""
    if t.chapter is not None:
        return t.chapter
    m = re.match(r"ch(\d+)-", t.id)
    if m:
        return int(m.group(1))
    return next((o.chapter for o in targets() if o.page == t.page and o.chapter is not None), None)


def status_rows(profile: str | None = None, *, compute: bool = True) -> list[dict[str, Any]]:
    """One row per target: id, title, status, cause, page, chapter, notes (their number), elapsed.

    Computes missing results (cached ones are read); with ``compute=False`` status and
    cause are empty.
    """
    out = []
    for t in targets():
        if compute:
            r = run(t.id, profile)
            status, cause, n_notes, elapsed = r.status, r.cause, len(r.notes), r.elapsed
        else:
            status, cause, n_notes, elapsed = "", "", 0, 0.0
        out.append({"target": t.id, "title": t.title, "status": status, "cause": cause, "page": t.page,
                    "chapter": _target_chapter(t), "notes": n_notes, "elapsed": elapsed})
    return out


def catalogue_rows(profile: str | None = None, *, compute: bool = True) -> list[dict[str, Any]]:
    """One row per numbered table/figure of thesis chapters 3-7 (see ``_catalogue``), with its own status.

    Each row: ``id``, ``caption``, ``kind`` (results / illustrative / input), ``chapter``,
    ``target`` (the registered target that shows it, or ``None``), ``page``, ``anchor``,
    ``used_by``, the facts the status rests on (``printed``: what the thesis prints,
    ``inputs``: what we compute it on) and the item's own ``status``, ``cause`` and
    ``clause`` (the clause of the rule that decided), by
    :func:`~uavtraj.reproduce._catalogue.item_verdict` from the rows of the target that
    shows it.  With ``compute=False`` no target is run: a results item shown by a target
    has an empty status and cause, the others (diagrams, inputs, results no target
    computes) get theirs.
    """
    from ._catalogue import catalogue, item_verdict

    _load_all()
    results: dict[str, Result] = {}
    out = []
    for item in catalogue():
        cands = [item.id, *item.shown_by]
        tid = next((c for c in cands if c in _REGISTRY), None)
        if item.kind == "results" and tid is not None and not compute:
            status, cause, clause = "", "", ""
        else:
            if item.kind == "results" and tid is not None and tid not in results:
                results[tid] = run(tid, profile)
            v = item_verdict(item, results.get(tid) if item.kind == "results" else None)
            status, cause, clause = v.status, v.cause, v.clause
        facts = item.facts
        out.append({"id": item.id, "caption": item.caption, "kind": item.kind, "chapter": item.chapter,
                    "target": tid, "page": _REGISTRY[tid].page if tid else None,
                    "anchor": f"target-{tid.replace('.', '-')}" if tid else None,
                    "status": status, "cause": cause, "clause": clause, "used_by": item.used_by,
                    "printed": facts.printed, "inputs": facts.inputs})
    return out


def _ordered_columns(rows: list[dict[str, Any]]) -> list[str]:
    """Every key of ``rows`` in order of appearance, ``NAME_thesis`` right after ``NAME``."""
    cols: list[str] = []
    for r in rows:
        for k in r:
            if k not in cols:
                cols.append(k)
    ordered: list[str] = []
    for c in cols:
        if c.endswith("_thesis") and c[: -len("_thesis")] in cols:
            continue
        ordered.append(c)
        if f"{c}_thesis" in cols:
            ordered.append(f"{c}_thesis")
    return ordered


def _cell(value: Any, spec: str | None) -> str:
    """One ``<td>``: numbers right-aligned (``class="num"``), missing and non-finite values as a dash."""
    import html
    import math

    num = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))
    if value is None or (num and not math.isfinite(float(value))):
        text = "&mdash;"
    elif spec is not None:
        text = html.escape(spec.format(value) if "{" in spec else format(value, spec))
    elif isinstance(value, (float, np.floating)):
        text = f"{float(value):.6g}"
    else:
        text = html.escape(str(value))
    return f'<td class="num">{text}</td>' if num else f"<td>{text}</td>"


def _table_html(rows: list[dict[str, Any]], cols: list[str] | None = None,
                fmt: dict[str, str] | None = None, target: str | None = None) -> str:
    cols = _ordered_columns(rows) if cols is None else list(cols)
    fmt = fmt or {}
    import html

    head = "".join(f"<th>{html.escape(header(target, str(c)))}</th>" for c in cols)
    body = "".join("<tr>" + "".join(_cell(r.get(c), fmt.get(c)) for c in cols) + "</tr>" for r in rows)
    return f'<table class="uavtraj-rows"><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'


def table(rows: Iterable[dict[str, Any]], cols: Iterable[str] | None = None, fmt: dict[str, str] | None = None,
          target: str | None = None):
    """A table of ``rows`` (dicts) for a notebook or a book page.

    Parameters
    ----------
    rows : iterable of dict
    cols : iterable of str, optional
        Columns in order (default: every key, ``NAME_thesis`` right after ``NAME``).
    fmt : dict, optional
        Per column, a format spec (``".2f"``) or a format string (``"{:.2f}"``); floats
        default to 6 significant digits.
    target : str, optional
        The target the rows are of: each header then carries its column's unit
        (:mod:`uavtraj.reproduce._units`); without it, the units of the column names.

    Returns
    -------
    IPython.display.HTML
        Numbers right-aligned; a missing value, None or a non-finite number is a dash.
    """
    from IPython.display import HTML

    return HTML(_table_html(list(rows), cols, fmt, target))


def show(target_id: str, profile: str | None = None, *, figures: bool = False, table: bool = True) -> Result:
    """Display a target in a notebook: status, rows (ours beside ``_thesis``), notes.

    Book pages draw the figures in their own cells (so they get captions and labels);
    ``figures=True`` also displays the target's figures here.
    """
    import html

    from IPython.display import HTML, display

    res = run(target_id, profile)
    parts = [f"<p><b>{html.escape(res.target)}</b> &mdash; {html.escape(res.title)} &mdash; "
             f"status: <b>{res.status}</b> (profile {res.profile})"
             + (f"<br>cause: {html.escape(res.cause)}" if res.cause else "") + "</p>"]
    if table and res.rows:
        parts.append(_table_html(res.rows, target=res.target))
    if res.notes:
        parts.append("<ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in res.notes) + "</ul>")
    display(HTML("\n".join(parts)))
    if figures:
        import matplotlib.pyplot as plt

        for _, fig in res.figures():
            display(fig)
            plt.close(fig)
    return res


#: Colour of each status on the status page.
STATUS_COLOURS = {"reproduced": "#1a7f37", "improved": "#0969da", "erratum": "#8250df", "approximate": "#9a6700",
                  "differs": "#cf222e", "illustrative": "#57606a", "new": "#1b7c83", "input": "#57606a",
                  NOT_YET: "#6e7781"}
#: Order of the statuses on the status page: those of :data:`STATUSES`, then ``not yet``.
STATUS_ORDER = (*STATUSES, NOT_YET)


def _badge(status: str) -> str:
    return (f"<span class='uavtraj-badge' style='color:{STATUS_COLOURS.get(status, '#000')};font-weight:600'>"
            f"{html.escape(status)}</span>")


def _link(page: str | None, anchor: str | None, text: str) -> str:
    if not page:
        return html.escape(text)
    return f"<a href='{page}.html#{anchor}'>{html.escape(text)}</a>"


def _cause_html(status: str, cause: str) -> str:
    text = html.escape(cause)
    if status == "erratum" and text:
        text += " (<a href='errata.html'>errata</a>)"
    return text


def status_counts(rows: Iterable[dict[str, Any]]) -> dict[str, dict[Any, int]]:
    """Counts per status and chapter: ``{status: {chapter: n, ..., "all": n}}``, statuses in page order.

    Parameters
    ----------
    rows : iterable of dict
        Rows with ``status`` and ``chapter`` (:func:`catalogue_rows`, :func:`status_rows`).

    Returns
    -------
    dict
        Only the statuses that occur; chapters in increasing order.
    """
    rows = list(rows)
    chapters = sorted({r["chapter"] for r in rows if r["chapter"] is not None})
    order = [s for s in STATUS_ORDER if any(r["status"] == s for r in rows)]
    order += sorted({r["status"] for r in rows} - set(order))
    return {s: {**{c: sum(r["status"] == s and r["chapter"] == c for r in rows) for c in chapters},
                "all": sum(r["status"] == s for r in rows)} for s in order}


def _summary_table(rows: list[dict[str, Any]], what: str) -> str:
    counts = status_counts(rows)
    chapters = sorted({r["chapter"] for r in rows if r["chapter"] is not None})
    head = "".join(f"<th>ch. {c}</th>" for c in chapters)
    body = "".join(f"<tr><td>{_badge(s)}</td>" + "".join(f'<td class="num">{n[c] or ""}</td>' for c in chapters)
                   + f'<td class="num">{n["all"]}</td></tr>' for s, n in counts.items())
    total = "".join(f'<td class="num">{sum(r["chapter"] == c for r in rows)}</td>' for c in chapters)
    return (f'<table class="uavtraj-rows uavtraj-status-summary"><thead><tr><th>status of the {what}</th>{head}'
            f"<th>all</th></tr></thead><tbody>{body}<tr><td>all</td>{total}"
            f'<td class="num">{len(rows)}</td></tr></tbody></table>')


def _filters(rows: list[dict[str, Any]], key: str) -> str:
    statuses = list(status_counts(rows))
    chapters = sorted({r["chapter"] for r in rows if r["chapter"] is not None})
    opt_s = "".join(f"<option value='{html.escape(s)}'>{html.escape(s)}</option>" for s in statuses)
    opt_c = "".join(f"<option value='{c}'>chapter {c}</option>" for c in chapters)
    return (f"<p class='uavtraj-filter'><label>Status <select data-filter='status' aria-controls='{key}'>"
            f"<option value=''>all</option>{opt_s}</select></label> "
            f"<label>Chapter <select data-filter='chapter' aria-controls='{key}'><option value=''>all</option>"
            f"{opt_c}</select></label></p>")


#: The filter: hides the entries, cause groups and status groups that the two selects rule out (the page
#: works without it: every group is open).
_FILTER_JS = """<script>(function () {
  var box = document.getElementById('%s');
  if (!box) { return; }
  function apply() {
    var st = box.querySelector("select[data-filter='status']").value;
    var ch = box.querySelector("select[data-filter='chapter']").value;
    box.querySelectorAll('details.uavtraj-group').forEach(function (g) {
      var any = false;
      g.querySelectorAll('div.uavtraj-cause').forEach(function (c) {
        var n = 0;
        c.querySelectorAll('li[data-chapter]').forEach(function (li) {
          var show = !ch || li.getAttribute('data-chapter') === ch;
          li.style.display = show ? '' : 'none';
          if (show) { n += 1; }
        });
        c.style.display = n ? '' : 'none';
        if (n) { any = true; }
      });
      g.style.display = (any && (!st || g.getAttribute('data-status') === st)) ? '' : 'none';
    });
  }
  box.querySelectorAll('select[data-filter]').forEach(function (s) { s.addEventListener('change', apply); });
})();</script>"""

_STYLE = ("<style>.uavtraj-status details.uavtraj-group{margin:0.6em 0;}"
          ".uavtraj-status details.uavtraj-group>summary{cursor:pointer;}"
          ".uavtraj-status .uavtraj-cause{margin:0.3em 0 0.6em 1.2em;}"
          ".uavtraj-status .uavtraj-cause>p{margin:0.2em 0;overflow-wrap:anywhere;font-style:italic;}"
          ".uavtraj-status .uavtraj-cause>ul{margin:0 0 0 1.2em;padding:0;}"
          ".uavtraj-status .uavtraj-rule{color:var(--pst-color-text-muted,#57606a);}</style>")


def _entry(r: dict[str, Any]) -> str:
    if "caption" in r:   # a catalogue item
        shown = (f" &mdash; shown by {_link(r['page'], r['anchor'], r['target'])}" if r["target"]
                 else (f" &mdash; used by {html.escape(r['used_by'])}" if r.get("used_by") else ""))
        return f"<b>{html.escape(r['id'])}</b> {html.escape(r['caption'])}{shown}"
    anchor = "target-" + r["target"].replace(".", "-")
    took = f" ({float(r['elapsed']):.1f} s of compute)" if r.get("elapsed") else ""
    return f"<b>{_link(r['page'], anchor, r['target'])}</b> {html.escape(r['title'])}{took}"


def _status_html(rows: list[dict[str, Any]], what: str, key: str) -> str:
    parts = [_STYLE, f"<div class='uavtraj-status' id='{key}'>", _summary_table(rows, what), _filters(rows, key)]
    for status in status_counts(rows):
        members = [r for r in rows if r["status"] == status]
        causes: dict[str, list[dict[str, Any]]] = {}
        for r in members:
            causes.setdefault(r["cause"], []).append(r)
        rule = STATUS_RULES.get(status, "")
        parts.append(f"<details open class='uavtraj-group' data-status='{html.escape(status)}'><summary>"
                     f"{_badge(status)} &mdash; {len(members)} {what} "
                     f"<span class='uavtraj-rule'>({html.escape(rule)})</span></summary>")
        for cause, group in causes.items():
            text = _cause_html(status, cause) if cause else "<i>no cause: agrees to the printed precision</i>"
            items = "".join(f"<li data-chapter='{r['chapter']}'>{_entry(r)}</li>" for r in group)
            parts.append(f"<div class='uavtraj-cause'><p>{text}</p><ul>{items}</ul></div>")
        parts.append("</details>")
    parts.append("</div>")
    parts.append(_FILTER_JS % key)
    return "".join(parts)


def status_report(rows: Iterable[dict[str, Any]], what: str = "items", key: str = "uavtraj-status-items"):
    """The status page's view of ``rows``: counts per status and chapter, a filter, each cause once per group.

    Parameters
    ----------
    rows : iterable of dict
        :func:`catalogue_rows` or :func:`status_rows` (computed).
    what : str
        What the rows are, for the headings ("items", "targets").
    key : str
        HTML id of the block (unique on its page; the filter finds its selects by it).

    Returns
    -------
    IPython.display.HTML
        A table of counts (status by chapter, with totals), two selects (status, chapter) that
        filter the groups in a browser, and one group per status (its rule in one line) in
        which each cause is written once above the items it applies to.
    """
    from IPython.display import HTML

    return HTML(_status_html(list(rows), what, key))
