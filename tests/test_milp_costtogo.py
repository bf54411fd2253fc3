"""Visibility-graph cost-to-go of the receding horizon (beyond the thesis; Bellingham et al. 2002)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uavtraj.errors import ScenarioError
from uavtraj.milp import RhcConfig, plan_receding
from uavtraj.milp.costtogo import aim_points, push_outside, rect_polygons
from uavtraj.scenario import Area, Scenario, Threat, Vehicle

BOX = np.array([[45.0, 55.0, 40.0, 60.0]])   # 10 x 20 km box; inflated by 0.5 km: [44.5, 55.5] x [39.5, 60.5]


def test_aim_point_is_the_first_corner_of_the_shortest_path_by_hand():
    # from (20, 52) to (80, 50): over the top (44.5, 60.5) -> (55.5, 60.5) or under (44.5, 39.5) -> (55.5, 39.5)
    top = math.hypot(24.5, 8.5) + 11.0 + math.hypot(24.5, 10.5)
    bottom = math.hypot(24.5, 12.5) + 11.0 + math.hypot(24.5, 10.5)
    assert top < bottom
    a = aim_points([[20.0, 52.0]], [[80.0, 50.0]], BOX, reach=3.0, margin=0.5)
    np.testing.assert_allclose(a.aim[0], [44.5, 60.5], atol=1e-12)
    assert a.cost_to_go[0] == pytest.approx(top, abs=1e-9)
    assert a.remaining[0] == pytest.approx(11.0 + math.hypot(24.5, 10.5), abs=1e-9)
    np.testing.assert_allclose(a.paths[0], [[20, 52], [44.5, 60.5], [55.5, 60.5], [80, 50]], atol=1e-12)


def test_aim_skips_corners_within_reach_and_takes_the_goal_when_visible():
    # 1.58 km from the first corner, within the 3 km reach: aim at the second one
    a = aim_points([[44.0, 59.0]], [[80.0, 50.0]], BOX, reach=3.0, margin=0.5)
    np.testing.assert_allclose(a.aim[0], [55.5, 60.5], atol=1e-12)
    assert a.remaining[0] == pytest.approx(math.hypot(24.5, 10.5), abs=1e-9)
    # with a reach of 1 km the first corner stays the aim
    a = aim_points([[44.0, 59.0]], [[80.0, 50.0]], BOX, reach=1.0, margin=0.5)
    np.testing.assert_allclose(a.aim[0], [44.5, 60.5], atol=1e-12)
    # a clear line of sight: the goal itself, nothing left
    a = aim_points([[20.0, 70.0]], [[80.0, 70.0]], BOX, reach=3.0, margin=0.5)
    np.testing.assert_allclose(a.aim[0], [80.0, 70.0])
    assert a.remaining[0] == 0.0 and a.cost_to_go[0] == pytest.approx(60.0)


def test_a_vehicle_on_a_soft_wall_is_pushed_out_of_the_inflation():
    # 0.2 km inside the inflated top side (on the MILP box's wall): moved to y = 60.5, path continues east
    assert push_outside([50.0, 60.3], BOX + [-0.5, 0.5, -0.5, 0.5]).tolist() == [50.0, 60.5]
    a = aim_points([[50.0, 60.3]], [[80.0, 50.0]], BOX, reach=3.0, margin=0.5)
    np.testing.assert_allclose(a.aim[0], [55.5, 60.5], atol=1e-12)
    assert a.cost_to_go[0] == pytest.approx(0.2 + 5.5 + math.hypot(24.5, 10.5), abs=1e-9)
    P = rect_polygons(BOX, 0.5)[0]
    np.testing.assert_allclose(P, [[44.5, 39.5], [55.5, 39.5], [55.5, 60.5], [44.5, 60.5]])
    with pytest.raises(ScenarioError):
        aim_points([[0.0, 0.0]], [[1.0, 1.0], [2.0, 2.0]], BOX, reach=1.0)


def _wall():
    """Three overlapping 3 km radars across the straight line: a 18.6 km wall of soft boxes (+10 %)."""
    ths = tuple(Threat((20.0, y, 0.0), 3.0) for y in (14.0, 20.0, 26.0))
    uav = Vehicle((5.0, 20.0, 0.0), (35.0, 20.0, 0.0), speed=100.0, heading=0.0, v_min=50.0, v_max=150.0, a_max=10.0)
    return Scenario(Area(0, 40, 0, 40), ths, (uav,))


WALL = dict(horizon=8, dt=2.0, time_limit=5.0, n_speed=12, n_accel=12, max_time=600.0, stall_time=30.0,
            min_speed=False)


def test_printed_cost_jams_at_the_wall_and_the_cost_to_go_goes_round():
    sc = _wall()
    jam = plan_receding(sc, RhcConfig(**WALL), progress=False)
    assert not jam.reached[0] and jam.stalled[0]
    # stopped at the west wall of the middle box (x = 20 - 3.3 km), on the line y = 20 km
    np.testing.assert_allclose(jam.positions[0, -1], [16.7, 20.0], atol=0.05)
    np.testing.assert_allclose(jam.aims[0, 0], [35.0, 20.0])              # the printed cost aims at the goal
    res = plan_receding(sc, RhcConfig(**WALL, cost_to_go="visibility"), progress=False)
    assert res.reached[0] and res.status == "reached"
    # never inside a box (half-width 3.3 km) and about as long as the graph's shortest path round the wall:
    # (5, 20) -> (16.2, 10.2) -> (23.8, 10.2) -> (35, 20), by hand 2 * hypot(11.2, 9.8) + 7.6 km
    P = res.positions[0]
    for y in (14.0, 20.0, 26.0):
        inside = (np.abs(P[:, 0] - 20.0) < 3.3 - 1e-3) & (np.abs(P[:, 1] - y) < 3.3 - 1e-3)
        assert not inside.any()
    shortest = 2 * math.hypot(11.2, 9.8) + 7.6
    assert res.path_length()[0] == pytest.approx(shortest, rel=0.03)
    # arrival at about v_max along that path: within 10 % of shortest / v_max
    assert res.flight_time[0] == pytest.approx(1000.0 * shortest / 150.0, rel=0.10)
    first = res.aims[0, 0]
    assert first[1] < 12.0 or first[1] > 28.0                              # a corner of the wall, not the goal


def test_cost_to_go_option_is_validated():
    with pytest.raises(ScenarioError):
        RhcConfig(cost_to_go="euclid")
    with pytest.raises(ScenarioError):
        RhcConfig(cost_to_go="visibility", ctg_margin=-1.0)
    assert RhcConfig().cost_to_go == "none" and RhcConfig.table_4_1().cost_to_go == "none"


def test_without_boxes_the_aim_is_the_goal():
    a = aim_points([[0.0, 0.0], [5.0, 5.0]], [[10.0, 0.0], [10.0, 0.0]], np.zeros((0, 4)), reach=1.0)
    np.testing.assert_allclose(a.aim, [[10.0, 0.0], [10.0, 0.0]])
    np.testing.assert_allclose(a.cost_to_go, [10.0, math.hypot(5.0, 5.0)])


def test_with_dynamic_boxes_the_aim_is_outside_every_orientation_of_the_box():
    # a dynamic box (half-width R, turned to the line of sight) lies inside the circle of radius sqrt(2) R, whatever
    # the line of sight; the graph uses the axis-aligned square of half-width sqrt(2) R plus the margin, so its
    # corners are at least sqrt(2) R + margin from the radar along each axis: outside every orientation
    from uavtraj.milp import RecedingHorizonPlanner

    R = 3.0
    sc = Scenario(Area(0, 40, 0, 40), (Threat((20.0, 20.0, 0.0), R),),
                  (Vehicle((5.0, 20.5, 0.0), (35.0, 20.0, 0.0), speed=100.0, heading=0.0, v_min=50.0, v_max=150.0,
                           a_max=10.0),))
    pl = RecedingHorizonPlanner(sc, RhcConfig(horizon=4, dt=2.0, boundaries="dynamic", cost_to_go="visibility",
                                              ctg_margin=0.5))
    aim, _ = pl.aim()
    a = aim[0] / 1000.0
    # by hand: the nearer corner of [20 - 4.743, 20 + 4.743]^2 seen from (5, 20.5) is the upper west one
    h = math.sqrt(2.0) * R + 0.5
    np.testing.assert_allclose(a, [20.0 - h, 20.0 + h], atol=1e-9)
    assert math.hypot(*(a - 20.0)) > math.sqrt(2.0) * R
