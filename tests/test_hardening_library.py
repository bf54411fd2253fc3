"""Bad numbers never give a wrong answer: every public numeric entry point raises ScenarioError naming the argument.

The table ``CASES`` holds one valid call per public function of :mod:`uavtraj.risk`,
:mod:`uavtraj.exposure`, :mod:`uavtraj.graph` and :mod:`uavtraj.ocp`.  Each numeric argument
of each call (a number, or the first number of an array) is replaced in turn by ``nan``,
``inf``, ``-inf``, ``1e300`` and by a string and a boolean, and the call must raise
:class:`~uavtraj.errors.ScenarioError` whose field is that argument.  Two guards catch new
members of the class: every public callable of those modules must have a row here (or a
reason to be exempt), and every parameter that is typed or defaulted as a number must be
one of its row's arguments.
"""

from __future__ import annotations

import copy
import importlib
import inspect
import math
import re
import warnings

import networkx as nx
import numpy as np
import pytest

from uavtraj import exposure, risk
from uavtraj.errors import ScenarioError
from uavtraj.scenario import Area, Scenario, Threat, Vehicle

NAN, INF = math.nan, math.inf
BAD = (NAN, INF, -INF, 1e300)
BAD_TYPES = ("1", True)

MODULES = ["uavtraj.risk", "uavtraj.exposure", "uavtraj.graph", "uavtraj.ocp"] + [
    f"uavtraj.graph.{m}" for m in ("costs", "extended", "lclr", "orlib", "planners", "refine", "search",
                                   "visibility", "voronoi")
] + [f"uavtraj.ocp.{m}" for m in ("comparison", "direct", "shooting", "single_radar", "terrain", "thesis",
                                  "two_radar")]

#: Public callables that take no number of their own, with the reason.
EXEMPT = {
    "GraphPlan": "result record", "LCLRResult": "result record", "Path3DResult": "result record",
    "RefineResult": "result record", "DirectSolution": "result record", "ComparisonPath": "result record",
    "SingleRadarPath": "result record (built by single_radar_path; its methods have rows)",
    "LocalOptimum": "result record", "MeshRow": "result record", "IndirectCheck": "result record",
    "Extremal": "result record", "ShootingSolution": "result record", "TerrainSolution": "result record",
    "Geometry": "result record", "ThreatArrays": "checked in tests/test_hardening_library.py::test_threat_arrays",
    "node_xy": "reads the positions a graph builder wrote", "voronoi_residuals": "reads a built diagram",
    "printed_dp_counterexample": "no arguments", "read_rcsp": "a file reader: test_rcsp_binary_file",
    "terrain_ode": "an internal cache keyed by the number of hills",
    "backward_dp": "graph weights only: test_graph_weights", "dijkstra_path": "graph weights only: test_graph_weights",
    "printed_dp": "graph weights only: test_graph_weights", "arc_arrays": "graph weights only: test_graph_weights",
    "lclr_path": "graph weights: test_graph_weights; length_bound has a row under lclr_solve",
}

SC = Scenario(Area(0, 100, 0, 100, 0, 20), (Threat((50.0, 60.0, 0.0), 10.0), Threat((30.0, 30.0, 0.0), 7.0)),
              (Vehicle((10.0, 10.0, 2.0), (90.0, 90.0, 2.0)),))
TH = list(SC.threats)


def _graph():
    from uavtraj.graph import bounded_voronoi

    return bounded_voronoi([(25.0, 50.0), (75.0, 50.0)], (0.0, 100.0, 0.0, 100.0))


def _lclr_graph():
    G = nx.DiGraph()
    G.add_edge("s", "a", risk=1.0, length=5.0)
    G.add_edge("a", "t", risk=1.0, length=5.0)
    G.add_edge("s", "t", risk=5.0, length=3.0)
    return G


def _direct():
    from uavtraj.ocp import solve_direct

    return solve_direct((0.0, 0.0), (20.0, 0.0), [(5.0, 5.0), (15.0, -5.0)], n=10)


def _single():
    from uavtraj.ocp import single_radar_path

    return single_radar_path(1.0, 1.0, 0.5)


RAD = [(5.0, 5.0), (15.0, -5.0)]
SEG = dict(start=(0.0, 0.0), goal=(20.0, 0.0), radars=RAD, strengths=[1.0, 1.0])

#: name -> (callable or a factory of it, valid keyword arguments, arguments not to corrupt, values accepted).
#: ``accepted`` maps an argument to the bad values it takes on purpose (documented), e.g. an infinite bound.
CASES: dict[str, tuple] = {
    # -- risk
    "soft_step": (risk.soft_step, dict(x=0.5, x0=0.0, s=1.0)),
    "hit_probability": (risk.hit_probability, dict(points=[[0.0, 30.0]], threats=TH, t=0.0, altitude=2.0)),
    "destruction_probability": (risk.destruction_probability, dict(points=[[0.0, 30.0]], threats=TH, t=0.0,
                                                                   altitude=2.0)),
    "crash_probability": (risk.crash_probability, dict(h=[0.01], h_cr=0.02, s_cr=0.002)),
    "survival_risk": (risk.survival_risk, dict(h=[1.0], h_sur=5.0, s_sur=1.0)),
    "collision_probability": (risk.collision_probability, dict(D=[1.0], d_co=1.0, s_co=0.2)),
    "overall_risk": (risk.overall_risk, dict(points=[[0.0, 30.0]], threats=TH, others=[[1.0, 1.0, 1.0]], t=0.0,
                                             altitude=2.0)),
    "as_threat_arrays": (risk.as_threat_arrays, dict(threats=TH, t=0.0)),
    "RiskModel": (risk.RiskModel, dict(sk1=12.0, sk2=2.4, sk3=0.1, reference_range=65.0, inner_fraction=0.1, gamma=0.0,
                                       h_cr=0.02, s_cr=0.002, h_sur=5.0, s_sur=1.0, d_co=1.0, s_co=0.2)),
    # -- exposure
    "threat_positions": (exposure.threat_positions, dict(threats=[(0.0, 0.0)], strengths=[1.0])),
    "radar_cost": (exposure.radar_cost, dict(points=[[2.0, 0.0]], threats=[(0.0, 0.0)], strengths=[16.0])),
    "segment_exposure": (exposure.segment_exposure, dict(a=[[0.0, 1.0]], b=[[1.0, 1.0]], threats=[(0.0, 0.0)],
                                                         strengths=[1.0], speed=1.0)),
    "polyline_exposure": (exposure.polyline_exposure, dict(points=[(0.0, 1.0), (1.0, 1.0)], threats=[(0.0, 0.0)],
                                                           strengths=[1.0], speed=1.0)),
    "three_point_edge_cost": (exposure.three_point_edge_cost, dict(a=[[0.0, 1.0]], b=[[1.0, 1.0]],
                                                                   threats=[(0.0, 0.0)], strengths=[1.0])),
    "weighted_edge_cost": (exposure.weighted_edge_cost, dict(threat_cost=[1.0], length=[2.0], k=0.5), (),
                           {"threat_cost": (INF, 1e300)}),
    "quadrature_exposure": (exposure.quadrature_exposure, dict(points=[(0.0, 1.0), (1.0, 1.0)], threats=[(0.0, 0.0)],
                                                               strengths=[1.0], speed=1.0, rtol=1e-8)),
    "theorem1_printed": (exposure.theorem1_printed, dict(a=(0.0, 1.0), b=(1.0, 1.5), radar=(0.0, 0.0), strength=1.0,
                                                         speed=1.0)),
    # -- graph
    "bounded_voronoi": ("uavtraj.graph:bounded_voronoi", dict(sites=[(25.0, 50.0), (75.0, 50.0)],
                                                              area=(0.0, 100.0, 0.0, 100.0), tol=1e-6)),
    "unbounded_voronoi": ("uavtraj.graph:unbounded_voronoi", dict(sites=[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)],
                                                                  far=5.0)),
    "site_positions": ("uavtraj.graph.voronoi:site_positions", dict(sites=[(0.0, 0.0)])),
    "cell_area": ("uavtraj.graph:cell_area", dict(poly=[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)])),
    "containing_cell": ("uavtraj.graph:containing_cell", dict(G=_graph, point=(10.0, 10.0))),
    "extended_graph": ("uavtraj.graph:extended_graph", dict(G=_graph, start=(10.0, 50.0), goal=(90.0, 50.0))),
    "edge_segments": ("uavtraj.graph:edge_segments", dict(G=_graph, height=2.0)),
    "assign_costs": ("uavtraj.graph:assign_costs", dict(G=_graph, threats=[(50.0, 60.0)], strengths=[1.0], k=0.5,
                                                        height=2.0, scale=1.0, speed=1.0, step=0.5), (),
                     {"scale": (1e300,)}),
    "risk_integral": ("uavtraj.graph:risk_integral", dict(A=[[0.0, 0.0]], B=[[10.0, 0.0]], threats=TH, step=0.5, t=0.0,
                                                          altitude=2.0)),
    "segment_threat_cost": ("uavtraj.graph:segment_threat_cost", dict(A=[[0.0, 0.0]], B=[[10.0, 0.0]],
                                                                      threats=[(5.0, 5.0)], strengths=[1.0],
                                                                      speed=1.0, step=0.5)),
    "lclr_solve": ("uavtraj.graph:lclr_solve", dict(G=_lclr_graph, source="s", target="t", length_bound=10.0), (),
                   {"length_bound": (INF, 1e300)}),
    "pareto_front": ("uavtraj.graph:pareto_front", dict(G=_lclr_graph, source="s", target="t", length_bound=10.0), (),
                     {"length_bound": (INF, 1e300)}),
    "brute_force_lclr": ("uavtraj.graph:brute_force_lclr", dict(G=_lclr_graph, source="s", target="t",
                                                                length_bound=10.0), (), {"length_bound": (INF, 1e300)}),
    "lclr_arrays": ("uavtraj.graph:lclr_arrays", dict(n=3, tail=[0, 1, 0], head=[1, 2, 2], risk=[1.0, 1.0, 5.0],
                                                      length=[5.0, 5.0, 3.0], source=0, target=2, length_bound=10.0,
                                                      node_risk=[0.0, 0.0, 0.0], node_length=[0.0, 0.0, 0.0]), (),
                    {"length_bound": (INF, 1e300), "risk": (INF, 1e300), "node_risk": (1e300,)}),
    "dp_path": ("uavtraj.graph:dp_path", dict(G=_lclr_graph, source="s", succ=[2, 2, -1])),
    "threat_polygons": ("uavtraj.graph:threat_polygons", dict(centres=[(50.0, 50.0)], radii=[10.0], sides=8,
                                                              margin=0.5)),
    "visibility_graph": ("uavtraj.graph:visibility_graph",
                         dict(polygons=[[(40.0, 40.0), (60.0, 40.0), (50.0, 60.0)]],
                              points=[(20.0, 50.0), (80.0, 50.0)], eps=1e-7)),
    "fictitious_sites": ("uavtraj.graph:fictitious_sites", dict(area=SC.area, n=3, rng=lambda: np.random.default_rng(1))),
    "voronoi_plan": ("uavtraj.graph:voronoi_plan", dict(scenario=SC, vehicle=0, k=0.5, scale=1.0, height=2.0,
                                                        risk_tol=0.1, length_bound=200.0, n_fictitious=2, seed=0,
                                                        max_tries=1), ("seed",), {"scale": (1e300,)}),
    "visibility_plan": ("uavtraj.graph:visibility_plan", dict(scenario=SC, vehicle=0, sides=8, margin=0.5, k=0.5,
                                                              height=2.0, scale=1.0), (), {"scale": (1e300,)}),
    "polyline_cost": ("uavtraj.graph:polyline_cost", dict(points=[(0.0, 0.0), (10.0, 0.0)], threats=[(5.0, 5.0)],
                                                          strengths=[1.0], k=0.5, scale=1.0, height=2.0), (),
                      {"scale": (1e300,)}),
    "refine_path": ("uavtraj.graph:refine_path", dict(waypoints=[(0.0, 0.0), (5.0, 1.0), (10.0, 0.0)],
                                                      threats=[(5.0, 5.0)], strengths=[1.0], k=0.5, scale=1.0,
                                                      height=2.0, risk_tol=0.1, min_step=0.5, rings=1, directions=4,
                                                      max_passes=1, length_bound=30.0), (), {"scale": (1e300,)}),
    "path_3d": ("uavtraj.graph:path_3d", dict(path2d=[(0.0, 0.0), (10.0, 0.0), (20.0, 0.0)], z_levels=[1.0, 5.0],
                                              start=(0.0, 0.0, 1.0), goal=(20.0, 0.0, 1.0), threats=[(10.0, 0.0, 0.0)],
                                              strengths=[1.0], k=0.5, scale=1.0, max_climb=1.0), (),
                {"scale": (1e300,)}),
    # -- ocp
    "solve_direct": ("uavtraj.ocp:solve_direct", dict(**SEG, q1=0.0, max_length=40.0, n=10,
                                                      init=[(0.0, 0.0), (10.0, 1.0), (20.0, 0.0)], speed=1.0,
                                                      tol=1e-6, max_iter=5, guard=0.0)),
    "resample": ("uavtraj.ocp.direct:resample", dict(points=[(0.0, 0.0), (1.0, 0.0)], n=4)),
    "shooting_variables": ("uavtraj.ocp.direct:shooting_variables", dict(pts=[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)],
                                                                        max_length=3.0)),
    "single_radar_path": ("uavtraj.ocp:single_radar_path", dict(r0=1.0, rf=1.0, theta_f=0.5, strength=1.0,
                                                                speed=1.0)),
    "chord_cost": ("uavtraj.ocp:chord_cost", dict(r0=1.0, rf=1.0, theta_f=0.5, strength=1.0, speed=1.0)),
    "infimum_cost": ("uavtraj.ocp:infimum_cost", dict(r0=1.0, rf=1.0, strength=1.0, speed=1.0)),
    "theorem2_radius": ("uavtraj.ocp.single_radar:theorem2_radius", dict(r0=1.0, theta_f=0.5, theta=[0.1])),
    "SingleRadarPath.radius": (lambda: _single().radius, dict(theta=[0.1])),
    "SingleRadarPath.points": (lambda: _single().points, dict(n=5)),
    "single_radar_shooting": ("uavtraj.ocp:single_radar_shooting", dict(r0=1.0, rf=1.0, theta_f=0.5, strength=1.0,
                                                                        speed=1.0, n_scan=8, n_out=11)),
    "heading_rate": ("uavtraj.ocp:heading_rate", dict(points=[1.0, 0.0], psi=1.0, radars=[(0.0, 0.0)], strengths=[1.0],
                                                      q1=0.0)),
    "integrate_extremal": ("uavtraj.ocp:integrate_extremal", dict(start=(1.0, 0.0), psi0=0.0, length=1.0,
                                                                  radars=[(0.0, 0.0)], strengths=[1.0], q1=0.0,
                                                                  n_out=5)),
    "shoot": ("uavtraj.ocp:shoot", dict(start=(1.0, 0.0), goal=(2.0, 0.0), radars=[(0.0, 0.0)], strengths=[1.0],
                                        psi0=0.0, length=1.0, q1=0.0, speed=1.0, tol=1e-8, max_iter=3, n_out=5)),
    "shoot_multiple": ("uavtraj.ocp:shoot_multiple", dict(start=(1.0, 0.0), goal=(2.0, 0.0), radars=[(0.0, 0.0)],
                                                          strengths=[1.0], guess=[(1.0, 0.0), (1.5, 0.0), (2.0, 0.0)],
                                                          psi_guess=[0.0, 0.0], length=1.0, q1=0.0, speed=1.0, arcs=2,
                                                          tol=1e-8, max_iter=3, n_out=5)),
    "straight_line": ("uavtraj.ocp:straight_line", dict(start=(0.0, 0.0), goal=(20.0, 0.0), radars=RAD,
                                                        strengths=[1.0, 1.0], speed=1.0)),
    "bisector_path": ("uavtraj.ocp:bisector_path", dict(start=(0.0, 0.0), goal=(20.0, 0.0), r1=(5.0, 5.0),
                                                        r2=(15.0, -5.0), strengths=(1.0, 1.0), speed=1.0)),
    "bisector_intercepts_printed": ("uavtraj.ocp.comparison:bisector_intercepts_printed",
                                    dict(start=(0.0, 0.0), goal=(20.0, 0.0), r1=(5.0, 5.0), r2=(15.0, -5.0))),
    "apollonius_circle": ("uavtraj.ocp.comparison:apollonius_circle", dict(r1=(0.0, 0.0), r2=(1.0, 0.0), a1=16.0,
                                                                           a2=1.0)),
    "apollonius_path": ("uavtraj.ocp:apollonius_path", dict(start=(0.0, 0.0), goal=(20.0, 0.0), r1=(5.0, 5.0),
                                                            r2=(15.0, -5.0), a1=2.0, a2=1.0, speed=1.0, n_arc=20)),
    "comparison_path": ("uavtraj.ocp:comparison_path", dict(start=(0.0, 0.0), goal=(20.0, 0.0), r1=(5.0, 5.0),
                                                            r2=(15.0, -5.0), a1=2.0, a2=1.0, speed=1.0)),
    "winding": ("uavtraj.ocp.two_radar:winding", dict(points=[(0.0, 0.0), (10.0, 8.0), (20.0, 0.0)], radars=RAD)),
    "sides": ("uavtraj.ocp.two_radar:sides", dict(points=[(0.0, 0.0), (10.0, 8.0), (20.0, 0.0)], radars=RAD)),
    "passing_class": ("uavtraj.ocp:passing_class", dict(points=[(0.0, 0.0), (10.0, 8.0), (20.0, 0.0)], radars=RAD)),
    "class_guesses": ("uavtraj.ocp:class_guesses", dict(start=(0.0, 0.0), goal=(20.0, 0.0), radars=RAD)),
    "check_single_radar_existence": ("uavtraj.ocp.two_radar:check_single_radar_existence",
                                     dict(start=(0.0, 1.0), goal=(1.0, 1.0), radar=(0.5, -5.0))),
    "multistart": ("uavtraj.ocp:multistart", dict(**SEG, q1=0.0, max_length=40.0, n=10)),
    "has_minimiser": ("uavtraj.ocp:has_minimiser", dict(sol=_direct, factor=2, grow=0.01, shrink=0.1)),
    "mesh_refinement": ("uavtraj.ocp:mesh_refinement", dict(**SEG, ns=[10, 20], q1=0.0, max_length=40.0,
                                                            init=[(0.0, 0.0), (10.0, 1.0), (20.0, 0.0)])),
    "detour_sweep": ("uavtraj.ocp:detour_sweep", dict(**SEG, lengths=[30.0], init=[(0.0, 0.0), (10.0, 1.0), (20.0, 0.0)],
                                                      n=10, q1=0.0)),
    "solve_between": ("uavtraj.ocp:solve_between", dict(**SEG, q1=0.0, max_length=40.0, n=10, max_iter=5,
                                                        inits=[[(0.0, 0.0), (10.0, 1.0), (20.0, 0.0)]])),
    "indirect_check": ("uavtraj.ocp:indirect_check", dict(sol=_direct, arcs=2)),
    "GaussianTerrain": ("uavtraj.ocp.terrain:GaussianTerrain", dict(hills=((0.0, 0.0, 1.0, 1.0),), base=0.0)),
    "TerrainProblem": ("uavtraj.ocp.terrain:TerrainProblem", dict(terrain=lambda: _terrain(), clearance=0.1, q1=1.0,
                                                                  q2=1.0, speed=1.0)),
    "solve_terrain_direct": ("uavtraj.ocp.terrain:solve_terrain_direct",
                             dict(problem=lambda: _problem(), start=(0.0, 0.0), goal=(20.0, 4.0), n=4,
                                  init=[(0.0, 0.0), (10.0, 2.0), (20.0, 4.0)])),
    "solve_terrain_shooting": ("uavtraj.ocp.terrain:solve_terrain_shooting",
                               dict(problem=lambda: _problem(), start=(0.0, 0.0), goal=(20.0, 4.0), arcs=1, n_out=5)),
    "local_heading": ("uavtraj.ocp.terrain:local_heading", dict(problem=lambda: _problem(),
                                                                points=[(0.0, 0.0), (1.0, 0.0), (2.0, 1.0)])),
    "heading_rate_terrain": ("uavtraj.ocp.terrain:heading_rate_terrain", dict(problem=lambda: _problem(), x=1.0, y=0.5,
                                                                              psi=0.3)),
    "costates": ("uavtraj.ocp.terrain:costates", dict(problem=lambda: _problem(), x=1.0, y=0.5, psi=0.3)),
    "heading_rate_printed": ("uavtraj.ocp.terrain:heading_rate_printed", dict(problem=lambda: _problem(), x=1.0, y=0.5,
                                                                              psi=0.3)),
    "track_distance": ("uavtraj.ocp.terrain:track_distance", dict(P=[(0.0, 1.0)], Q=[(0.0, 0.0), (1.0, 0.0)])),
    "geometry": ("uavtraj.ocp.thesis:geometry", dict(scenario=1, value=9.5)),
}


def _terrain():
    from uavtraj.ocp.terrain import GaussianTerrain

    return GaussianTerrain(((6.0, 1.0, 0.9, 2.0),))


def _problem():
    from uavtraj.ocp.terrain import TerrainProblem

    return TerrainProblem(_terrain())


def _resolve(target):
    if isinstance(target, str):
        mod, name = target.split(":")
        return getattr(importlib.import_module(mod), name)
    if inspect.isfunction(target) and target.__name__ == "<lambda>":
        return target()
    return target


def _is_number(x) -> bool:
    return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, (bool, np.bool_))


def _numeric(value) -> bool:
    """A number or a (nested) list/tuple/array of numbers."""
    if _is_number(value):
        return True
    if isinstance(value, np.ndarray):
        return value.dtype.kind in "iuf" and value.size > 0
    if isinstance(value, (list, tuple)) and value:
        return all(_numeric(v) for v in value)
    return False


def _corrupt(value, bad):
    """``value`` with its first number replaced by ``bad``."""
    if _is_number(value):
        return bad
    seq = copy.deepcopy(list(value.tolist() if isinstance(value, np.ndarray) else value))
    seq[0] = _corrupt(seq[0], bad)
    return seq


def _fresh(kwargs):
    """Keyword arguments with factories (graphs, solutions) called: every call gets its own objects."""
    return {k: (v() if callable(v) and not isinstance(v, type) else v) for k, v in kwargs.items()}


def _case(name):
    row = CASES[name]
    fn, kwargs = row[0], row[1]
    skip = set(row[2]) if len(row) > 2 else set()
    accepted = row[3] if len(row) > 3 else {}
    return fn, kwargs, skip, accepted


def _names_the_argument(err: ScenarioError, arg: str) -> bool:
    f = err.field or ""
    return f == arg or f.startswith((arg + "[", arg + ".")) or f.endswith("." + arg)


#: Rows whose valid call is slow (CasADi builds a multiple-shooting function) and runs in their own tests.
SLOW = {"indirect_check": "tests/test_ocp_two_radar.py"}


@pytest.mark.parametrize("name", sorted(set(CASES) - set(SLOW)))
def test_valid_call_runs(name):
    fn, kwargs, _, _ = _case(name)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        _resolve(fn)(**_fresh(kwargs))


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_numbers_raise_naming_the_argument(name):
    fn, kwargs, skip, accepted = _case(name)
    args = [k for k, v in kwargs.items() if k not in skip and not callable(v) and _numeric(v)]
    assert args, f"{name}: no numeric argument in its row"
    wrong = []
    for arg in args:
        for bad in BAD + BAD_TYPES:
            if any(bad is a or bad == a for a in accepted.get(arg, ())):
                continue
            kw = _fresh(kwargs)
            kw[arg] = _corrupt(kwargs[arg], bad)
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("error", RuntimeWarning)
                    _resolve(fn)(**kw)
            except ScenarioError as e:
                if not _names_the_argument(e, arg):
                    wrong.append(f"{arg}={bad!r}: field {e.field!r} ({e})")
            except Exception as e:  # noqa: BLE001 - any other outcome is the defect under test
                wrong.append(f"{arg}={bad!r}: {type(e).__name__}: {e}")
            else:
                wrong.append(f"{arg}={bad!r}: accepted")
    assert not wrong, f"{name}: " + "; ".join(wrong)


@pytest.mark.parametrize("name", sorted(n for n in CASES if len(CASES[n]) > 3))
def test_documented_extreme_values_are_accepted(name):
    fn, kwargs, _, accepted = _case(name)
    for arg, values in accepted.items():
        for v in values:
            kw = _fresh(kwargs)
            kw[arg] = _corrupt(kwargs[arg], v)
            with warnings.catch_warnings():
                warnings.simplefilter("error", RuntimeWarning)
                out = _resolve(fn)(**kw)
            if isinstance(out, np.ndarray):
                assert not np.any(np.isnan(out)), (name, arg, v)


def _public_callables():
    for modname in MODULES:
        mod = importlib.import_module(modname)
        for attr in getattr(mod, "__all__", ()):
            obj = getattr(mod, attr)
            if callable(obj):
                yield modname, attr, obj


def test_every_public_callable_has_a_row_or_a_reason():
    missing = sorted({f"{m}.{a}" for m, a, _ in _public_callables() if a not in CASES and a not in EXEMPT})
    assert not missing, f"add a row to CASES (or a reason to EXEMPT) for: {missing}"


_NUMERIC_HINT = re.compile(r"\b(float|int)\b")


def test_every_numeric_parameter_is_in_its_row():
    missing = []
    for name in CASES:
        fn, kwargs, skip, _ = _case(name)
        f = _resolve(fn)
        for p in inspect.signature(f).parameters.values():
            if p.name in kwargs or p.name in skip or p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
                continue
            ann = p.annotation if isinstance(p.annotation, str) else getattr(p.annotation, "__name__", "")
            numeric_default = _is_number(p.default)
            if numeric_default or _NUMERIC_HINT.search(str(ann)):
                missing.append(f"{name}({p.name})")
    assert not missing, f"numeric parameters without a bad-value row: {missing}"


# -- the specific cases of the hardening issue -------------------------------------------------------
def test_overall_risk_of_nan_or_inf_point():
    for bad in (NAN, INF):
        with pytest.raises(ScenarioError) as e:
            risk.overall_risk([[bad, 60.0, 2.0]], SC)
        assert e.value.field == "points" and "index (0, 0)" in str(e.value)


def test_polyline_exposure_of_a_huge_segment_raises_without_a_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ScenarioError, match=r"points.*1e\+300") as e:
            exposure.polyline_exposure([(0.0, 0.0), (1e300, 0.0)], SC)
    assert e.value.field == "points"


def test_a_far_threat_is_refused_by_the_scenario():
    d = SC.to_dict()
    d["threats"][0]["position"] = [1e300, 50.0, 0.0]
    with pytest.raises(ScenarioError) as e:
        Scenario.from_dict(d)
    assert e.value.field == "threats[0].position[0]"
    d = SC.to_dict()
    d["area"]["xmax"] = 1e300
    with pytest.raises(ScenarioError) as e:
        Scenario.from_dict(d)
    assert e.value.field == "area.xmax"


def test_bounded_voronoi_duplicate_message_gives_distance_and_tolerance():
    from uavtraj.graph import bounded_voronoi

    with pytest.raises(ScenarioError, match=r"0\.0005 km from sites\[0\].*tolerance 0\.001 km") as e:
        bounded_voronoi([(10.0, 10.0), (10.0005, 10.0)], (0.0, 100.0, 0.0, 100.0), tol=1e-3)
    assert e.value.field == "sites[1]"
    # two sites 2 m apart in a 200 km area are not duplicates
    G = bounded_voronoi([(10.0, 10.0), (10.002, 10.0)], (0.0, 200.0, 0.0, 200.0))
    assert len(G.graph["cells"]) == 2


def test_lclr_needs_the_edge_attributes():
    from uavtraj.graph import brute_force_lclr, lclr_path, pareto_front

    for f in (lclr_path, brute_force_lclr, pareto_front):
        kw = {} if f is pareto_front else {"length_bound": 5.0}
        with pytest.raises(ScenarioError, match="no 'risk' attribute") as e:
            f(nx.path_graph(3), 0, 2, **kw)
        assert e.value.field == "risk"
        G = nx.path_graph(3)
        nx.set_edge_attributes(G, 1.0, "risk")
        with pytest.raises(ScenarioError, match="no 'length' attribute") as e:
            f(G, 0, 2, **kw)
        assert e.value.field == "length"
    G = nx.path_graph(3)
    nx.set_edge_attributes(G, 1.0, "risk")
    nx.set_edge_attributes(G, 2.0, "length")
    assert lclr_path(G, 0, 2, 5.0) == ([0, 1, 2], 2.0, 4.0)


@pytest.mark.parametrize("func", ["lclr_path", "lclr_solve", "pareto_front", "brute_force_lclr", "dijkstra_path",
                                  "backward_dp", "arc_arrays", "printed_dp"])
def test_graph_weights(func):
    import uavtraj.graph.search as search
    from uavtraj import graph

    f = getattr(graph, func, None) or getattr(search, func)
    lclr = func in ("lclr_path", "lclr_solve", "pareto_front", "brute_force_lclr")
    attrs = ("risk", "length") if lclr else ("cost",)
    # +inf: an unusable arc (risk, cost); 1e300: a big but finite risk or cost.  A length must be finite.
    accepted = {"risk": (INF, 1e300), "length": (), "cost": (INF, 1e300)}
    for attr in attrs:
        for bad in BAD + BAD_TYPES:
            G = _lclr_graph()
            if not lclr:
                nx.set_edge_attributes(G, 1.0, "cost")
            G.edges["s", "a"][attr] = bad
            if lclr:
                args = (G, "s", "t") if func == "pareto_front" else (G, "s", "t", 10.0)
            elif func in ("backward_dp", "printed_dp"):
                args = (G, "t")
            elif func == "arc_arrays":
                args = (G,)
            else:
                args = (G, "s", "t")
            if any(bad is a or bad == a for a in accepted[attr]):
                f(*args)
                continue
            with pytest.raises(ScenarioError) as e:
                f(*args)
            assert e.value.field == attr, (func, attr, bad, str(e.value))


def test_unbounded_detour_is_not_optimal():
    from uavtraj.ocp import solve_direct
    from uavtraj.ocp.direct import UNBOUNDED_FACTOR

    geo = ((0.0, 0.0), (5.0, 1.01), [(5.0, 1.0), (5.0, -1.0)], [1.0, 1.0])
    s = solve_direct(*geo, n=20)
    assert s.status == "unbounded" and not s.ok and s.ipopt_status
    assert s.length > UNBOUNDED_FACTOR * math.dist((0.0, 0.0), (5.0, 1.01))
    # with a length bound the same geometry has a minimiser
    b = solve_direct(*geo, n=20, max_length=30.0)
    assert b.status == "optimal" and b.length <= 30.0 + 1e-6
    # and so with a time weight (q1 > 0): its minimiser is a finite detour
    assert solve_direct(*geo, n=20, q1=1e-3).status == "optimal"
    # a well-posed problem keeps its verdict
    assert solve_direct((0.0, 0.0), (20.0, 0.0), [(5.0, 5.0), (15.0, -5.0)], n=20).status == "optimal"


def test_a_path_onto_a_radar_is_degenerate():
    from uavtraj.ocp import solve_direct

    # the goal sits 1e-10 km from a radar (the diameter of the problem is 10 km): any path ends on it
    s = solve_direct((0.0, 0.0), (10.0, 0.0), [(10.0, 1e-10), (5.0, 5.0)], n=10, max_iter=3)
    assert s.status == "degenerate" and not s.ok


def test_coincident_start_and_goal():
    from uavtraj.ocp import class_guesses, has_minimiser, solve_direct

    s = solve_direct((2.0, 2.0), (2.0, 2.0), [(0.0, 0.0)], n=10)  # the library's answer: stay put
    with pytest.raises(ScenarioError, match="start and goal coincide") as e:
        has_minimiser(s)
    assert e.value.field == "goal"
    with pytest.raises(ScenarioError, match="coincide") as e:
        class_guesses((2.0, 2.0), (2.0, 2.0), [(0.0, 0.0), (5.0, 5.0)])
    assert e.value.field == "goal"


@pytest.mark.parametrize("kw, field", [(dict(r0=1e300), "r0"), (dict(rf=1e-300), "rf"), (dict(r0=1e13), "r0"),
                                       (dict(strength=1e300), "strength"), (dict(speed=1e-13), "speed")])
def test_single_radar_ranges(kw, field):
    from uavtraj.ocp import single_radar_path

    args = dict(r0=1.0, rf=1.0, theta_f=0.5) | kw
    with pytest.raises(ScenarioError) as e:
        single_radar_path(**args)
    assert e.value.field == field
    # the ends of the documented range work and give finite numbers
    p = single_radar_path(1e12, 1e-12, 0.5)
    assert math.isfinite(p.cost) and p.cost > 0


def test_threat_arrays():
    from uavtraj.scenario import ThreatArrays

    ok = dict(positions=np.zeros((1, 3)), ranges=np.ones(1), strengths=np.ones(1), index=np.zeros(1, dtype=int))
    ThreatArrays(**ok)
    for arg in ("positions", "ranges", "strengths"):
        for bad in BAD:
            kw = dict(ok)
            kw[arg] = np.array(_corrupt(ok[arg], bad))
            with pytest.raises(ScenarioError) as e:
                ThreatArrays(**kw)
            assert e.value.field == arg
    with pytest.raises(ScenarioError):
        ThreatArrays(**(ok | {"ranges": -np.ones(1)}))


def test_rcsp_binary_file(tmp_path):
    from uavtraj.graph import read_rcsp

    p = tmp_path / "bad.txt"
    p.write_bytes(bytes(range(256)))
    with pytest.raises(ScenarioError) as e:
        read_rcsp(p)
    assert e.value.field == str(p)
