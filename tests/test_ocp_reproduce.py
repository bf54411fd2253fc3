"""The chapter-3 targets (quick profile): JSON contract, printed columns, item 4 of the issue, figures."""

from __future__ import annotations

import json

import numpy as np
import pytest

from uavtraj import reproduce
from uavtraj.reproduce import same_to_printed

TABLES = {"table-3.2": "P", "table-3.3": "Q", "table-3.4": "R"}


@pytest.mark.parametrize("tid", list(TABLES))
def test_tables(tid):
    res = reproduce.run(tid, "quick")
    js = res.to_json()
    json.dumps(js, allow_nan=False)
    assert list(js) == ["target", "title", "rows", "notes", "status", "cause"]
    for row in js["rows"]:
        for c in ("J_grad", "J_dis", "l_star", "J_comp", "l_comp", "J_line", "l_line"):
            assert f"{c}_thesis" in row
        for c in ("J_comp", "l_comp", "J_line", "l_line"):
            assert same_to_printed(row[c], f"{row[f'{c}_thesis']}"), (tid, row[TABLES[tid]], c)
        assert row["J_dis"] < row["J_dis_thesis"] and row["J_grad"] < row["J_grad_thesis"]
        assert row["improvement_pct"] > 0 and row["better_beyond_rounding"]
    assert js["status"] == "improved" and js["cause"]


def test_table_3_3_rows_with_and_without_minimiser():
    rows = reproduce.run("table-3.3", "quick").rows
    flags = {r["Q"]: r["minimiser"] for r in rows}
    assert all(flags[q] for q in (10.0, 9.5, 9.0, 8.5, 8.0, 7.5))
    assert not any(flags[q] for q in (6.5, 6.0, 5.5))
    assert all(r["l_star_thesis"] > 1e5 for r in rows)


@pytest.mark.parametrize("tid", ["fig-3.3", "fig-3.4", "fig-3.5"])
def test_single_radar_figures(tid):
    res = reproduce.run(tid, "quick")
    row = res.rows[0]
    # the thesis prints a picture on a geometry it does not give: illustrative, with our own checks exact
    assert res.status == "illustrative" and res.cause.startswith("the thesis prints a picture only")
    assert row["radius_error"] < 1e-6 and row["cost_error"] < 1e-6
    assert row["J_closed"] == pytest.approx(row["J_chord"], rel=1e-12)


def test_fig_3_13_refutes_the_line_claim():
    res = reproduce.run("fig-3.13", "quick")
    assert all(r["J_opt"] < r["J_line"] for r in res.rows)
    assert res.status == "improved"


def test_figures_draw():
    for name in ("fig_3_3", "fig_3_10", "fig_3_12", "fig_3_16", "fig_3_19"):
        tid = "fig-" + name[4:].replace("_", ".")
        res = reproduce.run(tid, "quick")
        fig, ax = res.figure(name)
        assert len(ax.lines) >= 3 and ax.get_xlabel()
        if name in ("fig_3_10", "fig_3_19"):    # every optimal path drawn as it was computed
            for i in range(len(res.data["values"])):
                assert any(np.array_equal(ln.get_xydata(), res.data[f"path_{i}"]) for ln in ax.lines)
    r32 = reproduce.run("table-3.2", "quick")
    assert len(r32.figure("mesh_refinement")[1].lines) == 4
    r33 = reproduce.run("table-3.3", "quick")
    fig, ax = r33.figure("detour")
    assert ax.get_xscale() == "log" and len(ax.lines) >= 8
    fig, ax = r33.figure("multistart_paths", q1=1e-4)
    assert len(ax.lines) == 5  # four classes and the radars