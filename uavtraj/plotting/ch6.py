"""Figures of thesis chapter 6 (Voronoi diagrams, edge costs, graph paths, LCLR).

Every figure takes the sites, diagram arrays and paths [km] it draws; the registry targets
of :mod:`uavtraj.reproduce.ch6_graph` adapt their results to these arguments.  ``area`` is
``(xmin, xmax, ymin, ymax)`` [km].

>>> import numpy as np
>>> sites = np.array([[1.0, 1.0], [3.0, 1.0], [2.0, 3.0]])
>>> fig, ax = fig_6_2(sites, np.array([[0, 1, 2]]), (0.0, 4.0, 0.0, 4.0))
>>> ax.get_title(), np.array_equal(ax.lines[-2].get_xydata(), sites)
('Delaunay triangulation, 3 threats', True)
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from ._common import draw_threats, fig_ax

__all__ = ["fig_6_1", "fig_6_2", "fig_6_3", "fig_6_4", "fig_6_5", "fig_6_6", "fig_6_7", "fig_6_8", "fig_6_9",
           "fig_6_9_3d", "lclr_pareto", "lclr_paths", "draw_bounded", "draw_unbounded"]


def _frame(ax: Any, area: Any, pad: float = 0.0) -> None:
    xmin, xmax, ymin, ymax = (float(v) for v in area)
    ax.plot([xmin, xmax, xmax, xmin, xmin], [ymin, ymin, ymax, ymax, ymin], color="0.3", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    if pad:
        ax.set_xlim(xmin - pad, xmax + pad)
        ax.set_ylim(ymin - pad, ymax + pad)


def draw_unbounded(ax: Any, sites: Any, vertices: Any, finite: Any, rays: Any) -> None:
    """Finite edges (solid), edges to infinity (dashed rays), nodes and sites of an unbounded diagram.

    Parameters
    ----------
    sites : array (n, 2)
        The Voronoi sites (threats) [km].
    vertices : array (m, 2)
        The finite Voronoi nodes [km].
    finite, rays : array (k, 2, 2)
        Finite edges and the drawn part of the edges to infinity, as segments [km].
    """
    from matplotlib.collections import LineCollection

    ax.add_collection(LineCollection(np.asarray(finite), colors="tab:blue", linewidths=0.9))
    ax.add_collection(LineCollection(np.asarray(rays), colors="tab:blue", linewidths=0.9, linestyles="--"))
    V = np.asarray(vertices)
    ax.plot(V[:, 0], V[:, 1], "o", color="tab:blue", ms=2.5)
    P = np.asarray(sites)
    ax.plot(P[:, 0], P[:, 1], "+", color="tab:red", ms=6, mew=1.5)


def draw_bounded(ax: Any, sites: Any, xy: Any, edges: Any, border: Any, *, color: str = "tab:blue",
                 border_color: str = "0.55") -> None:
    """Edges (border edges grey), nodes and sites of a bounded diagram.

    Parameters
    ----------
    sites : array (n, 2)
        The Voronoi sites [km].
    xy : array (m, 2)
        The nodes [km].
    edges : array (k, 2) of int
        Node indices of each edge.
    border : array (k,) of bool
        Whether each edge lies on the border of the area.
    """
    from matplotlib.collections import LineCollection

    xy = np.asarray(xy)
    E = np.asarray(edges, dtype=int).reshape(-1, 2)
    bd = np.asarray(border, dtype=bool)
    ax.add_collection(LineCollection(xy[E[~bd]], colors=color, linewidths=0.9))
    ax.add_collection(LineCollection(xy[E[bd]], colors=border_color, linewidths=0.9))
    ax.plot(xy[:, 0], xy[:, 1], "o", color=color, ms=2.5)
    P = np.asarray(sites)
    ax.plot(P[:, 0], P[:, 1], "+", color="tab:red", ms=6, mew=1.5)


def _unbounded_fig(sites: Any, vertices: Any, finite: Any, rays: Any, area: Any, ax: Any):
    fig, ax = fig_ax(ax, figsize=(6.0, 5.4))
    draw_unbounded(ax, sites, vertices, finite, rays)
    a = np.asarray(area, dtype=float)
    _frame(ax, a, pad=0.35 * float(a[1] - a[0]))
    ax.set_title(f"{len(sites)} threats: scipy / voronoin (incomplete)")
    return fig, ax


def _bounded_fig(sites: Any, xy: Any, edges: Any, border: Any, area: Any, ax: Any):
    fig, ax = fig_ax(ax, figsize=(6.0, 5.4))
    draw_bounded(ax, sites, xy, edges, border)
    a = np.asarray(area, dtype=float)
    _frame(ax, a, pad=0.03 * float(a[1] - a[0]))
    ax.set_title(f"{len(sites)} threats: complete Voronoi diagram")
    return fig, ax


_UNBOUNDED_DOC = """Fig. {n}: the incomplete (unbounded) Voronoi diagram of {k} threats.  Returns ``(fig, ax)``.

    Parameters
    ----------
    sites, vertices, finite, rays
        As :func:`draw_unbounded`.
    area : (xmin, xmax, ymin, ymax)
        The area [km] (its frame).
    """

_BOUNDED_DOC = """Fig. {n}: the complete (bounded) Voronoi diagram of {k} threats.  Returns ``(fig, ax)``.

    Parameters
    ----------
    sites, xy, edges, border
        As :func:`draw_bounded`.
    area : (xmin, xmax, ymin, ymax)
        The area [km] (its frame).
    """


def fig_6_1(sites: Any, vertices: Any, finite: Any, rays: Any, area: Any, ax: Any = None):
    return _unbounded_fig(sites, vertices, finite, rays, area, ax)


def fig_6_4(sites: Any, vertices: Any, finite: Any, rays: Any, area: Any, ax: Any = None):
    return _unbounded_fig(sites, vertices, finite, rays, area, ax)


def fig_6_6(sites: Any, vertices: Any, finite: Any, rays: Any, area: Any, ax: Any = None):
    return _unbounded_fig(sites, vertices, finite, rays, area, ax)


def fig_6_3(sites: Any, xy: Any, edges: Any, border: Any, area: Any, ax: Any = None):
    return _bounded_fig(sites, xy, edges, border, area, ax)


def fig_6_5(sites: Any, xy: Any, edges: Any, border: Any, area: Any, ax: Any = None):
    return _bounded_fig(sites, xy, edges, border, area, ax)


def fig_6_7(sites: Any, xy: Any, edges: Any, border: Any, area: Any, ax: Any = None):
    return _bounded_fig(sites, xy, edges, border, area, ax)


for _f, _n, _k in ((fig_6_1, "6.1", 30), (fig_6_4, "6.4", 50), (fig_6_6, "6.6", 100)):
    _f.__doc__ = _UNBOUNDED_DOC.format(n=_n, k=_k)
for _f, _n, _k in ((fig_6_3, "6.3", 30), (fig_6_5, "6.5", 50), (fig_6_7, "6.7", 100)):
    _f.__doc__ = _BOUNDED_DOC.format(n=_n, k=_k)


def fig_6_2(sites: Any, triangles: Any, area: Any, ax: Any = None):
    """Fig. 6.2: the Delaunay triangulation of the threats.

    Parameters
    ----------
    sites : array (n, 2)
        The threats [km].
    triangles : array (k, 3) of int
        Site indices of each triangle.
    area : (xmin, xmax, ymin, ymax)
        The area [km] (its frame).

    Returns
    -------
    (fig, ax)
    """
    fig, ax = fig_ax(ax, figsize=(6.0, 5.4))
    P = np.asarray(sites)
    ax.triplot(P[:, 0], P[:, 1], np.asarray(triangles), color="tab:green", lw=0.8)
    ax.plot(P[:, 0], P[:, 1], "+", color="tab:red", ms=6, mew=1.5)
    _frame(ax, area, pad=5.0)
    ax.set_title(f"Delaunay triangulation, {len(P)} threats")
    return fig, ax


def fig_6_8(a: Any, b: Any, threat: Any, ax: Any = None):
    """Fig. 6.8: the three evaluation points of eq. 6.3.1 on the edge from ``a`` to ``b`` [km].

    Returns
    -------
    (fig, ax)
    """
    fig, ax = fig_ax(ax, figsize=(6.0, 4.0))
    a, b, th = (np.asarray(v, dtype=float) for v in (a, b, threat))
    ax.plot(*np.column_stack([a, b]), color="tab:blue", lw=2)
    ax.plot(*th, "^", color="tab:red", ms=9)
    for f, lab in ((1 / 6, "L/6"), (1 / 2, "L/2"), (5 / 6, "5L/6")):
        p = a + f * (b - a)
        ax.plot(*p, "o", color="tab:blue")
        ax.plot([p[0], th[0]], [p[1], th[1]], color="tab:red", lw=0.8, ls=":")
        ax.annotate(lab, p, xytext=(-8, 8), textcoords="offset points", fontsize=8)
    ax.annotate("threat j", th, xytext=(6, -10), textcoords="offset points", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.set_title(r"$J_{t,i}=L_i\sum_j(d_{1/6}^{-4}+d_{1/2}^{-4}+d_{5/6}^{-4})$")
    return fig, ax


def fig_6_9(graph_path: Any, tuned: Any, *, sites: Any, ranges: Any, xy: Any, edges: Any, border: Any, area: Any,
            ax: Any = None):
    """Fig. 6.9: a selected Voronoi path (red) and the tuned path (magenta) over the diagram and threats.

    Parameters
    ----------
    graph_path : array (n, 2)
        Waypoints of the least-cost path in the Voronoi graph [km], from start (dot) to goal (star).
    tuned : array (m, 2)
        Waypoints after the local optimisation of 6.4.1 [km].
    sites, ranges : array (k, 2), (k,)
        Threat positions and ranges [km] (the circles; the sites of the diagram).
    xy, edges, border
        The diagram, as :func:`draw_bounded` (drawn grey).
    area : (xmin, xmax, ymin, ymax)
        The area [km].

    Returns
    -------
    (fig, ax)
    """
    fig, ax = fig_ax(ax, figsize=(6.0, 5.6))
    draw_bounded(ax, sites, xy, edges, border, color="0.6", border_color="0.8")
    draw_threats(ax, sites, ranges, lw=0.8)
    raw, tuned = np.asarray(graph_path), np.asarray(tuned)
    ax.plot(raw[:, 0], raw[:, 1], color="tab:red", lw=2, label="Voronoi path")
    ax.plot(tuned[:, 0], tuned[:, 1], color="magenta", lw=2, label="tuned path")
    ax.plot(*raw[0], "ko", ms=6)
    ax.plot(*raw[-1], "k*", ms=10)
    _frame(ax, area, pad=2.0)
    ax.legend(loc="lower right", fontsize=8)
    return fig, ax


def fig_6_9_3d(path: Any, ax: Any = None):
    """Altitude profile of a 3D path (Appendix A ``PathGen3D``): waypoints (n, 3) [km].  Returns ``(fig, ax)``."""
    fig, ax = fig_ax(ax, figsize=(6.0, 3.0))
    W = np.asarray(path)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(W[:, :2], axis=0), axis=1))])
    ax.plot(s, W[:, 2], "o-", color="tab:purple")
    ax.set_xlabel("distance along the path [km]")
    ax.set_ylabel("altitude [km]")
    ax.set_ylim(0.0, 10.5)
    return fig, ax


def lclr_pareto(front_length: Any, front_risk: Any, bounds: Any, risks: Any, ax: Any = None):
    """Risk against length: the Pareto front and the constrained solutions.

    Parameters
    ----------
    front_length, front_risk : array (n,)
        Length [km] and risk (exposure) of each efficient path.
    bounds, risks : array (k,)
        Length bounds [km] and the risk of the least-risk path under each.

    Returns
    -------
    (fig, ax)
    """
    fig, ax = fig_ax(ax, figsize=(6.0, 4.0))
    L, R = np.asarray(front_length), np.asarray(front_risk)
    ax.step(L, R, where="post", color="0.5", lw=1, label="Pareto front (one label run)")
    ax.plot(L, R, ".", color="0.4", ms=4)
    ax.plot(np.asarray(bounds), np.asarray(risks), "o", mfc="none", color="tab:blue", label="lclr_path at the bound")
    ax.set_yscale("log")
    ax.set_xlabel("length bound / path length [km]")
    ax.set_ylabel("risk (exposure)")
    ax.legend(fontsize=8)
    return fig, ax


def lclr_paths(paths: Sequence[Any], bounds: Sequence[float], *, sites: Any, ranges: Any, fictitious: Any, area: Any,
               ax: Any = None):
    """Least-risk paths for several length bounds, with real and fictitious threats.

    Parameters
    ----------
    paths : sequence of arrays (n, 2)
        The least-risk path under each bound [km] (up to three, green, orange, blue).
    bounds : sequence of float
        The length bound of each path [km].
    sites, ranges : array (k, 2), (k,)
        Real threats and their ranges [km].
    fictitious : array (m, 2)
        The fictitious (zero-strength) sites [km].
    area : (xmin, xmax, ymin, ymax)
        The area [km].

    Returns
    -------
    (fig, ax)
    """
    fig, ax = fig_ax(ax, figsize=(6.0, 5.6))
    draw_threats(ax, sites, ranges, lw=0.8)
    F = np.asarray(fictitious)
    ax.plot(F[:, 0], F[:, 1], ".", color="0.7", ms=3, label="fictitious threats")
    for P, b, c in zip(paths, bounds, ("tab:green", "tab:orange", "tab:blue")):
        P = np.asarray(P)
        ax.plot(P[:, 0], P[:, 1], color=c, lw=1.8, label=f"bound {b:.0f} km")
    _frame(ax, area, pad=2.0)
    ax.legend(loc="lower right", fontsize=8)
    return fig, ax
