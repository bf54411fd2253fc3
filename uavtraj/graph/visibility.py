"""Visibility graph of threat polygons (method M2 of thesis 6.6).

Each threat's nominal-range disc is replaced by a regular polygon drawn *outside* the
circle (circumscribed, plus an optional margin), so every polygon edge is clear of the
disc.  The nodes are the polygon vertices that lie in the area and outside every other
polygon, plus the start and the goal; two nodes are joined when the segment between
them does not enter the interior of any polygon (tested with a shapely STRtree against
polygons shrunk by a hair, so edges along a polygon side and through its vertices stay).
The visibility graph contains the shortest obstacle-avoiding path; with the exposure or
risk costs of :mod:`uavtraj.graph.costs` Dijkstra then picks the least-cost path among
its edges.

Examples
--------
>>> import numpy as np
>>> polys = threat_polygons([(50.0, 50.0)], [10.0], sides=8)
>>> G = visibility_graph(polys, [(20.0, 50.0), (80.0, 50.0)])
>>> G.graph["source"], G.graph["target"], G.number_of_nodes()
(8, 9, 10)
>>> G.has_edge(8, 9)  # the straight line crosses the polygon
False
"""

from __future__ import annotations

from typing import Any, Sequence

import networkx as nx
import numpy as np

from ..errors import ScenarioError
from ..scenario import _count, _finite_array, _finite_number

__all__ = ["threat_polygons", "visibility_graph"]


def threat_polygons(centres: Any, radii: Any, *, sides: int = 16, margin: float = 0.0) -> list[np.ndarray]:
    """Regular polygons circumscribed about the discs ``|x - c_i| <= R_i + margin``.

    Parameters
    ----------
    centres : array_like (M, 2|3)
        Disc centres [km] (only x, y are used).
    radii : array_like (M,)
        Nominal ranges [km].
    sides : int
        Number of sides, 3 to 10000.
    margin : float
        Extra clearance [km] added to each radius.

    Returns
    -------
    list of ndarray (sides, 2)
        Vertices counter-clockwise; the vertex radius is ``(R + margin) / cos(pi / sides)``.
    """
    sides = _count(sides, "sides", low=3, high=10_000)
    C = np.atleast_2d(_finite_array(centres, "centres", dims=(2, 3), unit=" [km]"))[:, :2]
    R = _finite_array(radii, "radii", low=0.0, unit=" [km]")
    try:
        R = np.broadcast_to(R, (len(C),))
    except ValueError:
        raise ScenarioError(f"must be one radius or one per centre ({len(C)}), got shape {R.shape}", "radii") from None
    margin = _finite_number(margin, "margin", low=0.0, unit=" [km]")
    ang = 2 * np.pi * (np.arange(sides) + 0.5) / sides
    unit = np.column_stack([np.cos(ang), np.sin(ang)])
    rho = (R + margin) / np.cos(np.pi / sides)
    return [c + r * unit for c, r in zip(C, rho)]


def visibility_graph(polygons: Sequence[np.ndarray], points: Sequence[Sequence[float]], *, area: Any = None,
                     eps: float = 1e-7) -> nx.Graph:
    """Visibility graph among convex polygons, with ``points`` (start, goal) added.

    Parameters
    ----------
    polygons : sequence of (k, 2) arrays
        Convex obstacles [km].  Polygons that contain one of ``points`` are ignored
        (recorded in the graph attribute ``ignored``): the vehicle must be able to
        leave them.
    points : sequence of (x, y[, z])
        Extra nodes [km]; the first two become ``source`` and ``target``.
    area : Area, optional
        Drop vertices outside it.
    eps : float
        Shrinking of the obstacles for the visibility test [km].

    Returns
    -------
    networkx.Graph
        Nodes ``0..n-1`` with ``pos``; the polygon vertices first, then the points.
        Graph attributes ``xy``, ``source``, ``target``, ``polygons`` (the obstacles
        used) and ``ignored``.
    """
    import shapely

    eps = _finite_number(eps, "eps", low=0.0, unit=" [km]")
    polygons = [_finite_array(p, f"polygons[{i}]", dims=(2,), unit=" [km]") for i, p in enumerate(polygons)]
    for i, p in enumerate(polygons):
        if p.ndim != 2 or len(p) < 3:
            raise ScenarioError(f"must be a polygon (k >= 3, 2) [km], got shape {p.shape}", f"polygons[{i}]")
    pts = np.array([_finite_array(p, f"points[{i}]", dims=(2, 3), unit=" [km]")[:2] for i, p in enumerate(points)],
                   dtype=float).reshape(-1, 2)
    shp = [shapely.Polygon(p) for p in polygons]
    inside = np.array([[bool(shapely.contains_xy(poly, *q)) for q in pts] for poly in shp], dtype=bool).reshape(len(shp), len(pts))
    ignored = [i for i in range(len(shp)) if inside[i].any()]
    keep = [i for i in range(len(shp)) if i not in ignored]
    obst = [shp[i] for i in keep]
    V = np.concatenate([np.asarray(polygons[i]) for i in keep]) if keep else np.zeros((0, 2))
    ok = np.ones(len(V), dtype=bool)
    if area is not None and len(V):
        ok &= (V[:, 0] >= area.xmin) & (V[:, 0] <= area.xmax) & (V[:, 1] >= area.ymin) & (V[:, 1] <= area.ymax)
    shrunk = [o.buffer(-eps) for o in obst]
    tree = shapely.STRtree(shrunk) if shrunk else None
    if tree is not None and len(V):
        hit = tree.query(shapely.points(V), predicate="intersects")
        ok[np.unique(hit[0])] = False
    xy = np.concatenate([V[ok], pts])
    n = len(xy)
    iu, ju = np.triu_indices(n, 1)
    if tree is not None and len(iu):
        lines = shapely.linestrings(np.stack([xy[iu], xy[ju]], axis=1))
        hit = tree.query(lines, predicate="intersects")
        free = np.ones(len(iu), dtype=bool)
        free[np.unique(hit[0])] = False
        iu, ju = iu[free], ju[free]
    G = nx.Graph()
    G.add_nodes_from((k, {"pos": (float(x), float(y))}) for k, (x, y) in enumerate(xy))
    G.add_edges_from(zip(iu.tolist(), ju.tolist()))
    m = int(ok.sum())
    G.graph.update(xy=xy, source=m, target=m + 1 if len(pts) > 1 else m,
                   polygons=[np.asarray(polygons[i]) for i in keep], ignored=ignored)
    return G
