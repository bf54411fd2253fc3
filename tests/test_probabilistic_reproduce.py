"""Chapter-5 probabilistic targets: JSON contract, printed values, claims of the text, figures."""

from __future__ import annotations

import json

import numpy as np
import pytest

from uavtraj import reproduce
from uavtraj.probabilistic import table_5_1_threats

IDS = ["fig-5.6", "fig-5.7", "fig-5.8", "table-5.2"] + [f"fig-5.{n}" for n in range(9, 16)] + \
      [f"fig-5.{n}" for n in range(20, 31)]


def test_all_targets_are_registered_on_the_page():
    got = {t.id: t for t in reproduce.targets()}
    for tid in IDS:
        assert tid in got and got[tid].page == "probabilistic"


def _draws(ax, pts) -> bool:
    """Whether a line of ``ax`` is exactly the points ``pts`` (their x, y)."""
    pts = np.asarray(pts, dtype=float)[:, :2]
    return any(np.array_equal(np.asarray(ln.get_xydata()), pts) for ln in ax.lines)


@pytest.mark.parametrize("tid", IDS)
def test_json_contract_and_figures(tid):
    res = reproduce.run(tid, "quick")
    js = res.to_json()
    assert list(js) == ["target", "title", "rows", "notes", "status", "cause"] and js["rows"]
    json.dumps(js, allow_nan=False)
    # inputs the thesis does not print: none of these is reproduced digit for digit, and a figure the
    # thesis prints without numbers is illustrative by the rule
    assert js["status"] in ("approximate", "differs", "illustrative") and js["cause"] and js["notes"]
    for row in js["rows"]:
        for k in row:
            if k.endswith("_thesis"):
                assert k[: -len("_thesis")] in row
    figs = res.figures()
    n = int(tid.split(".")[-1]) if tid.startswith("fig") else None
    assert [name for name, _ in figs] == ([] if n is None else [tid])
    if n is None:
        return
    ax = figs[0][1].axes[0]
    d = res.data
    if n == 6:                                  # one path per threshold
        assert all(_draws(ax, d[f"path_{i}"]) for i in range(len(d["alphas"])))
    elif n in (7, 8):                           # the sweep: one point per threshold
        y = d["distance"] if n == 7 else 100.0 * d["average_risk"]
        assert np.array_equal(ax.lines[0].get_xydata(), np.column_stack([d["alpha"], y]))
    elif n in (14, 15):                         # 3D: the path in the air, a circle per SAM on the ground
        assert np.array_equal(np.column_stack(ax.lines[0].get_data_3d()), d["path"])
        assert len(ax.lines) == 2 + len(d["threats"])
    elif n == 20:                               # exposure against time [min] of the three strategies
        assert [ln.get_label() for ln in ax.lines] == ["PA", "HCCM", "HCIM"]
        assert all(np.array_equal(ln.get_xdata(), d[f"t_{ln.get_label()}"]) for ln in ax.lines)
    elif n >= 21:                               # the three paths so far and the threats then
        assert all(_draws(ax, d[f"path_{s}"]) for s in ("PA", "HCCM", "HCIM"))
        assert len(ax.patches) == len(d["threats"])
    else:                                       # figs. 5.9-5.13: the order's path
        assert _draws(ax, d["path"]) and ax.get_title() == "order " + " ".join(str(k) for k in d["order"])


def test_table_5_1_data_as_printed():
    th = table_5_1_threats()
    assert len(th) == 23
    assert th[0].position == (142.0, 270.84, 0.0) and th[0].range == 15.0        # first printed row
    assert th[-1].position == (60.0, 30.0, 0.0) and th[-1].range == 15.0         # last printed row
    assert sum(t.range for t in th) == 560.0 and all(15 <= t.range <= 35 for t in th)


def test_sweep_rows_and_the_straight_line_claim():
    rows = reproduce.run("fig-5.7", "quick").rows
    assert [r["alpha"] for r in rows] == [0.001, 0.01, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
    for r in rows:
        assert {"alpha", "distance", "average_risk", "waypoints", "time_per_waypoint"} <= set(r)
    d = [r["distance"] for r in rows]
    assert all(a >= b for a, b in zip(d, d[1:]))                        # "shorter and shorter"
    assert d[-1] == pytest.approx(276.0)                                 # alpha = 1: 277.85 km line, 2 km tolerance
    last = reproduce.run("fig-5.6", "quick").rows[-1]
    assert last["alpha"] == 1.0 and last["straight_line"] is True and last["straight_line_thesis"] is True


def test_table_5_2_carries_the_printed_values():
    rows = reproduce.run("table-5.2", "quick").rows
    assert [r["distance_thesis"] for r in rows] == [924, 767, 838, 914, 845]
    assert [r["average_risk_thesis"] for r in rows] == [19.48, 23.52, 20.45, 16.02, 16.85]
    assert [r["targets"] for r in rows] == ["1 2 3 4", "4 1 2 3", "1 4 3 2", "2 1 4 3", "3 4 1 2"]
    for r in rows:
        assert r["status"] == "reached" and r["distance"] > r["straight_line"] - 8.0   # 4 targets x 2 km tolerance
        assert 5.0 < r["average_risk"] < 40.0


def test_3d_height_cost_lowers_the_path():
    free = reproduce.run("fig-5.14", "quick").rows[-1]
    cost = reproduce.run("fig-5.15", "quick").rows[-1]
    assert free["z_max"] > 30.0 > cost["z_max"]
    assert cost["z_max"] < 16.0


def test_snapshots_follow_the_same_runs():
    ex = reproduce.run("fig-5.20", "quick")
    for n, minute in zip(range(21, 31), (6, 50, 60, 80, 90, 100, 110, 120, 130, 158)):
        snap = reproduce.run(f"fig-5.{n}", "quick")
        for row in snap.rows:
            s = row["strategy"]
            t = np.asarray(ex.data[f"t_{s}"])
            i = min(int(np.searchsorted(t, minute - 1e-9)), len(t) - 1)
            assert row["risk"] == pytest.approx(float(np.asarray(ex.data[f"risk_{s}"])[i]))
    early = reproduce.run("fig-5.21", "quick").rows                      # 6 min: all strategies together
    assert len({(round(r["x"], 9), round(r["y"], 9)) for r in early}) == 1


def test_figure_artists():
    fig, ax = reproduce.run("fig-5.6", "quick").figure("fig_5_6")
    assert len([ln for ln in ax.get_lines() if ln.get_label().startswith("alpha")]) == 3
    fig, ax = reproduce.run("fig-5.20", "quick").figure("fig_5_20")
    assert [ln.get_label() for ln in ax.get_lines()] == ["PA", "HCCM", "HCIM"]
    fig, ax = reproduce.run("fig-5.7", "quick").figure("fig_5_7")
    assert len(ax.get_lines()[0].get_xdata()) == 12
    fig, ax = reproduce.run("fig-5.25", "quick").figure("fig_5_25")
    assert {"PA", "HCCM", "HCIM"} <= {ln.get_label() for ln in ax.get_lines()}
    fig, ax = reproduce.run("fig-5.14", "quick").figure("fig_5_14")
    assert ax.name == "3d"
