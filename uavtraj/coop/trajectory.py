r"""Sequential receding-horizon trajectory generation with loiter circles (thesis 7.4, steps 1-8).

Each UAV :math:`i` solves, at every step, a MILP over ``T`` steps of the point-mass model
(eq. 4.2.2) whose trajectory :math:`\mathcal T_{i,t}` ends in a loiter circle
:math:`\mathcal C_{i,t+T}`; the trajectory points and the square around the circle are its
*plan* :math:`\mathcal D_{i,t}`.  The MILP is assembled from the families of
:mod:`uavtraj.milp.constraints` on a :class:`~uavtraj.milp.model.MilpBuilder`:

* the point mass (:func:`~uavtraj.milp.constraints.point_mass`, eq. 4.2.2) inside the
  coarse reachable boxes of :func:`~uavtraj.milp.constraints.coarse_reach_bounds`, which
  give the big-M constants;
* the speed and acceleration polygons (4.5.12, 4.5.15) and the minimum speed, along the
  headings of the current plan (:func:`~uavtraj.milp.constraints.heading_speed`) or by
  the disjunction of 4.5.14;
* the soft dynamic threat boundaries of 4.12 (eq. 4.12.36, rewards 4.12.37,
  :func:`~uavtraj.milp.constraints.dynamic_boxes`) for the declared threats within reach;
* **type 1** collision constraints (7.4.1, boxes as in 4.4.10): each trajectory point of
  a conflicting UAV :math:`j` (at the same time step) is a square of side
  :math:`d_s = 2(\max(v_{max}\Delta t, d_{safe}) + v_{max}\Delta t)`, and where :math:`j`'s
  plan has already ended, its loiter square grown by :math:`d_s/2`;
* **type 2** collision constraints (7.4.2, eqs. 7.4.9-7.4.10,
  :func:`~uavtraj.milp.constraints.loiter_boxes`): ``N_P`` points of :math:`i`'s own
  loiter circle (right or left, the switch binary :math:`b^{LR}` of
  :meth:`~uavtraj.milp.model.MilpBuilder.add_switched_disjunction`) lie outside every
  conflicting loiter square grown by :math:`d_{safe}` and by the arc between two samples;
* a cost: the distance to the destination waypoint (a 16-gon approximation of the
  2-norm, :func:`~uavtraj.milp.constraints.polygon_distance_cost`, instead of the 1-norm
  of 4.8.29 which bends paths towards the diagonals) plus the 1-norm of the inputs.

Conflicts are resolved sequentially (7.4): in the planning order each UAV takes the
*latest* plans of the UAVs before it and the *previous* plans of those after it.  If the
solve gives no acceptable solution within its budget — the deadline :math:`\delta t` —
the UAV keeps the rest of its previous plan, :math:`\mathcal D_{i,t+1} = \mathcal D_{i,t}\setminus p_{i,t}`
(the *safe rescue plan*): every other UAV planned around it, so it stays collision free.
The budget is a branch-and-bound node limit (deterministic, so a seeded mission is
reproducible) and, when ``time_limit`` is set, a wall-clock limit as a backstop.

The MILP works in km, km/s and km/s^2 (the families hold in any unit of length);
:func:`solve_plan` converts at its edges: states come in and plans store positions [km]
and velocities [m/s], accelerations [m/s^2].

Examples
--------
>>> import numpy as np
>>> cfg = TrajectoryConfig()
>>> lim = Limits(v_min=100.0, v_max=300.0, a_max=10.0)
>>> p0 = initial_plan("UAV1", [0.0, 0.0], [200.0, 0.0], 0.0, lim, cfg)
>>> out = solve_plan(p0.state_at(0.0), [50.0, 0.0], lim, cfg, t=0.0, name="UAV1")
>>> out.status, out.plan.states.shape
('optimal', (6, 4))
>>> bool(out.plan.states[1, 0] > 0.9)        # heading east towards the waypoint
True
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import Any, Sequence

import numpy as np

from ..errors import ScenarioError
from ..milp import constraints as C
from ..milp._highs import SolverOptions, solve
from ..milp.model import Disjunction, MilpBuilder
from .loiter import (
    arc_margin,
    conflict_radius,
    loiter_box,
    loiter_coefficient,
    loiter_points,
    loiter_state,
    speed_bound,
    type1_half_side,
)

__all__ = [
    "Limits",
    "TrajectoryConfig",
    "Plan",
    "PlanOutcome",
    "initial_plan",
    "solve_plan",
    "conflict_set",
    "planning_order",
    "sequential_planning",
    "plan_separation",
]

_KM = 1e-3  # m -> km


@dataclass(frozen=True)
class Limits:
    """Point-mass limits of one UAV (SI, as the thesis prints them).

    Parameters
    ----------
    v_min, v_max : float
        [m/s].
    a_max : float
        [m/s^2]; also the centripetal acceleration ``F_c`` of the loiter circle.
    """

    v_min: float = 100.0
    v_max: float = 300.0
    a_max: float = 10.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.v_min < self.v_max:
            raise ScenarioError(f"needs 0 <= v_min < v_max, got {self.v_min}, {self.v_max} [m/s]", "v_min")
        if not self.a_max > 0:
            raise ScenarioError(f"must be > 0 [m/s^2], got {self.a_max}", "a_max")


@dataclass(frozen=True)
class TrajectoryConfig:
    r"""Settings of the receding-horizon MILP (7.4) shared by the team.

    Parameters
    ----------
    dt : float
        Step :math:`\Delta t` [s].
    horizon : int
        Steps ``T`` per plan.
    d_safe : float
        Safety distance between UAVs [km].
    n_velocity, n_accel : int
        Sides of the speed and acceleration polygons (4.5.12, 4.5.15).
    min_speed : {"heading", "disjunction"}
        How the minimum speed is imposed: along the headings of the UAV's current plan
        (linear, see :func:`solve_plan`) or by the disjunction of 4.5.14.
    n_min_speed : int
        Directions of the minimum-speed disjunction (4.5.14); 0 switches it off.
    n_loiter : int
        Points ``N_P`` sampled on the loiter circle (7.4.2).
    n_cost : int
        Sides of the polygon approximating the distance to the waypoint.
    w_terminal : float
        Weight of the last point's distance (the others weigh 1).
    w_input : float
        Weight of :math:`|u|_1` [per km/s^2].
    radar_alpha, radar_beta : float
        :math:`w_1^{rad} = \alpha d_p^c`, :math:`w_2^{rad} = \beta d_p^c` (4.12.37, Table 4.2: 3 and 6).
    radar_margin : float
        Threat squares are the nominal range times this (4.11: ten percent larger).
    node_limit : int
        Branch-and-bound nodes per solve: the deterministic deadline :math:`\delta t`.
    time_limit : float or None
        Wall-clock safety net per solve [s]; off by default (a solve it stops would
        depend on the machine).
    mip_rel_gap : float
    """

    dt: float = 5.0
    horizon: int = 5
    d_safe: float = 1.0
    n_velocity: int = 16
    n_accel: int = 16
    min_speed: str = "heading"
    n_min_speed: int = 8
    n_loiter: int = 12
    n_cost: int = 16
    w_terminal: float = 2.0
    w_input: float = 1.0
    radar_alpha: float = 3.0
    radar_beta: float = 6.0
    radar_margin: float = 1.1
    node_limit: int = 60
    time_limit: float | None = None
    mip_rel_gap: float = 1e-2

    def __post_init__(self) -> None:
        if not self.dt > 0:
            raise ScenarioError(f"must be > 0 [s], got {self.dt}", "dt")
        if int(self.horizon) < 1:
            raise ScenarioError(f"must be >= 1, got {self.horizon}", "horizon")
        if not self.d_safe > 0:
            raise ScenarioError(f"must be > 0 [km], got {self.d_safe}", "safety_distance")
        for k in ("n_velocity", "n_accel", "n_cost"):
            if int(getattr(self, k)) < 4:
                raise ScenarioError(f"must be >= 4, got {getattr(self, k)}", k)
        if int(self.n_loiter) < 3:
            raise ScenarioError(f"must be >= 3, got {self.n_loiter}", "n_loiter")
        if self.min_speed not in ("heading", "disjunction"):
            raise ScenarioError(f"must be 'heading' or 'disjunction', got {self.min_speed!r}", "min_speed")
        if int(self.node_limit) < 1:
            raise ScenarioError(f"must be >= 1, got {self.node_limit}", "node_limit")

    def v_bound(self, lim: Limits) -> float:
        """Largest speed the velocity polygon admits [km/s]."""
        return speed_bound(lim.v_max, self.n_velocity) * _KM

    def coefficient(self, lim: Limits) -> float:
        """Loiter coefficient ``c = v_max / F_c`` [s] (:func:`~uavtraj.coop.loiter.loiter_coefficient`)."""
        return loiter_coefficient(lim.v_max, lim.a_max)

    def r_max(self, lim: Limits) -> float:
        """Largest loiter radius ``c * v_bound`` [km]."""
        return self.coefficient(lim) * self.v_bound(lim)

    def half_side(self, lim: Limits) -> float:
        """Half side of a type-1 square [km] (7.4.1)."""
        return type1_half_side(self.v_bound(lim), self.dt, self.d_safe)

    def conflict_radius(self, lim: Limits) -> float:
        """Radius of the conflict area (7.3, corrected) [km]."""
        return conflict_radius(self.horizon, self.dt, self.v_bound(lim), self.r_max(lim))


@dataclass
class Plan:
    r"""The plan :math:`\mathcal D_{i,t}` of one UAV: trajectory points and the loiter circle after them.

    Attributes
    ----------
    uav : str
    t0 : float
        Time of ``states[0]`` [s].
    dt : float
        Step [s].
    states : ndarray (K+1, 4)
        ``[x, y]`` [km], ``[vx, vy]`` [m/s] at ``t0 + k dt``.
    inputs : ndarray (K, 2)
        Accelerations [m/s^2] held over each step (zero-order hold).
    side : str
        Loiter circle after the last point: ``"right"`` or ``"left"``.
    c : float
        Loiter coefficient [s] (radius ``c |v_T|``).
    rescue : bool
        True when this is the rest of an earlier plan (deadline missed, 7.4 step 4/6).
    """

    uav: str
    t0: float
    dt: float
    states: np.ndarray
    inputs: np.ndarray
    side: str
    c: float
    rescue: bool = False

    @property
    def t_end(self) -> float:
        """Time the trajectory ends and the loiter starts [s]."""
        return self.t0 + (len(self.states) - 1) * self.dt

    @property
    def terminal(self) -> tuple[np.ndarray, np.ndarray]:
        """``(p_T [km], v_T [km/s])``."""
        s = self.states[-1]
        return s[:2].copy(), s[2:] * _KM

    @property
    def box(self) -> np.ndarray:
        """``(xmin, xmax, ymin, ymax)`` of the loiter circle [km] (7.4.2)."""
        p, v = self.terminal
        return loiter_box(p, v, self.c, self.side)

    def positions_at(self, times: Any) -> np.ndarray:
        """Positions [km] at ``times`` [s] (>= t0): the ZOH trajectory, then the loiter circle."""
        times = np.atleast_1d(np.asarray(times, dtype=float))
        out = np.empty((times.size, 2))
        K = len(self.states) - 1
        tau = (times - self.t0) / self.dt
        on = tau < K - 1e-12
        if np.any(on):
            k = np.clip(np.floor(tau[on] + 1e-12).astype(int), 0, K - 1)
            s = (times[on] - (self.t0 + k * self.dt))
            p = self.states[k, :2]
            v = self.states[k, 2:] * _KM
            u = self.inputs[k] * _KM
            out[on] = p + v * s[:, None] + 0.5 * u * s[:, None] ** 2
        if np.any(~on):
            pT, vT = self.terminal
            pos, _ = loiter_state(pT, vT, self.c, self.side, np.maximum(times[~on] - self.t_end, 0.0))
            out[~on] = pos
        return out

    def state_at(self, t: float) -> np.ndarray:
        """``[x, y]`` [km], ``[vx, vy]`` [m/s] at time ``t`` [s] (a sample time of the plan or later)."""
        k = (t - self.t0) / self.dt
        K = len(self.states) - 1
        if k <= K + 1e-9:
            ki = int(round(k))
            if abs(k - ki) < 1e-6:
                return self.states[ki].copy()
            return np.concatenate([self.positions_at([t])[0], self._velocity_at(t)])
        pT, vT = self.terminal
        pos, vel = loiter_state(pT, vT, self.c, self.side, t - self.t_end)
        return np.concatenate([pos, vel / _KM])

    def _velocity_at(self, t: float) -> np.ndarray:
        k = int(np.floor((t - self.t0) / self.dt))
        s = t - (self.t0 + k * self.dt)
        return self.states[k, 2:] + self.inputs[k] * s

    def rest(self, t: float) -> "Plan":
        r"""The rescue plan :math:`\mathcal D_{i,t}\setminus p`: the same flight from time ``t`` on."""
        K = len(self.states) - 1
        k = int(round((t - self.t0) / self.dt))
        if k <= 0:
            return replace(self, rescue=True)
        if k <= K:
            return replace(self, t0=self.t0 + k * self.dt, states=self.states[k:].copy(),
                           inputs=self.inputs[k:].copy(), rescue=True)
        s = self.state_at(t)  # on the loiter circle: a point of the same circle, nothing ahead of it
        return replace(self, t0=float(t), states=s[None, :], inputs=np.zeros((0, 2)), rescue=True)

    def sample_points(self, times: Any) -> tuple[np.ndarray, np.ndarray]:
        """Positions [km] at the sample ``times`` and whether the plan is in its loiter there."""
        times = np.asarray(times, dtype=float)
        return self.positions_at(times), times > self.t_end + 1e-9


@dataclass
class PlanOutcome:
    """Result of one trajectory solve.

    Attributes
    ----------
    status : str
        ``"optimal"`` or ``"feasible"`` (acceptable; the node limit was reached with an
        incumbent), ``"missed"`` (no acceptable solution within the budget: the rescue
        plan is used), ``"infeasible"``, ``"error"`` or ``"forced"`` (a miss injected
        by the caller, e.g. a skipped communication step).
    plan : Plan or None
        The new plan (None unless acceptable).
    solve_time : float
        Wall-clock time of building and solving [s].
    n_binary, n_rows : int
        Size of the model.
    nodes : int
    objective : float
    message : str
    """

    status: str
    plan: Plan | None = None
    solve_time: float = 0.0
    n_binary: int = 0
    n_rows: int = 0
    nodes: int = 0
    objective: float = float("nan")
    message: str = ""

    @property
    def acceptable(self) -> bool:
        return self.plan is not None


def initial_plan(name: str, position: Any, velocity: Any, t: float, lim: Limits, cfg: TrajectoryConfig,
                 side: str = "right") -> Plan:
    """A loiter-only plan at the initial state: the safe state every UAV starts from (7.4)."""
    st = np.concatenate([np.asarray(position, dtype=float)[:2], np.asarray(velocity, dtype=float)[:2]])[None, :]
    return Plan(name, float(t), cfg.dt, st, np.zeros((0, 2)), side, cfg.coefficient(lim))


# -- MILP assembly on uavtraj.milp, in km, km/s and km/s^2 --------------------------------------
#: A group that holds over the whole bounds within this margin is dropped; a group none of whose
#: rows can come within it of holding makes the model infeasible (reported without a solve).
_TOL = 1e-9


@dataclass
class _Milp:
    """One UAV's MILP: the builder, its trajectory columns, the initial state [km, km/s], the
    speed bound [km/s] and the loiter switch column (-1: none)."""

    b: MilpBuilder
    lay: C.Layout
    x0: np.ndarray
    v_bound: float
    switch: int = -1


def _add_hard(b: MilpBuilder, d: Disjunction) -> bool:
    """Enforce the groups of ``d`` that do not always hold; False (nothing added) if one never can."""
    d = d.take(~d.always_satisfied(b.lb, b.ub, tol=_TOL))
    if np.any(d.never_satisfied(b.lb, b.ub, tol=_TOL)):
        return False
    if d.shape[0]:
        b.add_disjunction(d)
    return True


def _base_model(s0: np.ndarray, waypoint: np.ndarray, lim: Limits, cfg: TrajectoryConfig, area: Any,
                headings: np.ndarray | None = None) -> _Milp:
    """Point mass, speed and acceleration polygons, minimum speed and cost of one UAV (state in km, m/s)."""
    T, dt = cfg.horizon, cfg.dt
    vb = cfg.v_bound(lim)
    ab = speed_bound(lim.a_max, cfg.n_accel) * _KM
    x0 = np.array([[s0[0], s0[1], s0[2] * _KM, s0[3] * _KM]])
    box = None if area is None else (area.xmin, area.xmax, area.ymin, area.ymax)
    lo, hi = C.coarse_reach_bounds(x0, T, dt, [vb], [ab], area=box)
    b = MilpBuilder()
    lay = C.point_mass(b, x0, T, dt, lo, hi, [lim.a_max * _KM], cfg.n_accel, u_bound=np.full((1, 2), ab))
    C.speed_limit(b, lay, [lim.v_max * _KM], cfg.n_velocity)
    C.accel_limit(b, lay, [lim.a_max * _KM], cfg.n_accel)
    if lim.v_min > 0 and headings is not None:
        C.heading_speed(b, lay, headings[None], [lim.v_min * _KM])
    elif cfg.n_min_speed and lim.v_min > 0:
        _add_hard(b, C.min_speed(lay, [lim.v_min * _KM], cfg.n_min_speed))
    w = np.ones(T)
    w[-1] = cfg.w_terminal
    C.polygon_distance_cost(b, lay, np.asarray(waypoint, dtype=float)[None, :2], cfg.n_cost, w)
    C.input_one_norm(b, lay, cfg.w_input)
    return _Milp(b, lay, x0[0], vb)


def _type1_groups(m: _Milp, boxes: np.ndarray) -> bool:
    """Position at each step outside the boxes ``boxes[j, k] = (xmin, xmax, ymin, ymax)`` of UAV ``j`` (7.4.1)."""
    if boxes.size == 0:
        return True
    B, T = boxes.shape[:2]
    d = C.boxes(m.lay, np.swapaxes(boxes, 0, 1))               # groups step-major
    return _add_hard(m.b, d.take(np.arange(T * B).reshape(T, B).T.ravel()))   # UAV-major


def _type2_groups(m: _Milp, boxes: np.ndarray, c: float, n_points: int) -> bool:
    """The loiter circle's sample points outside each box, right or left circle (eqs. 7.4.9-7.4.10)."""
    if len(boxes) == 0:
        return True
    right, left = C.loiter_boxes(m.lay, boxes, c, n_points)
    b = m.b
    if np.any(right.never_satisfied(b.lb, b.ub, tol=_TOL) & left.never_satisfied(b.lb, b.ub, tol=_TOL)):
        return False
    m.switch = b.add_switched_disjunction(right, left, tol=_TOL).switch
    return True


def _radar_groups(m: _Milp, threats: Sequence[tuple[np.ndarray, float]], waypoint: np.ndarray,
                  cfg: TrajectoryConfig) -> None:
    """Soft dynamic threat boundaries (eq. 4.12.36) with the rewards of 4.12.37, normalised by d_p^c.

    The reward of a step whose box always holds is a constant left out of the objective.
    """
    los = np.asarray(waypoint, dtype=float) - m.x0[:2]
    dc = float(np.hypot(*los))
    e = los / dc if dc > 1e-9 else np.array([1.0, 0.0])    # along the line of sight
    w1, w2 = cfg.radar_alpha * max(dc, 1.0), cfg.radar_beta * max(dc, 1.0)
    b = m.b
    for pos, R in threats:
        d = C.dynamic_boxes(m.lay, np.asarray(pos, dtype=float)[None, :2], [float(R) * cfg.radar_margin], e[None],
                            [w1], [w2])
        d = d.take(~d.always_satisfied(b.lb, b.ub, tol=_TOL))
        if not d.shape[0]:
            continue
        # soft variables before the binaries; a dynamic box always has a row that can hold
        soft = b.add_vars((d.shape[0], 2), lb=0.0, ub=1.0, cost=d.m_cost)
        b.add_disjunction(d, m_cols=soft)


def solve_plan(state: Any, waypoint: Any, lim: Limits, cfg: TrajectoryConfig, *, t: float, name: str,
               others: Sequence[Plan] = (), threats: Sequence[tuple[np.ndarray, float]] = (), area: Any = None,
               reference: Plan | None = None, force_miss: bool = False) -> PlanOutcome:
    r"""Solve the receding-horizon MILP of one UAV (7.4 step 4/5).

    Parameters
    ----------
    state : array_like (4,)
        ``[x, y]`` [km], ``[vx, vy]`` [m/s] at time ``t``.
    waypoint : array_like (2,)
        Destination waypoint :math:`p_{i,f}` [km].
    lim : Limits
    cfg : TrajectoryConfig
    t : float
        Time of ``state`` [s].
    name : str
    others : sequence of Plan
        Plans of the conflicting UAVs (latest for those ordered before, previous for those after).
    threats : sequence of (position (2,) [km], range [km])
        Declared threats (the 4.12 soft boundaries of those within reach are added).
    area : Area, optional
        Keeps the trajectory points inside the area.
    reference : Plan, optional
        The UAV's current plan.  With ``cfg.min_speed == "heading"`` the minimum speed is
        imposed along its headings at the same instants, :math:`\hat h_k\cdot v_k \ge v_{min}`:
        one linear row per step instead of the binaries of 4.5.14 (the thesis notes in 4.6
        that they make the problem hard).  The reference itself satisfies it, and the
        acceleration limit turns the heading by less than the row allows in one step.
    force_miss : bool
        Report a missed deadline without solving (tests, skipped communication).

    Returns
    -------
    PlanOutcome
    """
    t0 = time.perf_counter()
    if force_miss:
        return PlanOutcome("forced", message="deadline miss injected")
    s0 = np.asarray(state, dtype=float)
    wp = np.asarray(waypoint, dtype=float)[:2]
    T, dt = cfg.horizon, cfg.dt
    headings = None
    if cfg.min_speed == "heading":
        ref_v = (np.array([reference.state_at(t + dt * k)[2:] for k in range(1, T + 1)]) if reference is not None
                 else np.tile(s0[2:], (T, 1)))
        nrm = np.linalg.norm(ref_v, axis=1, keepdims=True)
        headings = np.where(nrm > 1e-9, ref_v / np.where(nrm > 1e-9, nrm, 1.0), np.array([1.0, 0.0]))
    m = _base_model(s0, wp, lim, cfg, area, headings)
    h = cfg.half_side(lim)
    c = cfg.coefficient(lim)
    times = t + dt * np.arange(1, T + 1)
    reach = m.x0[:2]
    RA = cfg.conflict_radius(lim)
    # type 1: points of the others at the same steps, or their loiter squares once their plan has ended
    boxes, parked = [], []
    for o in others:
        pts, in_loiter = o.sample_points(times)
        ob = o.box
        for k in range(T):
            if in_loiter[k]:
                bx = ob + np.array([-h, h, -h, h])
            else:
                q = pts[k]
                bx = np.array([q[0] - h, q[0] + h, q[1] - h, q[1] + h])
            boxes.append(bx)
        if np.min(np.abs(_box_distance(ob, reach))) <= RA + h:
            parked.append(ob)
    ok1 = _type1_groups(m, np.asarray(boxes).reshape(-1, T, 4))
    # type 2: own loiter circle outside the others' loiter squares (grown by d_safe + arc margin)
    grow = cfg.d_safe + float(arc_margin(cfg.r_max(lim), cfg.n_loiter))
    ok2 = _type2_groups(m, np.asarray(parked).reshape(-1, 4) + np.array([-grow, grow, -grow, grow]), c,
                        cfg.n_loiter)
    # threats within reach of this horizon (4.12: known once within v_max T of their range)
    near = []
    for pos, R in threats:
        d = float(np.hypot(*(np.asarray(pos, dtype=float)[:2] - reach)))
        inside_wp = float(np.hypot(*(np.asarray(pos, dtype=float)[:2] - wp))) <= R * cfg.radar_margin
        if d <= R * cfg.radar_margin * np.sqrt(2.0) + T * dt * m.v_bound and not inside_wp:
            near.append((pos, R))
    _radar_groups(m, near, wp, cfg)
    if not (ok1 and ok2):
        return PlanOutcome("infeasible", solve_time=time.perf_counter() - t0, n_binary=m.b.n_integer,
                           message="a collision square covers every reachable point")
    model = m.b.build()
    opts = SolverOptions(time_limit=cfg.time_limit, mip_rel_gap=cfg.mip_rel_gap, node_limit=cfg.node_limit)
    out = solve(model, opts)
    elapsed = time.perf_counter() - t0
    base = dict(solve_time=elapsed, n_binary=model.n_integer, n_rows=int(model.rl.size), nodes=out.nodes,
                message=out.message)
    if out.x is None:
        st = {"infeasible": "infeasible", "error": "error"}.get(out.status, "missed")
        return PlanOutcome(st, **base)
    x = out.x
    Xv = x[m.lay.s[0]]
    Uv = x[m.lay.u[0]]
    side = "left" if m.switch >= 0 and x[m.switch] > 0.5 else "right"
    states = np.column_stack([Xv[:, :2], Xv[:, 2:] / _KM])
    states[0] = s0
    plan = Plan(name, float(t), dt, states, Uv / _KM, side, c)
    # certificate: re-check the separation the constraints promise, in plain geometry
    if not _plan_is_safe(plan, others, cfg, lim):
        return PlanOutcome("missed", **{**base, "message": "solution failed the separation check"})
    status = "optimal" if out.status == "optimal" else "feasible"
    return PlanOutcome(status, plan=plan, objective=out.objective, **base)


def _box_distance(box: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Distance from point ``p`` to the axis-aligned ``box`` [km]."""
    dx = max(box[0] - p[0], 0.0, p[0] - box[1])
    dy = max(box[2] - p[1], 0.0, p[1] - box[3])
    return np.array([np.hypot(dx, dy)])


def _plan_is_safe(plan: Plan, others: Sequence[Plan], cfg: TrajectoryConfig, lim: Limits, tol: float = 1e-6) -> bool:
    """Max-norm separation ``>= d_s/2`` at the plan's steps and loiter circles ``d_safe`` apart."""
    h = cfg.half_side(lim)
    times = plan.t0 + cfg.dt * np.arange(1, len(plan.states))
    mine = plan.states[1:, :2]
    th = np.linspace(0.0, 2.0 * np.pi, 181)
    pT, vT = plan.terminal
    circle = loiter_points(pT, vT, plan.c, th, plan.side)
    for o in others:
        pts, in_loiter = o.sample_points(times)
        ob = o.box
        for k in range(len(times)):
            if in_loiter[k]:
                d = max(ob[0] - mine[k, 0], mine[k, 0] - ob[1], ob[2] - mine[k, 1], mine[k, 1] - ob[3])
            else:
                d = np.max(np.abs(mine[k] - pts[k]))
            if d < h - tol:
                return False
        gap = np.maximum.reduce([ob[0] - circle[:, 0], circle[:, 0] - ob[1], ob[2] - circle[:, 1], circle[:, 1] - ob[3]])
        if np.min(gap) < cfg.d_safe - tol:
            return False
    return True


# -- team level: conflict sets, planning order, steps 1-8 ----------------------------------------
def conflict_set(name: str, positions: dict, radius: dict, margin: float = 0.0) -> list[str]:
    r""":math:`\mathcal B_{i,t}`: UAVs whose conflict areas (discs) meet UAV ``name``'s (7.4).

    Parameters
    ----------
    positions : dict name -> (2,) [km]
    radius : dict name -> conflict radius [km]
    margin : float
        Added to the sum of the radii (the type-1 half side) [km].
    """
    p = np.asarray(positions[name], dtype=float)
    return [j for j, q in positions.items()
            if j != name and np.hypot(*(np.asarray(q, dtype=float) - p)) < radius[name] + radius[j] + margin]


def planning_order(names: Sequence[str], distances: dict) -> list[str]:
    r"""The order :math:`\mathcal O_t` in which conflicts are resolved: nearest to its destination first.

    The thesis leaves the rule to the information base; a UAV about to perform a task
    plans first and the others give way.  Ties keep the given order.
    """
    return sorted(names, key=lambda n: (distances.get(n, np.inf), list(names).index(n)))


def sequential_planning(t: float, order: Sequence[str], states: dict, waypoints: dict, plans: dict,
                        limits: dict, cfg: TrajectoryConfig, *, threats: Sequence = (), area: Any = None,
                        no_comm: frozenset = frozenset(), force_miss: frozenset = frozenset()) -> dict:
    r"""One planning step of the whole team (7.4 steps 1-8); updates ``plans`` in place.

    Parameters
    ----------
    t : float
        Current time [s]; ``states[i]`` is UAV ``i``'s state at ``t``.
    order : sequence of str
        Planning order :math:`\mathcal O_t` of the active UAVs.
    states, waypoints, plans, limits : dict keyed by UAV name
        State ``[x, y, vx, vy]`` ([km], [m/s]), destination waypoint [km], current plan,
        :class:`Limits`.
    cfg : TrajectoryConfig
    threats : sequence of (position, range)
        Declared threats.
    area : Area, optional
    no_comm : frozenset of str
        UAVs that cannot broadcast this step: they keep their plan (rescue).
    force_miss : frozenset of str
        UAVs whose solve is declared late (injected deadline misses).

    Returns
    -------
    dict name -> PlanOutcome
    """
    radius = {n: cfg.conflict_radius(limits[n]) + cfg.half_side(limits[n]) for n in order}
    pos = {n: np.asarray(states[n][:2], dtype=float) for n in order}
    out = {}
    for name in order:
        if name in no_comm:
            out[name] = PlanOutcome("forced", message="no communication: keeps its broadcast plan")
            plans[name] = plans[name].rest(t)
            continue
        B = conflict_set(name, pos, radius)
        others = [plans[j] for j in B if j in plans]
        res = solve_plan(states[name], waypoints[name], limits[name], cfg, t=t, name=name, others=others,
                         threats=threats, area=area, reference=plans.get(name), force_miss=name in force_miss)
        out[name] = res
        plans[name] = res.plan if res.acceptable else plans[name].rest(t)
    return out


def plan_separation(plans: Sequence[Plan], t: float, dt: float, n_sub: int = 20) -> float:
    """Smallest distance between any two plans over ``[t, t + dt]`` [km] (sampled at ``n_sub + 1`` instants)."""
    if len(plans) < 2:
        return np.inf
    times = t + np.linspace(0.0, dt, n_sub + 1)
    P = np.stack([p.positions_at(times) for p in plans])  # (N, S, 2)
    D = np.linalg.norm(P[:, None] - P[None, :], axis=-1)
    iu = np.triu_indices(len(plans), 1)
    return float(np.min(D[iu]))
