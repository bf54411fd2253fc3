"""The disjunctive branch and bound (the default fixed-horizon method) against HiGHS' MILP on the plain big-M model.

Every exact device of :mod:`uavtraj.milp.disjunctive` — the persistent node LP, the
1-norm variable split with redundant rows dropped, node bound propagation and the
mirror-symmetry bound — must leave the optimal cost unchanged.  The second method is
independent of all of them: HiGHS' own branch and bound on the thesis' formulation (free
states, one big-M constant for every row, eq. 4.3.5).
"""

from __future__ import annotations

import numpy as np
import pytest

from uavtraj.milp import SolverOptions, TrajectoryProblem, example_1
from uavtraj.milp import constraints as C
from uavtraj.milp.disjunctive import mirror, solve_disjunctive
from uavtraj.milp.fixed import threat_rects
from uavtraj.milp.rhc import _initial_state

#: Relative agreement of two optima: both solvers stop at mip_rel_gap = 1e-4 by default,
#: so they are asked for 1e-6 here and must agree to 1e-5.
REL = 1e-5
OPT = SolverOptions(time_limit=300.0, mip_rel_gap=1e-6)


def _example_1(boxes: int, N: int, dt: float, *, state_bounds: bool = True, shift_y: float = 0.0) -> TrajectoryProblem:
    """Example 1 (4.9) with ``N`` steps of ``dt`` [s]; ``shift_y`` [m] moves the boxes off the mirror axis."""
    sc = example_1(boxes)
    v = sc.vehicles[0]
    s0 = _initial_state(v)[None]
    sf = np.array([[1000.0 * v.goal[0], 1000.0 * v.goal[1], 0.0, 0.0]])
    pb = TrajectoryProblem(s0, sf, N, dt, v.v_max, v.a_max, n_speed=20, n_accel=20, state_bounds=state_bounds)
    R = 1000.0 * threat_rects(sc) + np.array([0.0, 0.0, shift_y, shift_y])
    pb.add(C.boxes(pb.layout, R))
    return pb, R


def _outside(S, R, tol=1e-3):
    x, y = S[:, 0, None], S[:, 1, None]
    return np.all((x <= R[:, 0] + tol) | (x >= R[:, 1] - tol) | (y <= R[:, 2] + tol) | (y >= R[:, 3] - tol))


@pytest.mark.parametrize("boxes,N", [(1, 45), (3, 40)])
def test_default_equals_highs_on_the_plain_big_m_model(boxes, N):
    """Example 1 with 2 s steps: the new default and HiGHS (Omega = 8e5, free states) give one optimal cost."""
    pb, R = _example_1(boxes, N, 2.0)
    ours = pb.solve(OPT, method="disjunctive")
    ref = _example_1(boxes, N, 2.0, state_bounds=False)[0].solve(OPT, method="highs", bigm=8e5)
    assert ours.status == "optimal" and ref.status == "optimal"
    assert ours.objective == pytest.approx(ref.objective, rel=REL)
    assert _outside(ours.states[0, 1:], R)
    assert "mirror symmetry about y = 14000" in ours.message


@pytest.mark.parametrize("kw", [dict(symmetry=False), dict(propagate=False), dict(split=False), dict(keep_basis=False),
                                dict(plunge=25), dict(branching="fewest"), dict(eager=False),
                                dict(persistent=False)])
def test_each_exact_device_leaves_the_optimum_unchanged(kw):
    pb, R = _example_1(1, 40, 2.0)
    ref = solve_disjunctive(pb, OPT)
    out = solve_disjunctive(pb, OPT, **kw)
    assert ref.status == out.status == "optimal"
    assert out.objective == pytest.approx(ref.objective, rel=REL)
    assert _outside(out.x[pb.layout.s[0, 1:]], R)


def test_mirror_is_found_only_when_the_problem_is_symmetric():
    pb, _ = _example_1(3, 20, 2.0)
    assert mirror(pb) == (1, 14000.0)
    shifted, _ = _example_1(3, 20, 2.0, shift_y=500.0)     # boxes off the axis y = 14 km
    assert mirror(shifted) is None
    # an asymmetric start velocity breaks it too
    pb2 = TrajectoryProblem(np.array([[0.0, 14000.0, 100.0, 5.0]]), np.array([[30000.0, 14000.0, 0.0, 0.0]]),
                            20, 2.0, 300.0, 10.0)
    assert mirror(pb2) is None


def test_asymmetric_problem_still_matches_highs():
    """Without a symmetry (boxes moved 0.5 km up) the search is the plain one; same optimum as HiGHS."""
    pb, R = _example_1(1, 45, 2.0, shift_y=500.0)
    ours = pb.solve(OPT, method="disjunctive")
    ref = pb.solve(OPT, method="highs", bigm="tight")
    assert ours.objective == pytest.approx(ref.objective, rel=REL)
    assert "mirror" not in ours.message
    assert _outside(ours.states[0, 1:], R)
