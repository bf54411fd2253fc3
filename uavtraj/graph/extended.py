"""The extended Voronoi graph (thesis 6.2.4, Appendix A ``augment``).

The start and the goal are joined to the cell they lie in (the cell of their nearest
site) by the perpendiculars to each edge of that cell: the foot of the perpendicular
becomes a node that splits the edge, and an access edge joins it to the start (goal).
Feet that fall outside their edge are dropped, as ``augment`` does (a convex cell always
keeps at least one: the nearest boundary point is such a foot).

Examples
--------
>>> from uavtraj.scenario import Area
>>> from uavtraj.graph.voronoi import bounded_voronoi
>>> G = bounded_voronoi([(25.0, 50.0), (75.0, 50.0)], Area(0, 100, 0, 100))
>>> H = extended_graph(G, (10.0, 50.0), (90.0, 50.0))
>>> H.graph["source"], H.graph["target"], H.number_of_nodes()
(6, 7, 15)
"""

from __future__ import annotations

from typing import Any, Sequence

import networkx as nx
import numpy as np

from ..errors import ScenarioError
from ..scenario import _finite_array
from .voronoi import node_xy

__all__ = ["extended_graph", "containing_cell"]


def containing_cell(G: nx.Graph, point: Sequence[float]) -> int:
    """Index of the cell (site) that contains ``point`` = (x, y[, z]) [km]: its nearest site."""
    P = G.graph["sites"]
    p = _finite_array(point, "point", dims=(2, 3), unit=" [km]")
    if p.ndim != 1:
        raise ScenarioError(f"must be one point (x, y[, z]) [km], got shape {p.shape}", "point")
    p = p[:2]
    return int(np.argmin(np.sum((P - p) ** 2, axis=1)))


def extended_graph(G: nx.Graph, start: Sequence[float], goal: Sequence[float]) -> nx.Graph:
    """Copy of a bounded Voronoi graph with the start and the goal joined to it (6.2.4).

    Parameters
    ----------
    G : networkx.Graph
        From :func:`~uavtraj.graph.voronoi.bounded_voronoi`.
    start, goal : sequence of float
        (x, y[, z]) [km], inside the area.

    Returns
    -------
    networkx.Graph
        Nodes ``0..n+1+f``: the Voronoi nodes, then the start (graph attribute
        ``source``), the goal (``target``) and the feet of the perpendiculars; access
        edges carry ``access=True``.  ``xy`` is updated; ``cells`` are shared with ``G``.

    Raises
    ------
    ScenarioError
        A point outside the area.
    """
    area = G.graph["area"]
    tol = G.graph["tol"]
    xy = list(node_xy(G))
    H = G.copy()
    H.graph = dict(G.graph)
    n = len(xy)
    ends = []
    for name, p in (("start", start), ("goal", goal)):
        q = _finite_array(p, name, dims=(2, 3), unit=" [km]")[..., :2]
        if q.shape != (2,) or not area.contains(q):
            raise ScenarioError(f"{tuple(np.asarray(p).tolist())} must be a finite point in the area [km]", name)
        ends.append(q)
    s_id, t_id = n, n + 1
    for k, q in zip((s_id, t_id), ends):
        H.add_node(k, pos=(float(q[0]), float(q[1])), border=False, role="source" if k == s_id else "target")
        xy.append(q)
    splits: dict[tuple[int, int], list[tuple[float, int]]] = {}
    links: list[tuple[int, int]] = []
    for k, q in zip((s_id, t_id), ends):
        c = np.asarray(G.graph["cell_nodes"][containing_cell(G, q)])
        a, b = c, np.roll(c, -1)
        A, B = np.asarray(xy)[a], np.asarray(xy)[b]
        d = B - A
        L2 = np.einsum("ij,ij->i", d, d)
        t = np.einsum("ij,ij->i", q - A, d) / np.where(L2 > 0, L2, 1.0)
        L = np.sqrt(L2)
        slack = tol / np.where(L > 0, L, 1.0)
        for ai, bi, ti, si in zip(a, b, t, slack):
            if ti < -si or ti > 1 + si:
                continue  # the foot falls outside this edge: dropped, as `augment` does
            if ti <= si:
                links.append((k, int(ai)))
            elif ti >= 1 - si:
                links.append((k, int(bi)))
            else:
                key, tt = ((int(ai), int(bi)), ti) if ai < bi else ((int(bi), int(ai)), 1.0 - ti)
                same = [f for t0, f in splits.get(key, []) if abs(t0 - tt) <= si]
                if same:  # start and goal drop the same foot on a shared edge
                    links.append((k, same[0]))
                    continue
                foot = len(xy)
                f = xy[key[0]] + tt * (xy[key[1]] - xy[key[0]])
                xy.append(f)
                H.add_node(foot, pos=(float(f[0]), float(f[1])), border=bool(G.edges[key]["border"]), role="foot")
                splits.setdefault(key, []).append((tt, foot))
                links.append((k, foot))
    for (u, v), pts in splits.items():
        attrs = dict(G.edges[u, v])
        H.remove_edge(u, v)
        chain = [u] + [f for _, f in sorted(pts)] + [v]
        H.add_edges_from((p, q, dict(attrs)) for p, q in zip(chain[:-1], chain[1:]))
    H.add_edges_from((k, m, {"sites": (-1, -1), "border": False, "access": True}) for k, m in links)
    H.graph.update(xy=np.asarray(xy), source=s_id, target=t_id)
    return H
