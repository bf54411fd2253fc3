"""Shared plotting helpers: no pyplot state is changed beyond creating figures.

>>> import numpy as np
>>> fig, ax = fig_ax()
>>> patches = draw_threats(ax, np.array([[0.0, 0.0], [5.0, 1.0]]), np.array([2.0, 1.5]))
>>> len(ax.patches), [float(p.radius) for p in patches]
(2, [2.0, 1.5])
>>> len(draw_boxes(ax, [(0.0, 1.0, 0.0, 2.0)])), len(ax.patches)
(1, 3)
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["fig_ax", "draw_threats", "draw_boxes", "draw_mission", "placeholder", "tidy_legends", "label_contours"]


def _renderer(fig: Any) -> Any:
    """The figure laid out once without rasterising it (Agg's text metrics), for measuring where its artists landed."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = fig.canvas if hasattr(fig.canvas, "get_renderer") else FigureCanvasAgg(fig)
    fig.draw_without_rendering()
    return canvas.get_renderer()


def label_contours(ax: Any, cs: Any, *, fmt: str = "%.1f", fontsize: float = 8) -> list[Any]:
    """Label the contours ``cs`` of ``ax`` with labels that do not overlap one another.

    Matplotlib's own placement is laid out first; walking its labels in order, one that
    would overlap a label already kept is dropped, and the kept ones are placed again at the
    same points, inline.  Returns the labels drawn.
    """
    first = ax.clabel(cs, fontsize=fontsize, fmt=fmt, inline=False)
    renderer = _renderer(ax.figure)
    kept: list[tuple[Any, Any]] = []
    for t in first:
        box = t.get_window_extent(renderer).padded(2.0)
        if all(not _covers(box, other, slack=0.0) for _, other in kept):
            kept.append((t.get_position(), box))
    for t in list(first):
        t.remove()
    cs.labelTexts.clear()
    if not kept:
        return []
    return list(ax.clabel(cs, fontsize=fontsize, fmt=fmt, inline=True, manual=[xy for xy, _ in kept]))


def _drawn_points(ax: Any) -> np.ndarray:
    """Display coordinates of every vertex of the axes' visible lines and point collections."""
    pts = [ln.get_transform().transform(np.asarray(ln.get_xydata(), dtype=float))
           for ln in ax.lines if ln.get_visible() and np.asarray(ln.get_xydata()).size]
    pts += [c.get_offset_transform().transform(np.asarray(c.get_offsets(), dtype=float))
            for c in ax.collections if c.get_visible() and type(c).__name__ == "PathCollection"
            and np.asarray(c.get_offsets()).size]
    if not pts:
        return np.zeros((0, 2))
    P = np.vstack(pts)
    return P[np.all(np.isfinite(P), axis=1)]


def _covers(box: Any, other: Any, slack: float = 1.0) -> bool:
    return min(box.x1, other.x1) - max(box.x0, other.x0) > slack and min(box.y1, other.y1) - max(box.y0, other.y0) > slack


def tidy_legends(fig: Any) -> Any:
    """Move every legend that covers drawn data or an axis label out of its axes, to their right.

    The figure is laid out once (Agg) to measure where each legend landed; a legend that
    covers a data point of its axes, or the axes' labels or title, is drawn again beside the
    axes, the same entries, title and font.  Returns ``fig``.
    """
    axes = [ax for ax in fig.axes if ax.get_legend() is not None and ax.get_legend().get_visible()]
    if not axes:
        return fig
    renderer = _renderer(fig)
    for ax in axes:
        leg = ax.get_legend()
        box = leg.get_window_extent(renderer)
        labels = [t for t in (ax.xaxis.label, ax.yaxis.label, ax.title) if t.get_visible() and t.get_text()]
        P = _drawn_points(ax)
        inner = box.padded(-1.0)
        hit = bool(np.any((P[:, 0] > inner.x0) & (P[:, 0] < inner.x1) & (P[:, 1] > inner.y0) & (P[:, 1] < inner.y1)))
        if not hit and not any(_covers(box, t.get_window_extent(renderer)) for t in labels):
            continue
        title = leg.get_title().get_text() or None
        size = leg.get_texts()[0].get_fontsize() if leg.get_texts() else 8
        ax.legend(handles=list(leg.legend_handles), labels=[t.get_text() for t in leg.get_texts()], title=title,
                  fontsize=size, title_fontsize=size, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
                  ncol=1)
    return fig


def fig_ax(ax: Any = None, *, figsize: tuple[float, float] = (6.0, 5.0), projection: str | None = None):
    """``(fig, ax)``: the given axes and its figure, or a new figure with one axes."""
    if ax is not None:
        return ax.figure, ax
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    ax = fig.add_subplot(projection=projection) if projection else fig.add_subplot()
    return fig, ax


def draw_threats(ax: Any, threats: Any, ranges: Any = None, *, t: float | None = 0.0, labels: bool = False,
                 marker: str | None = "^", active_from: Any = None, **kw: Any) -> list[Any]:
    """Draw threats as their nominal-range circles, with a marker at each radar.

    Parameters
    ----------
    ax : matplotlib Axes
        A 2D axes (circles are patches) or a 3D axes (circles are lines in the plane z = 0).
    threats : sequence of Threat, or array (n, 2)
        :class:`~uavtraj.scenario.Threat` objects (drawn where they are at time ``t``,
        inactive ones left out), or the radar centres [km] when ``ranges`` is given.
    ranges : array (n,), optional
        Nominal ranges [km] of the centres ``threats``.
    t : float or None
        Time [s]; with ``active_from``, a threat that appears later than ``t`` is left
        out (``None``: every threat is drawn).
    labels : bool
        Number the threats 1, 2, ...
    marker : str or None
        Marker at each radar (``None``: no marker).
    active_from : array (n,), optional
        Time [s] each threat of ``threats``/``ranges`` appears: those with ``active_from > 0``
        are pop-ups, drawn dashed and annotated with that time.
    **kw
        Circle style (default: red, unfilled, dashed, ``lw=1``).

    Returns
    -------
    list
        The circles drawn (patches, or lines on a 3D axes).
    """
    style = {"fill": False, "color": "tab:red", "lw": 1.0, "ls": "--"}
    style.update(kw)
    if ranges is None:
        tt = 0.0 if t is None else t
        live = [th for th in threats if th.is_active(tt)]
        idx = [i for i, th in enumerate(threats) if th.is_active(tt)]
        centres = np.array([th.position_at(tt)[:2] for th in live], dtype=float).reshape(-1, 2)
        radii = np.array([th.range_at(tt) for th in live], dtype=float)
        since = np.zeros(len(live))
    else:
        centres = np.asarray(threats, dtype=float).reshape(-1, 2)
        radii = np.asarray(ranges, dtype=float).reshape(-1)
        since = np.zeros(len(radii)) if active_from is None else np.asarray(active_from, dtype=float).reshape(-1)
        idx = list(range(len(radii)))
        if t is not None and active_from is not None:
            keep = [i for i in idx if not (since[i] > 0 and t < since[i])]
            centres, radii, since, idx = centres[keep], radii[keep], since[keep], keep
    three_d = getattr(ax, "name", "") == "3d"
    out = []
    for (x, y), r, t0, i in zip(centres, radii, since, idx):
        popup = active_from is not None and t0 > 0
        st = dict(style, ls="--") if popup else style
        if three_d:
            ang = np.linspace(0.0, 2.0 * np.pi, 49)
            out += ax.plot(x + r * np.cos(ang), y + r * np.sin(ang), 0.0 * ang, color=st["color"], lw=st["lw"],
                           ls=st["ls"])
        else:
            from matplotlib.patches import Circle

            out.append(ax.add_patch(Circle((x, y), r, **st)))
        if marker is not None and not three_d:
            ax.plot([x], [y], marker=marker, color=st["color"], ms=4, ls="none")
        if labels:
            ax.annotate(str(i + 1), (x, y), fontsize=8, xytext=(3, 3), textcoords="offset points")
        if popup:
            ax.annotate(f"pop-up {t0:.0f} s", (x, y), fontsize=8, xytext=(3, -8), textcoords="offset points",
                        color=st["color"])
    return out


def draw_boxes(ax: Any, rects: Any, **kw: Any) -> list[Any]:
    """Draw axis-aligned boxes ``(x0, x1, y0, y1)`` [km] (the MILP's obstacles); returns the patches.

    ``**kw`` is the rectangle style (default: filled light grey, dark edge, ``lw=0.8``).
    """
    from matplotlib.patches import Rectangle

    style = {"fill": True, "facecolor": "0.85", "edgecolor": "0.3", "lw": 0.8}
    style.update(kw)
    return [ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, **style))
            for x0, x1, y0, y1 in np.asarray(rects, dtype=float).reshape(-1, 4)]


def draw_mission(ax: Any, scenario: Any) -> None:
    """Start (circle), targets (diamonds) and goal (star) of every vehicle."""
    for v in scenario.vehicles:
        ax.plot(*v.start[:2], "o", color="black", ms=6)
        for p in v.targets:
            ax.plot(*p[:2], "D", color="tab:purple", ms=5)
        ax.plot(*v.goal[:2], "*", color="black", ms=10)


def placeholder(text: str, ax: Any = None, *, figsize: tuple[float, float] = (6.0, 4.6)):
    """``(fig, ax)``: an axes without frame that says ``text`` (a figure whose data was not computed)."""
    fig, ax = fig_ax(ax, figsize=figsize)
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, fontsize=9)
    ax.set_axis_off()
    return fig, ax
