r"""The node LP of the disjunctive branch and bound: one HiGHS LP for the whole search.

The base model of a :class:`~uavtraj.milp.problem.TrajectoryProblem` plus the row of
every alternative of every disjunction, each with an infinite upper bound until a node
forces it (:class:`NodeLp`).  A node is then a few bound changes and a dual simplex from
the basis of a node solved before it, never a rebuild.  Two exact reductions shrink the
LP: the 1-norm slacks as a variable split (:math:`z - z_f = p - q`, cost :math:`p + q`;
two rows fewer per slack) and the base rows implied by the column bounds dropped.
"""

from __future__ import annotations

import time

import numpy as np
import scipy.sparse as sp

from ..errors import SolverError
from ._highs import SolverOptions, _new_highs

__all__ = ["NodeLp"]


def _columns(A: sp.csc_matrix) -> np.ndarray:
    """The column of every stored entry of a CSC matrix, in storage order."""
    return np.repeat(np.arange(A.shape[1]), np.diff(A.indptr))


def _times_split(A: sp.csc_matrix, sc: np.ndarray, wc: np.ndarray) -> sp.csc_matrix:
    """``A @ T`` of :meth:`NodeLp._split` in canonical CSC form, without a sparse product.

    Column ``sc_k`` of the product is ``A[:, sc_k] + A[:, wc_k]`` and column ``wc_k`` is
    ``A[:, wc_k] - A[:, sc_k]``; the other columns are ``A``'s.  Each entry is one term or the
    sum of two (so exact whichever way it is added), and a zero sum is no entry, as in the
    product."""
    A = A.tocsc()
    A.sort_indices()
    n = A.shape[1]
    col = _columns(A)
    row, val = A.indices.astype(np.int64), A.data
    partner = np.full(n, -1, dtype=np.int64)
    partner[wc] = sc                     # column wc_k also receives -A[:, sc_k]
    partner[sc] = wc                     # column sc_k also receives +A[:, wc_k]
    sign = np.zeros(n)
    sign[wc], sign[sc] = -1.0, 1.0
    src = partner[col] >= 0              # entries of a paired column, added to its partner
    rows = np.concatenate([row, row[src]])
    cols = np.concatenate([col, partner[col[src]]])
    vals = np.concatenate([val, sign[partner[col[src]]] * val[src]])
    m = A.shape[0]
    key = cols * m + rows
    order = np.argsort(key, kind="stable")
    key, vals = key[order], vals[order]
    first = np.flatnonzero(np.concatenate([[True], key[1:] != key[:-1]])) if key.size else np.zeros(0, np.int64)
    sums = np.add.reduceat(vals, first) if key.size else vals
    key = key[first]
    nz = sums != 0.0
    key, sums = key[nz], sums[nz]
    indptr = np.concatenate([[0], np.cumsum(np.bincount(key // m, minlength=n))])
    return sp.csc_matrix((sums, (key % m).astype(np.int32), indptr.astype(np.int32)), shape=A.shape)


class NodeLp:
    """One HiGHS LP for the whole search: the base model plus every row of every group, inactive until forced.

    Forcing alternative ``k`` of group ``g`` sets the upper bound of its row to ``beta``
    (and frees the group's soft variable from its best value to ``[0, 1]``); releasing it
    sets the bound back to ``+inf``.  The LP is never rebuilt, so each node starts the
    dual simplex from the basis of the node solved before it (or from a stored basis).

    Parameters
    ----------
    problem : TrajectoryProblem
    fams : list of Disjunction
        The problem's disjunctions.
    trivial : list of ndarray of bool
        Per family, (G,): groups that always hold within the column bounds (left out).
    options : SolverOptions
        ``threads`` and ``random_seed`` of the HiGHS instance.
    split : bool
        The 1-norm slacks as a variable split (:meth:`_split`).
    drop_redundant : bool
        Drop the base rows that hold for every point within the column bounds.
    """

    def __init__(self, problem, fams, trivial, options: SolverOptions, *, split: bool = True,
                 drop_redundant: bool = True) -> None:
        base = problem.base.build()
        self.n = base.n_vars
        self.integer = bool(base.n_integer)
        m0 = base.A.shape[0]
        tpl = getattr(problem, "template", None)
        self._memo = tpl.memo if tpl is not None and base.A is tpl.matrix else {}
        Ab, D, c, lb, ub = self._assemble(base, fams, trivial)
        self.split = None
        if split:
            Ab, D, c, lb, ub = self._split(problem, Ab, D, c, lb, ub)
        keep = self._kept_rows(Ab, lb, ub, m0) if drop_redundant else np.ones(m0, dtype=bool)
        A = self._stack(Ab, keep, D)
        integ = np.zeros(A.shape[1], dtype=np.int32)
        integ[: self.n] = base.integer
        self.h, self.hs = self._highs(options, A, c, lb, ub, integ)
        self.n_all = A.shape[1]
        self.forced: set = set()
        self._time_limit = np.inf          # HiGHS' default
        self.iterations = 0
        self.lp_time = 0.0

    def _assemble(self, base, fams, trivial) -> tuple:
        """The LP in two parts ``(Ab, D, c, lb, ub)``: the base rows ``Ab`` (the base model's matrix)
        and ``D``, per family the rows of its groups that are not trivial (bounds ``(-inf, inf)``,
        numbered from 0 in ``D``, from ``Ab``'s row count in the LP) on the base columns and their
        soft variables (fixed at their best values); sets ``rl, ru, offset`` and the maps
        ``row_of, col_of, rhs, best``."""
        m0 = base.A.shape[0]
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
        cat = (lambda a, parts: np.concatenate([a] + parts) if parts else a)
        R = cat(np.zeros(0, dtype=np.int64), rows) - m0
        Cc = cat(np.zeros(0, dtype=np.int64), cols)
        V = cat(np.zeros(0), vals)
        nz = V != 0.0
        D = sp.csc_matrix((V[nz], (R[nz], Cc[nz])), shape=(r_next - m0, c_next))
        D.sum_duplicates()
        self.rl = cat(base.rl, rl)
        self.ru = cat(base.ru, ru)
        self.offset = float(base.offset) + float(sum(np.sum(d.best_offset()[trivial[f]]) for f, d in enumerate(fams)))
        return base.A, D, cat(base.c, c_soft), cat(base.lb, lb_soft), cat(base.ub, ub_soft)

    @staticmethod
    def _stack(Ab: sp.csc_matrix, keep: np.ndarray, D: sp.csc_matrix) -> sp.csc_matrix:
        """The LP matrix in canonical CSC: the kept base rows of ``Ab`` (renumbered), then the rows of ``D``."""
        Ab.sort_indices()
        D.sort_indices()
        n = D.shape[1]
        new_row = np.cumsum(keep) - 1
        mk = int(new_row[-1]) + 1 if keep.size else 0
        entry = keep[Ab.indices]
        bcol = _columns(Ab)[entry]
        dcol = _columns(D)
        col = np.concatenate([bcol, dcol])
        order = np.argsort(col, kind="stable")        # per column: the base rows, then D's
        rows = np.concatenate([new_row[Ab.indices[entry]], D.indices.astype(np.int64) + mk])[order]
        data = np.concatenate([Ab.data[entry], D.data])[order]
        indptr = np.concatenate([[0], np.cumsum(np.bincount(col, minlength=n))])
        return sp.csc_matrix((data, rows.astype(np.int32), indptr.astype(np.int32)), shape=(mk + D.shape[0], n))

    def _highs(self, options: SolverOptions, A, c, lb, ub, integ):
        """The HiGHS instance holding the LP (dual simplex, no presolve), and the ``highspy`` module."""
        import highspy

        h = _new_highs()
        h.setOptionValue("output_flag", False)
        h.setOptionValue("threads", int(options.threads))
        h.setOptionValue("random_seed", int(options.random_seed))
        h.setOptionValue("presolve", "off")             # the LP is changed and re-solved, never rebuilt
        h.setOptionValue("simplex_strategy", 1)        # dual simplex: every node changes bounds only
        # Devex weights and row-switch pricing instead of the defaults (dual steepest edge, row/column
        # switch) for a dual simplex from a warm basis; benchmarks/bench_milp.py times the search
        h.setOptionValue("simplex_dual_edge_weight_strategy", 1)
        h.setOptionValue("simplex_price_strategy", 2)
        if self.integer:          # node problems with integer columns: their values are used as bounds
            h.setOptionValue("mip_rel_gap", 0.0)
            h.setOptionValue("mip_abs_gap", 0.0)
        n_all, m_all = A.shape[1], A.shape[0]
        st = h.passModel(n_all, m_all, int(A.nnz), int(highspy.MatrixFormat.kColwise), int(highspy.ObjSense.kMinimize),
                         self.offset, c, lb, ub, self.rl, self.ru, A.indptr.astype(np.int32),
                         A.indices.astype(np.int32), A.data.astype(float), integ)
        if st == highspy.HighsStatus.kError:
            raise SolverError("HiGHS rejected the node LP")
        return h, highspy

    def _split(self, problem, Ab, D, c, lb, ub):
        r"""Write each state and input with a 1-norm slack as :math:`z = z_f + p - q`, :math:`w = p + q`.

        ``p, q >= 0`` take the columns of ``z`` and ``w``; the two rows :math:`\pm(z - z_f) \le w`
        become :math:`-2q \le 0, -2p \le 0` (dropped as redundant), so the LP loses two rows
        per slack.  With positive weights an optimum has :math:`pq = 0` and the same cost
        (eq. 4.8.30 as a variable split); ``p, q`` get bounds that keep :math:`z` exactly in
        its interval.  The base rows and the disjunctions' rows ``D`` are transformed apart
        (the base rows' once per template).
        """
        if problem.w is None:
            return Ab, D, c, lb, ub
        lay = problem.layout
        sc = np.concatenate([lay.s[:, 1:].ravel(), lay.u.ravel()])
        wc = np.concatenate([problem.w.ravel(), problem.v.ravel()])
        target = np.concatenate([np.broadcast_to(problem.s_final[:, None, :], lay.s[:, 1:].shape).ravel(),
                                 np.zeros(lay.u.size)])
        Ab, D = Ab.tocsc(), D.tocsc()
        counts = np.diff(Ab.indptr)[wc] + np.diff(D.indptr)[wc]
        if not (np.all(counts == 2) and np.all(c[sc] == 0) and np.all(c[wc] >= 0)):
            return Ab, D, c, lb, ub
        n = D.shape[1]
        # x_old = T x_new + t0 with T the identity but for z = p - q and w = p + q (p in z's column,
        # q in w's); A T, T' c and T x are written out (_times_split, _unsplit)
        t0 = np.zeros(n)
        t0[sc] = target
        shift = np.concatenate([Ab @ t0[: Ab.shape[1]], D @ t0])
        if "split" not in self._memo:
            self._memo["split"] = _times_split(Ab, sc, wc)
        Ab2 = self._memo["split"]
        D2 = _times_split(D, sc, wc)
        c2 = c.astype(float).copy()
        c2[sc] = c[sc] + c[wc]
        c2[wc] = c[wc] - c[sc]
        zlo, zhi = lb[sc].copy(), ub[sc].copy()
        self.split = (sc, wc, target, None, t0, zlo, zhi)
        lb2, ub2 = lb.copy(), ub.copy()
        self._pair_bounds(lb2, ub2, np.arange(sc.size))
        self.rl, self.ru = self.rl - shift, self.ru - shift
        for f in range(len(self.rhs)):
            row = self.row_of[f]
            ok = row >= 0
            r2 = np.array(self.rhs[f], dtype=float)
            r2[ok] = r2[ok] - shift[row[ok]]
            self.rhs[f] = r2
        return Ab2, D2, c2, lb2, ub2

    def _unsplit(self, x: np.ndarray) -> np.ndarray:
        """The model's columns from the split LP's: ``z = z_f + p - q``, ``w = p + q``."""
        sc, wc, t0 = self.split[0], self.split[1], self.split[4]
        out = x.copy()
        out[sc] = x[sc] - x[wc]
        out[wc] = x[wc] + x[sc]
        return out + t0

    def _pair_bounds(self, lb2, ub2, k) -> None:
        """Bounds of the split columns ``p, q`` of slack pairs ``k`` that keep :math:`z` in its interval."""
        sc, wc, target, _, _, zlo, zhi = self.split
        lb2[sc[k]] = np.maximum(zlo[k] - target[k], 0.0)
        ub2[sc[k]] = np.maximum(zhi[k] - target[k], 0.0)
        lb2[wc[k]] = np.maximum(target[k] - zhi[k], 0.0)
        ub2[wc[k]] = np.maximum(target[k] - zlo[k], 0.0)

    def _kept_rows(self, Ab: sp.csc_matrix, lb, ub, m0: int) -> np.ndarray:
        """The base rows to keep: those that do not hold for every point within the column bounds
        (exact); drops the others from ``rl, ru`` and renumbers ``row_of``."""
        Ab = Ab.tocsc()
        Ab.sort_indices()
        col = _columns(Ab)
        row, v = Ab.indices, Ab.data
        ubf = np.where(np.isfinite(ub), ub, 1e300)[col]
        lbf = np.where(np.isfinite(lb), lb, -1e300)[col]
        # per row, the positive and the negative terms each summed in column order (the arithmetic of
        # a CSR product of the positive and of the negative part)
        p, q = v > 0, v < 0
        with np.errstate(invalid="ignore"):
            hi = (np.bincount(row[p], weights=v[p] * ubf[p], minlength=m0)
                  + np.bincount(row[q], weights=v[q] * lbf[q], minlength=m0))
            lo = (np.bincount(row[p], weights=v[p] * lbf[p], minlength=m0)
                  + np.bincount(row[q], weights=v[q] * ubf[q], minlength=m0))
        red = (hi <= self.ru[:m0] + 1e-9 * np.maximum(1.0, np.abs(self.ru[:m0]))) & \
              (lo >= self.rl[:m0] - 1e-9 * np.maximum(1.0, np.abs(self.rl[:m0])))
        red &= np.abs(hi) < 1e299
        red &= np.abs(lo) < 1e299
        red |= ~np.isfinite(self.rl[:m0]) & ~np.isfinite(self.ru[:m0])
        keep = np.concatenate([~red, np.ones(self.rl.size - m0, bool)])
        self.rl, self.ru = self.rl[keep], self.ru[keep]
        nd = int(np.count_nonzero(red))
        for f in range(len(self.row_of)):
            r = self.row_of[f]
            self.row_of[f] = np.where(r >= 0, r - nd, -1)
        self.dropped = nd
        return ~red

    def _set(self, release, force) -> None:
        """Release the alternatives ``release`` and force ``force`` ((family, group, alternative)
        triples; disjoint), in one change of row bounds and one of column bounds."""
        if not release and not force:
            return
        rows, hi = [], []
        soft: dict = {}                 # column -> bounds; a group's soft variables are freed if any alternative is forced
        for on, items in ((False, release), (True, force)):
            for (f, g, k) in items:
                rows.append(self.row_of[f][g, k])
                hi.append(self.rhs[f][g, k] if on else np.inf)
                if self.best[f].shape[1]:
                    for s, col in enumerate(self.col_of[f][g]):
                        soft[int(col)] = (0.0, 1.0) if on else (self.best[f][g, s], self.best[f][g, s])
        r = np.asarray(rows, dtype=np.int32)
        self.h.changeRowsBounds(r.size, r, np.full(r.size, -np.inf), np.asarray(hi, dtype=float))
        if soft:
            cc = np.fromiter(soft, dtype=np.int32, count=len(soft))
            b = np.array(list(soft.values()), dtype=float)
            self.h.changeColsBounds(cc.size, cc, b[:, 0].copy(), b[:, 1].copy())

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
        self._set(self.forced - new, new - self.forced)
        self.forced = new
        h, K = self.h, self.hs.HighsModelStatus
        limit = float(max(time_limit, 1e-3)) if np.isfinite(time_limit) else np.inf
        if limit != self._time_limit:
            h.setOptionValue("time_limit", limit)
            self._time_limit = limit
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
            x = self._unsplit(x)
        cost = float(info.objective_function_value)
        value = cost
        if self.integer:
            db = float(info.mip_dual_bound)
            value = min(cost, db) if not np.isnan(db) else -np.inf
        return value, cost, x[: self.n]

    def basis(self):
        """The HiGHS basis of the last node solved (to restart a child's dual simplex from it)."""
        return self.h.getBasis()

