r"""Receding-horizon MILP planning (thesis 4.10-4.12, with the safe rescue of 7.4).

At every step of ``dt`` seconds the planner solves one MILP over ``horizon`` future
steps for all vehicles that have not arrived (a centralised plan, as in Example 2,
4.11), applies only the first input and repeats from the state it reaches (the model is
exact, so that is the plan's first state).  The MILP holds the zero-order-hold point mass
(4.2.2), the speed/acceleration polygons (4.5.12, 4.5.15), the minimum speed (4.5.14),
the 1-norm cost to the goal at rest (4.8.29-4.8.31) and one of

* ``boundaries="fixed"``: axis-aligned boxes around every known SAM, enlarged by
  ``box_scale`` (10 % in 4.10.3/4.11), soft in the centre-relative radius form (4.3.7)
  with weight ``w_obs`` (or hard, 4.3.5);
* ``boundaries="dynamic"``: boxes aligned with each vehicle's line of sight to its goal,
  with the rewards ``w1 = alpha d``, ``w2 = beta d`` scaled by the distance ``d`` [m] to
  the goal (4.12.34-4.12.37, Table 4.2);
* ``boundaries="none"``;

and the inter-vehicle collision constraints, soft (4.4.11) or hard (4.4.10).  A SAM is
*known* from the start (``detection=None``) or once a vehicle comes within
``detection`` km of its range (4.12 uses ``v_max T``: ``detection="horizon"``).

**Solver trouble is a status, not an exception.**  Each step is solved within a work
budget (``node_limit``) or an optional wall-clock limit (``time_limit``); a step that ends
without a solution that satisfies every constraint family (infeasible hard constraints,
a budget or limit without incumbent, solver error) flies the
remainder of the previous plan — the *safe rescue* of 7.4 — followed, once that is used
up, by a constant-speed loiter turn at the acceleration limit.

Units: the scenario is in km (positions) and m/s (speeds); inside the MILP everything is
SI (m, m/s, m/s^2), the units of the thesis' cost values; results are in km and m/s.

Examples
--------
>>> from uavtraj.scenario import Scenario, Area, Threat, Vehicle
>>> sc = Scenario(Area(0, 20, 0, 10), (Threat((10.0, 5.0, 0.0), 1.0),),
...               (Vehicle((1.0, 5.2, 0.0), (19.0, 5.0, 0.0), speed=200.0),))
>>> res = plan_receding(sc, RhcConfig(horizon=10, dt=2.0, node_limit=200))
>>> bool(res.reached[0]), res.status
(True, 'reached')
>>> bool(np.all(np.hypot(*(res.positions[0, :, :2] - [10.0, 5.0]).T) > 1.0))   # kept out of the box
True
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from typing import Any, Sequence

import numpy as np

from ..errors import ScenarioError
from ..scenario import Scenario, Vehicle
from . import constraints as C
from ._highs import SolverOptions
from .problem import TrajectoryProblem

__all__ = ["RhcConfig", "StepRecord", "RhcResult", "RecedingHorizonPlanner", "plan_receding", "turn_accel_limit",
           "STEP_STATUSES", "NODE_BUDGET"]

#: Per-step outcomes: solved to the gap; incumbent when the node budget (deterministic) or the
#: wall-clock safety net stopped the solve; or rescue (previous plan, no plan found).
STEP_STATUSES = ("optimal", "node_limit", "time_limit", "rescue")

_BOUNDARIES = ("fixed", "dynamic", "none")
_COST_TO_GO = ("none", "visibility")
_COLLISION = ("soft", "hard", "off")
_METHODS = ("highs", "disjunctive")
#: Work budget of one step of the presets: node LPs of the disjunctive search, the deterministic
#: stand-in for the real-time limit of a step.
NODE_BUDGET = 200


@dataclass(frozen=True)
class RhcConfig:
    """Settings of the receding-horizon planner.

    Parameters
    ----------
    horizon : int
        Steps ``N`` per plan (``T = N dt``; 10 in 4.11, 5 in 4.12).
    dt : float
        Step [s] (1 s in Tables 4.1-4.2; 5 s for the multi-vehicle run of 4.12).
    boundaries : {"fixed", "dynamic", "none"}
        Threat model (see the module text).
    soft : bool
        Soft fixed boxes (4.3.7) rather than hard (4.3.5).
    box_scale : float
        Half-width of a fixed box over the SAM range (1.1: the 10 % of 4.10.3).
    dynamic_scale : float
        Half-width of a dynamic box over the SAM range (1.0 in 4.12).
    detection : None, float or "horizon"
        When a SAM becomes known: None, from the start; a number, when a vehicle is within
        that many km of its range; ``"horizon"``: within ``v_max N dt`` (4.12).
    n_speed, n_accel : int
        Polygon sides ``N_C^v``, ``N_C^u`` (20 in Table 4.1, 30 in Table 4.2).
    min_speed : bool
        Enforce the vehicles' ``v_min`` with binaries (4.5.14).
    q, r, p : tuple
        Cost weights (Tables 4.1-4.2: all ones).
    w_obs : float
        Weight of a soft fixed box's variable (``w^{obs} = 1e10``, Table 4.1).
    w_col : float
        Weight of a soft collision variable (``w^{col} = 1e10``).
    alpha, beta : float
        Dynamic-box rewards ``w1 = alpha d``, ``w2 = beta d`` with ``d`` [m] (Table 4.2: 3, 6).
    collision : {"soft", "hard", "off"}
    d_col : (float, float)
        Collision distances ``d_x, d_y`` [km] (1000 m in Tables 4.1-4.2).
    time_limit : float or None
        Wall-clock limit of one step's solve [s]: a safety net for real-time use, off by
        default.  A step it stops is marked ``"time_limit"`` and depends on the machine's
        load, so the registry's targets never set it.
    mip_rel_gap : float
        Relative optimality gap of each step's MILP.
    gap_per_step : float
        Absolute gap per horizon step, in cost units (metres, m/s): a plan is accepted
        once it is provably within ``gap_per_step * horizon`` of the best plan.  The
        thesis stopped CPLEX at 1.5 s without a bound (4.12); a certified gap is better
        defined, and near the goal, where the minimum speed binds, it accepts a plan long
        before a relative gap of 1e-4 would.
    node_limit : int or None
        Deterministic work budget of one step: node LPs of the disjunctive search (the
        presets: :data:`NODE_BUDGET`), or branch-and-bound nodes per HiGHS solve
        (``mip_max_nodes``, per lazy round; HiGHS' root node is not bounded by it).  A step
        it stops uses its incumbent and is marked ``"node_limit"``, or flies the rescue
        without one; the same on every machine.  ``None`` (default): every step to its gap.
    method : {"highs", "disjunctive"}
        Solver of each step (see :meth:`~uavtraj.milp.problem.TrajectoryProblem.solve`):
        HiGHS' branch and bound on the big-M model, lazily (default; fewest nodes, but its
        root node has no deterministic bound), or the disjunctive search, whose work the
        node budget bounds (the presets), diving for a first plan within the budget.
    lazy : bool
        Enforce binary families lazily (exact; see :mod:`uavtraj.milp.problem`).
    warm_start : bool
        Start each step from the shifted previous plan (``Highs.setSolution``).
    max_time : float or None
        Simulated time after which vehicles that have not arrived stop [s]; default
        ``4 * distance / v_max + 120`` of the farthest vehicle.
    stall_time : float or None
        Stop a vehicle (as not arrived) whose distance to the goal has not improved for
        this long [s] — loitering at a wall or around the goal; None: fly until
        ``max_time``.  With a cost-to-go the distance is the graph length (going round a
        wall is progress), measured afresh whenever a threat becomes known.
    arrive_radius : float or None
        A vehicle has arrived within this distance of its goal [km]; default the larger of
        ``v_max dt`` (one step) and ``v_min^2 / a_max`` (the tightest turn at minimum speed:
        a 5 s horizon cannot plan the turn back after a near miss).
    cost_to_go : {"none", "visibility"}
        Target of the 1-norm cost (4.8.29).  ``"none"`` (the thesis): the goal.
        ``"visibility"`` (beyond the thesis; Bellingham, Richards & How 2002): at every
        step, the *aim point* of :func:`uavtraj.milp.costtogo.aim_points` — the first
        corner on the shortest path to the goal in the visibility graph of the known
        threats' boxes (half-width ``box_scale R``; with dynamic boundaries
        ``sqrt(2) dynamic_scale R``, which holds the turning box in every orientation),
        skipping corners within ``v_max N dt`` of the vehicle.  The remaining
        graph length from the aim point is a constant of the step's MILP, so the plan
        minimises the 1-norm to the aim point plus the cost-to-go.  With dynamic
        boundaries the boxes keep their line of sight to the goal (4.12.34) and the
        rewards their distance ``d`` to the goal, as in 4.12: only the aim of the 1-norm
        changes.
    ctg_margin : float
        Inflation of the boxes for the cost-to-go graph [km], so the aim corners lie
        outside the MILP's boxes (0.5 km: under two steps at ``v_max``).
    """

    horizon: int = 10
    dt: float = 1.0
    boundaries: str = "fixed"
    soft: bool = True
    box_scale: float = 1.1
    dynamic_scale: float = 1.0
    detection: Any = None
    n_speed: int = 20
    n_accel: int = 20
    min_speed: bool = True
    q: tuple = (1.0, 1.0, 1.0, 1.0)
    r: tuple = (1.0, 1.0)
    p: tuple = (1.0, 1.0, 1.0, 1.0)
    w_obs: float = 1e10
    w_col: float = 1e10
    alpha: float = 3.0
    beta: float = 6.0
    collision: str = "soft"
    d_col: tuple = (1.0, 1.0)
    time_limit: float | None = None
    mip_rel_gap: float = 1e-4
    gap_per_step: float = 100.0
    node_limit: int | None = None
    method: str = "highs"
    lazy: bool = True
    warm_start: bool = True
    max_time: float | None = None
    arrive_radius: float | None = None
    stall_time: float | None = None
    cost_to_go: str = "none"
    ctg_margin: float = 0.5

    def __post_init__(self) -> None:
        if not isinstance(self.horizon, (int, np.integer)) or self.horizon < 1:
            raise ScenarioError(f"must be a positive integer number of steps, got {self.horizon!r}", "horizon")
        _positive(self.dt, "dt", "[s]")
        if self.time_limit is not None:
            _positive(self.time_limit, "time_limit", "[s]")
        if self.node_limit is not None and (not isinstance(self.node_limit, (int, np.integer))
                                            or isinstance(self.node_limit, bool) or self.node_limit < 1):
            raise ScenarioError(f"must be a positive integer or None, got {self.node_limit!r}", "node_limit")
        if self.method not in _METHODS:
            raise ScenarioError(f"must be one of {_METHODS}, got {self.method!r}", "method")
        _positive(self.box_scale, "box_scale", "")
        _positive(self.dynamic_scale, "dynamic_scale", "")
        if self.boundaries not in _BOUNDARIES:
            raise ScenarioError(f"must be one of {_BOUNDARIES}, got {self.boundaries!r}", "boundaries")
        if self.cost_to_go not in _COST_TO_GO:
            raise ScenarioError(f"must be one of {_COST_TO_GO}, got {self.cost_to_go!r}", "cost_to_go")
        if not (isinstance(self.ctg_margin, (int, float)) and np.isfinite(self.ctg_margin) and self.ctg_margin >= 0):
            raise ScenarioError(f"must be a distance >= 0 [km], got {self.ctg_margin!r}", "ctg_margin")
        if self.collision not in _COLLISION:
            raise ScenarioError(f"must be one of {_COLLISION}, got {self.collision!r}", "collision")
        if self.n_speed < 3 or self.n_accel < 3:
            raise ScenarioError("polygons need at least 3 sides", "n_speed")
        if not (self.detection is None or self.detection == "horizon"
                or (isinstance(self.detection, (int, float)) and self.detection >= 0)):
            raise ScenarioError(f"must be None, 'horizon' or a distance >= 0 [km], got {self.detection!r}",
                                "detection")
        if len(self.d_col) != 2 or min(self.d_col) < 0:
            raise ScenarioError(f"must be two distances >= 0 [km], got {self.d_col!r}", "d_col")
        for name in ("w_obs", "w_col", "alpha", "beta", "mip_rel_gap", "gap_per_step"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v >= 0):
                raise ScenarioError(f"must be a finite number >= 0, got {v!r}", name)
        if self.max_time is not None:
            _positive(self.max_time, "max_time", "[s]")
        if self.arrive_radius is not None:
            _positive(self.arrive_radius, "arrive_radius", "[km]")
        if self.stall_time is not None:
            _positive(self.stall_time, "stall_time", "[s]")

    @classmethod
    def table_4_1(cls, **kw: Any) -> "RhcConfig":
        """Example 2 (4.11, Table 4.1): T = 10 x 1 s, N_C = 20, soft boxes +10 %, w = 1e10.

        A step is the disjunctive search within :data:`NODE_BUDGET` node LPs: a plan in a
        bounded amount of work, the same on every machine (in place of a real-time limit).
        """
        base = dict(horizon=10, dt=1.0, boundaries="fixed", soft=True, box_scale=1.1, n_speed=20, n_accel=20,
                    w_obs=1e10, w_col=1e10, collision="soft", d_col=(1.0, 1.0), method="disjunctive",
                    node_limit=NODE_BUDGET)
        base.update(kw)
        return cls(**base)

    @classmethod
    def table_4_2(cls, **kw: Any) -> "RhcConfig":
        """Dynamic boundaries (4.12, Table 4.2): T = 5 x 1 s, N_C = 30, w1 = 3d, w2 = 6d.

        The thesis' 1.5 s of CPLEX per step becomes the disjunctive search within
        :data:`NODE_BUDGET` node LPs (deterministic).
        """
        base = dict(horizon=5, dt=1.0, boundaries="dynamic", dynamic_scale=1.0, detection="horizon", n_speed=30,
                    n_accel=30, alpha=3.0, beta=6.0, w_col=1e10, collision="soft", d_col=(1.0, 1.0),
                    method="disjunctive", node_limit=NODE_BUDGET)
        base.update(kw)
        return cls(**base)


def _positive(v: Any, name: str, unit: str) -> None:
    try:
        ok = float(v) > 0 and math.isfinite(float(v))
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ScenarioError(f"must be a positive finite number {unit}, got {v!r}".rstrip(), name)


def turn_accel_limit(vehicle: Vehicle) -> float:
    r"""Acceleration bound of a vehicle [m/s^2], with the turn rate as lateral acceleration (4.6.17).

    :math:`u \le v^2 / r_{min} = v\,\omega_{max}` at the vehicle's nominal speed ``v``
    (the thesis assumes constant speed); the smaller of that and ``a_max``.

    >>> turn_accel_limit(Vehicle((0, 0, 0), (1, 0, 0), speed=200.0, turn_rate_max=0.02))
    4.0
    """
    if vehicle.turn_rate_max is None:
        return float(vehicle.a_max)
    return float(min(vehicle.a_max, vehicle.speed * vehicle.turn_rate_max))


@dataclass
class StepRecord:
    """One receding-horizon step.

    Attributes
    ----------
    t : float
        Time at which the step's plan starts [s].
    status : str
        ``"optimal"``, ``"node_limit"`` or ``"time_limit"`` (incumbent used) or ``"rescue"``.
    solver_status : str
        Status of the MILP (``optimal``, ``node_limit``, ``time_limit``, ``infeasible``, ``error``).
    solve_time : float
        Wall-clock time of the step, model building included [s].
    solver_time : float
        Time inside HiGHS [s].
    rounds, n_binary, nodes : int
    objective : float
        Cost of the plan (eq. 4.8.33, thesis units) or nan.
    violation : float
        Deepest penetration of a threat box by the applied state [km] (0 outside).
    """

    t: float
    status: str
    solver_status: str
    solve_time: float
    solver_time: float
    rounds: int
    n_binary: int
    nodes: int
    objective: float
    violation: float = 0.0


@dataclass
class RhcResult:
    """A receding-horizon run: timed trajectories and per-step solver records.

    Attributes
    ----------
    t : ndarray (T+1,)
        Times [s].
    positions : ndarray (NV, T+1, 2)
        [km]; after arrival the position stays at the arrival point.
    velocities : ndarray (NV, T+1, 2)
        [m/s].
    inputs : ndarray (NV, T, 2)
        Applied accelerations [m/s^2] (0 after arrival).
    active : ndarray of bool (NV, T+1)
        Vehicle still flying at each time.
    arrival_time : ndarray (NV,)
        [s]; nan for a vehicle that did not arrive.
    steps : list of StepRecord
    vehicles : list of int
        Indices of the planned vehicles in the scenario.
    known : ndarray of bool (T+1, n_threats)
        Threats known at each time.
    config : RhcConfig
    wall_time : float
        Total wall-clock time of the run [s].
    stalled : ndarray of bool (NV,)
        Vehicles stopped by ``stall_time``.
    aims : ndarray (NV, T, 2) or None
        Aim point of each step's cost [km] (the goal unless ``cost_to_go`` is set; nan
        once a vehicle stopped).
    """

    t: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    inputs: np.ndarray
    active: np.ndarray
    arrival_time: np.ndarray
    steps: list[StepRecord]
    vehicles: list[int]
    known: np.ndarray
    config: RhcConfig
    wall_time: float = 0.0
    stalled: np.ndarray | None = None
    aims: np.ndarray | None = None

    @property
    def reached(self) -> np.ndarray:
        """Per vehicle, whether it arrived (NV,)."""
        return np.isfinite(self.arrival_time)

    @property
    def status(self) -> str:
        """``"reached"`` (every vehicle arrived) or ``"not_reached"``."""
        return "reached" if bool(np.all(self.reached)) else "not_reached"

    @property
    def solve_times(self) -> np.ndarray:
        """Wall-clock time of each step [s] (T,)."""
        return np.array([s.solve_time for s in self.steps])

    @property
    def step_status(self) -> np.ndarray:
        """Status of each step (T,), see :data:`STEP_STATUSES`."""
        return np.array([s.status for s in self.steps], dtype=object)

    @property
    def flight_time(self) -> np.ndarray:
        """Arrival time, or the time a vehicle stopped flying (stall, end of the run) [s] (NV,)."""
        last = np.array([self.t[min(int(np.count_nonzero(a)), self.t.size - 1)] for a in self.active])
        return np.where(self.reached, self.arrival_time, last)

    def speeds(self) -> np.ndarray:
        """Speed at each time [m/s] (NV, T+1)."""
        return np.hypot(self.velocities[..., 0], self.velocities[..., 1])

    def path_length(self) -> np.ndarray:
        """Flown distance of each vehicle [km] (NV,)."""
        d = np.diff(self.positions, axis=1)
        return np.sum(np.hypot(d[..., 0], d[..., 1]), axis=1)

    def turn_rates(self) -> np.ndarray:
        """Heading rate between samples [rad/s] (NV, T); nan when not flying."""
        h = np.arctan2(self.velocities[..., 1], self.velocities[..., 0])
        dh = np.angle(np.exp(1j * np.diff(h, axis=1))) / self.config.dt
        return np.where(self.active[:, 1:], dh, np.nan)

    def accelerations(self) -> np.ndarray:
        """Magnitude of the applied input [m/s^2] (NV, T)."""
        return np.hypot(self.inputs[..., 0], self.inputs[..., 1])

    def counts(self) -> dict[str, int]:
        """Number of steps per status."""
        st = [s.status for s in self.steps]
        return {k: st.count(k) for k in STEP_STATUSES}

    def to_dict(self) -> dict[str, Any]:
        """JSON-able summary with the trajectories (km, m/s, s).

        Each vehicle's entry holds its samples ``t`` [s], ``x``, ``y`` [km], ``vx``, ``vy``
        [m/s], and the same path as ``waypoints`` ``[[x, y], ...]`` [km] with ``keep``
        (indices of waypoints a thinning step must keep besides the first and the last:
        none, the receding-horizon plan flies start to goal).
        """
        out = {
            "format": "uavtraj-rhc/1",
            "status": self.status,
            "config": {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(self.config).items()},
            "vehicles": [],
            "steps": {
                "t": [s.t for s in self.steps],
                "status": [s.status for s in self.steps],
                "solver_status": [s.solver_status for s in self.steps],
                "solve_time": [round(s.solve_time, 6) for s in self.steps],
                "n_binary": [s.n_binary for s in self.steps],
            },
            "wall_time": self.wall_time,
            "counts": self.counts(),
        }
        for j, v in enumerate(self.vehicles):
            n = int(np.count_nonzero(self.active[j])) + 1
            n = min(n, self.t.size)
            out["vehicles"].append({
                "index": v,
                "reached": bool(self.reached[j]),
                "stalled": bool(self.stalled[j]) if self.stalled is not None else False,
                "arrival_time": None if not self.reached[j] else float(self.arrival_time[j]),
                "t": self.t[:n].tolist(),
                "x": self.positions[j, :n, 0].round(6).tolist(),
                "y": self.positions[j, :n, 1].round(6).tolist(),
                "vx": self.velocities[j, :n, 0].round(4).tolist(),
                "vy": self.velocities[j, :n, 1].round(4).tolist(),
                "waypoints": self.positions[j, :n, :2].round(6).tolist(),
                "keep": [],
            })
        return out


def _initial_state(v: Vehicle) -> np.ndarray:
    return np.array([1000.0 * v.start[0], 1000.0 * v.start[1],
                     v.speed * math.cos(v.heading), v.speed * math.sin(v.heading)])


def _zoh(s: np.ndarray, u: np.ndarray, dt: float) -> np.ndarray:
    """One step of eq. 4.2.2 for states (..., 4) and inputs (..., 2)."""
    out = s.copy()
    out[..., :2] = s[..., :2] + dt * s[..., 2:] + 0.5 * dt * dt * u
    out[..., 2:] = s[..., 2:] + dt * u
    return out


def _loiter_inputs(s: np.ndarray, a_max: np.ndarray, dt: float, n: int) -> np.ndarray:
    """Inputs of a constant-speed left turn at the acceleration limit for ``n`` steps, (NV, n, 2).

    Rotating the velocity by ``theta = 2 arcsin(a dt / 2v)`` per step keeps the speed
    exactly constant under the zero-order hold.
    """
    NV = s.shape[0]
    out = np.zeros((NV, n, 2))
    v = s[:, 2:].copy()
    speed = np.maximum(np.hypot(v[:, 0], v[:, 1]), 1e-9)
    th = 2.0 * np.arcsin(np.clip(a_max * dt / (2.0 * speed), 0.0, 1.0)) * 0.999
    c, sn = np.cos(th), np.sin(th)
    for i in range(n):
        vn = np.column_stack([c * v[:, 0] - sn * v[:, 1], sn * v[:, 0] + c * v[:, 1]])
        out[:, i] = (vn - v) / dt
        v = vn
    return out


class RecedingHorizonPlanner:
    """Step-by-step receding-horizon planner over a scenario (centralised over its vehicles).

    Parameters
    ----------
    scenario : Scenario
    config : RhcConfig
    vehicles : sequence of int, optional
        Which of the scenario's vehicles to plan (default: all).

    Use :meth:`step` to advance one step (with optional ``others``: positions of other
    objects to keep clear of, e.g. other UAVs' plans in chapter 7) or :meth:`run`.
    """

    def __init__(self, scenario: Scenario, config: RhcConfig = RhcConfig(), vehicles: Sequence[int] | None = None):
        if not isinstance(scenario, Scenario):
            raise ScenarioError(f"must be a Scenario, got {type(scenario).__name__}", "scenario")
        if not scenario.vehicles:
            raise ScenarioError("the scenario has no vehicle to plan", "vehicles")
        idx = list(range(len(scenario.vehicles))) if vehicles is None else [int(i) for i in vehicles]
        for i in idx:
            if not 0 <= i < len(scenario.vehicles):
                raise ScenarioError(f"no vehicle {i} (the scenario has {len(scenario.vehicles)})", "vehicles")
        if not idx:
            raise ScenarioError("no vehicle selected", "vehicles")
        self.scenario, self.config, self.vehicle_index = scenario, config, idx
        vs = [scenario.vehicles[i] for i in idx]
        self.v_max = np.array([v.v_max for v in vs])
        self.v_min = np.array([v.v_min for v in vs])
        self.a_max = np.array([turn_accel_limit(v) for v in vs])
        self.goal = np.array([[1000.0 * v.goal[0], 1000.0 * v.goal[1]] for v in vs])
        if config.arrive_radius is not None:
            self.arrive = 1000.0 * config.arrive_radius
        else:  # one step at full speed, or the tightest turn at minimum speed
            self.arrive = max(float(np.max(self.v_max)) * config.dt,
                              float(np.max(self.v_min ** 2 / self.a_max)) if config.min_speed else 0.0)
        if config.max_time is not None:
            self.max_time = float(config.max_time)
        else:
            dist = max(math.dist(v.start[:2], v.goal[:2]) for v in vs) * 1000.0
            self.max_time = 4.0 * dist / float(np.min(self.v_max)) + 120.0
        th = scenario.threats
        self._ranges0 = np.array([t.range for t in th], dtype=float)
        self.reset()

    # -- state ------------------------------------------------------------------------
    def reset(self) -> None:
        """Back to the initial states."""
        vs = [self.scenario.vehicles[i] for i in self.vehicle_index]
        self.t = 0.0
        self.state = np.stack([_initial_state(v) for v in vs])
        self.active = np.ones(len(vs), dtype=bool)
        self.arrival_time = np.full(len(vs), np.nan)
        self.stalled = np.zeros(len(vs), dtype=bool)
        self._best_t = np.zeros(len(vs))
        self.plan_inputs: np.ndarray | None = None      # (NV, N, 2) remaining planned inputs
        self.plan_states: np.ndarray | None = None      # (NV, N+1, 4)
        self.known = np.zeros(len(self.scenario.threats), dtype=bool)
        self._update_known()
        self.steps: list[StepRecord] = []
        self._hist_s = [self.state.copy()]
        self._hist_u: list[np.ndarray] = []
        self._hist_active = [self.active.copy()]
        self._hist_known = [self.known.copy()]
        self._hist_aim: list[np.ndarray] = []
        self._ctg_cache: dict = {}
        self._best_gap = self._progress_gap()

    @property
    def done(self) -> bool:
        """Every vehicle arrived, or the simulated time is up."""
        return (not self.active.any()) or self.t >= self.max_time - 1e-9

    def _update_known(self) -> None:
        cfg, th = self.config, self.scenario.threats
        if not th:
            return
        if cfg.detection is None:
            self.known[:] = True
            return
        margin = (float(np.max(self.v_max)) * cfg.horizon * cfg.dt if cfg.detection == "horizon"
                  else 1000.0 * float(cfg.detection))
        pos = np.array([t.position_at(self.t)[:2] for t in th]) * 1000.0
        rng = np.array([t.range_at(self.t) for t in th]) * 1000.0
        P = self.state[self.active, :2]
        if P.size:
            d = np.hypot(P[:, None, 0] - pos[None, :, 0], P[:, None, 1] - pos[None, :, 1]) - rng[None]
            self.known |= np.any(d <= margin, axis=0)

    def _threats_over_horizon(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Centres (N, B, 2) [m], ranges (N, B) [m], on (N, B) of the known threats at steps 1..N."""
        cfg = self.config
        th = [t for t, k in zip(self.scenario.threats, self.known) if k]
        N = cfg.horizon
        if not th:
            return np.zeros((N, 0, 2)), np.zeros((N, 0)), np.zeros((N, 0), bool)
        ts = self.t + cfg.dt * np.arange(1, N + 1)
        pos0 = np.array([t.position[:2] for t in th]) * 1000.0
        vel = np.array([t.velocity[:2] for t in th]) * 1000.0
        centres = pos0[None] + ts[:, None, None] * vel[None]
        if any(t.range_schedule for t in th):
            ranges = np.array([[t.range_at(s) for t in th] for s in ts]) * 1000.0
        else:
            ranges = np.broadcast_to(np.array([t.range for t in th]) * 1000.0, (N, len(th))).copy()
        on = np.array([[t.is_active(s) for t in th] for s in ts]) if any(t.active_from for t in th) \
            else np.ones((N, len(th)), bool)
        return centres, ranges, on

    # -- one step ---------------------------------------------------------------------
    def aim(self, act: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Aim points [m] (NVa, 2) and the graph length from them to the goal [m] (NVa,).

        The goal and 0 unless ``config.cost_to_go == "visibility"`` (see :class:`RhcConfig`).
        """
        act = self.active if act is None else act
        if self.config.cost_to_go == "none":
            return self.goal[act].copy(), np.zeros(int(np.count_nonzero(act)))
        a = self._aim_points(act)
        return 1000.0 * a.aim, 1000.0 * a.remaining

    def _progress_gap(self) -> np.ndarray:
        """Distance to the goal that must shrink for progress [m] (NV,): straight, or along the graph."""
        gap = np.hypot(*(self.state[:, :2] - self.goal).T)
        if self.config.cost_to_go == "none":
            return gap
        every = np.ones(len(gap), dtype=bool)
        ctg = 1000.0 * self._aim_points(every).cost_to_go
        return np.where(np.isfinite(ctg), ctg, gap)

    def _aim_points(self, act: np.ndarray):
        from .costtogo import aim_points

        goal = self.goal[act]
        cfg = self.config

        live = [t for t, k in zip(self.scenario.threats, self.known) if k and t.is_active(self.t)]
        # a dynamic box turns with the line of sight: the axis-aligned square of half-width sqrt(2) R holds it in
        # every orientation, so the graph's corners stay outside the MILP's boxes
        scale = cfg.dynamic_scale * math.sqrt(2.0) if cfg.boundaries == "dynamic" else cfg.box_scale
        if cfg.boundaries == "none" or not live:
            rects = np.zeros((0, 4))
        else:
            c = np.array([t.position_at(self.t)[:2] for t in live])
            h = np.array([t.range_at(self.t) for t in live]) * scale
            rects = np.column_stack([c[:, 0] - h, c[:, 0] + h, c[:, 1] - h, c[:, 1] + h])
        reach = float(np.max(self.v_max[act])) * cfg.horizon * cfg.dt / 1000.0
        return aim_points(self.state[act, :2] / 1000.0, goal / 1000.0, rects, reach=reach, margin=cfg.ctg_margin,
                          area=self.scenario.area, cache=self._ctg_cache)

    def _problem(self, act: np.ndarray, others: np.ndarray | None, target: np.ndarray,
                 rest: np.ndarray) -> TrajectoryProblem:
        """The step's MILP; ``target`` (NVa, 2) [m] is the 1-norm's aim, ``rest`` [m] the graph length after it."""
        cfg = self.config
        s0 = self.state[act]
        sf = np.column_stack([target, np.zeros((act.sum(), 2))])
        vmin = self.v_min[act] if cfg.min_speed and np.any(self.v_min[act] > 0) else None
        pb = TrajectoryProblem(s0, sf, cfg.horizon, cfg.dt, self.v_max[act], self.a_max[act], v_min=vmin,
                               n_speed=cfg.n_speed, n_accel=cfg.n_accel, q=cfg.q, r=cfg.r, p=cfg.p)
        lay = pb.layout
        centres, ranges, on = self._threats_over_horizon()
        if centres.shape[1] and cfg.boundaries == "fixed":
            h = ranges * cfg.box_scale
            rects = np.stack([centres[..., 0] - h, centres[..., 0] + h, centres[..., 1] - h, centres[..., 1] + h],
                             axis=-1)
            d = C.boxes(lay, rects, soft="radius" if cfg.soft else None, weight=cfg.w_obs)
            keep = on[d.key[:, 1] - 1, d.key[:, 2]]
            pb.add(d.take(keep))
        elif centres.shape[1] and cfg.boundaries == "dynamic":
            diff = self.goal[act] - s0[:, :2]       # 4.12.34: the line of sight to the goal, also with a cost-to-go
            dist = np.maximum(np.hypot(diff[:, 0], diff[:, 1]), 1e-6)
            los = diff / dist[:, None]
            d = C.dynamic_boxes(lay, centres, ranges * cfg.dynamic_scale, los, cfg.alpha * dist, cfg.beta * dist)
            keep = on[d.key[:, 1] - 1, d.key[:, 2]]
            pb.add(d.take(keep))
        dcol = (1000.0 * cfg.d_col[0], 1000.0 * cfg.d_col[1])
        if act.sum() > 1 and cfg.collision != "off":
            pb.add(C.collisions(lay, dcol, soft=cfg.collision == "soft", weight=cfg.w_col))
        if others is not None and cfg.collision != "off":
            pts = 1000.0 * np.asarray(others, dtype=float).reshape(-1, cfg.horizon, 2)
            for j in range(lay.NV):
                pb.add(C.point_avoidance(lay, pts, dcol, soft=cfg.collision == "soft", weight=cfg.w_col, vehicle=j))
        return pb

    def _guess(self, act: np.ndarray) -> np.ndarray | None:
        """Shifted previous plan (one step on, last step extrapolated at zero input), (NVa, N+1, 4)."""
        if self.plan_states is None:
            return None
        ps = self.plan_states[act]
        nxt = _zoh(ps[:, -1], np.zeros((ps.shape[0], 2)), self.config.dt)
        return np.concatenate([ps[:, 1:], nxt[:, None]], axis=1)

    def step(self, others: np.ndarray | None = None) -> StepRecord:
        """Plan and fly one step.

        Parameters
        ----------
        others : ndarray (K, N, 2), optional
            Positions [km] of other objects at steps 1..N to keep ``d_col`` clear of.

        Returns
        -------
        StepRecord
        """
        cfg = self.config
        t0 = time.perf_counter()
        act = self.active.copy()
        N = cfg.horizon
        target, rest = self.aim(act)
        aim_all = np.full((self.state.shape[0], 2), np.nan)
        aim_all[act] = target / 1000.0
        self._hist_aim.append(aim_all)
        pb = self._problem(act, others, target, rest)
        guess = self._guess(act) if cfg.warm_start else None
        start = pb.evaluate(guess) if guess is not None else None
        opts = SolverOptions(time_limit=cfg.time_limit, mip_rel_gap=cfg.mip_rel_gap,
                             mip_abs_gap=cfg.gap_per_step * cfg.horizon, node_limit=cfg.node_limit, restart=False)
        # within a budget, dive for a plan first: a step without one flies the rescue
        sol = pb.solve(opts, method=cfg.method, lazy=cfg.lazy, start=start, plunge=cfg.node_limit or 0)
        NV = self.state.shape[0]
        if sol.feasible and sol.status in STEP_STATUSES:
            status = sol.status
            states = np.zeros((NV, N + 1, 4))
            inputs = np.zeros((NV, N, 2))
            states[act], inputs[act] = sol.states, sol.inputs
            self.plan_states, self.plan_inputs = states, inputs
        else:
            status = "rescue"
            self._rescue(act)
        u0 = self.plan_inputs[:, 0].copy()
        u0[~act] = 0.0
        new = _zoh(self.state, u0, cfg.dt)
        new[~act] = self.state[~act]
        self.state = new
        self.t += cfg.dt
        gap = np.hypot(*(self.state[:, :2] - self.goal).T)
        arrived = act & (gap <= self.arrive)
        self.arrival_time[arrived] = self.t
        self.active &= ~arrived
        prog = self._progress_gap() if cfg.stall_time is not None else gap
        better = prog < self._best_gap - 1.0
        self._best_gap = np.where(better, prog, self._best_gap)
        self._best_t = np.where(better, self.t, self._best_t)
        if cfg.stall_time is not None:
            stuck = self.active & (self.t - self._best_t >= cfg.stall_time)
            self.stalled |= stuck
            self.active &= ~stuck
        known_before = self.known.copy()
        self._update_known()
        if cfg.cost_to_go != "none" and cfg.stall_time is not None and np.any(self.known != known_before):
            self._best_gap = self._progress_gap()         # a new threat lengthens the way: start afresh
            self._best_t[:] = self.t
        rec = StepRecord(self.t - cfg.dt, status, sol.status, time.perf_counter() - t0, sol.solver_time, sol.rounds,
                         sol.n_binary, sol.nodes, sol.objective if sol.feasible else float("nan"),
                         self._penetration(new[act]))
        self.steps.append(rec)
        self._hist_s.append(self.state.copy())
        self._hist_u.append(u0)
        self._hist_active.append(self.active.copy())
        self._hist_known.append(self.known.copy())
        return rec

    def _rescue(self, act: np.ndarray) -> None:
        """Safe rescue (7.4): the remainder of the previous plan, then a loiter turn."""
        cfg, N = self.config, self.config.horizon
        if self.plan_inputs is None:
            rest = np.zeros((self.state.shape[0], 0, 2))
        else:
            rest = self.plan_inputs[:, 1:]
        tail = N - rest.shape[1]
        # the state at which the remainder ends, to continue it with a loiter turn
        s = self.state.copy()
        for i in range(rest.shape[1]):
            s = _zoh(s, rest[:, i], cfg.dt)
        loiter = _loiter_inputs(s, self.a_max, cfg.dt, tail)
        inputs = np.concatenate([rest, loiter], axis=1)
        states = np.zeros((s.shape[0], N + 1, 4))
        states[:, 0] = self.state
        for i in range(N):
            states[:, i + 1] = _zoh(states[:, i], inputs[:, i], cfg.dt)
        self.plan_inputs, self.plan_states = inputs, states

    def _penetration(self, states: np.ndarray) -> float:
        """Deepest penetration [km] of the nominal-range circles of the known threats."""
        th = [t for t, k in zip(self.scenario.threats, self.known) if k and t.is_active(self.t)]
        if not th or not states.size:
            return 0.0
        c = np.array([t.position_at(self.t)[:2] for t in th])
        r = np.array([t.range_at(self.t) for t in th])
        P = states[:, :2] / 1000.0
        d = np.hypot(P[:, None, 0] - c[None, :, 0], P[:, None, 1] - c[None, :, 1])
        return float(max(0.0, np.max(r[None] - d)))

    def run(self, progress: bool | None = None) -> RhcResult:
        """Step until every vehicle arrived or ``max_time``; returns the :class:`RhcResult`."""
        from .._progress import progress as bar

        t0 = time.perf_counter()
        total = int(math.ceil((self.max_time - self.t) / self.config.dt))
        with bar(total, "rhc", progress) as pbar:
            while not self.done:
                self.step()
                pbar.update(1)
        return self.result(wall_time=time.perf_counter() - t0)

    def result(self, wall_time: float = 0.0) -> RhcResult:
        """The run so far as an :class:`RhcResult`."""
        S = np.stack(self._hist_s, axis=1)                        # (NV, T+1, 4)
        U = np.stack(self._hist_u, axis=1) if self._hist_u else np.zeros((S.shape[0], 0, 2))
        T = S.shape[1]
        return RhcResult(t=self.config.dt * np.arange(T), positions=S[..., :2] / 1000.0, velocities=S[..., 2:].copy(),
                         inputs=U, active=np.stack(self._hist_active, axis=1), arrival_time=self.arrival_time.copy(),
                         steps=list(self.steps), vehicles=list(self.vehicle_index),
                         known=np.stack(self._hist_known, axis=0), config=self.config, wall_time=wall_time,
                         stalled=self.stalled.copy(),
                         aims=np.stack(self._hist_aim, axis=1) if self._hist_aim else np.zeros((S.shape[0], 0, 2)))


def plan_receding(scenario: Scenario, config: RhcConfig = RhcConfig(), *, vehicles: Sequence[int] | None = None,
                  progress: bool | None = None) -> RhcResult:
    """Receding-horizon MILP plan of a scenario's vehicles (see the module text).

    Parameters
    ----------
    scenario : Scenario
    config : RhcConfig
    vehicles : sequence of int, optional
        Vehicles to plan jointly (default: all).
    progress : bool, optional
        tqdm bar (default: on a TTY unless ``UAVTRAJ_QUIET=1``).

    Returns
    -------
    RhcResult
        Never raises for solver trouble (steps carry their status); bad parameters raise
        :class:`~uavtraj.errors.ScenarioError`.
    """
    return RecedingHorizonPlanner(scenario, config, vehicles).run(progress)
