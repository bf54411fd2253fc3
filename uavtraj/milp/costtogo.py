r"""Visibility-graph cost-to-go for the receding horizon (beyond the thesis).

With the thesis' terminal cost — the 1-norm to the goal (4.8.29) — a receding-horizon
plan only sees ``N dt`` seconds ahead, and a wall across the straight line to the goal
is a local minimum: along the wall the 1-norm grows in both directions (Example 2, 4.11).
Bellingham, Richards & How (2002) replace the terminal cost by a *cost-to-go*: the
length of the shortest obstacle-avoiding path from the plan's end to the goal, computed
on the visibility graph of the obstacles' corners.  This module does the graph part:

* the obstacles are the (enlarged) threat boxes, inflated by a small ``margin`` so their
  corners lie outside the MILP's boxes;
* the UAV's position is moved out of any inflated box it is in (a UAV sliding along a
  soft wall is inside the inflation), to the nearest side;
* the shortest path from there to the goal is found on the visibility graph
  (:func:`uavtraj.graph.visibility.visibility_graph` for the corners and the goal, plus
  the sight lines from the UAV);
* the *aim point* is the first vertex of that path, or a later one while the UAV is
  within ``reach`` (``v_max N dt``: the plan can get there within the horizon) of it.

The planner then uses the 1-norm to the aim point as its terminal (and stage) cost; the
remaining graph length from the aim point to the goal is a constant of each step's MILP
and does not change its argmin.

Units: km throughout (the planner converts).

Examples
--------
One 10 km box between a UAV and its goal: the aim is the nearer corner, inflated by 0.5 km.

>>> import numpy as np
>>> rects = np.array([[45.0, 55.0, 40.0, 60.0]])
>>> a = aim_points([[20.0, 52.0]], [[80.0, 50.0]], rects, reach=3.0, margin=0.5)
>>> a.aim[0].tolist(), round(float(a.remaining[0]), 4)
([44.5, 60.5], 37.6552)
>>> a = aim_points([[44.0, 59.0]], [[80.0, 50.0]], rects, reach=3.0, margin=0.5)  # within reach: the next corner
>>> a.aim[0].tolist()
[55.5, 60.5]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ScenarioError

__all__ = ["AimPoints", "aim_points", "push_outside", "rect_polygons"]


@dataclass
class AimPoints:
    """Aim points of a set of vehicles.

    Attributes
    ----------
    aim : ndarray (NV, 2)
        Aim point of each vehicle [km].
    remaining : ndarray (NV,)
        Graph length from the aim point to the goal [km] (0 when aiming at the goal).
    cost_to_go : ndarray (NV,)
        Shortest graph length from the vehicle to the goal [km] (inf without a path).
    paths : list of ndarray (k, 2)
        The shortest paths, from the (pushed-out) vehicle position to the goal [km].
    """

    aim: np.ndarray
    remaining: np.ndarray
    cost_to_go: np.ndarray
    paths: list


def rect_polygons(rects: Any, margin: float = 0.0) -> list[np.ndarray]:
    """Axis-aligned rectangles ``[xmin, xmax, ymin, ymax]`` as counter-clockwise polygons.

    Parameters
    ----------
    rects : array_like (B, 4)
        Rectangles [km].
    margin : float
        Inflation of every side [km] (>= 0).

    Returns
    -------
    list of ndarray (4, 2)
    """
    R = np.asarray(rects, dtype=float).reshape(-1, 4)
    if margin < 0 or not np.isfinite(margin):
        raise ScenarioError(f"must be a finite distance >= 0 [km], got {margin!r}", "margin")
    R = R + margin * np.array([-1.0, 1.0, -1.0, 1.0])
    return [np.array([[a, c], [b, c], [b, d], [a, d]]) for a, b, c, d in R]


def push_outside(p: Any, rects: Any, *, passes: int = 8) -> np.ndarray:
    """Move a point out of every rectangle it is strictly inside, each time to the nearest side.

    Parameters
    ----------
    p : array_like (2,)
        Point [km].
    rects : array_like (B, 4)
        ``[xmin, xmax, ymin, ymax]`` [km] (already inflated).
    passes : int
        Sweeps over the rectangles (overlapping rectangles can push a point into another).

    Returns
    -------
    ndarray (2,)
        The point, on the boundary of the rectangles it was in (unchanged when outside all).

    Examples
    --------
    >>> push_outside([1.0, 4.5], [[0.0, 10.0, 0.0, 5.0]]).tolist()
    [1.0, 5.0]
    """
    q = np.asarray(p, dtype=float)[:2].copy()
    R = np.asarray(rects, dtype=float).reshape(-1, 4)
    for _ in range(passes):
        moved = False
        for a, b, c, d in R:
            if a < q[0] < b and c < q[1] < d:
                moves = np.array([q[0] - a, b - q[0], q[1] - c, d - q[1]])
                k = int(np.argmin(moves))
                q[k // 2] = (a, b, c, d)[k]
                moved = True
        if not moved:
            break
    return q


class _Graph:
    """Visibility graph among inflated rectangles and a goal, reusable for many start points."""

    def __init__(self, rects: np.ndarray, goal: np.ndarray, margin: float, area: Any, eps: float = 1e-7):
        import shapely

        from ..graph.visibility import visibility_graph

        self.rects = np.asarray(rects, dtype=float).reshape(-1, 4) + margin * np.array([-1.0, 1.0, -1.0, 1.0])
        polys = rect_polygons(rects, margin)
        # the goal as both points (visibility_graph wants a source and a target)
        G = visibility_graph(polys, [goal, goal], area=area, eps=eps)
        self.xy = np.asarray(G.graph["xy"])[:-1]                  # corners, then the goal (once)
        self.goal_node = len(self.xy) - 1
        n = len(self.xy)
        W = np.full((n, n), np.inf)
        for i, j in G.edges():
            if i < n and j < n:
                W[i, j] = W[j, i] = float(np.hypot(*(self.xy[i] - self.xy[j])))
        np.fill_diagonal(W, 0.0)
        # distances of every corner to the goal on the graph (Dijkstra from the goal)
        from scipy.sparse.csgraph import dijkstra

        finite = np.where(np.isfinite(W), W, 0.0)
        self.to_goal, self.pred = dijkstra(finite, directed=False, indices=self.goal_node, return_predecessors=True)
        kept = [shapely.Polygon(p) for p in G.graph["polygons"]]
        self.tree = shapely.STRtree([o.buffer(-eps) for o in kept]) if kept else None
        self.eps = eps

    def visible_from(self, p: np.ndarray) -> np.ndarray:
        """Which graph nodes the point sees (bool, (n,))."""
        import shapely

        vis = np.ones(len(self.xy), dtype=bool)
        if self.tree is None:
            return vis
        lines = shapely.linestrings(np.stack([np.broadcast_to(p, self.xy.shape), self.xy], axis=1))
        hit = self.tree.query(lines, predicate="intersects")
        vis[np.unique(hit[0])] = False
        return vis

    def path(self, p: np.ndarray) -> tuple[np.ndarray, float]:
        """Shortest path from ``p`` to the goal (k, 2) [km] and its length (inf, ``[p, goal]`` without one)."""
        vis = self.visible_from(p)
        d = np.hypot(*(self.xy - p).T) + self.to_goal
        d[~vis] = np.inf
        k = int(np.argmin(d))
        if not np.isfinite(d[k]):
            return np.array([p, self.xy[self.goal_node]]), float("inf")
        nodes = [k]
        while nodes[-1] != self.goal_node:
            nodes.append(int(self.pred[nodes[-1]]))
        return np.vstack([p[None], self.xy[nodes]]), float(d[k])


def aim_points(positions: Any, goals: Any, rects: Any, *, reach: float, margin: float = 0.5,
               area: Any = None, cache: dict | None = None) -> AimPoints:
    """Aim points of the visibility-graph cost-to-go for vehicles at ``positions``.

    Parameters
    ----------
    positions : array_like (NV, 2)
        Vehicle positions [km].
    goals : array_like (NV, 2)
        Goals [km].
    rects : array_like (B, 4)
        Obstacle boxes ``[xmin, xmax, ymin, ymax]`` [km] (the MILP's boxes).
    reach : float
        Distance the plan covers within its horizon, ``v_max N dt`` [km]: path vertices
        nearer than this are skipped (aim further).
    margin : float
        Inflation of the boxes for the graph [km], so the corners are outside the MILP's
        boxes.
    area : Area, optional
        Drop corners outside it.
    cache : dict, optional
        Graphs of earlier calls, keyed by boxes, goal and margin (a planner passes one
        dict for all its steps: with fixed threats the graph is built once per goal).

    Returns
    -------
    AimPoints
        Without any path to the goal (boxed in) a vehicle aims at the goal itself.
    """
    P = np.asarray(positions, dtype=float).reshape(-1, 2)
    Gs = np.asarray(goals, dtype=float).reshape(-1, 2)
    if Gs.shape != P.shape:
        raise ScenarioError(f"need one goal per position, got {Gs.shape} for {P.shape}", "goals")
    if not (np.isfinite(reach) and reach >= 0):
        raise ScenarioError(f"must be a finite distance >= 0 [km], got {reach!r}", "reach")
    R = np.asarray(rects, dtype=float).reshape(-1, 4)
    graphs: dict = {} if cache is None else cache
    aim = np.zeros_like(P)
    remaining = np.zeros(len(P))
    ctg = np.zeros(len(P))
    paths: list = []
    for j, (p, g) in enumerate(zip(P, Gs)):
        key = (R.tobytes(), g.tobytes(), float(margin))
        if key not in graphs:
            graphs[key] = _Graph(R, g, margin, area)
        gr = graphs[key]
        q = push_outside(p, gr.rects)
        path, length = gr.path(q)
        paths.append(path)
        ctg[j] = length + float(np.hypot(*(q - p)))
        k = 1
        while k < len(path) - 1 and np.hypot(*(path[k] - p)) <= reach:
            k += 1
        aim[j] = path[k]
        seg = np.hypot(*np.diff(path[k:], axis=0).T) if len(path) - k > 1 else np.zeros(0)
        remaining[j] = float(seg.sum()) if np.isfinite(length) else 0.0
    return AimPoints(aim, remaining, ctg, paths)

