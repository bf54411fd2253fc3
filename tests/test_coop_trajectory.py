"""Receding-horizon trajectories with loiter circles, collision constraints and the rescue plan (thesis 7.4)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from uavtraj.coop.loiter import loiter_points
from uavtraj.coop.trajectory import (
    Limits,
    Plan,
    TrajectoryConfig,
    _plan_is_safe,
    conflict_set,
    initial_plan,
    plan_separation,
    planning_order,
    sequential_planning,
    solve_plan,
)
from uavtraj.errors import ScenarioError

CFG = TrajectoryConfig()
LIM = Limits(100.0, 300.0, 10.0)


def _check_dynamics(plan: Plan, lim: Limits, cfg: TrajectoryConfig) -> None:
    """ZOH double integrator (4.2.2) replayed from the inputs; speed and acceleration limits."""
    dt = cfg.dt
    S = plan.states.copy()
    S[:, 2:] *= 1e-3
    U = plan.inputs * 1e-3
    for k in range(len(U)):
        p = S[k, :2] + dt * S[k, 2:] + 0.5 * dt**2 * U[k]
        v = S[k, 2:] + dt * U[k]
        assert np.allclose(S[k + 1, :2], p, atol=1e-6) and np.allclose(S[k + 1, 2:], v, atol=1e-9)
    speed = np.linalg.norm(plan.states[1:, 2:], axis=1)
    assert np.all(speed <= lim.v_max / np.cos(np.pi / cfg.n_velocity) + 1e-6)
    assert np.all(speed >= lim.v_min - 1e-6)
    assert np.all(np.linalg.norm(plan.inputs, axis=1) <= lim.a_max / np.cos(np.pi / cfg.n_accel) + 1e-6)


def test_single_uav_heads_for_its_waypoint_within_its_limits():
    p0 = initial_plan("U", [0.0, 0.0], [0.0, 200.0], 0.0, LIM, CFG)
    out = solve_plan(p0.state_at(0.0), [40.0, 40.0], LIM, CFG, t=0.0, name="U", reference=p0)
    assert out.status == "optimal" and out.acceptable
    _check_dynamics(out.plan, LIM, CFG)
    d = np.linalg.norm(out.plan.states[:, :2] - [40.0, 40.0], axis=1)
    assert d[-1] < d[0] - 4.0


def test_min_speed_by_the_4_5_14_disjunction_also_holds():
    cfg = replace(CFG, min_speed="disjunction")
    p0 = initial_plan("U", [0.0, 0.0], [150.0, 0.0], 0.0, LIM, cfg)
    out = solve_plan(p0.state_at(0.0), [-30.0, 0.0], LIM, cfg, t=0.0, name="U")  # waypoint behind: slow, turn
    assert out.acceptable
    V = out.plan.states[1:, 2:]
    D = np.column_stack([np.cos(2 * np.pi * np.arange(1, 9) / 8), np.sin(2 * np.pi * np.arange(1, 9) / 8)])
    assert np.all(np.max(V @ D.T, axis=1) >= LIM.v_min - 1e-6)


def test_plan_geometry_samples_rest_and_loiter():
    p0 = initial_plan("U", [0.0, 0.0], [200.0, 0.0], 0.0, LIM, CFG)
    plan = solve_plan(p0.state_at(0.0), [30.0, 10.0], LIM, CFG, t=0.0, name="U", reference=p0).plan
    ts = plan.t0 + CFG.dt * np.arange(len(plan.states))
    assert np.allclose(plan.positions_at(ts), plan.states[:, :2], atol=1e-9)
    # after the trajectory: on the loiter circle of radius c |v_T|
    pT, vT = plan.terminal
    ctr_pts = loiter_points(pT, vT, plan.c, np.linspace(0, 2 * np.pi, 400), plan.side)
    later = plan.positions_at(plan.t_end + np.array([3.0, 17.0, 80.0]))
    dmin = np.min(np.linalg.norm(later[:, None] - ctr_pts[None], axis=-1), axis=1)
    assert np.all(dmin < 0.2)
    # the rescue plan flies the same path
    r = plan.rest(2 * CFG.dt)
    t = np.linspace(2 * CFG.dt, plan.t_end + 200.0, 77)
    assert r.rescue and np.allclose(r.positions_at(t), plan.positions_at(t), atol=1e-9)
    beyond = plan.rest(plan.t_end + 12.0)
    assert len(beyond.states) == 1
    assert np.allclose(beyond.positions_at(t[t >= plan.t_end + 12.0]), plan.positions_at(t[t >= plan.t_end + 12.0]),
                       atol=1e-9)
    assert np.allclose(plan.state_at(plan.t_end + 12.0)[:2], beyond.states[0, :2])


def _head_on(steps: int, cfg: TrajectoryConfig = CFG, force=lambda k: frozenset()):
    plans = {"A": initial_plan("A", [0, 0], [200, 0], 0, LIM, cfg),
             "B": initial_plan("B", [60, 0.5], [-200, 0], 0, LIM, cfg),
             "C": initial_plan("C", [30, -30], [0, 200], 0, LIM, cfg)}
    wps = {"A": np.array([100.0, 0.0]), "B": np.array([-40.0, 0.0]), "C": np.array([30.0, 40.0])}
    lims = {k: LIM for k in plans}
    t, seps, outs, hist = 0.0, [], [], []
    for k in range(steps):
        states = {n: p.state_at(t) for n, p in plans.items()}
        order = planning_order(list(plans), {n: float(np.hypot(*(states[n][:2] - wps[n]))) for n in plans})
        outs.append(sequential_planning(t, order, states, wps, plans, lims, cfg, force_miss=force(k)))
        seps.append(plan_separation(list(plans.values()), t, cfg.dt, n_sub=40))
        hist.append({n: p.state_at(t)[:2] for n, p in plans.items()})
        t += cfg.dt
    return plans, seps, outs, hist


def test_three_crossing_uavs_keep_the_safety_distance():
    plans, seps, outs, hist = _head_on(60)
    assert min(seps) >= CFG.d_safe
    h = CFG.half_side(LIM)
    for pos in hist:  # max-norm separation of the type-1 squares at every sample
        P = np.array(list(pos.values()))
        D = np.max(np.abs(P[:, None] - P[None]), axis=-1) + np.eye(3) * 1e9
        assert D.min() >= h - 1e-6
    # they get past each other (the conflict is resolved, not frozen)
    assert plans["A"].state_at(60 * CFG.dt)[0] > 55.0 and plans["B"].state_at(60 * CFG.dt)[0] < 5.0
    assert sum(o.acceptable for step in outs for o in step.values()) >= 150


def test_forced_misses_fly_the_rescue_plan_safely():
    miss = lambda k: frozenset({"A"}) if 5 <= k < 5 + CFG.horizon + 2 else frozenset()  # noqa: E731
    plans, seps, outs, _ = _head_on(25, force=miss)
    assert min(seps) >= CFG.d_safe
    assert all(outs[k]["A"].status == "forced" for k in range(5, 5 + CFG.horizon + 2))
    assert all(not outs[k]["A"].acceptable for k in range(5, 5 + CFG.horizon + 2))


def test_loiter_circle_avoids_a_parked_uav():
    cfg = CFG
    parked = initial_plan("P", [13.0, 0.0], [0.0, 200.0], 0.0, LIM, cfg)  # loiter square x in [13, 25], |y| <= 6
    me = initial_plan("U", [0.0, 0.0], [250.0, 0.0], 0.0, LIM, cfg)
    out = solve_plan(me.state_at(0.0), [60.0, 0.0], LIM, cfg, t=0.0, name="U", others=[parked], reference=me)
    assert out.acceptable
    pT, vT = out.plan.terminal
    circle = loiter_points(pT, vT, out.plan.c, np.linspace(0, 2 * np.pi, 720), out.plan.side)
    b = parked.box
    gap = np.maximum.reduce([b[0] - circle[:, 0], circle[:, 0] - b[1], b[2] - circle[:, 1], circle[:, 1] - b[3]])
    assert gap.min() >= cfg.d_safe - 1e-6
    # without the parked UAV the free solution would have parked inside its square: the constraint binds
    free = solve_plan(me.state_at(0.0), [60.0, 0.0], LIM, cfg, t=0.0, name="U", reference=me)
    assert not _plan_is_safe(free.plan, [parked], cfg, LIM)


def test_safety_check_rejects_a_colliding_plan():
    a = initial_plan("A", [0.0, 0.0], [200.0, 0.0], 0.0, LIM, CFG)
    b = initial_plan("B", [1.0, 0.0], [200.0, 0.0], 0.0, LIM, CFG)
    p = solve_plan(a.state_at(0.0), [50.0, 0.0], LIM, CFG, t=0.0, name="A", reference=a).plan
    assert not _plan_is_safe(p, [b], CFG, LIM)
    out = solve_plan(a.state_at(0.0), [50.0, 0.0], LIM, CFG, t=0.0, name="A", others=[b], reference=a)
    assert not out.acceptable and out.status in ("infeasible", "missed")


def test_conflict_sets_and_order():
    pos = {"A": [0.0, 0.0], "B": [30.0, 0.0], "C": [200.0, 0.0]}
    R = {"A": 20.0, "B": 20.0, "C": 20.0}
    assert conflict_set("A", pos, R) == ["B"] and conflict_set("C", pos, R) == []
    assert planning_order(["A", "B", "C"], {"A": 5.0, "B": 1.0, "C": 5.0}) == ["B", "A", "C"]


def test_config_validation():
    for bad in ({"dt": 0.0}, {"horizon": 0}, {"d_safe": -1.0}, {"n_loiter": 2}, {"min_speed": "none"},
                {"node_limit": 0}):
        with pytest.raises(ScenarioError):
            TrajectoryConfig(**bad)
    with pytest.raises(ScenarioError):
        Limits(200.0, 100.0, 10.0)
    # the corrected conflict radius (7.3) with the printed r_max = v_max^2 / F_c
    assert np.isclose(CFG.r_max(LIM), 30.0 * 0.3 / np.cos(np.pi / 16))
    assert np.isclose(CFG.conflict_radius(LIM), CFG.horizon * CFG.dt * CFG.v_bound(LIM) + 2 * CFG.r_max(LIM))


def test_the_trajectory_milp_is_built_by_uavtraj_milp():
    """One MILP layer: the cooperative package adds no rows and no binaries of its own (7.4 on uavtraj.milp)."""
    from pathlib import Path

    import uavtraj.coop

    pkg = Path(uavtraj.coop.__file__).parent
    assert not (pkg / "_milp.py").exists()
    for f in pkg.glob("*.py"):
        text = f.read_text()
        assert "add_rows(" not in text and "integer=True" not in text and "Disjunction(" not in text, f.name
