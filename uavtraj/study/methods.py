"""The planners of the comparison study (thesis 6.6.3) behind one interface.

Each is registered as ``plan(scenario, profile) -> Plan`` in
:data:`uavtraj.study.runner.METHODS`: ``M1`` tuned Voronoi, ``M2`` visibility line,
``M3`` probabilistic local minimisation, ``M4`` MILP receding horizon, ``M5`` bouncing,
and ``line``, the straight line from start to goal (a baseline the thesis does not
have, useful to see what avoiding the threats costs).
"""

from __future__ import annotations

import time

import numpy as np

from ..scenario import Scenario
from .bouncing import BouncingConfig, bouncing_plan
from .metrics import Plan
from .runner import register_method

_M5 = BouncingConfig()

#: M1 and M2 search with the chapter-5 risk integrated along each edge (6.6: "the exact risk
#: function is used to find the optimal path ... restricted to a search on the Voronoi and
#: visible edges"), weighted against length by k (eq. 6.3.3).
_GRAPH = {"rule": "risk", "k": 0.9}


def _global(plan_fn, scenario: Scenario, **kw) -> Plan:
    """Adapt a global graph planner: the whole path is known only when the search ends, so
    the first waypoint carries the whole planning time and the others none."""
    gp = plan_fn(scenario, 0, keep_graph=False, **kw)
    W = np.asarray(gp.waypoints, dtype=float)
    status = "reached" if gp.status == "optimal" else gp.status
    if len(W) < 2:
        v = scenario.vehicles[0]
        W = np.array([v.start], dtype=float)
    ct = np.zeros(max(1, len(W) - 1))
    ct[0] = gp.elapsed
    return Plan(W, None, ct, status, extra={"risk_integral": gp.risk, "exposure": gp.exposure, "cost": gp.cost})


#: M3: the disc search of 5.3 on the reference line (2D at the flight height), 1 km steps,
#: 60 deg lateral search in 5.7 deg steps, with the 6.6.1 risk threshold 0.08.
_M3 = {"threshold": 0.08, "step": 1.0, "tolerance": 2.0}


def _local(r) -> Plan:
    ct = np.asarray(r.compute_time, dtype=float)
    return Plan(np.asarray(r.waypoints, dtype=float), np.asarray(r.times, dtype=float), ct, r.status,
                extra={"method": r.method, "reached_targets": int(r.reached_targets)})


@register_method("M3", "Probabilistic local minimisation", config=_M3, code=("uavtraj.probabilistic",))
def probabilistic(scenario: Scenario, profile: str) -> Plan:
    """M3: probabilistic local minimisation (5.3), one waypoint per step."""
    from ..probabilistic import DiscParams, plan

    return _local(plan(scenario, 0, params=DiscParams(**_M3)))


@register_method("M3-PA", "Probabilistic, point-mass limits (5.5, PA)", config={"strategy": "PA", "threshold": 0.08},
                 code=("uavtraj.probabilistic",))
def probabilistic_pa(scenario: Scenario, profile: str) -> Plan:
    """M3 with the point-mass limits of 6.6.1 (5.5: heading cone and acceleration search, strategy PA)."""
    from ..probabilistic.constrained import ConstrainedParams, plan_constrained

    return _local(plan_constrained(scenario, 0, strategy="PA", params=ConstrainedParams(threshold=0.08)))


#: M4: the receding-horizon MILP with dynamic boundaries of 4.12 (Table 4.2: T = 5 x 1 s; the
#: thesis' 1.5 s of CPLEX per step replaced by the planner's default budget of node LPs of the
#: disjunctive search, so that a record is the same on every machine); the quick profile steps 2 s.  As in the
#: thesis (and ex-4.12) a UAV that loiters at a wall is not stopped for lack of progress: it flies
#: until it arrives or 4000 s.
_M4 = {"boundaries": "dynamic", "horizon": 5, "method": "disjunctive", "node_limit": 200, "max_time": 4000.0,
       "stall_time": None}


@register_method("M4", "MILP receding horizon", config=_M4, code=("uavtraj.milp",))
def milp_receding(scenario: Scenario, profile: str) -> Plan:
    """M4: receding-horizon MILP (4.10-4.12), one solve per waypoint; the first input is flown."""
    from ..milp.rhc import RhcConfig, plan_receding

    cfg = RhcConfig.table_4_2(dt=2.0 if profile == "quick" else 1.0, node_limit=_M4["node_limit"],
                              method=_M4["method"], max_time=_M4["max_time"], stall_time=_M4["stall_time"])
    res = plan_receding(scenario, cfg, vehicles=[0])
    n = int(np.count_nonzero(res.active[0])) + 1
    n = min(n, res.positions.shape[1])
    z = scenario.vehicles[0].start[2]
    W = np.column_stack([res.positions[0, :n], np.full(n, z)])
    st = np.array([s.solve_time for s in res.steps[: max(n - 1, 1)]])
    if res.reached[0]:
        status = "reached"
    elif res.stalled is not None and res.stalled[0]:
        status = "stalled"
    else:
        status = "max_time"
    counts = res.counts()
    return Plan(W, np.asarray(res.t[:n], dtype=float), st, status,
                extra={"rescue": int(counts.get("rescue", 0)), "node_limit_steps": int(counts.get("node_limit", 0)),
                       "time_limit_steps": int(counts.get("time_limit", 0))})


@register_method("M1", "Tuned Voronoi", config={**_GRAPH, "refine": True}, code=("uavtraj.graph",))
def tuned_voronoi(scenario: Scenario, profile: str) -> Plan:
    """M1: least-cost path on the extended bounded Voronoi graph, locally refined (6.2-6.4)."""
    from ..graph import voronoi_plan

    return _global(voronoi_plan, scenario, refine=True, **_GRAPH)


@register_method("M2", "Visibility line", config={**_GRAPH, "sides": 16, "margin": 0.5}, code=("uavtraj.graph",))
def visibility_line(scenario: Scenario, profile: str) -> Plan:
    """M2: least-cost path on the visibility graph of polygons drawn outside the threat circles."""
    from ..graph import visibility_plan

    return _global(visibility_plan, scenario, sides=16, margin=0.5, **_GRAPH)


@register_method("line", "Straight line (baseline)")
def straight_line(scenario: Scenario, profile: str) -> Plan:
    """Fly straight from start to goal at the initial speed."""
    v = scenario.vehicles[0]
    t0 = time.perf_counter()
    pts = np.array([v.start, v.goal], dtype=float)
    return Plan(pts, None, np.array([time.perf_counter() - t0]), "reached")


@register_method("M5-0.1", "Bouncing, threshold 0.1 (fig. 6.17)",
                 config={"cell_size": _M5.cell_size, "threshold": 0.1, "samples": _M5.samples,
                         "max_steps": _M5.max_steps}, code=("uavtraj.study.bouncing",))
def bouncing_relaxed(scenario: Scenario, profile: str) -> Plan:
    """M5 with the relaxed risk threshold 0.1 of fig. 6.17."""
    return bouncing_plan(scenario, 0, BouncingConfig(cell_size=_M5.cell_size, threshold=0.1, samples=_M5.samples,
                                                     max_steps=_M5.max_steps))


@register_method("M5", "Bouncing", config={"cell_size": _M5.cell_size, "threshold": _M5.threshold,
                                            "samples": _M5.samples, "max_steps": _M5.max_steps},
                 code=("uavtraj.study.bouncing",))
def bouncing(scenario: Scenario, profile: str) -> Plan:
    """M5: distance minimisation and wall following on a risk-cell grid (6.6, fig. 6.10)."""
    return bouncing_plan(scenario, 0, _M5)
