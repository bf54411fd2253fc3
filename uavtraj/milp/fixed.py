r"""Fixed-horizon MILP planning (thesis 4.2-4.9): one MILP from the start over ``N`` steps.

:func:`plan_fixed_horizon` builds the whole trajectory of a scenario's vehicles at once:
point mass (4.2.2), speed and acceleration polygons (4.5.12, 4.5.15), optional minimum
speed (4.5.14) and turn-rate bound (4.6.17), a box around every SAM (hard 4.3.5, soft
4.3.6 as printed, or the radius form 4.3.7), collision avoidance between the vehicles
(4.4.10/4.4.11), waypoint visits (4.7.18-4.7.21) and the 1-norm cost (4.8.29-4.8.33).
:func:`minimum_horizon` finds the smallest ``N`` at which the goal can be reached
(final position fixed) by a search over ``N`` with the same constraints.

Example 1 (4.9) in miniature:

>>> from uavtraj.milp.examples import example_1
>>> plan = plan_fixed_horizon(example_1(1), FixedHorizonConfig(N=130))   # doctest: +SKIP
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from ..errors import ScenarioError
from ..scenario import Scenario
from . import constraints as C
from ._highs import SolverOptions
from .problem import ProblemSolution, TrajectoryProblem
from .rhc import _initial_state, turn_accel_limit

__all__ = ["FixedHorizonConfig", "Mission", "FixedHorizonPlan", "plan_fixed_horizon", "minimum_horizon",
           "MinimumHorizon", "threat_rects", "compare_formulations"]

_BOX_FORMS = ("hard", "radius", "printed")


@dataclass(frozen=True)
class Mission:
    """Waypoints to visit with a capability matrix and timing dependencies (4.7).

    Parameters
    ----------
    waypoints : sequence of (x, y)
        [km].
    capability : array_like (NV, W)
        ``K_pw = 1`` when vehicle ``p`` may visit waypoint ``w``; default all ones.
    dependencies : array_like (D, W), optional
        ``-1`` for the first and ``+1`` for the second waypoint of each dependency.
    intervals : array_like (D,), optional
        Minimum time between the two visits [s].
    tolerance : float
        A visit is within this distance in x and in y [km].
    """

    waypoints: tuple = ()
    capability: Any = None
    dependencies: Any = None
    intervals: Any = None
    tolerance: float = 0.0


@dataclass(frozen=True)
class FixedHorizonConfig:
    """Settings of a fixed-horizon MILP.

    Parameters
    ----------
    N : int
        Steps.
    dt : float
        Step [s] (1 s in 4.9).
    n_speed, n_accel : int
        Polygon sides (the thesis prints none for 4.9; 20 as in Table 4.1).
    min_speed : bool
        Enforce ``v_min`` with binaries (4.5.14); 4.9 applies only the upper bounds.
    boxes : {"hard", "radius", "printed"}
        Threat boxes: hard (4.3.5), soft radius form (4.3.7), soft as printed (4.3.6).
    box_scale : float
        Half-width of a box over the SAM range (1: the square enclosing the circle, 4.9).
    w_obs, w_col : float
        Soft weights (eq. 4.8.32).
    collision : {"hard", "soft", "off"}
    d_col : (float, float)
        [km].
    q, r, p : tuple
        Cost weights (4.8.29).
    terminal_speed : float
        Speed of the target state ``s_f`` [m/s]; 0: the goal at rest (the thesis does not
        print ``s_f``; rest matches the deceleration into the goal of fig. 4.3).
    terminal : bool
        Fix the final positions at the goals.
    method : {"disjunctive", "highs"}
        Branch and bound over the disjunctions (default) or HiGHS' MILP solver.
    bigm : "tight" or float
        Big-M of the HiGHS formulation: per row from the geometry, or one constant.
    time_limit : float or None
        Wall-clock safety net of one solve [s]; a solve it stops has status
        ``"time_limit"`` and depends on the machine.  ``None``: none (the registry).
    node_limit : int or None
        Deterministic budget of one solve: branch-and-bound nodes (status ``"node_limit"``
        when it stops the solve; the same on every machine).  ``None``: unlimited.
    mip_rel_gap : float
    reach_tol : float
        A vehicle reached its goal when a step comes within this distance [km].
    """

    N: int = 130
    dt: float = 1.0
    n_speed: int = 20
    n_accel: int = 20
    min_speed: bool = False
    boxes: str = "hard"
    box_scale: float = 1.0
    w_obs: float = 1e10
    w_col: float = 1e10
    collision: str = "hard"
    d_col: tuple = (1.0, 1.0)
    q: tuple = (1.0, 1.0, 1.0, 1.0)
    r: tuple = (1.0, 1.0)
    p: tuple = (1.0, 1.0, 1.0, 1.0)
    terminal_speed: float = 0.0
    terminal: bool = False
    method: str = "disjunctive"
    bigm: Any = "tight"
    time_limit: float | None = 600.0
    node_limit: int | None = None
    mip_rel_gap: float = 1e-4
    reach_tol: float = 1e-3

    def __post_init__(self) -> None:
        if not isinstance(self.N, (int, np.integer)) or self.N < 1:
            raise ScenarioError(f"the horizon must be a positive integer number of steps, got {self.N!r}", "N")
        for name in ("dt", "time_limit", "box_scale", "reach_tol"):
            v = getattr(self, name)
            if v is None and name == "time_limit":
                continue
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ScenarioError(f"must be a positive finite number, got {v!r}", name)
        if self.node_limit is not None and (not isinstance(self.node_limit, (int, np.integer))
                                            or isinstance(self.node_limit, bool) or self.node_limit < 1):
            raise ScenarioError(f"must be a positive integer or None, got {self.node_limit!r}", "node_limit")
        if self.boxes not in _BOX_FORMS:
            raise ScenarioError(f"must be one of {_BOX_FORMS}, got {self.boxes!r}", "boxes")
        if self.collision not in ("hard", "soft", "off"):
            raise ScenarioError(f"must be 'hard', 'soft' or 'off', got {self.collision!r}", "collision")
        if self.method not in ("disjunctive", "highs"):
            raise ScenarioError(f"must be 'disjunctive' or 'highs', got {self.method!r}", "method")
        if not (self.bigm == "tight" or (isinstance(self.bigm, (int, float)) and self.bigm > 0)):
            raise ScenarioError(f"must be 'tight' or a positive number, got {self.bigm!r}", "bigm")
        if self.n_speed < 3 or self.n_accel < 3:
            raise ScenarioError("polygons need at least 3 sides", "n_speed")


@dataclass
class FixedHorizonPlan:
    """A fixed-horizon plan.

    Attributes
    ----------
    status : str
        ``"optimal"``, ``"node_limit"``, ``"time_limit"``, ``"infeasible"`` or ``"error"``.
    feasible : bool
    positions : ndarray (NV, N+1, 2) or None
        [km].
    velocities : ndarray (NV, N+1, 2) or None
        [m/s].
    inputs : ndarray (NV, N, 2) or None
        [m/s^2].
    cost : float
        Objective (4.8.30/4.8.33) in the thesis' units (m, m/s, m/s^2).
    bound : float
        Proven lower bound of the cost.
    solve_time : float
        [s].
    nodes : int
    n_binary : int
        Binaries of the model (0 for the disjunctive method, which has none).
    reached : ndarray of bool (NV,)
        A step came within ``reach_tol`` of the goal.
    reach_step : ndarray of int (NV,)
        First such step (-1 if none).
    final_distance : ndarray (NV,)
        Distance of the last step from the goal [km].
    config : FixedHorizonConfig
    """

    status: str
    feasible: bool
    positions: np.ndarray | None
    velocities: np.ndarray | None
    inputs: np.ndarray | None
    cost: float
    bound: float
    solve_time: float
    nodes: int
    n_binary: int
    reached: np.ndarray
    reach_step: np.ndarray
    final_distance: np.ndarray
    config: FixedHorizonConfig
    gap: float = float("nan")

    def speeds(self) -> np.ndarray:
        """[m/s] (NV, N+1)."""
        return np.hypot(self.velocities[..., 0], self.velocities[..., 1])

    def accelerations(self) -> np.ndarray:
        """[m/s^2] (NV, N)."""
        return np.hypot(self.inputs[..., 0], self.inputs[..., 1])


def threat_rects(scenario: Scenario, scale: float = 1.0, t: float = 0.0) -> np.ndarray:
    """Squares of half-width ``scale * R`` around the threats active at ``t``, ``(B, 4)`` [km]."""
    rows = [(x - scale * r, x + scale * r, y - scale * r, y + scale * r)
            for th in scenario.threats if th.is_active(t)
            for (x, y, _), r in [(th.position_at(t), th.range_at(t))]]
    return np.array(rows, dtype=float).reshape(-1, 4)


def _problem(scenario: Scenario, cfg: FixedHorizonConfig, vehicles: Sequence[int], *, N: int, feasibility: bool,
             rects: np.ndarray | None, mission: Mission | None) -> TrajectoryProblem:
    vs = [scenario.vehicles[i] for i in vehicles]
    s0 = np.stack([_initial_state(v) for v in vs])
    goal = np.array([[1000.0 * v.goal[0], 1000.0 * v.goal[1]] for v in vs])
    d = goal - s0[:, :2]
    dist = np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-9)
    vf = cfg.terminal_speed * d / dist[:, None]
    sf = np.column_stack([goal, vf])
    zero = (0.0, 0.0, 0.0, 0.0)
    pb = TrajectoryProblem(s0, sf, N, cfg.dt, [v.v_max for v in vs], [turn_accel_limit(v) for v in vs],
                           v_min=[v.v_min for v in vs] if cfg.min_speed else None, n_speed=cfg.n_speed,
                           n_accel=cfg.n_accel, q=zero if feasibility else cfg.q, r=(0.0, 0.0) if feasibility else cfg.r,
                           p=zero if feasibility else cfg.p, terminal=goal if (cfg.terminal or feasibility) else None)
    R = threat_rects(scenario, cfg.box_scale) if rects is None else np.asarray(rects, dtype=float).reshape(-1, 4)
    if R.size:
        soft = {"hard": None, "radius": "radius", "printed": "printed"}[cfg.boxes]
        pb.add(C.boxes(pb.layout, 1000.0 * R, soft=soft, weight=cfg.w_obs))
    if len(vs) > 1 and cfg.collision != "off":
        pb.add(C.collisions(pb.layout, (1000.0 * cfg.d_col[0], 1000.0 * cfg.d_col[1]), soft=cfg.collision == "soft",
                            weight=cfg.w_col))
    if mission is not None and len(mission.waypoints):
        W = 1000.0 * np.asarray(mission.waypoints, dtype=float).reshape(-1, 2)
        K = np.ones((len(vs), W.shape[0])) if mission.capability is None else np.asarray(mission.capability)
        if K.shape != (len(vs), W.shape[0]):
            raise ScenarioError(f"must be (vehicles, waypoints) = {(len(vs), W.shape[0])}, got {K.shape}",
                                "mission.capability")
        C.waypoint_visits(pb.base, pb.layout, W, K, mission.dependencies, mission.intervals,
                          tol=1000.0 * mission.tolerance)
    return pb


def _plan(sol: ProblemSolution, pb: TrajectoryProblem, cfg: FixedHorizonConfig, goal_km: np.ndarray) -> FixedHorizonPlan:
    NV = pb.NV
    if sol.states is None:
        nan = np.full(NV, np.nan)
        return FixedHorizonPlan(sol.status, False, None, None, None, float("nan"), sol.bound, sol.solve_time,
                                sol.nodes, sol.n_binary, np.zeros(NV, bool), np.full(NV, -1), nan, cfg, sol.gap)
    P = sol.states[..., :2] / 1000.0
    d = np.hypot(P[..., 0] - goal_km[:, None, 0], P[..., 1] - goal_km[:, None, 1])
    within = d <= cfg.reach_tol + 1e-9
    step = np.where(within.any(axis=1), np.argmax(within, axis=1), -1)
    return FixedHorizonPlan(sol.status, sol.feasible, P, sol.states[..., 2:].copy(), sol.inputs.copy(), sol.objective,
                            sol.bound, sol.solve_time, sol.nodes, sol.n_binary, within.any(axis=1), step, d[:, -1], cfg,
                            sol.gap)


def _vehicles(scenario: Scenario, vehicles: Sequence[int] | None) -> list[int]:
    if not isinstance(scenario, Scenario):
        raise ScenarioError(f"must be a Scenario, got {type(scenario).__name__}", "scenario")
    idx = list(range(len(scenario.vehicles))) if vehicles is None else [int(i) for i in vehicles]
    if not idx:
        raise ScenarioError("the scenario has no vehicle to plan", "vehicles")
    for i in idx:
        if not 0 <= i < len(scenario.vehicles):
            raise ScenarioError(f"no vehicle {i} (the scenario has {len(scenario.vehicles)})", "vehicles")
    return idx


def plan_fixed_horizon(scenario: Scenario, config: FixedHorizonConfig = FixedHorizonConfig(), *,
                       vehicles: Sequence[int] | None = None, rects: np.ndarray | None = None,
                       mission: Mission | None = None, start: FixedHorizonPlan | None = None) -> FixedHorizonPlan:
    """Solve one fixed-horizon MILP for the scenario's vehicles (see the module text).

    Parameters
    ----------
    scenario : Scenario
    config : FixedHorizonConfig
    vehicles : sequence of int, optional
    rects : ndarray (B, 4), optional
        Boxes ``[xmin, xmax, ymin, ymax]`` [km] instead of the squares around the threats.
    mission : Mission, optional
    start : FixedHorizonPlan, optional
        A plan of the same horizon to warm-start from.

    Returns
    -------
    FixedHorizonPlan
        Solver trouble is a status; bad parameters raise ScenarioError.
    """
    idx = _vehicles(scenario, vehicles)
    pb = _problem(scenario, config, idx, N=config.N, feasibility=False, rects=rects, mission=mission)
    guess = None
    if start is not None and start.positions is not None and start.positions.shape[1] == config.N + 1:
        guess = pb.evaluate(np.concatenate([1000.0 * start.positions, start.velocities], axis=-1))
    sol = pb.solve(SolverOptions(time_limit=config.time_limit, mip_rel_gap=config.mip_rel_gap,
                                 node_limit=config.node_limit),
                   method=config.method, bigm=config.bigm, start=guess)
    goal = np.array([scenario.vehicles[i].goal[:2] for i in idx])
    return _plan(sol, pb, config, goal)


@dataclass
class MinimumHorizon:
    """Result of :func:`minimum_horizon`.

    Attributes
    ----------
    N_min : int or None
        Smallest horizon at which every goal can be reached (None: not found in range).
    trials : list of dict
        ``{"N", "status", "time"}`` of every feasibility solve, in order.
    proven : bool
        ``N_min - 1`` was proven infeasible (not just timed out).
    total_time : float
        [s].
    """

    N_min: int | None
    trials: list[dict] = field(default_factory=list)
    proven: bool = False
    total_time: float = 0.0


def minimum_horizon(scenario: Scenario, config: FixedHorizonConfig = FixedHorizonConfig(), *, N_hi: int,
                    N_lo: int | None = None, vehicles: Sequence[int] | None = None,
                    rects: np.ndarray | None = None) -> MinimumHorizon:
    """Smallest ``N`` for which the goals can be reached exactly at step ``N`` (same constraints).

    Bisection between a lower bound (straight-line distance at the largest speed the
    polygon allows, or ``N_lo``) and ``N_hi``; each trial is a feasibility MILP with the
    final positions fixed.

    Parameters
    ----------
    N_hi : int
        A horizon expected to be feasible (it is checked; the search doubles it if not,
        up to 4 N_hi).
    N_lo : int, optional
        A horizon known to be too short.

    Returns
    -------
    MinimumHorizon
    """
    idx = _vehicles(scenario, vehicles)
    t0 = time.perf_counter()
    trials: list[dict] = []
    status_of: dict[int, str] = {}

    def feasible(N: int) -> bool:
        if N in status_of:
            return status_of[N] == "feasible"
        pb = _problem(scenario, config, idx, N=N, feasibility=True, rects=rects, mission=None)
        s = time.perf_counter()
        sol = pb.solve(SolverOptions(time_limit=config.time_limit, mip_rel_gap=0.0, node_limit=config.node_limit),
                       method=config.method,
                       bigm=config.bigm)
        st = "feasible" if sol.feasible else ("infeasible" if sol.status == "infeasible" else sol.status)
        trials.append({"N": N, "status": st, "time": time.perf_counter() - s})
        status_of[N] = st
        return st == "feasible"

    if N_lo is None:   # a straight line at the polygon's largest speed: fewer steps cannot reach
        lo = 0
        for v in (scenario.vehicles[i] for i in idx):
            dist = 1000.0 * math.dist(v.start[:2], v.goal[:2])
            vmax = v.v_max / math.cos(math.pi / config.n_speed)
            lo = max(lo, int(math.ceil(dist / (vmax * config.dt))) - 1)
        geometric = lo
    else:
        lo, geometric = int(N_lo), None
    hi = int(N_hi)
    while not feasible(hi):
        if hi >= 4 * N_hi:
            return MinimumHorizon(None, trials, False, time.perf_counter() - t0)
        lo, hi = hi, 2 * hi
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if feasible(mid):
            hi = mid
        else:
            lo = mid
    proven = lo == geometric or status_of.get(lo) == "infeasible"
    return MinimumHorizon(hi, trials, bool(proven), time.perf_counter() - t0)


def compare_formulations(scenario: Scenario, N: int, *, dt: float = 1.0, time_limit: float | None = 120.0,
                         node_limit: int | None = None, omegas: Sequence[float] = (8e5, 8e11)) -> list[dict]:
    """Solve one fixed-horizon problem with each formulation and report time, cost and box penetration.

    Formulations: the disjunctive branch and bound (no big-M); HiGHS on the big-M MILP with
    per-row constants from the geometry and reachable-state bounds (``"tight"``); HiGHS on
    the thesis' formulation — free states and one constant ``Omega`` for every row — with
    presolve on and off (presolve's bound propagation tightens the constants itself).
    ``time_limit`` [s] (wall clock, a safety net) and ``node_limit`` (deterministic) bound
    each solve.

    Returns
    -------
    list of dict
        ``method, omega, presolve, status, cost, bound, solve_time, nodes, n_binary,
        max_penetration_m`` (deepest point of the path inside a box, 0 when none).
    """
    idx = _vehicles(scenario, None)
    rects = 1000.0 * threat_rects(scenario)
    runs = [("disjunctive", "tight", True), ("highs", "tight", True)]
    runs += [("highs", float(om), pre) for om in omegas for pre in (True, False)]
    out = []
    for method, bigm, presolve in runs:
        cfg = FixedHorizonConfig(N=N, dt=dt, time_limit=time_limit, node_limit=node_limit, method=method, bigm=bigm)
        vs = [scenario.vehicles[i] for i in idx]
        s0 = np.stack([_initial_state(v) for v in vs])
        goal = np.array([[1000.0 * v.goal[0], 1000.0 * v.goal[1]] for v in vs])
        pb = TrajectoryProblem(s0, np.column_stack([goal, np.zeros((len(vs), 2))]), N, dt, [v.v_max for v in vs],
                               [turn_accel_limit(v) for v in vs], n_speed=cfg.n_speed, n_accel=cfg.n_accel,
                               state_bounds=bigm == "tight")
        pb.add(C.boxes(pb.layout, rects))
        sol = pb.solve(SolverOptions(time_limit=time_limit, node_limit=node_limit, presolve=presolve), method=method,
                       bigm=bigm)
        pen = 0.0
        if sol.states is not None:
            P = sol.states[:, 1:, :2].reshape(-1, 2)
            depth = np.minimum.reduce([P[:, None, 0] - rects[None, :, 0], rects[None, :, 1] - P[:, None, 0],
                                       P[:, None, 1] - rects[None, :, 2], rects[None, :, 3] - P[:, None, 1]])
            pen = float(max(0.0, depth.max()))
        out.append({"method": method, "omega": bigm, "presolve": presolve, "status": sol.status,
                    "cost": sol.objective, "bound": sol.bound, "solve_time": sol.solve_time, "nodes": sol.nodes,
                    "n_binary": sol.n_binary, "max_penetration_m": pen})
    return out
