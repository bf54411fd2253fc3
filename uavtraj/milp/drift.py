r"""Why a receding-horizon UAV flies away from its goal: a certificate for one step (beyond the thesis).

A receding-horizon run of 4.12 (:mod:`uavtraj.milp.rhc`) can end far outside the area, the
UAV flying away from the goal at about the minimum speed with every step ``"optimal"``.
:func:`drift_certificate` takes one state of such a flight and proves, with the step's own
MILP (4.2.2, 4.5.12-4.5.15, the 1-norm cost 4.8.29-4.8.33 and the soft dynamic boundaries
4.12.34-4.12.37), what each step can and cannot do there:

1. **the step as the planner takes it**: :meth:`RecedingHorizonPlanner.step` from the state,
   with the configuration's own stopping rule (node budget, ``mip_rel_gap`` and the
   absolute gap ``gap_per_step * horizon``); without a warm start, since a state does not
   carry the flight's previous plan, unless ``settle`` steps are flown first (then
   warm-started from the plan before it, as in a flight);
2. **the optimal plan**: the same MILP solved to the relative gap ``gap`` (default 1e-9)
   without a node budget;
3. **the best plan that ends the horizon nearer the goal**: the same MILP with one more
   linear row, :math:`e\cdot(p_N - p_0) \ge 0` with :math:`e` the unit vector from the
   position :math:`p_0` to the goal.  Every final position at most as far from the goal as
   :math:`p_0` satisfies it (the disk of radius :math:`d` about the goal lies in that
   half-plane), so the proven lower bound of this MILP bounds the cost of *every* plan that
   ends no farther from the goal than it starts; an infeasible MILP proves that no plan of
   the step does;
4. **the step without the rewards' constant in its stopping rule**: the planner's step
   again, from the same warm start, with ``mip_rel_gap`` 0 and the absolute gap set to
   what the relative gap allows on the cost without the constant of 4.12.37 (below).

The reasons the certificate weighs:

* **look-ahead against reversal** (closed form, the acceleration polygon 4.5.15 only):
  with :math:`v_e = e\cdot v_0` and :math:`h` the support of the acceleration polygon in
  the direction :math:`e`, a plan of ``T = N dt`` seconds moves at most
  :math:`T v_e + T^2 h / 2` towards the goal (eq. 4.2.2 summed; the speed limits only
  lower it).  A UAV that flies away (:math:`v_e < 0`) cannot end a plan nearer the goal
  unless :math:`T \ge 2 |v_e| / h` — about 20 s at 100 m/s and 10 m/s^2 against the
  5 s of Table 4.2;
* **the rewards of 4.12.37 in the stopping rule**: outside every box each known radar
  adds :math:`-(w_1 + w_2) = -(\alpha + \beta) d` per step to *every* plan's cost, with
  :math:`d` [m] the distance to the goal.  The constant changes no plan's rank, but the
  step stops at ``mip_rel_gap`` times the *whole* cost: the farther the UAV and the more
  radars it knows, the costlier a plan the step accepts as ``"optimal"``.  The certificate
  reports the step's excess over the optimum, the tolerance its stopping rule allowed
  (:math:`\max(\text{rel}\,|J|, \text{abs})`), and that tolerance without the constant;
* the cost terms of each plan: the 1-norm of the positions to the target, of the
  velocities (the target state is at rest, 4.8.29), of the inputs, and the radar terms.

Units: positions and distances in km, speeds in m/s, accelerations in m/s^2, times in s,
angles in rad; costs in the thesis' units (metres, m/s, m/s^2, as printed by the MILP).

Examples
--------
A UAV 80 km south-west of its goal flies straight away from it at 100 m/s, no radar known.
No plan of 5 s can end nearer the goal (turning back needs about 2 x 100 / 10 = 20 s), and
the MILP with the extra row is infeasible; the optimal plan moves away in its first step:

>>> from uavtraj.scenario import Scenario, Area, Vehicle
>>> sc = Scenario(Area(0, 200, 0, 200), (), (Vehicle((20.0, 20.0, 2.0), (180.0, 180.0, 2.0)),))
>>> c = drift_certificate(sc, RhcConfig.table_4_2(), [100.0, 100.0, -70.71, -70.71])
>>> c.nearer.status, bool(c.reach < 0), round(c.reversal_time, 1)
('infeasible', True, 19.9)
>>> c.optimum.status, bool(c.optimum.first_move > 0), c.step_recedes
('optimal', True, True)
"""

from __future__ import annotations

import copy
import math
import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..errors import ScenarioError
from ..scenario import Scenario
from ._highs import SolverOptions
from .rhc import RecedingHorizonPlanner, RhcConfig

__all__ = ["DriftCertificate", "PlanSummary", "drift_certificate", "known_along", "path_state"]


@dataclass(frozen=True)
class PlanSummary:
    """One plan of a step's MILP and how it was obtained (see :func:`drift_certificate`).

    Attributes
    ----------
    status : str
        Status of the solve: ``"optimal"`` (the gap proved), ``"node_limit"``,
        ``"time_limit"``, ``"infeasible"``, ``"error"``, or ``"rescue"`` (the planner's
        step flew the safe rescue of 7.4, no MILP plan).
    objective : float
        Cost of the plan (eqs. 4.8.33 and 4.12.37; thesis units); nan without a plan.
    bound : float
        Proven lower bound of the MILP's optimal cost (``inf`` when infeasible); nan for the
        planner's step, whose record keeps no bound.
    first_move : float
        Change of the distance to the goal over the first step [km] (> 0: away); nan
        without a plan.
    end_move : float
        Change of the distance to the goal over the whole horizon [km]; nan without a plan.
    first_input : ndarray (2,)
        The input flown first [m/s^2] (nan without a plan).
    bearing : float
        Angle between the velocity and the direction to the goal after the first step
        [rad] (0: straight at the goal, pi: straight away); nan without a plan.
    position_cost, velocity_cost, input_cost : float
        The 1-norm terms of eq. 4.8.29 of the plan: positions against the target, velocities
        against rest, inputs (weights q, p and r of the configuration).
    radar_cost : float
        The rest of the cost: the soft radar terms of 4.12.37 (rewards are negative; with
        fixed boxes the penalties of 4.3.7).
    """

    status: str
    objective: float = float("nan")
    bound: float = float("nan")
    first_move: float = float("nan")
    end_move: float = float("nan")
    first_input: np.ndarray = field(default_factory=lambda: np.full(2, np.nan))
    bearing: float = float("nan")
    position_cost: float = float("nan")
    velocity_cost: float = float("nan")
    input_cost: float = float("nan")
    radar_cost: float = float("nan")

    @property
    def has_plan(self) -> bool:
        """Whether the solve returned a plan."""
        return bool(np.isfinite(self.objective))


@dataclass(frozen=True)
class DriftCertificate:
    r"""What one receding-horizon step can do at a state (:func:`drift_certificate`).

    Attributes
    ----------
    t : float
        Time of the state [s].
    position : ndarray (2,)
        [km].
    velocity : ndarray (2,)
        [m/s].
    goal : ndarray (2,)
        The vehicle's goal [km].
    distance : float
        Distance to the goal ``d`` [km].
    bearing : float
        Angle between the velocity and the direction to the goal [rad] (pi: straight away).
    horizon_time : float
        Look-ahead ``N dt`` [s].
    reach : float
        Closed-form upper bound of how far towards the goal any plan of the step can end,
        :math:`T e\cdot v_0 + T^2 h / 2` [km] (the acceleration polygon only); below 0, no
        plan ends nearer the goal.
    reversal_time : float
        :math:`2 \max(0, -e\cdot v_0) / h` [s]: the shortest look-ahead for which that bound
        reaches 0 (0 when the UAV does not fly away).
    accel_support : float
        ``h``, the support of the acceleration polygon (4.5.15) in the direction of the goal
        [m/s^2].
    known : ndarray of bool (n_threats,)
        Threats whose boxes the step's MILP holds.
    radar_offset : float
        Sum of the radar terms of 4.12.37 at their best values,
        :math:`-(w_1 + w_2)` per known radar and step: the constant every plan outside all
        boxes pays (thesis units).
    rel_gap, abs_gap : float
        The step's stopping rule: ``mip_rel_gap`` and ``gap_per_step * horizon`` [cost units].
    gap : float
        Relative gap to which :attr:`optimum` and :attr:`nearer` are solved.
    step : PlanSummary
        The planner's own step from the state (its stopping rule and node budget).
    optimum : PlanSummary
        The step's MILP solved to ``gap``.
    nearer : PlanSummary
        The same MILP with :math:`e\cdot(p_N - p_0) \ge 0` (every plan that ends no farther
        from the goal satisfies it), solved to ``gap``.
    step_without_rewards : PlanSummary
        The planner's step again (same warm start, node budget and search), its stopping
        rule measured on the cost without :attr:`radar_offset`: ``mip_rel_gap`` 0 and the
        absolute gap ``max(rel_gap |J* - radar_offset|, abs_gap)`` with ``J*`` the
        optimum's cost.  Its ``objective`` includes the constant, as the others do.
    settled : int
        Receding-horizon steps flown from the given state to this one (``settle``).
    solve_time : float
        Wall-clock time of the whole certificate [s].
    """

    t: float
    position: np.ndarray
    velocity: np.ndarray
    goal: np.ndarray
    distance: float
    bearing: float
    horizon_time: float
    reach: float
    reversal_time: float
    accel_support: float
    known: np.ndarray
    radar_offset: float
    rel_gap: float
    abs_gap: float
    gap: float
    step: PlanSummary
    optimum: PlanSummary
    nearer: PlanSummary
    step_without_rewards: PlanSummary = field(default_factory=lambda: PlanSummary("rescue"))
    settled: int = 0
    solve_time: float = 0.0

    # -- what was proved ------------------------------------------------------------------
    @property
    def proved(self) -> bool:
        """Whether the optimum is proved to ``gap`` and the nearer MILP is proved (optimal or infeasible)."""
        return self.optimum.status == "optimal" and self.nearer.status in ("optimal", "infeasible")

    @property
    def no_plan_nearer(self) -> bool:
        """Proved: no plan of the step ends the horizon at most as far from the goal as it starts."""
        return self.nearer.status == "infeasible"

    @property
    def margin(self) -> float:
        """Proved: every plan that ends no farther from the goal costs at least this much more than the optimum.

        ``nearer.bound - optimum.objective`` in cost units (``inf`` when no such plan exists;
        nan unless :attr:`proved`).
        """
        if not self.proved:
            return float("nan")
        return float("inf") if self.no_plan_nearer else float(self.nearer.bound - self.optimum.objective)

    @property
    def step_recedes(self) -> bool:
        """Whether the planner's step moves the UAV away from the goal in its first step."""
        return bool(self.step.first_move > 0.0)

    @property
    def optimum_recedes(self) -> bool:
        """Whether the optimal plan moves the UAV away from the goal in its first step."""
        return bool(self.optimum.first_move > 0.0)

    @property
    def step_excess(self) -> float:
        """Cost of the planner's step over the proven optimum (``step.objective - optimum.objective``)."""
        return float(self.step.objective - self.optimum.objective)

    @property
    def tolerance(self) -> float:
        """Excess the step's stopping rule allowed: ``max(rel_gap |step.objective|, abs_gap)`` [cost units].

        The step stops once its plan costs at most this much above a proven lower bound;
        its plan's excess over the optimum is therefore at most this.
        """
        return float(max(self.rel_gap * abs(self.step.objective), self.abs_gap))

    @property
    def tolerance_without_rewards(self) -> float:
        """The same tolerance with :attr:`radar_offset` taken out of the step's cost [cost units]."""
        return float(max(self.rel_gap * abs(self.step.objective - self.radar_offset), self.abs_gap))

    @property
    def excess_needs_rewards(self) -> bool:
        """Whether the step's stopping rule accepted its plan only because of the radar rewards' constant.

        True when the step's excess over the proven optimum exceeds
        :attr:`tolerance_without_rewards` but not :attr:`tolerance`: with the same plans and
        :attr:`radar_offset` taken out of the cost, the rule could not have stopped at it.
        """
        if not (self.step.has_plan and self.optimum.status == "optimal"):
            return False
        return bool(self.tolerance_without_rewards < self.step_excess <= self.tolerance)

    @property
    def turned_away_by_rewards(self) -> bool:
        """Whether the planner's step turns away from the goal and the same step without the rewards' constant in its
        stopping rule (:attr:`step_without_rewards`) turns towards it."""
        return bool(self.step.bearing > self.bearing > self.step_without_rewards.bearing)

    def claim(self) -> str:
        """The proved statements in words (only what the statuses support)."""
        deg = math.degrees
        out = [f"t = {self.t:g} s at ({self.position[0]:.2f}, {self.position[1]:.2f}) km, {self.distance:.2f} km "
               f"from the goal, flying {deg(self.bearing):.1f} deg off the line to it."]
        st, op = self.step, self.optimum
        if st.has_plan:
            out.append(f"The planner's step ({st.status}) changes the distance to the goal by "
                       f"{st.first_move * 1000:+.1f} m in its first step ({st.end_move * 1000:+.1f} m over the "
                       f"horizon) and turns to {deg(st.bearing):.1f} deg off it.")
        else:
            out.append(f"The planner's step found no plan ({st.status}).")
        if op.status == "optimal":
            out.append(f"Proved to a relative gap of {self.gap:g}: the optimal plan changes it by "
                       f"{op.first_move * 1000:+.1f} m in its first step and turns to "
                       f"{deg(op.bearing):.1f} deg off it.")
        else:
            out.append(f"The optimum was not proved ({op.status}).")
        if self.no_plan_nearer:
            out.append(f"No plan of this step ends its {self.horizon_time:g} s horizon nearer the goal "
                       f"(the MILP with e.(p_N - p_0) >= 0 is infeasible).")
        elif self.proved and op.end_move <= 0.0:
            out.append("The optimal plan itself ends the horizon nearer the goal.")
        elif self.proved:
            out.append(f"Every plan of this step that ends the horizon nearer the goal costs at least "
                       f"{self.margin:.1f} more than the optimal plan.")
        else:
            out.append(f"Plans that end nearer the goal were not bounded ({self.nearer.status}).")
        if self.reach < 0:
            out.append(f"Closed form: turning back needs {self.reversal_time:.1f} s > {self.horizon_time:g} s, "
                       f"so no plan ends nearer (at best {-self.reach * 1000:.1f} m farther).")
        if st.has_plan and op.status == "optimal":
            out.append(f"The step's plan costs {self.step_excess:.1f} more than the optimum; its stopping rule "
                       f"allowed {self.tolerance:.1f}, and {self.tolerance_without_rewards:.1f} without the radar "
                       f"rewards' constant {self.radar_offset:.4g}.")
        pw = self.step_without_rewards
        if pw.has_plan:
            out.append(f"With that rule the step ({pw.status}) turns to {deg(pw.bearing):.1f} deg off the line to "
                       f"the goal.")
        return " ".join(out)


# -- inputs -----------------------------------------------------------------------------
def _finite(v: Any, name: str, unit: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or not np.isfinite(v):
        raise ScenarioError(f"must be a finite number {unit}, got {v!r}", name)
    return float(v)


def _state(state: Any) -> np.ndarray:
    try:
        s = np.asarray(state, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ScenarioError(f"must be [x km, y km, vx m/s, vy m/s], got {state!r}", "state") from None
    if s.shape != (4,) or not np.all(np.isfinite(s)):
        raise ScenarioError(f"must be four finite numbers [x km, y km, vx m/s, vy m/s], got {s.tolist()!r}",
                            "state")
    return s


def _checked_path(path: Any, t: Any) -> tuple[np.ndarray, np.ndarray]:
    try:
        P = np.asarray(path, dtype=float)
        T = np.asarray(t, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ScenarioError("must be numbers: positions (K, 2) [km] and times (K,) [s]", "path") from None
    if P.ndim != 2 or P.shape[1] < 2 or P.shape[0] < 1:
        raise ScenarioError(f"must have the shape (samples, 2) [km], got {P.shape}", "path")
    if T.shape != (P.shape[0],):
        raise ScenarioError(f"must have one time per sample ({P.shape[0]}), got {T.shape[0]}", "t")
    if not (np.all(np.isfinite(P[:, :2])) and np.all(np.isfinite(T))):
        raise ScenarioError("positions and times must be finite", "path")
    return P[:, :2], T


def path_state(path: Any, t: Any, index: int = -1) -> tuple[np.ndarray, float]:
    """A state of a flown path for :func:`drift_certificate`: position and mean velocity of the step before it.

    A path records positions only.  The velocity returned is the mean velocity of the step
    that ends at the sample, ``(p_k - p_{k-1}) / (t_k - t_{k-1})``; under the zero-order
    hold (4.2.2) it differs from the state's velocity by half the step's input times its
    length, so by at most ``a_max dt / 2`` (5 m/s at 10 m/s^2 and 1 s), and not at all
    after a step flown without input.

    Parameters
    ----------
    path : array_like (K, 2)
        Positions [km] (further columns, e.g. the altitude, are ignored).
    t : array_like (K,)
        Their times [s], increasing.
    index : int
        Sample (default the last); at least the second.

    Returns
    -------
    state : ndarray (4,)
        ``[x km, y km, vx m/s, vy m/s]``.
    time : float
        [s].

    Raises
    ------
    ScenarioError
        For arrays of the wrong shape, an index without a sample before it, or times that
        do not increase at it.

    Examples
    --------
    >>> s, tk = path_state([[0.0, 0.0], [0.1, 0.0], [0.2, -0.05]], [0.0, 1.0, 2.0])
    >>> s.round(3).tolist(), tk
    ([0.2, -0.05, 100.0, -50.0], 2.0)
    """
    P, T = _checked_path(path, t)
    if isinstance(index, bool) or not isinstance(index, (int, np.integer)):
        raise ScenarioError(f"must be an integer sample index, got {index!r}", "index")
    k = int(index) % P.shape[0] if -P.shape[0] <= index < P.shape[0] else None
    if k is None or k < 1:
        raise ScenarioError(f"needs a sample before it: got {index} of {P.shape[0]} samples", "index")
    dt = T[k] - T[k - 1]
    if not dt > 0:
        raise ScenarioError(f"times must increase at sample {k}, got {T[k - 1]} then {T[k]}", "t")
    v = 1000.0 * (P[k] - P[k - 1]) / dt
    return np.array([P[k, 0], P[k, 1], v[0], v[1]]), float(T[k])


def known_along(scenario: Scenario, config: RhcConfig, path: Any, t: Any) -> np.ndarray:
    """The threats a receding-horizon flight knows at the end of a path (the detection rule of 4.12).

    A threat becomes known once a sample is within the detection distance of its range at
    that sample's time (``config.detection``: ``"horizon"`` is ``v_max N dt``; ``None``:
    every threat is known), as :class:`~uavtraj.milp.rhc.RecedingHorizonPlanner` checks at
    every step; with one sample per step the result is the planner's.

    Parameters
    ----------
    scenario : Scenario
    config : RhcConfig
    path : array_like (K, 2)
        Positions [km].
    t : array_like (K,)
        Their times [s].

    Returns
    -------
    ndarray of bool (n_threats,)

    Raises
    ------
    ScenarioError
        For a scenario or configuration of the wrong type, or a path of the wrong shape.
    """
    if not isinstance(scenario, Scenario):
        raise ScenarioError(f"must be a Scenario, got {type(scenario).__name__}", "scenario")
    if not isinstance(config, RhcConfig):
        raise ScenarioError(f"must be an RhcConfig, got {type(config).__name__}", "config")
    P, T = _checked_path(path, t)
    th = scenario.threats
    known = np.zeros(len(th), dtype=bool)
    if not th:
        return known
    if config.detection is None:
        known[:] = True
        return known
    vmax = max(v.v_max for v in scenario.vehicles)
    margin = (vmax * config.horizon * config.dt / 1000.0 if config.detection == "horizon"
              else float(config.detection))
    for j, threat in enumerate(th):
        c = np.array([threat.position_at(s)[:2] for s in T])
        r = np.array([threat.range_at(s) for s in T])
        known[j] = bool(np.any(np.hypot(P[:, 0] - c[:, 0], P[:, 1] - c[:, 1]) - r <= margin))
    return known


# -- the certificate --------------------------------------------------------------------
def _bearing(v: np.ndarray, to_goal: np.ndarray) -> float:
    nv, ng = float(np.hypot(*v)), float(np.hypot(*to_goal))
    if nv <= 0.0 or ng <= 0.0:
        return float("nan")
    return float(math.acos(max(-1.0, min(1.0, float(v @ to_goal) / (nv * ng)))))


def _accel_support(a_max: float, n_sides: int, e: np.ndarray) -> float:
    """Support of the acceleration polygon (4.5.15, circumscribed about ``a_max``) in the unit direction ``e``."""
    th = 2.0 * np.pi * (np.arange(1, n_sides + 1) + 0.5) / n_sides     # vertices, halfway between the normals
    r = a_max / math.cos(math.pi / n_sides)
    return float(r * np.max(np.cos(th) * e[0] + np.sin(th) * e[1]))


def _summary(status: str, objective: float, bound: float, states, inputs, goal: np.ndarray, target: np.ndarray,
             cfg: RhcConfig) -> PlanSummary:
    """A :class:`PlanSummary` of a plan ``states`` (N+1, 4) [m, m/s], ``inputs`` (N, 2) [m/s^2] (None: no plan)."""
    if states is None or not np.isfinite(objective):
        return PlanSummary(status, bound=bound)
    S, U = np.asarray(states, dtype=float), np.asarray(inputs, dtype=float)
    N = U.shape[0]
    q = np.broadcast_to(np.asarray(cfg.q, dtype=float), (4,))
    p = np.broadcast_to(np.asarray(cfg.p, dtype=float), (4,))
    r = np.broadcast_to(np.asarray(cfg.r, dtype=float), (2,))
    w = np.repeat(q[None], N, axis=0)
    w[-1] = p                                           # steps 1..N-1 weighted by q, step N by p (4.8.29)
    dev = np.abs(S[1:, :2] - target)
    pos = float(np.sum(w[:, :2] * dev))
    vel = float(np.sum(w[:, 2:] * np.abs(S[1:, 2:])))   # the target state is at rest
    inp = float(np.sum(r[None] * np.abs(U)))
    d = np.hypot(*(S[:, :2] - goal).T)
    return PlanSummary(status, float(objective), float(bound), float(d[1] - d[0]) / 1000.0,
                       float(d[-1] - d[0]) / 1000.0, U[0].copy(), _bearing(S[1, 2:], goal - S[1, :2]),
                       pos, vel, inp, float(objective) - pos - vel - inp)


def _flown(pl: RecedingHorizonPlanner, goal: np.ndarray, target: np.ndarray, cfg: RhcConfig) -> PlanSummary:
    """Fly one step of the planner ``pl`` and summarise the plan it chose (cost terms with ``cfg``'s weights)."""
    rec = pl.step()
    if rec.status == "rescue":
        return PlanSummary("rescue")
    return _summary(rec.status, rec.objective, float("nan"), pl.plan_states[0], pl.plan_inputs[0], goal, target, cfg)


def drift_certificate(scenario: Scenario, config: RhcConfig, state: Any, *, t: float = 0.0, vehicle: int = 0,
                      known: Any = None, settle: int = 0, gap: float = 1e-9,
                      node_limit: int | None = 100_000) -> DriftCertificate:
    r"""Prove what one receding-horizon step can do at a state, and what its cost prefers (see the module text).

    Four solves of the step's MILP at the state: the planner's own step
    (:meth:`~uavtraj.milp.rhc.RecedingHorizonPlanner.step`, the configuration's stopping
    rule; warm-started only after ``settle`` steps), the optimum to the relative gap
    ``gap``, the optimum with the row :math:`e\cdot(p_N - p_0) \ge 0` (plans that end the
    horizon no farther from the goal satisfy it), and the planner's step with its stopping
    rule measured on the cost without the rewards' constant.  ``gap`` and ``node_limit``
    apply to the two proofs; a certificate is :attr:`~DriftCertificate.proved` only when
    both ended with a proof.

    Parameters
    ----------
    scenario : Scenario
    config : RhcConfig
        The run's configuration (M4 of the study: ``RhcConfig.table_4_2(...)``).
    state : array_like (4,)
        ``[x km, y km, vx m/s, vy m/s]`` (from a path: :func:`path_state`).
    t : float
        Time of the state [s] (positions of moving threats, pop-up threats).
    vehicle : int
        The scenario's vehicle (its goal, limits), planned alone as M4 plans it
        (``vehicles=[0]``: no collision terms).
    known : array_like of bool (n_threats,), optional
        Threats known to the planner (a flight's: :func:`known_along`); default those a
        planner started at this state would know (within the detection distance of it).
    settle : int
        Receding-horizon steps to fly from the state first (the planner, each step
        warm-started from the last plan, as in a flight); the certificate is then of the
        state reached, and its step is warm-started from the plan before it.  A state read
        off a path (:func:`path_state`) has the step's mean velocity, not the flight's; a
        few steps bring it onto a state the planner itself flies.
    gap : float
        Relative gap of the two proofs, in (0, 1).
    node_limit : int or None
        Node budget of each proof (None: none); a proof it stops is reported as
        ``"node_limit"``.

    Returns
    -------
    DriftCertificate

    Raises
    ------
    ScenarioError
        For a scenario, configuration, state, time, vehicle, threat mask, settling steps,
        gap or node budget that cannot be used, and when the vehicle arrives while settling.
    """
    t0 = time.perf_counter()
    if not isinstance(config, RhcConfig):
        raise ScenarioError(f"must be an RhcConfig, got {type(config).__name__}", "config")
    s = _state(state)
    tt = _finite(t, "t", "[s]")
    if tt < 0:
        raise ScenarioError(f"must be a time >= 0 [s], got {t!r}", "t")
    if isinstance(vehicle, bool) or not isinstance(vehicle, (int, np.integer)):
        raise ScenarioError(f"must be a vehicle index, got {vehicle!r}", "vehicle")
    g_ = _finite(gap, "gap", "")
    if not 0.0 < g_ < 1.0:
        raise ScenarioError(f"must be a relative gap in (0, 1), got {gap!r}", "gap")
    if node_limit is not None and (isinstance(node_limit, bool) or not isinstance(node_limit, (int, np.integer))
                                   or node_limit < 1):
        raise ScenarioError(f"must be a positive integer or None, got {node_limit!r}", "node_limit")
    if isinstance(settle, bool) or not isinstance(settle, (int, np.integer)) or settle < 0:
        raise ScenarioError(f"must be a number of steps >= 0, got {settle!r}", "settle")
    pl = RecedingHorizonPlanner(scenario, config, [int(vehicle)])   # checks the scenario and the vehicle
    n_th = len(scenario.threats)
    if known is not None:
        try:
            mask = np.asarray(known)
        except (TypeError, ValueError):
            mask = np.zeros(0)
        if mask.dtype != bool or mask.shape != (n_th,):
            raise ScenarioError(f"must be {n_th} booleans, one per threat, got {known!r}", "known")

    # the planner at the state, with the threats it knows there
    pl.t = tt
    pl.state = np.array([[1000.0 * s[0], 1000.0 * s[1], s[2], s[3]]])
    if known is None:
        pl.known[:] = False
        pl._update_known()
    else:
        pl.known[:] = mask
    goal = pl.goal[0].copy()
    for k in range(int(settle)):
        pl.step()
        if not pl.active[0]:
            raise ScenarioError(f"the vehicle arrives after {k + 1} of the {settle} steps: settle fewer", "settle")
    s0, tt = pl.state[0].copy(), float(pl.t)
    to_goal = goal - s0[:2]
    dist = float(np.hypot(*to_goal))
    if dist <= 0.0:
        raise ScenarioError("the state is at the goal: no line of sight to certify", "state")
    e = to_goal / dist

    # the step's MILP at the state, as the planner builds it
    act = pl.active.copy()
    target, rest = pl.aim(act)
    known_mask = pl.known.copy()
    pb_opt = pl._problem(act, None, target, rest)
    pb_near = pl._problem(act, None, target, rest)
    lay = pb_near.layout
    pb_near.base.add_rows(lay.s[0, lay.N, :2][None], e[None], lo=float(e @ s0[:2]))   # e.(p_N - p_0) >= 0
    offset = float(sum(np.sum(d.best_offset()) for d in pb_opt.disjunctions if d.family == "dynamic"))
    tgt = target[0]

    # 1. the planner's own step; a copy keeps the planner before it for the step without the rewards' constant
    before = copy.deepcopy(pl)
    step = _flown(pl, goal, tgt, config)

    # 2-3. the proofs
    opts = SolverOptions(time_limit=None, mip_rel_gap=g_, mip_abs_gap=0.0, node_limit=node_limit, restart=False)
    summaries = []
    for pb in (pb_opt, pb_near):
        sol = pb.solve(opts, method=config.method, lazy=config.lazy)
        ok = sol.feasible and sol.states is not None
        summaries.append(_summary(sol.status, sol.objective if ok else float("nan"),
                                  float("inf") if sol.status == "infeasible" else float(sol.bound),
                                  sol.states[0] if ok else None, sol.inputs[0] if ok else None, goal, tgt, config))
    optimum, nearer = summaries

    # 4. the planner's step again, its relative gap measured on the cost without the rewards' constant
    base = optimum.objective if optimum.has_plan else step.objective
    if np.isfinite(base):
        tol0 = max(config.mip_rel_gap * abs(base - offset), config.gap_per_step * config.horizon)
        before.config = replace(config, mip_rel_gap=0.0, gap_per_step=tol0 / config.horizon)
        plain = _flown(before, goal, tgt, config)
    else:
        plain = PlanSummary("rescue")

    ve = float(e @ s0[2:])
    h = _accel_support(float(pl.a_max[0]), config.n_accel, e)
    T = config.horizon * config.dt
    return DriftCertificate(
        t=tt, position=s0[:2] / 1000.0, velocity=s0[2:].copy(), goal=goal / 1000.0, distance=dist / 1000.0,
        bearing=_bearing(s0[2:], to_goal), horizon_time=float(T),
        reach=(T * ve + 0.5 * T * T * h) / 1000.0, reversal_time=max(0.0, -2.0 * ve / h), accel_support=h,
        known=known_mask, radar_offset=offset, rel_gap=float(config.mip_rel_gap),
        abs_gap=float(config.gap_per_step * config.horizon), gap=g_, step=step, optimum=optimum, nearer=nearer,
        step_without_rewards=plain, settled=int(settle), solve_time=time.perf_counter() - t0)
