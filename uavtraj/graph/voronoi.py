r"""The complete (bounded) Voronoi diagram of thesis 6.2.3 and Appendix A.

MATLAB's ``voronoin`` (and ``scipy.spatial.Voronoi``) return the *unbounded* diagram:
cells next to the border run to a node "at infinity", and some finite nodes lie far
outside the area (thesis fig. 6.1).  Appendix A repairs this in four passes
(``InftyPoints``, ``CornerPoints``, ``OutsideNodes``, ``CornerPoints``; about 1,300
lines).  Here the same result comes from one observation: reflect every site across the
four sides of a box that contains the area, and compute the ordinary diagram of the
``5N`` points.  For a point :math:`x` of the box and a reflected site :math:`q'`,
:math:`|x-q'| \ge |x-q|` (both lie on the same side of the mirror line), so the cell of
an original site in the big diagram is exactly its Voronoi cell intersected with the box
— bounded, with the border intersections and the corners as vertices, and nothing at
infinity.  The box is the area widened by a margin, so that sites *on* the border have
distinct mirror images; each cell is then clipped to the area (Sutherland–Hodgman on
four half-planes).

Examples
--------
>>> from uavtraj.scenario import Area
>>> G = bounded_voronoi([(25.0, 50.0), (75.0, 50.0)], Area(0, 100, 0, 100))
>>> G.number_of_nodes(), G.number_of_edges(), len(G.graph["cells"])
(6, 7, 2)
>>> sorted(round(cell_area(c), 6) for c in G.graph["cells"])
[5000.0, 5000.0]
"""

from __future__ import annotations

from typing import Any

import networkx as nx
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import Voronoi, cKDTree

from ..errors import ScenarioError
from ..scenario import Area, _finite_array, _finite_number, _nested

__all__ = [
    "bounded_voronoi",
    "unbounded_voronoi",
    "cell_area",
    "site_positions",
    "node_xy",
    "voronoi_residuals",
]


def site_positions(sites: Any) -> np.ndarray:
    """Horizontal site positions ``(N, 2)`` [km] from an array, Threats or a Scenario."""
    from ..scenario import Scenario, Threat

    if isinstance(sites, Scenario):
        sites = sites.threats
    if isinstance(sites, (list, tuple)) and sites and all(isinstance(t, Threat) for t in sites):
        return np.array([t.position[:2] for t in sites], dtype=float).reshape(-1, 2)
    P = _finite_array(sites, "sites", unit=" [km]", index_field=True)
    if P.size == 0:
        return P.reshape(0, 2)
    P = np.atleast_2d(P)
    if P.ndim != 2 or P.shape[1] not in (2, 3):
        raise ScenarioError(f"sites must have shape (N, 2) or (N, 3) [km], got {P.shape}", "sites")
    return np.ascontiguousarray(P[:, :2])


def _as_area(area: Any) -> Area:
    if isinstance(area, Area):
        return area
    if not (isinstance(area, (list, tuple, np.ndarray)) and len(area) == 4):
        raise ScenarioError("must be an Area or (xmin, xmax, ymin, ymax) [km]", "area")
    xmin, xmax, ymin, ymax = area
    return _nested(lambda _: Area(xmin, xmax, ymin, ymax), None, "area")


def _check_sites(P: np.ndarray, area: Area, tol: float) -> None:
    if len(P) == 0:
        raise ScenarioError("need at least one site", "sites")
    if not np.all(np.isfinite(P)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(P), axis=1))[0])
        raise ScenarioError("coordinates must be finite", f"sites[{bad}]")
    out = ((P[:, 0] < area.xmin - tol) | (P[:, 0] > area.xmax + tol)
           | (P[:, 1] < area.ymin - tol) | (P[:, 1] > area.ymax + tol))
    if np.any(out):
        i = int(np.flatnonzero(out)[0])
        raise ScenarioError(
            f"{tuple(P[i])} lies outside the area x in [{area.xmin}, {area.xmax}], y in [{area.ymin}, {area.ymax}] "
            "[km]; drop it or enlarge the area", f"sites[{i}]")
    pairs = cKDTree(P).query_pairs(tol, output_type="ndarray")
    if len(pairs):
        i, j = sorted(pairs[0])
        d = float(np.hypot(*(P[j] - P[i])))
        raise ScenarioError(f"{tuple(P[j].tolist())} is {d:.3g} km from sites[{i}] at {tuple(P[i].tolist())}, within "
                            f"the node tolerance {tol:.3g} km (a duplicate); remove one of them or pass a smaller tol",
                            f"sites[{j}]")


def _clip_box(poly: np.ndarray, area: Area) -> np.ndarray:
    """Sutherland–Hodgman clip of a convex polygon (k, 2) to the area rectangle."""
    for axis, bound, keep_ge in ((0, area.xmin, True), (0, area.xmax, False),
                                 (1, area.ymin, True), (1, area.ymax, False)):
        if len(poly) == 0:
            break
        s = poly[:, axis] - bound if keep_ge else bound - poly[:, axis]
        inside = s >= 0
        if inside.all():
            continue
        nxt = np.roll(np.arange(len(poly)), -1)
        out = []
        for i in range(len(poly)):
            j = nxt[i]
            if inside[i]:
                out.append(poly[i])
            if inside[i] != inside[j]:
                t = s[i] / (s[i] - s[j])
                q = poly[i] + t * (poly[j] - poly[i])
                q[axis] = bound  # exactly on the border
                out.append(q)
        poly = np.array(out).reshape(-1, 2)
    return poly


def cell_area(poly: Any) -> float:
    """Area of a simple polygon ``(k, 2)`` by the shoelace formula [km^2] (positive if CCW)."""
    p = _finite_array(poly, "poly", dims=(2,), unit=" [km]")
    if p.ndim != 2:
        raise ScenarioError(f"must have shape (k, 2) [km], got {p.shape}", "poly")
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def bounded_voronoi(sites: Any, area: Any, *, tol: float | None = None) -> nx.Graph:
    """Complete Voronoi diagram of ``sites`` restricted to ``area`` (thesis 6.2.3, Appendix A).

    Parameters
    ----------
    sites : array_like (N, 2|3), sequence of Threat, or Scenario
        Site (threat) positions [km]; only x, y are used.  Sites must lie in the area
        (on the border is allowed) and be distinct.
    area : Area or (xmin, xmax, ymin, ymax)
        Rectangle [km].
    tol : float, optional
        Distance below which two points are the same node [km], > 0; default
        ``1e-9 * max(width, height)`` (at most 2 m: an :class:`~uavtraj.scenario.Area`
        spans at most 2e6 km).

    Returns
    -------
    networkx.Graph
        Nodes ``0..n-1`` with attributes ``pos`` (x, y) [km] and ``border`` (bool);
        edges with ``sites`` (the two sites the edge separates; ``(i, -1)`` on the
        border) and ``border``.  Graph attributes: ``cells`` (one closed polygon per
        site, an ``(k, 2)`` array of vertices in counter-clockwise order, the first not
        repeated), ``cell_nodes`` (the same as node ids), ``sites`` (N, 2), ``area``,
        ``xy`` (n, 2) node positions and ``tol``.

    Raises
    ------
    ScenarioError
        No site, a site outside the area, a duplicate site or non-finite coordinates.

    Notes
    -----
    The cells partition the area exactly: their areas sum to the area's, every site
    lies inside its own cell, every interior node is equidistant from (at least) three
    nearest sites and every node on an interior edge from two.  One, two, three and
    collinear sites need no special case (the mirror images are never collinear).
    """
    area = _as_area(area)
    P = site_positions(sites)
    scale = max(area.width, area.height)
    tol = 1e-9 * scale if tol is None else _finite_number(tol, "tol", low=0.0, strict=True, unit=" [km]")
    _check_sites(P, area, tol)
    polys = _clipped_cells(P, area, scale)
    ids, xy = _merged_vertices(polys, area, tol)
    counts = np.array([len(p) for p in polys])
    cells, cell_nodes, edges = _cells_and_edges(ids, counts, xy)
    on_border = ((np.abs(xy[:, 0] - area.xmin) <= tol) | (np.abs(xy[:, 0] - area.xmax) <= tol)
                 | (np.abs(xy[:, 1] - area.ymin) <= tol) | (np.abs(xy[:, 1] - area.ymax) <= tol))
    G = nx.Graph()
    G.add_nodes_from((k, {"pos": (float(x), float(y)), "border": bool(bd)})
                     for k, (x, y), bd in zip(range(len(xy)), xy, on_border))
    G.add_edges_from((int(u), int(v), {"sites": (int(p), int(q)), "border": bool(q < 0)}) for u, v, p, q in edges)
    G.graph.update(cells=cells, cell_nodes=cell_nodes, sites=P, area=area, xy=xy, tol=tol)
    return G


def _clipped_cells(P: np.ndarray, area: Area, scale: float) -> list[np.ndarray]:
    """Voronoi cell of each site, counter-clockwise and clipped to the area [km].

    The sites are mirrored about the four sides of a box padded by a quarter of the area's
    larger side, so that every cell of a real site is bounded (Appendix A)."""
    pad = 0.25 * scale
    lo = np.array([area.xmin - pad, area.ymin - pad])
    hi = np.array([area.xmax + pad, area.ymax + pad])
    mirrors = [P]
    for axis in (0, 1):
        for bound in (lo[axis], hi[axis]):
            Q = P.copy()
            Q[:, axis] = 2.0 * bound - Q[:, axis]
            mirrors.append(Q)
    vor = Voronoi(np.concatenate(mirrors))
    inside_tol = 1e-12 * scale
    polys: list[np.ndarray] = []
    for i in range(len(P)):
        reg = vor.regions[vor.point_region[i]]
        V = vor.vertices[reg]
        ang = np.arctan2(V[:, 1] - P[i, 1], V[:, 0] - P[i, 0])
        V = V[np.argsort(ang)]  # convex cell around its site: counter-clockwise
        if (V[:, 0].min() < area.xmin - inside_tol or V[:, 0].max() > area.xmax + inside_tol
                or V[:, 1].min() < area.ymin - inside_tol or V[:, 1].max() > area.ymax + inside_tol):
            V = _clip_box(V, area)
        polys.append(V)
    return polys


def _merged_vertices(polys: list[np.ndarray], area: Area, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """Node id of every cell vertex (in the order of ``polys``) and the node positions [km].

    Vertices within ``tol`` of each other (shared clip points, degenerate Qhull vertices)
    are one node, numbered in the order of first appearance and placed at that first
    vertex; coordinates within ``tol`` of a side are put on it."""
    allv = np.concatenate(polys)
    for axis, (a, b) in enumerate(((area.xmin, area.xmax), (area.ymin, area.ymax))):
        allv[np.abs(allv[:, axis] - a) <= tol, axis] = a
        allv[np.abs(allv[:, axis] - b) <= tol, axis] = b
    pairs = cKDTree(allv).query_pairs(tol, output_type="ndarray")
    m = len(allv)
    if len(pairs):
        adj = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(m, m))
        _, comp = connected_components(adj, directed=False)
    else:
        comp = np.arange(m)
    # renumber components in first-appearance order; the representative is the first vertex
    uniq, first = np.unique(comp, return_index=True)
    order = np.argsort(first)
    new_id = np.empty(len(uniq), dtype=int)
    new_id[order] = np.arange(len(uniq))
    return new_id[np.searchsorted(uniq, comp)], allv[np.sort(first)]


def _cells_and_edges(ids: np.ndarray, counts: np.ndarray, xy: np.ndarray):
    """Cells as polygons and node lists, and the edges ``(u, v, site, other site or -1)``.

    Each edge is listed by one (border: the other site is -1) or two (interior) cells."""
    cell_nodes: list[list[int]] = []
    cells: list[np.ndarray] = []
    tails, heads, owner = [], [], []
    starts = np.concatenate([[0], np.cumsum(counts)])
    for i in range(len(counts)):
        c = ids[starts[i]:starts[i + 1]]
        keep = c != np.roll(c, 1)  # drop repeated consecutive nodes (cyclic)
        c = c[keep] if keep.any() else c[:1]
        cell_nodes.append(c.tolist())
        cells.append(xy[c])
        tails.append(c)
        heads.append(np.roll(c, -1))
        owner.append(np.full(len(c), i))
    t = np.concatenate(tails)
    h = np.concatenate(heads)
    own = np.concatenate(owner)
    a, b = np.minimum(t, h), np.maximum(t, h)
    key = a * len(xy) + b
    order = np.argsort(key, kind="stable")
    key, a, b, own = key[order], a[order], b[order], own[order]
    first = np.concatenate([[True], key[1:] != key[:-1]])
    grp = np.cumsum(first) - 1
    ng = int(grp[-1]) + 1
    s1 = np.full(ng, -1)
    s2 = np.full(ng, -1)
    s1[grp[first]] = own[first]
    second = ~first
    s2[grp[second]] = own[second]
    return cells, cell_nodes, zip(a[first], b[first], s1, s2)


def node_xy(G: nx.Graph) -> np.ndarray:
    """Node positions ``(n, 2)`` [km] of a graph whose nodes are ``0..n-1`` with ``pos``."""
    xy = G.graph.get("xy")
    if xy is not None and len(xy) == G.number_of_nodes():
        return xy
    return np.array([G.nodes[k]["pos"][:2] for k in range(G.number_of_nodes())], dtype=float)


def unbounded_voronoi(sites: Any, *, far: float | None = None) -> dict[str, np.ndarray]:
    """The ordinary (unbounded) diagram, as ``voronoin`` / scipy give it (thesis figs. 6.1, 6.4, 6.6).

    Parameters
    ----------
    sites : array_like (N, 2|3) or Threats
        [km]; at least 3 sites not all on a line (Qhull's requirement).
    far : float, optional
        Length of the drawn infinite rays [km]; default twice the sites' spread.

    Returns
    -------
    dict
        ``vertices`` (V, 2) finite Voronoi nodes; ``finite`` (F, 2, 2) finite edges;
        ``rays`` (R, 2, 2) edges to infinity, from their finite node to a point ``far``
        away along the ray (the "infinity nodes" of 6.2.2); ``delaunay`` (T, 3) site
        indices of the Delaunay triangles (fig. 6.2).
    """
    from scipy.spatial import Delaunay

    P = site_positions(sites)
    if len(P) < 3:
        raise ScenarioError("the unbounded diagram needs at least 3 sites", "sites")
    vor = Voronoi(P)
    center = P.mean(axis=0)
    span = float(np.ptp(P, axis=0).max())
    far = 2.0 * span if far is None else _finite_number(far, "far", low=0.0, strict=True, unit=" [km]")
    finite, rays = [], []
    for (p, q), rv in zip(vor.ridge_points, vor.ridge_vertices):
        rv = np.asarray(rv)
        if np.all(rv >= 0):
            finite.append(vor.vertices[rv])
            continue
        i = rv[rv >= 0][0]
        tang = P[q] - P[p]
        tang = tang / np.linalg.norm(tang)
        normal = np.array([-tang[1], tang[0]])
        mid = 0.5 * (P[p] + P[q])
        direction = np.sign(np.dot(mid - center, normal)) * normal
        rays.append([vor.vertices[i], vor.vertices[i] + direction * far])
    return {"vertices": vor.vertices.copy(), "finite": np.array(finite).reshape(-1, 2, 2),
            "rays": np.array(rays).reshape(-1, 2, 2), "delaunay": Delaunay(P).simplices.copy()}


def voronoi_residuals(G: nx.Graph) -> dict[str, float]:
    """Independent checks of a bounded diagram (brute-force distances to all sites).

    Returns
    -------
    dict
        ``area_error``: |sum of cell areas - box area| / box area; ``node_equidistance``:
        the largest spread, over interior nodes, of the distances to the three nearest
        sites [km]; ``edge_equidistance``: the largest |d1 - d2| at the midpoints of
        interior edges between the two sites they separate [km], and ``edge_nearest``:
        how much closer any other site is to such a midpoint [km] (0 if none);
        ``site_outside``: number of sites outside their own cell (a site on the border lies
        on its cell's boundary, which counts as inside).
    """
    area: Area = G.graph["area"]
    P = G.graph["sites"]
    xy = node_xy(G)
    cells = G.graph["cells"]
    tot = sum(cell_area(c) for c in cells)
    box = area.width * area.height
    D = np.linalg.norm(xy[:, None, :] - P[None, :, :], axis=-1)
    Ds = np.sort(D, axis=1)
    interior = ~np.array([G.nodes[k]["border"] for k in range(len(xy))])
    k3 = min(3, len(P))
    node_eq = float(np.max(Ds[interior, k3 - 1] - Ds[interior, 0])) if interior.any() and len(P) >= 3 else 0.0
    e = [(u, v, d["sites"]) for u, v, d in G.edges(data=True) if not d["border"]]
    if e:
        U = np.array([[u, v] for u, v, _ in e])
        S = np.array([s for *_, s in e])
        mid = 0.5 * (xy[U[:, 0]] + xy[U[:, 1]])
        d1 = np.linalg.norm(mid - P[S[:, 0]], axis=1)
        d2 = np.linalg.norm(mid - P[S[:, 1]], axis=1)
        dmin = np.min(np.linalg.norm(mid[:, None] - P[None], axis=-1), axis=1)
        edge_eq = float(np.max(np.abs(d1 - d2)))
        edge_near = float(np.max(np.minimum(d1, d2) - dmin))
    else:
        edge_eq = edge_near = 0.0
    tol = G.graph.get("tol", 0.0)
    outside = 0
    for i, c in enumerate(cells):  # convex, counter-clockwise: the site is left of every side
        d = np.roll(c, -1, axis=0) - c
        w = P[i] - c
        cross = (d[:, 0] * w[:, 1] - d[:, 1] * w[:, 0]) / np.maximum(np.linalg.norm(d, axis=1), 1e-300)
        outside += int(np.any(cross < -tol))
    return {"area_error": abs(tot - box) / box, "node_equidistance": node_eq, "edge_equidistance": edge_eq,
            "edge_nearest": edge_near, "site_outside": int(outside)}
