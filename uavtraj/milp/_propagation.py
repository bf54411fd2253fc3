r"""Node bound propagation of the disjunctive branch and bound.

A forced single-coordinate row (a wall of a box) bounds the vehicle's position at every
other step through the reachable velocities (eq. 4.2.2), so alternatives that cannot hold
within those bounds are not branched on (:class:`Propagator`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["Propagator"]

#: Answers of :meth:`Propagator.possible` kept (the oldest goes first).
_MEMO = 8


class Propagator:
    r"""Position bounds implied by forced single-coordinate rows, carried along each vehicle's path.

    With :math:`x_{j} - x_{i} = \Delta t \sum_{k=i}^{j-1} (v_k + v_{k+1})/2` (eq. 4.2.2) and
    the reachable velocity bounds :math:`v_k \in [\underline v_k, \overline v_k]`, a forced
    row :math:`x_i \le \beta` gives :math:`x_j \le \beta + D^+_{ij}` at every other step, and
    likewise for lower bounds.  An alternative whose row cannot hold within these bounds
    is impossible at the node, a group with no possible alternative makes the node
    infeasible and a group with one is forced without branching — all without an LP.

    Parameters
    ----------
    problem : TrajectoryProblem
    fams : list of Disjunction
        The problem's disjunctions; single-coordinate rows of hard ones are propagated.
    lb, ub : ndarray
        Column bounds of the base model (the arrays themselves, not copies: a bound
        tightened in them is seen by :meth:`root` and :meth:`possible`) [m, m/s].

    Notes
    -----
    A node's position bounds are two arrays ``plo, phi`` of shape (NV, N+1, 2) [m].
    """

    def __init__(self, problem, fams, lb: np.ndarray, ub: np.ndarray) -> None:
        lay = problem.layout
        self.lb, self.ub = lb, ub
        self._memo: dict[tuple, list[np.ndarray]] = {}
        self._count_memo: dict[int, tuple] = {}              # id of an answer of possible -> (answer, counts)
        self.pcols = lay.s[..., :2]                               # (NV, N+1, 2)
        rvlo, rvhi = problem.reach_velocity                       # constraints.reach_bounds of the problem
        vlo = np.maximum(rvlo, lb[lay.s[..., 2:]])
        vhi = np.minimum(rvhi, ub[lay.s[..., 2:]])
        dt = problem.dt
        zero = np.zeros((lay.NV, 1, 2))
        self.Plo = np.concatenate([zero, np.cumsum(0.5 * dt * (vlo[:, :-1] + vlo[:, 1:]), axis=1)], axis=1)
        self.Phi = np.concatenate([zero, np.cumsum(0.5 * dt * (vhi[:, :-1] + vhi[:, 1:]), axis=1)], axis=1)
        n = int(lb.size)
        where = np.full((n, 3), -1, dtype=np.int64)            # vehicle, step, coordinate of each position column
        sp_, si, sc = lay.state_of
        pos = np.flatnonzero((sc >= 0) & (sc < 2))
        where[pos] = np.column_stack([sp_[pos], si[pos], sc[pos]])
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
        """Position bounds ``plo, phi`` of the root node: the column bounds [m]."""
        return self.lb[self.pcols].copy(), self.ub[self.pcols].copy()

    def tighten(self, plo: np.ndarray, phi: np.ndarray, items) -> None:
        """Tighten ``plo, phi`` (NV, N+1, 2) in place by the forced alternatives ``items``."""
        for (f, g, k) in items:
            r = self.rows[f]
            if r is None or not r[5][g, k]:
                continue
            p, i, c, upper, val = r[0][g, k], r[1][g, k], r[2][g, k], r[3][g, k], r[4][g, k]
            if upper:
                self._carry_upper(phi, p, i, c, val)
            else:
                self._carry_lower(plo, p, i, c, val)

    def carry_column_upper(self, phi: np.ndarray, col: int, value: float) -> None:
        """Tighten ``phi`` in place by the upper bound ``value`` of base column ``col`` [m].

        A column that is no position coordinate bounds nothing here."""
        at = self.pcols == col
        if at.any():
            p, i, c = (int(v[0]) for v in np.nonzero(at))
            self._carry_upper(phi, p, i, c, value)

    def _carry_upper(self, phi: np.ndarray, p, i, c, value) -> None:
        """``x_i <= value`` of vehicle ``p``, coordinate ``c``, carried to every step: ``x_j <= value + D+_ij``."""
        Plo, Phi = self.Plo[p, :, c], self.Phi[p, :, c]
        phi[p, :, c] = np.minimum(phi[p, :, c], value + np.where(self.steps >= i, Phi - Phi[i], Plo - Plo[i]))

    def _carry_lower(self, plo: np.ndarray, p, i, c, value) -> None:
        """``x_i >= value`` carried to every step: ``x_j >= value + D-_ij``."""
        Plo, Phi = self.Plo[p, :, c], self.Phi[p, :, c]
        plo[p, :, c] = np.maximum(plo[p, :, c], value + np.where(self.steps >= i, Plo - Plo[i], Phi - Phi[i]))

    def possible(self, plo: np.ndarray, phi: np.ndarray) -> list[np.ndarray]:
        """Per family, (G, K): alternatives whose row can hold within the node's bounds.

        The search asks again for a node it has seen (settling, classifying, branching);
        the last few answers are kept, keyed by the node's bounds and the base bounds
        (which a symmetry cut may tighten), so an answer is always that of the bounds given.
        The returned arrays are shared: callers must not modify them.
        """
        key = (plo.tobytes(), phi.tobytes(), self.lb.tobytes(), self.ub.tobytes())
        hit = self._memo.get(key)
        if hit is not None:
            return hit
        lb, ub = self.lb.copy(), self.ub.copy()
        lb[self.pcols], ub[self.pcols] = plo, phi
        out = []
        for d in self.fams:
            out.append(d.row_floor(lb, ub) - d.rhs <= 1e-9)
        if len(self._memo) >= _MEMO:
            self._memo.pop(next(iter(self._memo)))
        self._memo[key] = out
        return out

    def counts(self, out: list[np.ndarray]) -> list[np.ndarray]:
        """Per family, (G,): how many alternatives of each group are possible in ``out``, an answer of
        :meth:`possible` (computed once per answer; shared arrays)."""
        key = id(out)
        if self._count_memo.get(key, (None,))[0] is not out:
            if len(self._count_memo) >= _MEMO:
                self._count_memo.pop(next(iter(self._count_memo)))
            self._count_memo[key] = (out, [P.sum(axis=1) for P in out])
        return self._count_memo[key][1]

