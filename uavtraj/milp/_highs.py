"""The HiGHS end of the MILP planners: one sparse model in, one outcome with a status out.

The model is passed in a single call (``Highs.passModel`` with column-wise CSC arrays and
an integrality vector), solved single-threaded with a time limit and a relative MIP gap,
with all solver output switched off.  Only the public API of ``highspy`` is used (the
``Highs`` class and the enums and constants of the package); the versions checked are
pinned in ``pyproject.toml``.  A warm start is a (partial) assignment of the
integer columns given to ``Highs.setSolution``: HiGHS fixes them, completes the
continuous part with an LP and, when that is feasible, starts branch and bound from it.

Solver trouble never escapes as an exception: a node budget, a time limit, infeasibility
or an internal error is a :class:`SolveOutcome` with a status (``"optimal"``,
``"node_limit"``, ``"time_limit"``, ``"infeasible"``, ``"error"``) and, when HiGHS found one, the best incumbent.  The bound
of an outcome is what HiGHS proved (its MIP dual bound; an LP's optimal value; ``-inf``
when nothing was proved) and the gap is computed from it.

Examples
--------
>>> import numpy as np, scipy.sparse as sp
>>> A = sp.csc_matrix(np.array([[1.0, 2.0], [3.0, 1.0]]))
>>> m = SparseMilp(c=np.array([-1.0, -1.0]), lb=np.zeros(2), ub=np.full(2, np.inf), A=A,
...                rl=np.full(2, -np.inf), ru=np.array([4.0, 6.0]), integer=np.array([True, True]))
>>> out = solve(m)
>>> out.status, round(out.objective, 6), bool(out.bound <= out.objective)
('optimal', -2.0, True)
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp

from ..errors import ScenarioError

__all__ = ["SolverOptions", "SparseMilp", "SolveOutcome", "solve", "STATUSES"]

#: Statuses of :class:`SolveOutcome`.
STATUSES = ("optimal", "node_limit", "time_limit", "infeasible", "error")


@dataclass(frozen=True)
class SolverOptions:
    """HiGHS settings of one solve.

    Parameters
    ----------
    time_limit : float or None
        Wall-clock limit of one solve [s] (HiGHS ``time_limit``): a safety net, since a
        solve it stops depends on the machine and its load (the status then says
        ``"time_limit"``).  ``None``: no wall-clock limit (the registry's targets).
    mip_rel_gap : float
        Relative optimality gap at which branch and bound stops (``mip_rel_gap``).
    mip_abs_gap : float
        Absolute gap at which it stops (``mip_abs_gap``), in the units of the objective.
    threads : int
        HiGHS threads; 1 by default (parallelise over scenarios, not inside a solve).
    random_seed : int
        HiGHS ``random_seed`` (with one thread and no time limit reached, a solve is
        deterministic).
    node_limit : int or None
        Deterministic work budget: branch-and-bound nodes (HiGHS ``mip_max_nodes``; the
        node LPs of :mod:`uavtraj.milp.disjunctive`).  A solve it stops has status
        ``"node_limit"`` and is the same on every machine.  ``None``: unlimited.
    presolve : bool
        HiGHS presolve on/off.
    restart : bool
        Allow HiGHS to restart the root node (``mip_allow_restart``); off pays for small
        problems solved many times.
    """

    time_limit: float | None = 60.0
    mip_rel_gap: float = 1e-4
    mip_abs_gap: float = 1e-6
    threads: int = 1
    random_seed: int = 0
    node_limit: int | None = None
    presolve: bool = True
    restart: bool = True

    def __post_init__(self) -> None:
        if self.time_limit is not None and not (self.time_limit > 0 and np.isfinite(self.time_limit)):
            raise ScenarioError(f"must be a positive finite number of seconds or None, got {self.time_limit}",
                                "time_limit")
        if not self.mip_rel_gap >= 0:
            raise ScenarioError(f"must be >= 0, got {self.mip_rel_gap}", "mip_rel_gap")
        if not self.mip_abs_gap >= 0:
            raise ScenarioError(f"must be >= 0, got {self.mip_abs_gap}", "mip_abs_gap")
        if int(self.threads) < 1:
            raise ScenarioError(f"must be >= 1, got {self.threads}", "threads")
        if self.node_limit is not None and int(self.node_limit) < 1:
            raise ScenarioError(f"must be >= 1 or None, got {self.node_limit}", "node_limit")


@dataclass
class SparseMilp:
    """A mixed-integer linear program ``min c.x + offset`` s.t. ``rl <= A x <= ru``, ``lb <= x <= ub``.

    Attributes
    ----------
    c, lb, ub : ndarray (n,)
    A : scipy.sparse.csc_matrix (m, n)
    rl, ru : ndarray (m,)
    integer : ndarray of bool (n,)
    offset : float
    """

    c: np.ndarray
    lb: np.ndarray
    ub: np.ndarray
    A: sp.csc_matrix
    rl: np.ndarray
    ru: np.ndarray
    integer: np.ndarray
    offset: float = 0.0

    @property
    def n_vars(self) -> int:
        return int(self.c.size)

    @property
    def n_rows(self) -> int:
        return int(self.rl.size)

    @property
    def n_integer(self) -> int:
        return int(np.count_nonzero(self.integer))

    def objective(self, x: np.ndarray) -> float:
        """``c.x + offset`` at ``x``."""
        return float(self.c @ x + self.offset)

    def max_violation(self, x: np.ndarray) -> float:
        """Largest violation of a row or a bound at ``x`` (0 for a feasible point)."""
        ax = self.A @ x
        v = [np.max(self.rl - ax, initial=0.0), np.max(ax - self.ru, initial=0.0),
             np.max(self.lb - x, initial=0.0), np.max(x - self.ub, initial=0.0)]
        return float(max(v))


@dataclass
class SolveOutcome:
    """Result of one HiGHS solve.

    Attributes
    ----------
    status : str
        ``"optimal"`` (within ``mip_rel_gap``), ``"node_limit"`` (the node budget ended
        it; see ``has_solution``), ``"time_limit"`` (the wall-clock limit ended it),
        ``"infeasible"``, ``"error"``.
    x : ndarray or None
        Best solution found (None when there is none).
    objective : float
        Objective at ``x`` (nan without a solution).
    bound : float
        Proven lower bound of the optimum, in the units of the objective: HiGHS' MIP dual
        bound, the optimal value of an LP, ``-inf`` when nothing was proved (an LP
        stopped early, an error, a model HiGHS found unbounded or infeasible), ``inf``
        for a model proved infeasible.
    gap : float
        ``(objective - bound) / max(|objective|, 1e-9)``, at least 0 (nan without a
        solution).
    time : float
        Wall-clock time of ``run`` [s].
    nodes : int
        Branch-and-bound nodes.
    message : str
        HiGHS' model status in words.
    """

    status: str
    x: np.ndarray | None = None
    objective: float = float("nan")
    bound: float = float("nan")
    gap: float = float("nan")
    time: float = 0.0
    nodes: int = 0
    message: str = ""
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def has_solution(self) -> bool:
        return self.x is not None


_QUIET = None


def _new_highs():
    """A HiGHS instance with its output switched off, from the public ``highspy.Highs`` class.

    ``Highs.__init__`` registers the Python callback layer through ``enableCallbacks``,
    which makes HiGHS print its banner on standard output (file descriptor 1, so a JSON
    document written there would be corrupted) before any option can be set.  The
    planners use no callback, so the subclass makes ``enableCallbacks`` a no-op; the
    instance is otherwise the public class, and ``output_flag`` is switched off at once.
    """
    global _QUIET
    if _QUIET is None:
        import highspy

        class _QuietHighs(highspy.Highs):
            def enableCallbacks(self) -> None:       # no callback layer: no banner, no callback overhead
                return None

        _QUIET = _QuietHighs
    h = _QUIET()
    h.setOptionValue("output_flag", False)
    return h


def remaining(options: SolverOptions, t0: float) -> float:
    """Seconds left of ``options.time_limit`` since ``t0`` (``perf_counter``); ``inf`` without a limit."""
    if options.time_limit is None:
        return float("inf")
    return float(options.time_limit) - (time.perf_counter() - t0)


def _gap(objective: float, bound: float) -> float:
    """Relative gap ``(objective - bound) / max(|objective|, 1e-9)`` (>= 0; nan without an objective)."""
    if not np.isfinite(objective):
        return float("nan")
    if np.isnan(bound):
        return float("inf")
    return float(max(objective - bound, 0.0) / max(abs(objective), 1e-9))


def solve(model: SparseMilp, options: SolverOptions = SolverOptions(), *,
          start: tuple[np.ndarray, np.ndarray] | None = None) -> SolveOutcome:
    """Solve ``model`` with HiGHS.

    Parameters
    ----------
    model : SparseMilp
    options : SolverOptions
    start : (indices, values), optional
        Warm start: values of some columns (normally all integer ones) given to
        ``Highs.setSolution``.

    Returns
    -------
    SolveOutcome
        Never raises for solver trouble.
    """
    import highspy

    t0 = time.perf_counter()
    try:
        h = _new_highs()
        h.setOptionValue("threads", int(options.threads))
        if options.time_limit is not None:
            h.setOptionValue("time_limit", float(options.time_limit))
        h.setOptionValue("mip_rel_gap", float(options.mip_rel_gap))
        h.setOptionValue("mip_abs_gap", float(options.mip_abs_gap))
        h.setOptionValue("random_seed", int(options.random_seed))
        if options.node_limit is not None:
            h.setOptionValue("mip_max_nodes", int(options.node_limit))
        if not options.presolve:
            h.setOptionValue("presolve", "off")
        if not options.restart:
            h.setOptionValue("mip_allow_restart", False)
        A = model.A.tocsc()
        n, m = model.n_vars, model.n_rows
        integ = model.integer.astype(np.int32)
        st = h.passModel(n, m, int(A.nnz), int(highspy.MatrixFormat.kColwise), int(highspy.ObjSense.kMinimize),
                         float(model.offset), np.ascontiguousarray(model.c, dtype=float),
                         np.ascontiguousarray(model.lb, dtype=float), np.ascontiguousarray(model.ub, dtype=float),
                         np.ascontiguousarray(model.rl, dtype=float), np.ascontiguousarray(model.ru, dtype=float),
                         A.indptr.astype(np.int32), A.indices.astype(np.int32), A.data.astype(float), integ)
        if st == highspy.HighsStatus.kError:
            return SolveOutcome("error", message="HiGHS rejected the model", time=time.perf_counter() - t0)
        if start is not None and model.n_integer:
            idx, val = start
            idx = np.asarray(idx, dtype=np.int32)
            if idx.size:
                h.setSolution(int(idx.size), idx, np.asarray(val, dtype=float))
        t1 = time.perf_counter()
        h.run()
        elapsed = time.perf_counter() - t1
        ms = h.getModelStatus()
        info = h.getInfo()
        K = highspy.HighsModelStatus
        has_sol = int(info.primal_solution_status) == int(highspy.kSolutionStatusFeasible)
        x = np.array(h.getSolution().col_value, dtype=float) if has_sol else None
        if ms == K.kOptimal:
            status = "optimal"
        elif ms in (K.kIterationLimit, K.kSolutionLimit):     # mip_max_nodes: a deterministic budget
            status = "node_limit"
        elif ms in (K.kTimeLimit, K.kInterrupt):
            status = "time_limit"
        elif ms in (K.kInfeasible, K.kUnboundedOrInfeasible):
            status, x = "infeasible", None
        else:                                   # another end (numerical trouble, ...): not a limit
            status = "error"
        obj = float(info.objective_function_value) if x is not None else float("nan")
        if status == "error":
            bound = float("-inf")
        elif status == "infeasible":            # "unbounded or infeasible" proves no bound
            bound = float("inf") if ms == K.kInfeasible else float("-inf")
        elif model.n_integer:
            bound = float(info.mip_dual_bound)
            bound = bound if np.isfinite(bound) or bound == np.inf else float("-inf")
        else:                                   # an LP proves its value only when solved
            bound = obj if status == "optimal" else float("-inf")
        gap = _gap(obj, bound)
        nodes = int(info.mip_node_count) if model.n_integer else 0
        return SolveOutcome(status, x=x, objective=obj, bound=bound, gap=gap, time=elapsed, nodes=max(nodes, 0),
                            message=h.modelStatusToString(ms))
    except Exception as e:  # noqa: BLE001 - the planner must see a status, never a solver exception
        return SolveOutcome("error", message=f"{type(e).__name__}: {e}", time=time.perf_counter() - t0)
