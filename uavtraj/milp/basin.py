r"""Basins of the 1-norm cost: where a short look-ahead is trapped (beyond the thesis).

The receding horizon of 4.10 minimises the 1-norm ``phi(p) = |x - x_f| + |y - y_f|`` to
the goal over a plan of ``N dt`` seconds (4.8.29).  Among boxes, ``phi`` has local minima
in the free space: a UAV that has slid down into one can reach the goal only along a path
on which ``phi`` rises above its value at the minimum.  The lowest such rise is a
*mountain pass* problem:

* the **pass level** from a point ``p`` is the smallest ``c`` such that ``p`` and the goal
  lie in one connected component of the free set ``{phi <= c}``: the min over free paths
  of the max of ``phi`` along the path;
* the **basin** of ``p`` is its component of the free set ``{phi < pass level}``; its
  **floor** is the minimum of ``phi`` over the basin, and the basin's **depth** is pass
  level minus floor: how far the cost must rise before a UAV at the floor can get out.

A plan sees at most ``v_max N dt`` (3 km in Example 2) ahead and the cost never rewards a
climb; a UAV at minimum speed that cannot turn back within one plan slides along a wall,
uphill if need be, but only by chance towards a pass.  So a basin much deeper than the
look-ahead holds a receding-horizon UAV that is driven by the 1-norm alone; the
visibility-graph cost-to-go (:mod:`uavtraj.milp.costtogo`) has no such basins.

Free space is sampled on a grid of spacing ``resolution`` aligned with the origin, so box
edges on multiples of it lie on grid nodes.  A node is blocked only when it is *strictly*
inside a box, as in the MILP, whose constraints (4.3.4-4.3.7) hold on a box's boundary:
two boxes that touch along a segment leave a seam of zero width that a plan may follow
(``closed=True`` blocks the boundaries too).  Moves are along the axes, where ``phi`` is
linear, so the grid values are exact for grid paths; gaps narrower than ``resolution``
between boxes may be missed (the pass level is then an upper bound).  The grid spans the
boxes, point and goal with a margin: outside it, clamping a path back to the grid's edge
lowers ``phi``, so no path around the outside has a lower pass.

:func:`basin_trap` applies this to a run: the deepest basin in which vehicles end
without arriving, the climb each of them still needs, and when they first went below its
pass.

Units: km throughout (times in s).

Examples
--------
Three boxes that form a notch open to the west, ``x < 8``, ``4 < y < 6``, with the goal
east of it: the floor is the notch's back wall, 7 km from the goal; the way out climbs
to the corner at (0, 0) or (0, 10), 20 km from the goal.

>>> rects = [[0.0, 10.0, 0.0, 4.0], [0.0, 10.0, 6.0, 10.0], [8.0, 10.0, 3.0, 7.0]]
>>> b = one_norm_basin([7.0, 5.0], [15.0, 5.0], rects, resolution=0.5)
>>> float(b.floor), float(b.level), float(b.depth)
(7.0, 20.0, 13.0)

A vehicle that flew from (-3, 12) (``phi`` = 25 km) into the notch and stopped at
(7, 5) (``phi`` = 8 km) without arriving, with a plan that sees 2 km ahead: it went below
the pass at its second sample, must still climb 12 km, and the basin is 6.5 times as deep
as the look-ahead.

>>> P = np.array([[[-3.0, 12.0], [2.0, 5.0], [7.0, 5.0]]])
>>> trap = basin_trap(P, [0.0, 10.0, 20.0], [False], [15.0, 5.0], rects, 2.0, resolution=0.5)
>>> trap.held, trap.climbs.tolist(), float(trap.depth_ratio), trap.entry_times.tolist()
((0,), [12.0], 6.5, [10.0])
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from ..errors import ScenarioError
from .costtogo import push_outside

__all__ = ["Basin", "BasinTrap", "basin_trap", "one_norm_basin", "one_norm_distance"]


@dataclass(frozen=True)
class Basin:
    """The 1-norm basin of a point among boxes (see the module text).

    Attributes
    ----------
    point : ndarray (2,)
        The point, moved out of any box it was in [km].
    start_level : float
        ``phi`` at the free grid node nearest the point [km] (``phi`` at the point to
        within the grid spacing).
    level : float
        Pass level: the least possible maximum of ``phi`` on a free path to the goal [km]
        (inf when no free path exists).
    floor : float
        Minimum of ``phi`` over the basin [km] (``start_level`` when the point is not
        below the pass).
    floor_point : ndarray (2,)
        Where the floor is [km].
    passes : ndarray (k, 2)
        Grid nodes at the pass level next to both the basin and the goal's side [km]
        (empty when the point is in no basin, or on level ties the grid cannot split).
    xs, ys : ndarray, optional
        Grid coordinates [km] of ``mask``.
    mask : ndarray (len(xs), len(ys)) of bool, optional
        The basin's grid nodes (None when the point is in no basin).
    """

    point: np.ndarray
    start_level: float
    level: float
    floor: float
    floor_point: np.ndarray
    passes: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    xs: np.ndarray | None = field(default=None, repr=False)
    ys: np.ndarray | None = field(default=None, repr=False)
    mask: np.ndarray | None = field(default=None, repr=False)

    @property
    def depth(self) -> float:
        """Pass level minus floor [km]: the rise in ``phi`` needed to leave the basin's floor."""
        return float(self.level - self.floor)

    @property
    def climb(self) -> float:
        """Pass level minus ``start_level`` [km], at least 0: the rise needed from the point itself."""
        return float(max(self.level - self.start_level, 0.0))


def _label(mask: np.ndarray) -> np.ndarray:
    from scipy import ndimage

    lab, _ = ndimage.label(mask)   # 4-connectivity: moves along the axes only
    return lab


@dataclass
class _Grid:
    xs: np.ndarray
    ys: np.ndarray
    X: np.ndarray
    Y: np.ndarray
    free: np.ndarray
    phi: np.ndarray

    def node(self, q: np.ndarray) -> tuple[int, int]:
        """The free node nearest ``q``."""
        dist = np.where(self.free, np.hypot(self.X - q[0], self.Y - q[1]), np.inf)
        k = np.unravel_index(int(np.argmin(dist)), self.X.shape)
        return int(k[0]), int(k[1])

    def at(self, k: tuple[int, int]) -> np.ndarray:
        return np.array([self.X[k], self.Y[k]])


def _checked(point: Any, goal: Any, rects: Any, resolution: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    if not (isinstance(resolution, (int, float)) and np.isfinite(resolution) and resolution > 0):
        raise ScenarioError(f"must be a spacing > 0 [km], got {resolution!r}", "resolution")
    p = np.asarray(point, dtype=float).reshape(-1)
    g = np.asarray(goal, dtype=float).reshape(-1)
    for name, v in (("point", p), ("goal", g)):
        if v.shape != (2,) or not np.all(np.isfinite(v)):
            raise ScenarioError(f"must be two finite coordinates [km], got {v.tolist()!r}", name)
    R = np.asarray(rects, dtype=float).reshape(-1, 4)
    if not np.all(np.isfinite(R)):
        raise ScenarioError("box coordinates must be finite [km]", "rects")
    return push_outside(p, R), push_outside(g, R), R


def _grid(p: np.ndarray, g: np.ndarray, R: np.ndarray, h: float, closed: bool, margin: float | None) -> _Grid:
    pad = 4.0 * h if margin is None else float(margin)
    pts = np.vstack([R[:, [0, 2]], R[:, [1, 3]], p, g]) if R.size else np.vstack([p, g])
    lo = np.floor((pts.min(axis=0) - pad) / h) * h
    hi = np.ceil((pts.max(axis=0) + pad) / h) * h
    n = np.round((hi - lo) / h).astype(int) + 1
    if n[0] * n[1] > 25_000_000:
        raise ScenarioError(f"a grid of {n[0]} x {n[1]} nodes is too fine; raise it", "resolution")
    xs, ys = lo[0] + h * np.arange(n[0]), lo[1] + h * np.arange(n[1])
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    tol = 1e-9 * max(1.0, float(np.abs(pts).max()))
    free = np.ones(X.shape, dtype=bool)
    for a, b, c, d in R:
        if closed:
            inside = (X >= a - tol) & (X <= b + tol) & (Y >= c - tol) & (Y <= d + tol)
        else:
            inside = (X > a + tol) & (X < b - tol) & (Y > c + tol) & (Y < d - tol)
        free &= ~inside
    return _Grid(xs, ys, X, Y, free, np.abs(X - g[0]) + np.abs(Y - g[1]))


def one_norm_basin(point: Any, goal: Any, rects: Any, *, resolution: float = 0.25, closed: bool = False,
                   margin: float | None = None) -> Basin:
    """Pass level, floor and depth of the 1-norm basin of ``point`` (see the module text).

    Parameters
    ----------
    point, goal : array_like (2,)
        Positions [km]; a point inside a box is first moved to its nearest side.
    rects : array_like (B, 4)
        Boxes ``[xmin, xmax, ymin, ymax]`` [km].
    resolution : float
        Grid spacing [km].
    closed : bool
        Block the boxes' boundaries too (no zero-width seams).
    margin : float, optional
        Free band around the boxes, point and goal [km] (default ``4 * resolution``).

    Returns
    -------
    Basin

    Raises
    ------
    ScenarioError
        For a spacing that is not positive, a grid over 25 million nodes, or points that
        are not two finite coordinates.
    """
    p, g, R = _checked(point, goal, rects, resolution)
    G = _grid(p, g, R, float(resolution), closed, margin)
    return _basin(G, G.node(p), G.node(g), p)


def _basin(G: _Grid, ip: tuple[int, int], ig: tuple[int, int], p: np.ndarray) -> Basin:
    """The basin of node ``ip`` with the goal at node ``ig`` (``p``: the point it stands for)."""
    free, phi = G.free, G.phi
    start = float(phi[ip])   # on the grid, like the pass level, so that a point above the pass climbs 0

    def joined(c: float) -> bool:
        lab = _label(free & (phi <= c))
        return bool(lab[ip] != 0 and lab[ip] == lab[ig])

    levels = np.unique(phi[free])
    if not joined(float(levels[-1])):
        return Basin(p, start, float("inf"), start, p.copy())
    lo_i, hi_i = 0, len(levels) - 1   # joined(levels[hi_i]) holds; find the least such level
    while lo_i < hi_i:
        mid = (lo_i + hi_i) // 2
        if joined(float(levels[mid])):
            hi_i = mid
        else:
            lo_i = mid + 1
    level = float(levels[hi_i])
    if phi[ip] >= level:   # the point is not below the pass: no basin holds it
        return Basin(p, start, level, start, p.copy())
    lab = _label(free & (phi < level))
    basin = lab == lab[ip]
    k = np.unravel_index(int(np.argmin(np.where(basin, phi, np.inf))), phi.shape)
    return Basin(p, start, level, float(phi[k]), G.at(k),
                 _passes(lab, lab[ip], lab[ig], free & (phi == level), G.X, G.Y), G.xs, G.ys, basin)


def _passes(lab: np.ndarray, inner: int, outer: int, at_level: np.ndarray, X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """Nodes of ``at_level`` with a 4-neighbour labelled ``inner`` and one labelled ``outer`` [km]."""
    if outer == 0 or outer == inner:
        return np.zeros((0, 2))
    pad = np.pad(lab, 1)
    nbrs = [pad[2:, 1:-1], pad[:-2, 1:-1], pad[1:-1, 2:], pad[1:-1, :-2]]
    near_in = np.any([n == inner for n in nbrs], axis=0)
    near_out = np.any([n == outer for n in nbrs], axis=0)
    sel = at_level & near_in & near_out
    return np.column_stack([X[sel], Y[sel]])


def one_norm_distance(points: Any, goal: Any) -> np.ndarray:
    """The printed cost's 1-norm ``phi = |x - x_f| + |y - y_f|`` of points to the goal (4.8.29) [km].

    Parameters
    ----------
    points : array_like (..., 2)
        Positions [km].
    goal : array_like (2,)
        Goal [km].

    Returns
    -------
    ndarray (...)
        ``phi`` of each point [km].

    Examples
    --------
    >>> one_norm_distance([[10.0, 10.0], [10.0, 180.0]], [170.0, 100.0]).tolist()
    [250.0, 240.0]
    """
    P = np.asarray(points, dtype=float)
    return np.abs(P[..., :2] - np.asarray(goal, dtype=float)[:2]).sum(axis=-1)


@dataclass(frozen=True)
class BasinTrap:
    """The deepest 1-norm basin that holds vehicles of a run at its end (:func:`basin_trap`).

    Attributes
    ----------
    basin : Basin
        The deepest of the held vehicles' basins (its floor, pass level, passes, depth).
    held : tuple of int
        Vehicles that did not arrive and end below the pass of their basin.
    climbs : ndarray (len(held),)
        Rise in ``phi`` each held vehicle still needs from where it ends [km]
        (:attr:`Basin.climb` of its own basin).
    look_ahead : float
        Distance a plan can fly, ``v_max N dt`` [km].
    closed_level : float
        Pass level from the basin's floor with the boxes' boundaries closed, so that no path
        follows a zero-width seam where two boxes touch [km].
    entry_times : ndarray (len(held),)
        First time at which each held vehicle is below ``basin.level`` [s] (nan: never).
    resolution : float
        Grid spacing of the basins [km].
    """

    basin: Basin
    held: tuple[int, ...]
    climbs: np.ndarray
    look_ahead: float
    closed_level: float
    entry_times: np.ndarray
    resolution: float

    @property
    def depth_ratio(self) -> float:
        """Depth of the basin over the look-ahead: how many plans' reach the climb out is."""
        return float(self.basin.depth / self.look_ahead)

    @property
    def through_seams(self) -> bool:
        """Whether the lowest way out follows seams: closing them raises the pass by over 4 grid spacings."""
        return bool(self.closed_level > self.basin.level + 4.0 * self.resolution)


def basin_trap(positions: Any, t: Any, reached: Any, goal: Any, rects: Any, look_ahead: float, *,
               ends: Sequence[Basin] | None = None, resolution: float = 0.25) -> BasinTrap | None:
    """The deepest 1-norm basin in which vehicles of a run end without arriving.

    Parameters
    ----------
    positions : array_like (V, T, 2)
        Trajectories [km], sampled at ``t``.
    t : array_like (T,)
        Sample times [s].
    reached : array_like of bool (V,)
        Whether each vehicle arrived.
    goal : array_like (2,)
        The common goal [km].
    rects : array_like (B, 4)
        Boxes ``[xmin, xmax, ymin, ymax]`` [km].
    look_ahead : float
        Distance a plan can fly, ``v_max N dt`` [km].
    ends : sequence of Basin, optional
        :func:`one_norm_basin` of each vehicle's last position, when already computed
        (with the same ``rects`` and ``resolution``).
    resolution : float
        Grid spacing [km].

    Returns
    -------
    BasinTrap or None
        None when every vehicle arrived or ends in no basin.

    Raises
    ------
    ScenarioError
        For a look-ahead that is not a positive distance, or bad input to
        :func:`one_norm_basin`.
    """
    if isinstance(look_ahead, bool) or not (isinstance(look_ahead, (int, float)) and np.isfinite(look_ahead)
                                            and look_ahead > 0):
        raise ScenarioError(f"must be a distance > 0 [km], got {look_ahead!r}", "look_ahead")
    P = np.asarray(positions, dtype=float)
    if P.ndim != 3 or P.shape[2] < 2:
        raise ScenarioError(f"must have the shape (vehicles, samples, 2), got {P.shape}", "positions")
    times = np.asarray(t, dtype=float).reshape(-1)
    if times.shape != (P.shape[1],):
        raise ScenarioError(f"must have one time per sample ({P.shape[1]}), got {times.shape[0]}", "t")
    done = np.asarray(reached, dtype=bool).reshape(-1)
    if ends is None:
        ends = [one_norm_basin(P[k, -1, :2], goal, rects, resolution=resolution) for k in range(P.shape[0])]
    held = tuple(k for k, b in enumerate(ends) if b.climb > 0.0 and not done[k])
    if not held:
        return None
    deep = ends[max(held, key=lambda k: ends[k].depth)]
    closed = one_norm_basin(deep.floor_point, goal, rects, resolution=resolution, closed=True)
    entry = []
    for k in held:
        below = np.flatnonzero(one_norm_distance(P[k], goal) < deep.level)
        entry.append(float(times[below[0]]) if below.size else float("nan"))
    return BasinTrap(deep, held, np.array([ends[k].climb for k in held]), float(look_ahead), float(closed.level),
                     np.array(entry), float(resolution))
