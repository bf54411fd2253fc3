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

:func:`solve_disjunctive` adds exact devices, each of which leaves the optimal cost
unchanged (``tests/test_milp_disjunctive.py`` checks each against HiGHS' MILP on the plain
big-M model; ``benchmarks/bench_milp.py`` times them on Example 1):

* one node LP for the whole search (:class:`~uavtraj.milp._node_lp.NodeLp`): every
  alternative's row is in it with an infinite bound until forced, so a node is a few bound
  changes and a dual simplex from its parent's basis (Devex weights, row-switch pricing),
  never a rebuild;
* the 1-norm slacks as a variable split (:math:`z - z_f = p - q`, cost :math:`p + q`; two
  rows fewer per slack) and the rows implied by the reachable bounds dropped;
* node bound propagation along the path (:class:`~uavtraj.milp._propagation.Propagator`):
  a forced wall bounds the positions at every step, so alternatives that cannot hold are
  not branched on and a group left with one alternative is forced;
* mirror symmetry (:func:`mirror`, from :mod:`uavtraj.milp._symmetry`): if reflecting about
  an axis maps every row, column bound, cost coefficient and disjunction of the model onto
  the model (checked on the model's data), one coordinate at one step is bounded to its
  side of the axis;
* children solved as soon as their parent is branched and queued by their own values
  (best-first).

The search is :class:`_Search` (its pool of nodes, the root and its symmetry cut, one node,
branching) with the switches of these devices in :class:`_Devices`; the certificate is
:class:`_Certificate`; the groups that are not trivial, of all families, are one flat array
(:class:`_FlatGroups`), so choosing the group to branch on and the groups to force is one
computation per node.  The first implementation, which built and solved every node LP from
scratch, is the benchmark's baseline (``benchmarks/_disjunctive_rebuild.py``).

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

from ..errors import ScenarioError
from ._highs import SolverOptions, remaining
from ._node_lp import NodeLp
from ._propagation import Propagator
from ._symmetry import mirror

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


def _by_family(groups) -> dict[int, list[int]]:
    """``(family, group)`` pairs as the list of groups of each family."""
    out: dict[int, list[int]] = {}
    for (f, g) in groups:
        out.setdefault(f, []).append(g)
    return out


class _FlatGroups:
    """The groups of every family that are not trivial, flattened in family order (one array for all).

    Violations and possible-alternative counts of all families are then one computation
    each instead of one per family.  Rows have at most two terms (padded with a zero
    coefficient), so each row's sum is one addition in either order and every value equals
    :meth:`Disjunction.violation`'s (a zero may change sign).

    Parameters
    ----------
    fams : list of Disjunction
    nontrivial : list of ndarray of bool
        Per family, (G,): the groups that are not trivial.
    """

    L = 2                                            #: terms per row (the most any family may have here)

    def __init__(self, fams, nontrivial) -> None:
        cols, vals, term, rhs, fam, grp, size = [], [], [], [], [], [], []
        self.pos: list[np.ndarray] = []              # per family, (G,): flat index of each group (-1: trivial)
        start = 0
        for f, d in enumerate(fams):
            g = np.flatnonzero(nontrivial[f])
            G, K, terms = d.cols.shape
            c = np.zeros((g.size, K, self.L), dtype=np.int64)
            v = np.zeros((g.size, K, self.L))
            c[..., :terms], v[..., :terms] = d.cols[g], d.vals[g]
            cols.append(c.reshape(-1, self.L))
            vals.append(v.reshape(-1, self.L))
            term.append(np.broadcast_to(d._best_term, (G, K))[g].ravel())
            rhs.append(d.rhs[g].ravel())
            fam.append(np.full(g.size, f, dtype=np.int64))
            grp.append(g)
            size.append(np.full(g.size, K, dtype=np.int64))
            pos = np.full(G, -1, dtype=np.int64)
            pos[g] = start + np.arange(g.size)
            self.pos.append(pos)
            start += g.size
        cat = (lambda parts, dt: np.concatenate(parts) if parts else np.zeros(0, dt))
        self.cols = cat(cols, np.int64).reshape(-1, self.L)
        self.vals = cat(vals, float).reshape(-1, self.L)
        self.term, self.rhs = cat(term, float), cat(rhs, float)
        self.family, self.group = cat(fam, np.int64), cat(grp, np.int64)
        self.starts = np.concatenate([[0], np.cumsum(cat(size, np.int64))[:-1]]).astype(np.int64)
        self.n = int(self.family.size)

    @staticmethod
    def fits(fams) -> bool:
        """Whether every family's rows have at most :attr:`L` terms."""
        return all(d.cols.shape[2] <= _FlatGroups.L for d in fams)

    def group_violation(self, x: np.ndarray) -> np.ndarray:
        """Per flat group, the least ``a.z + c m - beta`` of its alternatives at ``x`` (soft variables at
        their best values) -> (n,)."""
        if not self.n:
            return np.zeros(0)
        lin = (self.vals * x[self.cols]).sum(axis=-1)
        return np.minimum.reduceat((lin + self.term) - self.rhs, self.starts)

    def index(self, groups) -> list[int]:
        """Flat indices of ``(family, group)`` pairs (groups that are not trivial)."""
        return [int(self.pos[f][g]) for (f, g) in groups]


def _limit(options: SolverOptions, t0: float, nodes: int) -> str:
    """The limit that ends the search before another node ("" if none): the node budget first."""
    if options.node_limit and nodes >= options.node_limit:
        return "node_limit"
    return "time_limit" if remaining(options, t0) <= 0 else ""


def _lp_failed(options: SolverOptions, t0: float) -> str:
    """Status of a search ended by a node problem without an answer: the clock, or an error."""
    return "time_limit" if remaining(options, t0) <= 0 else "error"



@dataclass(frozen=True)
class _Devices:
    """The exact devices of the search (see :func:`solve_disjunctive`); each leaves the optimal cost unchanged."""

    symmetry: bool = True
    propagate: bool = True
    keep_basis: bool = True
    split: bool = True
    eager: bool = True
    branching: str = "violation"

    def __post_init__(self) -> None:
        if self.branching not in ("violation", "fewest"):
            raise ScenarioError(f"must be 'violation' or 'fewest', got {self.branching!r}", "branching")


class _Search:
    """One run of the branch and bound over the persistent node LP (:func:`solve_disjunctive`).

    A node is an entry ``(bound, depth, forced, plo, phi, basis, pre)``: the value that bounds
    its subtree, its depth, its forced alternatives (``(family, group, alternative)``), its
    position bounds [m] (:class:`~uavtraj.milp._propagation.Propagator`), the basis its LP
    starts from, and ``pre = (value, x, family, group)`` when its LP is solved already
    (eager children), else None.  While there is no incumbent and fewer than ``plunge``
    nodes are solved, nodes are taken from a stack (depth-first, closest alternative on
    top); otherwise from a heap ordered by bound, then depth (deepest first), then the order
    of insertion.

    Parameters
    ----------
    problem : TrajectoryProblem
    options : SolverOptions
    devices : _Devices
    tol : float
        Violation tolerance of a group [m or m/s].
    plunge : int
        Nodes searched depth-first for a first incumbent.
    """

    def __init__(self, problem, options: SolverOptions, devices: _Devices, *, tol: float, plunge: int) -> None:
        self.t0 = time.perf_counter()               # the time limit counts the LP's construction
        self.problem, self.options, self.dev = problem, options, devices
        self.tol, self.plunge = tol, plunge
        self.fams = problem.disjunctions
        self.lb, self.ub = problem.base.lb.copy(), problem.base.ub.copy()
        self.trivial = [d.always_satisfied(self.lb, self.ub) for d in self.fams]
        self.nontrivial = [~t for t in self.trivial]
        self.flat = _FlatGroups(self.fams, self.nontrivial) if _FlatGroups.fits(self.fams) else None
        self.lp = NodeLp(problem, self.fams, self.trivial, options, split=devices.split, drop_redundant=devices.split)
        self.prop = Propagator(problem, self.fams, self.lb, self.ub)
        self.cert = _Certificate(options)
        self.sym: tuple[int, float] | None = None
        self.allowed_at_root: list[np.ndarray] = []
        self.stack: list[tuple] = []
        self.heap: list[tuple] = []
        self.counter = 0
        self.nodes = self.lps = self.pruned_early = 0
        self.stopped = ""
        self.left: list[float] = []                 # values of the nodes taken but not finished when a limit stops

    # -- the search ---------------------------------------------------------------------
    def run(self, start: np.ndarray | None) -> DisjunctiveOutcome:
        """Search from the root (and the warm node of ``start``, tried first); the outcome."""
        plo0, phi0 = self._root_bounds()
        self.allowed_at_root = self.prop.possible(plo0, phi0)
        root = self._settle((), plo0, phi0, ())
        if root is None:
            return DisjunctiveOutcome("infeasible", None, np.nan, np.inf, np.nan, time.perf_counter() - self.t0, 0,
                                      self.lps, "a group has no alternative within the reachable bounds")
        self.stack.append((-np.inf, 0, *root, None, None))
        if start is not None:
            warm = self._warm_node(root, start)
            if warm is not None:
                self.stack.append(warm)
        self._explore()
        return self._outcome()

    def _explore(self) -> None:
        """Take, solve and branch nodes until none is left or a limit stops; then reopen what the gap no longer covers."""
        while True:
            while (self.stack or self.heap) and not self.stopped:
                self.stopped = _limit(self.options, self.t0, self.nodes)
                if self.stopped:
                    break
                bound, depth, forced, plo, phi, basis, pre = self._take()
                if self.cert.prunes(bound):
                    self.cert.park(bound, (bound, depth, forced, plo, phi))
                    continue
                if pre is None:
                    solved = self._solve_taken(bound, depth, forced, plo, phi, basis)
                    if solved is None:          # closed, or a limit stopped the search
                        continue
                    value, x, f, g, basis = solved
                    fresh = True                # the LP holds this node's optimum
                else:
                    value, x, f, g = pre
                    fresh = False
                kids = self._children(forced, plo, phi, x, f, g)
                self._push(self._evaluate(kids, value, depth, basis, fresh))
            back = [] if self.stopped else self.cert.reopen()
            if not back:
                return
            for (b_, d_, f_, plo_, phi_) in back:  # closed by the gap of an incumbent since improved
                self._heap_push((b_, d_, f_, plo_, phi_, None, None))

    def _outcome(self) -> DisjunctiveOutcome:
        elapsed = time.perf_counter() - self.t0
        stats = (f"LP time {self.lp.lp_time:.3f} s, {self.lp.iterations} simplex iterations, {self.pruned_early} "
                 f"children closed by propagation, {self.cert.n_parked} nodes closed by the gap"
                 + ("" if self.sym is None else f", mirror symmetry about {'xy'[self.sym[0]]} = {self.sym[1]:g}"))
        return self.cert.outcome(self.stopped, self._open_bounds(), elapsed, self.nodes, self.lps, stats)

    # -- the root -----------------------------------------------------------------------
    def _root_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Position bounds of the root [m]; with a mirror symmetry, the cut of the mirrored coordinate.

        The coordinate is the first of the mirror axis that the root LP's most violated group
        constrains; its upper bound becomes the axis, carried along the path."""
        plo0, phi0 = self.prop.root()
        self.sym = mirror(self.problem) if self.dev.symmetry else None
        if self.sym is None:
            return plo0, phi0
        _, _, x0 = self._node_lp(())
        f0, g0, _ = (-1, -1, 0.0) if x0 is None else self._worst(x0, set())
        if f0 < 0:
            return plo0, phi0
        axis, c = self.sym
        mir = np.asarray(self.problem.layout.s[..., axis]).ravel()
        hit = np.flatnonzero(np.isin(mir, self.fams[f0].cols[g0].ravel()))
        if not hit.size:
            return plo0, phi0
        j = int(mir[hit[0]])
        self.ub[j] = min(self.ub[j], c)             # self.ub is the propagator's bound array too
        self.lp.set_col_upper(j, self.ub[j])
        plo0, phi0 = self.prop.root()
        self.prop.carry_column_upper(phi0, j, self.ub[j])
        return plo0, phi0

    def _warm_node(self, root: tuple, start: np.ndarray) -> tuple | None:
        """The node that forces, for every group ``start`` violates, the possible alternative closest to it."""
        warm = []
        poss0 = self.prop.possible(root[1], root[2])
        done = {(f, g) for (f, g, _) in root[0]}
        for f, d in enumerate(self.fams):
            viol = d.violation(start)
            bad = np.flatnonzero((np.min(viol, axis=1) > self.tol) & ~self.trivial[f])
            for g in bad:
                if (f, int(g)) in done:
                    continue
                ks = [k for k in np.argsort(viol[g]) if poss0[f][g, k]]
                if ks:
                    warm.append((f, int(g), int(ks[0])))
        if not warm:
            return None
        w = self._settle(root[0], root[1], root[2], tuple(warm))
        return None if w is None else (-np.inf, len(w[0]), *w, None, None)

    # -- one node -----------------------------------------------------------------------
    def _node_lp(self, forced: tuple, basis=None) -> tuple[float, float, np.ndarray | None]:
        """(value, cost, solution) of a node's LP (:meth:`NodeLp.solve`); nan without time left."""
        secs = remaining(self.options, self.t0)
        if secs <= 0:
            return np.nan, np.nan, None
        self.lps += 1
        return self.lp.solve(forced, secs, basis)

    def _solve_taken(self, bound: float, depth: int, forced: tuple, plo, phi, basis):
        """Solve a node taken from the pool: ``(value, x, family, group, basis)`` to branch on, or None.

        None when the node is closed (:meth:`_classify`) or its LP gave no answer (then the
        search stops with the node's ``bound`` left open)."""
        value, cost, x = self._node_lp(forced, basis if self.dev.keep_basis else None)
        self.nodes += 1
        if x is None and np.isnan(value):
            self.stopped = _lp_failed(self.options, self.t0)
            self.left = [bound]
            return None
        fg = self._classify(value, cost, x, forced, plo, phi, depth)
        if fg is None:
            return None
        return value, x, *fg, (self.lp.basis() if self.dev.keep_basis else None)

    def _classify(self, value: float, cost: float, x: np.ndarray | None, forced: tuple, plo, phi, depth: int):
        """None: closed (infeasible, a plan, or kept by the gap); else the group to branch on."""
        if x is None:
            return None
        f, g, _ = self._worst(x, {(ff, gg) for (ff, gg, _) in forced},
                              self.prop.possible(plo, phi) if self.dev.branching == "fewest" else None)
        if f < 0:
            self.cert.offer(cost, value, x)
            return None
        if self.cert.prunes(value):
            self.cert.park(value, (value, depth, forced, plo, phi))
            return None
        return f, g

    def _worst(self, x: np.ndarray, forced_groups: set, poss=None) -> tuple[int, int, float]:
        """(family, group, violation) of the free group to branch on, or (-1, -1, 0).

        The most violated one; with ``branching="fewest"`` and the node's possible
        alternatives ``poss``, the violated group with the fewest alternatives (ties: the
        most violated)."""
        if self.flat is not None and not (self.dev.branching == "fewest" and poss is not None):
            return self._worst_flat(x, forced_groups)
        best, key = (-1, -1, 0.0), (-np.inf, -np.inf)
        by_family = _by_family(forced_groups)
        for f, d in enumerate(self.fams):
            v = d.violation(x).min(axis=1)
            v[self.trivial[f]] = -np.inf
            if f in by_family:
                v[by_family[f]] = -np.inf
            bad = v > self.tol
            if not bad.any():
                continue
            if self.dev.branching == "fewest" and poss is not None:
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

    def _worst_flat(self, x: np.ndarray, forced_groups: set) -> tuple[int, int, float]:
        """:meth:`_worst` with the most violated group over :class:`_FlatGroups` (the same choice: the
        first family, then the first group, of the greatest violation)."""
        v = self.flat.group_violation(x)
        if forced_groups:
            v[self.flat.index(forced_groups)] = -np.inf
        if not v.size:
            return -1, -1, 0.0
        i = int(np.argmax(v))
        if not v[i] > self.tol:
            return -1, -1, 0.0
        return int(self.flat.family[i]), int(self.flat.group[i]), float(v[i])

    def _settle(self, forced: tuple, plo: np.ndarray, phi: np.ndarray, new: tuple):
        """Add ``new`` to a node; propagate; force groups left with one alternative.

        Returns (forced, plo, phi) or None when some group has no possible alternative."""
        forced = forced + new
        if not self.dev.propagate:
            return forced, plo, phi
        plo, phi = plo.copy(), phi.copy()
        self.prop.tighten(plo, phi, new)
        while True:
            units = self._units(forced, plo, phi)
            if units is None:
                return None
            if not units:
                return forced, plo, phi
            forced = forced + units
            self.prop.tighten(plo, phi, units)

    def _units(self, forced: tuple, plo: np.ndarray, phi: np.ndarray) -> tuple | None:
        """The free groups left with one possible alternative, forced to it; None when one has none."""
        poss = self.prop.possible(plo, phi)
        if self.flat is not None:
            return self._units_flat(forced, poss)
        counts = self.prop.counts(poss)
        fixed = _by_family((f, g) for (f, g, _) in forced)
        units = []
        for f, P in enumerate(poss):
            cnt = counts[f]
            free = self.nontrivial[f].copy()
            if f in fixed:
                free[fixed[f]] = False
            if np.any(free & (cnt == 0)):
                return None
            units.extend((f, int(g), int(np.argmax(P[g]))) for g in np.flatnonzero(free & (cnt == 1)))
        return tuple(units)

    def _units_flat(self, forced: tuple, poss: list[np.ndarray]) -> tuple | None:
        """:meth:`_units` over :class:`_FlatGroups` (the same units, in the same order)."""
        fl = self.flat
        counts = self.prop.counts(poss)             # counted once per answer of possible
        cnt = np.concatenate([c[nt] for c, nt in zip(counts, self.nontrivial)]) if fl.n else np.zeros(0, np.int64)
        free = np.ones(cnt.size, dtype=bool)
        if forced:
            free[fl.index((f, g) for (f, g, _) in forced)] = False
        if np.any(free & (cnt == 0)):
            return None
        return tuple((int(fl.family[i]), int(fl.group[i]), int(np.argmax(poss[fl.family[i]][fl.group[i]])))
                     for i in np.flatnonzero(free & (cnt == 1)))

    # -- branching ----------------------------------------------------------------------
    def _children(self, forced: tuple, plo, phi, x: np.ndarray, f: int, g: int) -> list[tuple]:
        """One settled child ``(forced, plo, phi)`` per possible alternative of group ``g``, closest first."""
        viol = self.fams[f].violation(x)[g]
        allowed = self.prop.possible(plo, phi)[f][g] if self.dev.propagate else self.allowed_at_root[f][g]
        kids = []
        for k in np.argsort(viol):
            if not allowed[k]:
                continue
            ch = self._settle(forced, plo, phi, ((f, g, int(k)),))
            if ch is None:
                self.pruned_early += 1
            else:
                kids.append(ch)
        return kids

    def _evaluate(self, kids: list[tuple], value: float, depth: int, basis, fresh: bool) -> list[tuple]:
        """Pool entries of a parent's children; ``eager``: each solved now and kept unless closed.

        ``fresh``: the LP holds the parent's optimum, so the first child starts from it (no
        basis to set).  An LP without an answer stops the search with the parent's value
        (a bound of every child) left open."""
        entries = []
        for forced, plo, phi in kids:
            if not self.dev.eager:
                entries.append((value, depth + 1, forced, plo, phi, basis, None))
                continue
            cvalue, ccost, cx = self._node_lp(forced, None if fresh or not self.dev.keep_basis else basis)
            self.nodes += 1
            fresh = False
            if cx is None and np.isnan(cvalue):
                self.stopped = _lp_failed(self.options, self.t0)
                self.left = [value]
                break
            cfg = self._classify(cvalue, ccost, cx, forced, plo, phi, depth + 1)
            if cfg is not None:
                entries.append((cvalue, depth + 1, forced, plo, phi, self.lp.basis() if self.dev.keep_basis else None,
                                (cvalue, cx) + cfg))
        return entries

    # -- the pool -----------------------------------------------------------------------
    def _diving(self) -> bool:
        """Whether the search is still depth-first: no incumbent and fewer than ``plunge`` nodes."""
        return not np.isfinite(self.cert.incumbent) and self.nodes < self.plunge

    def _take(self) -> tuple:
        """The next node: the top of the stack while diving, else the heap's least (the stack joins it)."""
        if self.stack and self._diving():
            return self.stack.pop()
        for e in self.stack:                        # first incumbent found: the rest of the dive joins the heap
            self._heap_push(e)
        self.stack = []
        bound, negdepth, _, *rest = heapq.heappop(self.heap)
        return (bound, -negdepth, *rest)

    def _push(self, entries: list[tuple]) -> None:
        if self._diving():
            self.stack.extend(reversed(entries))   # closest alternative on top
        else:
            for e in entries:
                self._heap_push(e)

    def _heap_push(self, e: tuple) -> None:
        heapq.heappush(self.heap, (e[0], -e[1], self.counter) + tuple(e[2:]))
        self.counter += 1

    def _open_bounds(self) -> list[float]:
        return [h[0] for h in self.heap] + [s[0] for s in self.stack] + self.left


def solve_disjunctive(problem, options: SolverOptions = SolverOptions(), *, start: np.ndarray | None = None,
                      tol: float = 1e-6, plunge: int = 0, symmetry: bool = True, propagate: bool = True,
                      keep_basis: bool = True, split: bool = True, branching: str = "violation",
                      eager: bool = True) -> DisjunctiveOutcome:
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
        first).
    symmetry : bool
        When the problem is mirror-symmetric (:func:`mirror`), bound the mirrored
        coordinate at the step of the root LP's most violated group to its side of the
        axis (exact for the optimal cost).
    propagate : bool
        Node bound propagation (:class:`~uavtraj.milp._propagation.Propagator`):
        impossible alternatives are not branched on, a group left with one alternative is
        forced, a group left with none closes the node, without solving an LP.
    keep_basis : bool
        Start each node's dual simplex from its parent's optimal basis (else from the basis
        of the node solved just before).
    split : bool
        Node LP with the 1-norm slacks as a variable split and the rows implied by the
        column bounds dropped (:meth:`~uavtraj.milp._node_lp.NodeLp._split`): two rows
        fewer per slack.
    branching : {"violation", "fewest"}
        Branch on the most violated group, or on the violated group with the fewest
        possible alternatives.
    eager : bool
        Solve a node's children as soon as it is branched (from its basis, the first one
        without refactorising) and queue them by their own LP values; False: queue them
        by the parent's value and solve them when taken.

    Returns
    -------
    DisjunctiveOutcome
        ``bound`` is the least value among the incumbent, the open nodes and the nodes
        closed by the gap, ``gap`` is computed from it; ``message`` reports the LP time, the
        simplex iterations and the nodes closed by the gap.

    Raises
    ------
    ScenarioError
        ``branching`` is neither ``"violation"`` nor ``"fewest"``.
    """
    devices = _Devices(symmetry=symmetry, propagate=propagate, keep_basis=keep_basis, split=split, eager=eager,
                       branching=branching)
    return _Search(problem, options, devices, tol=tol, plunge=plunge).run(start)
