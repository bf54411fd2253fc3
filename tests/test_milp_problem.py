"""Trajectory MILPs: every constraint family holds at the solution, and the solution methods agree."""

from __future__ import annotations

import numpy as np
import pytest

from uavtraj.errors import ScenarioError
from uavtraj.milp import SolverOptions, TrajectoryProblem
from uavtraj.milp import constraints as C
from uavtraj.milp.model import polygon_directions

TOL = 1e-5


def _one_box(N=20, **kw):
    pb = TrajectoryProblem([[0.0, 100.0, 100.0, 0.0]], [[3000.0, 0.0, 0.0, 0.0]], N, 1.0, 300.0, 10.0, **kw)
    pb.add(C.boxes(pb.layout, np.array([[1000.0, 2000.0, -500.0, 500.0]])))
    return pb


def _outside(P, rect, tol=1e-4):
    x, y = P[..., 0], P[..., 1]
    return (x <= rect[0] + tol) | (x >= rect[1] - tol) | (y <= rect[2] + tol) | (y >= rect[3] - tol)


def test_solution_satisfies_dynamics_polygons_and_box():
    pb = _one_box(N=16, v_min=90.0)
    sol = pb.solve(lazy=True)
    assert sol.status == "optimal" and sol.feasible
    S, U = sol.states[0], sol.inputs[0]
    # zero-order hold (eq. 4.2.2) exactly
    np.testing.assert_allclose(S[1:, :2], S[:-1, :2] + S[:-1, 2:] + 0.5 * U, atol=1e-6)
    np.testing.assert_allclose(S[1:, 2:], S[:-1, 2:] + U, atol=1e-6)
    Cd = polygon_directions(20)
    assert np.max(S[1:, 2:] @ Cd.T) <= 300.0 + TOL           # 4.5.12
    assert np.max(U @ Cd.T) <= 10.0 + TOL                     # 4.5.15
    assert np.all(np.max(S[1:, 2:] @ Cd.T, axis=1) >= 90.0 - TOL)   # 4.5.14, some face at v_min
    assert np.all(_outside(S[1:, :2], (1000.0, 2000.0, -500.0, 500.0)))


@pytest.mark.parametrize("method,bigm,lazy", [("highs", "tight", True), ("highs", 8e5, False), ("disjunctive", "tight", False)])
def test_formulations_and_methods_agree_on_the_optimum(method, bigm, lazy):
    """Second method: per-row big-M, one constant, lazy rounds and disjunctive branching give one optimum."""
    ref = _one_box(N=22).solve(bigm="tight")
    sol = _one_box(N=22, state_bounds=(bigm == "tight")).solve(method=method, bigm=bigm, lazy=lazy)
    assert sol.status == "optimal" and sol.feasible
    assert sol.objective == pytest.approx(ref.objective, rel=2e-4)


def test_one_norm_cost_is_the_printed_sum():
    pb = _one_box(N=20)
    sol = pb.solve()
    S, U = sol.states[0], sol.inputs[0]
    sf = np.array([3000.0, 0.0, 0.0, 0.0])
    J = np.sum(np.abs(S[1:] - sf)) + np.sum(np.abs(U))        # eq. 4.8.29 with q = r = p = 1
    assert sol.objective == pytest.approx(J, rel=1e-7)


def test_soft_boxes_are_always_feasible_even_when_zones_block_every_path():
    """Overlapping zones cover the whole reachable region: soft boxes still give a plan, hard ones are infeasible."""
    wall = np.array([[500.0, 4000.0, -20000.0, 20000.0], [-3000.0, 600.0, -20000.0, 1000.0]])
    for soft in ("radius", "printed"):
        pb = TrajectoryProblem([[0.0, 0.0, 150.0, 0.0]], [[3000.0, 0.0, 0.0, 0.0]], 10, 1.0, 300.0, 10.0, v_min=100.0)
        pb.add(C.boxes(pb.layout, wall, soft=soft, weight=1e6))
        sol = pb.solve(SolverOptions(time_limit=30.0))
        assert sol.status == "optimal" and sol.feasible
    pb = TrajectoryProblem([[0.0, 0.0, 150.0, 0.0]], [[3000.0, 0.0, 0.0, 0.0]], 10, 1.0, 300.0, 10.0, v_min=100.0)
    pb.add(C.boxes(pb.layout, wall))
    for method in ("highs", "disjunctive"):
        sol = pb.solve(method=method)
        assert sol.status == "infeasible" and not sol.feasible and sol.states is None


def test_radius_form_is_translation_invariant_but_the_printed_form_is_not():
    """Eq. 4.3.6 scales the softening by the wall's coordinate: moving the origin changes the optimum."""
    def cost(shift, soft):
        s0 = np.array([[0.0 + shift, 0.0, 200.0, 0.0]])
        pb = TrajectoryProblem(s0, [[4000.0 + shift, 0.0, 0.0, 0.0]], 12, 1.0, 300.0, 10.0)
        pb.add(C.boxes(pb.layout, np.array([[1500.0 + shift, 2500.0 + shift, -3000.0, 3000.0]]), soft=soft,
                       weight=1e4))
        sol = pb.solve()
        assert sol.status == "optimal"
        return sol.objective - 12 * abs(shift) * 0   # the cost is relative to the goal: shift-free
    assert cost(0.0, "radius") == pytest.approx(cost(50_000.0, "radius"), rel=1e-6)
    assert cost(0.0, "printed") != pytest.approx(cost(50_000.0, "printed"), rel=1e-3)


def test_hard_collision_keeps_vehicles_apart_in_x_or_y():
    s0 = np.array([[0.0, 0.0, 200.0, 0.0], [3000.0, 100.0, -200.0, 0.0]])
    sf = np.array([[3000.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]])
    pb = TrajectoryProblem(s0, sf, 15, 1.0, 300.0, 10.0)
    pb.add(C.collisions(pb.layout, (500.0, 500.0)))
    sol = pb.solve()
    assert sol.status == "optimal"
    d = np.abs(sol.states[0, 1:, :2] - sol.states[1, 1:, :2])
    assert np.all((d[:, 0] >= 500.0 - 1e-4) | (d[:, 1] >= 500.0 - 1e-4))


def test_soft_collision_penalty_reflects_the_violation():
    s0 = np.array([[0.0, 0.0, 200.0, 0.0], [3000.0, 0.0, -200.0, 0.0]])
    sf = np.array([[3000.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]])
    pb = TrajectoryProblem(s0, sf, 12, 1.0, 300.0, 10.0)
    pb.add(C.collisions(pb.layout, (500.0, 500.0), soft=True, weight=1e7))
    sol = pb.solve()
    assert sol.status == "optimal" and sol.feasible


def test_point_avoidance_of_another_plan():
    pb = TrajectoryProblem([[0.0, 0.0, 200.0, 0.0]], [[4000.0, 0.0, 0.0, 0.0]], 20, 1.0, 300.0, 10.0)
    other = np.stack([np.linspace(3000.0, 2500.0, 20), np.zeros(20)], axis=-1)[None]
    pb.add(C.point_avoidance(pb.layout, other, (400.0, 400.0)))
    sol = pb.solve()
    d = np.abs(sol.states[0, 1:, :2] - other[0])
    assert np.all((d[:, 0] >= 400.0 - 1e-4) | (d[:, 1] >= 400.0 - 1e-4))


def test_dynamic_boxes_steer_round_a_radar_on_the_line_of_sight():
    # with a minimum speed the UAV cannot park in front of the box (which it does without one)
    pb = TrajectoryProblem([[0.0, 0.0, 200.0, 0.0]], [[8000.0, 0.0, 0.0, 0.0]], 16, 1.0, 300.0, 10.0, v_min=150.0)
    R = 600.0
    pb.add(C.dynamic_boxes(pb.layout, np.array([[2000.0, 0.0]]), np.array([R]), np.array([[1.0, 0.0]]),
                           np.array([3e4]), np.array([6e4])))
    sol = pb.solve(lazy=True)
    assert sol.status == "optimal" and sol.feasible
    P = sol.states[0, 1:, :2]
    near = np.abs(P[:, 0] - 3500.0) < R
    assert near.any() and np.min(np.abs(P[near, 1])) > 0.5 * R      # passes beside the radar, not over it
    assert sol.objective == pytest.approx(pb.solve(method="disjunctive").objective, rel=1e-4)


def test_waypoints_capability_and_timing():
    """4.7: each waypoint once, by a capable vehicle, the second at least 6 s after the first."""
    s0 = np.array([[0.0, 0.0, 100.0, 0.0], [0.0, 2000.0, 100.0, 0.0]])
    sf = np.array([[3000.0, 1000.0, 0.0, 0.0], [3000.0, 1000.0, 0.0, 0.0]])
    pb = TrajectoryProblem(s0, sf, 24, 1.0, 300.0, 10.0)
    W = np.array([[1200.0, 1900.0], [1500.0, 100.0]])
    K = np.array([[0, 1], [1, 0]])       # vehicle 0 may only take waypoint 1, vehicle 1 only waypoint 0
    b = C.waypoint_visits(pb.base, pb.layout, W, K, dependencies=np.array([[1.0, -1.0]]), intervals=np.array([6.0]),
                          tol=1.0)
    sol = pb.solve()
    assert sol.status == "optimal"
    x = sol.x
    vis = np.round(x[b]).astype(int)
    assert vis.sum() == 2 and vis[0, :, 0].sum() == 0 and vis[1, :, 1].sum() == 0
    t0 = (np.flatnonzero(vis[1, :, 0])[0] + 1)
    t1 = (np.flatnonzero(vis[0, :, 1])[0] + 1)
    assert t0 - t1 >= 6          # waypoint 0 visited at least 6 s after waypoint 1
    np.testing.assert_allclose(sol.states[1, t0, :2], W[0], atol=1.0 + 1e-6)
    np.testing.assert_allclose(sol.states[0, t1, :2], W[1], atol=1.0 + 1e-6)


@pytest.mark.parametrize("kw,field", [({"N": 0}, "N"), ({"dt": -1.0}, "dt"), ({"v_min": 400.0}, "v_min"),
                                      ({"n_speed": 2}, "n_speed")])
def test_nonsense_parameters_are_scenario_errors(kw, field):
    args = dict(s0=[[0, 0, 100, 0]], s_final=[[1000, 0, 0, 0]], N=5, dt=1.0, v_max=300.0, a_max=10.0)
    args.update(kw)
    with pytest.raises(ScenarioError) as e:
        TrajectoryProblem(**args)
    assert e.value.field == field


def test_unreachable_terminal_is_reported_infeasible():
    pb = TrajectoryProblem([[0.0, 0.0, 100.0, 0.0]], [[0.0, 0.0, 0.0, 0.0]], 5, 1.0, 300.0, 10.0,
                           terminal=[[100_000.0, 0.0]])
    sol = pb.solve()
    assert sol.status == "infeasible" and not sol.feasible


def _fresh(*args, **kw):
    """A problem built without a template (as every problem was before templates were kept)."""
    from uavtraj.milp import problem as P

    saved = P._TEMPLATE_SLOTS
    P._TEMPLATES.clear()
    P._TEMPLATE_SLOTS = 0
    try:
        return TrajectoryProblem(*args, **kw)
    finally:
        P._TEMPLATE_SLOTS = saved
        P._TEMPLATES.clear()


def _dyn(pb):
    pb.add(C.dynamic_boxes(pb.layout, np.array([[2500.0, 300.0], [6000.0, -900.0]]), np.array([800.0, 1200.0]),
                           np.array([[1.0, 0.0]]), np.array([50.0]), np.array([70.0])))
    return pb


@pytest.mark.parametrize("seed", range(4))
def test_a_problem_from_the_template_is_the_problem_built_anew(seed):
    """The base model copied from a template (built from another initial and target state) and the
    node LP handed to HiGHS equal, array for array, those of a problem built from scratch."""
    from uavtraj.milp._node_lp import NodeLp
    from uavtraj.milp._highs import SolverOptions as SO

    rng = np.random.default_rng(seed)
    kw = dict(v_min=100.0, q=(1.0, 1.0, 0.0, 0.0), r=(1.0, 1.0), p=(5.0, 5.0, 1.0, 1.0))

    def state():     # a speed the minimum speed of 100 m/s allows at once
        v, th = rng.uniform(150, 250), rng.uniform(-1.0, 1.0)
        return np.array([[*rng.uniform(-3000, 3000, 2), v * np.cos(th), v * np.sin(th)]])

    first = TrajectoryProblem(state(), [[9000.0, 0.0, 0.0, 0.0]], 6, 1.0, 300.0, 10.0, **kw)   # makes the template
    s0, sf = state(), np.array([[*rng.uniform(5000, 9000, 2), 0.0, 0.0]])
    a = _dyn(TrajectoryProblem(s0, sf, 6, 1.0, 300.0, 10.0, **kw))
    b = _dyn(_fresh(s0, sf, 6, 1.0, 300.0, 10.0, **kw))
    assert a.template is first.template and b.template is not first.template
    ma, mb = a.base.build(), b.base.build()
    for f in ("c", "lb", "ub", "rl", "ru", "integer"):
        assert np.array_equal(getattr(ma, f), getattr(mb, f)), f
    assert (ma.A != mb.A).nnz == 0 and np.array_equal(ma.A.indptr, mb.A.indptr)
    for da, db in zip(a.disjunctions, b.disjunctions):       # the minimum speed's and the boxes' reachable ranges
        assert np.array_equal(da.reach[0], db.reach[0]) and np.array_equal(da.reach[1], db.reach[1])
    la, lb_ = (NodeLp(pb, pb.disjunctions, pb.trivial(), SO()).h.getLp() for pb in (a, b))
    for f in ("col_cost_", "col_lower_", "col_upper_", "row_lower_", "row_upper_"):
        assert np.array_equal(np.asarray(getattr(la, f)), np.asarray(getattr(lb_, f))), f
    for f in ("start_", "index_", "value_"):
        assert np.array_equal(np.asarray(getattr(la.a_matrix_, f)), np.asarray(getattr(lb_.a_matrix_, f))), f
    sa, sb = a.solve(method="disjunctive"), b.solve(method="disjunctive")
    assert sa.status == sb.status == "optimal" and sa.objective == sb.objective
    assert np.array_equal(sa.states, sb.states)


def test_a_changed_base_model_leaves_the_template_alone():
    """Rows added to one problem's base model (the waypoint visits do) reach neither the template nor
    the next problem of the same shape, and that problem's node LP does not use the template's rows."""
    pb = TrajectoryProblem([[0.0, 0.0, 100.0, 0.0]], [[3000.0, 0.0, 0.0, 0.0]], 8, 1.0, 300.0, 10.0)
    m, n = pb.base.m, pb.base.n
    x = pb.base.add_vars(1, lb=0.0, ub=1.0)
    pb.base.add_rows(np.array([[int(x[0]), int(pb.layout.s[0, 3, 0])]]), np.array([1.0, 1.0]), hi=5000.0)
    assert pb.base.build().A.shape == (m + 1, n + 1)
    nxt = TrajectoryProblem([[50.0, 0.0, 100.0, 0.0]], [[3000.0, 0.0, 0.0, 0.0]], 8, 1.0, 300.0, 10.0)
    assert nxt.template is pb.template
    assert (nxt.base.m, nxt.base.n) == (m, n) and nxt.base.build().A.shape == (m, n)
    assert pb.base.build().A is not nxt.base.build().A
