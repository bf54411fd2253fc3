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


def test_close_approach_is_reported_only_inside_the_collision_distance():
    import types

    from uavtraj.reproduce.ch4_milp import _close_approach

    t = np.arange(5.0)
    a = np.column_stack([t, np.zeros(5)])
    for gap, expect in ((0.6, "0.60 km"), (1.2, None)):
        b = np.column_stack([t[::-1], np.full(5, gap)])          # head-on, gap km apart at the crossing
        res = types.SimpleNamespace(positions=np.stack([a, b]), active=np.ones((2, 5), bool), t=t,
                                    step_status=np.array(["optimal", "rescue", "rescue", "optimal"], dtype=object),
                                    config=RhcConfig(horizon=5, dt=1.0))
        out = _close_approach(res, 1.0)
        if expect is None:
            assert out is None
        else:   # closest at t = 2 (x = 2 for both), reached by steps 0 and 1, of which step 1 was a rescue
            assert expect in out and "t = 2 s" in out and "1 of the 20 steps" in out


def test_basin_note_names_the_example_2_pocket_and_the_climb_still_needed():
    import types

    from uavtraj.milp.examples import example_2
    from uavtraj.reproduce.ch4_milp import _basin_data, _basin_note, _end_basins, _held

    sc = example_2()
    rects = threat_rects(sc, 1.1)
    # UAV1 and UAV2 end in the pocket, at phi = 100 and 120 km (pass 135: climbs 35 and 15 km); UAV3 at
    # (160, 100), phi = 10, in no basin
    ends = np.array([[72.5, 102.5], [60.0, 110.0], [160.0, 100.0]])
    n = 3
    P = np.stack([np.linspace(np.array(v.start[:2]), e, n) for v, e in zip(sc.vehicles, ends)])
    res = types.SimpleNamespace(positions=P, reached=np.array([False, False, False]), t=np.array([0.0, 100.0, 200.0]))
    basins = _end_basins(sc, res, rects)
    held = _held(res, basins)
    assert held == [0, 1]
    note = _basin_note(sc, res, basins, held, rects, 3.0, 10.0)
    assert "floor is phi = 97.5 km at (72.5, 100.0)" in note
    assert "phi = 135.0 km" in note and "a depth of 37.5 km, 12.5 times the 3 km" in note
    assert "UAV1 35.0 km, UAV2 15.0 km" in note and "UAV3" not in note.split("needed is")[1].split(".")[0]
    assert "U-turn at the minimum speed takes 31 s" in note    # pi * 100 m/s / 10 m/s^2
    d = _basin_data(basins, held)
    assert d["basin_level"] == 135.0 and d["basin_mask"].shape == (len(d["basin_xs"]), len(d["basin_ys"]))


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


def test_frozen_basin_note_for_the_dynamic_three_uav_case():
    import types

    from uavtraj.milp.examples import example_2
    from uavtraj.reproduce.ch4_milp import _frozen_basin_note

    # squares of half-width R: (100,100) -> [75,125]^2, (50,45) -> [25,75]x[20,70], (125,65) -> [100,150]x[40,90]:
    # floor phi = 95 at (75,100); out through the 5 km gap y in (70,75) and down to the corner (100,40):
    # phi = 70 + 60 = 130 (north: (100,160)); depth 35 km against 300 m/s x 25 s = 7.5 km
    P = np.array([[[10.0, 10.0], [170.0, 100.0]], [[10.0, 120.0], [75.0, 110.0]], [[10.0, 180.0], [170.0, 100.0]]])
    res = types.SimpleNamespace(positions=P, reached=np.array([True, False, True]))
    note = _frozen_basin_note(example_2(), res, RhcConfig.table_4_2(dt=5.0, horizon=5))
    assert "half-width R;" in note and "floor phi = 95.0 km at (75.0, 100.0)" in note
    assert "phi = 130.0 km at (100.0, 40.0) and (100.0, 160.0) km" in note
    assert "a depth of 35.0 km, 4.7 times the 7.5 km a 25 s plan" in note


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
    fleet = types.SimpleNamespace(counts=lambda: {"optimal": 5, "node_limit": 7, "time_limit": 0, "rescue": 0},
                                  steps=[None] * 12)
    notes, data, status, cause = _alone_erratum(sc, fleet, alone, rects, 3.0, 10.0, True)
    assert status == "erratum" and "holds UAV1" in cause and "37.5 km deep" in cause and "all three arrive" in cause
    assert "7 of 12" in notes[0] and "holds UAV1 alone" in notes[1] and data["basin_level"] == pytest.approx(135.0)
    alone.positions = np.stack([np.linspace(sc.vehicles[0].start[:2], (160.0, 100.0), 3)])   # in no basin
    assert _alone_erratum(sc, fleet, alone, rects, 3.0, 10.0, True) is None
