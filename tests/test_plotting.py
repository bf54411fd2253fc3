"""The figure functions of uavtraj.plotting, drawn from small synthetic data: their artists
(line data, patches, labels) show the input, and no plotting module imports the registry."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

import uavtraj.plotting as plotting
from uavtraj import reproduce
from uavtraj.errors import TargetError
from uavtraj.plotting import ch3, ch4, ch5, ch6, ch7, geo, study
from uavtraj.scenario import Area, Scenario, Threat, Vehicle


def _xy(line):
    return np.asarray(line.get_xydata())


def _has_line(ax, pts) -> bool:
    pts = np.asarray(pts, dtype=float)[:, :2]
    return any(_xy(ln).shape == pts.shape and np.allclose(_xy(ln), pts, equal_nan=True) for ln in ax.lines)


# -- the package --------------------------------------------------------------------------------------------
def test_plotting_imports_nothing_of_the_registry():
    root = Path(plotting.__file__).parent
    for path in root.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom):
                mod = "." * node.level + (node.module or "")
                assert "reproduce" not in mod, f"{path.name} imports {mod}"
            elif isinstance(node, ast.Import):
                assert not any("reproduce" in a.name for a in node.names), path.name


def test_every_chapter_is_exported():
    for name in ("ch3", "ch4", "ch5", "ch6", "ch7", "study", "maps", "geo"):
        assert name in plotting.__all__ and getattr(plotting, name).__name__ == f"uavtraj.plotting.{name}"


# -- shared drawers -----------------------------------------------------------------------------------------
def test_draw_threats_from_arrays_objects_and_pop_ups():
    fig, ax = plotting.fig_ax()
    circles = plotting.draw_threats(ax, [[0.0, 0.0], [10.0, 5.0]], [3.0, 4.0], marker=None)
    assert [c.radius for c in circles] == [3.0, 4.0] and len(ax.lines) == 0
    # Threat objects: the inactive one is left out; a marker per radar
    fig, ax = plotting.fig_ax()
    th = [Threat((1.0, 2.0, 0.0), 5.0), Threat((8.0, 8.0, 0.0), 2.0, active_from=100.0)]
    plotting.draw_threats(ax, th, t=0.0)
    assert len(ax.patches) == 1 and ax.patches[0].center == (1.0, 2.0) and len(ax.lines) == 1
    # arrays with appearance times: a pop-up is dashed and annotated, hidden before it appears
    fig, ax = plotting.fig_ax()
    plotting.draw_threats(ax, [[0.0, 0.0], [5.0, 5.0]], [1.0, 2.0], t=None, active_from=[0.0, 300.0], ls="-")
    assert [p.get_linestyle() for p in ax.patches] == ["-", "--"]
    assert [t.get_text() for t in ax.texts] == ["pop-up 300 s"]
    fig, ax = plotting.fig_ax()
    plotting.draw_threats(ax, [[0.0, 0.0], [5.0, 5.0]], [1.0, 2.0], t=100.0, active_from=[0.0, 300.0])
    assert len(ax.patches) == 1


def test_draw_threats_on_3d_axes_draws_ground_circles():
    fig, ax = plotting.fig_ax(projection="3d")
    lines = plotting.draw_threats(ax, [[10.0, 0.0]], [2.0], marker=None)
    x, y, z = lines[0].get_data_3d()
    assert np.allclose(np.hypot(x - 10.0, y), 2.0) and np.all(z == 0.0)


def test_draw_boxes_and_placeholder():
    fig, ax = plotting.fig_ax()
    boxes = plotting.draw_boxes(ax, np.array([[0.0, 2.0, 1.0, 4.0], [5.0, 6.0, 5.0, 6.0]]), fill=False)
    assert len(ax.patches) == 2
    assert (boxes[0].get_x(), boxes[0].get_y(), boxes[0].get_width(), boxes[0].get_height()) == (0.0, 1.0, 2.0, 3.0)
    fig, ax = plotting.placeholder("not computed")
    assert ax.texts[0].get_text() == "not computed" and not ax.axison


# -- chapter 3 -----------------------------------------------------------------------------------------------
def test_ch3_path_and_cost_figures_draw_their_input():
    vals = np.array([10.0, 9.0])
    paths = [np.column_stack([np.linspace(0, 20, 5), np.sin(np.linspace(0, 3, 5)) * k]) for k in (1, 2)]
    radars = [np.array([[5.0, 5.0], [15.0, -5.0]])] * 2
    comps = [p + 1.0 for p in paths]
    fig, ax = ch3.fig_3_10(vals, paths, radars, comps, param="P")
    assert _has_line(ax, paths[0]) and _has_line(ax, paths[1]) and _has_line(ax, comps[1])
    assert len(ax.lines) == 2 * 3  # path, radars, comparison (first and last value)
    assert fig.axes[-1].get_ylabel() == "P"   # the colour bar
    printed = {k: np.array([0.03, 0.04]) for k in ("J_dis", "J_grad", "J_comp", "J_line")}
    fig, ax = ch3.fig_3_16(vals, [0.02, 0.03], [0.025, 0.035], [0.05, 0.06], printed=printed, param="Q")
    assert len(ax.lines) == 7 and ax.get_yscale() == "log" and ax.get_xlabel() == "Q [km]"
    assert np.allclose(_xy(ax.lines[0]), [[10.0, 0.02], [9.0, 0.03]])
    fig, ax = ch3.fig_3_13(vals, [0.02, 0.03], [0.025, 0.035], [0.05, 0.06])
    assert len(ax.lines) == 3


def test_ch3_certificate_figures():
    n = np.array([20, 40, 80])
    fig, ax = ch3.mesh_refinement(n, [1.01, 1.0025, 1.0006], 1.0, [1e-2, 2.5e-3, 6e-4], [1e-3, 2.5e-4, 6e-5])
    assert len(ax.lines) == 4 and np.allclose(ax.lines[0].get_ydata(), [0.01, 0.0025, 0.0006])
    fig, ax = ch3.forward_deviation({40: np.ones(5), 80: np.full(7, 1e-3)})
    assert [ln.get_label() for ln in ax.lines] == ["n = 80"]
    L = np.array([25.0, 40.0, 80.0])
    sweeps = {"between": (L, [3.0, 2.0, 1.0], [True, True, False], ["between", "between", "crossed"])}
    fig, ax = ch3.detour(sweeps, (L, [3.0, 2.5, 2.2], [True, False, False]))
    assert np.allclose(_xy(ax.lines[0]), [[25.0, 3.0], [40.0, 2.0]])   # the point that left its class is not drawn
    assert ax.get_xscale() == "log" and len(ax.lines) == 6
    fig, ax = ch3.multistart_paths(["between", "crossed"], [np.zeros((3, 2)), np.ones((3, 2))], [0.02, 0.05],
                                   [25.0, 30.0], [True, False], q1=1e-4)
    assert len(ax.lines) == 3 and ax.get_title() == "q1 = 0.0001"
    assert ax.get_legend().get_texts()[1].get_text().endswith("(no minimiser)")


# -- chapter 4 -----------------------------------------------------------------------------------------------
def test_ch4_fixed_plan_figures():
    path = np.array([[0.0, 14.0], [50.0, 20.0], [130.0, 15.5]])
    fig, ax = ch4.fig_4_2(path, boxes=[[60.0, 80.0, 4.0, 24.0]], centres=[[70.0, 14.0]], ranges=[10.0],
                          goal=[130.0, 15.5], N=65)
    assert np.allclose(_xy(ax.lines[0]), path) and len(ax.patches) == 2 and ax.get_title() == "one box, N = 65"
    fig, ax = ch4.fig_4_3(np.array([200.0, 210.0, 220.0]), dt=2.0, v_max=300.0)
    assert np.allclose(_xy(ax.lines[0]), [[0, 200], [2, 210], [4, 220]]) and ax.lines[1].get_ydata()[0] == 300.0
    fig, ax = ch4.fig_4_4(np.array([1.0, -1.0]), dt=2.0, a_max=10.0)
    assert ax.get_ylabel().startswith("acceleration")


def test_ch4_receding_horizon_figures():
    P = np.stack([np.column_stack([np.linspace(10, 100, 4), np.full(4, 50.0 + 10 * k)]) for k in range(3)])
    act = np.array([[True, True, True, False]] * 3)
    kw = {"centres": [[100.0, 100.0]], "ranges": [25.0], "goal": [170.0, 100.0]}
    fig, ax = ch4.fig_4_9(P, act, box_scale=1.1, **kw)
    assert np.allclose(_xy(ax.lines[0]), P[0]) and len(ax.patches) == 3      # circle, box, enlarged box
    fig, ax = ch4.fig_4_20(P, np.array([[True, False, False, False]] * 3), **kw)
    assert np.allclose(_xy(ax.lines[0]), P[0, :2]) and len(ax.patches) == 1
    fig, ax = ch4.fig_4_9_basin(P, act, box_scale=1.1, basin=None, **kw)
    assert "nothing holds them" in ax.texts[0].get_text()
    t = np.array([0.0, 1.0, 2.0])
    fig, axes = ch4.fig_4_11(t, [100.0, 110.0, 120.0], [10.0, 10.0], v_min=100.0, v_max=300.0, a_max=10.0)
    assert len(axes) == 2 and axes[0].get_title() == "UAV2" and np.allclose(axes[1].lines[0].get_xdata(), [0, 1])
    fig, ax = ch4.fig_4_13(P, np.array([0.1, 0.5, 0.2]), dt=1.0, box_scale=1.1, centres=kw["centres"],
                           ranges=kw["ranges"])
    assert ax.get_title() == "slowest step: 0.500 s"
    fig, ax = ch4.fig_4_14(np.array([0.0, 1.0]), np.array([0.01, 2.0]), np.array([False, True]), step_dt=1.0)
    assert [ln.get_label() for ln in ax.lines] == ["our step time", "one step of flight (real time)", "rescue"]
    fig, ax = ch4.fig_4_distances(t, np.array([[5.0, 4.0, np.nan]]), d_col=1.0)
    assert ax.lines[0].get_label() == "UAV1-UAV2" and ax.lines[1].get_ydata()[0] == 1.0
    fig, axes = ch4.fig_4_19([0.1, 0.2], [900.0, 1000.0], [True, False])
    assert len(axes[0].patches) == 2 and axes[1].get_ylabel() == "flight time [s]"


# -- chapter 5 -----------------------------------------------------------------------------------------------
def _risk():
    X, Y = np.meshgrid(np.linspace(0, 100, 6), np.linspace(0, 80, 5))
    return X, Y, np.exp(-((X - 50) ** 2 + (Y - 40) ** 2) / 400.0)


def test_ch5_path_figures():
    w = np.array([[0.0, 0.0, 10.0], [30.0, 20.0, 10.0], [90.0, 70.0, 10.0]])
    fig, ax = ch5.fig_5_6([w, w + 1.0], [0.01, 1.0], _risk())
    assert np.allclose(_xy(ax.lines[0]), w[:, :2]) and ax.get_legend().get_texts()[1].get_text() == "alpha = 1"
    fig, ax = ch5.fig_5_10(w, w[0], np.array([[20.0, 20.0], [60.0, 60.0]]), [2, 1], _risk())
    assert np.allclose(_xy(ax.lines[0]), w[:, :2]) and ax.get_title() == "order 2 1"
    assert [t.get_text() for t in ax.texts] == ["1", "2"]
    fig, ax = ch5.fig_5_8([0.1, 0.5], [0.2, 0.1])
    assert np.allclose(ax.lines[0].get_ydata(), [20.0, 10.0])
    fig, ax = ch5.fig_5_14(w, w, [[50.0, 40.0]], [15.0], np.array([[90.0, 70.0, 10.0]]))
    assert np.allclose(np.column_stack(ax.lines[0].get_data_3d()), w) and len(ax.lines) == 3


def test_ch5_strategy_figures():
    t = {s: np.array([0.0, 1.0, 2.0]) for s in ("PA", "HCCM", "HCIM")}
    r = {s: np.array([0.0, 0.1 * k, 0.0]) for k, s in enumerate(t)}
    fig, ax = ch5.fig_5_20(t, r)
    assert [ln.get_label() for ln in ax.lines] == ["PA", "HCCM", "HCIM"]
    assert np.allclose(ax.lines[2].get_ydata(), [0.0, 0.2, 0.0])
    paths = {s: np.array([[0.0, 0.0], [10.0, 5.0 * k]]) for k, s in enumerate(t)}
    fig, ax = ch5.fig_5_25(paths, [[40.0, 40.0], [60.0, 20.0]], [15.0, 10.0], np.array([[0, 0], [50, 50], [90, 70]]),
                           90, _risk())
    assert len(ax.patches) == 2 and ax.get_title() == "t = 90 min" and _has_line(ax, paths["HCIM"])


# -- chapter 6 -----------------------------------------------------------------------------------------------
def test_ch6_diagram_and_path_figures():
    sites = np.array([[20.0, 20.0], [80.0, 30.0], [50.0, 80.0]])
    xy = np.array([[0.0, 0.0], [50.0, 40.0], [100.0, 0.0], [0.0, 100.0]])
    edges = np.array([[0, 1], [1, 2], [1, 3], [0, 2]])
    border = np.array([False, False, False, True])
    area = (0.0, 100.0, 0.0, 100.0)
    fig, ax = ch6.fig_6_3(sites, xy, edges, border, area)
    assert [len(c.get_segments()) for c in ax.collections] == [3, 1]
    assert _has_line(ax, sites) and ax.get_title() == "3 threats: complete Voronoi diagram"
    fig, ax = ch6.fig_6_1(sites, xy[1:2], np.array([[[50, 40], [0, 0]]]), np.array([[[50, 40], [50, 200]]]), area)
    assert ax.collections[1].get_linestyle()[0][1] is not None   # the rays are dashed
    path, tuned = np.array([[5.0, 5.0], [50.0, 40.0], [95.0, 95.0]]), np.array([[5.0, 5.0], [95.0, 95.0]])
    fig, ax = ch6.fig_6_9(path, tuned, sites=sites, ranges=[10.0, 12.0, 8.0], xy=xy, edges=edges, border=border,
                          area=area)
    assert _has_line(ax, path) and _has_line(ax, tuned) and len(ax.patches) == 3
    fig, ax = ch6.fig_6_8([20.0, 30.0], [80.0, 60.0], [55.0, 25.0])
    assert np.allclose(_xy(ax.lines[0]), [[20.0, 30.0], [80.0, 60.0]])
    fig, ax = ch6.lclr_paths([path, tuned], [130.0, 150.0], sites=sites, ranges=[10.0, 12.0, 8.0],
                             fictitious=np.array([[30.0, 60.0]]), area=area)
    assert [t.get_text() for t in ax.get_legend().get_texts()][-2:] == ["bound 130 km", "bound 150 km"]
    fig, ax = ch6.lclr_pareto([100.0, 120.0], [0.5, 0.1], [100.0, 120.0], [0.5, 0.1])
    assert np.allclose(_xy(ax.lines[0]), [[100.0, 0.5], [120.0, 0.1]]) and ax.get_yscale() == "log"


def test_study_figures():
    v = Vehicle((10.0, 10.0, 2.0), (90.0, 90.0, 2.0))
    sc = Scenario(Area(0, 100, 0, 100), (Threat((50.0, 50.0, 0.0), 10.0),), (v,))
    path = np.array([[10.0, 10.0], [40.0, 70.0], [90.0, 90.0]])
    fig, ax = study.fig_6_12(sc, path, number=3)
    assert _has_line(ax, path) and ax.get_title() == "scenario 3: M4 MILP" and len(ax.patches) == 1
    fig, ax = study.fig_6_11(sc, number=3)
    assert ax.get_title() == "scenario 3"
    fig, ax = study.fig_6_21({"M1": np.array([1.0, 10.0]), "M4": np.array([5.0, 50.0])},
                             {"M1": np.array([1, 1]), "M4": np.array([1, 0])})
    # per-scenario results as distributions: a strip of points per method (in scenario order across the strip)
    strips = {ln.get_label(): _xy(ln) for ln in ax.lines if ln.get_label() in ("M1 tuned Voronoi", "M4 MILP")}
    assert np.allclose(strips["M1 tuned Voronoi"], [[0.75, 1.0], [1.25, 10.0]])
    assert np.allclose(strips["M4 MILP"], [[1.75, 5.0], [2.25, 50.0]])
    crossed = [_xy(ln) for ln in ax.lines if ln.get_marker() == "x"]
    assert len(crossed) == 1 and np.allclose(crossed[0], [[2.25, 50.0]]) and ax.get_yscale() == "log"
    # the boxes span the successful runs only: M1's two, M4's one (its median line at 5)
    medians = [_xy(ln)[:, 1] for ln in ax.lines if ln.get_color() == "k" and ln.get_marker() in ("None", "", None)]
    assert sorted(float(m[0]) for m in medians) == [5.0, 5.5]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["M1\ntuned Voronoi", "M4\nMILP"]
    # ours out of 10, the printed counts out of 100: both in percent, the thesis' bars drawn
    fig, ax = study.table_6_2(["M1", "M2"], [9, 7], [10, 10], [100, 98], [100, 100])
    assert [p.get_height() for p in ax.patches] == pytest.approx([90.0, 70.0, 100.0, 98.0])
    assert ax.get_ylabel() == "success [%]"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["ours (of 10 scenarios)", "thesis (of 100)"]


# -- chapter 7 -----------------------------------------------------------------------------------------------
def test_ch7_mission_figures():
    P = np.array([[[0.0, 0.0], [np.nan, np.nan]], [[10.0, 5.0], [20.0, 20.0]], [[20.0, 10.0], [25.0, 30.0]]])
    threats = (np.array([[30.0, 30.0], [60.0, 10.0]]), np.array([5.0, 8.0]), np.array([0.0, 400.0]))
    targets = (np.array([[40.0, 40.0]]), ["T1"], ["attack"], np.array([True]))
    fig, ax = ch7.mission_map(P, ["R1", "A1"], ["recognition", "attack"], area=(0, 100, 0, 100), threats=threats,
                              targets=targets)
    assert _has_line(ax, P[:, 0]) and _has_line(ax, P[:, 1]) and len(ax.patches) == 2
    assert ax.get_legend().get_texts()[0].get_text() == "R1 (recognition)" and "pop-up 400 s" in [
        t.get_text() for t in ax.texts]
    maps = np.zeros((2, 4, 5))
    snap_pos = np.zeros((2, 2, 2))
    fig, axes = ch7.threat_snapshots([0.0, 500.0], maps, snap_pos, [[], [((30.0, 30.0), 5.0)]], area=(0, 100, 0, 100))
    assert [len(a.patches) for a in axes] == [0, 1] and axes[1].get_title() == "t = 500 s"
    fig, axes = ch7.map_snapshots([0.0, 500.0], maps, snap_pos, area=(0, 100, 0, 100), target_xy=targets[0])
    assert len(axes) == 2 and np.allclose(_xy(axes[0].lines[0]), [[40.0, 40.0]])
    fig, ax = ch7.compute_time_plot([0.0, 1.0, 2.0], [0.1, 0.2], np.array([[0.05, 0.06], [np.nan, 0.1]]),
                                    np.array([[False, False], [True, False]]), ["R1", "A1"])
    assert [ln.get_label() for ln in ax.lines[:2]] == ["whole step", "MILP R1"]
    assert np.allclose(_xy(ax.lines[2]), [[1.0, 0.1]])     # R1's rescue step, at the largest MILP time
    fig, ax = ch7.task_timeline([[(0.0, "search"), (100.0, "attack")]], ["T1"], 300.0)
    assert [p.get_width() for p in ax.patches] == [100.0, 200.0]


# -- a plan on longitude/latitude axes ---------------------------------------------------------------------
def test_geo_plan_map_draws_paths_circles_and_the_aspect():
    a = np.array([[-5.0, 56.8], [-4.5, 57.0], [-3.0, 57.3]])
    b = np.array([[-5.0, 56.8], [-4.0, 56.9], [-3.0, 57.3], [-2.9, 57.3]])
    t = np.linspace(0.0, 2.0 * np.pi, 13)
    rings = [np.c_[-4.2 + 0.2 * np.cos(t), 57.1 + 0.1 * np.sin(t)], np.c_[-3.5 + 0.1 * np.cos(t), 56.9 + 0.05 * np.sin(t)]]
    fig, ax = geo.geo_plan_map([a, b[:, :2]], rings, labels=["A", "B"], centres=[[-4.2, 57.1], [-3.5, 56.9]],
                               circle_labels=["T1", "T2"], lat0=57.0)
    assert _has_line(ax, a) and _has_line(ax, b)
    assert len(ax.patches) == 2 and np.allclose(ax.patches[0].get_xy(), rings[0])
    assert ax.get_aspect() == pytest.approx(1.0 / np.cos(np.radians(57.0)))
    assert [x.get_text() for x in ax.texts] == ["T1", "T2"]
    assert [x.get_text() for x in ax.get_legend().get_texts()] == ["A", "B", "start", "goal"]
    assert _has_line(ax, a[:1]) and _has_line(ax, a[-1:])           # start and goal default to the first path's ends
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("longitude [deg]", "latitude [deg]")
    # the default aspect latitude is the middle of what is drawn; start/goal given explicitly
    fig, ax = plotting.geo_plan_map([b], start=(-5.1, 56.7), goal=(-2.8, 57.4))
    assert ax.get_aspect() == pytest.approx(1.0 / np.cos(np.radians(57.05)))
    assert _has_line(ax, [[-5.1, 56.7]]) and _has_line(ax, [[-2.8, 57.4]])
    with pytest.raises(ValueError, match="labels"):
        geo.geo_plan_map([a], labels=["A", "B"])
    with pytest.raises(ValueError, match="paths"):
        geo.geo_plan_map([np.zeros(3)])


# -- the registry's figure lookup ------------------------------------------------------------------------------
def test_figure_by_name_and_its_errors():
    res = reproduce.run("fig-5.1", "quick")
    fig, ax = res.figure("fig_5_1")
    assert len(ax.lines) == 4
    fig2, ax2 = reproduce.figure(res, "fig_5_1")
    assert [_xy(a).tolist() for a in ax2.lines] == [_xy(a).tolist() for a in ax.lines]
    with pytest.raises(TargetError, match="fig_5_1"):
        res.figure("fig_5_9")
    assert [n for n, _ in reproduce.get("table-3.2").extra_figures] == ["mesh_refinement", "forward_deviation"]
