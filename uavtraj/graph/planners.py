r"""The graph planners as one call each: scenario + vehicle in, waypoints + risk/length + status out.

* :func:`voronoi_plan` — method M1 of 6.6, the "tuned Voronoi" planner of 6.4: bounded
  Voronoi diagram of the threats (6.2.3), extended by the start and the goal (6.2.4),
  edge costs (6.3.1), Dijkstra (6.3.2), local refinement (6.4.1).  With a
  ``length_bound`` it solves the length-constrained least-risk path of 6.5.2 instead,
  with ``n_fictitious`` zero-strength threats (seeded) added to enrich the graph and
  fresh ones drawn when the bound cannot be met (step 4, "go to step 2").
* :func:`visibility_plan` — method M2: visibility graph of the threat polygons,
  exposure costs, Dijkstra.

Both return a :class:`GraphPlan`; neither plots nor reads files.  A planner failure is a
status (``"no_path"``, ``"infeasible"``), not an exception.

Examples
--------
>>> from uavtraj import random_scenario
>>> sc = random_scenario("comparison", seed=23)
>>> p = voronoi_plan(sc)
>>> p.status, p.waypoints.shape[1], bool(p.length >= 226.27)
('optimal', 3, True)
>>> q = visibility_plan(sc)
>>> q.status, bool(q.length < p.length + 50)
('optimal', True)
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import networkx as nx
import numpy as np

from ..errors import InfeasibleError, ScenarioError
from ..exposure import polyline_exposure
from ..scenario import Scenario, Vehicle, _count, _finite_number
from .costs import assign_costs, segment_threat_cost
from .extended import extended_graph
from .lclr import lclr_solve
from .refine import polyline_cost, refine_path
from .search import dijkstra_path
from .visibility import threat_polygons, visibility_graph
from .voronoi import bounded_voronoi

__all__ = ["GraphPlan", "voronoi_plan", "visibility_plan", "fictitious_sites"]


@dataclass
class GraphPlan:
    """Result of a graph planner.

    Attributes
    ----------
    method : str
        ``"voronoi"`` (M1), ``"voronoi-lclr"`` or ``"visibility"`` (M2).
    status : str
        ``"optimal"`` (least cost on the graph; refined when asked), ``"no_path"`` or
        ``"infeasible"`` (no path within the length bound).
    waypoints : ndarray (K, 3)
        [km], from the vehicle's start to its goal, at the flight height (start and goal
        keep their own altitudes); empty ``(0, 3)`` unless the status is ``"optimal"``.
    risk : float
        Threat cost of the waypoint path by the planner's rule (``exact`` exposure,
        ``three-point`` or ``risk`` integral [km]).
    exposure : float
        Exact radar exposure :math:`\\sum_k s_k\\int ds/d_k^4` of the waypoint path (unit speed).
    length : float
        [km].
    cost : float
        Eq. 6.3.3 cost of the waypoint path.
    elapsed : float
        Wall-clock time [s].
    graph_path : list
        Node ids of the graph path (before refinement).
    graph : networkx.Graph or None
        The searched graph (costs on its edges).
    info : dict
        Sizes, the unrefined path (``graph_waypoints``), scale, LCLR statistics, ...
    """

    method: str
    status: str
    waypoints: np.ndarray
    risk: float = np.inf
    exposure: float = np.inf
    length: float = np.inf
    cost: float = np.inf
    elapsed: float = 0.0
    graph_path: list = field(default_factory=list)
    graph: Any = None
    info: dict = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """Plain summary (no graph)."""
        def f(x: float) -> float | None:
            return float(x) if np.isfinite(x) else None

        return {"method": self.method, "status": self.status, "waypoints": np.asarray(self.waypoints).tolist(),
                "risk": f(self.risk), "exposure": f(self.exposure), "length": f(self.length), "cost": f(self.cost),
                "elapsed": self.elapsed}


def _vehicle(scenario: Scenario, vehicle: int | Vehicle) -> Vehicle:
    if not isinstance(scenario, Scenario):
        raise ScenarioError(f"must be a Scenario, got {type(scenario).__name__}", "scenario")
    if isinstance(vehicle, Vehicle):
        return vehicle
    if not scenario.vehicles:
        raise ScenarioError("the scenario has no vehicle; add one or pass vehicle=Vehicle(...)", "vehicles")
    i = _count(vehicle, "vehicle", high=10**9)
    if i >= len(scenario.vehicles):
        raise ScenarioError(f"no vehicle {vehicle}; the scenario has {len(scenario.vehicles)}", "vehicle")
    return scenario.vehicles[i]


def _weight_k(k: Any) -> float:
    k = _finite_number(k, "k", low=0.0)
    if k > 1.0:
        raise ScenarioError(f"must lie in [0, 1], got {k}", "k")
    return k


def fictitious_sites(area: Any, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` zero-strength fictitious threat sites, uniform in the area (6.5.2 step 2) [km]; ``n <= 100000``."""
    n = _count(n, "n", high=100_000)
    return rng.uniform([area.xmin, area.ymin], [area.xmax, area.ymax], size=(n, 2))


def _threats_in(scenario: Scenario):
    ta = scenario.threat_arrays()
    a = scenario.area
    inside = ((ta.positions[:, 0] >= a.xmin) & (ta.positions[:, 0] <= a.xmax)
              & (ta.positions[:, 1] >= a.ymin) & (ta.positions[:, 1] <= a.ymax))
    return ta, inside


def _inputs(scenario: Scenario, vehicle: int | Vehicle, height: float | None, rule: str):
    """Vehicle, flight height, threat arrays, in-area mask and the cost inputs of ``rule``."""
    v = _vehicle(scenario, vehicle)
    h = float(v.start[2]) if height is None else _finite_number(height, "height", unit=" [km]")
    ta, inside = _threats_in(scenario)
    if rule == "risk":
        return v, h, ta, inside, scenario, None
    return v, h, ta, inside, ta.positions, ta.strengths


def _finish(plan: GraphPlan, pts2: np.ndarray, v: Vehicle, height: float, threats: Any, strengths: Any,
            k: float, scale: float, rule: str, model: Any) -> GraphPlan:
    W = np.column_stack([pts2, np.full(len(pts2), height)])
    W[0], W[-1] = v.start, v.goal
    plan.waypoints = W
    plan.length = float(np.sum(np.linalg.norm(np.diff(W, axis=0), axis=1)))
    if rule == "risk":
        plan.risk = float(np.sum(segment_threat_cost(W[:-1], W[1:], threats, rule="risk", model=model)))
    else:
        plan.risk = float(np.sum(segment_threat_cost(W[:-1], W[1:], threats, strengths, rule=rule)))
    plan.exposure = polyline_exposure(W, threats, strengths)
    plan.cost = polyline_cost(W, threats, strengths, k=k, scale=scale, rule=rule, model=model)
    return plan


def voronoi_plan(scenario: Scenario, vehicle: int | Vehicle = 0, *, rule: str = "exact", k: float = 0.5,
                 scale: float | str | None = "auto", height: float | None = None, refine: bool = True,
                 risk_tol: float = 0.1, length_bound: float | None = None, n_fictitious: int = 0,
                 seed: int | None = 0, max_tries: int = 4, model: Any = None, keep_graph: bool = True) -> GraphPlan:
    """Plan on the extended bounded Voronoi graph (M1, "tuned Voronoi"; 6.2-6.5).

    Parameters
    ----------
    scenario : Scenario
        Threats at ``t = 0`` (sites inside the area build the diagram; all threats
        cost).
    vehicle : int or Vehicle
        Index into ``scenario.vehicles`` or a vehicle.
    rule : {"exact", "three-point", "risk"}
        Threat cost of an edge (:mod:`uavtraj.graph.costs`).
    k : float
        Weight of eq. 6.3.3.
    scale : float, "auto" or None
        Threat-cost scale of :func:`~uavtraj.graph.costs.assign_costs` (``"auto"``:
        a typical edge's threat cost counts like its length; ``None``: as printed).
        Ignored (1) for the ``risk`` rule, whose cost is already in km.
    height : float, optional
        Flight height [km]; default the vehicle's start altitude.
    refine : bool
        Apply the local searches of 6.4.1.
    risk_tol : float
        Least relative improvement for a refinement move (Appendix A: 0.1).
    length_bound : float, optional
        Solve the length-constrained least-risk path (6.5) with this bound [km] (> 0,
        finite); the risk is the threat cost (``k`` is not used).
    n_fictitious : int
        Zero-strength fictitious threats added to the diagram (6.5.2 step 2), <= 100000.
    seed : int or None
        Seed of ``numpy.random.default_rng`` for the fictitious threats.
    max_tries : int
        Draws of fictitious threats before reporting ``"infeasible"`` (the count doubles
        at each new draw; at least 8 when the first draw had none), 1 to 100.
    model : RiskModel, optional
        For ``rule="risk"``.
    keep_graph : bool
        Keep the searched graph in the result.

    Returns
    -------
    GraphPlan
    """
    t0 = time.perf_counter()
    v, h, ta, inside, threats, strengths = _inputs(scenario, vehicle, height, rule)
    k = _weight_k(k)
    if not 0.0 <= _finite_number(risk_tol, "risk_tol") < 1.0:
        raise ScenarioError(f"must lie in [0, 1), got {risk_tol}", "risk_tol")
    if length_bound is not None:
        length_bound = _finite_number(length_bound, "length_bound", low=0.0, strict=True, unit=" [km]")
    n_fictitious = _count(n_fictitious, "n_fictitious", high=100_000)
    max_tries = _count(max_tries, "max_tries", low=1, high=100)
    sc_scale = 1.0 if rule == "risk" else scale
    rng = np.random.default_rng(seed)
    method = "voronoi" if length_bound is None else "voronoi-lclr"
    real = ta.positions[inside, :2]
    nf = int(n_fictitious)
    plan = GraphPlan(method, "no_path", np.zeros((0, 3)))
    tries = max_tries if length_bound is not None else 1
    for attempt in range(tries):
        fict = fictitious_sites(scenario.area, nf, rng)
        sites = np.concatenate([real, fict]) if len(fict) else real
        if len(sites) == 0:
            sites = np.array([[0.5 * (scenario.area.xmin + scenario.area.xmax),
                               0.5 * (scenario.area.ymin + scenario.area.ymax)]])
        G = extended_graph(bounded_voronoi(sites, scenario.area), v.start, v.goal)
        c = assign_costs(G, threats, strengths, rule=rule, k=k, height=h, scale=sc_scale, model=model)
        s_id, t_id = G.graph["source"], G.graph["target"]
        plan.info.update(nodes=G.number_of_nodes(), edges=G.number_of_edges(), scale=c["scale"],
                         n_sites=len(sites), n_fictitious=nf, attempt=attempt + 1)
        try:
            if length_bound is None:
                path, _ = dijkstra_path(G, s_id, t_id, "cost")
            else:
                res = lclr_solve(G, s_id, t_id, float(length_bound), risk="risk", length="length")
                path = res.path
                plan.info.update(labels_created=res.labels_created, solved_by=res.solved_by, rounds=res.rounds,
                                 arcs=res.arcs)
        except InfeasibleError as e:
            plan.status = "no_path" if length_bound is None else "infeasible"
            plan.info["reason"] = str(e)
            nf = min(max(8, 2 * nf), 100_000)
            continue
        plan.status = "optimal"
        break
    plan.graph = G if keep_graph else None
    if plan.status != "optimal":
        plan.elapsed = time.perf_counter() - t0
        return plan
    xy = G.graph["xy"]
    pts = xy[path]
    plan.graph_path = path
    plan.info["graph_waypoints"] = pts.copy()
    sigma = c["scale"]
    if refine:
        rr = refine_path(pts, threats, strengths, area=scenario.area, k=k if length_bound is None else 1.0,
                         scale=sigma, rule=rule, height=h, risk_tol=risk_tol, length_bound=length_bound, model=model)
        pts = rr.waypoints
        plan.info["refine"] = {"cost_before": rr.cost_before, "cost_after": rr.cost_after, **rr.moves,
                               "passes": rr.passes}
    _finish(plan, pts, v, h, threats, strengths, k, sigma, rule, model)
    plan.elapsed = time.perf_counter() - t0
    return plan


def visibility_plan(scenario: Scenario, vehicle: int | Vehicle = 0, *, sides: int = 16, margin: float = 0.5,
                    rule: str = "exact", k: float = 0.5, scale: float | str | None = "auto",
                    height: float | None = None, model: Any = None, keep_graph: bool = True) -> GraphPlan:
    """Plan on the visibility graph of the threat polygons (M2 of 6.6).

    Parameters
    ----------
    scenario, vehicle, rule, k, scale, height, model, keep_graph
        As :func:`voronoi_plan`.
    sides : int
        Sides of the polygon drawn outside each threat circle.
    margin : float
        Clearance added to each nominal range [km].

    Returns
    -------
    GraphPlan
        ``status="no_path"`` when the polygons wall the goal off.
    """
    t0 = time.perf_counter()
    v, h, ta, _, threats, strengths = _inputs(scenario, vehicle, height, rule)
    k = _weight_k(k)
    polys = threat_polygons(ta.positions, ta.ranges, sides=sides, margin=margin)
    G = visibility_graph(polys, [v.start, v.goal], area=scenario.area)
    plan = GraphPlan("visibility", "no_path", np.zeros((0, 3)))
    plan.info.update(nodes=G.number_of_nodes(), edges=G.number_of_edges(), ignored=list(G.graph["ignored"]))
    if G.number_of_edges() == 0:
        plan.elapsed = time.perf_counter() - t0
        return plan
    c = assign_costs(G, threats, strengths, rule=rule, k=k, height=h, scale=1.0 if rule == "risk" else scale,
                     model=model)
    plan.info["scale"] = c["scale"]
    plan.graph = G if keep_graph else None
    try:
        path, _ = dijkstra_path(G, G.graph["source"], G.graph["target"], "cost")
    except InfeasibleError as e:
        plan.info["reason"] = str(e)
        plan.elapsed = time.perf_counter() - t0
        return plan
    plan.status = "optimal"
    plan.graph_path = path
    _finish(plan, G.graph["xy"][path], v, h, threats, strengths, k, c["scale"], rule, model)
    plan.elapsed = time.perf_counter() - t0
    return plan

