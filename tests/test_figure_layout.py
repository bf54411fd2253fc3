"""Every figure of every target is readable at the size the book shows it (quick profile).

Checked on the drawn figures themselves (matplotlib's own layout, rendered once):

* every visible text (titles, axis labels, tick labels, legends, annotations, contour labels)
  is at least 8 pt at the rendered size: a figure wider than the book's text column is
  scaled down to it, and its fonts with it;
* a legend inside the axes covers no drawn data point, and no legend covers an axis label or
  a title;
* contour labels do not overlap one another.
"""

from __future__ import annotations

import numpy as np
import pytest

from uavtraj import reproduce

#: Width of the book's text column [in] at the figures' 100 dpi: a wider figure is scaled down to it.
COLUMN_IN = 8.0
#: Smallest font at the rendered size [pt].
MIN_PT = 8.0

IDS = [t.id for t in reproduce.targets() if t.figures]


def _texts(fig):
    from matplotlib.text import Text

    return [t for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()
            and t.get_window_extent().width > 0]


def _legends(fig):
    out = []
    for ax in fig.axes:
        leg = ax.get_legend()
        if leg is not None and leg.get_visible():
            out.append((ax, leg))
    out.extend((None, leg) for leg in fig.legends)
    return out


def _overlaps(a, b, slack: float = 1.0) -> bool:
    """Whether two display boxes overlap by more than ``slack`` px in both directions."""
    return (min(a.x1, b.x1) - max(a.x0, b.x0) > slack) and (min(a.y1, b.y1) - max(a.y0, b.y0) > slack)


def _data_points(ax) -> np.ndarray:
    """The display coordinates of every drawn vertex of the axes' lines and point collections."""
    pts = []
    for ln in ax.lines:
        if not ln.get_visible():
            continue
        xy = np.asarray(ln.get_xydata(), dtype=float)
        if xy.size:
            pts.append(ln.get_transform().transform(xy))
    for c in ax.collections:
        offs = np.asarray(c.get_offsets(), dtype=float)
        if c.get_visible() and offs.size and type(c).__name__ == "PathCollection":
            pts.append(c.get_offset_transform().transform(offs))
    if not pts:
        return np.zeros((0, 2))
    P = np.vstack(pts)
    return P[np.all(np.isfinite(P), axis=1)]


def _check(name: str, fig) -> list[str]:
    bad: list[str] = []
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig.set_dpi(100)
    canvas = FigureCanvasAgg(fig)
    fig.draw_without_rendering()                      # lays the figure out as the book renders it
    renderer = canvas.get_renderer()
    scale = min(1.0, COLUMN_IN / fig.get_figwidth())
    for t in _texts(fig):
        pt = t.get_fontsize() * scale
        if pt < MIN_PT - 1e-9:
            bad.append(f"{name}: text {t.get_text()[:30]!r} at {pt:.1f} pt")
    for ax, leg in _legends(fig):
        box = leg.get_window_extent(renderer)
        owners = [ax] if ax is not None else list(fig.axes)
        for a in owners:
            labels = [a.xaxis.label, a.yaxis.label, a.title]
            for lab in labels:
                if lab.get_visible() and lab.get_text() and _overlaps(box, lab.get_window_extent(renderer)):
                    bad.append(f"{name}: legend over {lab.get_text()[:30]!r}")
            inside = a.get_window_extent(renderer)
            if ax is not None and _overlaps(box, inside, slack=2.0):
                P = _data_points(a)
                shrunk = box.padded(-1.0)
                hit = (P[:, 0] > shrunk.x0) & (P[:, 0] < shrunk.x1) & (P[:, 1] > shrunk.y0) & (P[:, 1] < shrunk.y1)
                if hit.any():
                    bad.append(f"{name}: legend covers {int(hit.sum())} data points")
    for ax in fig.axes:
        labels = [t for c in ax.collections for t in getattr(c, "labelTexts", [])]
        boxes = [t.get_window_extent(renderer) for t in labels if t.get_visible()]
        for i in range(len(boxes)):
            for j in range(i):
                if _overlaps(boxes[i], boxes[j]):
                    bad.append(f"{name}: contour labels {labels[i].get_text()!r} and {labels[j].get_text()!r} overlap")
    return bad


@pytest.mark.parametrize("tid", IDS)
def test_figures_are_readable(tid):
    res = reproduce.run(tid, "quick")
    bad = []
    for name, fig in res.figures():
        bad += _check(name, fig)
    assert not bad, "\n".join(bad)


def test_the_checks_can_fail():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4, 3))
    ax = fig.add_subplot()
    ax.plot(np.linspace(0, 1, 50), np.linspace(0, 1, 50), label="a line across the whole axes")
    ax.legend(loc="center", fontsize=6)
    ax.set_xlabel("x")
    cs = ax.contour(*np.meshgrid(np.linspace(0, 1, 20), np.linspace(0, 1, 20)), np.random.default_rng(0).random((20, 20)),
                    levels=12)
    ax.clabel(cs, fontsize=8)
    bad = _check("test", fig)
    assert any("at 6.0 pt" in b for b in bad) and any("legend covers" in b for b in bad)
    assert any("contour labels" in b for b in bad)
    wide = Figure(figsize=(16, 3))
    wide.add_subplot().set_title("t", fontsize=10)
    assert any("at 5.0 pt" in b for b in _check("wide", wide))
