"""The disjunctive branch and bound (the default fixed-horizon method) against HiGHS' MILP on the plain big-M model.

Every exact device of :mod:`uavtraj.milp.disjunctive` — the persistent node LP (against the
first version, ``benchmarks/_disjunctive_rebuild.py``, which rebuilds every node problem),
the 1-norm variable split with redundant rows dropped, node bound propagation and the
mirror-symmetry bound — must leave the optimal cost unchanged.  The second method is
independent of all of them: HiGHS' own branch and bound on the thesis' formulation (free
states, one big-M constant for every row, eq. 4.3.5).
"""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks._disjunctive_rebuild import solve_rebuild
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
                                "first version"])
def test_each_exact_device_leaves_the_optimum_unchanged(kw):
    """``"first version"``: every node problem rebuilt (``benchmarks/_disjunctive_rebuild.py``), no device."""
    pb, R = _example_1(1, 40, 2.0)
    ref = solve_disjunctive(pb, OPT)
    out = solve_rebuild(pb, OPT) if kw == "first version" else solve_disjunctive(pb, OPT, **kw)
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


# -- the certificate ---------------------------------------------------------------------
def test_a_gap_reports_the_bound_of_the_nodes_it_closed():
    """Example 1, three boxes, 78 steps of 2 s at mip_rel_gap = 0.02 (the three-box case of N = 155, smaller).

    Nodes closed by the gap hold the bound: it is below the optimum (the same call at a gap of
    1e-7), and the reported gap, computed from it, covers the incumbent's excess."""
    pb, _ = _example_1(3, 78, 2.0)
    ref = solve_disjunctive(pb, SolverOptions(time_limit=300.0, mip_rel_gap=1e-7))
    out = solve_disjunctive(pb, SolverOptions(time_limit=300.0, mip_rel_gap=0.02))
    assert ref.status == out.status == "optimal"
    assert ref.bound <= ref.objective and ref.objective - ref.bound <= 1e-7 * ref.objective
    assert "nodes closed by the gap" in out.message and not out.message.startswith("0 ")
    assert out.bound < out.objective                         # not the incumbent: nodes were closed by the gap
    assert out.bound <= ref.objective * (1 + 1e-9)
    assert out.objective - out.bound <= 0.02 * out.objective
    assert out.gap == pytest.approx((out.objective - out.bound) / out.objective, rel=1e-12)
    assert (out.objective - ref.objective) / out.objective <= out.gap + 1e-9


def test_highs_node_limit_is_its_own_status_and_a_clock_is_optional():
    pb, _ = _example_1(3, 40, 2.0)
    out = pb.solve(SolverOptions(time_limit=None, node_limit=1, mip_rel_gap=0.0))
    assert out.status == "node_limit"
    assert pb.solve(SolverOptions(time_limit=None)).status == "optimal"


def test_the_first_version_reports_the_bound_of_the_nodes_it_closed():
    pb, _ = _example_1(1, 40, 2.0)
    ref = solve_rebuild(pb, SolverOptions(time_limit=300.0, mip_rel_gap=1e-7))
    out = solve_rebuild(pb, SolverOptions(time_limit=300.0, mip_rel_gap=0.02))
    assert ref.status == out.status == "optimal"
    assert out.bound < out.objective and out.bound <= ref.objective * (1 + 1e-9)
    assert (out.objective - ref.objective) / out.objective <= out.gap + 1e-9


@pytest.mark.parametrize("persistent", [True, False])
def test_a_node_limit_reports_node_limit_with_a_true_bound(persistent):
    pb, _ = _example_1(3, 40, 2.0)
    ref = solve_disjunctive(pb, SolverOptions(time_limit=300.0, mip_rel_gap=1e-7))
    out = (solve_disjunctive if persistent else solve_rebuild)(pb, SolverOptions(time_limit=300.0, node_limit=3))
    assert out.status == "node_limit" and out.nodes >= 3
    assert out.bound <= ref.objective * (1 + 1e-9)
    if out.x is not None:
        assert out.gap == pytest.approx((out.objective - out.bound) / out.objective, rel=1e-12)
        assert out.objective >= ref.objective * (1 - 1e-9)


def test_nodes_closed_by_the_gap_are_opened_again_when_the_incumbent_no_longer_covers_them():
    """With mip_rel_gap <= 1 a better incumbent covers every node a worse one closed; above 1 it may not."""
    from uavtraj.milp.disjunctive import _Certificate

    cert = _Certificate(SolverOptions(mip_rel_gap=2.0, mip_abs_gap=0.0))
    cert.offer(100.0, 100.0, np.zeros(1))                    # closes nodes of value >= 100 - 200
    assert cert.prunes(-90.0) and not cert.prunes(-110.0)
    cert.park(-90.0, "a")
    cert.park(-30.0, "b")
    cert.park(100.0, "c")                                    # reaches the incumbent: proves nothing, not kept
    assert cert.bound() == -90.0
    cert.offer(20.0, 20.0, np.ones(1))                       # now only nodes of value >= 20 - 40 are covered
    assert cert.reopen() == ["a", "b"] and cert.bound() == 20.0
    out = cert.outcome("", (), 0.0, 0, 0)
    assert out.status == "optimal" and out.bound == 20.0 and out.gap == 0.0
    cert.park(-5.0, "d")
    out = cert.outcome("node_limit", [10.0], 0.0, 0, 0)     # stopped with a node of value 10 open
    assert out.status == "node_limit" and out.bound == -5.0 and out.gap == pytest.approx(1.25)
    # a relative gap <= 1: the threshold incumbent - tolerance never rises, nothing is opened again
    cert = _Certificate(SolverOptions(mip_rel_gap=0.1, mip_abs_gap=0.0))
    cert.offer(100.0, 100.0, np.zeros(1))
    cert.park(91.0, "a")
    cert.offer(95.0, 95.0, np.zeros(1))
    assert cert.reopen() == [] and cert.bound() == 91.0


# -- the mirror symmetry -------------------------------------------------------------------
@pytest.mark.parametrize("shift", [1e-5, 1e-3])
def test_mirror_is_not_found_across_a_tiny_asymmetry(shift):
    """A box moved by 10 um or 1 mm off the axis is not symmetric (a tolerance of 1e-7 x 28 km
    would take the millimetre for a symmetry)."""
    assert mirror(_example_1(3, 20, 2.0, shift_y=shift)[0]) is None


def test_mirror_checks_every_number_of_the_model():
    pb, _ = _example_1(3, 20, 2.0)
    lay = pb.layout
    assert mirror(pb) == (1, 14000.0)
    # a column bound of one y coordinate, within the reachable set
    pb.base.ub[lay.s[0, 7, 1]] -= 1e-6
    assert mirror(pb) is None
    pb.base.ub[lay.s[0, 7, 1]] += 1e-6
    assert mirror(pb) == (1, 14000.0)
    # the same change on an x coordinate maps onto itself: still a symmetry of the y reflection
    pb.base.ub[lay.s[0, 7, 0]] -= 1.0
    assert mirror(pb) == (1, 14000.0)
    # one wall of one group of the disjunction
    d = pb.disjunctions[0]
    rhs = np.array(d.rhs)
    d.rhs = rhs.copy()
    d.rhs[5, 2] += 1e-6
    assert mirror(pb) is None
    d.rhs = rhs
    assert mirror(pb) == (1, 14000.0)
    # a soft disjunction is not handled: no symmetry is claimed
    pb.add(C.boxes(pb.layout, np.array([[40000.0, 41000.0, 13000.0, 15000.0]]), soft="radius", weight=1.0))
    assert mirror(pb) is None


# -- HiGHS through its public API -----------------------------------------------------------
def test_highs_instances_print_nothing_and_use_the_public_api():
    """A fresh process that solves a MILP and a node LP writes nothing to its standard output."""
    import subprocess
    import sys

    code = ("import numpy as np\n"
            "from uavtraj.milp import TrajectoryProblem\n"
            "from uavtraj.milp.constraints import boxes\n"
            "pb = TrajectoryProblem(np.array([[0.0, 0.0, 100.0, 0.0]]), np.array([[3000.0, 0.0, 0.0, 0.0]]), "
            "N=20, dt=1.0, v_max=300.0, a_max=10.0)\n"
            "pb.add(boxes(pb.layout, np.array([[1000.0, 2000.0, -500.0, 500.0]])))\n"
            "a, b = pb.solve(method='highs'), pb.solve(method='disjunctive')\n"
            "assert a.status == b.status == 'optimal'\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr
    assert r.stdout == ""
    import uavtraj.milp._highs as hm
    import uavtraj.milp._node_lp as nm
    import uavtraj.milp.disjunctive as dm

    for mod in (hm, nm, dm):
        src = open(mod.__file__, encoding="utf-8").read()
        assert "_core" not in src and "_Highs" not in src


def test_row_low_is_the_min_of_row_range():
    from uavtraj.milp.model import Disjunction

    rng = np.random.default_rng(3)
    G, K, L, n = 6, 4, 3, 10
    cols = rng.integers(0, n, (G, K, L))
    vals = rng.normal(size=(G, K, L))
    lb = rng.uniform(-5, 0, n)
    ub = lb + rng.uniform(0, 5, n)
    for reach in (None, (rng.normal(size=(G, K)), rng.normal(size=(G, K)) + 3)):
        d = Disjunction("box", cols, vals, rng.normal(size=(G, K)), reach=reach)
        assert np.array_equal(d.row_low(lb, ub), d.row_range(lb, ub)[0])


def test_possible_answers_follow_the_node_and_the_base_bounds():
    """The kept answers of Propagator.possible are those of a fresh computation, also after the base
    bounds it shares with the search are tightened in place (as the symmetry cut does)."""
    from benchmarks._rhc_baseline import BaselinePropagator
    from uavtraj.milp._propagation import Propagator

    pb, _ = _example_1(1, 30, 2.0)
    pb.add(C.min_speed(pb.layout, np.array([100.0]), 8))         # rows on the velocity columns
    fams = pb.disjunctions
    lb, ub = pb.base.lb.copy(), pb.base.ub.copy()
    prop = Propagator(pb, fams, lb, ub)
    fresh = BaselinePropagator(pb, fams, lb, ub)
    plo, phi = prop.root()
    first = prop.possible(plo, phi)
    assert prop.possible(plo, phi) is first                      # kept
    phi2 = phi.copy()
    phi2[0, 5:, 1] = plo[0, 5:, 1] + 1.0                          # a node with tighter y bounds
    tight = prop.possible(plo, phi2)
    assert any(not np.array_equal(a, b) for a, b in zip(tight, first))
    for a, b in zip(tight, fresh.possible(plo, phi2)):
        assert np.array_equal(a, b)
    j, k = int(pb.layout.s[0, 10, 2]), int(pb.layout.s[0, 10, 3])
    lb[[j, k]], ub[[j, k]] = -1.0, 1.0                            # the base bounds change in place: v = 0 at step 10
    changed = prop.possible(plo, phi)
    assert any(not np.array_equal(a, b) for a, b in zip(changed, first))   # a stale answer would be caught
    for a, b in zip(changed, fresh.possible(plo, phi)):
        assert np.array_equal(a, b)


@pytest.mark.parametrize("seed", range(6))
def test_split_product_and_row_drop_equal_the_sparse_algebra(seed):
    """NodeLp's written-out A T (_times_split), T x (_unsplit) and the dropped rows against scipy's products."""
    import scipy.sparse as sp

    from uavtraj.milp._node_lp import NodeLp, _times_split

    rng = np.random.default_rng(seed)
    m, n, k = 40, 30, 6
    A = sp.random(m, n, density=0.2, random_state=rng, format="csc")
    A.data = np.round(A.data * 8 - 4)                    # small integers: some pair sums are exactly zero
    A.eliminate_zeros()
    sc, wc = rng.permutation(n)[: 2 * k].reshape(2, k)
    T = sp.csc_matrix((np.concatenate([np.ones(n), -np.ones(k), np.ones(k)]),
                       (np.concatenate([np.arange(n), sc, wc]), np.concatenate([np.arange(n), wc, sc]))), shape=(n, n))
    ref, got = (A @ T).tocsc(), _times_split(A, sc, wc)
    ref.sort_indices()
    assert got.has_sorted_indices and np.all(got.data != 0)
    assert np.array_equal(ref.indptr, got.indptr) and np.array_equal(ref.indices, got.indices)
    assert np.array_equal(ref.data, got.data)
    lp = NodeLp.__new__(NodeLp)
    t0 = rng.normal(size=n)
    lp.split = (sc, wc, None, None, t0, None, None)
    x = rng.normal(size=n)
    assert np.array_equal(lp._unsplit(x), T @ x + t0)
    # _kept_rows and _stack against the CSR arithmetic and the row slicing they replace
    lb, ub = -rng.uniform(0, 5, n), rng.uniform(0, 5, n)
    ub[rng.choice(n, 3)] = np.inf
    m0 = m - 1                                            # the last row is a disjunction's: never dropped
    Ar = A.tocsr()[:m0]
    pos, neg = Ar.maximum(0), Ar.minimum(0)
    fu, fl = np.where(np.isfinite(ub), ub, 1e300), np.where(np.isfinite(lb), lb, -1e300)
    hi, lo = pos @ fu + neg @ fl, pos @ fl + neg @ fu
    rl = np.where(rng.random(m) < 0.3, -np.inf, np.concatenate([lo, [0.0]]) - rng.integers(0, 2, m))
    ru = np.where(rng.random(m) < 0.3, np.inf, np.concatenate([hi, [0.0]]) + rng.integers(-1, 2, m))
    lp.rl, lp.ru = rl.copy(), ru.copy()
    lp.row_of = [np.array([[m - 1]])]
    red = ((hi <= ru[:m0] + 1e-9 * np.maximum(1.0, np.abs(ru[:m0])))
           & (lo >= rl[:m0] - 1e-9 * np.maximum(1.0, np.abs(rl[:m0]))) & (np.abs(hi) < 1e299) & (np.abs(lo) < 1e299))
    red |= ~np.isfinite(rl[:m0]) & ~np.isfinite(ru[:m0])
    keep = np.concatenate([~red, [True]])
    assert 0 < red.sum() < m0                             # the case drops some rows and keeps others
    Ab, D = A.tocsr()[:m0].tocsc(), A.tocsr()[m0:].tocsc()
    assert np.array_equal(lp._kept_rows(Ab, lb, ub, m0), ~red)
    B = NodeLp._stack(Ab, ~red, D)
    want = A.tocsr()[keep].tocsc()
    want.sort_indices()
    assert np.array_equal(B.indptr, want.indptr) and np.array_equal(B.indices, want.indices)
    assert np.array_equal(B.data, want.data) and np.array_equal(lp.ru, ru[keep]) and np.array_equal(lp.rl, rl[keep])
    assert lp.row_of[0][0, 0] == int(keep.sum()) - 1


@pytest.mark.parametrize("seed", range(4))
def test_flat_groups_choose_what_the_family_loop_chooses(seed):
    """_worst and _units over _FlatGroups (all families in one array) against the loop over the
    families, on random points and node bounds of a two-UAV problem with hard boxes (one term per
    row), soft collisions and minimum speeds (two terms)."""
    from uavtraj.milp.disjunctive import _Devices, _Search

    rng = np.random.default_rng(seed)
    s0 = np.array([[0.0, 0.0, 150.0, 0.0], [0.0, 3000.0, 150.0, -20.0]])
    sf = np.array([[9000.0, 3000.0, 0.0, 0.0], [9000.0, 0.0, 0.0, 0.0]])
    pb = TrajectoryProblem(s0, sf, N=12, dt=2.0, v_max=300.0, a_max=10.0, n_speed=8, n_accel=8)
    pb.add(C.boxes(pb.layout, np.array([[2000.0, 4000.0, 500.0, 2500.0], [5000.0, 6000.0, -1000.0, 800.0]])))
    pb.add(C.collisions(pb.layout, (600.0, 600.0), soft=True, weight=0.5))
    pb.add(C.min_speed(pb.layout, np.array([100.0, 100.0]), 8))
    search = _Search(pb, SolverOptions(), _Devices(), tol=1e-6, plunge=0)
    assert search.flat is not None and search.flat.n == sum(int(t.sum()) for t in search.nontrivial) > 0
    groups = [(f, int(g)) for f, t in enumerate(search.nontrivial) for g in np.flatnonzero(t)]
    assert len({f for f, _ in groups}) == 3
    lo = np.where(np.isfinite(search.lb), search.lb, -1e4)
    hi = np.where(np.isfinite(search.ub), search.ub, 1e4)
    plo0, phi0 = search.prop.root()
    flat, branched, with_units, closed = search.flat, set(), 0, 0
    for _ in range(40):
        x = rng.uniform(lo, hi)
        pick = rng.random(len(groups)) < 0.3
        forced_groups = {gr for gr, p in zip(groups, pick) if p}
        forced = tuple((f, g, int(rng.integers(0, search.fams[f].shape[1]))) for f, g in sorted(forced_groups))
        a = search._worst(x, forced_groups)
        search.flat = None
        b = search._worst(x, forced_groups)
        search.flat = flat
        assert a == b
        branched.add(a[0])
        # node bounds: a random sub-box of the root's position bounds
        t = np.sort(rng.uniform(0, 1, (2,) + plo0.shape), axis=0)
        plo, phi = plo0 + t[0] * (phi0 - plo0), plo0 + t[1] * (phi0 - plo0)
        u = search._units(forced, plo, phi)
        search.flat = None
        v = search._units(forced, plo, phi)
        search.flat = flat
        assert u == v
        with_units += bool(u)
        closed += u is None
    assert len(branched - {-1}) >= 2 and with_units > 0 and closed > 0   # the draws reach every branch of both
