"""The disjunctive branch and bound against HiGHS' MILP at a zero gap, on random small instances.

The oracle is independent of every device of :mod:`uavtraj.milp.disjunctive`: HiGHS' own
branch and bound on the big-M model of the same problem, asked for a zero relative and
absolute gap, with its feasibility tolerances tightened.  Each hypothesis test draws
instances of one constraint family (boxes off the axis, soft boxes, collision avoidance
between two or three vehicles, waypoint visits, minimum speed, a fixed terminal state,
mirror-symmetric and nearly symmetric scenes) and a requested gap, and checks what the
certificate claims:

* the statuses agree (infeasible for both, or an optimum for both; a search stopped by its
  deterministic node limit reports ``"node_limit"``);
* the reported bound never exceeds the proven optimum;
* the reported gap is computed from the bound and covers the incumbent's true excess
  ``(cost - optimum) / |cost|``; ``"optimal"`` means within the requested gap;
* the incumbent is a plan of that cost: the rows and bounds of the base model, every
  group of every hard disjunction.

Both the default search (one persistent LP) and the first version (every node problem
rebuilt, ``benchmarks/_disjunctive_rebuild.py``) are checked; requested gaps are 0, 1e-3, 0.02, 0.05, 0.1 and 0.3.  The slack of a
comparison is ``NUM = 1e-6 |optimum| + 1e-6`` (cost units): what the solvers' tolerances
(primal feasibility 1e-7 in the search's LPs, 1e-9 in the oracle) can move these costs of
1e2-1e5 is far less (the oracle's optimum moves by less than 1e-12 of its value between
HiGHS' default tolerances and these), while the certificates this test is for err by the
size of the requested gaps: the search that reported ``bound = incumbent`` claimed bounds
0.1 %-5 % above the optimum on these families.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from benchmarks._disjunctive_rebuild import solve_rebuild
from uavtraj.milp import SolverOptions, TrajectoryProblem
from uavtraj.milp import constraints as C
from uavtraj.milp.disjunctive import mirror, solve_disjunctive

#: requested relative gaps of the search under test (the oracle is asked for 0)
GAPS = (0.0, 1e-3, 0.02, 0.05, 0.1, 0.3)
#: numerical slack: relative and absolute (cost units), see the module docstring
NUM_REL, NUM_ABS = 1e-6, 1e-6
N_SIDES = 8


def _oracle(pb: TrajectoryProblem) -> tuple[str, float]:
    """HiGHS' MILP on the big-M model at a zero gap with tight tolerances: (status, optimal cost)."""
    import highspy

    from uavtraj.milp._highs import _new_highs

    if pb.infeasible_bounds:
        return "infeasible", np.inf
    m, _ = pb.build(bigm="tight")
    h = _new_highs()
    for k, v in (("threads", 1), ("random_seed", 0), ("mip_rel_gap", 0.0), ("mip_abs_gap", 0.0),
                 ("mip_feasibility_tolerance", 1e-9), ("primal_feasibility_tolerance", 1e-9),
                 ("dual_feasibility_tolerance", 1e-9), ("time_limit", 600.0),
                 # no restarts and no primal heuristics: the same proof, half the time on these small models
                 ("mip_allow_restart", False), ("mip_heuristic_effort", 0.0),
                 ("mip_heuristic_run_feasibility_jump", False), ("mip_heuristic_run_rens", False),
                 ("mip_heuristic_run_rins", False), ("mip_heuristic_run_root_reduced_cost", False),
                 ("mip_heuristic_run_shifting", False), ("mip_heuristic_run_zi_round", False)):
        h.setOptionValue(k, v)
    A = m.A.tocsc()
    h.passModel(m.n_vars, m.n_rows, int(A.nnz), int(highspy.MatrixFormat.kColwise), int(highspy.ObjSense.kMinimize),
                float(m.offset), m.c, m.lb, m.ub, m.rl, m.ru, A.indptr.astype(np.int32), A.indices.astype(np.int32),
                A.data.astype(float), m.integer.astype(np.int32))
    h.run()
    ms = h.getModelStatus()
    if ms == highspy.HighsModelStatus.kInfeasible:
        return "infeasible", np.inf
    assert ms == highspy.HighsModelStatus.kOptimal, h.modelStatusToString(ms)
    return "optimal", float(h.getInfo().objective_function_value)


#: deterministic work limits of the search (node problems: the default search, the first version, which
#: builds every node problem anew); a search a limit stops is checked as "node_limit" with its bound
NODE_LIMIT = {True: 200, False: 60}


def _check(pb: TrajectoryProblem, gap: float, persistent: bool) -> str:
    """The certificate of the disjunctive search at ``gap`` against the oracle (see the module docstring).

    Returns the search's status."""
    ref_status, opt = _oracle(pb)
    opts = SolverOptions(time_limit=600.0, mip_rel_gap=gap, node_limit=NODE_LIMIT[persistent])
    if pb.infeasible_bounds:        # TrajectoryProblem.solve answers these without a search
        assert ref_status == "infeasible"
        return "infeasible"
    out = solve_disjunctive(pb, opts) if persistent else solve_rebuild(pb, opts)
    if out.status == "node_limit":  # stopped by the node limit: the bound must still be true
        assert out.nodes >= NODE_LIMIT[persistent] and out.bound <= opt + NUM_REL * abs(opt) + NUM_ABS, (out.bound, opt)
        if out.x is None:
            return out.status
    elif ref_status == "infeasible":
        assert out.status == "infeasible", (out.status, out.objective)
        assert out.bound == np.inf and out.x is None
        return out.status
    else:
        assert out.status == "optimal", (out.status, out.message)
    assert ref_status == "optimal", (out.objective, out.status)
    num = NUM_REL * abs(opt) + NUM_ABS
    # the reported bound is a lower bound of the proven optimum
    assert out.bound <= opt + num, (out.bound, opt)
    # the gap is computed from the bound, and covers the incumbent's true excess
    assert out.gap == pytest.approx(max(out.objective - out.bound, 0.0) / max(abs(out.objective), 1e-9), rel=1e-12,
                                    abs=1e-15)
    assert opt - num <= out.objective, (out.objective, opt)
    excess = (out.objective - opt) / abs(out.objective)
    assert excess <= out.gap + num / abs(out.objective), (out.objective, opt, out.gap)
    if out.status == "optimal":     # "optimal": within the requested gap, proved
        assert out.objective - out.bound <= max(gap * abs(out.objective), opts.mip_abs_gap) + 1e-12 * abs(out.objective)
        assert out.objective <= opt + max(gap * abs(out.objective), opts.mip_abs_gap) + num, (out.objective, opt)
    # the incumbent is a plan (base rows and bounds, every group of every hard disjunction) of that cost
    base = pb.base.build()
    assert base.max_violation(out.x) <= 1e-5
    hard = all(d.m_slot is None for d in pb.disjunctions)
    for d in pb.disjunctions:
        if d.m_slot is None:
            assert d.satisfied(out.x, tol=1e-5).all()
    if hard:
        assert base.objective(out.x) == pytest.approx(out.objective, rel=1e-7, abs=1e-6)
    return out.status


# -- instances -------------------------------------------------------------------------
def _vehicles(draw, NV: int, N: int, dt: float):
    """Start states and goals of ``NV`` vehicles flying roughly along +x [m, m/s]."""
    speed = draw(st.floats(20.0, 50.0))
    L = 1.1 * N * dt * speed                       # about the distance flown
    s0, goal = [], []
    for p in range(NV):
        y0 = draw(st.floats(-0.4, 0.4)) * L
        yg = draw(st.floats(-0.4, 0.4)) * L
        vy = draw(st.floats(-0.3, 0.3)) * speed
        s0.append([0.0, y0, speed, vy])
        goal.append([draw(st.floats(0.7, 1.3)) * L, yg, 0.0, 0.0])
    return np.array(s0), np.array(goal), L


def _rects(draw, B: int, L: float, a=None, b=None):
    """``B`` boxes ``[xmin, xmax, ymin, ymax]`` [m] across the straight path from ``a`` to ``b`` (default the
    x axis over ``[0, L]``), each at a random place along it and off its centre line."""
    a = np.zeros(2) if a is None else np.asarray(a, dtype=float)[:2]
    b = np.array([L, 0.0]) if b is None else np.asarray(b, dtype=float)[:2]
    out = []
    for _ in range(B):
        t = draw(st.floats(0.3, 0.7))
        hx, hy = draw(st.floats(0.04, 0.15)) * L, draw(st.floats(0.05, 0.2)) * L
        cx, cy = a + t * (b - a)
        cy += draw(st.floats(-0.6, 0.6)) * hy
        out.append([cx - hx, cx + hx, cy - hy, cy + hy])
    return np.array(out)


def _problem(s0, goal, N, dt, *, v_max=60.0, a_max=15.0, n_speed=N_SIDES, **kw) -> TrajectoryProblem:
    return TrajectoryProblem(s0, goal, N, dt, v_max, a_max, n_speed=n_speed, n_accel=N_SIDES, **kw)


#: the default search in two cases out of three, the first version (every node problem rebuilt) in one
common = dict(N=st.integers(5, 10), dt=st.sampled_from([1.0, 2.0]), gap=st.sampled_from(GAPS),
              persistent=st.sampled_from([True, True, False]))
#: more vehicles or more alternatives per group: shorter horizons (the oracle's model and the search grow)
short = dict(common, N=st.integers(5, 8))


@settings(max_examples=45, deadline=None)
@given(data=st.data(), B=st.integers(1, 3), **common)
def test_hard_boxes_off_the_axis(data, B, N, dt, gap, persistent):
    s0, goal, L = _vehicles(data.draw, 1, N, dt)
    pb = _problem(s0, goal, N, dt)
    pb.add(C.boxes(pb.layout, _rects(data.draw, B, L, s0[0], goal[0])))
    _check(pb, gap, persistent)


@settings(max_examples=35, deadline=None)
@given(data=st.data(), B=st.integers(1, 3), form=st.sampled_from(["radius", "printed"]),
       weight=st.sampled_from([10.0, 300.0, 1e4]), **dict(common, N=st.integers(5, 7)))
def test_soft_boxes(data, B, form, weight, N, dt, gap, persistent):
    s0, goal, L = _vehicles(data.draw, 1, N, dt)
    s0[:, :2] += L                                   # the printed form (4.3.6) depends on the origin: boxes
    goal[:, :2] += L                                 # in the positive quadrant
    pb = _problem(s0, goal, N, dt)
    R = _rects(data.draw, B, L, s0[0], goal[0])
    pb.add(C.boxes(pb.layout, R, soft=form, weight=weight))
    _check(pb, gap, persistent)


@settings(max_examples=40, deadline=None)
@given(data=st.data(), NV=st.sampled_from([2, 2, 3]), soft=st.booleans(), B=st.integers(0, 1),
       **dict(common, N=st.integers(4, 5)))
def test_collision_avoidance(data, NV, soft, B, N, dt, gap, persistent):
    N = min(N, 4) if NV == 3 else N            # the oracle needs about 0.6 s for three vehicles at N = 5
    s0, goal, L = _vehicles(data.draw, NV, N, dt)
    # starts spread across the flight direction, goals in the reverse order: the paths cross
    y = (np.arange(NV) - (NV - 1) / 2) * 0.5 * L
    s0[:, 1] = y + np.array([data.draw(st.floats(-0.05, 0.05)) for _ in range(NV)]) * L
    s0[:, 3] = 0.0
    goal[:, 0] = goal[0, 0]
    goal[:, 1] = y[::-1]
    pb = _problem(s0, goal, N, dt)
    d = data.draw(st.floats(0.15, 0.3)) * L       # above a step's length (L / 1.1 N): no jumping past each other
    pb.add(C.collisions(pb.layout, (d, d), soft=soft, weight=data.draw(st.sampled_from([30.0, 1e3]))))
    if B and NV == 2:                           # a box too (three vehicles and a box: about 1 s for the oracle)
        pb.add(C.boxes(pb.layout, _rects(data.draw, B, L, s0[0], goal[0])))
    _check(pb, gap, persistent)


@settings(max_examples=35, deadline=None)
@given(data=st.data(), NV=st.integers(1, 2), W=st.integers(1, 2), B=st.integers(0, 1),
       **dict(common, N=st.integers(4, 6)))
def test_waypoint_visits(data, NV, W, B, N, dt, gap, persistent):
    s0, goal, L = _vehicles(data.draw, NV, N, dt)
    pb = _problem(s0, goal, N, dt)
    wp = np.column_stack([np.array([data.draw(st.floats(0.2, 0.7)) for _ in range(W)]) * L,
                          s0[0, 1] + np.array([data.draw(st.floats(-0.15, 0.15)) for _ in range(W)]) * L])
    K = np.array([[data.draw(st.booleans()) or p == 0 for _ in range(W)] for p in range(NV)], dtype=float)
    dep = None
    if W == 2 and data.draw(st.booleans()):
        dep = (np.array([[-1.0, 1.0]]), np.array([data.draw(st.sampled_from([dt, 2 * dt, 3 * dt]))]))
    C.waypoint_visits(pb.base, pb.layout, wp, K, None if dep is None else dep[0], None if dep is None else dep[1],
                      tol=data.draw(st.sampled_from([0.0, 0.02 * L])))
    if B:
        pb.add(C.boxes(pb.layout, _rects(data.draw, B, L, s0[0], goal[0])))
    _check(pb, gap, persistent)


@settings(max_examples=30, deadline=None)
@given(data=st.data(), B=st.integers(0, 1), **dict(common, N=st.integers(4, 6)))
def test_minimum_speed(data, B, N, dt, gap, persistent):
    s0, goal, L = _vehicles(data.draw, 1, N, dt)
    pb = _problem(s0, goal, N, dt, v_min=data.draw(st.floats(0.3, 0.8)) * 60.0, n_speed=6)   # 6 alternatives a step
    if B:
        pb.add(C.boxes(pb.layout, _rects(data.draw, B, L, s0[0], goal[0])))
    _check(pb, gap, persistent)


@settings(max_examples=35, deadline=None)
@given(data=st.data(), NV=st.integers(1, 2), B=st.integers(1, 2), **short)
def test_fixed_terminal_state(data, NV, B, N, dt, gap, persistent):
    s0, goal, L = _vehicles(data.draw, NV, N, dt)
    goal[:, 0] = data.draw(st.floats(0.4, 1.0)) * L      # sometimes out of reach: then infeasible for both
    goal[:, 1] = s0[:, 1] + (goal[:, 1] - s0[:, 1]) / 2
    pb = _problem(s0, goal, N, dt, terminal=goal[:, :2])
    pb.add(C.boxes(pb.layout, _rects(data.draw, B, L, s0[0], goal[0])))
    if NV > 1:
        pb.add(C.collisions(pb.layout, (0.05 * L, 0.05 * L)))
    _check(pb, gap, persistent)


@settings(max_examples=35, deadline=None)
@given(data=st.data(), B=st.integers(1, 3), delta=st.sampled_from([0.0, 1e-5, 1e-3, 0.3, 30.0]),
       terminal=st.booleans(), **short)
def test_mirror_symmetric_and_nearly_symmetric_scenes(data, B, delta, terminal, N, dt, gap, persistent):
    """Boxes symmetric about the flight line y = c, or moved off it by ``delta`` [m]."""
    c = data.draw(st.floats(-500.0, 500.0))
    speed = data.draw(st.floats(20.0, 50.0))
    L = 1.1 * N * dt * speed
    s0 = np.array([[0.0, c, speed, 0.0]])
    goal = np.array([[data.draw(st.floats(0.7, 1.1)) * L, c, 0.0, 0.0]])
    pb = _problem(s0, goal, N, dt, terminal=goal[:, :2] if terminal else None)
    R = []
    for b in range(B):
        cx, hx = data.draw(st.floats(0.25, 0.75)) * L, data.draw(st.floats(0.05, 0.2)) * L
        if b == 0:                                    # one box across the line
            hy = data.draw(st.floats(0.05, 0.3)) * L
            R.append([cx - hx, cx + hx, c - hy, c + hy])
        else:                                         # and mirror pairs off it
            lo, hi = sorted(data.draw(st.floats(0.05, 0.4)) * L for _ in range(2))
            hi = max(hi, lo + 1.0)
            R += [[cx - hx, cx + hx, c + lo, c + hi], [cx - hx, cx + hx, c - hi, c - lo]]
    R = np.array(R) + np.array([0.0, 0.0, delta, delta])
    pb.add(C.boxes(pb.layout, R))
    assert mirror(pb) == ((1, c) if delta == 0.0 else None)      # found when exact, never across an asymmetry
    _check(pb, gap, persistent)


def test_the_check_rejects_a_certificate_that_claims_more_than_it_proved(monkeypatch):
    """The comparison can fail: the same search with its bound raised by 1e-4 of the cost is caught."""
    import dataclasses

    pb = _problem(np.array([[0.0, 0.0, 30.0, 0.0]]), np.array([[300.0, 0.0, 0.0, 0.0]]), 8, 1.0)
    pb.add(C.boxes(pb.layout, np.array([[100.0, 200.0, -40.0, 40.0]])))
    assert _oracle(pb)[0] == "optimal"
    _check(pb, 0.0, True)
    real = solve_disjunctive

    def overclaiming(*a, **kw):
        out = real(*a, **kw)
        return dataclasses.replace(out, bound=out.objective * (1 + 1e-4), gap=0.0)

    monkeypatch.setitem(globals(), "solve_disjunctive", overclaiming)
    with pytest.raises(AssertionError):
        _check(pb, 0.0, True)
