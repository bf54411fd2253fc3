"""Chapter 6: the complete Voronoi diagram, edge costs, the tuned Voronoi path and LCLR paths.

The thesis prints no threat coordinates for figs. 6.1-6.9 (only their number and the
size of the area), so each figure is recomputed on seeded uniform random threats of the
same number in the same area; the rows report what the figures show — counts of
nodes, infinite and far-away edges, and the residuals that certify the complete
diagram (cell areas, equidistance).  Drawn on other inputs than the thesis', the figures
are ``illustrative`` by the rule (:mod:`uavtraj.reproduce._rules`) unless a residual fails;
the LCLR demonstration, of which the thesis prints no example, is ``new``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..graph import (
    assign_costs,
    backward_dp,
    bounded_voronoi,
    dijkstra_path,
    extended_graph,
    fictitious_sites,
    lclr_solve,
    pareto_front,
    path_3d,
    printed_dp,
    unbounded_voronoi,
    voronoi_plan,
    voronoi_residuals,
)
from ..graph.costs import segment_threat_cost
from ..plotting import ch6 as plots
from ..scenario import Area, random_scenario
from ._facts import rule_status
from ._registry import register
from ._result import Result

#: (number of threats, side of the square area [km], seed) of figs. 6.1-6.7.
VORONOI_CASES = {30: (250.0, 61), 50: (200.0, 64), 100: (200.0, 66)}

_RANDOM_NOTE = ("The thesis prints no threat coordinates; {n} threats are drawn uniformly (seed {seed}) in the "
                "{a:g} x {a:g} area it states, so the picture differs while the construction is the same.")


# -- figure adapters: a result's arrays -> the arguments of uavtraj.plotting.ch6 ------------------------------
@dataclass(frozen=True)
class _Unbounded:
    """Figure data of figs. 6.1, 6.4, 6.6 (and the triangles of fig. 6.2): an unbounded diagram [km]."""

    sites: np.ndarray
    vertices: np.ndarray
    finite: np.ndarray
    rays: np.ndarray
    area: np.ndarray

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> "_Unbounded":
        return cls(*(np.asarray(data[k]) for k in ("sites", "vertices", "finite", "rays", "area")))


@dataclass(frozen=True)
class _Bounded:
    """Figure data of a bounded diagram (:func:`_bounded_data`): sites, nodes, edges, border flags, area [km]."""

    sites: np.ndarray
    xy: np.ndarray
    edges: np.ndarray
    border: np.ndarray
    area: np.ndarray

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> "_Bounded":
        return cls(np.asarray(data["sites"]), np.asarray(data["xy"]), np.asarray(data["edges"]),
                   np.asarray(data["border_edge"], dtype=bool), np.asarray(data["area"]))


def _unbounded_adapter(fn: Any) -> Any:
    def draw(res: Result, ax: Any = None):
        v = _Unbounded.from_data(res.data)
        return fn(v.sites, v.vertices, v.finite, v.rays, v.area, ax=ax)

    return draw


def _bounded_adapter(fn: Any) -> Any:
    def draw(res: Result, ax: Any = None):
        v = _Bounded.from_data(res.data)
        return fn(v.sites, v.xy, v.edges, v.border, v.area, ax=ax)

    return draw


def _fig_6_2(res: Result, ax: Any = None):
    d = res.data
    return plots.fig_6_2(np.asarray(d["sites"]), np.asarray(d["delaunay"]), np.asarray(d["area"]), ax=ax)


def _fig_6_8(res: Result, ax: Any = None):
    d = res.data
    return plots.fig_6_8(np.asarray(d["a"]), np.asarray(d["b"]), np.asarray(d["threat"]), ax=ax)


def _fig_6_9(res: Result, ax: Any = None):
    d = res.data
    g = _Bounded.from_data(d)
    return plots.fig_6_9(np.asarray(d["graph_waypoints"]), np.asarray(d["tuned"]), sites=g.sites,
                         ranges=np.asarray(d["ranges"]), xy=g.xy, edges=g.edges, border=g.border, area=g.area, ax=ax)


def _fig_6_9_3d(res: Result, ax: Any = None):
    return plots.fig_6_9_3d(np.asarray(res.data["path3d"]), ax=ax)


@dataclass(frozen=True)
class _Lclr:
    """Figure data of lclr-demo: the Pareto front, the constrained solutions (the rows) and the drawn paths."""

    front_length: np.ndarray
    front_risk: np.ndarray
    bounds: np.ndarray
    row_bounds: np.ndarray
    risks: np.ndarray
    picks: tuple[int, ...]
    paths: tuple[np.ndarray, ...]
    sites: np.ndarray
    ranges: np.ndarray
    fictitious: np.ndarray
    area: np.ndarray

    @classmethod
    def from_result(cls, res: Result) -> "_Lclr":
        d = res.data
        picks = tuple(int(i) for i in np.asarray(d["picks"]).tolist())
        return cls(np.asarray(d["front_length"]), np.asarray(d["front_risk"]), np.asarray(d["bounds"]),
                   np.array([row["length_bound_km"] for row in res.rows]), np.array([row["risk"] for row in res.rows]),
                   picks, tuple(np.asarray(d[f"path_{i}"]) for i in picks),
                   np.asarray(d["sites"]), np.asarray(d["ranges"]), np.asarray(d["fictitious"]), np.asarray(d["area"]))


def _lclr_pareto(res: Result, ax: Any = None):
    v = _Lclr.from_result(res)
    return plots.lclr_pareto(v.front_length, v.front_risk, v.row_bounds, v.risks, ax=ax)


def _lclr_paths(res: Result, ax: Any = None):
    v = _Lclr.from_result(res)
    return plots.lclr_paths(v.paths, [float(v.bounds[i]) for i in v.picks], sites=v.sites, ranges=v.ranges,
                            fictitious=v.fictitious, area=v.area, ax=ax)


def _sites(n: int) -> tuple[np.ndarray, Area, int]:
    side, seed = VORONOI_CASES[n]
    rng = np.random.default_rng(seed)
    return rng.uniform(0.0, side, size=(n, 2)), Area(0.0, side, 0.0, side), seed


def _unbounded(n: int, target: str, title: str) -> Result:
    P, area, seed = _sites(n)
    U = unbounded_voronoi(P)
    V = U["vertices"]
    outside = ((V[:, 0] < area.xmin) | (V[:, 0] > area.xmax) | (V[:, 1] < area.ymin) | (V[:, 1] > area.ymax))
    far = float(np.max(np.abs(V - 0.5 * area.xmax))) if len(V) else 0.0
    rows = [{"threats": n, "area_side_km": area.xmax, "finite_nodes": int(len(V)),
             "nodes_outside_area": int(outside.sum()), "edges_to_infinity": int(len(U["rays"])),
             "finite_edges": int(len(U["finite"])), "farthest_node_from_centre_km": round(far, 3)}]
    notes = [_RANDOM_NOTE.format(n=n, seed=seed, a=area.xmax),
             "The edges to infinity are drawn as rays; they and the nodes outside the area are what 6.2.2 calls "
             "incomplete (the infinity nodes D..K and far nodes L, M of fig. 6.1)."]
    return Result(target, title, rows, notes=notes,
                  data={"sites": P, "vertices": V, "finite": U["finite"], "rays": U["rays"],
                        "delaunay": U["delaunay"], "area": np.array([area.xmin, area.xmax, area.ymin, area.ymax])})


def _scenario_23():
    """Scenario 23 of the 6.6.1 generator (the thesis' representative number), its UAV and threats."""
    sc = random_scenario("comparison", 23)
    return sc, sc.vehicles[0], sc.threat_arrays()


def _bounded_data(G: Any) -> dict[str, np.ndarray]:
    xy = G.graph["xy"]
    E = np.array(list(G.edges()), dtype=int).reshape(-1, 2)
    cells = G.graph["cells"]
    return {"sites": G.graph["sites"], "xy": xy, "edges": E,
            "border_edge": np.array([G.edges[u, v]["border"] for u, v in E], dtype=bool),
            "cell_xy": np.concatenate(cells), "cell_offsets": np.cumsum([0] + [len(c) for c in cells]),
            "area": np.array([G.graph["area"].xmin, G.graph["area"].xmax, G.graph["area"].ymin, G.graph["area"].ymax])}


def _bounded(n: int, target: str, title: str) -> Result:
    P, area, seed = _sites(n)
    G = bounded_voronoi(P, area)
    res = voronoi_residuals(G)
    xy = G.graph["xy"]
    border = np.array([G.nodes[k]["border"] for k in G.nodes])
    corners = sum(bool(np.any(np.all(np.isclose(xy, c), axis=1)))
                  for c in [(area.xmin, area.ymin), (area.xmax, area.ymin), (area.xmax, area.ymax), (area.xmin, area.ymax)])
    rows = [{"threats": n, "cells": len(G.graph["cells"]), "nodes": G.number_of_nodes(), "edges": G.number_of_edges(),
             "border_nodes": int(border.sum()), "corner_nodes": int(corners),
             "cell_area_error_rel": res["area_error"], "node_equidistance_km": res["node_equidistance"],
             "edge_equidistance_km": res["edge_equidistance"], "sites_outside_own_cell": res["site_outside"]}]
    notes = [_RANDOM_NOTE.format(n=n, seed=seed, a=area.xmax),
             "Built by reflecting the sites across a box around the area (one scipy Voronoi call) and clipping "
             "to the area, instead of Appendix A's four repair passes; the residual columns certify that the "
             "cells partition the area (areas sum to the box) and that the nodes are Voronoi nodes."]
    return Result(target, title, rows, notes=notes, data=_bounded_data(G))


#: The six diagram figures: id -> (threats, complete?, title, figure function).
VORONOI_FIGURES = {
    "fig-6.1": (30, False, "Incomplete Voronoi diagram for 30 threats (scipy / voronoin)", plots.fig_6_1),
    "fig-6.3": (30, True, "Complete Voronoi diagram for 30 threats", plots.fig_6_3),
    "fig-6.4": (50, False, "Incomplete Voronoi graph for 50 random threats in 200 x 200", plots.fig_6_4),
    "fig-6.5": (50, True, "Complete Voronoi graph for 50 random threats in 200 x 200", plots.fig_6_5),
    "fig-6.6": (100, False, "Incomplete Voronoi graph for 100 random threats in 200 x 200", plots.fig_6_6),
    "fig-6.7": (100, True, "Complete Voronoi graph for 100 random threats in 200 x 200", plots.fig_6_7),
}


def _diagram_target(tid: str, n: int, complete: bool, title: str):
    def target(profile: str) -> Result:
        res = (_bounded if complete else _unbounded)(n, tid, title)
        return res.set_status(*rule_status(tid, res))

    target.__name__ = target.__qualname__ = "fig_" + tid[4:].replace(".", "_")
    target.__doc__ = f"Thesis {tid}: {title}."
    return target


for _tid, (_n, _complete, _title, _fig) in VORONOI_FIGURES.items():
    register(_tid, _title, page="graph",
             figures={_fig.__name__: (_bounded_adapter if _complete else _unbounded_adapter)(_fig)})(
        _diagram_target(_tid, _n, _complete, _title))


@register("fig-6.2", "Delaunay triangulation for 30 threats", page="graph", figures={"fig_6_2": _fig_6_2})
def fig_6_2(profile: str) -> Result:
    from scipy.spatial import ConvexHull

    P, area, seed = _sites(30)
    U = unbounded_voronoi(P)
    T = U["delaunay"]
    # empty-circumcircle property, checked by brute force over all sites
    A, B, C = P[T[:, 0]], P[T[:, 1]], P[T[:, 2]]
    d = 2 * (A[:, 0] * (B[:, 1] - C[:, 1]) + B[:, 0] * (C[:, 1] - A[:, 1]) + C[:, 0] * (A[:, 1] - B[:, 1]))
    ux = ((A ** 2).sum(1) * (B[:, 1] - C[:, 1]) + (B ** 2).sum(1) * (C[:, 1] - A[:, 1])
          + (C ** 2).sum(1) * (A[:, 1] - B[:, 1])) / d
    uy = ((A ** 2).sum(1) * (C[:, 0] - B[:, 0]) + (B ** 2).sum(1) * (A[:, 0] - C[:, 0])
          + (C ** 2).sum(1) * (B[:, 0] - A[:, 0])) / d
    cen = np.column_stack([ux, uy])
    rad = np.linalg.norm(A - cen, axis=1)
    dist = np.linalg.norm(P[None] - cen[:, None], axis=-1)
    violations = int(np.sum(dist < rad[:, None] * (1 - 1e-9)))
    h = len(ConvexHull(P).vertices)
    rows = [{"threats": 30, "triangles": int(len(T)), "triangles_euler_2n_minus_2_minus_h": 2 * 30 - 2 - h,
             "hull_sites": h, "sites_inside_a_circumcircle": violations,
             "voronoi_nodes": int(len(U["vertices"]))}]
    res = Result("fig-6.2", "Delaunay triangulation for 30 threats", rows,
                 notes=[_RANDOM_NOTE.format(n=30, seed=seed, a=area.xmax),
                        "The Voronoi nodes are the circumcentres of the Delaunay triangles (6.2.1): as many nodes "
                        "as triangles, and no site inside any circumcircle."],
                 data={"sites": P, "delaunay": T, "area": np.array([area.xmin, area.xmax, area.ymin, area.ymax])})
    return res.set_status(*rule_status("fig-6.2", res))


@register("eq-6.3.1", "Threat cost of an edge: the three-point rule (eq. 6.3.1) against the exact integral",
          page="graph", figures={"fig_6_8": _fig_6_8})
def eq_6_3_1(profile: str) -> Result:
    sc, v, ta = _scenario_23()
    G = extended_graph(bounded_voronoi(ta.positions[:, :2], sc.area), v.start, v.goal)
    out = {}
    for rule in ("exact", "three-point"):
        out[rule] = assign_costs(G, ta.positions, ta.strengths, rule=rule, height=2.0)["risk"]
    ratio = out["three-point"] / out["exact"]
    ok = np.isfinite(ratio) & (out["exact"] > 0)
    rel3 = np.abs(ratio[ok] / 3.0 - 1.0)
    # the best and worst path by each rule
    paths = {}
    for rule in ("exact", "three-point"):
        for (u, w), c in zip(G.edges(), out[rule]):
            G.edges[u, w]["c_" + rule] = c
        paths[rule], _ = dijkstra_path(G, G.graph["source"], G.graph["target"], "c_" + rule)
    xy = G.graph["xy"]
    pts_e, pts_3 = xy[paths["exact"]], xy[paths["three-point"]]

    def exact(pts: np.ndarray) -> float:
        P3 = np.column_stack([pts, np.full(len(pts), 2.0)])
        return float(np.sum(segment_threat_cost(P3[:-1], P3[1:], ta.positions, ta.strengths)))

    rows = [{"edges": int(ok.sum()), "median_ratio_three_point_to_exact": float(np.median(ratio[ok])),
             "min_ratio": float(np.min(ratio[ok])), "max_ratio": float(np.max(ratio[ok])),
             "median_rel_error_of_rule_over_3": float(np.median(rel3)),
             "p90_rel_error_of_rule_over_3": float(np.quantile(rel3, 0.9)),
             "same_path": paths["exact"] == paths["three-point"],
             "exact_exposure_of_exact_path": exact(pts_e), "exact_exposure_of_three_point_path": exact(pts_3)}]
    # the illustration: one edge, its three points and their distances to a threat
    a, b, th = np.array([20.0, 30.0]), np.array([80.0, 60.0]), np.array([55.0, 25.0])
    notes = ["Eq. 6.3.1 as printed has no factor 1/3: it is three times the midpoint-rule estimate of the exposure "
             "integral, so on the Voronoi edges of scenario 23 (6.6.1, 2 km height) the ratio to the exact "
             "integral (Theorem 1) is close to 3. Dividing the rule by 3 leaves the quadrature error in the "
             "rows. A constant factor does not change the least-cost path when k = 1; it does change the balance "
             "of eq. 6.3.3 for k < 1."]
    return Result("eq-6.3.1", "Threat cost of an edge: the three-point rule (eq. 6.3.1) against the exact integral",
                  rows, notes=notes, data={"a": a, "b": b, "threat": th, "ratio": ratio[ok]})


@register("fig-6.9", "A selected Voronoi path and the tuned path after local optimisation", page="graph",
          figures={"fig_6_9": _fig_6_9, "fig_6_9_3d": _fig_6_9_3d})
def fig_6_9(profile: str) -> Result:
    sc, v, ta = _scenario_23()
    plan = voronoi_plan(sc, rule="exact", k=0.5, scale="auto", refine=True)
    G = plan.graph
    raw = plan.info["graph_waypoints"]
    # Dijkstra versus the backward DP (corrected) and the DP as printed, on this graph
    dist, _ = backward_dp(G, G.graph["target"], "cost")
    dj = np.array([dijkstra_path(G, s, G.graph["target"], "cost")[1] for s in list(G.nodes())[:: max(1, len(G) // 60)]])
    dp = dist[:: max(1, len(G) // 60)]
    printed, _ = printed_dp(G, G.graph["target"], "cost")
    pr = np.array([printed[k] for k in G.nodes()])
    wrong = np.isfinite(dist) & (pr > dist * (1 + 1e-12))
    # how often the printed DP misses the optimal start cost over many 6.6.1 scenarios
    n_sc = 10 if profile == "quick" else 100
    gaps = []
    for k in range(n_sc):
        sk = random_scenario("comparison", k)
        tk = sk.threat_arrays()
        Gk = extended_graph(bounded_voronoi(tk.positions[:, :2], sk.area), sk.vehicles[0].start, sk.vehicles[0].goal)
        assign_costs(Gk, tk.positions, tk.strengths, k=0.5, height=2.0, scale="auto")
        pk, _ = printed_dp(Gk, Gk.graph["target"], "cost")
        dk, _ = backward_dp(Gk, Gk.graph["target"], "cost")
        s_k = Gk.graph["source"]
        gaps.append(pk[s_k] / dk[list(Gk.nodes()).index(s_k)] - 1.0)
    gaps = np.array(gaps)
    # 3D path over altitude layers 1:0.5:10 km (Appendix A main file)
    layers = np.arange(1.0, 10.0 + 1e-9, 0.5)
    p3 = path_3d(plan.waypoints[:, :2], layers, v.start, v.goal, ta.positions, ta.strengths, k=0.5,
                 scale=plan.info["scale"])
    flat = path_3d(plan.waypoints[:, :2], [v.start[2]], v.start, v.goal, ta.positions, ta.strengths, k=0.5,
                   scale=plan.info["scale"])
    ref = plan.info["refine"]
    rows = [{"path": "Voronoi (Dijkstra)", "waypoints": int(len(raw)), "cost": ref["cost_before"],
             "length_km": float(np.sum(np.linalg.norm(np.diff(raw, axis=0), axis=1)))},
            {"path": "tuned (6.4.1)", "waypoints": int(len(plan.waypoints)), "cost": plan.cost,
             "length_km": plan.length, "exposure": plan.exposure},
            {"path": "3D, layers 1-10 km", "waypoints": int(len(p3.waypoints)), "cost": p3.cost,
             "length_km": float(np.sum(np.linalg.norm(np.diff(p3.waypoints, axis=0), axis=1)))},
            {"path": "same, flat at 2 km", "waypoints": int(len(flat.waypoints)), "cost": flat.cost},
            {"path": f"printed DP of 6.3.2 on scenarios 0-{n_sc - 1}", "start_cost_wrong_in": int(np.sum(gaps > 1e-12)),
             "scenarios": n_sc, "median_excess_when_wrong": float(np.median(gaps[gaps > 1e-12])) if np.any(gaps > 1e-12)
             else 0.0, "max_excess": float(gaps.max())}]
    notes = ["Scenario 23 of the 6.6.1 generator (the thesis does not print the scenario of fig. 6.9). Cost: eq. "
             "6.3.3 with k = 0.5, the exact exposure at 2 km, scaled so a typical edge's exposure counts like its "
             "length (the thesis prints no normalisation).",
             "LocMinPer2 is called but not printed in Appendix A: the end-point and along-path searches follow "
             "6.4.1 (radius from the nearest threat and the sector lengths; a move needs a 10 % lower cost, "
             "riskTol = 0.1; MinStep = 0.5 km).",
             f"Dijkstra and the corrected backward DP agree on every sampled node (max difference "
             f"{float(np.max(np.abs(dj - dp))):.2e}). The DP of 6.3.2 as printed leaves {int(wrong.sum())} of "
             f"{len(G)} nodes with a cost-to-go above the optimum (erratum: see uavtraj.graph.search).",
             "With the 1/d^4 exposure and radars on the ground, flying higher always lowers the exposure, so the "
             "3D path climbs to the top layer and the cost is length-limited (PathGen3D is not printed)."]
    res = Result("fig-6.9", "A selected Voronoi path and the tuned path after local optimisation", rows,
                 notes=notes,
                 data={"graph_waypoints": raw, "tuned": plan.waypoints, "path3d": p3.waypoints,
                       "sites": ta.positions[:, :2], "ranges": ta.ranges, **_bounded_data(G),
                       "printed_dp_wrong": int(wrong.sum()), "dp_vs_dijkstra": float(np.max(np.abs(dj - dp)))})
    return res.set_status(*rule_status("fig-6.9", res))


@register("lclr-demo", "Length-constrained least-risk paths with fictitious threats (6.5.2)", page="graph",
          figures={"lclr_pareto": _lclr_pareto, "lclr_paths": _lclr_paths})
def lclr_demo(profile: str) -> Result:
    sc, v, ta = _scenario_23()
    n_f, seed = 200, 2026
    sites = np.concatenate([ta.positions[:, :2], fictitious_sites(sc.area, n_f, np.random.default_rng(seed))])
    G = extended_graph(bounded_voronoi(sites, sc.area), v.start, v.goal)
    assign_costs(G, ta.positions, ta.strengths, rule="exact", height=2.0)
    s, t = G.graph["source"], G.graph["target"]
    front = pareto_front(G, s, t)
    Lf = np.array([f[0] for f in front])
    Rf = np.array([f[1] for f in front])
    n_b = 6 if profile == "quick" else 24
    bounds = np.linspace(Lf[0], Lf[-1], n_b)
    rows, chosen = [], []
    xy = G.graph["xy"]
    for b in bounds:
        r = lclr_solve(G, s, t, float(b))
        r0 = lclr_solve(G, s, t, float(b), preprocess=False)
        on_front = float(Rf[np.searchsorted(Lf, b, side="right") - 1])
        rows.append({"length_bound_km": float(b), "risk": r.risk, "length_km": r.length,
                     "front_risk_at_bound": on_front, "solved_by": r.solved_by,
                     "labels": r.labels_created, "labels_without_preprocessing": r0.labels_created,
                     "arcs_after_preprocessing": r.arcs[1], "arcs": r.arcs[0]})
        chosen.append(xy[r.path])
    picks = [0, n_b // 3, n_b - 1]
    paths = {f"path_{i}": chosen[i] for i in picks}
    notes = [f"Scenario 23 (6.6.1) with {n_f} zero-strength fictitious threats (seed {seed}) added to the Voronoi "
             "sites (6.5.2 step 2); risk = exact exposure of the real threats at 2 km, length in km.",
             f"The Pareto front ({len(front)} efficient paths) comes from one label-setting run without the "
             "incumbent bound; every constrained solution lies on it (column front_risk_at_bound), which "
             "cross-checks the two.",
             "The thesis prints no LCLR example; this target demonstrates 6.5.2 and its exactness."]
    res = Result("lclr-demo", "Length-constrained least-risk paths with fictitious threats (6.5.2)", rows,
                 notes=notes,
                 data={"front_length": Lf, "front_risk": Rf, "bounds": bounds, "picks": np.array(picks),
                       "sites": ta.positions[:, :2], "ranges": ta.ranges, "fictitious": sites[len(ta):],
                       "area": np.array([sc.area.xmin, sc.area.xmax, sc.area.ymin, sc.area.ymax]), **paths})
    return res.set_status(*rule_status("lclr-demo", res))
