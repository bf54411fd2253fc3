"""Chapter-4 verdicts of derivations/ch4_milp.py, tied to uavtraj.milp where the library implements the form."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from derivations import ch4_milp as c4
from uavtraj.milp import TrajectoryProblem
from uavtraj.milp import constraints as C
from uavtraj.milp.model import MilpBuilder, polygon_directions
from uavtraj.milp.rhc import _zoh


def _status():
    return {v.equation: v.status for v in c4.check()}


def test_chapter_4_verdicts_are_what_we_found():
    assert _status() == {"4.2.2": "confirmed", "4.5.12 / 4.5.15": "confirmed", "4.3.6": "erratum",
                         "4.4.10": "erratum", "4.7.20": "erratum", "4.12.34-4.12.36": "confirmed",
                         "4.12.37": "erratum", "4.11 (Example 2, fig. 4.9)": "erratum",
                         "4.9 (Example 1, costs)": "convention"}


def test_chapter_4_appears_on_the_errata_page():
    import derivations

    md = derivations.errata_markdown(derivations.cached_verdicts())
    for eq in ("4.3.6", "4.4.10", "4.7.20", "4.12.37", "4.11 (Example 2, fig. 4.9)"):
        assert eq in md


def test_example_2_basin_is_the_hand_computed_one():
    # by hand (tests/test_milp_basin.py): floor 97.5 km at (72.5, 100), passes (97.5, 37.5) and
    # (97.5, 162.5) at 135 km; look-ahead 300 m/s x 10 s; starts |x0 - 170| + |y0 - 100|
    e = c4.example_2_basin()
    assert (e["floor"], e["pass"], e["depth"], e["look_ahead"]) == pytest.approx((97.5, 135.0, 37.5, 3.0), abs=1e-9)
    assert sorted(map(tuple, e["passes"])) == [(97.5, 37.5), (97.5, 162.5)]
    assert e["starts"] == pytest.approx([250.0, 180.0, 240.0])


def test_library_step_is_the_exact_zero_order_hold():
    A, B = c4.zoh_matrices()
    h = 1.7
    f = sp.lambdify(c4.dt, (A, B), "numpy")
    An, Bn = (np.asarray(M, dtype=float) for M in f(h))
    rng = np.random.default_rng(4)
    s, u = rng.normal(size=(5, 4)) * 100.0, rng.normal(size=(5, 2))
    np.testing.assert_allclose(_zoh(s, u, h), s @ An.T + u @ Bn.T, rtol=1e-13, atol=1e-9)


def test_polygon_error_against_the_circle():
    # independent: the N_C-gon circumscribed about the unit circle has its vertices at 1 / cos(pi / N_C)
    for n, err in ((20, 0.012465), (30, 0.005508)):
        assert c4.polygon_vertex_radius(1.0, n) - 1.0 == pytest.approx(err, abs=2e-6)
        # the library's normals are the printed ones, and a vertex direction admits exactly that speed
        D = polygon_directions(n)
        np.testing.assert_allclose(D[-1], [1.0, 0.0], atol=1e-14)
        vert = c4.polygon_vertex_radius(300.0, n) * np.array([np.cos(np.pi / n), np.sin(np.pi / n)])
        assert np.max(D @ vert) == pytest.approx(300.0, rel=1e-12)


def test_library_collision_rows_include_the_sum_of_binaries():
    """Two UAVs on a head-on course with hard collision rows stay d apart in x or y at every step (4.4.10 + sum)."""
    s0 = np.array([[0.0, 0.0, 150.0, 0.0], [4000.0, 0.0, -150.0, 0.0]])
    sf = np.array([[4000.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]])
    pb = TrajectoryProblem(s0, sf, N=12, dt=2.0, v_max=300.0, a_max=10.0, n_speed=12, n_accel=12)
    pb.add(C.collisions(pb.layout, (1000.0, 1000.0)))
    sol = pb.solve()
    assert sol.feasible
    P = sol.states[:, 1:, :2]
    sep = np.maximum(np.abs(P[0, :, 0] - P[1, :, 0]), np.abs(P[0, :, 1] - P[1, :, 1]))
    assert sep.min() >= 1000.0 - 1e-4
    # without the constraint the optimum flies straight through the other UAV
    free = TrajectoryProblem(s0, sf, N=12, dt=2.0, v_max=300.0, a_max=10.0, n_speed=12, n_accel=12).solve()
    Q = free.states[:, 1:, :2]
    assert np.maximum(np.abs(Q[0, :, 0] - Q[1, :, 0]), np.abs(Q[0, :, 1] - Q[1, :, 1])).min() < 1000.0


def test_library_waypoints_use_the_capability_K_pw():
    s0 = np.zeros((2, 4))
    pb = TrajectoryProblem(s0, s0, N=3, dt=1.0, v_max=300.0, a_max=10.0, n_speed=8, n_accel=8)
    b = pb.base
    K = np.array([[1, 0], [1, 1]])
    bv = C.waypoint_visits(b, pb.layout, np.array([[100.0, 0.0], [200.0, 0.0]]), K)
    ub = np.asarray(b.ub)[bv]
    np.testing.assert_array_equal(ub, np.broadcast_to(K[:, None, :], (2, 3, 2)).astype(float))


def test_library_soft_forms_are_the_corrected_ones():
    pb = TrajectoryProblem(np.array([[0.0, 0.0, 100.0, 0.0]]), np.zeros((1, 4)), N=2, dt=1.0, v_max=300.0,
                           a_max=10.0, n_speed=8, n_accel=8)
    d = C.boxes(pb.layout, np.array([[1000.0, 3000.0, 5000.0, 9000.0]]), soft="radius", weight=1.0)
    # walls move towards the centre by m times the half-widths (1000 m in x, 2000 m in y): not by x_min m
    np.testing.assert_allclose(d.m_coef[0], [-1000.0, -1000.0, -2000.0, -2000.0])
    dyn = C.dynamic_boxes(pb.layout, np.array([[2000.0, 0.0]]), np.array([500.0]), np.array([[1.0, 0.0]]),
                          np.array([3.0]), np.array([6.0]))
    np.testing.assert_allclose(dyn.m_cost[0], [-3.0, -6.0])          # -w1 m1 - w2 m2 (4.12.37 corrected)


def test_example_1_costs_fall_with_the_horizon_only_when_the_final_state_weighs_more():
    """The truncation argument of verdict '4.9 (Example 1, costs)', by computation (2 s steps)."""
    from uavtraj.milp.examples import example_1
    from uavtraj.milp.fixed import FixedHorizonConfig, plan_fixed_horizon
    from uavtraj.reproduce.ch4_milp import EX1_WEIGHTS

    def cost(N, **w):
        pl = plan_fixed_horizon(example_1(1), FixedHorizonConfig(N=N, dt=2.0, time_limit=None, mip_rel_gap=0.0, **w))
        assert pl.status == "optimal"
        return pl.cost

    assert cost(60) <= cost(65)                                   # p = q = 1: never falls
    assert cost(60, **EX1_WEIGHTS) > cost(65, **EX1_WEIGHTS)      # p = 100 q on the positions: falls, as printed
    assert c4.example_1_costs()["monotone_violated"]
