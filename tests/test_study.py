"""The comparison study of 6.6: the bouncing planner M5, the metrics, the resumable runner."""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from scipy import ndimage

from uavtraj import Area, Scenario, Threat, Vehicle, random_scenario
from uavtraj.cli import main
from uavtraj.risk import overall_risk
from uavtraj.study import (RISK_FLOOR, BouncingConfig, Plan, bouncing_plan, cell_risk_grid, evaluate, load_records,
                           run_study)
from uavtraj.study.runner import METHODS, register_method

STABLE = ("method", "scenario", "seed", "success", "status", "peak_risk", "average_risk", "length", "flight_time",
          "n_waypoints", "inputs_hash", "path")


def empty(threats=()):
    return Scenario(area=Area(0, 200, 0, 200, 0, 20), threats=tuple(threats),
                    vehicles=(Vehicle((20.0, 20.0, 2.0), (180.0, 180.0, 2.0), speed=200.0),))


# -- M5 -------------------------------------------------------------------------------------
def test_bouncing_flies_straight_without_threats():
    p = bouncing_plan(empty())
    assert p.status == "reached" and p.extra["bounces"] == 0 and set(p.extra["phases"]) == {1}
    m = evaluate(p, empty())
    assert m.length == pytest.approx(160 * math.sqrt(2), rel=0.02)  # diagonal cells: the straight line
    assert m.peak_risk_floored == 0.0 and m.success


def _clear_start_seeds(n):
    """The first n seeds whose start cell is below the threshold (the escape rule does not apply)."""
    from uavtraj.risk import overall_risk

    out, seed = [], 0
    while len(out) < n:
        sc = random_scenario("comparison", seed)
        pts = np.array([[19.0 + dx, 19.0 + dy, 2.0] for dx in (1 / 3, 1, 5 / 3) for dy in (1 / 3, 1, 5 / 3)])
        if overall_risk(pts, sc).mean() <= BouncingConfig().threshold:
            out.append(seed)
        seed += 1
    return out


@pytest.mark.parametrize("seed", _clear_start_seeds(24))
def test_bouncing_reaches_exactly_when_the_free_cells_connect(seed):
    """Second method: flood fill of the free cells (8-connected) from the start cell."""
    sc = random_scenario("comparison", seed)
    cfg = BouncingConfig()
    risk, xc, yc = cell_risk_grid(sc, 2.0, cfg)
    s, g = (10, 10), (90, 90)
    assert risk[s] <= cfg.threshold
    free = risk <= cfg.threshold
    free[s] = free[g] = True
    lab, _ = ndimage.label(free, structure=np.ones((3, 3)))
    p = bouncing_plan(sc, cfg=cfg)
    assert (p.status == "reached") == (lab[s] == lab[g]), p.status
    # and it never steps into a forbidden cell
    cells = {(int((x - 0.0) // 2), int((y - 0.0) // 2)) for x, y, _ in p.waypoints[1:-1]}
    assert all(free[c] for c in cells)


def test_bouncing_gives_up_on_an_enclosed_goal():
    ring = [Threat((180 + 30 * math.cos(a), 180 + 30 * math.sin(a), 0.0), 14.0)
            for a in np.linspace(0, 2 * math.pi, 12, endpoint=False)]
    p = bouncing_plan(empty(ring))
    assert p.status in ("loop", "no_path", "max_steps")
    assert len(p.waypoints) <= BouncingConfig().max_steps + 2
    assert not evaluate(p, empty(ring)).success


def test_bouncing_config_is_validated():
    from uavtraj import ScenarioError

    for kw in (dict(cell_size=0), dict(threshold=1.5), dict(samples=0)):
        with pytest.raises(ScenarioError):
            BouncingConfig(**kw)


# -- metrics --------------------------------------------------------------------------------
def test_metrics_of_a_straight_line():
    sc = empty()
    p = Plan(np.array([[20.0, 20.0, 2.0], [180.0, 180.0, 2.0]]), None, np.array([0.01]), "reached")
    m = evaluate(p, sc)
    L = 160 * math.sqrt(2)
    assert m.length == pytest.approx(L, rel=1e-12)
    assert m.flight_time == pytest.approx(L * 1000 / 200.0, rel=1e-12)
    assert (m.peak_risk_floored, m.average_risk_floored, m.success, m.peak_waypoint_time) == (0.0, 0.0, True, 0.01)
    # without threats only the height term of eq. 5.2.7 is left: the same at every point of a level flight
    level = float(overall_risk(np.array([[100.0, 100.0, 2.0]]), sc)[0])
    assert 0.0 < level < 1e-6
    assert m.peak_risk == pytest.approx(level, rel=1e-12) and m.average_risk == pytest.approx(level, rel=1e-12)


def test_metrics_average_over_time_and_the_thesis_floor_apart():
    th = Threat((100.0, 100.0, 0.0), 27.0)
    sc = empty([th])
    p = Plan(np.array([[20.0, 20.0, 2.0], [180.0, 180.0, 2.0]]), np.array([0.0, 1000.0]), np.array([0.0]), "reached")
    m = evaluate(p, sc)
    assert 0.9 < m.peak_risk <= 1.0 and 0.0 < m.average_risk < m.peak_risk
    # the same path flown twice as long at the risky end raises the time average
    q = Plan(np.array([[20.0, 20.0, 2.0], [100.0, 100.0, 2.0], [180.0, 180.0, 2.0]]), np.array([0.0, 100.0, 1000.0]),
             np.array([0.0, 0.0]), "reached")
    assert evaluate(q, sc).average_risk > m.average_risk
    # the thesis' scoring (6.6.1) counts risk below 0.08 as 0: far from the threat it removes the soft tail,
    # which the plain risk keeps (its peak is the risk at the closest approach, (20, 100) km, a sample point)
    far = Plan(np.array([[20.0, 20.0, 2.0], [20.0, 180.0, 2.0]]), None, np.array([0.0]), "reached")
    mf = evaluate(far, sc)
    assert mf.peak_risk_floored == 0.0 and mf.average_risk_floored == 0.0
    closest = float(overall_risk(np.array([[20.0, 100.0, 2.0]]), sc)[0])
    assert 0.0 < closest < RISK_FLOOR and mf.peak_risk == pytest.approx(closest, rel=1e-12)
    assert 0.0 < mf.average_risk < mf.peak_risk
    # above the floor both scorings agree on the peak
    assert m.peak_risk_floored == m.peak_risk and m.average_risk_floored <= m.average_risk
    # not reaching the goal is not a success, whatever the status says
    short = Plan(np.array([[20.0, 20.0, 2.0], [100.0, 20.0, 2.0]]), None, np.array([0.0]), "reached")
    assert not evaluate(short, sc).success


# -- runner ---------------------------------------------------------------------------------
def stable(recs):
    return [{k: r.get(k) for k in STABLE} for r in recs]


def test_resume_recomputes_nothing_and_force_recomputes(tmp_path, monkeypatch):
    from uavtraj.study import runner

    first = run_study(6, ["line", "M5"], seed=1, out=tmp_path, workers=1, quiet=True)
    assert len(first) == 12 and len(load_records(tmp_path)) == 12
    calls = []
    real = runner.run_task
    monkeypatch.setattr(runner, "run_task", lambda t: calls.append(t) or real(t))
    again = run_study(6, ["line", "M5"], seed=1, out=tmp_path, workers=1, quiet=True)
    assert calls == [] and stable(again) == stable(first)
    more = run_study(8, ["line", "M5"], seed=1, out=tmp_path, workers=1, quiet=True)  # extends the study
    assert len(calls) == 4 and len(more) == 16
    run_study(8, ["line", "M5"], seed=1, out=tmp_path, workers=1, quiet=True, force=True)
    assert len(calls) == 20 and len(load_records(tmp_path)) == 16


def test_same_results_on_one_or_two_workers(tmp_path):
    a = run_study(6, ["M5"], seed=2, out=tmp_path / "a", workers=1, quiet=True)
    b = run_study(6, ["M5"], seed=2, out=tmp_path / "b", workers=2, quiet=True)
    assert stable(a) == stable(b)


def test_dask_local_cluster_gives_the_same_records(tmp_path):
    from distributed import Client, LocalCluster

    ref = run_study(4, ["M5", "line"], seed=3, out=tmp_path / "ref", workers=1, quiet=True)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        got = run_study(4, ["M5", "line"], seed=3, out=tmp_path / "dask", dask=cluster.scheduler_address, quiet=True)
        with Client(cluster) as client:  # a Client object works as well
            got2 = run_study(4, ["M5"], seed=3, out=tmp_path / "dask2", dask=client, quiet=True)
    assert stable(got) == stable(ref)
    assert stable(got2) == stable([r for r in ref if r["method"] == "M5"])


def test_a_failing_planner_is_recorded_and_the_study_goes_on(tmp_path):
    @register_method("boom", "always raises")
    def boom(scenario, profile):
        raise RuntimeError("planner exploded")

    try:
        recs = run_study(3, ["boom", "line"], seed=0, out=tmp_path, workers=1, quiet=True)
    finally:
        METHODS.pop("boom")
    bad = [r for r in recs if r["method"] == "boom"]
    assert len(bad) == 3 and all(not r["success"] and r["status"] == "error" for r in bad)
    assert "planner exploded" in bad[0]["reason"]
    assert all(r["success"] for r in recs if r["method"] == "line")


def test_killing_the_study_loses_at_most_the_records_in_flight(tmp_path):
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "uavtraj.cli", "study", "--scenarios", "25", "--methods", "M5", "--workers", "1",
           "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    path = out / "records.jsonl"
    deadline = time.time() + 120
    while time.time() < deadline and (not path.exists() or len(path.read_text().splitlines()) < 4):
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    n_before = len(load_records(out))
    assert 4 <= n_before < 25
    resumed = run_study(25, ["M5"], seed=0, out=out, workers=1, quiet=True)
    lines = [json.loads(x) for x in path.read_text().splitlines() if x.strip().startswith("{")]
    keys = [(r["method"], r["scenario"]) for r in lines]
    assert len(keys) == len(set(keys)) == 25  # nothing computed twice, nothing missing
    fresh = run_study(25, ["M5"], seed=0, out=tmp_path / "fresh", workers=1, quiet=True)
    assert stable(resumed) == stable(fresh)


@pytest.mark.parametrize("argv,needle", [
    (["study", "--methods", "M9", "--scenarios", "1"], "unknown method"),
    (["study", "--workers", "2", "--dask", "tcp://127.0.0.1:1"], "exclude each other"),
    (["study", "--scenarios", "-3"], "--scenarios"),
])
def test_study_cli_bad_input(tmp_path, capsys, argv, needle):
    assert main([*argv, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1


def test_study_targets_agree_with_their_records():
    """table-6.2 counts what the records say; the figure claims are computed from the same arrays."""
    from uavtraj import reproduce
    from uavtraj.reproduce.ch6_study import study_records

    res = reproduce.run("table-6.2", "quick")
    recs = study_records("quick")
    for row in res.rows:
        ok = sum(bool(r["success"]) for r in recs if r["method"] == row["method"] and r["scenario"] < row["scenarios"])
        assert row["success"] == ok
    t61 = reproduce.run("table-6.1", "quick")
    fast = next(r for r in t61.rows if r["parameter"] == "Fast computation")
    assert fast["ranking"] is None and fast["kendall_tau"] is None      # timed: under timing columns only
    ranked = fast["ranking_by_compute_time"].split()
    med = {m: np.median(res.data[f"peak_waypoint_time_{m}"]) for m in ranked}
    assert ranked == sorted(ranked, key=lambda m: med[m])
    for row in t61.rows:
        tau = row["kendall_tau"]
        assert tau is None or -1.0 <= tau <= 1.0


@pytest.mark.slow
def test_no_study_status_rests_on_a_measured_time(monkeypatch):
    """The study's targets give the same rows (bar timing columns), notes, status and cause when every
    measured computation time is replaced by other values: a loaded machine cannot flip a verdict."""
    from tests.test_determinism import _facts
    from uavtraj import reproduce
    from uavtraj.reproduce import ch6_study

    data = dict(ch6_study._arrays("quick"))
    timed = [k for k in data if reproduce.is_timing(k)]
    assert any(k.startswith("peak_waypoint_time_") for k in timed) and any(k.startswith("total_compute_time_")
                                                                           for k in timed)

    ids = ["table-6.1", "fig-6.18", "fig-6.19", "fig-6.20", "fig-6.21", "fig-6.22"]
    before = {t: _facts(reproduce.get(t).func("quick").to_json()) for t in ids}
    rng = np.random.default_rng(7)
    shuffled = {k: (rng.permutation(np.asarray(v)) * rng.uniform(0.1, 10.0) if np.ndim(v) else v)
                for k, v in data.items() if k in timed}
    assert any(not np.array_equal(shuffled[k], data[k]) for k in shuffled)
    monkeypatch.setattr(ch6_study, "_arrays", lambda profile: {**data, **shuffled})
    for t in ids:
        assert _facts(reproduce.get(t).func("quick").to_json()) == before[t], t


def test_failures_say_how_a_failed_run_ended():
    """The ending of a failed run, from its path: the distances are those of the drawn points to the goal."""
    from uavtraj.reproduce.ch6_study import failures
    from uavtraj.study.runner import scenario_seed

    sc = random_scenario("comparison", scenario_seed(0, 4))
    gx, gy = sc.vehicles[0].goal[:2]
    assert (sc.area.xmin, sc.area.xmax, sc.area.ymin, sc.area.ymax) == (0.0, 200.0, 0.0, 200.0)
    # scenario 4: straight out of the area through x = 200 at 5 points 40 km apart, 400 s of flight (100 s per step)
    assert gx == 180.0
    away = [[130.0, gy], [170.0, gy], [210.0, gy], [250.0, gy], [290.0, gy]]
    # scenario 5: stays inside, closest at the second point (10 km from the goal)
    stay = [[gx - 30.0, gy], [gx - 10.0, gy], [gx - 20.0, gy]]
    recs = [{"method": "M4", "scenario": 4, "success": False, "status": "max_time", "flight_time": 400.0, "path": away,
             "extra": {"node_limit_steps": 2, "rescue": 0}},
            {"method": "M4", "scenario": 5, "success": False, "status": "max_time", "flight_time": 20.0, "path": stay,
             "extra": {}},
            {"method": "M4", "scenario": 6, "success": True, "status": "reached", "flight_time": 1.0, "path": stay},
            {"method": "M1", "scenario": 4, "success": False, "status": "no_path", "path": []},
            {"method": "M4", "scenario": 12, "success": False, "status": "max_time", "flight_time": 1.0, "path": stay}]
    a, b = failures(recs, "M4", 10)
    assert (a["scenario"], b["scenario"]) == (4, 5)              # successes, other methods, scenarios >= n left out
    assert a["ending"] == "left the area" and a["left_area_time"] == pytest.approx(200.0)   # x = 210 at point 2
    assert a["final_distance_km"] == pytest.approx(110.0) and a["closest_km"] == pytest.approx(10.0)
    assert a["closest_time"] == pytest.approx(100.0) and a["budget_steps"] == 2
    # last quarter: from point 3 (t = 300 s) to point 4 (400 s), 40 km further away: 400 m/s
    assert a["receding_m_s"] == pytest.approx(1000.0 * 40.0 / 100.0) and (a["end_x_km"], a["end_y_km"]) == (290.0, gy)
    assert b["ending"] == "inside the area" and b["left_area_time"] is None
    assert (b["closest_km"], b["closest_time"], b["final_distance_km"]) == pytest.approx((10.0, 10.0, 20.0))
    # a method flown at constant speed: the time of a waypoint is in proportion to the length flown before it
    (c,) = failures([{"method": "M5", "scenario": 4, "success": False, "status": "loop", "flight_time": 70.0,
                      "path": [[gx, gy - 70.0], [gx, gy - 40.0], [gx + 40.0, gy - 40.0]]}], "M5", 10)
    assert c["closest_km"] == pytest.approx(40.0) and c["closest_time"] == pytest.approx(30.0)


def test_drift_of_a_failed_m4_run_is_proved_or_says_why_not():
    """The end of a failed M4 run, certified: every key is there, a certificate claims only proved facts,
    and a run too short to read a state from says so."""
    from uavtraj.reproduce.ch6_study import DRIFT_SETTLE, drift

    # 200 s straight away from the goal at 100 m/s, one waypoint per 1 s step (the full profile's M4)
    t = np.arange(201.0)
    path = np.column_stack([30.0 - 0.1 * t / np.sqrt(2), 30.0 - 0.1 * t / np.sqrt(2)])
    rec = {"method": "M4", "scenario": 4, "success": False, "status": "max_time", "flight_time": 200.0,
           "path": path.tolist()}
    d = drift(rec, "full")
    assert set(d) == {"proved", "step_recedes", "optimum_recedes", "no_plan_nearer", "turned_away_by_rewards",
                      "reversal_time", "excess", "tolerance", "tolerance_without_rewards", "at_time", "where", "claim"}
    assert d["where"] == "at the end" and d["at_time"] == pytest.approx(200.0)     # the path stays in the area
    # a run that leaves the area is certified where it leaves it: the first waypoint outside (x < 0 at 212 s)
    t2 = np.arange(301.0)
    away = np.column_stack([15.0 - 0.1 * t2 / np.sqrt(2), 15.0 - 0.1 * t2 / np.sqrt(2)])
    d2 = drift({**rec, "flight_time": 300.0, "path": away.tolist()}, "full")
    first_out = int(np.argmax(away[:, 0] < 0.0))
    assert d2["where"] == "leaving the area" and d2["at_time"] == pytest.approx(t2[first_out])
    assert d["claim"].startswith("t = ") and len(DRIFT_SETTLE) == 2
    if d["proved"]:
        assert d["excess"] >= -1e-6 and d["tolerance_without_rewards"] <= d["tolerance"] + 1e-9
    assert set(drift({**rec, "path": path[:2].tolist()}, "full")) == {"error"}
