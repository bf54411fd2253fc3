r"""Branch and bound over disjunctions, with HiGHS linear programs at the nodes.

The MILPs of chapter 4 are a convex (LP) trajectory model plus groups of the form "at
least one of these ``K`` rows holds".  HiGHS' branch and bound branches on the big-M
binaries one at a time, and the branch ``b = 1`` barely changes the LP.  Here each node
*forces* one alternative of a group — ``K`` children, each a plain LP with one more row
and no big-M at all — and groups that are not forced are left out of the LP with their
soft variables at their best values (a relaxation).  A node whose LP solution satisfies
every group that is not forced is feasible for the MILP and its LP value is its cost, so
the search proves optimality exactly as a MILP solver does (best-first, pruning by bound,
stopping at the relative gap ``mip_rel_gap``):

1. solve the node LP; close the node if infeasible;
2. find the group most violated by the LP solution; none: a feasible plan (a new
   incumbent when cheaper);
3. else close the node if its value is within the gap of the incumbent, or push one child
   per alternative of that group that the state bounds allow.

**The certificate claims only what was proved.**  A node closed by the gap (its value is
below the incumbent but within ``max(mip_rel_gap |incumbent|, mip_abs_gap)`` of it) may
still hold a cheaper plan, so it is kept with its value: the reported ``bound`` is the
least value among the incumbent, the open nodes and the nodes closed by the gap, and the
gap is computed from it.  When the search ends, the closed nodes that the final
incumbent no longer covers are opened again (with ``mip_rel_gap <= 1`` there are none:
``incumbent - max(mip_rel_gap |incumbent|, mip_abs_gap)`` never rises as the incumbent
improves), so ``"optimal"`` means
``incumbent - bound <= max(mip_rel_gap |incumbent|, mip_abs_gap)`` with ``bound`` a proven
lower bound; the node budget reports ``"node_limit"`` and the wall-clock limit
``"time_limit"``, each with the bound of the nodes left.

Integer columns of the base model itself (the waypoint visits of 4.7) stay integer, so
the nodes are then small MILPs.  They are solved to a zero gap and the node's value used
as a bound is HiGHS' dual bound of the node problem, never its incumbent.

The first node of a warm start (the shifted previous plan) forces, for every group the
guess violates, the alternative the guess is closest to, which usually gives the
incumbent at once.  Infeasibility, time limits and errors come back as statuses.

:func:`solve_disjunctive` (the default) adds exact devices, each of which leaves the
optimal cost unchanged (``tests/test_milp_disjunctive.py`` checks each against HiGHS'
MILP on the plain big-M model), measured on Example 1 (``benchmarks/bench_milp.py``):

* one node LP for the whole search (:class:`_NodeLp`): every alternative's row is in it
  with an infinite bound until forced, so a node is a few bound changes and a dual
  simplex from its parent's basis (Devex weights, row-switch pricing), never a rebuild;
* the 1-norm slacks as a variable split (:math:`z - z_f = p - q`, cost :math:`p + q`) and
  the rows implied by the reachable bounds dropped: 40 % fewer rows;
* node bound propagation along the path (:class:`_Propagator`): a forced wall bounds the
  positions at every step, so alternatives that cannot hold are not branched on and a
  group left with one alternative is forced;
* mirror symmetry (:func:`mirror`): if reflecting about an axis maps every row, column
  bound, cost coefficient and disjunction of the model onto the model (checked on the
  model's data), one coordinate at one step is bounded to its side of the axis;
* children solved as soon as their parent is branched and queued by their own values
  (best-first).

The first implementation, which built and solved every node LP from scratch, is kept as
``solve_disjunctive(..., persistent=False)`` for the benchmark.

Examples
--------
>>> import numpy as np
>>> from uavtraj.milp import TrajectoryProblem
>>> from uavtraj.milp.constraints import boxes
>>> pb = TrajectoryProblem(np.array([[0.0, 0.0, 100.0, 0.0]]), np.array([[3000.0, 0.0, 0.0, 0.0]]),
...                        N=20, dt=1.0, v_max=300.0, a_max=10.0)
>>> pb.add(boxes(pb.layout, np.array([[1000.0, 2000.0, -500.0, 500.0]])))
>>> a, b = pb.solve(method="disjunctive"), pb.solve(method="highs")
>>> a.status, bool(abs(a.objective - b.objective) <= 1e-4 * abs(b.objective))
('optimal', True)
>>> bool(a.bound <= a.objective and a.objective - a.bound <= 1e-4 * a.objective)
True
"""

from __future__ import annotations

import heapq
import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ._highs import SolveOutcome, SolverOptions, SparseMilp, remaining, solve

__all__ = ["solve_disjunctive", "DisjunctiveOutcome", "mirror"]


@dataclass
class DisjunctiveOutcome:
    """Result of :func:`solve_disjunctive` (the fields of :class:`~uavtraj.milp._highs.SolveOutcome`).

    Attributes
    ----------
    status : str
        ``"optimal"`` (``objective - bound <= max(mip_rel_gap |objective|, mip_abs_gap)``,
        proved), ``"node_limit"`` (the node budget stopped the search), ``"time_limit"``
        (the wall-clock limit did), ``"error"`` (a node LP failed), ``"infeasible"``.
    x : ndarray or None
        Base-column values of the incumbent.
    objective : float
        Cost of the incumbent (nan without one), in the units of the model's cost.
    bound : float
        Proven lower bound of the optimal cost: the least value among the incumbent, the
        open nodes and the nodes closed by the gap (``inf`` when infeasible).
    gap : float
        ``(objective - bound) / max(|objective|, 1e-9)`` (nan without an incumbent).
    time : float
        Wall-clock time [s].
    nodes, lps : int
        Nodes and node problems solved.
    message : str
    """

    status: str
    x: np.ndarray | None
    objective: float
    bound: float
    gap: float
    time: float
    nodes: int
    lps: int
    message: str = ""


class _Certificate:
    """The incumbent of a search and what has been proved about the optimum.

    ``park`` keeps a node closed by the gap with its value (a lower bound of every plan
    in its subtree); ``reopen`` hands back, once the search is over, the kept nodes that
    the final incumbent no longer covers (only a relative gap above 1 leaves any: the
    threshold ``incumbent - tolerance`` is non-decreasing in the incumbent otherwise);
    ``closed`` is the least bound of nodes closed with a plan whose own bound is below that
    plan's cost (integer node problems, by HiGHS' tolerances).  ``bound(open)`` is then a
    proven lower bound of the optimum.
    """

    def __init__(self, options: SolverOptions) -> None:
        self.rel, self.abs = float(options.mip_rel_gap), float(options.mip_abs_gap)
        self.incumbent, self.x = np.inf, None
        self.closed = np.inf
        self.parked: list[tuple] = []
        self.n_parked = 0
        self._count = 0

    def tolerance(self) -> float:
        """Allowed excess of the incumbent over the optimum, in the units of the cost."""
        return max(self.rel * abs(self.incumbent), self.abs)

    def prunes(self, bound: float) -> bool:
        """Whether a node of value ``bound`` cannot hold a plan better than the incumbent by more than the gap."""
        return bool(np.isfinite(self.incumbent) and bound >= self.incumbent - self.tolerance())

    def park(self, bound: float, entry) -> None:
        """Keep a node closed by the gap (a no-op when its value reaches the incumbent)."""
        if bound < self.incumbent:
            heapq.heappush(self.parked, (bound, self._count, entry))
            self._count += 1
            self.n_parked += 1

    def offer(self, cost: float, bound: float, x: np.ndarray) -> None:
        """A node whose solution is a plan of ``cost``; its own proven value is ``bound`` (<= cost)."""
        if cost < self.incumbent:
            self.incumbent, self.x = float(cost), x
        self.closed = min(self.closed, float(bound))

    def reopen(self) -> list:
        """The kept nodes whose value is no longer within the gap of the incumbent (removed from the pool)."""
        out = []
        while self.parked and not self.prunes(self.parked[0][0]):
            out.append(heapq.heappop(self.parked)[2])
        return out

    def bound(self, open_bounds=()) -> float:
        """Least value among the incumbent, the kept nodes, ``closed`` and ``open_bounds``."""
        vals = [self.incumbent, self.closed] + list(open_bounds)
        if self.parked:
            vals.append(self.parked[0][0])
        return float(min(vals))

    def outcome(self, stopped: str, open_bounds, elapsed: float, nodes: int, lps: int,
                message: str = "") -> DisjunctiveOutcome:
        """The outcome: ``stopped`` ("" when the search ran out of nodes, else the status of what
        ended it: ``"node_limit"``, ``"time_limit"``, ``"error"``) with ``open_bounds`` left."""
        if self.x is None:
            if not stopped:
                return DisjunctiveOutcome("infeasible", None, np.nan, np.inf, np.nan, elapsed, nodes, lps, message)
            return DisjunctiveOutcome(stopped, None, np.nan, self.bound(open_bounds), np.nan, elapsed, nodes, lps,
                                      f"{stopped} before an incumbent" + ("; " + message if message else ""))
        lb = self.bound(open_bounds if stopped else ())
        gap = max(self.incumbent - lb, 0.0) / max(abs(self.incumbent), 1e-9)
        status = stopped or "optimal"
        if status == "optimal" and not self.incumbent - lb <= self.tolerance():
            status = "error"               # only integer node problems closed within HiGHS' tolerances can leave this
            message = "the gap is not proved within the tolerance" + ("; " + message if message else "")
        return DisjunctiveOutcome(status, self.x, self.incumbent, lb, float(gap), elapsed, nodes, lps, message)


def _limit(options: SolverOptions, t0: float, nodes: int) -> str:
    """The limit that ends the search before another node ("" if none): the node budget first."""
    if options.node_limit and nodes >= options.node_limit:
        return "node_limit"
    return "time_limit" if remaining(options, t0) <= 0 else ""


def _lp_failed(options: SolverOptions, t0: float) -> str:
    """Status of a search ended by a node problem without an answer: the clock, or an error."""
    return "time_limit" if remaining(options, t0) <= 0 else "error"


def _solve_rebuild(problem, options: SolverOptions = SolverOptions(), *, start: np.ndarray | None = None,
                   tol: float = 1e-6, plunge: int = 25) -> DisjunctiveOutcome:
    """The first disjunctive branch and bound: every node problem built and solved from scratch.

    Kept as the reference of the benchmark (``solve_disjunctive(..., persistent=False)``);
    its certificate is that of :func:`solve_disjunctive`.

    Parameters
    ----------
    problem : TrajectoryProblem
    options : SolverOptions
        ``time_limit`` [s], ``mip_rel_gap``, ``mip_abs_gap`` (cost units), ``node_limit``.
    start : ndarray, optional
        Base-column guess (states at least) used to dive for a first incumbent.
    tol : float
        Violation tolerance of a group [m or m/s].
    plunge : int
        Nodes searched depth-first (closest alternative first) for a first incumbent before
        the search turns best-first.

    Returns
    -------
    DisjunctiveOutcome
    """
    t0 = time.perf_counter()
    base = problem.base.build()
    fams = problem.disjunctions
    lb, ub = problem.base.lb, problem.base.ub
    n = base.n_vars
    # per family: groups that always hold (never needed) and alternatives the bounds allow
    trivial = [d.always_satisfied(lb, ub) for d in fams]
    possible = []
    for d in fams:
        lo, _ = d.row_range(lb, ub)
        lo = lo + (np.minimum(d.m_coef, 0.0) if d.m_slot is not None else 0.0)
        possible.append(lo - d.rhs <= 1e-9)
    const = float(sum(np.sum(d.best_offset()) for d in fams))
    A0 = base.A.tocsr()
    lps = 0

    def node_lp(forced: tuple) -> tuple[float, float, np.ndarray | None]:
        """(proven value, cost of the solution, base-column solution) of a node.

        The value is ``inf`` for an infeasible node and nan when the solve gave no answer.
        A node problem with integer columns is solved to a zero gap and its value is
        HiGHS' dual bound."""
        nonlocal lps
        lps += 1
        if not forced:
            milp = SparseMilp(base.c, base.lb, base.ub, base.A, base.rl, base.ru, base.integer, base.offset)
            extra_off = 0.0
        else:
            rows, cols, vals, rhs, mc, mcost = [], [], [], [], [], []
            extra_off = 0.0
            nm = 0
            for r, (f, g, k) in enumerate(forced):
                d = fams[f]
                L = d.cols.shape[2]
                rows.append(np.full(L, r))
                cols.append(d.cols[g, k])
                vals.append(d.vals[g, k])
                rhs.append(d.rhs[g, k])
                if d.m_slot is not None and d.m_slot[k] >= 0:
                    s = d.m_slot[k]
                    rows.append(np.array([r]))
                    cols.append(np.array([n + nm]))
                    vals.append(np.array([d.m_coef[g, k]]))
                    mcost.append(d.m_cost[g, s])
                    extra_off -= min(d.m_cost[g, s], 0.0)     # this slot is now a variable, not its best value
                    nm += 1
            R = len(forced)
            E = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(R, n + nm))
            A = sp.vstack([sp.hstack([A0, sp.csr_matrix((A0.shape[0], nm))]), E]).tocsc()
            milp = SparseMilp(np.concatenate([base.c, mcost]), np.concatenate([base.lb, np.zeros(nm)]),
                              np.concatenate([base.ub, np.ones(nm)]), A, np.concatenate([base.rl, np.full(R, -np.inf)]),
                              np.concatenate([base.ru, rhs]), np.concatenate([base.integer, np.zeros(nm, bool)]),
                              base.offset)
        secs = remaining(options, t0)
        if secs <= 0:
            return np.nan, np.nan, None
        node_opts = SolverOptions(time_limit=None if secs == np.inf else max(secs, 1e-3), mip_rel_gap=0.0,
                                  mip_abs_gap=0.0, threads=options.threads, random_seed=options.random_seed,
                                  presolve=options.presolve)
        out: SolveOutcome = solve(milp, node_opts)
        if out.status != "optimal" or out.x is None:
            return (np.inf if out.status == "infeasible" else np.nan), np.nan, None
        shift = const + extra_off
        value = min(out.bound, out.objective) if not np.isnan(out.bound) else -np.inf
        return value + shift, out.objective + shift, out.x[:n]

    def worst(x: np.ndarray, forced_set: set) -> tuple[int, int, float]:
        """(family, group, violation) of the most violated free group, or (-1, -1, 0)."""
        best = (-1, -1, 0.0)
        for f, d in enumerate(fams):
            v = np.min(d.violation(x), axis=1)
            v[trivial[f]] = -np.inf
            for (ff, g, _) in forced_set:
                if ff == f:
                    v[g] = -np.inf
            if v.size:
                g = int(np.argmax(v))
                if v[g] > max(tol, best[2]):
                    best = (f, g, float(v[g]))
        return best

    def children(forced: tuple, x: np.ndarray, f: int, g: int) -> list[tuple]:
        d = fams[f]
        viol = d.violation(x)[g]
        order = np.argsort(viol)            # closest alternative first
        return [forced + ((f, g, int(k)),) for k in order if possible[f][g, k]]

    cert = _Certificate(options)

    def closest(point: np.ndarray, f: int, g: int) -> int | None:
        ks = [k for k in np.argsort(fams[f].violation(point)[g]) if possible[f][g, k]]
        return int(ks[0]) if ks else None

    # Until a first incumbent exists (at most `plunge` nodes) the search goes depth-first, closest
    # alternative first; then it is best-first by bound (ties: deepest first).
    stack: list[tuple] = [(-np.inf, 0, ())]
    if start is not None:
        warm = []
        for f, d in enumerate(fams):
            bad = np.flatnonzero((np.min(d.violation(start), axis=1) > tol) & ~trivial[f])
            for g in bad:
                k = closest(start, f, int(g))
                if k is not None:
                    warm.append((f, int(g), k))
        if warm:
            stack.append((-np.inf, len(warm), tuple(warm)))      # tried first
    heap: list[tuple] = []
    counter = 0
    nodes = 0
    stopped = ""
    left: list[float] = []                  # values of the nodes taken but not finished when a limit stops

    def open_bounds() -> list[float]:
        return [h[0] for h in heap] + [s_[0] for s_ in stack] + left

    while True:
        while stack or heap:
            stopped = _limit(options, t0, nodes)
            if stopped:
                break
            if stack and not np.isfinite(cert.incumbent) and nodes < plunge:
                bound, depth, forced = stack.pop()
            else:
                if stack:                       # first incumbent found: the rest of the plunge joins the heap
                    for b_, d_, f_ in stack:
                        heapq.heappush(heap, (b_, -d_, counter, f_))
                        counter += 1
                    stack = []
                bound, negdepth, _, forced = heapq.heappop(heap)
                depth = -negdepth
            if cert.prunes(bound):
                cert.park(bound, (bound, depth, forced))
                continue
            value, cost, x = node_lp(forced)
            nodes += 1
            if x is None:
                if np.isnan(value):             # time limit or solver error inside the node problem
                    stopped = _lp_failed(options, t0)
                    left = [bound]
                    break
                continue
            f, g, _ = worst(x, set(forced))
            if f < 0:
                cert.offer(cost, value, x)
                continue
            if cert.prunes(value):
                cert.park(value, (value, depth, forced))
                continue
            kids = children(forced, x, f, g)
            if not np.isfinite(cert.incumbent) and nodes < plunge:
                for ch in reversed(kids):       # closest alternative on top
                    stack.append((value, depth + 1, ch))
            else:
                for ch in kids:
                    heapq.heappush(heap, (value, -(depth + 1), counter, ch))
                    counter += 1
        back = [] if stopped else cert.reopen()
        if not back:
            break
        for b_, d_, f_ in back:                 # closed by the gap of an incumbent since improved
            heapq.heappush(heap, (b_, -d_, counter, f_))
            counter += 1
    return cert.outcome(stopped, open_bounds(), time.perf_counter() - t0, nodes, lps,
                        f"{cert.n_parked} nodes closed by the gap")


class _NodeLp:
    """One HiGHS LP for the whole search: the base model plus every row of every group, inactive until forced.

    Forcing alternative ``k`` of group ``g`` sets the upper bound of its row to ``beta``
    (and frees the group's soft variable from its best value to ``[0, 1]``); releasing it
    sets the bound back to ``+inf``.  The LP is never rebuilt, so each node starts the
    dual simplex from the basis of the node solved before it (or from a stored basis).
    """

    def __init__(self, problem, fams, trivial, options: SolverOptions, *, split: bool = True,
                 drop_redundant: bool = True) -> None:
        import highspy

        base = problem.base.build()
        self.n = base.n_vars
        self.integer = bool(base.n_integer)
        A0 = base.A.tocsr()
        m0 = A0.shape[0]
        rows, cols, vals = [], [], []
        rl, ru = [], []
        c_soft, lb_soft, ub_soft = [], [], []
        self.row_of: list[np.ndarray] = []        # (G, K) LP row of each alternative (-1: trivial group)
        self.col_of: list[np.ndarray] = []        # (G, S) LP column of each soft variable
        self.rhs: list[np.ndarray] = []
        self.best: list[np.ndarray] = []
        r_next, c_next = m0, self.n
        for f, d in enumerate(fams):
            G, K = d.shape
            S = d.n_soft
            keep = np.flatnonzero(~trivial[f])
            row = np.full((G, K), -1, dtype=np.int64)
            row[keep] = r_next + np.arange(keep.size * K).reshape(-1, K)
            col = np.full((G, max(S, 1)), -1, dtype=np.int64)
            if S:
                col[keep] = c_next + np.arange(keep.size * S).reshape(-1, S)
                best = d.m_best()
                c_soft.append(d.m_cost[keep].ravel())
                lb_soft.append(best[keep].ravel())
                ub_soft.append(best[keep].ravel())
                c_next += keep.size * S
            L = d.cols.shape[2]
            rr = np.broadcast_to(row[keep][..., None], (keep.size, K, L))
            rows.append(rr.ravel())
            cols.append(d.cols[keep].ravel())
            vals.append(d.vals[keep].ravel())
            if S:
                slot = np.maximum(d.m_slot, 0)
                has = np.broadcast_to(d.m_slot >= 0, (keep.size, K))
                rows.append(row[keep][has])
                cols.append(col[keep][:, slot][has])
                vals.append(d.m_coef[keep][has])
            rl.append(np.full(keep.size * K, -np.inf))
            ru.append(np.full(keep.size * K, np.inf))
            r_next += keep.size * K
            self.row_of.append(row)
            self.col_of.append(col)
            self.rhs.append(np.asarray(d.rhs))
            self.best.append(d.m_best() if S else np.zeros((G, 0)))
        n_all, m_all = c_next, r_next
        coo = A0.tocoo()
        R = np.concatenate([coo.row] + rows)
        Cc = np.concatenate([coo.col] + cols)
        V = np.concatenate([coo.data] + vals)
        nz = V != 0.0
        A = sp.csc_matrix((V[nz], (R[nz], Cc[nz])), shape=(m_all, n_all))
        A.sum_duplicates()
        cat = (lambda a, parts: np.concatenate([a] + parts) if parts else a)
        c = cat(base.c, c_soft)
        lb = cat(base.lb, lb_soft)
        ub = cat(base.ub, ub_soft)
        self.rl = cat(base.rl, rl)
        self.ru = cat(base.ru, ru)
        self.offset = float(base.offset) + float(sum(np.sum(d.best_offset()[trivial[f]]) for f, d in enumerate(fams)))
        self.split = None
        if split:
            A, c, lb, ub = self._split(problem, A, c, lb, ub)
        if drop_redundant:
            A = self._drop_redundant(A, lb, ub, m0)
        n_all, m_all = A.shape[1], A.shape[0]
        from ._highs import _new_highs

        h = _new_highs()
        h.setOptionValue("output_flag", False)
        h.setOptionValue("threads", int(options.threads))
        h.setOptionValue("random_seed", int(options.random_seed))
        h.setOptionValue("presolve", "off")             # the LP is changed and re-solved, never rebuilt
        h.setOptionValue("simplex_strategy", 1)        # dual simplex: every node changes bounds only
        # measured on Example 1 (benchmarks/bench_milp.py): Devex weights and row-switch pricing take
        # about half the time of the defaults (dual steepest edge, row/column switch) from a warm basis
        h.setOptionValue("simplex_dual_edge_weight_strategy", 1)
        h.setOptionValue("simplex_price_strategy", 2)
        if self.integer:          # node problems with integer columns: their values are used as bounds
            h.setOptionValue("mip_rel_gap", 0.0)
            h.setOptionValue("mip_abs_gap", 0.0)
        integ = np.zeros(n_all, dtype=np.int32)
        integ[: self.n] = base.integer
        st = h.passModel(n_all, m_all, int(A.nnz), int(highspy.MatrixFormat.kColwise), int(highspy.ObjSense.kMinimize),
                         self.offset, c, lb, ub, self.rl, self.ru, A.indptr.astype(np.int32),
                         A.indices.astype(np.int32), A.data.astype(float), integ)
        if st == highspy.HighsStatus.kError:
            raise RuntimeError("HiGHS rejected the node LP")
        self.h, self.hs = h, highspy
        self.n_all = n_all
        self.forced: set = set()
        self.iterations = 0
        self.lp_time = 0.0

    def _split(self, problem, A, c, lb, ub):
        r"""Write each state and input with a 1-norm slack as :math:`z = z_f + p - q`, :math:`w = p + q`.

        ``p, q >= 0`` take the columns of ``z`` and ``w``; the two rows :math:`\pm(z - z_f) \le w`
        become :math:`-2q \le 0, -2p \le 0` (dropped as redundant), so the LP loses two rows
        per slack.  With positive weights an optimum has :math:`pq = 0` and the same cost
        (eq. 4.8.30 as a variable split); ``p, q`` get bounds that keep :math:`z` exactly in
        its interval.
        """
        if problem.w is None:
            return A, c, lb, ub
        lay = problem.layout
        sc = np.concatenate([lay.s[:, 1:].ravel(), lay.u.ravel()])
        wc = np.concatenate([problem.w.ravel(), problem.v.ravel()])
        target = np.concatenate([np.broadcast_to(problem.s_final[:, None, :], lay.s[:, 1:].shape).ravel(),
                                 np.zeros(lay.u.size)])
        Ac = A.tocsc()
        if not (np.all(np.diff(Ac.indptr)[wc] == 2) and np.all(c[sc] == 0) and np.all(c[wc] >= 0)):
            return A, c, lb, ub
        n = A.shape[1]
        rows = np.concatenate([np.arange(n), sc, wc])
        cols = np.concatenate([np.arange(n), wc, sc])
        vals = np.concatenate([np.ones(n), -np.ones(sc.size), np.ones(wc.size)])
        T = sp.csc_matrix((vals, (rows, cols)), shape=(n, n))     # x_old = T x_new + t0 (p in z's column, q in w's)
        t0 = np.zeros(n)
        t0[sc] = target
        shift = A @ t0
        A2 = (A @ T).tocsc()
        c2 = T.T @ c
        zlo, zhi = lb[sc].copy(), ub[sc].copy()
        self.split = (sc, wc, target, T, t0, zlo, zhi)
        lb2, ub2 = lb.copy(), ub.copy()
        self._pair_bounds(lb2, ub2, np.arange(sc.size))
        self.rl, self.ru = self.rl - shift, self.ru - shift
        for f in range(len(self.rhs)):
            row = self.row_of[f]
            ok = row >= 0
            r2 = np.array(self.rhs[f], dtype=float)
            r2[ok] = r2[ok] - shift[row[ok]]
            self.rhs[f] = r2
        return A2, c2, lb2, ub2

    def _pair_bounds(self, lb2, ub2, k) -> None:
        sc, wc, target, _, _, zlo, zhi = self.split
        lb2[sc[k]] = np.maximum(zlo[k] - target[k], 0.0)
        ub2[sc[k]] = np.maximum(zhi[k] - target[k], 0.0)
        lb2[wc[k]] = np.maximum(target[k] - zhi[k], 0.0)
        ub2[wc[k]] = np.maximum(target[k] - zlo[k], 0.0)

    def _drop_redundant(self, A, lb, ub, m0: int):
        """Remove base rows that hold for every point within the column bounds (exact)."""
        Ar = A.tocsr()[:m0]
        pos, neg = Ar.maximum(0), Ar.minimum(0)
        with np.errstate(invalid="ignore"):
            hi = pos @ np.where(np.isfinite(ub), ub, 1e300) + neg @ np.where(np.isfinite(lb), lb, -1e300)
            lo = pos @ np.where(np.isfinite(lb), lb, -1e300) + neg @ np.where(np.isfinite(ub), ub, 1e300)
        red = (hi <= self.ru[:m0] + 1e-9 * np.maximum(1.0, np.abs(self.ru[:m0]))) & \
              (lo >= self.rl[:m0] - 1e-9 * np.maximum(1.0, np.abs(self.rl[:m0])))
        red &= np.abs(hi) < 1e299
        red &= np.abs(lo) < 1e299
        red |= ~np.isfinite(self.rl[:m0]) & ~np.isfinite(self.ru[:m0])
        keep = np.concatenate([~red, np.ones(A.shape[0] - m0, bool)])
        self.rl, self.ru = self.rl[keep], self.ru[keep]
        nd = int(np.count_nonzero(red))
        for f in range(len(self.row_of)):
            r = self.row_of[f]
            self.row_of[f] = np.where(r >= 0, r - nd, -1)
        self.dropped = nd
        return A.tocsr()[keep].tocsc()

    def _set(self, items, on: bool) -> None:
        if not items:
            return
        rows, hi, scols, slo, shi = [], [], [], [], []
        for (f, g, k) in items:
            rows.append(self.row_of[f][g, k])
            hi.append(self.rhs[f][g, k] if on else np.inf)
            if self.best[f].shape[1]:
                for s, col in enumerate(self.col_of[f][g]):
                    scols.append(col)
                    slo.append(0.0 if on else self.best[f][g, s])
                    shi.append(1.0 if on else self.best[f][g, s])
        r = np.asarray(rows, dtype=np.int32)
        self.h.changeRowsBounds(r.size, r, np.full(r.size, -np.inf), np.asarray(hi, dtype=float))
        if scols:
            cc = np.asarray(scols, dtype=np.int32)
            self.h.changeColsBounds(cc.size, cc, np.asarray(slo, dtype=float), np.asarray(shi, dtype=float))

    def set_col_upper(self, col: int, value: float) -> None:
        """Tighten the upper bound of a base column [its units]."""
        if self.split is not None and np.any(self.split[0] == col):
            sc, wc = self.split[0], self.split[1]
            k = np.flatnonzero(sc == col)
            self.split[6][k] = np.minimum(self.split[6][k], value)
            lb2, ub2 = np.zeros(self.n_all), np.zeros(self.n_all)
            self._pair_bounds(lb2, ub2, k)
            idx = np.concatenate([sc[k], wc[k]]).astype(np.int32)
            self.h.changeColsBounds(idx.size, idx, lb2[idx], ub2[idx])
            return
        lp = self.h.getLp()
        lo = float(lp.col_lower_[col])
        self.h.changeColsBounds(1, np.array([col], dtype=np.int32), np.array([lo]), np.array([value], dtype=float))

    def solve(self, forced: tuple, time_limit: float, basis=None) -> tuple[float, float, np.ndarray | None]:
        """Proven value, cost of the solution and base-column solution of a node.

        The value is the LP's optimal value (``inf``: infeasible, ``nan``: no answer); with
        integer columns the node problem is solved to a zero gap and the value is HiGHS'
        dual bound (at most the cost of the solution)."""
        new = set(forced)
        self._set(self.forced - new, False)
        self._set(new - self.forced, True)
        self.forced = new
        h, K = self.h, self.hs.HighsModelStatus
        h.setOptionValue("time_limit", float(max(time_limit, 1e-3)) if np.isfinite(time_limit) else np.inf)
        if basis is not None:
            h.setBasis(basis)
        t = time.perf_counter()
        h.run()
        ms = h.getModelStatus()
        if ms not in (K.kOptimal, K.kInfeasible) and not self.integer:   # numerical trouble: once more from scratch
            h.clearSolver()
            h.run()
            ms = h.getModelStatus()
        self.lp_time += time.perf_counter() - t
        info = h.getInfo()
        self.iterations += max(int(info.simplex_iteration_count), 0)
        if ms == K.kInfeasible:
            return np.inf, np.inf, None
        if ms != K.kOptimal:
            return np.nan, np.nan, None
        x = np.asarray(h.getSolution().col_value, dtype=float)
        if self.split is not None:
            x = self.split[3] @ x + self.split[4]
        cost = float(info.objective_function_value)
        value = cost
        if self.integer:
            db = float(info.mip_dual_bound)
            value = min(cost, db) if not np.isnan(db) else -np.inf
        return value, cost, x[: self.n]

    def basis(self):
        return self.h.getBasis()


def mirror(problem, rtol: float | None = None) -> tuple[int, float] | None:
    r"""A reflection that maps the model onto itself, as ``(axis, c)``, or None.

    ``axis`` 1: :math:`y \to 2c - y,\ v_y \to -v_y,\ u_y \to -u_y` for every vehicle and
    step (axis 0: the same in x), with ``c`` the first vehicle's initial coordinate.  It is
    a symmetry when, on the data of the model that is solved (``problem.base.build()`` and
    the disjunctions),

    * every column it negates costs nothing (the cost and its offset are unchanged),
    * it maps every column's bounds onto the same column's bounds,
    * it maps the rows one-to-one onto the rows (coefficients and both bounds; a row and
      its negation with the bounds swapped are one constraint), and
    * it maps the groups of every disjunction one-to-one onto the groups of the same
      family, the alternatives of a group one-to-one onto the alternatives of its image.

    Rows are matched by sorting canonical records, and each matched pair is compared in
    every coefficient and bound, so a reported symmetry is a bijection of the model's data
    within the tolerance below, never a hash.  Soft disjunctions are not handled (None).

    Two numbers match when they are equal (infinities included) or differ by at most
    ``rtol * m``, ``m`` the magnitude of the operands of the mirrored number (for a row
    bound :math:`l - a\cdot t`: :math:`|l| + \sum_j |a_j t_j|`; for a coefficient: the
    row's largest; for a column bound :math:`t - u`: :math:`|t| + |u|`).  Every number of
    the model is computed in double precision from the scenario's data by products and
    sums, the longest the cumulative sums over the ``N`` steps of the reachable-state
    bounds, so a number and its mirror image computed along the mirrored path differ by
    at most about :math:`(N + 4)\,\varepsilon\, m` each (:math:`\varepsilon = 2^{-52}`).  The
    default :math:`r_{tol} = 16 (N + 4)\varepsilon` (5.6e-13 at ``N = 155``: 2e-8 m on
    Example 1's coordinates of 4e4 m) covers these rounding differences of both numbers
    with a margin of 8, and is far below any difference a model means (a box moved by a
    micrometre) and below HiGHS' primal feasibility tolerance (1e-7 on rows and bounds),
    so the plans the cut excludes have mirror images that HiGHS cannot tell from feasible.

    Then for any optimum :math:`z^*` its mirror image is an optimum too, and one of the two
    has :math:`y_{p,i} \le c` at any chosen vehicle ``p`` and step ``i``: adding that
    single bound changes the feasible set but not the optimal cost, and every lower bound
    proved with it is a lower bound of the problem without it.

    Parameters
    ----------
    problem : TrajectoryProblem
    rtol : float, optional
        Relative tolerance (default :math:`16 (N + 4)\varepsilon`).

    Returns
    -------
    (int, float) or None
        The axis (0: x, 1: y) and the coordinate of the mirror line [m].
    """
    if any(d.m_slot is not None for d in problem.disjunctions):
        return None
    if rtol is None:
        rtol = 16.0 * (problem.N + 4) * float(np.finfo(float).eps)
    lay = problem.layout
    base = problem.base.build()
    n = base.n_vars
    for axis in (1, 0):
        c = float(problem.s0[0, axis])
        sign = np.ones(n)
        shift = np.zeros(n)
        sign[lay.s[..., axis].ravel()] = -1.0
        sign[lay.s[..., 2 + axis].ravel()] = -1.0
        sign[lay.u[..., axis].ravel()] = -1.0
        shift[lay.s[..., axis].ravel()] = 2.0 * c
        if _is_symmetry(base, problem.disjunctions, sign, shift, rtol):
            return axis, c
    return None


def _fin(a: np.ndarray) -> np.ndarray:
    """``|a|`` with infinities as 0 (a magnitude for a tolerance; infinities must match exactly)."""
    a = np.abs(np.asarray(a, dtype=float))
    return np.where(np.isfinite(a), a, 0.0)


def _close(a: np.ndarray, b: np.ndarray, atol: np.ndarray) -> bool:
    """All equal (infinities of one sign included) or finite and within ``atol``."""
    with np.errstate(invalid="ignore"):
        ok = (a == b) | (np.isfinite(a) & np.isfinite(b) & (np.abs(a - b) <= atol))
    return bool(np.all(ok))


def _quantise(v: np.ndarray, h: float) -> np.ndarray:
    """Sort keys: ``v`` on a grid of ``h`` (infinities as +-1e300).  Only orders the records: every
    matched pair is compared with the tolerance afterwards, so a value on a grid boundary can
    only make a true symmetry go unnoticed, never make a false one pass."""
    with np.errstate(invalid="ignore", over="ignore"):
        q = np.round(np.asarray(v, dtype=float) / h)
    return np.where(np.isfinite(v), q, np.sign(v) * 1e300)


def _row_records(A: sp.csr_matrix, lo, hi, mlo, mhi, hv: float, hb: float) -> dict:
    """Rows by number of entries: (sort keys, cols, vals, lo, hi, magnitudes of lo and hi, largest |coefficient|).

    A row and its negation with swapped bounds are one constraint: the first coefficient of
    largest magnitude (within 1e-6) is made positive."""
    nnz = np.diff(A.indptr)
    out = {}
    for L in np.unique(nnz):
        L = int(L)
        r = np.flatnonzero(nnz == L)
        idx = A.indptr[r][:, None] + np.arange(L)
        cols = A.indices[idx].astype(np.int64)
        vals = A.data[idx].astype(float)
        if L:
            amax = np.max(np.abs(vals), axis=1)
            lead = np.argmax(np.abs(vals) >= (1.0 - 1e-6) * amax[:, None], axis=1)
            s = np.where(vals[np.arange(r.size), lead] < 0, -1.0, 1.0)
        else:
            amax, s = np.zeros(r.size), np.ones(r.size)
        vals = vals * s[:, None]
        pos = s > 0
        l2, h2 = np.where(pos, lo[r], -hi[r]), np.where(pos, hi[r], -lo[r])
        ml, mh = np.where(pos, mlo[r], mhi[r]), np.where(pos, mhi[r], mlo[r])
        key = np.column_stack([cols.astype(float), _quantise(vals, hv), _quantise(l2, hb), _quantise(h2, hb)])
        o = np.lexsort(key.T[::-1])
        out[L] = tuple(a[o] for a in (cols, vals, l2, h2, ml, mh, amax))
    return out


def _group_records(cols, vals, rhs, mrhs, hv: float, hb: float) -> tuple:
    """Groups of one disjunction as canonical records: entries of an alternative by column,
    alternatives of a group and then the groups sorted by their keys."""
    G, K, L = cols.shape
    o = np.argsort(cols, axis=2, kind="stable")
    cols = np.take_along_axis(cols, o, axis=2)
    vals = np.take_along_axis(vals, o, axis=2)
    amax = np.max(np.abs(vals), axis=2) if L else np.zeros((G, K))
    key = np.concatenate([cols.astype(float), _quantise(vals, hv), _quantise(rhs, hb)[..., None]], axis=2)
    flat = key.reshape(G * K, -1)
    gid = np.repeat(np.arange(G), K)
    alt = np.lexsort(tuple(flat.T[::-1]) + (gid,)).reshape(G, K) - (np.arange(G) * K)[:, None]
    take = (lambda a: np.take_along_axis(a, alt.reshape((G, K) + (1,) * (a.ndim - 2)), axis=1))
    cols, vals, rhs, mrhs, amax, key = (take(a) for a in (cols, vals, rhs, mrhs, amax, key))
    grp = np.lexsort(key.reshape(G, -1).T[::-1])
    return tuple(a[grp] for a in (cols, vals, rhs, mrhs, amax))


def _is_symmetry(base, fams, sign, shift, rtol: float) -> bool:
    """Whether ``z -> sign * z + shift`` maps the base model and the (hard) disjunctions onto themselves.

    See :func:`mirror` for what is compared and the tolerance ``rtol``."""
    flip = sign < 0
    if np.any(base.c[flip] != 0.0):          # then c.(S z + t) = c.z: cost and offset unchanged
        return False
    # column bounds: z_j in [l, u] -> z'_j in [t - u, t - l]
    lb2 = np.where(flip, shift - base.ub, base.lb)
    ub2 = np.where(flip, shift - base.lb, base.ub)
    if not (_close(lb2, base.lb, rtol * (_fin(shift) + _fin(base.ub)))
            and _close(ub2, base.ub, rtol * (_fin(shift) + _fin(base.lb)))):
        return False
    # rows: l <= a.z <= u  ->  l - a.t <= (a S).z' <= u - a.t
    A = base.A.tocsr()
    A.sort_indices()
    As = A.copy()
    As.data = As.data * sign[As.indices]
    at = A @ shift
    mt = abs(A) @ _fin(shift)
    finite_b = np.concatenate([base.rl[np.isfinite(base.rl)], base.ru[np.isfinite(base.ru)], [1.0]])
    hb = 1e-9 * float(np.max(np.abs(finite_b)))
    hv = 1e-9 * max(1.0, float(np.max(np.abs(A.data), initial=0.0)))
    r1 = _row_records(A, base.rl, base.ru, _fin(base.rl), _fin(base.ru), hv, hb)
    r2 = _row_records(As, base.rl - at, base.ru - at, _fin(base.rl) + mt, _fin(base.ru) + mt, hv, hb)
    if r1.keys() != r2.keys():
        return False
    for L in r1:
        c1, v1, l1, h1, ml1, mh1, a1 = r1[L]
        c2, v2, l2, h2, ml2, mh2, a2 = r2[L]
        if c1.shape != c2.shape or not np.array_equal(c1, c2):
            return False
        if not (_close(v1, v2, rtol * np.maximum(a1, a2)[:, None]) and _close(l1, l2, rtol * np.maximum(ml1, ml2))
                and _close(h1, h2, rtol * np.maximum(mh1, mh2))):
            return False
    # disjunctions: a.z <= beta  ->  (a S).z' <= beta - a.t
    for d in fams:
        G, K, L = d.cols.shape
        if not G:
            continue
        vals = np.asarray(d.vals, dtype=float)
        rhs = np.asarray(d.rhs, dtype=float)
        vt = vals * shift[d.cols]
        hb_d = 1e-9 * max(1.0, float(np.max(_fin(rhs))))
        hv_d = 1e-9 * max(1.0, float(np.max(np.abs(vals), initial=0.0)))
        g1 = _group_records(d.cols, vals, rhs, _fin(rhs), hv_d, hb_d)
        g2 = _group_records(d.cols, vals * sign[d.cols], rhs - vt.sum(axis=-1), _fin(rhs) + np.abs(vt).sum(axis=-1),
                            hv_d, hb_d)
        if not np.array_equal(g1[0], g2[0]):
            return False
        if not (_close(g1[1], g2[1], rtol * np.maximum(g1[4], g2[4])[..., None])
                and _close(g1[2], g2[2], rtol * np.maximum(g1[3], g2[3]))):
            return False
    return True


class _Propagator:
    r"""Position bounds implied by forced single-coordinate rows, carried along each vehicle's path.

    With :math:`x_{j} - x_{i} = \Delta t \sum_{k=i}^{j-1} (v_k + v_{k+1})/2` (eq. 4.2.2) and
    the reachable velocity bounds :math:`v_k \in [\underline v_k, \overline v_k]`, a forced
    row :math:`x_i \le \beta` gives :math:`x_j \le \beta + D^+_{ij}` at every other step, and
    likewise for lower bounds.  An alternative whose row cannot hold within these bounds
    is impossible at the node, a group with no possible alternative makes the node
    infeasible and a group with one is forced without branching — all without an LP.
    """

    def __init__(self, problem, fams, lb: np.ndarray, ub: np.ndarray) -> None:
        from .constraints import reach_bounds

        lay = problem.layout
        self.lb, self.ub = lb, ub
        self.pcols = lay.s[..., :2]                               # (NV, N+1, 2)
        rlb, rub = reach_bounds(problem.s0, problem.N, problem.dt, problem.v_max, problem.a_max,
                                n_speed=problem.n_speed, n_accel=problem.n_accel)
        vlo = np.maximum(rlb[..., 2:], lb[lay.s[..., 2:]])
        vhi = np.minimum(rub[..., 2:], ub[lay.s[..., 2:]])
        dt = problem.dt
        zero = np.zeros((lay.NV, 1, 2))
        self.Plo = np.concatenate([zero, np.cumsum(0.5 * dt * (vlo[:, :-1] + vlo[:, 1:]), axis=1)], axis=1)
        self.Phi = np.concatenate([zero, np.cumsum(0.5 * dt * (vhi[:, :-1] + vhi[:, 1:]), axis=1)], axis=1)
        n = int(lb.size)
        where = np.full((n, 3), -1, dtype=np.int64)
        p, i, c = np.meshgrid(np.arange(lay.NV), np.arange(lay.N + 1), np.arange(2), indexing="ij")
        where[self.pcols.ravel()] = np.column_stack([p.ravel(), i.ravel(), c.ravel()])
        self.rows = []                                           # per family: (p, i, c, upper, value) or None
        for d in fams:
            if d.m_slot is not None or d.cols.shape[2] != 1:
                self.rows.append(None)
                continue
            col, a = d.cols[..., 0], d.vals[..., 0]
            w = where[col]
            ok = (w[..., 0] >= 0) & (a != 0)
            val = np.where(ok, d.rhs / np.where(a == 0, 1.0, a), np.nan)
            self.rows.append((w[..., 0], w[..., 1], w[..., 2], a > 0, val, ok))
        self.fams = fams
        self.steps = np.arange(lay.N + 1)

    def root(self) -> tuple[np.ndarray, np.ndarray]:
        return self.lb[self.pcols].copy(), self.ub[self.pcols].copy()

    def tighten(self, plo: np.ndarray, phi: np.ndarray, items) -> None:
        """Tighten ``plo, phi`` (NV, N+1, 2) in place by the forced alternatives ``items``."""
        j = self.steps
        for (f, g, k) in items:
            r = self.rows[f]
            if r is None or not r[5][g, k]:
                continue
            p, i, c, upper, val = r[0][g, k], r[1][g, k], r[2][g, k], r[3][g, k], r[4][g, k]
            Plo, Phi = self.Plo[p, :, c], self.Phi[p, :, c]
            if upper:
                phi[p, :, c] = np.minimum(phi[p, :, c], val + np.where(j >= i, Phi - Phi[i], Plo - Plo[i]))
            else:
                plo[p, :, c] = np.maximum(plo[p, :, c], val + np.where(j >= i, Plo - Plo[i], Phi - Phi[i]))

    def possible(self, plo: np.ndarray, phi: np.ndarray) -> list[np.ndarray]:
        """Per family, (G, K): alternatives whose row can hold within the node's bounds."""
        lb, ub = self.lb.copy(), self.ub.copy()
        lb[self.pcols], ub[self.pcols] = plo, phi
        out = []
        for d in self.fams:
            lo, _ = d.row_range(lb, ub)
            lo = lo + (np.minimum(d.m_coef, 0.0) if d.m_slot is not None else 0.0)
            out.append(lo - d.rhs <= 1e-9)
        return out


def solve_disjunctive(problem, options: SolverOptions = SolverOptions(), *, start: np.ndarray | None = None,
                      tol: float = 1e-6, plunge: int = 0, persistent: bool = True, symmetry: bool = True,
                      propagate: bool = True, keep_basis: bool = True, split: bool = True,
                      branching: str = "violation", eager: bool = True) -> DisjunctiveOutcome:
    """Exact disjunctive branch and bound for a :class:`~uavtraj.milp.problem.TrajectoryProblem`.

    Parameters
    ----------
    problem : TrajectoryProblem
    options : SolverOptions
        ``time_limit`` [s], ``mip_rel_gap``, ``mip_abs_gap`` (cost units), ``node_limit``.
    start : ndarray, optional
        Base-column guess (states at least) used to dive for a first incumbent.
    tol : float
        Violation tolerance of a group [m or m/s].
    plunge : int
        Nodes searched depth-first (closest alternative first) for a first incumbent before
        the search turns best-first; 0 (default): best-first from the root (ties: deepest
        first), which on Example 1 solves the fewest LPs (31 against 37 with 25).
    persistent : bool
        One LP for the whole search, changed by row bounds only (default); False: the
        first implementation, every node LP built and solved from scratch (kept for the
        benchmark; ``symmetry``, ``propagate`` and ``keep_basis`` are then unused).
    symmetry : bool
        When the problem is mirror-symmetric (:func:`mirror`), bound the mirrored
        coordinate at the step of the root LP's most violated group to its side of the
        axis (exact for the optimal cost).
    propagate : bool
        Node bound propagation (:class:`_Propagator`): impossible alternatives are not
        branched on, a group left with one alternative is forced, a group left with none
        closes the node, without solving an LP.
    keep_basis : bool
        Start each node's dual simplex from its parent's optimal basis (else from the basis
        of the node solved just before).
    split : bool
        Node LP with the 1-norm slacks as a variable split and the rows implied by the
        column bounds dropped (:meth:`_NodeLp._split`); about 40 % fewer rows.
    eager : bool
        Solve a node's children as soon as it is branched (from its basis, the first one
        without refactorising) and queue them by their own LP values; False: queue them
        by the parent's value and solve them when taken.
    branching : {"violation", "fewest"}
        Branch on the most violated group, or on the violated group with the fewest
        possible alternatives (more nodes on Example 1).

    Returns
    -------
    DisjunctiveOutcome
        ``bound`` is the least value among the incumbent, the open nodes and the nodes
        closed by the gap, ``gap`` is computed from it; ``message`` reports the LP time, the
        simplex iterations and the nodes closed by the gap.
    """
    if not persistent:
        return _solve_rebuild(problem, options, start=start, tol=tol, plunge=plunge)
    t0 = time.perf_counter()
    fams = problem.disjunctions
    lb, ub = problem.base.lb.copy(), problem.base.ub.copy()
    trivial = [d.always_satisfied(lb, ub) for d in fams]
    lp = _NodeLp(problem, fams, trivial, options, split=split, drop_redundant=split)
    prop = _Propagator(problem, fams, lb, ub)
    lps = 0
    pruned_early = 0

    def node_lp(forced: tuple, basis=None) -> tuple[float, float, np.ndarray | None]:
        nonlocal lps
        secs = remaining(options, t0)
        if secs <= 0:
            return np.nan, np.nan, None
        lps += 1
        return lp.solve(forced, secs, basis)

    def worst(x: np.ndarray, forced_groups: set, poss=None) -> tuple[int, int, float]:
        """(family, group, violation) of the free group to branch on, or (-1, -1, 0).

        The most violated one; with ``branching="fewest"`` and the node's possible
        alternatives ``poss``, the violated group with the fewest alternatives (ties: the
        most violated)."""
        best, key = (-1, -1, 0.0), (-np.inf, -np.inf)
        for f, d in enumerate(fams):
            v = np.min(d.violation(x), axis=1)
            v[trivial[f]] = -np.inf
            for (ff, g) in forced_groups:
                if ff == f:
                    v[g] = -np.inf
            if not v.size:
                continue
            bad = v > tol
            if not bad.any():
                continue
            if branching == "fewest" and poss is not None:
                cnt = poss[f].sum(axis=1).astype(float)
                score = np.where(bad, -cnt, -np.inf)
                top = np.flatnonzero(score == score.max())
                g = int(top[np.argmax(v[top])])
                k_ = (-float(cnt[g]), float(v[g]))
            else:
                g = int(np.argmax(v))
                k_ = (0.0, float(v[g]))
            if k_ > key:
                best, key = (f, g, float(v[g])), k_
        return best

    def settle(forced: tuple, plo: np.ndarray, phi: np.ndarray, new: tuple):
        """Add ``new`` to a node; propagate; force groups left with one alternative.

        Returns (forced, plo, phi) or None when some group has no possible alternative."""
        forced = forced + new
        if not propagate:
            return forced, plo, phi
        plo, phi = plo.copy(), phi.copy()
        prop.tighten(plo, phi, new)
        while True:
            poss = prop.possible(plo, phi)
            fixed = {(f, g) for (f, g, _) in forced}
            units = []
            for f, P in enumerate(poss):
                cnt = P.sum(axis=1)
                free = ~trivial[f]
                if fixed:
                    idx = [g for (ff, g) in fixed if ff == f]
                    free[idx] = False
                if np.any(free & (cnt == 0)):
                    return None
                for g in np.flatnonzero(free & (cnt == 1)):
                    units.append((f, int(g), int(np.argmax(P[g]))))
            if not units:
                return forced, plo, phi
            forced = forced + tuple(units)
            prop.tighten(plo, phi, units)

    def options_of(plo, phi, f: int, g: int) -> np.ndarray:
        return prop.possible(plo, phi)[f][g]

    cert = _Certificate(options)

    plo0, phi0 = prop.root()
    sym = mirror(problem) if symmetry else None
    if sym is not None:
        _, _, x0 = node_lp(())
        f0, g0, _ = (-1, -1, 0.0) if x0 is None else worst(x0, set())
        if f0 >= 0:
            axis, c = sym
            cols = fams[f0].cols[g0].ravel()
            mir = np.asarray(problem.layout.s[..., axis])
            hit = np.flatnonzero(np.isin(mir.ravel(), cols))
            if hit.size:
                j = int(mir.ravel()[hit[0]])
                ub[j] = min(ub[j], c)
                lp.set_col_upper(j, ub[j])
                prop.ub = ub
                plo0, phi0 = prop.root()
                mask = problem.layout.s[..., :2] == j
                if mask.any():        # propagate the new bound along the path
                    p_, i_, c_ = (int(v[0]) for v in np.nonzero(mask))
                    Plo, Phi = prop.Plo[p_, :, c_], prop.Phi[p_, :, c_]
                    s_ = prop.steps
                    phi0[p_, :, c_] = np.minimum(phi0[p_, :, c_], ub[j] + np.where(s_ >= i_, Phi - Phi[i_], Plo - Plo[i_]))
    prop_static = prop.possible(plo0, phi0)
    root = settle((), plo0, phi0, ())
    if root is None:
        return DisjunctiveOutcome("infeasible", None, np.nan, np.inf, np.nan, time.perf_counter() - t0, 0, lps,
                                  "a group has no alternative within the reachable bounds")
    # entries: (bound, depth, forced, plo, phi, basis)
    stack: list[tuple] = [(-np.inf, 0, *root, None, None)]
    if start is not None:
        warm = []
        poss0 = prop.possible(root[1], root[2])
        done = {(f, g) for (f, g, _) in root[0]}
        for f, d in enumerate(fams):
            viol = d.violation(start)
            bad = np.flatnonzero((np.min(viol, axis=1) > tol) & ~trivial[f])
            for g in bad:
                if (f, int(g)) in done:
                    continue
                ks = [k for k in np.argsort(viol[g]) if poss0[f][g, k]]
                if ks:
                    warm.append((f, int(g), int(ks[0])))
        if warm:
            w = settle(root[0], root[1], root[2], tuple(warm))
            if w is not None:
                stack.append((-np.inf, len(w[0]), *w, None, None))      # tried first
    heap: list[tuple] = []
    counter = 0
    nodes = 0
    stopped = ""
    left: list[float] = []                  # values of the nodes taken but not finished when a limit stops

    def open_bounds() -> list[float]:
        return [h[0] for h in heap] + [s_[0] for s_ in stack] + left

    def classify(value: float, cost: float, x: np.ndarray | None, forced: tuple, plo, phi, depth: int):
        """None: closed (infeasible, a plan, or kept by the gap); else the group to branch on."""
        if x is None:
            return None
        f, g, _ = worst(x, {(ff, gg) for (ff, gg, _) in forced},
                        prop.possible(plo, phi) if branching == "fewest" else None)
        if f < 0:
            cert.offer(cost, value, x)
            return None
        if cert.prunes(value):
            cert.park(value, (value, depth, forced, plo, phi))
            return None
        return f, g

    while True:
        while (stack or heap) and not stopped:
            stopped = _limit(options, t0, nodes)
            if stopped:
                break
            if stack and not np.isfinite(cert.incumbent) and nodes < plunge:
                bound, depth, forced, plo, phi, basis, pre = stack.pop()
            else:
                if stack:
                    for e in stack:
                        heapq.heappush(heap, (e[0], -e[1], counter) + e[2:])
                        counter += 1
                    stack = []
                bound, negdepth, _, forced, plo, phi, basis, pre = heapq.heappop(heap)
                depth = -negdepth
            if cert.prunes(bound):
                cert.park(bound, (bound, depth, forced, plo, phi))
                continue
            if pre is None:
                value, cost, x = node_lp(forced, basis if keep_basis else None)
                nodes += 1
                if x is None and np.isnan(value):
                    stopped = _lp_failed(options, t0)
                    left = [bound]
                    break
                fg = classify(value, cost, x, forced, plo, phi, depth)
                if fg is None:
                    continue
                f, g = fg
                basis = lp.basis() if keep_basis else None
                fresh = True                        # the LP holds this node's optimum
            else:
                value, x, f, g = pre
                fresh = False
            viol = fams[f].violation(x)[g]
            allowed = options_of(plo, phi, f, g) if propagate else prop_static[f][g]
            kids = []
            for k in np.argsort(viol):              # closest alternative first
                if not allowed[k]:
                    continue
                ch = settle(forced, plo, phi, ((f, g, int(k)),))
                if ch is None:
                    pruned_early += 1
                    continue
                kids.append(ch)
            entries = []
            for ch in kids:
                if not eager:
                    entries.append((value, depth + 1, *ch, basis, None))
                    continue
                cvalue, ccost, cx = node_lp(ch[0], None if fresh or not keep_basis else basis)
                nodes += 1
                fresh = False
                if cx is None and np.isnan(cvalue):
                    stopped = _lp_failed(options, t0)
                    left = [value]                  # the parent's value bounds every child
                    break
                cfg = classify(cvalue, ccost, cx, ch[0], ch[1], ch[2], depth + 1)
                if cfg is not None:
                    entries.append((cvalue, depth + 1, *ch, lp.basis() if keep_basis else None, (cvalue, cx) + cfg))
            if not np.isfinite(cert.incumbent) and nodes < plunge:
                for e in reversed(entries):
                    stack.append(e)
            else:
                for e in entries:
                    heapq.heappush(heap, (e[0], -e[1], counter) + e[2:])
                    counter += 1
        back = [] if stopped else cert.reopen()
        if not back:
            break
        for (b_, d_, f_, plo_, phi_) in back:       # closed by the gap of an incumbent since improved
            heapq.heappush(heap, (b_, -d_, counter, f_, plo_, phi_, None, None))
            counter += 1
    elapsed = time.perf_counter() - t0
    stats = (f"LP time {lp.lp_time:.3f} s, {lp.iterations} simplex iterations, {pruned_early} children closed "
             f"by propagation, {cert.n_parked} nodes closed by the gap"
             + ("" if sym is None else f", mirror symmetry about {'xy'[sym[0]]} = {sym[1]:g}"))
    return cert.outcome(stopped, open_bounds(), elapsed, nodes, lps, stats)
