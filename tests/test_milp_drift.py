"""Drift certificates of one receding-horizon step (uavtraj.milp.drift): closed forms and HiGHS' MILP."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uavtraj.errors import ScenarioError
from uavtraj.milp import RhcConfig, drift_certificate, known_along, path_state
from uavtraj.milp.model import polygon_directions
from uavtraj.scenario import Area, Scenario, Threat, Vehicle, random_scenario


def _open_sky() -> Scenario:
    return Scenario(Area(0, 200, 0, 200), (), (Vehicle((20.0, 20.0, 2.0), (180.0, 180.0, 2.0)),))


def _m4(**kw) -> RhcConfig:
    """M4 of the study, full profile (Table 4.2, T = 5 x 1 s, 200 node LPs per step)."""
    base = dict(dt=1.0, node_limit=200, method="disjunctive", max_time=4000.0, stall_time=None)
    base.update(kw)
    return RhcConfig.table_4_2(**base)


def _support_from_rows(a_max: float, n_sides: int, e: np.ndarray) -> float:
    """Support of {u : c_m . u <= a_max} in the direction e, from the vertices where adjacent rows meet."""
    C = polygon_directions(n_sides)
    verts = [np.linalg.solve(np.array([C[m], C[(m + 1) % n_sides]]), [a_max, a_max]) for m in range(n_sides)]
    return float(max(e @ v for v in verts))


def test_straight_away_turning_back_needs_two_speeds_over_the_acceleration():
    # 80 km south-west of the goal on its diagonal, flying straight away at 100 m/s: v_e = -100 m/s.  Under the
    # 30-gon of 4.5.15 the acceleration towards the goal is at most h, with 10 <= h <= 10 / cos(6 deg), so a plan
    # of T seconds moves at most T v_e + T^2 h / 2 towards the goal: below 0 for T < 2 * 100 / h ~ 20 s.
    sc, cfg = _open_sky(), _m4()
    v = 100.0 / math.sqrt(2.0)
    c = drift_certificate(sc, cfg, [100.0, 100.0, -v, -v])
    e = np.array([1.0, 1.0]) / math.sqrt(2.0)
    h = _support_from_rows(10.0, 30, e)
    assert 10.0 <= h <= 10.0 / math.cos(math.pi / 30) + 1e-12
    assert c.accel_support == pytest.approx(h, rel=1e-12)
    assert c.reversal_time == pytest.approx(200.0 / h, rel=1e-9)
    assert 20.0 * math.cos(math.pi / 30) - 1e-9 <= c.reversal_time <= 20.0 + 1e-9
    assert c.horizon_time == 5.0
    assert c.reach == pytest.approx((5.0 * -100.0 + 12.5 * h) / 1000.0, abs=1e-9)
    # the MILP proves what the closed form says: no plan ends nearer; the optimum moves away in its first step
    assert c.proved and c.no_plan_nearer and c.margin == math.inf
    assert c.optimum.status == "optimal" and c.optimum.first_move > 0.09     # >= v_min dt minus the turn, in km
    assert c.step_recedes and c.optimum_recedes
    assert c.radar_offset == 0.0 and c.optimum.radar_cost == pytest.approx(0.0, abs=1e-6)
    # without radars the stopping rule is the same with or without the constant (1e-4 |J| < 500): the same plan
    assert 1e-4 * abs(c.step.objective) < 500.0
    assert c.step_without_rewards.objective == pytest.approx(c.step.objective, rel=1e-12)
    assert not c.turned_away_by_rewards
    # the quick profile (T = 5 x 2 s) is still shorter than the turn back
    q = drift_certificate(sc, _m4(dt=2.0), [100.0, 100.0, -v, -v])
    assert q.horizon_time == 10.0 and q.reach < 0 and q.no_plan_nearer


@pytest.mark.parametrize("vel", [(-100.0, 0.0), (-70.0, -70.0), (-100.0, 40.0), (0.0, 100.0)])
def test_closed_form_reach_below_zero_means_no_plan_ends_nearer_and_highs_agrees(vel):
    # the reach bound is an upper bound: reach < 0 must give an infeasible nearer MILP, with either solver
    sc = _open_sky()
    a = drift_certificate(sc, _m4(), [60.0, 90.0, *vel])
    b = drift_certificate(sc, _m4(method="highs"), [60.0, 90.0, *vel])
    assert a.proved and b.proved
    if a.reach < 0:
        assert a.no_plan_nearer and b.no_plan_nearer
    assert a.no_plan_nearer == b.no_plan_nearer
    assert a.optimum.objective == pytest.approx(b.optimum.objective, rel=1e-8)


def test_margin_of_the_plans_that_end_nearer_agrees_with_highs():
    # 80 km west of the goal and 1 km south of its line, flying north-north-west: the 1-norm cost (4.8.29) gains by
    # closing the 1 km in y, so the optimum ends farther from the goal, while a plan that ends nearer exists
    # (reach > 0) but must accelerate east all the way.
    sc = random_scenario("comparison", 17)
    a = drift_certificate(sc, _m4(), [100.0, 179.0, -24.0, 100.0])
    b = drift_certificate(sc, _m4(method="highs"), [100.0, 179.0, -24.0, 100.0])
    assert not a.known.any()
    assert a.reach > 0 and a.proved and b.proved and not a.no_plan_nearer
    assert a.optimum.end_move > 0 and a.nearer.has_plan
    assert a.margin > 10.0
    assert a.margin == pytest.approx(b.margin, abs=1e-3 + 2e-9 * abs(a.optimum.objective))
    assert a.nearer.bound <= a.nearer.objective + 1e-6


# The state of scenario 17's M4 flight (full profile) at t = 230 s, after it turned away at the box of the radar at
# (43.0, 77.2) km: from here the planner flies a 2-cycle, the velocity alternating between (-98.95, -25.70) and
# (-98.95, -35.75) m/s, and recedes at about 100 m/s.  Known: the radars 1 and 7.
_S17 = [24.9027, 50.0639, -98.951, -25.696]
_K17 = np.array([False, True, False, False, False, False, False, True, False])


def test_scenario_17_drift_state_the_step_turns_away_within_a_tolerance_the_rewards_set():
    sc, cfg = random_scenario("comparison", 17), _m4()
    c = drift_certificate(sc, cfg, _S17, t=230.0, known=_K17)
    assert c.proved and c.no_plan_nearer and c.reach < 0
    assert c.step.status == "optimal" and c.step_recedes and c.optimum_recedes
    # the rewards of 4.12.37 outside every box: -(alpha + beta) d per known radar and step, d in metres
    d = math.hypot(180.0 - _S17[0], 180.0 - _S17[1]) * 1000.0
    assert c.distance == pytest.approx(d / 1000.0, rel=1e-12)
    assert c.radar_offset == pytest.approx(-(3.0 + 6.0) * d * 5 * 2, rel=1e-12)
    # the optimal plan is outside every box: it collects every reward, which therefore ranks no plan
    assert c.optimum.radar_cost == pytest.approx(c.radar_offset, abs=1e-6 * abs(c.radar_offset))
    assert c.step.radar_cost == pytest.approx(c.radar_offset, abs=1e-6 * abs(c.radar_offset))
    # the stopping rule max(1e-4 |J|, 5 x 100) by hand; the step's plan is within it, but not within the rule
    # without the constant
    assert c.tolerance == pytest.approx(max(1e-4 * abs(c.step.objective), 500.0), rel=1e-12)
    assert c.tolerance_without_rewards == 500.0
    assert 500.0 < c.step_excess <= c.tolerance
    assert c.excess_needs_rewards
    # the recorded choice of the step solver: it turns away from the goal, the optimum towards it, and so does the
    # same step with its stopping rule measured on the cost without the constant
    assert c.step.bearing > c.bearing > c.optimum.bearing
    assert c.step_without_rewards.status == "optimal"
    assert c.step_without_rewards.objective - c.optimum.objective <= 500.0 + 1e-6
    assert c.turned_away_by_rewards
    # the optimum is cheaper in every term of the 1-norm cost
    assert c.optimum.position_cost < c.step.position_cost
    assert c.optimum.velocity_cost < c.step.velocity_cost
    assert c.optimum.input_cost < c.step.input_cost
    # the same proofs with HiGHS' MILP
    h = drift_certificate(sc, _m4(method="highs"), _S17, t=230.0, known=_K17)
    assert h.proved and h.no_plan_nearer
    assert h.optimum.objective == pytest.approx(c.optimum.objective, rel=1e-8)
    text = c.claim()
    assert "infeasible" in text and "stopping rule" in text


def test_settling_flies_the_planner_onto_its_2_cycle():
    # one step from the t = 230 s state: the planner's step turns south, to (-98.95, -35.75) m/s, the other state of
    # the cycle; there the step (warm-started from the plan before it) turns north again
    sc, cfg = random_scenario("comparison", 17), _m4()
    c = drift_certificate(sc, cfg, _S17, t=230.0, known=_K17, settle=1)
    assert c.settled == 1 and c.t == 231.0
    assert c.velocity.tolist() == pytest.approx([-98.951, -35.75], abs=0.01)
    assert c.position.tolist() == pytest.approx([24.8037, 50.0332], abs=1e-3)
    assert c.proved and c.no_plan_nearer and c.step_recedes
    assert c.step.bearing < c.bearing
    with pytest.raises(ScenarioError, match="settle"):
        drift_certificate(sc, cfg, _S17, t=230.0, settle=-1)


def test_path_state_is_the_mean_velocity_of_the_last_step():
    P = np.array([[10.0, 20.0, 2.0], [10.1, 20.0, 2.0], [10.19, 19.96, 2.0]])
    s, tk = path_state(P, [0.0, 1.0, 2.0])
    assert tk == 2.0
    assert s.tolist() == pytest.approx([10.19, 19.96, 90.0, -40.0], abs=1e-9)
    s1, t1 = path_state(P, [0.0, 2.0, 4.0], index=1)
    assert t1 == 2.0 and s1.tolist() == pytest.approx([10.1, 20.0, 50.0, 0.0], abs=1e-9)
    with pytest.raises(ScenarioError):
        path_state(P, [0.0, 1.0, 2.0], index=0)
    with pytest.raises(ScenarioError):
        path_state(P, [0.0, 1.0, 1.0])
    with pytest.raises(ScenarioError):
        path_state(P, [0.0, 1.0])


def test_known_along_uses_the_horizon_detection_distance():
    # detection "horizon": within v_max N dt = 300 x 5 x 1 m = 1.5 km of a range
    th = (Threat((50.0, 50.0, 0.0), 7.0), Threat((50.0, 80.0, 0.0), 7.0), Threat((90.0, 50.0, 0.0), 7.0))
    sc = Scenario(Area(0, 200, 0, 200), th, (Vehicle((20.0, 20.0, 2.0), (180.0, 180.0, 2.0)),))
    P = np.array([[50.0, 40.0], [50.0, 41.6], [58.4, 50.0]])   # 10 km, 8.4 km from the first; 8.4 km from it too
    k = known_along(sc, _m4(), P, [0.0, 1.0, 2.0])
    assert k.tolist() == [True, False, False]
    P2 = np.array([[81.6, 50.0]])                              # 8.4 km from the third: 1.4 km outside its range
    assert known_along(sc, _m4(), P2, [0.0]).tolist() == [False, False, True]
    assert known_along(sc, _m4(detection=None), P2, [0.0]).all()


def test_drift_certificate_rejects_bad_input():
    sc, cfg = _open_sky(), _m4()
    for bad in ([1.0, 2.0, 3.0], [1.0, 2.0, np.nan, 0.0], "fast"):
        with pytest.raises(ScenarioError, match="state"):
            drift_certificate(sc, cfg, bad)
    with pytest.raises(ScenarioError, match="gap"):
        drift_certificate(sc, cfg, [50.0, 50.0, -100.0, 0.0], gap=0.0)
    with pytest.raises(ScenarioError, match="t"):
        drift_certificate(sc, cfg, [50.0, 50.0, -100.0, 0.0], t=-1.0)
    with pytest.raises(ScenarioError, match="known"):
        drift_certificate(random_scenario("comparison", 17), cfg, [50.0, 50.0, -100.0, 0.0], known=[True])
    with pytest.raises(ScenarioError, match="config"):
        drift_certificate(sc, {"horizon": 5}, [50.0, 50.0, -100.0, 0.0])
    with pytest.raises(ScenarioError, match="vehicle"):
        drift_certificate(sc, cfg, [50.0, 50.0, -100.0, 0.0], vehicle=3)
    with pytest.raises(ScenarioError, match="node_limit"):
        drift_certificate(sc, cfg, [50.0, 50.0, -100.0, 0.0], node_limit=0)
    with pytest.raises(ScenarioError, match="goal"):
        drift_certificate(sc, cfg, [180.0, 180.0, -100.0, 0.0])
