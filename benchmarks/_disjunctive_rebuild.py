"""The first disjunctive branch and bound, every node problem built and solved from scratch.

The baseline of ``bench_milp.py``: the library's search
(:func:`uavtraj.milp.disjunctive.solve_disjunctive`) keeps one node LP for the whole
search and adds exact devices (variable split, node bound propagation, mirror symmetry,
eager children); this is the search without any of them, with the same certificate.

    from _disjunctive_rebuild import solve_rebuild      # beside bench_milp.py
"""

from __future__ import annotations

import heapq
import time

import numpy as np
import scipy.sparse as sp

from uavtraj.milp._highs import SolveOutcome, SolverOptions, SparseMilp, remaining, solve
from uavtraj.milp.disjunctive import DisjunctiveOutcome, _Certificate, _limit, _lp_failed

__all__ = ["solve_rebuild"]


def solve_rebuild(problem, options: SolverOptions = SolverOptions(), *, start: np.ndarray | None = None,
                  tol: float = 1e-6, plunge: int = 0) -> DisjunctiveOutcome:
    """The first disjunctive branch and bound: every node problem built and solved from scratch.

    Its certificate is that of :func:`~uavtraj.milp.disjunctive.solve_disjunctive`.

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
