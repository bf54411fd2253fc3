"""MILP building blocks: sparse assembly, disjunctions with geometric big-M, reachable sets."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uavtraj.milp import SolverOptions, TrajectoryProblem, solve
from uavtraj.milp import constraints as C
from uavtraj.milp.model import Disjunction, MilpBuilder, polygon_component_max, polygon_directions


def test_builder_assembles_the_rows_it_was_given():
    b = MilpBuilder()
    x = b.add_vars(3, lb=-1.0, ub=[1.0, 2.0, 3.0], cost=[1.0, 0.0, -1.0])
    b.add_rows([[x[0], x[1]], [x[1], x[2]]], [[1.0, 2.0], [3.0, -4.0]], lo=[-np.inf, 0.0], hi=[5.0, 7.0])
    b.add_rows(x[None, :], 1.0, lo=1.0, hi=1.0)
    m = b.build()
    np.testing.assert_array_equal(m.A.toarray(), [[1, 2, 0], [0, 3, -4], [1, 1, 1]])
    np.testing.assert_array_equal(m.ru, [5, 7, 1])
    np.testing.assert_array_equal(m.ub, [1, 2, 3])
    assert m.n_integer == 0 and m.n_vars == 3 and m.n_rows == 3


def test_tight_big_m_is_the_range_of_the_row_over_the_bounds():
    b = MilpBuilder()
    x = b.add_vars(2, lb=[0.0, -3.0], ub=[10.0, 4.0])
    # x0 <= 2  or  -x1 <= -1 (x1 >= 1)  or  x0 <= 20 (always holds: the group is dropped)
    d1 = Disjunction("t", cols=np.array([[[x[0]], [x[1]]]]), vals=np.array([[[1.0], [-1.0]]]), rhs=np.array([[2.0, -1.0]]))
    built = b.add_disjunction(d1)
    np.testing.assert_allclose(built.bigm, [[10.0 - 2.0, 3.0 - (-1.0)]])
    d2 = Disjunction("t", cols=np.array([[[x[0]], [x[0]]]]), vals=np.array([[[1.0], [1.0]]]), rhs=np.array([[2.0, 20.0]]))
    assert b.add_disjunction(d2).groups.size == 0
    # an alternative that can never hold gets its binary fixed at 1
    d3 = Disjunction("t", cols=np.array([[[x[0]], [x[1]]]]), vals=np.array([[[1.0], [1.0]]]), rhs=np.array([[-1.0, 0.0]]))
    bd = b.add_disjunction(d3)
    assert b.lb[bd.b[0, 0]] == 1.0 and b.lb[bd.b[0, 1]] == 0.0


def test_disjunction_solved_by_highs_picks_the_cheaper_side():
    # min x0 + x1 with x in [0, 10]^2: x0 >= 8 or x1 >= 3  -> optimum 3
    b = MilpBuilder()
    x = b.add_vars(2, lb=0.0, ub=10.0, cost=1.0)
    b.add_disjunction(Disjunction("t", cols=x.reshape(1, 2, 1), vals=-np.ones((1, 2, 1)), rhs=np.array([[-8.0, -3.0]])))
    out = solve(b.build())
    assert out.status == "optimal" and out.objective == pytest.approx(3.0)


def test_reward_variables_enter_the_objective_at_their_best_value_when_deferred():
    b = MilpBuilder()
    x = b.add_vars(1, lb=0.0, ub=1.0)
    d = Disjunction("r", cols=x.reshape(1, 1, 1), vals=np.ones((1, 1, 1)), rhs=np.array([[0.5]]),
                    m_slot=np.array([0]), m_coef=np.array([[1.0]]), m_cost=np.array([[-2.0]]))
    b.add_disjunction(d, groups=np.zeros(1, dtype=bool))
    assert b.offset == pytest.approx(-2.0)


def test_polygon_component_max_closed_form():
    # 20 faces: a face normal on each axis -> the bounding box is the circle's
    np.testing.assert_allclose(polygon_component_max(300.0, 20), [300.0, 300.0])
    # 30 faces: normal on x (m = 30) but a vertex on y
    np.testing.assert_allclose(polygon_component_max(300.0, 30), [300.0, 300.0 / np.cos(np.pi / 30)])
    C_ = polygon_directions(8)
    np.testing.assert_allclose(np.linalg.norm(C_, axis=1), 1.0)


def _random_trajectory(rng, s0, N, dt, vmax, amax, n_speed, n_accel, extreme):
    S = np.zeros((N + 1, 4))
    S[0] = s0
    Cv, Ca = polygon_directions(n_speed), polygon_directions(n_accel)
    for i in range(N):
        for _ in range(200):
            ang = rng.uniform(0, 2 * np.pi)
            r = amax / np.cos(np.pi / n_accel) * (1.0 if extreme else np.sqrt(rng.uniform()))
            u = r * np.array([np.cos(ang), np.sin(ang)])
            u = u / max(1.0, np.max(Ca @ u) / amax)
            v = S[i, 2:] + dt * u
            if np.max(Cv @ v) <= vmax + 1e-9:
                break
        else:
            u, v = np.zeros(2), S[i, 2:]
        S[i + 1, :2] = S[i, :2] + dt * S[i, 2:] + 0.5 * dt * dt * u
        S[i + 1, 2:] = v
    return S


@settings(max_examples=40)
@given(st.integers(0, 10_000), st.floats(0.5, 3.0), st.sampled_from([6, 12, 20]), st.booleans())
def test_reach_bounds_and_ranges_contain_every_feasible_trajectory(seed, dt, n_sides, extreme):
    """Brute force: random dynamically feasible trajectories never leave the computed reachable sets."""
    rng = np.random.default_rng(seed)
    N, vmax, amax = 6, 300.0, 10.0
    s0 = np.array([rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3), *rng.uniform(-150, 150, 2)])
    lb, ub = C.reach_bounds(s0[None], N, dt, np.array([vmax]), np.array([amax]), n_speed=n_sides, n_accel=n_sides)
    pb = TrajectoryProblem(s0[None], np.zeros((1, 4)), N, dt, vmax, amax, v_min=50.0, n_speed=n_sides,
                           n_accel=n_sides)
    a = rng.normal(size=2)
    a /= np.linalg.norm(a)
    pb.add(C.dynamic_boxes(pb.layout, np.array([[500.0, -200.0]]), np.array([300.0]), a[None], np.ones(1), np.ones(1)))
    for _ in range(20):
        S = _random_trajectory(rng, s0, N, dt, vmax, amax, n_sides, n_sides, extreme)
        assert np.all(S >= lb[0] - 1e-6) and np.all(S <= ub[0] + 1e-6)
        x = pb.evaluate(S[None])
        for d in pb.disjunctions:
            val = np.sum(d.vals * x[d.cols], axis=-1)
            lo, hi = d.reach
            assert np.all(val <= hi + 1e-6) and np.all(val >= lo - 1e-6)


def test_reach_ranges_are_tighter_than_component_bounds_at_an_angle():
    s0 = np.array([[0.0, 0.0, 100.0, 0.0]])
    pb = TrajectoryProblem(s0, np.zeros((1, 4)), 5, 1.0, 300.0, 10.0, v_min=100.0, n_speed=20, n_accel=20)
    d = pb.disjunctions[0]                       # minimum speed: rows -c.v <= -100
    lo_box, hi_box = d.row_range(pb.base.lb, pb.base.ub)
    lo_box_only = Disjunction(d.family, d.cols, d.vals, d.rhs).row_range(pb.base.lb, pb.base.ub)
    assert np.all(hi_box <= lo_box_only[1] + 1e-9) and np.any(hi_box < lo_box_only[1] - 1.0)


def test_solver_outcome_statuses():
    b = MilpBuilder()
    x = b.add_vars(1, lb=0.0, ub=1.0, integer=True)
    b.add_rows(x[None, :], 1.0, lo=2.0)
    assert solve(b.build()).status == "infeasible"
    with pytest.raises(Exception, match="time_limit"):
        SolverOptions(time_limit=0.0)
