"""The M1 / M2 planners, the chapter-6 registry targets and figures, and `uavtraj voronoi`."""

from __future__ import annotations

import json

import numpy as np
import pytest
import shapely

from uavtraj import reproduce
from uavtraj.cli import main
from uavtraj.errors import ScenarioError
from uavtraj.exposure import polyline_exposure
from uavtraj.graph import threat_polygons, visibility_graph, visibility_plan, voronoi_plan
from uavtraj.scenario import Area, Scenario, Threat, Vehicle, random_scenario, save_scenario

CH6 = ["fig-6.1", "fig-6.2", "fig-6.3", "fig-6.4", "fig-6.5", "fig-6.6", "fig-6.7", "eq-6.3.1", "fig-6.9", "lclr-demo"]


@pytest.fixture(scope="module")
def sc23():
    return random_scenario("comparison", 23)


def test_voronoi_plan_m1(sc23):
    v = sc23.vehicles[0]
    p = voronoi_plan(sc23)
    assert p.status == "optimal" and p.method == "voronoi"
    np.testing.assert_array_equal(p.waypoints[0], v.start)
    np.testing.assert_array_equal(p.waypoints[-1], v.goal)
    assert np.all(p.waypoints[1:-1, 2] == v.start[2])
    ta = sc23.threat_arrays()
    assert p.exposure == pytest.approx(polyline_exposure(p.waypoints, ta.positions, ta.strengths), rel=1e-12)
    assert p.length == pytest.approx(np.sum(np.linalg.norm(np.diff(p.waypoints, axis=0), axis=1)))
    assert p.length >= np.linalg.norm(np.subtract(v.goal, v.start)) - 1e-9
    # refinement only ever lowers the eq. 6.3.3 cost
    raw = voronoi_plan(sc23, refine=False)
    assert p.cost <= raw.cost + 1e-12
    json.dumps(p.to_json(), allow_nan=False)


def test_voronoi_lclr_plan_respects_the_bound_and_is_seeded(sc23):
    free = voronoi_plan(sc23, n_fictitious=60, seed=5, refine=False)
    bound = 0.5 * (free.length + voronoi_plan(sc23, n_fictitious=60, seed=5, refine=False, k=0.0).length)
    a = voronoi_plan(sc23, length_bound=bound, n_fictitious=60, seed=5)
    b = voronoi_plan(sc23, length_bound=bound, n_fictitious=60, seed=5)
    assert a.status == "optimal" and a.length <= bound + 1e-9
    np.testing.assert_array_equal(a.waypoints, b.waypoints)
    c = voronoi_plan(sc23, length_bound=bound, n_fictitious=60, seed=6)
    assert not np.array_equal(a.graph.graph["sites"], c.graph.graph["sites"])
    # real threats only cost: the fictitious ones have zero strength
    assert a.info["n_sites"] == len(sc23.threats) + 60


def test_unreachable_bound_is_a_status_not_an_exception(sc23):
    p = voronoi_plan(sc23, length_bound=100.0, n_fictitious=10, max_tries=2)
    assert p.status == "infeasible" and p.waypoints.shape == (0, 3) and "bound" in p.info["reason"]


def test_visibility_plan_m2_stays_outside_the_threat_circles(sc23):
    p = visibility_plan(sc23)
    assert p.status == "optimal" and p.method == "visibility"
    line = shapely.LineString(p.waypoints[:, :2])
    for th in sc23.threats:
        assert line.distance(shapely.Point(th.position[:2])) >= th.range - 1e-9
    # the straight line is never worse in length
    assert p.length >= np.linalg.norm(np.subtract(sc23.vehicles[0].goal, sc23.vehicles[0].start))


def test_visibility_graph_edges_avoid_polygon_interiors(rng):
    C = rng.uniform(20, 180, (6, 2))
    polys = threat_polygons(C, rng.uniform(5, 15, 6), sides=10)
    G = visibility_graph(polys, [(2.0, 2.0), (198.0, 198.0)], area=Area(0, 200, 0, 200))
    xy = G.graph["xy"]
    shp = [shapely.Polygon(p).buffer(-1e-6) for p in G.graph["polygons"]]
    for u, v in G.edges():
        seg = shapely.LineString([xy[u], xy[v]])
        assert not any(seg.intersects(q) for q in shp)


def test_walled_in_goal_gives_no_path():
    ring = [Threat((100.0 + 30 * np.cos(a), 100.0 + 30 * np.sin(a), 0.0), 12.0)
            for a in np.linspace(0, 2 * np.pi, 16, endpoint=False)]
    sc = Scenario(area=Area(0, 200, 0, 200), threats=tuple(ring),
                  vehicles=(Vehicle((10.0, 10.0, 2.0), (100.0, 100.0, 2.0)),))
    assert visibility_plan(sc).status == "no_path"
    assert voronoi_plan(sc).status == "optimal"  # the Voronoi graph always connects


def test_planner_input_errors(sc23):
    with pytest.raises(ScenarioError):
        voronoi_plan(sc23, vehicle=3)
    with pytest.raises(ScenarioError):
        voronoi_plan(Scenario(area=Area(0, 200, 0, 200)))


def test_no_threats_gives_the_straight_line():
    sc = Scenario(area=Area(0, 100, 0, 100), vehicles=(Vehicle((10.0, 10.0, 2.0), (90.0, 60.0, 2.0)),))
    p = voronoi_plan(sc)
    assert p.status == "optimal"
    assert p.length == pytest.approx(np.hypot(80.0, 50.0))


def _draws(ax, pts) -> bool:
    """Whether a line of ``ax`` is exactly the points ``pts`` (their x, y)."""
    pts = np.asarray(pts, dtype=float)[:, :2]
    return any(np.array_equal(np.asarray(ln.get_xydata()), pts) for ln in ax.lines)


@pytest.mark.parametrize("tid", CH6)
def test_ch6_targets_run_and_draw(tid):
    res = reproduce.run(tid, "quick")
    js = res.to_json()
    # the thesis prints no coordinates (random threats, an unprinted scenario): drawings on other inputs
    # are illustrative; the LCLR demonstration, which the thesis only proposes, is new; eq. 6.3.1's claim
    # (three points approximate the exposure integral) holds on every edge: reproduced
    want = {"lclr-demo": "new", "eq-6.3.1": "reproduced"}.get(tid, "illustrative")
    assert js["status"] == want and js["rows"] and js["notes"]
    assert want != "illustrative" or "other inputs" in js["cause"]
    json.dumps(js, allow_nan=False)
    assert reproduce.get(tid).page == "graph"
    figs = res.figures()
    d = res.data
    assert [n for n, _ in figs] == ([tid] if tid not in ("fig-6.9", "lclr-demo") else [f"{tid}-1", f"{tid}-2"])
    ax = figs[0][1].axes[0]
    if tid in ("fig-6.1", "fig-6.4", "fig-6.6"):        # finite edges, rays, nodes and sites of the diagram
        assert [len(c.get_segments()) for c in ax.collections] == [len(d["finite"]), len(d["rays"])]
        assert _draws(ax, d["sites"]) and _draws(ax, d["vertices"])
    elif tid in ("fig-6.3", "fig-6.5", "fig-6.7"):      # every edge once, interior or border
        assert sum(len(c.get_segments()) for c in ax.collections) == len(d["edges"])
        assert _draws(ax, d["sites"]) and _draws(ax, d["xy"])
    elif tid == "fig-6.2":
        assert _draws(ax, d["sites"]) and ax.get_title() == "Delaunay triangulation, 30 threats"
    elif tid == "eq-6.3.1":
        assert _draws(ax, np.array([d["a"], d["b"]]))
    elif tid == "fig-6.9":
        assert _draws(ax, d["graph_waypoints"]) and _draws(ax, d["tuned"]) and len(ax.patches) == len(d["ranges"])
        assert np.array_equal(figs[1][1].axes[0].lines[0].get_ydata(), d["path3d"][:, 2])
    else:                                               # lclr-demo: the front, then the three picked paths
        assert np.array_equal(ax.lines[0].get_xdata(), d["front_length"])
        ax2 = figs[1][1].axes[0]
        assert all(_draws(ax2, d[f"path_{i}"]) for i in d["picks"]) and len(ax2.patches) == len(d["ranges"])


def test_complete_voronoi_targets_certify_the_partition():
    for tid, n in (("fig-6.3", 30), ("fig-6.5", 50), ("fig-6.7", 100)):
        row = reproduce.run(tid, "quick").rows[0]
        assert row["cells"] == n and row["corner_nodes"] == 4 and row["sites_outside_own_cell"] == 0
        assert row["cell_area_error_rel"] < 1e-12 and row["node_equidistance_km"] < 1e-9
    for tid in ("fig-6.1", "fig-6.4", "fig-6.6"):
        row = reproduce.run(tid, "quick").rows[0]
        assert row["edges_to_infinity"] > 0 and row["nodes_outside_area"] > 0
    fig, ax = reproduce.run("fig-6.3", "quick").figures()[0][1], None
    assert len(fig.axes[0].collections) == 2  # interior and border edges


def test_lclr_demo_lies_on_its_pareto_front():
    res = reproduce.run("lclr-demo", "quick")
    for row in res.rows:
        assert row["risk"] == pytest.approx(row["front_risk_at_bound"], rel=1e-12)
        assert row["length_km"] <= row["length_bound_km"]
        assert row["labels"] <= row["labels_without_preprocessing"]
    risks = [row["risk"] for row in res.rows]
    assert all(a >= b for a, b in zip(risks, risks[1:]))  # looser bound, lower risk


def test_eq_6_3_1_shows_the_missing_third():
    row = reproduce.run("eq-6.3.1", "quick").rows[0]
    assert row["median_ratio_three_point_to_exact"] == pytest.approx(3.0, rel=0.05)


def test_cli_voronoi(tmp_path, capsys):
    f = save_scenario(random_scenario("comparison", 23), tmp_path / "s.toml")
    assert main(["voronoi", str(f), "--json"]) == 0
    js = json.loads(capsys.readouterr().out)
    assert js["status"] == "optimal" and len(js["waypoints"]) >= 2
    assert main(["voronoi", str(f), "--method", "visibility", "-o", str(tmp_path / "p.png")]) == 0
    assert (tmp_path / "p.png").stat().st_size > 0
    capsys.readouterr()
    assert main(["voronoi", str(f), "--length-bound", "10", "--fictitious", "4"]) == 1  # a result, not bad input
    for bad in (["voronoi", str(tmp_path / "missing.toml")], ["voronoi", str(f), "--k", "2"],
                ["voronoi", str(f), "--method", "nope"], ["voronoi", str(f), "--vehicle", "4"],
                ["voronoi", str(f), "-o", str(tmp_path / "p.txt")]):
        assert main(bad) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1
