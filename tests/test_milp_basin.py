"""1-norm basins among boxes (uavtraj.milp.basin): hand-computed passes and a second method."""

from __future__ import annotations

import heapq

import numpy as np
import pytest

from uavtraj.errors import ScenarioError
from uavtraj.milp.basin import basin_trap, one_norm_basin, one_norm_distance
from uavtraj.milp.examples import example_2
from uavtraj.milp.fixed import threat_rects


def _example_2_boxes() -> tuple[np.ndarray, np.ndarray]:
    sc = example_2()
    return threat_rects(sc, 1.1), np.array(sc.vehicles[0].goal[:2])


def test_example_2_west_pocket_by_hand():
    # Boxes +10 % (4.10.3): (50,45) -> [22.5,77.5]x[17.5,72.5], (100,100) -> [72.5,127.5]^2,
    # (125,65) -> [97.5,152.5]x[37.5,92.5], goal (170,100).  The pocket's floor is the west face of
    # the (100,100) box at y = 100: phi = 97.5.  The way out: down the face to (72.5,72.5) (125), along
    # the seam y = 72.5 where the (50,45) and (100,100) boxes touch, down the channel 77.5 < x < 97.5
    # to the corner (97.5,37.5) of the (125,65) box: phi = 72.5 + 62.5 = 135 (north is the mirror).
    R, g = _example_2_boxes()
    b = one_norm_basin([60.0, 110.0], g, R)
    assert b.start_level == pytest.approx(120.0, abs=1e-9)
    assert b.floor == pytest.approx(97.5, abs=1e-9)
    assert b.floor_point.tolist() == pytest.approx([72.5, 100.0], abs=1e-9)
    assert b.level == pytest.approx(135.0, abs=1e-9)
    assert b.depth == pytest.approx(37.5, abs=1e-9)
    assert b.climb == pytest.approx(15.0, abs=1e-9)
    assert sorted(map(tuple, b.passes.tolist())) == [(97.5, 37.5), (97.5, 162.5)]
    assert b.mask[tuple(np.round((b.floor_point - [b.xs[0], b.ys[0]]) / 0.25).astype(int))]


def test_example_2_with_closed_boundaries_the_pass_is_round_the_west_corners():
    # No seams: round (22.5,17.5) or (22.5,182.5), phi = 147.5 + 82.5 = 230; the grid's free nodes
    # keep one spacing off the boundaries, which costs at most 2 * 0.25 km.
    R, g = _example_2_boxes()
    b = one_norm_basin([72.5, 100.0], g, R, closed=True)
    assert b.level == pytest.approx(230.0, abs=0.5 + 1e-9)
    assert b.floor == pytest.approx(97.5, abs=0.25 + 1e-9)


def _example_2_run(ends: np.ndarray, n: int = 5) -> tuple[np.ndarray, np.ndarray]:
    """Straight flights from Example 2's starts to ``ends`` [km], ``n`` samples 100 s apart."""
    sc = example_2()
    P = np.stack([np.linspace(np.array(v.start[:2]), e, n) for v, e in zip(sc.vehicles, ends)])
    return P, 100.0 * np.arange(n)


def test_basin_trap_of_the_example_2_pocket_and_the_climb_still_needed():
    # UAV1 ends at (72.5, 102.5), phi = 97.5 + 2.5 = 100, UAV2 at (60, 110), phi = 110 + 10 = 120: both in the
    # pocket (pass 135), climbs 35 and 15 km; UAV3 at (160, 100), phi = 10, in no basin.  Depth 37.5 km over a
    # 3 km look-ahead: 12.5.  Below the pass: UAV1 at its fourth sample, (56.875, 79.375), phi = 113.125 + 20.625
    # = 133.75 (t = 300 s); UAV2's phi falls linearly from 180 to 120 and is 135 (not below) at the fourth, so
    # t = 400 s.  With the seams closed the way out is round the west corners: 230 km (+ 0.5 on the grid).
    R, g = _example_2_boxes()
    P, t = _example_2_run(np.array([[72.5, 102.5], [60.0, 110.0], [160.0, 100.0]]))
    trap = basin_trap(P, t, [False, False, False], g, R, 3.0)
    assert trap.held == (0, 1)
    assert trap.climbs.tolist() == pytest.approx([35.0, 15.0], abs=1e-9)
    assert trap.basin.floor == pytest.approx(97.5) and trap.basin.level == pytest.approx(135.0)
    assert trap.basin.floor_point.tolist() == pytest.approx([72.5, 100.0])
    assert trap.basin.depth == pytest.approx(37.5) and trap.depth_ratio == pytest.approx(12.5)
    assert trap.entry_times.tolist() == [300.0, 400.0]
    assert trap.closed_level == pytest.approx(230.0, abs=0.5 + 1e-9) and trap.through_seams
    # an arrived UAV is not held, whatever its last position
    assert basin_trap(P, t, [True, False, False], g, R, 3.0).held == (1,)
    assert basin_trap(P, t, [True, True, True], g, R, 3.0) is None


def test_basin_trap_is_none_when_no_uav_ends_in_a_basin():
    R, g = _example_2_boxes()
    P, t = _example_2_run(np.array([[160.0, 100.0], [10.0, 120.0], [150.0, 150.0]]))
    assert basin_trap(P, t, [False, False, False], g, R, 3.0) is None


@pytest.mark.parametrize("kw,field", [({"look_ahead": 0.0}, "look_ahead"), ({"t": [0.0, 1.0]}, "t"),
                                      ({"positions": np.zeros((3, 5))}, "positions")])
def test_basin_trap_rejects_bad_input(kw, field):
    R, g = _example_2_boxes()
    P, t = _example_2_run(np.array([[72.5, 102.5], [60.0, 110.0], [160.0, 100.0]]))
    args = {"positions": P, "t": t, "reached": [False] * 3, "goal": g, "rects": R, "look_ahead": 3.0, **kw}
    with pytest.raises(ScenarioError) as e:
        basin_trap(**args)
    assert e.value.field == field


def test_one_norm_distance_is_the_printed_cost():
    # Example 2's starts (10, 10), (10, 120), (10, 180) and goal (170, 100): 160 + 90, 160 + 20, 160 + 80
    sc = example_2()
    phi = one_norm_distance([v.start[:2] for v in sc.vehicles], sc.vehicles[0].goal[:2])
    assert phi.tolist() == [250.0, 180.0, 240.0]


def test_a_point_above_the_pass_is_in_no_basin():
    # UAV2's start (10,120): phi = 160 + 20 = 180 > 135, the pass of the pocket it flies into.
    R, g = _example_2_boxes()
    b = one_norm_basin([10.0, 120.0], g, R)
    assert b.start_level == pytest.approx(180.0)
    assert b.climb == 0.0 and b.depth == 0.0


def test_a_seam_between_touching_boxes_is_passable_unless_closed():
    # Two boxes that touch along the segment y = 5, 0 <= x <= 10: a UAV west of them can follow
    # the seam, as the MILP's >= constraints allow; with closed boundaries it must go round.
    rects = [[0.0, 10.0, 0.0, 5.0], [0.0, 10.0, 5.0, 10.0]]
    open_ = one_norm_basin([-2.0, 5.0], [12.0, 5.0], rects, resolution=0.5)
    closed = one_norm_basin([-2.0, 5.0], [12.0, 5.0], rects, resolution=0.5, closed=True)
    assert open_.level == pytest.approx(14.0)   # straight along y = 5: phi only falls
    assert open_.climb == 0.0
    # round a corner: (0,0) is 12 + 5 = 17 from the goal; the closed grid keeps 0.5 km off the walls
    assert closed.level == pytest.approx(17.0 + 1.0, abs=1e-9)
    assert closed.floor == pytest.approx(12.0 + 0.5, abs=1e-9)


def test_an_enclosed_goal_has_no_pass():
    ring = [[0.0, 10.0, 0.0, 2.0], [0.0, 10.0, 8.0, 10.0], [0.0, 2.0, 0.0, 10.0], [8.0, 10.0, 0.0, 10.0]]
    b = one_norm_basin([-5.0, 5.0], [5.0, 5.0], ring, resolution=0.5, closed=True)
    assert b.level == float("inf")


def _bottleneck_by_dijkstra(free: np.ndarray, phi: np.ndarray, a: tuple, b: tuple) -> float:
    """Minimax phi over 4-connected free grid paths from a to b (a second method)."""
    best = np.full(phi.shape, np.inf)
    best[a] = phi[a]
    heap = [(phi[a], a)]
    while heap:
        c, (i, j) = heapq.heappop(heap)
        if (i, j) == b:
            return float(c)
        if c > best[i, j]:
            continue
        for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            k = (i + di, j + dj)
            if 0 <= k[0] < phi.shape[0] and 0 <= k[1] < phi.shape[1] and free[k]:
                v = max(c, phi[k])
                if v < best[k]:
                    best[k] = v
                    heapq.heappush(heap, (v, k))
    return float("inf")


@pytest.mark.parametrize("seed", range(6))
def test_the_pass_level_agrees_with_a_bottleneck_dijkstra(seed):
    rng = np.random.default_rng(seed)
    lo = rng.integers(0, 16, size=(6, 2))
    size = rng.integers(2, 7, size=(6, 2))
    rects = np.column_stack([lo[:, 0], lo[:, 0] + size[:, 0], lo[:, 1], lo[:, 1] + size[:, 1]]).astype(float)
    p, g = np.array([-1.0, 10.0]), np.array([23.0, 10.0])
    b = one_norm_basin(p, g, rects, resolution=1.0, margin=2.0)
    # the same grid, blocked strictly inside the boxes, searched by Dijkstra with max instead of +
    xs, ys = np.arange(-3.0, 26.0), np.arange(-2.0, 25.0)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    free = np.ones(X.shape, dtype=bool)
    for a, bb, c, d in rects:
        free &= ~((X > a) & (X < bb) & (Y > c) & (Y < d))
    phi = np.abs(X - g[0]) + np.abs(Y - g[1])
    ia = (int(p[0] - xs[0]), int(p[1] - ys[0]))
    ib = (int(g[0] - xs[0]), int(g[1] - ys[0]))
    assert free[ia] and free[ib]
    assert b.level == pytest.approx(_bottleneck_by_dijkstra(free, phi, ia, ib), abs=1e-9)


@pytest.mark.parametrize("kw", [{"resolution": 0.0}, {"resolution": -1.0}, {"resolution": float("nan")}])
def test_bad_resolution_is_rejected(kw):
    with pytest.raises(ScenarioError):
        one_norm_basin([0.0, 0.0], [1.0, 1.0], [], **kw)


def test_bad_points_are_rejected():
    with pytest.raises(ScenarioError):
        one_norm_basin([0.0, np.nan], [1.0, 1.0], [])
    with pytest.raises(ScenarioError):
        one_norm_basin([0.0, 0.0, 0.0], [1.0, 1.0], [])


def test_boxes_with_infinite_sides_are_rejected():
    with pytest.raises(ScenarioError):
        one_norm_basin([0.0, 0.0], [5.0, 5.0], [[1.0, np.inf, 1.0, 2.0]])
