r"""One trajectory MILP: point masses, limits, 1-norm cost and disjunctions, solved with HiGHS.

:class:`TrajectoryProblem` assembles the continuous part once (eqs. 4.2.2, 4.5.12,
4.5.15, 4.8.29-4.8.31 and the reachable-state bounds) and keeps the binary families as
:class:`~uavtraj.milp.model.Disjunction` specifications.  :meth:`TrajectoryProblem.solve`
then enforces them in one of two ways:

* all at once (``lazy=False``), with per-row big-M from the bounds (``bigm="tight"``) or
  one constant for every row (``bigm=8e5``, the thesis' formulation);
* lazily (``lazy=True``): solve with the groups the warm start violates, check the
  others at the solution with their soft variables at their best values, add the
  violated ones and solve again.  Each round solves a relaxation of the full problem, so
  a solution that satisfies every deferred group is optimal for the full problem — the
  certificate is the same as for the full model, the models are much smaller.

Examples
--------
>>> import numpy as np
>>> from uavtraj.milp.constraints import boxes
>>> pb = TrajectoryProblem(np.array([[0.0, 0.0, 100.0, 0.0]]), np.array([[3000.0, 0.0, 0.0, 0.0]]),
...                        N=20, dt=1.0, v_max=300.0, a_max=10.0)
>>> pb.add(boxes(pb.layout, np.array([[1000.0, 2000.0, -500.0, 500.0]])))
>>> sol = pb.solve()
>>> sol.status, bool(sol.feasible)
('optimal', True)
>>> bool(np.all((sol.states[0, 1:, 1] >= 500 - 1e-6) | (sol.states[0, 1:, 1] <= -500 + 1e-6)
...             | (sol.states[0, 1:, 0] <= 1000 + 1e-6) | (sol.states[0, 1:, 0] >= 2000 - 1e-6)))
True
"""

from __future__ import annotations

import copy
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..errors import ScenarioError
from . import constraints as C
from ._highs import SolveOutcome, SolverOptions, SparseMilp, remaining, solve
from .model import Disjunction, MilpBuilder

__all__ = ["TrajectoryProblem", "ProblemSolution"]


@dataclass
class ProblemSolution:
    """Solution of a :class:`TrajectoryProblem`.

    Attributes
    ----------
    status : str
        ``"optimal"``, ``"node_limit"``, ``"time_limit"``, ``"infeasible"`` or ``"error"``
        (see :class:`~uavtraj.milp._highs.SolveOutcome`).
    feasible : bool
        A solution exists and satisfies every constraint family (also the deferred ones).
    states : ndarray (NV, N+1, 4) or None
        ``[x, y, vx, vy]`` [m, m/s].
    inputs : ndarray (NV, N, 2) or None
        [m/s^2].
    objective : float
        Cost (eq. 4.8.33) in the thesis' units (metres, m/s, m/s^2).
    bound : float
        Dual bound of the last solve.
    solve_time : float
        Wall-clock time of the whole solve, model building included [s].
    solver_time : float
        Time spent inside HiGHS [s].
    rounds : int
        Solves made (1 unless lazy).
    n_binary, n_rows, n_vars : int
        Size of the last model.
    nodes : int
        Branch-and-bound nodes, summed over rounds.
    x : ndarray or None
        Values of the base columns (states, inputs, slacks), for warm starts.
    message : str
    """

    status: str
    feasible: bool
    states: np.ndarray | None = None
    inputs: np.ndarray | None = None
    objective: float = float("nan")
    bound: float = float("nan")
    solve_time: float = 0.0
    solver_time: float = 0.0
    rounds: int = 0
    n_binary: int = 0
    n_rows: int = 0
    n_vars: int = 0
    nodes: int = 0
    x: np.ndarray | None = None
    message: str = ""
    gap: float = float("nan")
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass
class _Template:
    """The base model of one problem shape, built once: its rows and costs do not depend on the
    initial or the target state (:class:`TrajectoryProblem` sets those bounds in a copy).

    Attributes
    ----------
    builder : MilpBuilder
        The base model as first built (never modified; its constraint matrix assembled).
    layout : Layout
    w, v : ndarray of int or None
        The 1-norm slack columns.
    target_block : int
        Block of the rows ``s - w <= s_f`` (the next block holds ``-s - w <= -s_f``); -1 without a cost.
    matrix : scipy.sparse.csc_matrix
        The base model's constraint matrix, shared by the copies that add no rows.
    memo : dict
        What the node LP derives from the rows alone (:class:`~uavtraj.milp._node_lp.NodeLp`).
    """

    builder: MilpBuilder
    layout: C.Layout
    w: np.ndarray | None
    v: np.ndarray | None
    target_block: int
    matrix: Any
    memo: dict = field(default_factory=dict)


#: Templates of the recent problem shapes, least recently used first.
_TEMPLATES: OrderedDict = OrderedDict()
_TEMPLATE_SLOTS = 16
_TEMPLATE_LOCK = threading.Lock()


def _template(pb: "TrajectoryProblem", costed: bool, q, r, p) -> _Template:
    """The base-model template of ``pb``'s shape (built from ``pb``'s initial state on first use)."""
    NV = pb.NV
    w8 = [np.broadcast_to(np.asarray(a, dtype=float), (NV, k)).tobytes() for a, k in ((q, 4), (r, 2), (p, 4))]
    key = (NV, pb.N, pb.dt, pb.v_max.tobytes(), pb.a_max.tobytes(), pb.n_speed, pb.n_accel, costed, *w8)
    with _TEMPLATE_LOCK:
        tpl = _TEMPLATES.get(key)
        if tpl is not None:
            _TEMPLATES.move_to_end(key)
            return tpl
    b = MilpBuilder()
    zero = np.zeros((NV, pb.N + 1, 4))
    lay = C.point_mass(b, pb.s0, pb.N, pb.dt, zero, zero, pb.a_max, pb.n_accel)
    C.speed_limit(b, lay, pb.v_max, pb.n_speed)
    C.accel_limit(b, lay, pb.a_max, pb.n_accel)
    block, w, v = -1, None, None
    if costed:
        block = b.n_blocks
        w, v = C.one_norm_cost(b, lay, pb.s_final, q, r, p)
    tpl = _Template(b, lay, w, v, block, b.build().A)     # assembled once: the copies share it
    with _TEMPLATE_LOCK:
        _TEMPLATES[key] = tpl
        while len(_TEMPLATES) > _TEMPLATE_SLOTS:
            _TEMPLATES.popitem(last=False)
    return tpl


class TrajectoryProblem:
    """Continuous trajectory model of ``NV`` point masses over ``N`` steps plus binary families.

    Parameters
    ----------
    s0 : array_like (NV, 4)
        Initial states ``[x, y, vx, vy]`` [m, m/s].
    s_final : array_like (NV, 4)
        Target states of the 1-norm cost (eq. 4.8.29) [m, m/s].
    N : int
        Steps.
    dt : float
        Step [s].
    v_max, a_max : float or array_like (NV,)
        Speed and acceleration limits [m/s], [m/s^2] (polygons 4.5.12, 4.5.15).
    v_min : float or array_like (NV,), optional
        Minimum speed with binaries (4.5.14); None: no lower limit.
    n_speed, n_accel : int
        Polygon sides ``N_C^v, N_C^u``.
    q, r, p : array_like
        Cost weights of eq. 4.8.29 (states, inputs, final state); all zero: a
        feasibility problem.
    terminal : array_like (NV, 2), optional
        Fix the final positions [m] (for the minimum-time search).
    area : (xmin, xmax, ymin, ymax), optional
        Keep the vehicles inside [m].
    state_bounds : bool
        Give the states their reachable bounds (:func:`~uavtraj.milp.constraints.reach_bounds`,
        implied by the constraints); False leaves them free as in the thesis' model, for
        comparing with its one-constant big-M.
    """

    def __init__(self, s0, s_final, N: int, dt: float, v_max, a_max, *, v_min=None, n_speed: int = 20,
                 n_accel: int = 20, q=(1.0, 1.0, 1.0, 1.0), r=(1.0, 1.0), p=(1.0, 1.0, 1.0, 1.0),
                 terminal=None, area=None, state_bounds: bool = True) -> None:
        s0 = np.atleast_2d(np.asarray(s0, dtype=float))
        NV = s0.shape[0]
        if s0.shape[1] != 4:
            raise ScenarioError(f"initial states must be (NV, 4), got {s0.shape}", "s0")
        if int(N) != N or N < 1:
            raise ScenarioError(f"the horizon must be a positive number of steps, got {N}", "N")
        if not (np.isfinite(dt) and dt > 0):
            raise ScenarioError(f"the time step must be > 0 [s], got {dt}", "dt")
        if n_speed < 3 or n_accel < 3:
            raise ScenarioError(f"polygons need at least 3 sides, got {n_speed}, {n_accel}", "n_speed")
        vmax = np.broadcast_to(np.asarray(v_max, dtype=float), (NV,)).copy()
        amax = np.broadcast_to(np.asarray(a_max, dtype=float), (NV,)).copy()
        if np.any(vmax <= 0) or np.any(amax <= 0):
            raise ScenarioError("v_max and a_max must be > 0", "v_max")
        vmin = None if v_min is None else np.broadcast_to(np.asarray(v_min, dtype=float), (NV,)).copy()
        if vmin is not None and np.any(vmin > vmax):
            raise ScenarioError(f"v_min {vmin.tolist()} exceeds v_max {vmax.tolist()} [m/s]", "v_min")
        self.N, self.dt, self.NV = int(N), float(dt), NV
        self.s0 = s0
        self.s_final = np.broadcast_to(np.asarray(s_final, dtype=float), (NV, 4)).copy()
        self.v_max, self.a_max, self.v_min = vmax, amax, vmin
        self.n_speed, self.n_accel = int(n_speed), int(n_accel)
        term = None if terminal is None else np.asarray(terminal, dtype=float).reshape(NV, 2)
        self.terminal = term
        self.state_bounds = bool(state_bounds)
        lb, ub = C.reach_bounds(s0, self.N, self.dt, vmax, amax, n_speed=self.n_speed, n_accel=self.n_accel,
                                terminal=term, area=area)
        #: The reachable velocity bounds (NV, N+1, 2) [m/s] (neither the terminal nor the area changes them)
        self.reach_velocity = (lb[..., 2:].copy(), ub[..., 2:].copy())
        if term is not None:
            lb[:, -1, :2] = np.maximum(lb[:, -1, :2], term)
            ub[:, -1, :2] = np.minimum(ub[:, -1, :2], term)
        self.infeasible_bounds = bool(np.any(lb > ub + 1e-9))
        ub = np.maximum(ub, lb)
        if not state_bounds:   # the thesis' model: free states (only the start and a fixed end are set)
            keep_lb, keep_ub = lb.copy(), ub.copy()
            lb, ub = np.full_like(lb, -np.inf), np.full_like(ub, np.inf)
            lb[:, 0], ub[:, 0] = keep_lb[:, 0], keep_ub[:, 0]
            if term is not None:
                lb[:, -1, :2], ub[:, -1, :2] = term, term
        costed = bool(np.any(np.asarray(q, dtype=float)) or np.any(np.asarray(r, dtype=float))
                      or np.any(np.asarray(p, dtype=float)))
        tpl = _template(self, costed, q, r, p)
        b = tpl.builder.copy()
        # the rows do not depend on the initial state: only the state bounds (point_mass: step 0 is the
        # initial state) and the right-hand sides of the 1-norm rows (the target state) do
        lb, ub = lb.copy(), ub.copy()
        lb[:, 0], ub[:, 0] = s0, s0
        b.lb[tpl.layout.s.ravel()] = lb.ravel()
        b.ub[tpl.layout.s.ravel()] = ub.ravel()
        if costed:
            sf = np.broadcast_to(self.s_final[:, None, :], (NV, self.N, 4)).reshape(-1)
            b.set_block_bounds(tpl.target_block, hi=sf)           # s - w <= s_f
            b.set_block_bounds(tpl.target_block + 1, hi=-sf)      # -s - w <= -s_f
        self.layout, self.w, self.v = tpl.layout, tpl.w, tpl.v
        #: The base model's template (shared by the problems of the same shape; never modified)
        self.template = tpl
        self.base = b
        self.disjunctions: list[Disjunction] = []
        if vmin is not None and np.any(vmin > 0):
            self._add_min_speed(vmin)

    def _add_min_speed(self, vmin: np.ndarray) -> None:
        """The minimum-speed family (4.5.14): its rows and their geometry come from the template
        (they do not depend on the initial state), their reachable ranges from this problem's."""
        key = ("min_speed", vmin.tobytes())
        if key not in self.template.memo:
            d0 = C.min_speed(self.layout, vmin, self.n_speed)
            geom = C._reach_geometry(d0, self.layout, self.v_max, self.a_max, n_speed=self.n_speed,
                                     n_accel=self.n_accel) if self.state_bounds else None
            self.template.memo[key] = (d0, geom)
        d0, geom = self.template.memo[key]
        d = copy.copy(d0)
        if self.state_bounds and geom is not None:
            d.reach = C._reach_from(geom, self.s0, self.dt)
        self.add(d)

    @property
    def n_base(self) -> int:
        """Columns of the continuous base model (states, inputs, slacks, extra rows' variables)."""
        return self.base.n

    def add(self, d: Disjunction) -> None:
        """Add a binary family (enforced or deferred by :meth:`solve`).

        Rows on one vehicle's state at one step get their ranges over the reachable set
        (:func:`~uavtraj.milp.constraints.reach_ranges`), which sets their big-M.
        """
        if not d.shape[0]:
            return
        if d.reach is None and self.state_bounds:
            d.reach = C.reach_ranges(d, self.layout, self.s0, self.v_max, self.a_max, n_speed=self.n_speed,
                                     n_accel=self.n_accel)
        self.disjunctions.append(d)

    # -- models -----------------------------------------------------------------------
    def trivial(self) -> list[np.ndarray]:
        """Per family, the groups that hold for every state in the bounds (never enforced)."""
        lb, ub = self.base.lb, self.base.ub
        return [d.always_satisfied(lb, ub) for d in self.disjunctions]

    def build(self, active: list[np.ndarray] | None = None, *, bigm: str | float = "tight"):
        """The MILP with the given groups enforced (all when ``active`` is None).

        Returns
        -------
        (SparseMilp, list of BuiltDisjunction)
        """
        b = self.base.copy()
        built = [b.add_disjunction(d, None if active is None else active[k], bigm=bigm)
                 for k, d in enumerate(self.disjunctions)]
        return b.build(), built

    def violated(self, x: np.ndarray, tol: float = 1e-6) -> list[np.ndarray]:
        """Per family, the groups violated at base point ``x`` (soft variables at their best values)."""
        return [~d.satisfied(x, tol) for d in self.disjunctions]

    def evaluate(self, states: np.ndarray) -> np.ndarray:
        """A base-column vector with the given states (other columns 0), for checks and warm starts."""
        x = np.zeros(self.n_base)
        x[self.layout.s] = states
        return x

    # -- solving ----------------------------------------------------------------------
    def solve(self, options: SolverOptions = SolverOptions(), *, method: str = "highs", bigm: str | float = "tight",
              lazy: bool = False, start: np.ndarray | None = None, max_rounds: int = 50,
              plunge: int = 0) -> ProblemSolution:
        """Solve, enforcing the binary families all at once or lazily.

        Parameters
        ----------
        options : SolverOptions
            ``time_limit`` bounds the whole call (all lazy rounds).
        method : {"highs", "disjunctive"}
            ``"highs"``: the big-M MILP by HiGHS' branch and bound; ``"disjunctive"``:
            branch and bound over the disjunctions with HiGHS LPs at the nodes
            (:mod:`uavtraj.milp.disjunctive`; no big-M, ``bigm`` and ``lazy`` unused).
        bigm : "tight" or float
            See :meth:`~uavtraj.milp.model.MilpBuilder.add_disjunction`.
        lazy : bool
            Start with the groups violated by ``start`` and add violated groups until
            none is left (needs ``bigm="tight"``).
        start : ndarray, optional
            Base-column values (states at least) of a guess: warm start for the
            binaries and, when lazy, the first active set.
        max_rounds : int
        plunge : int
            Disjunctive search only: nodes searched depth-first for a first incumbent
            (:func:`~uavtraj.milp.disjunctive.solve_disjunctive`); the order of the search,
            never its certificate.
        """
        t0 = time.perf_counter()
        if self.infeasible_bounds:
            return ProblemSolution("infeasible", False, solve_time=time.perf_counter() - t0,
                                   message="the fixed terminal state is out of reach")
        if method == "disjunctive":
            from .disjunctive import solve_disjunctive

            o = solve_disjunctive(self, options, start=start, plunge=plunge)
            x = o.x
            return ProblemSolution(o.status, x is not None, None if x is None else x[self.layout.s],
                                   None if x is None else x[self.layout.u], o.objective, o.bound,
                                   time.perf_counter() - t0, o.time, o.lps, 0, self.base.m, self.base.n, o.nodes, x,
                                   o.message, gap=o.gap)
        if method != "highs":
            raise ScenarioError(f"method must be 'highs' or 'disjunctive', got {method!r}", "method")
        if lazy and not isinstance(bigm, str):
            raise ScenarioError("lazy enforcement needs bigm='tight'", "bigm")
        if not lazy:
            active = None
        elif start is not None:
            active = self.violated(start)
        else:
            active = [np.zeros(d.shape[0], dtype=bool) for d in self.disjunctions]
        solver_time, nodes, rounds = 0.0, 0, 0
        out: SolveOutcome | None = None
        milp: SparseMilp | None = None
        guess = start
        while True:
            rounds += 1
            milp, built = self.build(active, bigm=bigm)
            warm = None
            if guess is not None and milp.n_integer:
                xg = np.zeros(milp.n_vars)
                xg[: self.n_base] = guess[: self.n_base]
                parts = [bd.start(xg) for bd in built]
                warm = (np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts]))
            secs = remaining(options, t0)
            if secs <= 1e-4:
                out = SolveOutcome("time_limit", message="no time left for another round")
                break
            out = solve(milp, replace(options, time_limit=None if secs == np.inf else max(secs, 1e-3)), start=warm)
            solver_time += out.time
            nodes += out.nodes
            if out.x is None or not lazy:
                break
            viol = self.violated(out.x[: self.n_base])
            new = [v & ~a for v, a in zip(viol, active)]
            if not any(n.any() for n in new) or rounds >= max_rounds:
                break
            active = [a | n for a, n in zip(active, new)]
            guess = out.x[: self.n_base]
        x = None if out.x is None else out.x[: self.n_base]
        if x is None:
            feasible = False
        elif active is None:
            feasible = True
        else:  # deferred groups must hold at their soft variables' best values
            feasible = not any((v & ~a).any() for v, a in zip(self.violated(x, tol=1e-5), active))
        states = x[self.layout.s] if x is not None else None
        inputs = x[self.layout.u] if x is not None else None
        return ProblemSolution(out.status, bool(feasible), states, inputs, out.objective, out.bound,
                               time.perf_counter() - t0, solver_time, rounds, milp.n_integer if milp else 0,
                               milp.n_rows if milp else 0, milp.n_vars if milp else 0, nodes, x, out.message,
                               gap=out.gap)
