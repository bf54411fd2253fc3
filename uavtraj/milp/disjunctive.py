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

1. solve the node LP; prune if infeasible or if its value is within the gap of the
   incumbent;
2. find the group most violated by the LP solution; none: new incumbent;
3. else push one child per alternative of that group that the state bounds allow.

Integer columns of the base model itself (the waypoint visits of 4.7) stay integer, so
the nodes are then small MILPs.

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
* mirror symmetry (:func:`mirror`): if reflecting about an axis maps the problem onto
  itself, one coordinate at one step is bounded to its side of the axis;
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
"""

from __future__ import annotations

import heapq
import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ._highs import SolveOutcome, SolverOptions, SparseMilp, solve

__all__ = ["solve_disjunctive", "DisjunctiveOutcome", "mirror"]


@dataclass
class DisjunctiveOutcome:
    """Result of :func:`solve_disjunctive` (the fields of :class:`~uavtraj.milp._highs.SolveOutcome`)."""

    status: str
    x: np.ndarray | None
    objective: float
    bound: float
    gap: float
    time: float
    nodes: int
    lps: int
    message: str = ""


class _Node:
    __slots__ = ("bound", "forced", "depth")

    def __init__(self, bound: float, forced: tuple, depth: int) -> None:
        self.bound, self.forced, self.depth = bound, forced, depth


def _solve_rebuild(problem, options: SolverOptions = SolverOptions(), *, start: np.ndarray | None = None,
                   tol: float = 1e-6, plunge: int = 25) -> DisjunctiveOutcome:
    """The first disjunctive branch and bound: every node LP built and solved from scratch.

    Kept as the reference of the benchmark (``solve_disjunctive(..., persistent=False)``).

    Parameters
    ----------
    problem : TrajectoryProblem
    options : SolverOptions
        ``time_limit`` [s], ``mip_rel_gap``, ``node_limit``.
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

    def node_lp(forced: tuple) -> tuple[float, np.ndarray | None]:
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
        remaining = options.time_limit - (time.perf_counter() - t0)
        if remaining <= 0:
            return np.nan, None
        out: SolveOutcome = solve(milp, SolverOptions(time_limit=max(remaining, 1e-3), threads=options.threads,
                                                      presolve=options.presolve))
        if out.status != "optimal" or out.x is None:
            return (np.inf if out.status == "infeasible" else np.nan), None
        return out.objective + const + extra_off, out.x[:n]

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

    def children(node: _Node, x: np.ndarray, f: int, g: int) -> list[tuple]:
        d = fams[f]
        viol = d.violation(x)[g]
        order = np.argsort(viol)            # closest alternative first
        return [node.forced + ((f, g, int(k)),) for k in order if possible[f][g, k]]

    incumbent, inc_x = np.inf, None
    gap = float(options.mip_rel_gap)

    def prunes(bound: float) -> bool:
        if not np.isfinite(incumbent):
            return False
        return bound >= incumbent - max(gap * abs(incumbent), float(options.mip_abs_gap))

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
    status = "optimal"
    best_open = -np.inf

    def open_bounds() -> list[float]:
        return [h[0] for h in heap] + [s_[0] for s_ in stack]

    while stack or heap:
        if time.perf_counter() - t0 >= options.time_limit or (options.node_limit and nodes >= options.node_limit):
            status = "time_limit"
            best_open = min(open_bounds())
            break
        if stack and not np.isfinite(incumbent) and nodes < plunge:
            bound, depth, forced = stack.pop()
        else:
            if stack:                       # first incumbent found: the rest of the plunge joins the heap
                for b_, d_, f_ in stack:
                    heapq.heappush(heap, (b_, -d_, counter, f_))
                    counter += 1
                stack = []
            bound, negdepth, _, forced = heapq.heappop(heap)
            depth = -negdepth
        if prunes(bound):
            continue
        obj, x = node_lp(forced)
        nodes += 1
        if x is None:
            if np.isnan(obj):               # time limit or solver error inside the LP
                status = "time_limit"
                best_open = min([bound] + open_bounds())
                break
            continue
        if prunes(obj):
            continue
        f, g, _ = worst(x, set(forced))
        if f < 0:
            incumbent, inc_x = obj, x
            continue
        kids = children(_Node(obj, forced, depth), x, f, g)
        if not np.isfinite(incumbent) and nodes < plunge:
            for ch in reversed(kids):       # closest alternative on top
                stack.append((obj, depth + 1, ch))
        else:
            for ch in kids:
                heapq.heappush(heap, (obj, -(depth + 1), counter, ch))
                counter += 1
    elapsed = time.perf_counter() - t0
    if inc_x is None:
        if status == "optimal":
            return DisjunctiveOutcome("infeasible", None, np.nan, np.inf, np.nan, elapsed, nodes, lps)
        return DisjunctiveOutcome("time_limit", None, np.nan, best_open, np.nan, elapsed, nodes, lps,
                                  "time limit before an incumbent")
    if status == "optimal":
        bound = incumbent
    else:
        bound = min(best_open, incumbent)
    g = abs(incumbent - bound) / max(abs(incumbent), 1e-9)
    return DisjunctiveOutcome(status, inc_x, incumbent, bound, g, elapsed, nodes, lps)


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

    def solve(self, forced: tuple, time_limit: float, basis=None) -> tuple[float, np.ndarray | None]:
        """LP value (``inf``: infeasible, ``nan``: no answer) and base-column solution of a node."""
        new = set(forced)
        self._set(self.forced - new, False)
        self._set(new - self.forced, True)
        self.forced = new
        h, K = self.h, self.hs.HighsModelStatus
        h.setOptionValue("time_limit", float(max(time_limit, 1e-3)))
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
            return np.inf, None
        if ms != K.kOptimal:
            return np.nan, None
        x = np.asarray(h.getSolution().col_value, dtype=float)
        if self.split is not None:
            x = self.split[3] @ x + self.split[4]
        return float(info.objective_function_value), x[: self.n]

    def basis(self):
        return self.h.getBasis()


def mirror(problem, tol: float = 1e-7) -> tuple[int, float] | None:
    r"""A reflection that maps the problem onto itself, as ``(axis, c)``, or None.

    ``axis`` 1: :math:`y \to 2c - y,\ v_y \to -v_y,\ u_y \to -u_y` for every vehicle (axis
    0: the same in x).  The reflection is a symmetry when it maps the base rows, the
    column bounds and every group of every (hard) disjunction onto rows, bounds and groups
    of the same problem, and leaves the cost unchanged.  Rows are compared by seeded
    random projections of their coefficients (a row and its negation are one equality).

    Then for any optimum :math:`z^*` its mirror image is an optimum too, and one of the two
    has :math:`y_{p,i} \le c` at any chosen vehicle ``p`` and step ``i``: adding that
    single bound changes the feasible set but not the optimal cost.
    """
    if any(d.m_slot is not None for d in problem.disjunctions):
        return None
    lay = problem.layout
    base = problem.base.build()
    n = base.n_vars
    for axis in (1, 0):
        cs = problem.s0[:, axis]
        if not (np.allclose(cs, cs[0]) and np.allclose(problem.s0[:, 2 + axis], 0.0)):
            continue
        c = float(cs[0])
        sign = np.ones(n)
        shift = np.zeros(n)
        sign[lay.s[..., axis].ravel()] = -1.0
        sign[lay.s[..., 2 + axis].ravel()] = -1.0
        sign[lay.u[..., axis].ravel()] = -1.0
        shift[lay.s[..., axis].ravel()] = 2.0 * c
        if _is_symmetry(base, problem.disjunctions, sign, shift, tol):
            return axis, c
    return None


def _is_symmetry(base, fams, sign, shift, tol) -> bool:
    """Whether ``z -> sign * z + shift`` maps the base model and the disjunctions onto themselves."""
    scale = max(1.0, float(np.max(np.abs(shift))))
    # costs and column bounds
    if np.any(np.abs(base.c[sign < 0]) > 0):
        return False
    lb2 = np.where(sign < 0, shift - base.ub, base.lb)
    ub2 = np.where(sign < 0, shift - base.lb, base.ub)
    def same(a, b):
        with np.errstate(invalid="ignore"):
            return bool(np.all((a == b) | (np.abs(a - b) <= tol * scale)))

    if not (same(lb2, base.lb) and same(ub2, base.ub)):
        return False
    rng = np.random.default_rng(12345)
    w = rng.standard_normal((base.n_vars, 2))
    A = base.A.tocsr()
    # rows: a.z in [l, u]  ->  (a*sign).z in [l - a.shift, u - a.shift]
    As = A @ sp.diags(sign)
    ash = A @ shift

    def canon(M, lo, hi):
        p = M @ w
        flip = (p[:, 0] < 0)
        p[flip] *= -1.0
        p = np.round(p, 8)                  # ties (a row and its opposite face) must sort by their bounds
        lo2, hi2 = np.where(flip, -hi, lo), np.where(flip, -lo, hi)
        key = np.column_stack([p, np.nan_to_num(lo2, posinf=1e300, neginf=-1e300),
                               np.nan_to_num(hi2, posinf=1e300, neginf=-1e300)])
        return key[np.lexsort(key.T[::-1])]

    k1, k2 = canon(A, base.rl, base.ru), canon(As, base.rl - ash, base.ru - ash)
    if k1.shape != k2.shape or not np.allclose(k1, k2, rtol=1e-9, atol=tol * scale):
        return False
    for d in fams:
        G, K, L = d.cols.shape
        p = np.einsum("gkl,gklj->gkj", d.vals, w[d.cols])                  # (G, K, 2)
        ps = np.einsum("gkl,gklj->gkj", d.vals * sign[d.cols], w[d.cols])
        r2 = d.rhs - np.sum(d.vals * shift[d.cols], axis=-1)

        def gkey(P, rhs):
            rows = np.round(np.concatenate([P, rhs[..., None] / scale], axis=-1), 8)     # (G, K, 3)
            o = np.argsort(rows[..., 0] + 1e-3 * rows[..., 1], axis=1, kind="stable")
            rows = np.take_along_axis(rows, o[..., None], axis=1).reshape(G, -1)
            return rows[np.lexsort(rows.T[::-1])]

        g1, g2 = gkey(p, d.rhs), gkey(ps, r2)
        if not np.allclose(g1, g2, rtol=1e-9, atol=tol):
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
        ``time_limit`` [s], ``mip_rel_gap``, ``node_limit``.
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
        ``message`` reports the LP time and the simplex iterations.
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

    def node_lp(forced: tuple, basis=None) -> tuple[float, np.ndarray | None]:
        nonlocal lps
        remaining = options.time_limit - (time.perf_counter() - t0)
        if remaining <= 0:
            return np.nan, None
        lps += 1
        return lp.solve(forced, remaining, basis)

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

    incumbent, inc_x = np.inf, None
    gap = float(options.mip_rel_gap)

    def prunes(bound: float) -> bool:
        if not np.isfinite(incumbent):
            return False
        return bound >= incumbent - max(gap * abs(incumbent), float(options.mip_abs_gap))

    plo0, phi0 = prop.root()
    sym = mirror(problem) if symmetry else None
    if sym is not None:
        obj0, x0 = node_lp(())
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
    status = "optimal"
    best_open = -np.inf

    def open_bounds() -> list[float]:
        return [h[0] for h in heap] + [s_[0] for s_ in stack]

    def classify(obj: float, x: np.ndarray | None, forced: tuple, plo, phi):
        """None: closed (infeasible, pruned or a new incumbent); else the group to branch on."""
        nonlocal incumbent, inc_x
        if x is None or prunes(obj):
            return None
        f, g, _ = worst(x, {(ff, gg) for (ff, gg, _) in forced},
                        prop.possible(plo, phi) if branching == "fewest" else None)
        if f < 0:
            if obj < incumbent:
                incumbent, inc_x = obj, x
            return None
        return f, g

    timed_out = False
    while (stack or heap) and not timed_out:
        if time.perf_counter() - t0 >= options.time_limit or (options.node_limit and nodes >= options.node_limit):
            status = "time_limit"
            best_open = min(open_bounds())
            break
        if stack and not np.isfinite(incumbent) and nodes < plunge:
            bound, depth, forced, plo, phi, basis, pre = stack.pop()
        else:
            if stack:
                for e in stack:
                    heapq.heappush(heap, (e[0], -e[1], counter) + e[2:])
                    counter += 1
                stack = []
            bound, negdepth, _, forced, plo, phi, basis, pre = heapq.heappop(heap)
            depth = -negdepth
        if prunes(bound):
            continue
        if pre is None:
            obj, x = node_lp(forced, basis if keep_basis else None)
            nodes += 1
            if x is None and np.isnan(obj):
                status = "time_limit"
                best_open = min([bound] + open_bounds())
                break
            fg = classify(obj, x, forced, plo, phi)
            if fg is None:
                continue
            f, g = fg
            basis = lp.basis() if keep_basis else None
            fresh = True                        # the LP holds this node's optimum
        else:
            obj, x, f, g = pre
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
                entries.append((obj, depth + 1, *ch, basis, None))
                continue
            cobj, cx = node_lp(ch[0], None if fresh or not keep_basis else basis)
            nodes += 1
            fresh = False
            if cx is None and np.isnan(cobj):
                status, timed_out = "time_limit", True
                best_open = min([obj] + open_bounds())
                break
            cfg = classify(cobj, cx, ch[0], ch[1], ch[2])
            if cfg is not None:
                entries.append((cobj, depth + 1, *ch, lp.basis() if keep_basis else None, (cobj, cx) + cfg))
        if not np.isfinite(incumbent) and nodes < plunge:
            for e in reversed(entries):
                stack.append(e)
        else:
            for e in entries:
                heapq.heappush(heap, (e[0], -e[1], counter) + e[2:])
                counter += 1
    elapsed = time.perf_counter() - t0
    stats = (f"LP time {lp.lp_time:.3f} s, {lp.iterations} simplex iterations, {pruned_early} children closed "
             f"by propagation" + ("" if sym is None else f", mirror symmetry about {'xy'[sym[0]]} = {sym[1]:g}"))
    if inc_x is None:
        if status == "optimal":
            return DisjunctiveOutcome("infeasible", None, np.nan, np.inf, np.nan, elapsed, nodes, lps, stats)
        return DisjunctiveOutcome("time_limit", None, np.nan, best_open, np.nan, elapsed, nodes, lps,
                                  "time limit before an incumbent; " + stats)
    bound = incumbent if status == "optimal" else min(best_open, incumbent)
    g = abs(incumbent - bound) / max(abs(incumbent), 1e-9)
    return DisjunctiveOutcome(status, inc_x, incumbent, bound, g, elapsed, nodes, lps, stats)
