"""Receding-horizon planner: statuses instead of exceptions, safe rescue, determinism, dynamics."""

from __future__ import annotations

import json

import numpy as np
import pytest

from uavtraj.errors import ScenarioError
from uavtraj.milp import RecedingHorizonPlanner, RhcConfig, plan_receding, threat_rects, turn_accel_limit
from uavtraj.milp.model import polygon_directions
from uavtraj.scenario import Area, Scenario, Threat, Vehicle


def _scenario(threats=((10.0, 5.0, 1.0),), n_vehicles=1):
    ths = tuple(Threat((x, y, 0.0), r) for x, y, r in threats)
    vs = [Vehicle((1.0, 5.2, 0.0), (19.0, 5.0, 0.0), speed=200.0, name="A"),
          Vehicle((1.0, 2.0, 0.0), (19.0, 7.0, 0.0), speed=200.0, name="B")][:n_vehicles]
    return Scenario(Area(0, 20, 0, 10), ths, tuple(vs))


FAST = dict(horizon=8, dt=2.0, time_limit=5.0, n_speed=12, n_accel=12)


def _check_dynamics(res, a_max=10.0, n_accel=12):
    """The flown trajectory is the zero-order hold of the applied inputs, which respect the polygon."""
    dt = res.config.dt
    P, V, U = 1000.0 * res.positions, res.velocities, res.inputs
    for k in range(P.shape[0]):
        n = min(int(np.count_nonzero(res.active[k])), U.shape[1])
        np.testing.assert_allclose(P[k, 1:n + 1], P[k, :n] + dt * V[k, :n] + 0.5 * dt * dt * U[k, :n], atol=1e-6)
        np.testing.assert_allclose(V[k, 1:n + 1], V[k, :n] + dt * U[k, :n], atol=1e-6)
        assert np.max(U[k, :n] @ polygon_directions(n_accel).T) <= a_max + 1e-6


def test_reaches_the_goal_round_a_box_and_records_every_step():
    sc = _scenario()
    res = plan_receding(sc, RhcConfig(**FAST))
    assert res.status == "reached" and res.reached[0]
    assert len(res.steps) == res.t.size - 1 and res.solve_times.size == len(res.steps)
    assert set(res.step_status) <= {"optimal", "node_limit", "time_limit", "rescue"}
    d = np.hypot(*(res.positions[0] - [10.0, 5.0]).T)
    assert d.min() > 1.0                      # never inside the SAM's range (the box encloses the circle)
    _check_dynamics(res)
    js = res.to_dict()
    json.dumps(js, allow_nan=False)
    assert js["vehicles"][0]["reached"] and js["format"] == "uavtraj-rhc/1"
    v = js["vehicles"][0]  # the plan-JSON path: the samples up to the arrival, [x, y] [km]
    n = len(v["t"])
    np.testing.assert_allclose(v["waypoints"], res.positions[0, :n, :2], rtol=0, atol=1e-6)
    assert v["keep"] == [] and np.hypot(*np.subtract(v["waypoints"][-1], sc.vehicles[0].goal[:2])) < 1.0


def test_the_same_input_gives_the_same_plan():
    sc = _scenario()
    a = plan_receding(sc, RhcConfig(**FAST))
    b = plan_receding(sc, RhcConfig(**FAST))
    assert a.counts()["time_limit"] == 0
    np.testing.assert_array_equal(a.positions, b.positions)


def test_a_node_budget_is_a_deterministic_status_and_no_clock_is_set_by_default():
    """A step the node budget stops uses its incumbent and says 'node_limit'; the presets set no wall clock."""
    assert RhcConfig().time_limit is None and RhcConfig.table_4_1().time_limit is None
    assert RhcConfig.table_4_2().time_limit is None
    sc = _scenario(threats=((10.0, 5.0, 1.0), (6.0, 3.0, 0.8), (14.0, 7.0, 0.8)), n_vehicles=2)
    cfg = RhcConfig(horizon=8, dt=2.0, n_speed=12, n_accel=12, node_limit=1, mip_rel_gap=0.0, gap_per_step=0.0,
                    max_time=40.0)
    a, b = plan_receding(sc, cfg), plan_receding(sc, cfg)
    assert a.counts()["time_limit"] == 0 and a.counts()["node_limit"] > 0
    assert {s.solver_status for s in a.steps if s.status == "node_limit"} == {"node_limit"}
    np.testing.assert_array_equal(a.positions, b.positions)
    assert [s.status for s in a.steps] == [s.status for s in b.steps]


def test_a_tiny_time_limit_flies_the_safe_rescue_without_raising():
    """7.4: without a plan in time the UAV follows the rest of its previous plan, then loiters."""
    sc = _scenario()
    res = plan_receding(sc, RhcConfig(horizon=8, dt=2.0, time_limit=1e-4, max_time=60.0, n_speed=12, n_accel=12))
    c = res.counts()
    assert c["rescue"] > 0 and sum(c.values()) == len(res.steps)
    _check_dynamics(res)
    # the rescue loiter keeps the speed constant (rotation of the velocity under the zero-order hold)
    sp = res.speeds()[0]
    first = [i for i, s in enumerate(res.steps) if s.status == "rescue"]
    assert first and np.all(sp <= 300.0 + 1e-6)


def test_soft_boxes_keep_every_step_feasible_when_zones_block_every_path():
    """Overlapping zones wall off the goal: the soft formulation never needs the rescue."""
    wall = ((5.0, y, 2.5) for y in (1.0, 4.0, 7.0, 10.0))
    sc = _scenario(threats=tuple(wall))
    res = plan_receding(sc, RhcConfig(**FAST, max_time=30.0))
    assert res.counts()["rescue"] == 0 and all(s.solver_status == "optimal" for s in res.steps)
    hard = plan_receding(sc, RhcConfig(**FAST, soft=False, max_time=30.0))
    assert any(s.solver_status == "infeasible" for s in hard.steps)
    assert hard.counts()["rescue"] > 0           # infeasible steps are rescued, not raised


def test_two_vehicles_keep_their_distance():
    sc = _scenario(threats=(), n_vehicles=2)
    res = plan_receding(sc, RhcConfig(**FAST, collision="hard"))
    P = res.positions
    both = res.active[0] & res.active[1]
    d = np.abs(P[0] - P[1])[both]
    assert np.all((d[:, 0] >= 1.0 - 1e-6) | (d[:, 1] >= 1.0 - 1e-6))


def test_dynamic_boundaries_and_detection():
    sc = _scenario(threats=((10.0, 5.0, 1.5),))
    res = plan_receding(sc, RhcConfig(**FAST, boundaries="dynamic", detection="horizon"))
    assert not res.known[0].any() and res.known[-1].all()     # the SAM was discovered on the way
    assert res.reached[0]


def test_stepping_with_other_plans_to_avoid():
    sc = _scenario(threats=())
    pl = RecedingHorizonPlanner(sc, RhcConfig(**FAST))
    other = np.column_stack([np.full(8, 5.0), np.full(8, 5.1)])[None]    # a parked UAV on the path
    while not pl.done:
        pl.step(others=other)
    P = pl.result().positions[0]
    d = np.abs(P[1:] - [5.0, 5.1])
    assert np.all((d[:, 0] >= 1.0 - 1e-6) | (d[:, 1] >= 1.0 - 1e-6))


def test_stall_stops_a_loitering_vehicle():
    wall = ((5.0, y, 2.5) for y in (1.0, 4.0, 7.0, 10.0))
    sc = _scenario(threats=tuple(wall))
    res = plan_receding(sc, RhcConfig(**FAST, stall_time=16.0, max_time=400.0))
    assert not res.reached[0] and res.stalled[0] and res.flight_time[0] < 100.0


@pytest.mark.parametrize("kw,field", [({"horizon": 0}, "horizon"), ({"dt": -1.0}, "dt"), ({"dt": 0.0}, "dt"),
                                      ({"boundaries": "round"}, "boundaries"), ({"collision": "maybe"}, "collision"),
                                      ({"detection": -2.0}, "detection"), ({"time_limit": 0.0}, "time_limit"),
                                      ({"node_limit": 0}, "node_limit"), ({"node_limit": 2.5}, "node_limit"),
                                      ({"method": "cplex"}, "method")])
def test_bad_configuration_is_a_scenario_error(kw, field):
    with pytest.raises(ScenarioError) as e:
        RhcConfig(**kw)
    assert e.value.field == field


def test_bad_scenarios_are_scenario_errors():
    with pytest.raises(ScenarioError):
        Vehicle((0, 0, 0), (1, 0, 0), v_min=300.0, v_max=100.0)
    with pytest.raises(ScenarioError):
        RecedingHorizonPlanner(Scenario(Area(0, 10, 0, 10)), RhcConfig())
    with pytest.raises(ScenarioError):
        RecedingHorizonPlanner(_scenario(), RhcConfig(), vehicles=[3])


def test_turn_rate_as_lateral_acceleration():
    """4.6.17: u <= v^2 / r_min = v * omega at the nominal speed."""
    v = Vehicle((0, 0, 0), (1, 0, 0), speed=150.0, turn_rate_max=0.04, a_max=10.0)
    assert turn_accel_limit(v) == pytest.approx(6.0)
    assert turn_accel_limit(Vehicle((0, 0, 0), (1, 0, 0), a_max=7.0)) == 7.0


def test_closest_approach_counts_the_rescues_that_led_to_it():
    from uavtraj.milp import closest_approach

    t = np.arange(5.0)
    a = np.column_stack([t, np.zeros(5)])
    rescue = [False, True, True, False]
    for gap in (0.6, 1.2):
        b = np.column_stack([t[::-1], np.full(5, gap)])          # head-on, gap km apart at the crossing
        c = closest_approach(np.stack([a, b]), np.ones((2, 5), bool), t, rescue)
        # closest at t = 2 (x = 2 for both), reached by steps 0 and 1, of which step 1 was a rescue
        assert c.distance == pytest.approx(gap) and c.pair == (0, 1) and c.time == 2.0
        assert (c.steps_before, c.rescues_before, c.window) == (2, 1, 20)
    # an arrived UAV waits at its goal and does not count: B lands at t = 1, so the closest is before that
    # (t = 1: A at x = 1, B at x = 3, 2 km along and 0.6 km across)
    active = np.ones((2, 5), bool)
    active[1, 2:] = False
    c = closest_approach(np.stack([a, np.column_stack([t[::-1], np.full(5, 0.6)])]), active, t, rescue)
    assert c.distance == pytest.approx(np.hypot(2.0, 0.6)) and c.time == 1.0 and c.rescues_before == 0
    active[1, :] = False
    assert closest_approach(np.stack([a, a]), active, t) is None


def test_closest_approach_of_a_run_names_the_pair_and_the_collision_distance():
    import types

    from uavtraj.milp.examples import example_2
    from uavtraj.reproduce.ch4_milp import _closest

    t = np.arange(5.0)
    a = np.column_stack([t, np.zeros(5)])
    b = np.column_stack([t[::-1], np.full(5, 0.6)])
    far = np.column_stack([t, np.full(5, 50.0)])
    res = types.SimpleNamespace(positions=np.stack([a, far, b]), active=np.ones((3, 5), bool), t=t,
                                step_status=np.array(["optimal", "rescue", "rescue", "optimal"], dtype=object),
                                vehicles=[0, 1, 2], config=RhcConfig.table_4_1())
    c = _closest(example_2(), res)
    assert c["pair"] == ["UAV1", "UAV3"] and c["distance"] == pytest.approx(0.6) and c["d_col"] == 1.0
    assert (c["time"], c["steps_before"], c["rescues_before"]) == (2.0, 2, 1)


def test_u_turn_at_the_minimum_speed_is_longer_than_a_plan():
    # half a circle of radius v^2 / a = 100^2 / 10 = 1000 m at 100 m/s: pi * 1000 / 100 = 31.4 s > 10 s
    from uavtraj.milp import u_turn_time
    from uavtraj.milp.examples import example_2

    v = example_2().vehicles[0]
    assert u_turn_time(v.v_min, turn_accel_limit(v)) == pytest.approx(np.pi * 10.0)
    with pytest.raises(ScenarioError):
        u_turn_time(0.0, 10.0)


def test_late_arrivals_are_the_arrivals_after_a_long_flight():
    from uavtraj.milp import late_arrivals

    reached = np.array([True, True, False, True, True])
    ft = np.array([1500.0, 1500.5, 4000.0, 3900.0, 300.0])
    assert late_arrivals(reached, ft, 1500.0).tolist() == [1, 3]   # 1500 s itself is not late; a failure is not
    assert late_arrivals(reached, ft, 4000.0).size == 0
    with pytest.raises(ScenarioError):
        late_arrivals(reached, ft[:3], 1500.0)
    for bad in (float("nan"), -1.0, True):
        with pytest.raises(ScenarioError):
            late_arrivals(reached, ft, bad)


def test_basin_numbers_name_the_example_2_pocket_and_the_climb_still_needed():
    import types

    from uavtraj.milp import basin_trap
    from uavtraj.milp.examples import example_2
    from uavtraj.reproduce.ch4_milp import _basin_data, _end_basins, _held, _trap_numbers

    sc = example_2()
    rects = threat_rects(sc, 1.1)
    # UAV1 and UAV2 end in the pocket, at phi = 100 and 120 km (pass 135: climbs 35 and 15 km); UAV3 at
    # (160, 100), phi = 10, in no basin
    ends = np.array([[72.5, 102.5], [60.0, 110.0], [160.0, 100.0]])
    P = np.stack([np.linspace(np.array(v.start[:2]), e, 3) for v, e in zip(sc.vehicles, ends)])
    res = types.SimpleNamespace(positions=P, reached=np.array([False, False, False]), t=np.array([0.0, 100.0, 200.0]))
    basins = _end_basins(sc, res, rects)
    trap = basin_trap(P, res.t, res.reached, sc.vehicles[0].goal[:2], rects, 3.0, ends=basins)
    assert list(trap.held) == _held(res, basins) == [0, 1]
    d = _trap_numbers(sc, trap, [v.name for v in sc.vehicles], 10.0)
    assert d["held"] == ["UAV1", "UAV2"] and d["climbs"] == pytest.approx([35.0, 15.0])
    assert d["floor"] == 97.5 and d["floor_point"] == [72.5, 100.0] and d["level"] == 135.0
    assert d["depth"] == 37.5 and d["depth_ratio"] == pytest.approx(12.5) and d["look_ahead"] == 3.0
    assert sorted(map(tuple, d["passes"])) == [(97.5, 37.5), (97.5, 162.5)] and d["through_seams"]
    assert d["start_phi"] == [250.0, 180.0, 240.0] and d["entry_times"] == [200.0, 200.0]
    assert d["uturn_s"] == pytest.approx(31.4159, abs=1e-4)    # pi * 100 m/s / 10 m/s^2
    json.dumps(d, allow_nan=False)                               # the cache stores it as JSON
    b = _basin_data(basins, _held(res, basins))
    assert b["basin_level"] == 135.0 and b["basin_mask"].shape == (len(b["basin_xs"]), len(b["basin_ys"]))


def test_basin_figure_shades_the_basin_and_marks_floor_and_passes():
    import types

    from uavtraj import reproduce
    from uavtraj.milp.examples import example_2
    from uavtraj.plotting.ch4 import fig_4_9_basin
    from uavtraj.reproduce.ch4_milp import _basin_data, _end_basins, _held

    sc = example_2()
    rects = threat_rects(sc, 1.1)
    P = np.stack([np.linspace(np.array(v.start[:2]), [72.5, 100.0], 3) for v in sc.vehicles])
    res_ = types.SimpleNamespace(positions=P, reached=np.zeros(3, bool), t=np.arange(3.0))
    ends = _end_basins(sc, res_, rects)
    data = {"positions": P, "active": np.ones((3, 2), bool), "goal": np.array([170.0, 100.0]), "box_scale": 1.1,
            "centres": np.array([t.position[:2] for t in sc.threats]), "ranges": np.array([t.range for t in sc.threats]),
            "d_col": 1.0, **_basin_data(ends, _held(res_, ends))}
    res = reproduce.Result("ex-4.11", "Example 2", [{}], data=data)
    fig, ax = res.figure("fig_4_9_basin")        # the registry's adapter reads the stored basin
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "floor, phi = 97.5 km" in labels and "pass, phi = 135.0 km" in labels
    passes = [ln for ln in ax.get_lines() if ln.get_label().startswith("pass")][0]
    assert sorted(zip(passes.get_xdata(), passes.get_ydata())) == [(97.5, 37.5), (97.5, 162.5)]
    assert len(ax.collections) >= 2          # the shaded basin and the dashed pass contour
    held = _held(res_, ends)
    basin = ends[max(held, key=lambda k: ends[k].depth)]
    fig, ax = fig_4_9_basin(P, data["active"], centres=data["centres"], ranges=data["ranges"], goal=data["goal"],
                            box_scale=1.1, basin=basin)   # the library's Basin itself
    assert "floor, phi = 97.5 km" in [t.get_text() for t in ax.get_legend().get_texts()]
    del data["basin_mask"]                   # no basin: a message instead of a map
    fig, ax = res.figure("fig_4_9_basin")
    assert "nothing holds them" in ax.texts[0].get_text()


def test_frozen_basin_of_the_dynamic_three_uav_case():
    import types

    from uavtraj.milp.examples import example_2
    from uavtraj.reproduce.ch4_milp import _frozen_basin

    # squares of half-width R: (100,100) -> [75,125]^2, (50,45) -> [25,75]x[20,70], (125,65) -> [100,150]x[40,90]:
    # floor phi = 95 at (75,100); out through the 5 km gap y in (70,75) and down to the corner (100,40):
    # phi = 70 + 60 = 130 (north: (100,160)); depth 35 km against 300 m/s x 25 s = 7.5 km
    P = np.array([[[10.0, 10.0], [170.0, 100.0]], [[10.0, 120.0], [75.0, 110.0]], [[10.0, 180.0], [170.0, 100.0]]])
    res = types.SimpleNamespace(positions=P, reached=np.array([True, False, True]), t=np.array([0.0, 25.0]),
                                vehicles=[0, 1, 2])
    cfg = RhcConfig.table_4_2(dt=5.0, horizon=5)
    f = _frozen_basin(example_2(), res, cfg)
    assert f["held"] == ["UAV2"] and f["dynamic_scale"] == 1.0
    assert f["floor"] == 95.0 and f["floor_point"] == [75.0, 100.0] and f["level"] == 130.0
    assert sorted(map(tuple, f["passes"])) == [(100.0, 40.0), (100.0, 160.0)]
    assert f["depth"] == 35.0 and f["look_ahead"] == 7.5 and f["horizon_s"] == 25.0
    assert f["depth_ratio"] == pytest.approx(35.0 / 7.5)
    res.positions = np.full(P.shape, [170.0, 100.0])             # every UAV at the goal: no basin
    assert _frozen_basin(example_2(), res, cfg) is None


def test_erratum_rests_on_uav1_alone_when_the_budgeted_fleet_left_the_basin():
    """The fleet in no basin, UAV1 alone (every step to its gap) held: still an erratum, from UAV1's basin."""
    import types

    from uavtraj.milp.examples import example_2
    from uavtraj.reproduce.ch4_milp import _alone_erratum

    sc = example_2()
    rects = threat_rects(sc, 1.1)
    t = np.array([0.0, 100.0, 200.0])
    alone = types.SimpleNamespace(positions=np.stack([np.linspace(sc.vehicles[0].start[:2], (72.5, 102.5), 3)]),
                                  reached=np.array([False]), t=t)
    trap, data, status, cause = _alone_erratum(sc, alone, rects, 3.0, True)
    assert status == "erratum" and "holds UAV1" in cause and "37.5 km deep" in cause and "all three arrive" in cause
    assert trap.held == (0,) and trap.climbs.tolist() == [35.0] and trap.basin.depth == pytest.approx(37.5)
    assert data["basin_level"] == pytest.approx(135.0)
    alone.positions = np.stack([np.linspace(sc.vehicles[0].start[:2], (160.0, 100.0), 3)])   # in no basin
    assert _alone_erratum(sc, alone, rects, 3.0, True) is None
    alone.positions = np.stack([np.linspace(sc.vehicles[0].start[:2], (72.5, 102.5), 3)])
    alone.reached = np.array([True])                                                          # arrived
    assert _alone_erratum(sc, alone, rects, 3.0, True) is None
