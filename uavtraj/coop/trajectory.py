r"""Sequential receding-horizon trajectory generation with loiter circles (thesis 7.4, steps 1-8).

Each UAV :math:`i` solves, at every step, a MILP over ``T`` steps of the point-mass model
(eq. 4.2.2) whose trajectory :math:`\mathcal T_{i,t}` ends in a loiter circle
:math:`\mathcal C_{i,t+T}`; the trajectory points and the square around the circle are its
*plan* :math:`\mathcal D_{i,t}`.  The MILP has

* the speed and acceleration polygons (4.5.12, 4.5.15) and the minimum speed (4.5.14);
* the soft dynamic threat boundaries of 4.12 (eq. 4.12.36, rewards 4.12.37) for the
  declared threats within reach;
* **type 1** collision constraints (7.4.1): each trajectory point of a conflicting UAV
  :math:`j` (at the same time step) is a square of side
  :math:`d_s = 2(\max(v_{max}\Delta t, d_{safe}) + v_{max}\Delta t)`, and where :math:`j`'s
  plan has already ended, its loiter square grown by :math:`d_s/2`;
* **type 2** collision constraints (7.4.2, eqs. 7.4.9-7.4.10): ``N_P`` points of :math:`i`'s
  own loiter circle (right or left, binary :math:`b^{LR}`) lie outside every conflicting
  loiter square grown by :math:`d_{safe}` and by the arc between two samples;
* a cost: the distance to the destination waypoint (a 16-gon approximation of the
  2-norm, instead of the 1-norm of 4.8.29 which bends paths towards the diagonals) plus
  the 1-norm of the inputs.

Conflicts are resolved sequentially (7.4): in the planning order each UAV takes the
*latest* plans of the UAVs before it and the *previous* plans of those after it.  If the
solve gives no acceptable solution within its budget — the deadline :math:`\delta t` —
the UAV keeps the rest of its previous plan, :math:`\mathcal D_{i,t+1} = \mathcal D_{i,t}\setminus p_{i,t}`
(the *safe rescue plan*): every other UAV planned around it, so it stays collision free.
The budget is a branch-and-bound node limit (deterministic, so a seeded mission is
reproducible) and a wall-clock limit as a backstop.

Internally the MILP works in km, km/s and km/s^2; plans store positions [km] and
velocities [m/s].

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
from dataclasses import dataclass, field, replace
from typing import Any, Sequence

import numpy as np

from ..errors import ScenarioError

from . import _milp as milp
from .loiter import (
    SIDES,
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


# -- MILP assembly ---------------------------------------------------------------------------
def _directions(n: int) -> np.ndarray:
    th = 2.0 * np.pi * np.arange(1, n + 1) / n
    return np.column_stack([np.cos(th), np.sin(th)])


class _Model:
    """Columns of one UAV's MILP and the interval bounds that give tight big-M constants."""

    def __init__(self, s0: np.ndarray, lim: Limits, cfg: TrajectoryConfig, area: Any) -> None:
        self.b = milp.MilpBuilder()
        T, dt = cfg.horizon, cfg.dt
        self.T, self.dt = T, dt
        vb = cfg.v_bound(lim)
        ab = speed_bound(lim.a_max, cfg.n_accel) * _KM
        x0 = np.array([s0[0], s0[1], s0[2] * _KM, s0[3] * _KM])
        k = np.arange(T + 1)[:, None]
        # reachable boxes: speed <= vb, and |v_k - v_0| <= k dt a (componentwise) from the acceleration limit
        vlo = np.maximum(x0[2:] - k * dt * ab, -vb)
        vhi = np.minimum(x0[2:] + k * dt * ab, vb)
        lo = np.column_stack([x0[:2] - k * dt * vb, vlo])
        hi = np.column_stack([x0[:2] + k * dt * vb, vhi])
        if area is not None:
            lo[1:, 0] = np.maximum(lo[1:, 0], min(area.xmin, x0[0]))
            hi[1:, 0] = np.minimum(hi[1:, 0], max(area.xmax, x0[0]))
            lo[1:, 1] = np.maximum(lo[1:, 1], min(area.ymin, x0[1]))
            hi[1:, 1] = np.minimum(hi[1:, 1], max(area.ymax, x0[1]))
        lo[0], hi[0] = x0, x0
        self.X = self.b.add_vars((T + 1, 4), lb=lo, ub=hi)
        self.U = self.b.add_vars((T, 2), lb=-ab, ub=ab)
        self.lb_x, self.ub_x = lo, hi
        self.x0 = x0
        self.vb, self.ab = vb, ab
        self.n_binary = 0
        self._bounds_lb = [lo.ravel(), np.full(2 * T, -ab)]
        self._bounds_ub = [hi.ravel(), np.full(2 * T, ab)]

    def col_bounds(self, cols: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        lb = np.concatenate(self._bounds_lb)
        ub = np.concatenate(self._bounds_ub)
        return lb[cols], ub[cols]

    def add_binaries(self, shape, lb: Any = 0.0) -> np.ndarray:
        cols = self.b.add_vars(shape, lb=lb, ub=1.0, integer=True)
        n = int(np.prod(shape))
        self.n_binary += n
        self._bounds_lb.append(np.broadcast_to(np.asarray(lb, dtype=float), shape).ravel())
        self._bounds_ub.append(np.ones(n))
        return cols

    def add_continuous(self, shape, lb, ub, cost) -> np.ndarray:
        cols = self.b.add_vars(shape, lb=lb, ub=ub, cost=cost)
        n = int(np.prod(shape))
        self._bounds_lb.append(np.broadcast_to(np.asarray(lb, dtype=float), shape).ravel())
        self._bounds_ub.append(np.broadcast_to(np.asarray(ub, dtype=float), shape).ravel())
        return cols

    def row_max(self, cols: np.ndarray, vals: np.ndarray) -> np.ndarray:
        """Largest value of ``sum vals * x[cols]`` over the column bounds (interval arithmetic)."""
        lb, ub = self.col_bounds(cols)
        return np.sum(np.maximum(vals * lb, vals * ub), axis=-1)

    def row_min(self, cols: np.ndarray, vals: np.ndarray) -> np.ndarray:
        lb, ub = self.col_bounds(cols)
        return np.sum(np.minimum(vals * lb, vals * ub), axis=-1)

    def disjunction(self, cols: np.ndarray, vals: np.ndarray, rhs: np.ndarray, *, soft: np.ndarray | None = None,
                    soft_coef: np.ndarray | None = None) -> int:
        """Groups (G, K) of rows ``vals . x[cols] (+ coef m) <= rhs``; at least one row per group holds.

        Groups that hold everywhere in the bounds are dropped; the big-M of each kept row is
        its largest value over the bounds.  Returns the number of groups enforced; -1 if a
        group can never hold (the model is infeasible).
        """
        G, K, L = cols.shape
        if G == 0:
            return 0
        extra_hi = 0.0 if soft is None else np.maximum(soft_coef, 0.0)
        extra_best = 0.0 if soft is None else soft_coef  # soft variables at their best value 1
        hi = self.row_max(cols, vals)
        lo = self.row_min(cols, vals) + (0.0 if soft is None else np.minimum(soft_coef, 0.0))
        always = np.any(hi + extra_best - rhs <= 1e-9, axis=1)
        keep = ~always
        never = np.all(lo - rhs > 1e-9, axis=1)
        if np.any(never & keep):
            return -1
        if not np.any(keep):
            return 0
        cols, vals, rhs = cols[keep], vals[keep], rhs[keep]
        hi = hi[keep] + (extra_hi[keep] if soft is not None else 0.0)
        Gk = cols.shape[0]
        impossible = (lo[keep] - rhs > 1e-9).astype(float)  # rows that cannot hold: binary fixed at 1
        bcols = self.add_binaries((Gk, K), lb=impossible)
        M = np.maximum(hi - rhs, 0.0)
        parts_c = [cols.reshape(Gk * K, L)]
        parts_v = [vals.reshape(Gk * K, L)]
        if soft is not None:
            parts_c.append(soft[keep].reshape(-1, 1))
            parts_v.append(soft_coef[keep].reshape(-1, 1))
        parts_c.append(bcols.reshape(-1, 1))
        parts_v.append(-M.reshape(-1, 1))
        self.b.add_rows(np.hstack(parts_c), np.hstack(parts_v), hi=rhs.reshape(-1))
        self.b.add_rows(bcols, 1.0, hi=K - 1.0)
        return Gk


def _base_model(s0: np.ndarray, waypoint: np.ndarray, lim: Limits, cfg: TrajectoryConfig, area: Any,
                headings: np.ndarray | None = None) -> _Model:
    m = _Model(s0, lim, cfg, area)
    b, X, U, T, dt = m.b, m.X, m.U, m.T, m.dt
    # dynamics (4.2.2): p+ = p + dt v + dt^2/2 u, v+ = v + dt u
    k = np.arange(T)
    for ax in range(2):
        b.add_rows(np.column_stack([X[k + 1, ax], X[k, ax], X[k, 2 + ax], U[k, ax]]),
                   np.array([1.0, -1.0, -dt, -0.5 * dt * dt]), lo=0.0, hi=0.0)
        b.add_rows(np.column_stack([X[k + 1, 2 + ax], X[k, 2 + ax], U[k, ax]]), np.array([1.0, -1.0, -dt]),
                   lo=0.0, hi=0.0)
    # speed polygon (4.5.12) and acceleration polygon (4.5.15)
    Dv = _directions(cfg.n_velocity)
    kk = np.repeat(np.arange(1, T + 1), len(Dv))
    dd = np.tile(Dv, (T, 1))
    b.add_rows(np.column_stack([X[kk, 2], X[kk, 3]]), dd, hi=lim.v_max * _KM)
    Da = _directions(cfg.n_accel)
    kk = np.repeat(np.arange(T), len(Da))
    b.add_rows(np.column_stack([U[kk, 0], U[kk, 1]]), np.tile(Da, (T, 1)), hi=lim.a_max * _KM)
    # minimum speed: along the reference headings (linear), or the disjunction of 4.5.14
    if lim.v_min > 0 and headings is not None:
        b.add_rows(X[1:, 2:], -headings, hi=-lim.v_min * _KM)
    elif cfg.n_min_speed and lim.v_min > 0:
        Dm = _directions(cfg.n_min_speed)
        vk = X[1:, 2:]  # (T, 2)
        cols = np.broadcast_to(vk[:, None, :], (T, len(Dm), 2)).copy()
        vals = np.broadcast_to(-Dm[None], (T, len(Dm), 2)).copy()
        m.disjunction(cols, vals, np.full((T, len(Dm)), -lim.v_min * _KM))
    # cost: polygon distance to the waypoint (epigraph) + |u|_1
    Dc = _directions(cfg.n_cost)
    w = np.ones(T)
    w[-1] = cfg.w_terminal
    E = m.add_continuous(T, lb=0.0, ub=np.inf, cost=w)
    kk = np.repeat(np.arange(1, T + 1), len(Dc))
    dd = np.tile(Dc, (T, 1))
    e = np.repeat(E, len(Dc))
    b.add_rows(np.column_stack([X[kk, 0], X[kk, 1], e]), np.column_stack([dd, -np.ones(len(kk))]),
               hi=dd @ np.asarray(waypoint, dtype=float))
    V = m.add_continuous((T, 2), lb=0.0, ub=np.inf, cost=cfg.w_input)
    b.add_rows(np.column_stack([U.ravel(), V.ravel()]), np.array([1.0, -1.0]), hi=0.0)
    b.add_rows(np.column_stack([U.ravel(), V.ravel()]), np.array([-1.0, -1.0]), hi=0.0)
    return m


def _box_groups(m: _Model, steps: np.ndarray, boxes: np.ndarray) -> int:
    """Position at step ``steps[g]`` outside box ``boxes[g] = (xmin, xmax, ymin, ymax)`` (4.4.10 form)."""
    if len(steps) == 0:
        return 0
    X = m.X
    xk, yk = X[steps, 0], X[steps, 1]
    cols = np.stack([xk, xk, yk, yk], axis=1)[..., None]
    vals = np.broadcast_to(np.array([1.0, -1.0, 1.0, -1.0])[None, :, None], cols.shape).copy()
    rhs = np.column_stack([boxes[:, 0], -boxes[:, 1], boxes[:, 2], -boxes[:, 3]])
    return m.disjunction(cols, vals, rhs)


def _loiter_groups(m: _Model, boxes: np.ndarray, c: float, n_points: int) -> int:
    """The loiter circle's sample points outside each box (eqs. 7.4.9-7.4.10, shared binaries)."""
    if len(boxes) == 0:
        return 0
    T = m.T
    xT, yT, vx, vy = m.X[T]
    th = 2.0 * np.pi * np.arange(1, n_points) / n_points
    cm, sn = np.cos(th) - 1.0, np.sin(th)
    # coefficients of (x_T, y_T, vx_T, vy_T) in x_theta, y_theta for the right (s=1) and left (s=-1) circles
    def coef(s: float) -> tuple[np.ndarray, np.ndarray]:
        ax = np.column_stack([np.ones_like(th), np.zeros_like(th), -s * c * sn, -s * c * cm])
        ay = np.column_stack([np.zeros_like(th), np.ones_like(th), s * c * cm, -s * c * sn])
        return ax, ay
    zc = np.array([xT, yT, vx, vy])
    G = len(boxes) * len(th)
    rhs = np.column_stack([np.repeat(boxes[:, 0], len(th)), -np.repeat(boxes[:, 1], len(th)),
                           np.repeat(boxes[:, 2], len(th)), -np.repeat(boxes[:, 3], len(th))])  # (G, 4)
    rows = {}
    for side, s in (("right", 1.0), ("left", -1.0)):
        ax, ay = coef(s)
        a = np.stack([ax, -ax, ay, -ay], axis=1)  # (n_th, 4, 4)
        rows[side] = np.tile(a, (len(boxes), 1, 1))  # (G, 4, 4)
    cols = np.broadcast_to(zc, (G, 4, 4))
    hiR = m.row_max(cols, rows["right"]) - rhs
    hiL = m.row_max(cols, rows["left"]) - rhs
    loR = m.row_min(cols, rows["right"]) - rhs
    loL = m.row_min(cols, rows["left"]) - rhs
    always = np.any((hiR <= 1e-9) & (hiL <= 1e-9), axis=1)
    keep = ~always
    if not np.any(keep):
        return 0
    never = np.all(loR > 1e-9, axis=1) & np.all(loL > 1e-9, axis=1)
    if np.any(never[keep]):
        return -1
    Gk = int(keep.sum())
    bLR = m.add_binaries(1)[0]
    bb = m.add_binaries((Gk, 4))
    M = np.maximum(np.maximum(hiR[keep], hiL[keep]), 0.0)
    OR = np.maximum(hiR[keep], 0.0)
    OL = np.maximum(hiL[keep], 0.0)
    c4 = cols[keep].reshape(Gk * 4, 4)
    # right circle: a_R z - OR b_LR - M b <= rhs
    m.b.add_rows(np.column_stack([c4, np.full(Gk * 4, bLR), bb.reshape(-1)]),
                 np.column_stack([rows["right"][keep].reshape(Gk * 4, 4), -OR.reshape(-1), -M.reshape(-1)]),
                 hi=rhs[keep].reshape(-1))
    # left circle: a_L z + OL b_LR - M b <= rhs + OL
    m.b.add_rows(np.column_stack([c4, np.full(Gk * 4, bLR), bb.reshape(-1)]),
                 np.column_stack([rows["left"][keep].reshape(Gk * 4, 4), OL.reshape(-1), -M.reshape(-1)]),
                 hi=(rhs[keep] + OL).reshape(-1))
    m.b.add_rows(bb, 1.0, hi=3.0)
    m.bLR = bLR
    return Gk


def _radar_groups(m: _Model, threats: Sequence[tuple[np.ndarray, float]], waypoint: np.ndarray,
                  cfg: TrajectoryConfig) -> int:
    """Soft dynamic threat boundaries (eq. 4.12.36) with the rewards of 4.12.37, normalised by d_p^c."""
    if not threats:
        return 0
    T = m.T
    p0 = m.x0[:2]
    los = np.asarray(waypoint, dtype=float) - p0
    dc = float(np.hypot(*los))
    e2 = los / dc if dc > 1e-9 else np.array([1.0, 0.0])  # along the line of sight
    e1 = np.array([e2[1], -e2[0]])                          # across it
    n = 0
    steps = np.arange(1, T + 1)
    for pos, R in threats:
        R = float(R) * cfg.radar_margin
        pos = np.asarray(pos, dtype=float)[:2]
        cx = np.stack([m.X[steps, 0], m.X[steps, 1]], -1)  # (T, 2)
        cols = np.broadcast_to(cx[:, None, :], (T, 4, 2)).copy()
        vals = np.broadcast_to(np.stack([e1, -e1, e2, -e2])[None], (T, 4, 2)).copy()
        rhs = np.broadcast_to(np.array([e1 @ pos, -(e1 @ pos), e2 @ pos, -(e2 @ pos)]), (T, 4)).copy()
        soft = None
        # soft variables m1 (rows 0, 1) and m2 (rows 2, 3) with rewards -w1, -w2 (4.12.37)
        hi = m.row_max(cols, vals)
        always = np.any(hi + R - rhs <= 1e-9, axis=1)
        if np.all(always):
            continue
        g = np.flatnonzero(~always)
        w1, w2 = cfg.radar_alpha * max(dc, 1.0), cfg.radar_beta * max(dc, 1.0)
        soft = m.add_continuous((len(g), 2), lb=0.0, ub=1.0, cost=np.broadcast_to([-w1, -w2], (len(g), 2)))
        soft_cols = soft[:, [0, 0, 1, 1]]
        added = m.disjunction(cols[g], vals[g], rhs[g], soft=soft_cols, soft_coef=np.full((len(g), 4), R))
        n += max(added, 0)
    return n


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
    steps, boxes, loiter_boxes = [], [], []
    for o in others:
        pts, in_loiter = o.sample_points(times)
        ob = o.box
        for k in range(T):
            if in_loiter[k]:
                bx = ob + np.array([-h, h, -h, h])
            else:
                q = pts[k]
                bx = np.array([q[0] - h, q[0] + h, q[1] - h, q[1] + h])
            steps.append(k + 1)
            boxes.append(bx)
        if np.min(np.abs(_box_distance(ob, reach))) <= RA + h:
            loiter_boxes.append(ob)
    n1 = _box_groups(m, np.asarray(steps, dtype=int), np.asarray(boxes).reshape(-1, 4))
    # type 2: own loiter circle outside the others' loiter squares (grown by d_safe + arc margin)
    grow = cfg.d_safe + float(arc_margin(cfg.r_max(lim), cfg.n_loiter))
    lb_ = np.asarray(loiter_boxes).reshape(-1, 4) + np.array([-grow, grow, -grow, grow])
    n2 = _loiter_groups(m, lb_, c, cfg.n_loiter)
    # threats within reach of this horizon (4.12: known once within v_max T of their range)
    near = []
    for pos, R in threats:
        d = float(np.hypot(*(np.asarray(pos, dtype=float)[:2] - reach)))
        inside_wp = float(np.hypot(*(np.asarray(pos, dtype=float)[:2] - wp))) <= R * cfg.radar_margin
        if d <= R * cfg.radar_margin * np.sqrt(2.0) + T * dt * m.vb and not inside_wp:
            near.append((pos, R))
    _radar_groups(m, near, wp, cfg)
    if n1 < 0 or n2 < 0:
        return PlanOutcome("infeasible", solve_time=time.perf_counter() - t0, n_binary=m.n_binary,
                           message="a collision square covers every reachable point")
    model = m.b.build()
    opts = milp.SolverOptions(time_limit=cfg.time_limit, mip_rel_gap=cfg.mip_rel_gap, node_limit=cfg.node_limit)
    out = milp.solve(model, opts)
    elapsed = time.perf_counter() - t0
    base = dict(solve_time=elapsed, n_binary=model.n_integer, n_rows=int(model.rl.size), nodes=out.nodes,
                message=out.message)
    if out.x is None:
        st = {"infeasible": "infeasible", "error": "error"}.get(out.status, "missed")
        return PlanOutcome(st, **base)
    x = out.x
    Xv = x[m.X]
    Uv = x[m.U]
    side = "right"
    if getattr(m, "bLR", None) is not None and x[m.bLR] > 0.5:
        side = "left"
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
