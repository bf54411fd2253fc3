"""Constraint families of the cooperative layer (thesis 7.4) and the switched disjunction of eqs. 7.4.9-7.4.10."""

from __future__ import annotations

import numpy as np
import pytest

from uavtraj.coop.loiter import loiter_points, speed_bound
from uavtraj.milp import constraints as C
from uavtraj.milp._highs import solve
from uavtraj.milp.model import Disjunction, MilpBuilder, polygon_directions


def _layout(s0, N=4, dt=5.0, v=0.3, a=0.01, n=16, area=None):
    """One vehicle in km, km/s, km/s^2 inside the coarse boxes, with its polygons."""
    b = MilpBuilder()
    vb, ab = speed_bound(v, n), speed_bound(a, n)
    lo, hi = C.coarse_reach_bounds(np.atleast_2d(s0), N, dt, [vb], [ab], area=area)
    lay = C.point_mass(b, np.atleast_2d(s0), N, dt, lo, hi, [a], n, u_bound=np.full((1, 2), ab))
    C.speed_limit(b, lay, [v], n)
    C.accel_limit(b, lay, [a], n)
    return b, lay


@pytest.mark.parametrize("seed", range(5))
def test_coarse_bounds_contain_every_feasible_trajectory_and_the_tighter_ones(seed):
    rng = np.random.default_rng(seed)
    N, dt, v, a, n = 6, 5.0, 0.3, 0.01, 16
    s0 = np.array([[rng.uniform(-5, 5), rng.uniform(-5, 5), *rng.uniform(-0.2, 0.2, 2)]])
    vb, ab = speed_bound(v, n), speed_bound(a, n)
    lo, hi = C.coarse_reach_bounds(s0, N, dt, [vb], [ab])
    Cv, Ca = polygon_directions(n), polygon_directions(n)
    for _ in range(50):      # random inputs inside the acceleration polygon, kept inside the speed polygon
        s = s0[0].copy()
        for i in range(1, N + 1):
            u = rng.uniform(-a, a, 2)
            u *= min(1.0, a / max(np.max(Ca @ u), 1e-12))
            nv = s[2:] + dt * u
            if np.max(Cv @ nv) > v:
                nv *= v / np.max(Cv @ nv)
                u = (nv - s[2:]) / dt
            s = np.concatenate([s[:2] + dt * s[2:] + 0.5 * dt**2 * u, nv])
            assert np.all(s >= lo[0, i] - 1e-12) and np.all(s <= hi[0, i] + 1e-12)
    # reach_bounds (trapezoidal positions, polygon extents) lies inside the coarse boxes
    rlo, rhi = C.reach_bounds(s0, N, dt, np.array([v]), np.array([a]), n_speed=n, n_accel=n)
    assert np.all(rlo >= lo - 1e-12) and np.all(rhi <= hi + 1e-12)


def test_coarse_bounds_keep_an_area_that_misses_the_start_consistent():
    s0 = np.array([[-2.0, 1.0, 0.2, 0.0]])
    lo, hi = C.coarse_reach_bounds(s0, 3, 5.0, [0.3], [0.01], area=(0.0, 10.0, 0.0, 10.0))
    assert np.all(lo <= hi)
    np.testing.assert_array_equal(lo[0, 0], s0[0])
    assert lo[0, 1, 0] == -2.0 and hi[0, 3, 1] == 5.5           # x extended to the start; y within 3 dt v


def test_heading_speed_keeps_the_projection_above_v_min():
    b, lay = _layout([0.0, 0.0, 0.2, 0.0])
    h = np.tile([np.cos(0.3), np.sin(0.3)], (1, lay.N, 1))
    C.heading_speed(b, lay, h, [0.15])
    b.cost[lay.vel()[0, :, 0]] = 1.0                             # slow down in x as much as allowed
    out = solve(b.build())
    assert out.status == "optimal"
    V = out.x[lay.vel()[0]]
    assert np.all(V @ h[0, 0] >= 0.15 - 1e-9)
    assert np.isclose(V[-1] @ h[0, 0], 0.15, atol=1e-7)           # the row binds once the brake allows


@pytest.mark.parametrize("n_sides", [8, 16])
def test_polygon_distance_is_the_inscribed_gauge_within_cos_pi_over_n(n_sides):
    rng = np.random.default_rng(n_sides)
    b = MilpBuilder()
    P = rng.uniform(-20, 20, (3, 2))
    s = b.add_vars((1, 4, 4), lb=0.0, ub=0.0)
    b.lb[s[0, 1:, :2]] = P
    b.ub[s[0, 1:, :2]] = P
    lay = C.Layout(s=s, u=b.add_vars((1, 3, 2), lb=0.0, ub=0.0), dt=1.0)
    target = np.array([[3.0, -1.0]])
    w = np.array([1.0, 1.0, 2.0])
    e = C.polygon_distance_cost(b, lay, target, n_sides, w)
    out = solve(b.build())
    d = np.linalg.norm(P - target, axis=1)
    E = out.x[e[0]]
    np.testing.assert_allclose(E, np.max((P - target) @ polygon_directions(n_sides).T, axis=1), atol=1e-7)
    assert np.all(E <= d + 1e-9) and np.all(E >= d * np.cos(np.pi / n_sides) - 1e-9)
    assert out.objective == pytest.approx(w @ E)


def test_input_one_norm_prices_the_absolute_inputs():
    b, lay = _layout([0.0, 0.0, 0.2, 0.0])
    v = C.input_one_norm(b, lay, [2.0, 3.0])
    b.lb[lay.s[0, -1, 2]] = b.ub[lay.s[0, -1, 2]] = 0.2 - 4 * 5.0 * 0.005   # brake 0.005 km/s^2 on average
    b.lb[lay.s[0, -1, 3]] = b.ub[lay.s[0, -1, 3]] = 0.03
    out = solve(b.build())
    U = out.x[lay.u[0]]
    np.testing.assert_allclose(out.x[v[0]], np.abs(U), atol=1e-9)
    assert out.objective == pytest.approx(2.0 * 4 * 5.0 * 0.005 / 5.0 + 3.0 * 0.03 / 5.0)


@pytest.mark.parametrize("seed", range(4))
def test_loiter_rows_are_the_circle_points_of_7_4_5_to_7_4_8(seed):
    rng = np.random.default_rng(seed)
    b, lay = _layout([0.0, 0.0, 0.2, 0.0])
    c, NP = 30.0, 12
    rects = np.array([[5.0, 9.0, -3.0, 2.0], [-8.0, -1.0, 4.0, 7.0]])
    right, left = C.loiter_boxes(lay, rects, c, NP)
    assert right.shape == left.shape == (2 * (NP - 1), 4)
    z = np.zeros(b.n)
    zT = np.array([rng.uniform(-5, 5), rng.uniform(-5, 5), *rng.uniform(-0.3, 0.3, 2)])
    z[lay.s[0, -1]] = zT
    th = 2 * np.pi * np.arange(1, NP) / NP
    for d, side in ((right, "right"), (left, "left")):
        pts = loiter_points(zT[:2], zT[2:], c, th, side)             # (NP-1, 2)
        lin = np.sum(d.vals * z[d.cols], axis=-1)                   # rows x, -x, y, -y of each sample
        np.testing.assert_allclose(lin[:, 0], np.tile(pts[:, 0], 2), atol=1e-12)
        np.testing.assert_allclose(lin[:, 3], -np.tile(pts[:, 1], 2), atol=1e-12)
        np.testing.assert_array_equal(d.rhs[:NP - 1], np.tile(rects[0] * [1, -1, 1, -1], (NP - 1, 1)))


def _switch_pair(rhs0, rhs1):
    b = MilpBuilder()
    x = b.add_vars(2, lb=0.0, ub=10.0, cost=[1.0, 1.0])
    cols = np.array([[[x[0]], [x[1]]]])
    d0 = Disjunction("s", cols, -np.ones((1, 2, 1)), np.array([rhs0]))      # x0 >= r or x1 >= r
    d1 = Disjunction("s", cols, -np.ones((1, 2, 1)), np.array([rhs1]))
    return b, x, d0, d1


def test_switched_disjunction_takes_the_cheaper_configuration_and_its_big_m():
    b, x, d0, d1 = _switch_pair([-6.0, -7.0], [-2.0, -9.0])     # config 0: x0 >= 6 or x1 >= 7; config 1: x0 >= 2 ...
    built = b.add_switched_disjunction(d0, d1)
    np.testing.assert_allclose(built.bigm, [[6.0, 9.0]])        # max of the two ranges -x + r over [0, 10]
    assert b.n_integer == 3 and built.switch >= 0
    out = solve(b.build())
    assert out.status == "optimal" and out.objective == pytest.approx(2.0)
    assert out.x[built.switch] > 0.5                             # configuration 1
    # forcing configuration 0 gives its own optimum
    b.ub[built.switch] = 0.0
    out = solve(b.build())
    assert out.objective == pytest.approx(6.0)


def test_switched_disjunction_drops_groups_that_always_hold_in_both_configurations():
    b, x, d0, d1 = _switch_pair([-6.0, 0.0], [-2.0, 0.0])       # x1 >= 0 always holds in both
    built = b.add_switched_disjunction(d0, d1)
    assert built.groups.size == 0 and built.switch == -1 and b.n == 2
    b, x, d0, d1 = _switch_pair([-6.0, 0.0], [0.0, -3.0])       # a different row in each: the group is kept
    assert b.add_switched_disjunction(d0, d1).groups.size == 1
    with pytest.raises(ValueError):
        b.add_switched_disjunction(d0, Disjunction("s", d0.cols[:, ::-1], d0.vals, d0.rhs))


def test_never_satisfied_and_caller_soft_columns():
    b = MilpBuilder()
    x = b.add_vars(1, lb=0.0, ub=1.0)
    d = Disjunction("t", x.reshape(1, 1, 1).repeat(2, 1), np.ones((1, 2, 1)), np.array([[-1.0, -0.5]]))
    assert d.never_satisfied(b.lb, b.ub).tolist() == [True]
    soft = Disjunction("t", x.reshape(1, 1, 1), np.ones((1, 1, 1)), np.array([[-1.0]]), m_slot=np.array([0]),
                       m_coef=np.array([[-2.0]]), m_cost=np.array([[5.0]]))
    assert soft.never_satisfied(b.lb, b.ub).tolist() == [False]   # m = 1 moves the wall by 2
    m = b.add_vars((1, 1), lb=0.0, ub=1.0, cost=5.0)
    built = b.add_disjunction(soft, m_cols=m)
    assert built.m.tolist() == m.tolist() and b.n == 3 and b.n_integer == 1
    out = solve(b.build())
    assert out.objective == pytest.approx(2.5)                   # x = 0 needs m = 1/2
