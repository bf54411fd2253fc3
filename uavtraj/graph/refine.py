r"""Local refinement of a graph path (thesis 6.4.1) and 3D path generation (Appendix A ``PathGen3D``).

**Local refinement.**  A path restricted to Voronoi edges is fine-tuned by two searches
(6.4.1): the *end-point* search perturbs the end point of every sector (except the
destination) on rings around it, with a radius set by the distance to the nearest
threat and the lengths of the adjacent sectors; the *along-path* search tries a new
point on a band across the middle of each sector.  "Original points and paths are
preferred over new ones unless significantly lower risk is estimated": a move is
accepted only when it lowers the cost of the sectors it touches by more than the
fraction ``risk_tol`` (Appendix A: ``riskTol = 0.1``, "at 90 % confidence level").
Nearly straight or sharp-turn intermediate points are removed when that does not raise
the cost.  The MATLAB ``LocMinPer2`` is not printed; this follows the text.

**3D path generation.**  ``PathGen3D`` (called, not printed, in Appendix A) lifts the 2D
path to altitude layers ``zMin:zStep:zMax`` and picks the least-cost altitude at every
waypoint: a layered graph whose arcs join consecutive waypoints at every pair of
layers, solved exactly by dynamic programming over the layers (min-plus products).
The start and the end keep their given altitudes.

Examples
--------
>>> import numpy as np
>>> r = path_3d([(0.0, 0.0), (10.0, 0.0), (20.0, 0.0)], [1.0, 5.0], (0.0, 0.0, 1.0), (20.0, 0.0, 1.0),
...             [(10.0, 0.0, 0.0)], k=0.5, scale=1e4)
>>> r.waypoints[:, 2].tolist()  # climbing away from the radar below pays
[1.0, 5.0, 1.0]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ScenarioError
from ..exposure import threat_positions
from ..scenario import _count, _finite_array, _finite_number
from .costs import segment_threat_cost

__all__ = ["RefineResult", "refine_path", "polyline_cost", "Path3DResult", "path_3d"]


def _lift(P: np.ndarray, height: float | None) -> np.ndarray:
    if P.shape[1] == 3 or height is None:
        return P
    return np.column_stack([P, np.full(len(P), float(height))])


def _cost_params(k: Any, scale: Any, height: Any) -> tuple[float, float, float | None]:
    """Checked ``k`` in [0, 1], ``scale`` >= 0 (finite) and ``height`` (finite or None) of eq. 6.3.3."""
    k = _finite_number(k, "k", low=0.0)
    if k > 1.0:
        raise ScenarioError(f"must lie in [0, 1], got {k}", "k")
    scale = _finite_number(scale, "scale", low=0.0, limit=np.inf)
    height = None if height is None else _finite_number(height, "height", unit=" [km]")
    return k, scale, height


def _path(points: Any, name: str) -> np.ndarray:
    P = _finite_array(points, name, dims=(2, 3), unit=" [km]")
    if P.ndim != 2:
        raise ScenarioError(f"must have shape (K, 2|3) [km], got {P.shape}", name)
    return P


def _seg_cost(A, B, threats, strengths, k, scale, rule, height, model):
    A3, B3 = _lift(np.atleast_2d(A), height), _lift(np.atleast_2d(B), height)
    L = np.linalg.norm(B3 - A3, axis=1)
    if k == 0:
        return L
    J = segment_threat_cost(A3, B3, threats, strengths, rule=rule, model=model)
    return k * scale * J + (1.0 - k) * L


def polyline_cost(points: Any, threats: Any, strengths: Any = None, *, k: float = 0.5, scale: float = 1.0,
                  rule: str = "exact", height: float | None = None, model: Any = None) -> float:
    r"""Cost :math:`\sum_i k\,\sigma J_{t,i} + (1-k) L_i` (eq. 6.3.3) of a polyline [km or cost units].

    ``k`` in [0, 1], ``scale`` finite and >= 0, ``height`` [km] finite (or None).
    """
    P = _path(points, "points")
    k, scale, height = _cost_params(k, scale, height)
    if len(P) < 2:
        return 0.0
    return float(np.sum(_seg_cost(P[:-1], P[1:], threats, strengths, k, scale, rule, height, model)))


@dataclass
class RefineResult:
    """Outcome of :func:`refine_path`.

    Attributes
    ----------
    waypoints : ndarray (K, 2|3)
        Tuned path [km].
    cost_before, cost_after : float
        Eq. 6.3.3 costs of the input and the tuned path.
    moves : dict
        Accepted moves by kind: ``endpoint``, ``along``, ``removed``.
    passes : int
    """

    waypoints: np.ndarray
    cost_before: float
    cost_after: float
    moves: dict = field(default_factory=dict)
    passes: int = 0


def refine_path(waypoints: Any, threats: Any, strengths: Any = None, *, area: Any = None, k: float = 0.5,
                scale: float = 1.0, rule: str = "exact", height: float | None = None, risk_tol: float = 0.1,
                min_step: float = 0.5, rings: int = 3, directions: int = 12, max_passes: int = 6,
                length_bound: float | None = None, model: Any = None) -> RefineResult:
    """End-point and along-path local searches on a path (thesis 6.4.1, fig. 6.9).

    Parameters
    ----------
    waypoints : array_like (K, 2)
        Path [km]; the first and last points are kept.
    threats, strengths, k, scale, rule, height, model
        Cost of eq. 6.3.3, see :func:`polyline_cost`.
    area : Area, optional
        Candidate points must stay in it.
    risk_tol : float
        Least relative cost reduction of the touched sectors for a move to be accepted
        (Appendix A: 0.1).
    min_step : float
        Smallest search radius / band half-width [km] (Appendix A: ``MinStep = 0.5``).
    rings, directions : int
        Candidates of the end-point search: ``rings`` radii x ``directions`` angles;
        the along-path search tries ``2 * rings`` offsets across the sector.
    max_passes : int
        Passes of both searches (stops earlier when nothing moves).
    length_bound : float, optional
        Reject moves that make the path longer than this [km] (LCLR paths).

    Returns
    -------
    RefineResult
    """
    if not 0 <= _finite_number(risk_tol, "risk_tol") < 1:
        raise ScenarioError(f"must lie in [0, 1), got {risk_tol}", "risk_tol")
    k, scale, height = _cost_params(k, scale, height)
    min_step = _finite_number(min_step, "min_step", low=1e-12, unit=" [km]")
    rings = _count(rings, "rings", low=1, high=1000)
    directions = _count(directions, "directions", low=1, high=10_000)
    max_passes = _count(max_passes, "max_passes", high=1000)
    if length_bound is not None:
        length_bound = _finite_number(length_bound, "length_bound", low=0.0, unit=" [km]")
    P = _path(waypoints, "waypoints")[:, :2].copy()
    if len(P) < 2:
        raise ScenarioError("a path needs at least two points", "waypoints")
    pos, _ = threat_positions(threats, strengths) if not _is_risk(rule) else (_risk_positions(threats), None)
    T = pos[:, :2] if len(pos) else np.zeros((0, 2))
    ref = _Refiner(threats, strengths, T, area=area, k=k, scale=scale, rule=rule, height=height, model=model,
                   risk_tol=risk_tol, min_step=min_step, rings=rings, directions=directions,
                   length_bound=length_bound)
    moves = {"endpoint": 0, "along": 0, "removed": 0}
    before = polyline_cost(P, threats, strengths, k=k, scale=scale, rule=rule, height=height, model=model)
    passes = 0
    P = _shortcut(P, ref.cost, moves, ref.length_ok)
    for passes in range(1, max_passes + 1):
        P, moved_end = ref.endpoint_search(P, moves)
        P, moved_along = ref.along_search(P, moves)
        P = _shortcut(P, ref.cost, moves, ref.length_ok)
        if not (moved_end or moved_along):
            break
    after = polyline_cost(P, threats, strengths, k=k, scale=scale, rule=rule, height=height, model=model)
    return RefineResult(P, before, after, moves, passes)


class _Refiner:
    """The two local searches of :func:`refine_path` with its (checked) settings.

    ``T`` (n, 2) holds the threats' positions [km], for the search radii."""

    def __init__(self, threats, strengths, T: np.ndarray, *, area, k: float, scale: float, rule: str,
                 height: float | None, model, risk_tol: float, min_step: float, rings: int, directions: int,
                 length_bound: float | None) -> None:
        self.threats, self.strengths, self.T = threats, strengths, T
        self.area, self.k, self.scale, self.rule, self.height, self.model = area, k, scale, rule, height, model
        self.risk_tol, self.min_step, self.rings, self.length_bound = risk_tol, min_step, rings, length_bound
        ang = 2 * np.pi * np.arange(directions) / directions
        self.unit = np.column_stack([np.cos(ang), np.sin(ang)])

    def cost(self, A, B) -> np.ndarray:
        """Eq. 6.3.3 cost of the sectors ``A[i] -> B[i]``."""
        return _seg_cost(A, B, self.threats, self.strengths, self.k, self.scale, self.rule, self.height, self.model)

    def in_area(self, Q: np.ndarray) -> np.ndarray:
        area = self.area
        if area is None:
            return np.ones(len(Q), dtype=bool)
        return (Q[:, 0] >= area.xmin) & (Q[:, 0] <= area.xmax) & (Q[:, 1] >= area.ymin) & (Q[:, 1] <= area.ymax)

    def length_ok(self, P2: np.ndarray) -> bool:
        return (self.length_bound is None
                or np.sum(np.linalg.norm(np.diff(_lift(P2, self.height), axis=0), axis=1)) <= self.length_bound)

    def nearest_threat(self, q: np.ndarray) -> float:
        """Distance from ``q`` to the nearest threat [km] (``inf`` without threats)."""
        return float(np.min(np.linalg.norm(self.T - q, axis=1))) if len(self.T) else np.inf

    def _best_via(self, a: np.ndarray, b: np.ndarray, C: np.ndarray, old: float) -> int | None:
        """Index of the candidate of ``C`` that makes ``a -> C -> b`` cheapest, if it beats ``old`` by ``risk_tol``."""
        new = self.cost(np.repeat(a[None], len(C), 0), C) + self.cost(C, np.repeat(b[None], len(C), 0))
        j = int(np.argmin(new))
        return j if new[j] < (1.0 - self.risk_tol) * old else None

    def endpoint_search(self, P: np.ndarray, moves: dict) -> tuple[np.ndarray, bool]:
        """Move every interior point to the best point on rings around it (the path and whether it moved)."""
        moved = False
        rings = self.rings
        for i in range(1, len(P) - 1):
            a, p, b = P[i - 1], P[i], P[i + 1]
            rad = max(self.min_step, min(0.5 * self.nearest_threat(p), 0.5 * np.linalg.norm(p - a),
                                         0.5 * np.linalg.norm(b - p)))
            C = (p + (rad * np.arange(1, rings + 1) / rings)[:, None, None] * self.unit[None]).reshape(-1, 2)
            C = C[self.in_area(C)]
            if not len(C):
                continue
            j = self._best_via(a, b, C, float(np.sum(self.cost(np.array([a, p]), np.array([p, b])))))
            if j is not None:
                P2 = P.copy()
                P2[i] = C[j]
                if self.length_ok(P2):
                    P, moved = P2, True
                    moves["endpoint"] += 1
        return P, moved

    def along_search(self, P: np.ndarray, moves: dict) -> tuple[np.ndarray, bool]:
        """Insert into every sector the best point on a band across its middle (the path and whether it moved)."""
        moved = False
        rings, min_step = self.rings, self.min_step
        i = 0
        while i < len(P) - 1:
            a, b = P[i], P[i + 1]
            L = float(np.linalg.norm(b - a))
            if L < 2 * min_step:
                i += 1
                continue
            mid = 0.5 * (a + b)
            nrm = np.array([-(b - a)[1], (b - a)[0]]) / L
            band = max(min_step, min(0.5 * self.nearest_threat(mid), 0.25 * L))
            off = band * np.concatenate([-np.arange(rings, 0, -1), np.arange(1, rings + 1)]) / rings
            C = mid + off[:, None] * nrm
            C = C[self.in_area(C)]
            j = self._best_via(a, b, C, float(self.cost(a, b)[0])) if len(C) else None
            if j is not None:
                P2 = np.insert(P, i + 1, C[j], axis=0)
                if self.length_ok(P2):
                    P, moved = P2, True
                    moves["along"] += 1
                    i += 1              # the two new sectors are not searched again in this pass
            i += 1
        return P, moved


def _is_risk(rule: str) -> bool:
    return rule == "risk"


def _risk_positions(threats: Any) -> np.ndarray:
    from ..risk import as_threat_arrays

    return as_threat_arrays(threats).positions


def _shortcut(P: np.ndarray, cost, moves: dict, length_ok) -> np.ndarray:
    """Remove intermediate points whose removal does not raise the cost (straight runs, spikes)."""
    i = 1
    while i < len(P) - 1:
        a, p, b = P[i - 1], P[i], P[i + 1]
        two = float(np.sum(cost(np.array([a, p]), np.array([p, b]))))
        one = float(cost(a, b)[0])
        if one <= two:
            P = np.delete(P, i, axis=0)
            moves["removed"] += 1
            i = max(1, i - 1)
        else:
            i += 1
    return P


@dataclass
class Path3DResult:
    """Outcome of :func:`path_3d`: ``waypoints`` (K, 3) [km], ``cost`` (eq. 6.3.3) and the chosen ``levels``."""

    waypoints: np.ndarray
    cost: float
    levels: np.ndarray


def path_3d(path2d: Any, z_levels: Any, start: Any, goal: Any, threats: Any, strengths: Any = None, *,
            k: float = 0.5, scale: float = 1.0, rule: str = "exact", max_climb: float | None = None,
            model: Any = None) -> Path3DResult:
    """Least-cost altitudes along a 2D path over a layered graph (Appendix A ``PathGen3D``).

    Parameters
    ----------
    path2d : array_like (K, 2)
        Horizontal waypoints [km]; the first and last are replaced by ``start`` and ``goal``.
    z_levels : array_like (Z,)
        Altitude layers [km] (Appendix A: ``1:0.5:10``).
    start, goal : (x, y, z)
        End points with their altitudes [km].
    threats, strengths, k, scale, rule, model
        Edge cost (eq. 6.3.3) with slant ranges to the radars.
    max_climb : float, optional
        Largest |dz| / horizontal distance of a sector (a flight-path-angle limit).

    Returns
    -------
    Path3DResult

    Raises
    ------
    ScenarioError
        No altitude sequence satisfies ``max_climb``.
    """
    P = _path(path2d, "path2d")[:, :2]
    Z = _finite_array(z_levels, "z_levels", unit=" [km]").ravel()
    if len(P) < 2 or len(Z) == 0:
        raise ScenarioError("need at least two waypoints and one altitude layer", "path2d")
    s3 = _finite_array(start, "start", dims=(3,), unit=" [km]")
    g3 = _finite_array(goal, "goal", dims=(3,), unit=" [km]")
    if s3.shape != (3,) or g3.shape != (3,):
        raise ScenarioError(f"start and goal must be (x, y, z) points [km], got shapes {s3.shape} and {g3.shape}",
                            "start")
    k, scale, _ = _cost_params(k, scale, None)
    if max_climb is not None:
        max_climb = _finite_number(max_climb, "max_climb", low=0.0)
    K = len(P)
    layers = [s3[None, :]] + [np.column_stack([np.repeat(P[i][None], len(Z), 0), Z]) for i in range(1, K - 1)] \
        + [g3[None, :]]
    best = np.zeros(1)
    back: list[np.ndarray] = []
    for a, b in zip(layers[:-1], layers[1:]):
        A = np.repeat(a, len(b), axis=0)
        B = np.tile(b, (len(a), 1))
        C = _seg_cost(A, B, threats, strengths, k, scale, rule, None, model).reshape(len(a), len(b))
        if max_climb is not None:
            horiz = np.linalg.norm(B[:, :2] - A[:, :2], axis=1).reshape(len(a), len(b))
            dz = np.abs(B[:, 2] - A[:, 2]).reshape(len(a), len(b))
            C = np.where(dz <= max_climb * horiz + 1e-12, C, np.inf)
        tot = best[:, None] + C
        arg = np.argmin(tot, axis=0)
        back.append(arg)
        best = tot[arg, np.arange(len(b))]
    if not np.isfinite(best[0]):
        raise ScenarioError("no altitude profile satisfies max_climb; relax it or add layers", "max_climb")
    idx = [0]
    for arg in back[::-1]:
        idx.append(int(arg[idx[-1]]))
    idx = idx[::-1]
    W = np.array([layers[i][j] for i, j in enumerate(idx)])
    return Path3DResult(W, float(best[0]), np.array(idx))
