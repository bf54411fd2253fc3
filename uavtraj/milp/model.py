r"""Vectorised assembly of sparse MILPs and of disjunctive ("at least one of K") constraints.

Every constraint family of thesis chapter 4 that needs binary variables is a
*disjunction*: in each group at least one of ``K`` linear rows holds,

.. math::
    a_k \cdot z + c_k\, m_{s(k)} \le \beta_k + M_k\, b_k, \qquad
    \sum_{k=1}^{K} b_k \le K - 1, \qquad b_k \in \{0, 1\},

(eqs. 4.3.4-4.3.7, 4.4.10-4.4.11, 4.5.14, 4.12.36) where ``z`` are continuous model
columns (positions, velocities) and ``m`` optional *soft* variables in [0, 1] with a cost
(positive: a penalty, eqs. 4.3.6/4.4.11 and 4.8.32; negative: a reward, eq. 4.12.37).
A :class:`Disjunction` holds ``G`` such groups as arrays; :class:`MilpBuilder` turns the
groups it is asked to enforce into rows and binaries in one vectorised step.

**Big-M from the geometry.**  With finite bounds on ``z`` (the area and what the vehicle
can reach in ``i`` steps), the smallest valid constant of each row is

.. math::
    M_k = \max_{z \in [l, u],\ m \in [0,1]} (a_k \cdot z + c_k m) - \beta_k,

computed by interval arithmetic (or given by the reachable-set ranges of
:func:`uavtraj.milp.constraints.reach_ranges`).  A row with ``M_k <= 0`` always holds,
so its whole group is dropped; a row that can never hold has its binary fixed to 1.
:meth:`Disjunction.never_satisfied` finds the groups none of whose rows can hold, which
make a model infeasible before it is solved.
The thesis uses one constant for all rows (``Omega = 8e5`` to ``8e11``), which keeps
every group; with ``Omega = 8e11`` against HiGHS' ``1e-6`` integrality tolerance a
"binary" of ``1e-6`` moves a wall by 800 km, and without presolve (which tightens the
constants from the bounds it derives) HiGHS then returns paths through the boxes.

**Two configurations, one switch.**  :meth:`MilpBuilder.add_switched_disjunction` enforces
the same groups in one of two configurations chosen by a single binary ``s`` (the right
or the left loiter circle of eqs. 7.4.9-7.4.10): with shared binaries ``b_k``,

.. math::
    a^0_k \cdot z \le \beta^0_k + M_k b_k + O^0_k s, \qquad
    a^1_k \cdot z \le \beta^1_k + M_k b_k + O^1_k (1 - s), \qquad
    \sum_k b_k \le K - 1,

where :math:`O^c_k` is the range of row ``k`` of configuration ``c`` over the bounds (it
relaxes the row completely) and :math:`M_k = \max(O^0_k, O^1_k)`.

Examples
--------
>>> b = MilpBuilder()
>>> x = b.add_vars(2, lb=0.0, ub=10.0, cost=[1.0, 1.0])
>>> d = Disjunction("demo", cols=x[None, :, None], vals=np.array([[[1.0], [-1.0]]]),
...                 rhs=np.array([[2.0, -8.0]]))          # x0 <= 2 or x1 >= 8
>>> built = b.add_disjunction(d)
>>> b.build().n_integer
2
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from ._highs import SparseMilp

__all__ = ["MilpBuilder", "Disjunction", "BuiltDisjunction", "BuiltSwitch", "polygon_directions",
           "polygon_component_max"]


def polygon_directions(n_sides: int) -> np.ndarray:
    r"""Unit normals :math:`(\cos 2\pi m/N_C, \sin 2\pi m/N_C)`, ``m = 1..N_C`` (eq. 4.5.12) -> (N_C, 2)."""
    th = 2.0 * np.pi * np.arange(1, n_sides + 1) / n_sides
    return np.column_stack([np.cos(th), np.sin(th)])


def polygon_component_max(radius: float, n_sides: int) -> np.ndarray:
    r"""Largest ``|x|`` and ``|y|`` on the regular ``N_C``-gon circumscribed about a circle.

    The polygon of eq. 4.5.12 has its vertices at radius ``radius / cos(pi / N_C)``
    halfway between the face normals.

    >>> polygon_component_max(300.0, 30).round(3).tolist()
    [300.0, 301.652]
    """
    th = 2.0 * np.pi * (np.arange(1, n_sides + 1) + 0.5) / n_sides
    r = radius / np.cos(np.pi / n_sides)
    return np.array([np.max(np.abs(np.cos(th))) * r, np.max(np.abs(np.sin(th))) * r])


@dataclass
class Disjunction:
    """``G`` groups of ``K`` alternative rows ``a.z + c m <= beta``; at least one per group holds.

    Attributes
    ----------
    family : str
        Constraint family (``"box"``, ``"radius"``, ``"collision"``, ``"min_speed"``, ...).
    cols : ndarray of int, (G, K, L)
        Model columns of ``z`` in each row.
    vals : ndarray, (G, K, L)
        Coefficients ``a``.
    rhs : ndarray, (G, K)
        Right-hand sides ``beta``.
    key : ndarray of int, (G, 3)
        ``(vehicle, step, object)`` of each group (object: obstacle or partner index).
    m_slot : ndarray of int, (K,), optional
        Soft variable of each row (``-1``: none); slots ``0..S-1``.
    m_coef : ndarray, (G, K), optional
        Coefficient ``c`` of the soft variable in each row.
    m_cost : ndarray, (G, S), optional
        Cost of each soft variable: > 0 penalty (its best value is 0), < 0 reward (best 1).
    reach : (ndarray, ndarray), optional
        Known bounds ``(lo, hi)`` of ``a.z`` over the reachable states, each (G, K),
        intersected with the interval bounds by :meth:`row_range` (see
        :func:`uavtraj.milp.constraints.reach_ranges`).
    """

    family: str
    cols: np.ndarray
    vals: np.ndarray
    rhs: np.ndarray
    key: np.ndarray | None = None
    m_slot: np.ndarray | None = None
    m_coef: np.ndarray | None = None
    m_cost: np.ndarray | None = None
    reach: tuple[np.ndarray, np.ndarray] | None = None

    def __post_init__(self) -> None:
        self.cols = np.asarray(self.cols, dtype=np.int64)
        G, K, L = self.cols.shape
        self.vals = np.broadcast_to(np.asarray(self.vals, dtype=float), (G, K, L))
        self.rhs = np.broadcast_to(np.asarray(self.rhs, dtype=float), (G, K))
        if self.key is None:
            self.key = np.zeros((G, 3), dtype=np.int64)
        self.key = np.asarray(self.key, dtype=np.int64).reshape(G, 3)
        if self.m_slot is not None:
            self.m_slot = np.asarray(self.m_slot, dtype=np.int64)
            S = int(self.m_slot.max()) + 1
            self.m_coef = np.broadcast_to(np.asarray(self.m_coef, dtype=float), (G, K))
            self.m_cost = np.broadcast_to(np.asarray(self.m_cost, dtype=float), (G, S))

    @property
    def shape(self) -> tuple[int, int]:
        """``(G, K)``."""
        return self.cols.shape[0], self.cols.shape[1]

    @property
    def n_soft(self) -> int:
        """Soft variables per group ``S`` (0 for a hard disjunction)."""
        return 0 if self.m_slot is None else int(self.m_slot.max()) + 1

    def m_best(self) -> np.ndarray:
        """Best value of each soft variable, (G, S): 1 for a reward, 0 for a penalty."""
        return (self.m_cost < 0).astype(float)

    @cached_property
    def _best_term(self) -> np.ndarray | float:
        """``c_k m_{s(k)}`` at the best soft values, (G, K); 0.0 for a hard disjunction.

        Computed once: the fields are set at construction and never reassigned."""
        return self._m_term(self.m_best()) if self.m_slot is not None else 0.0

    def _m_term(self, m: np.ndarray) -> np.ndarray:
        """``c_k m_{s(k)}`` for soft values ``m`` (G, S) -> (G, K)."""
        if self.m_slot is None:
            return np.zeros(self.shape)
        slot = np.maximum(self.m_slot, 0)
        return np.where(self.m_slot >= 0, self.m_coef * m[:, slot], 0.0)

    def row_range(self, lb: np.ndarray, ub: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Min and max of ``a.z`` over the bounds (interval arithmetic), each (G, K)."""
        lo_z, hi_z = lb[self.cols], ub[self.cols]
        a = self.vals
        lo = np.sum(np.minimum(a * lo_z, a * hi_z), axis=-1)
        hi = np.sum(np.maximum(a * lo_z, a * hi_z), axis=-1)
        if self.reach is not None:
            lo, hi = np.maximum(lo, self.reach[0]), np.minimum(hi, self.reach[1])
        return lo, hi

    def row_low(self, lb: np.ndarray, ub: np.ndarray) -> np.ndarray:
        """The min of :meth:`row_range` alone, (G, K) (the same arithmetic, half the work)."""
        lo_z, hi_z = lb[self.cols], ub[self.cols]
        a = self.vals
        lo = np.sum(np.minimum(a * lo_z, a * hi_z), axis=-1)
        return np.maximum(lo, self.reach[0]) if self.reach is not None else lo

    def row_floor(self, lb: np.ndarray, ub: np.ndarray) -> np.ndarray:
        """Smallest value of ``a.z + c m`` over the bounds, soft variables free in [0, 1] -> (G, K).

        A row whose floor exceeds ``beta`` cannot hold (see :meth:`never_satisfied`)."""
        lo = self.row_low(lb, ub)
        return lo if self.m_slot is None else lo + self._floor_term

    @cached_property
    def _floor_term(self) -> np.ndarray:
        """Smallest ``c_k m_{s(k)}`` over ``m`` in [0, 1], (G, K) (soft disjunctions; computed once)."""
        return np.where(self.m_slot >= 0, np.minimum(self.m_coef, 0.0), 0.0)

    def violation(self, x: np.ndarray, m: np.ndarray | None = None) -> np.ndarray:
        """``a.z + c m - beta`` at model point ``x`` (soft variables at ``m``, default best) -> (G, K)."""
        lin = (self.vals * x[self.cols]).sum(axis=-1)
        return lin + (self._best_term if m is None else self._m_term(m)) - self.rhs

    def satisfied(self, x: np.ndarray, tol: float = 1e-6) -> np.ndarray:
        """Whether each group holds at ``x`` with its soft variables at their best values -> (G,)."""
        return np.min(self.violation(x), axis=1) <= tol

    def always_satisfied(self, lb: np.ndarray, ub: np.ndarray, tol: float = 0.0) -> np.ndarray:
        """Groups that hold for every ``z`` in the bounds (at best soft values): never needed -> (G,)."""
        _, hi = self.row_range(lb, ub)
        return np.any(hi + self._best_term - self.rhs <= tol, axis=1)

    def never_satisfied(self, lb: np.ndarray, ub: np.ndarray, tol: float = 1e-9) -> np.ndarray:
        """Groups none of whose rows can hold for any ``z`` in the bounds (soft variables free) -> (G,).

        One such group makes the model infeasible.  A row counts as impossible when its
        smallest value exceeds its right-hand side by more than ``tol`` (the threshold at
        which :meth:`MilpBuilder.add_disjunction` fixes a binary at 1).
        """
        return np.all(self.row_floor(lb, ub) - self.rhs > tol, axis=1)

    def take(self, groups: np.ndarray) -> "Disjunction":
        """The sub-family of the given groups (int indices or a boolean mask)."""
        g = np.asarray(groups)
        return _take(self, np.flatnonzero(g) if g.dtype == bool else g.astype(np.int64))

    def best_offset(self) -> np.ndarray:
        """Objective contribution of each group whose soft variables sit at their best values -> (G,)."""
        if self.m_slot is None:
            return np.zeros(self.shape[0])
        return np.sum(np.minimum(self.m_cost, 0.0), axis=1)


@dataclass
class BuiltDisjunction:
    """The enforced part of a :class:`Disjunction` in a model.

    Attributes
    ----------
    spec : Disjunction
    groups : ndarray of int
        Indices of the enforced groups in ``spec``.
    b : ndarray of int, (len(groups), K)
        Binary columns (1: the row is relaxed).
    m : ndarray of int, (len(groups), S)
        Soft columns (empty second axis for a hard disjunction).
    bigm : ndarray, (len(groups), K)
        The constant of each row.
    """

    spec: Disjunction
    groups: np.ndarray
    b: np.ndarray
    m: np.ndarray
    bigm: np.ndarray

    def start(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Binary values for a warm start from model point ``x``: keep the least-violated row.

        Returns
        -------
        (columns, values)
        """
        if not self.groups.size:
            return np.zeros(0, dtype=np.int64), np.zeros(0)
        sub_viol = _take(self.spec, self.groups).violation(x)
        keep = np.argmin(sub_viol, axis=1)
        val = np.ones(self.b.shape)
        val[np.arange(len(keep)), keep] = 0.0
        return self.b.ravel(), val.ravel()


@dataclass
class BuiltSwitch:
    """The enforced part of a pair of :class:`Disjunction` configurations (see
    :meth:`MilpBuilder.add_switched_disjunction`).

    Attributes
    ----------
    specs : (Disjunction, Disjunction)
        Configuration 0 (switch at 0) and configuration 1 (switch at 1).
    groups : ndarray of int
        Indices of the enforced groups.
    switch : int
        Column of the switch binary (-1 when no group is enforced: no switch was added).
    b : ndarray of int, (len(groups), K)
        Binary columns shared by the two configurations (1: the row is relaxed).
    bigm : ndarray, (len(groups), K)
        The constant ``M`` of each row.
    """

    specs: tuple[Disjunction, Disjunction]
    groups: np.ndarray
    switch: int
    b: np.ndarray
    bigm: np.ndarray


def _take(d: Disjunction, g: np.ndarray) -> Disjunction:
    return Disjunction(d.family, d.cols[g], d.vals[g], d.rhs[g], d.key[g],
                       d.m_slot, None if d.m_coef is None else d.m_coef[g],
                       None if d.m_cost is None else d.m_cost[g],
                       None if d.reach is None else (d.reach[0][g], d.reach[1][g]))


class MilpBuilder:
    """Grow a sparse MILP by blocks of variables and rows (NumPy arrays, no per-scalar loops).

    Variables are created in blocks (:meth:`add_vars` returns their column indices in the
    requested shape); rows are added as ``(R, L)`` arrays of columns and coefficients.
    :meth:`build` assembles the CSC matrix with SciPy.
    """

    def __init__(self) -> None:
        self._lb: list[np.ndarray] = []
        self._ub: list[np.ndarray] = []
        self._c: list[np.ndarray] = []
        self._int: list[np.ndarray] = []
        self.n = 0
        self._rows: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        self._rl: list[np.ndarray] = []
        self._ru: list[np.ndarray] = []
        self.m = 0
        self.offset = 0.0
        self._cache: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None
        self._matrix: tuple[int, int, int, sp.csc_matrix] | None = None   # (blocks, m, n, A) of the last build
        self.built: list[BuiltDisjunction] = []

    # -- variables --------------------------------------------------------------------
    def add_vars(self, shape, lb=0.0, ub=np.inf, cost=0.0, integer: bool = False) -> np.ndarray:
        """Add ``prod(shape)`` columns; returns their indices with ``shape``."""
        shape = (shape,) if np.isscalar(shape) else tuple(shape)
        k = int(np.prod(shape)) if shape else 1
        self._lb.append(np.broadcast_to(np.asarray(lb, dtype=float), shape).ravel().copy())
        self._ub.append(np.broadcast_to(np.asarray(ub, dtype=float), shape).ravel().copy())
        self._c.append(np.broadcast_to(np.asarray(cost, dtype=float), shape).ravel().copy())
        self._int.append(np.full(k, bool(integer)))
        idx = np.arange(self.n, self.n + k).reshape(shape)
        self.n += k
        self._cache = None
        return idx

    def _arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        if self._cache is None:
            cat = (lambda parts, dt: np.concatenate(parts) if parts else np.zeros(0, dtype=dt))
            self._cache = (cat(self._lb, float), cat(self._ub, float), cat(self._c, float), cat(self._int, bool))
            self._lb, self._ub, self._c, self._int = [self._cache[0]], [self._cache[1]], [self._cache[2]], [self._cache[3]]
        return self._cache

    @property
    def lb(self) -> np.ndarray:
        """Lower bounds of all columns (a live array: assign into it to tighten)."""
        return self._arrays()[0]

    @property
    def ub(self) -> np.ndarray:
        """Upper bounds of all columns (a live array)."""
        return self._arrays()[1]

    @property
    def cost(self) -> np.ndarray:
        """Objective coefficients of all columns (a live array)."""
        return self._arrays()[2]

    @property
    def n_integer(self) -> int:
        """Number of integer columns so far."""
        return int(np.count_nonzero(self._arrays()[3]))

    # -- rows -------------------------------------------------------------------------
    def add_rows(self, cols, vals, lo=-np.inf, hi=np.inf) -> np.ndarray:
        """Add rows ``lo <= sum_l vals[r, l] x[cols[r, l]] <= hi``; ``cols, vals`` are (R, L)."""
        cols = np.asarray(cols, dtype=np.int64)
        if cols.ndim == 1:
            cols = cols[:, None]
        R = cols.shape[0]
        vals = np.broadcast_to(np.asarray(vals, dtype=float), cols.shape)
        rows = np.broadcast_to(np.arange(self.m, self.m + R)[:, None], cols.shape)
        self._rows.append((rows.ravel(), cols.ravel(), vals.ravel()))
        self._rl.append(np.broadcast_to(np.asarray(lo, dtype=float), (R,)).copy())
        self._ru.append(np.broadcast_to(np.asarray(hi, dtype=float), (R,)).copy())
        out = np.arange(self.m, self.m + R)
        self.m += R
        return out

    @property
    def n_blocks(self) -> int:
        """Calls of :meth:`add_rows` so far (the blocks of rows, in order)."""
        return len(self._rows)

    def set_block_bounds(self, block: int, lo=None, hi=None) -> None:
        """Replace the row bounds of the ``block``-th call of :meth:`add_rows` (None: keep)."""
        R = self._rl[block].size
        if lo is not None:
            self._rl[block] = np.broadcast_to(np.asarray(lo, dtype=float), (R,)).copy()
        if hi is not None:
            self._ru[block] = np.broadcast_to(np.asarray(hi, dtype=float), (R,)).copy()

    # -- disjunctions -----------------------------------------------------------------
    def add_disjunction(self, d: Disjunction, groups: np.ndarray | None = None, *,
                        bigm: str | float = "tight", m_cols: np.ndarray | None = None) -> BuiltDisjunction:
        """Enforce groups of ``d`` with binaries (all groups when ``groups`` is None).

        Parameters
        ----------
        d : Disjunction
        groups : ndarray of int or bool, optional
            Groups to enforce.  The others are treated as satisfied with their soft
            variables at their best values (their reward enters the objective offset), a
            relaxation: check them at the solution with :meth:`Disjunction.satisfied`.
        bigm : "tight" or float
            ``"tight"``: per-row constants from the column bounds (groups that always
            hold are skipped, impossible rows get their binary fixed at 1); a number: that
            constant for every row and every group enforced, as in the thesis.
        m_cols : ndarray of int (G, S), optional
            Existing columns to use as the soft variables of the groups of ``d`` (one
            row per group), created by the caller with their bounds and costs, e.g.
            before the binaries.  The builder then creates no soft variable, and groups
            it does not enforce add nothing to the objective offset (their columns are
            the caller's).
        """
        G, K = d.shape
        if groups is None:
            sel = np.arange(G)
        else:
            groups = np.asarray(groups)
            sel = np.flatnonzero(groups) if groups.dtype == bool else groups.astype(np.int64)
        lb, ub = self.lb, self.ub
        if isinstance(bigm, str):
            if bigm != "tight":
                raise ValueError(f"bigm must be 'tight' or a number, got {bigm!r}")
            keep = ~_take(d, sel).always_satisfied(lb, ub) if sel.size else np.zeros(0, bool)
            sel = sel[keep]
        rest = np.setdiff1d(np.arange(G), sel, assume_unique=True)
        if m_cols is None:
            self.offset += float(np.sum(d.best_offset()[rest]))
        sub = _take(d, sel)
        S = d.n_soft
        Gs = sel.size
        b = self.add_vars((Gs, K), lb=0.0, ub=1.0, integer=True)
        if m_cols is not None:
            m = np.asarray(m_cols, dtype=np.int64).reshape(G, S)[sel]
        elif S:
            m = self.add_vars((Gs, S), lb=0.0, ub=1.0, cost=sub.m_cost)
        else:
            m = np.zeros((Gs, 0), dtype=np.int64)
        lo, hi = sub.row_range(self.lb, self.ub)
        if S:
            c = sub.m_coef
            hi_m, lo_m = hi + np.maximum(c, 0.0), lo + np.minimum(c, 0.0)
        else:
            hi_m, lo_m = hi, lo
        if isinstance(bigm, str):
            M = np.maximum(hi_m - sub.rhs, 0.0)
            impossible = lo_m - sub.rhs > 1e-9
            if impossible.any():
                self.lb[b[impossible]] = 1.0
        else:
            M = np.full((Gs, K), float(bigm))
        if Gs:
            L = d.cols.shape[2]
            cols = [sub.cols.reshape(Gs * K, L)]
            vals = [sub.vals.reshape(Gs * K, L)]
            if S:
                slot = np.maximum(d.m_slot, 0)
                cols.append(m[:, slot].reshape(-1, 1))
                vals.append(np.where(d.m_slot >= 0, sub.m_coef, 0.0).reshape(-1, 1))
            cols.append(b.reshape(-1, 1))
            vals.append(-M.reshape(-1, 1))
            self.add_rows(np.hstack(cols), np.hstack(vals), hi=sub.rhs.reshape(-1))
            self.add_rows(b, 1.0, hi=K - 1.0)
        out = BuiltDisjunction(d, sel, b, m, M)
        self.built.append(out)
        return out

    def add_switched_disjunction(self, d0: Disjunction, d1: Disjunction, *, tol: float = 0.0) -> BuiltSwitch:
        r"""Enforce the groups of ``d0`` or those of ``d1``, chosen by one switch binary ``s``.

        ``d0`` and ``d1`` are two configurations of the same ``G`` groups of ``K`` rows on
        the same columns (the right and the left loiter circle of eqs. 7.4.9-7.4.10);
        the binaries ``b`` of a group are shared by both, and one switch ``s`` serves all
        groups:

        .. math::
            a^0_k z - O^0_k s - M_k b_k \le eta^0_k, \qquad
            a^1_k z + O^1_k s - M_k b_k \le eta^1_k + O^1_k, \qquad
            \sum_k b_k \le K - 1,

        with :math:`O^c_k = \max(0, \max_z a^c_k z - eta^c_k)` over the column bounds and
        :math:`M_k = \max(O^0_k, O^1_k)`.  A group one of whose rows holds over the whole
        bounds (within ``tol``) in both configurations is dropped; no binary is fixed (check
        :meth:`Disjunction.never_satisfied` of both configurations first).  Soft variables
        are not supported.

        Parameters
        ----------
        d0, d1 : Disjunction
            Hard disjunctions of the same shape on the same columns.
        tol : float
            Tolerance of a row that always holds.

        Returns
        -------
        BuiltSwitch
            ``switch == -1`` when no group is enforced (no column was added).
        """
        if d0.m_slot is not None or d1.m_slot is not None:
            raise ValueError("add_switched_disjunction takes hard disjunctions (no soft variables)")
        if d0.cols.shape != d1.cols.shape or not np.array_equal(d0.cols, d1.cols):
            raise ValueError("the two configurations must hold the same groups on the same columns")
        G, K = d0.shape
        L = d0.cols.shape[2]
        lb, ub = self.lb, self.ub
        hi0 = d0.row_range(lb, ub)[1] - d0.rhs
        hi1 = d1.row_range(lb, ub)[1] - d1.rhs
        keep = ~np.any((hi0 <= tol) & (hi1 <= tol), axis=1)
        sel = np.flatnonzero(keep)
        Gs = sel.size
        if not Gs:
            return BuiltSwitch((d0, d1), sel, -1, np.zeros((0, K), dtype=np.int64), np.zeros((0, K)))
        s = int(self.add_vars(1, lb=0.0, ub=1.0, integer=True)[0])
        b = self.add_vars((Gs, K), lb=0.0, ub=1.0, integer=True)
        hi0, hi1 = hi0[sel], hi1[sel]
        M = np.maximum(np.maximum(hi0, hi1), 0.0)
        O0, O1 = np.maximum(hi0, 0.0), np.maximum(hi1, 0.0)
        z = d0.cols[sel].reshape(Gs * K, L)
        cols = np.column_stack([z, np.full(Gs * K, s), b.reshape(-1)])
        self.add_rows(cols, np.column_stack([d0.vals[sel].reshape(Gs * K, L), -O0.reshape(-1), -M.reshape(-1)]),
                      hi=d0.rhs[sel].reshape(-1))
        self.add_rows(cols, np.column_stack([d1.vals[sel].reshape(Gs * K, L), O1.reshape(-1), -M.reshape(-1)]),
                      hi=(d1.rhs[sel] + O1).reshape(-1))
        self.add_rows(b, 1.0, hi=K - 1.0)
        return BuiltSwitch((d0, d1), sel, s, b, M)

    # -- output -----------------------------------------------------------------------
    def build(self) -> SparseMilp:
        """The assembled :class:`~uavtraj.milp._highs.SparseMilp` (zero coefficients dropped)."""
        lb, ub, c, integer = self._arrays()
        if self._rows:
            A = self._assembled()
            rl, ru = np.concatenate(self._rl), np.concatenate(self._ru)
        else:
            A = sp.csc_matrix((0, self.n))
            rl = ru = np.zeros(0)
        return SparseMilp(c=c.copy(), lb=lb.copy(), ub=ub.copy(), A=A, rl=rl, ru=ru, integer=integer.copy(),
                          offset=self.offset)

    def _assembled(self) -> sp.csc_matrix:
        """The constraint matrix (canonical CSC), assembled once for the same rows and columns.

        Rows are only ever appended, so the counts of blocks, rows and columns identify it;
        a copy shares it until rows or columns are added.  Callers never modify it."""
        tag = (len(self._rows), self.m, self.n)
        if self._matrix is not None and self._matrix[:3] == tag:
            return self._matrix[3]
        r = np.concatenate([t[0] for t in self._rows])
        k = np.concatenate([t[1] for t in self._rows])
        v = np.concatenate([t[2] for t in self._rows])
        nz = v != 0.0
        A = sp.csc_matrix((v[nz], (r[nz], k[nz])), shape=(self.m, self.n))
        A.sum_duplicates()
        self._matrix = (*tag, A)
        return A

    def copy(self) -> "MilpBuilder":
        """An independent copy (to add different disjunctions to the same base model)."""
        out = MilpBuilder()
        lb, ub, c, integer = self._arrays()
        out._lb, out._ub, out._c, out._int = [lb.copy()], [ub.copy()], [c.copy()], [integer.copy()]
        out.n = self.n
        out._rows = list(self._rows)
        out._rl, out._ru = list(self._rl), list(self._ru)
        out.m = self.m
        out.offset = self.offset
        out.built = list(self.built)
        out._matrix = self._matrix
        return out
