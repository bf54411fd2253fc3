"""A target's rows must not contradict each other (a reader checks a table against itself).

* ex-4.9: a plan whose horizon is at or above the case's exact minimum horizon ``N_min``
  reaches the goal; a certified optimum of the thesis' own model (1 s steps) is not above
  the printed cost of a plan of that model, beyond the printed digits and the LP
  tolerances (a relative 1e-8).
* ex-4.11, ex-4.12: a UAV that reached ended within the arrival radius, flight times are
  finite, and a run's step counts add up to its steps.
"""

from __future__ import annotations

import math

import pytest

from uavtraj import reproduce
from uavtraj.milp.examples import example_1
from uavtraj.milp.fixed import FixedHorizonConfig, plan_fixed_horizon
from uavtraj.reproduce.ch4_milp import EX1_THESIS, EX1_WEIGHTS

#: Largest arrival radius of the receding-horizon targets [km]: max(v_max dt, v_min^2 / a_max) with
#: 300 m/s, 5 s steps (ex-4.12's three UAVs).
ARRIVE_MAX = 1.5
#: Relative excess of a certified optimum over a printed cost that two LP solvers' tolerances allow.
LP_TOL = 1e-8


def ex_4_9_contradictions(rows: list[dict]) -> list[str]:
    """Rows of ex-4.9 that contradict each other (empty when consistent)."""
    out = []
    nmin = {(r["case"], r["dt"]): r["N_min"] for r in rows if r.get("N_min") is not None and r.get("proven")}
    for r in rows:
        if "reached" not in r or "N" not in r:
            continue
        n = nmin.get((r["case"], r["dt"]))
        if n is not None and r["N"] >= n and not r["reached"]:
            out.append(f"{r['case']} N = {r['N']}: not reached although N_min = {n}")
        printed = r.get("cost_thesis")
        if (printed is not None and r["dt"] == 1.0 and r.get("status") == "optimal"
                and r["cost"] > printed * (1.0 + LP_TOL)):
            out.append(f"{r['case']} N = {r['N']}: certified optimum {r['cost']:.3f} above the printed {printed:.3f}")
    return out


def rhc_contradictions(rows: list[dict]) -> list[str]:
    """Rows of a receding-horizon target that contradict each other (empty when consistent)."""
    out = []
    for r in rows:
        name = r.get("vehicle", r.get("case"))
        if r.get("reached") and r.get("final_distance_km") is not None and r["final_distance_km"] > ARRIVE_MAX:
            out.append(f"{name}: reached, but it ended {r['final_distance_km']:.2f} km from the goal")
        if r.get("flight_time") is not None and not math.isfinite(r["flight_time"]):
            out.append(f"{name}: flight time {r['flight_time']}")
        parts = [r.get(k) for k in ("optimal_steps", "node_limit_steps", "time_limit_steps", "rescue_steps")]
        if "steps" in r and all(p is not None for p in parts) and sum(parts) != r["steps"]:
            out.append(f"{r.get('vehicle', r.get('case'))}: step counts {parts} do not add up to {r['steps']}")
    return out


def test_the_checks_see_a_contradiction():
    rows = [{"case": "three boxes", "N": 155, "dt": 1.0, "reached": False, "cost": 2993794.2, "status": "optimal",
             "cost_thesis": 2953218.281},
            {"case": "three boxes", "dt": 1.0, "N_min": 154, "proven": True}]
    assert len(ex_4_9_contradictions(rows)) == 2
    rows[0].update(reached=True, cost=2953218.288)
    assert ex_4_9_contradictions(rows) == []
    bad = [{"vehicle": "UAV1", "reached": True, "flight_time": 800.0, "final_distance_km": 40.0},
           {"vehicle": "UAV1 (alone)", "steps": 10, "optimal_steps": 8, "node_limit_steps": 0, "time_limit_steps": 0,
            "rescue_steps": 1}]
    assert len(rhc_contradictions(bad)) == 2


@pytest.mark.slow
def test_ex_4_9_rows_agree_with_each_other():
    rows = reproduce.run("ex-4.9", "quick").rows
    assert any("N_min" in r for r in rows) and any("reached" in r for r in rows)
    assert ex_4_9_contradictions(rows) == []


@pytest.mark.slow
def test_example_1_optimum_is_not_above_the_printed_cost():
    """The thesis' model at 1 s steps, one box, N = 130: the certified optimum against the printed 2,691,453.035."""
    pl = plan_fixed_horizon(example_1(1), FixedHorizonConfig(N=130, time_limit=None, mip_rel_gap=0.0, **EX1_WEIGHTS))
    printed = EX1_THESIS[("one box", 130)]["cost"]
    assert pl.status == "optimal" and bool(pl.reached[0])
    assert abs(pl.cost / printed - 1.0) <= LP_TOL
    row = {"case": "one box", "N": 130, "dt": 1.0, "reached": True, "cost": pl.cost, "status": "optimal",
           "cost_thesis": printed}
    assert ex_4_9_contradictions([row]) == []


@pytest.mark.slow
@pytest.mark.parametrize("target", ["ex-4.11", "ex-4.12"])
def test_receding_horizon_rows_agree_with_each_other(target):
    assert rhc_contradictions(reproduce.run(target, "quick").rows) == []
