r"""The constraint families of thesis chapter 4, each assembled for all vehicles and steps at once.

Internal units are SI: positions [m], velocities [m/s], accelerations [m/s^2], time
[s] — the units of the thesis' cost values (Example 1 prints costs of about 3e6, sums of
distances in metres).  The planners convert kilometres at their edges.  The rows
themselves hold in any consistent unit of length (time is always in seconds): the
cooperative layer of chapter 7 builds them in km, km/s and km/s^2.

Continuous families add rows to a :class:`~uavtraj.milp.model.MilpBuilder` directly:
the zero-order-hold point mass (eq. 4.2.2), the polygonal speed and acceleration limits
(4.5.12, 4.5.15), the 1-norm cost with slack variables (4.8.26-4.8.31) and the waypoint
visits (4.7.18-4.7.21).  Binary families return a
:class:`~uavtraj.milp.model.Disjunction` to be enforced (or deferred) by the builder:
radar boxes hard (4.3.4-4.3.5), soft (4.3.6 as printed, and the centre-relative radius
form 4.3.7), inter-vehicle collision hard (4.4.10) and soft (4.4.11), minimum speed
(4.5.14), avoidance of given points (other UAVs' plans, 7.4.1) and the line-of-sight
boxes with distance-scaled rewards (4.12.34-4.12.37).

For the receding-horizon plans of chapter 7 (:mod:`uavtraj.coop.trajectory`): coarse
bounds from isotropic speed and acceleration limits (:func:`coarse_reach_bounds`), the
minimum speed along reference headings (:func:`heading_speed`, one linear row per step),
the polygonal distance to a waypoint (:func:`polygon_distance_cost`), the 1-norm of the
inputs alone (:func:`input_one_norm`) and the loiter circle after the last step outside
given boxes, on the right or the left circle (:func:`loiter_boxes`, eqs. 7.4.9-7.4.10, a
pair of configurations for :meth:`~uavtraj.milp.model.MilpBuilder.add_switched_disjunction`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from .model import Disjunction, MilpBuilder, polygon_component_max, polygon_directions

__all__ = [
    "Layout",
    "point_mass",
    "speed_limit",
    "accel_limit",
    "one_norm_cost",
    "reach_bounds",
    "reach_ranges",
    "coarse_reach_bounds",
    "heading_speed",
    "polygon_distance_cost",
    "input_one_norm",
    "loiter_boxes",
    "boxes",
    "collisions",
    "point_avoidance",
    "min_speed",
    "dynamic_boxes",
    "waypoint_visits",
]


@dataclass
class Layout:
    """Column indices of the trajectory variables of ``NV`` vehicles over ``N`` steps.

    Attributes
    ----------
    s : ndarray of int, (NV, N+1, 4)
        States ``[x, y, vx, vy]`` [m, m/s]; step 0 is fixed to the initial state.
    u : ndarray of int, (NV, N, 2)
        Inputs ``[ux, uy]`` [m/s^2], held over each step (zero-order hold).
    dt : float
        Time step [s].
    """

    s: np.ndarray
    u: np.ndarray
    dt: float

    @property
    def NV(self) -> int:
        return self.s.shape[0]

    @property
    def N(self) -> int:
        return self.u.shape[1]

    def pos(self) -> np.ndarray:
        """Position columns of steps 1..N, (NV, N, 2)."""
        return self.s[:, 1:, :2]

    def vel(self) -> np.ndarray:
        """Velocity columns of steps 1..N, (NV, N, 2)."""
        return self.s[:, 1:, 2:]

    @cached_property
    def state_of(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Vehicle, step and component of each column up to the last state column (-1: not a state),
        three arrays of ``s.max() + 1`` (computed once; the layout is never changed)."""
        n = int(self.s.max()) + 1
        out = tuple(np.full(n, -1) for _ in range(3))
        pp, ii, cc = np.meshgrid(np.arange(self.s.shape[0]), np.arange(self.s.shape[1]), np.arange(4), indexing="ij")
        for a, v in zip(out, (pp, ii, cc)):
            a[self.s.ravel()] = v.ravel()
        return out


def reach_bounds(s0: np.ndarray, N: int, dt: float, v_max: np.ndarray, a_max: np.ndarray, *,
                 n_speed: int, n_accel: int, terminal: np.ndarray | None = None,
                 area: tuple[float, float, float, float] | None = None) -> tuple[np.ndarray, np.ndarray]:
    r"""Bounds on the states at each step implied by the dynamics and the speed/acceleration polygons.

    From :math:`v_{i+1} = v_i + \Delta t\,u_i` and :math:`x_{i+1} = x_i + \Delta t\,(v_i + v_{i+1})/2`
    (eq. 4.2.2), with each velocity and input component bounded by the vertex of its
    polygon (4.5.12, 4.5.15): velocities lie within ``i dt A`` of the initial one and
    positions within the running sum of the velocity bounds.  A fixed terminal position
    adds the same bounds backwards from the goal; an area intersects them.  These bounds
    are implied by the constraints, so imposing them changes no solution, and they give
    the per-row big-M constants their values.

    Parameters
    ----------
    s0 : ndarray (NV, 4)
        Initial states [m, m/s].
    N : int
    dt : float
        [s].
    v_max, a_max : ndarray (NV,)
        [m/s], [m/s^2].
    n_speed, n_accel : int
        Sides of the polygons.
    terminal : ndarray (NV, 2), optional
        Fixed final positions [m].
    area : (xmin, xmax, ymin, ymax), optional
        [m].

    Returns
    -------
    lb, ub : ndarray (NV, N+1, 4)

    Examples
    --------
    >>> lb, ub = reach_bounds(np.array([[0.0, 0.0, 100.0, 0.0]]), 2, 1.0, np.array([300.0]), np.array([10.0]),
    ...                       n_speed=20, n_accel=20)
    >>> ub[0, :, 0].round(3).tolist()   # x: 0, then +105, then +105 + 115
    [0.0, 105.0, 220.0]
    """
    s0 = np.asarray(s0, dtype=float)
    NV = s0.shape[0]
    V = np.stack([polygon_component_max(v, n_speed) for v in np.atleast_1d(v_max)]) if NV else np.zeros((0, 2))
    A = np.stack([polygon_component_max(a, n_accel) for a in np.atleast_1d(a_max)]) if NV else np.zeros((0, 2))
    i = np.arange(N + 1, dtype=float)[None, :, None]
    v0 = s0[:, None, 2:]
    vlo = np.maximum(v0 - i * dt * A[:, None, :], -V[:, None, :])
    vhi = np.minimum(v0 + i * dt * A[:, None, :], V[:, None, :])
    vlo[:, 0], vhi[:, 0] = s0[:, 2:], s0[:, 2:]
    steps_lo = 0.5 * dt * (vlo[:, :-1] + vlo[:, 1:])
    steps_hi = 0.5 * dt * (vhi[:, :-1] + vhi[:, 1:])
    zero = np.zeros((NV, 1, 2))
    plo = s0[:, None, :2] + np.concatenate([zero, np.cumsum(steps_lo, axis=1)], axis=1)
    phi = s0[:, None, :2] + np.concatenate([zero, np.cumsum(steps_hi, axis=1)], axis=1)
    if terminal is not None:
        g = np.asarray(terminal, dtype=float)[:, None, :]
        # backwards: x_i >= x_N - sum_{j>=i} dt * vhi  (velocity bound only: the terminal velocity is free)
        back = (N - i[..., 0])[..., None] * dt * V[:, None, :]
        plo = np.maximum(plo, g - back)
        phi = np.minimum(phi, g + back)
    if area is not None:
        xmin, xmax, ymin, ymax = area
        plo = np.maximum(plo, np.array([xmin, ymin]))
        phi = np.minimum(phi, np.array([xmax, ymax]))
        plo[:, 0], phi[:, 0] = s0[:, None, :2][:, 0], s0[:, None, :2][:, 0]
    lb = np.concatenate([plo, vlo], axis=-1)
    ub = np.concatenate([phi, vhi], axis=-1)
    return lb, ub


def coarse_reach_bounds(s0: np.ndarray, N: int, dt: float, v_bound: np.ndarray, a_bound: np.ndarray, *,
                        area: tuple[float, float, float, float] | None = None) -> tuple[np.ndarray, np.ndarray]:
    r"""Box bounds on the states at each step from isotropic speed and acceleration bounds.

    Each velocity component lies within ``[-v_bound, v_bound]`` and within
    :math:`i\Delta t\,a_{bound}` of the initial one; each position component within
    :math:`i\Delta t\,v_{bound}` of the initial one (looser than :func:`reach_bounds`,
    which integrates the velocity bounds step by step).  With ``v_bound`` and ``a_bound``
    the circumradii of the speed and acceleration polygons (:math:`v_{max}/\cos(\pi/N_C)`)
    they are implied by the constraints.  An area bounds the positions of steps
    ``1..N``, extended to contain the initial position when it lies outside.

    Parameters
    ----------
    s0 : ndarray (NV, 4)
        Initial states (positions, velocities in any consistent unit of length).
    N : int
    dt : float
        [s].
    v_bound, a_bound : ndarray (NV,)
        Largest speed and acceleration.
    area : (xmin, xmax, ymin, ymax), optional

    Returns
    -------
    lb, ub : ndarray (NV, N+1, 4)
        Step 0 is the initial state.

    Examples
    --------
    >>> lb, ub = coarse_reach_bounds(np.array([[0.0, 0.0, 0.1, 0.0]]), 2, 5.0, np.array([0.3]), np.array([0.01]))
    >>> ub[0, :, 0].round(6).tolist(), ub[0, :, 2].round(6).tolist()    # x [km], vx [km/s]
    ([0.0, 1.5, 3.0], [0.1, 0.15, 0.2])
    """
    s0 = np.asarray(s0, dtype=float)
    vb = np.asarray(v_bound, dtype=float).reshape(-1)[:, None, None]
    ab = np.asarray(a_bound, dtype=float).reshape(-1)[:, None, None]
    k = np.arange(N + 1)[None, :, None]
    v0, p0 = s0[:, None, 2:], s0[:, None, :2]
    vlo = np.maximum(v0 - k * dt * ab, -vb)
    vhi = np.minimum(v0 + k * dt * ab, vb)
    lo = np.concatenate([p0 - k * dt * vb, vlo], axis=-1)
    hi = np.concatenate([p0 + k * dt * vb, vhi], axis=-1)
    if area is not None:
        xmin, xmax, ymin, ymax = area
        x0, y0 = s0[:, None, 0], s0[:, None, 1]
        lo[:, 1:, 0] = np.maximum(lo[:, 1:, 0], np.minimum(xmin, x0))
        hi[:, 1:, 0] = np.minimum(hi[:, 1:, 0], np.maximum(xmax, x0))
        lo[:, 1:, 1] = np.maximum(lo[:, 1:, 1], np.minimum(ymin, y0))
        hi[:, 1:, 1] = np.minimum(hi[:, 1:, 1], np.maximum(ymax, y0))
    lo[:, 0], hi[:, 0] = s0, s0
    return lo, hi


@lru_cache(maxsize=16)
def _unit_vertices(n_sides: int) -> np.ndarray:
    """Vertices of the ``N_C``-gon circumscribed about the unit circle, (N_C, 2) (read only)."""
    th = 2.0 * np.pi * (np.arange(1, n_sides + 1) + 0.5) / n_sides
    vert = np.column_stack([np.cos(th), np.sin(th)]) / np.cos(np.pi / n_sides)
    vert.flags.writeable = False
    return vert


def _support_both(n_sides: int, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``max_k a.w_k`` and ``max_k (-a).w_k`` over the unit polygon's vertices (one product for both:
    negating ``a`` negates every product exactly)."""
    e = np.einsum("...j,kj->...k", a, _unit_vertices(n_sides))
    return np.max(e, axis=-1), -np.min(e, axis=-1)


def reach_ranges(d: Disjunction, lay: "Layout", s0: np.ndarray, v_max: np.ndarray, a_max: np.ndarray, *,
                 n_speed: int, n_accel: int) -> tuple[np.ndarray, np.ndarray] | None:
    r"""Bounds of each row ``a.z`` of a disjunction over the states reachable in ``i`` steps.

    For rows on the position or the velocity of one vehicle at one step ``i`` (boxes,
    minimum speed, line-of-sight boxes), the support function of the reachable set in
    direction ``a``: with ``U`` the acceleration and ``V`` the speed polygon,

    .. math::
        a\cdot v_i \le a\cdot v_0 + i\Delta t\, h_U(a), \qquad
        a\cdot x_i \le a\cdot(x_0 + i\Delta t\, v_0) + \tfrac12 (i\Delta t)^2 h_U(a),
        \qquad a\cdot x_i \le a\cdot x_0 + i\Delta t\, h_V(a),

    (eq. 4.2.2 summed).  Unlike the component bounds these are tight in every direction,
    so rows at an angle (4.5.14, 4.12.36) get smaller constants and more impossible
    alternatives.  Other rows (two vehicles) get infinite bounds.

    Returns
    -------
    (lo, hi) each (G, K), or None when no row qualifies.
    """
    geom = _reach_geometry(d, lay, v_max, a_max, n_speed=n_speed, n_accel=n_accel)
    return None if geom is None else _reach_from(geom, s0, lay.dt)


def _reach_geometry(d: Disjunction, lay: "Layout", v_max: np.ndarray, a_max: np.ndarray, *,
                    n_speed: int, n_accel: int) -> tuple | None:
    """What :func:`reach_ranges` needs besides the initial states: the rows that qualify, their
    vehicle, step and kind, their 2-vectors and the polygons' supports in both directions."""
    inv_p, inv_i, inv_c = lay.state_of
    n = inv_p.size
    cols = d.cols
    inside = cols < n
    cl = np.where(inside, cols, 0)
    P, I, Cc = inv_p[cl], inv_i[cl], inv_c[cl]
    ok = np.all(inside & (P >= 0), axis=-1)
    ok &= np.all(P == P[..., :1], axis=-1) & np.all(I == I[..., :1], axis=-1)
    kind = Cc // 2                                            # 0 position, 1 velocity
    ok &= np.all(kind == kind[..., :1], axis=-1)
    if not ok.any():
        return None
    # the row's coefficients as a 2-vector on (x, y) or (vx, vy)
    G, K, L = cols.shape
    comp = np.where(ok[..., None], Cc % 2, 0)
    gi, ki = np.indices((G, K))
    a2 = np.zeros((G, K, 2))
    w = np.where(ok[..., None], d.vals, 0.0)
    for ll in range(L):                 # one entry per row and slice: the sums in the order of the entries
        a2[gi, ki, comp[..., ll]] += w[..., ll]
    p = np.where(ok, P[..., 0], 0)
    i = np.where(ok, I[..., 0], 0).astype(float)
    vel = kind[..., 0] == 1
    amax, vmax = np.asarray(a_max, dtype=float)[p], np.asarray(v_max, dtype=float)[p]
    su, su_neg = _support_both(n_accel, a2)
    sv, sv_neg = (su, su_neg) if n_speed == n_accel else _support_both(n_speed, a2)
    return ok, p, i, vel, a2, (amax * su, vmax * sv), (amax * su_neg, vmax * sv_neg)


def _reach_from(geom: tuple, s0: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """The ranges of :func:`reach_ranges` from its geometry (:func:`_reach_geometry`) and the initial states."""
    ok, p, i, vel, a2, pos, neg = geom
    x0, v0 = s0[p][..., :2], s0[p][..., 2:]

    def up(a, hu, hv):     # max of a.z over the reachable set, (G, K); hu, hv the polygons' supports
        av0 = np.sum(a * v0, axis=-1)
        ax0 = np.sum(a * x0, axis=-1)
        v_hi = np.minimum(av0 + i * dt * hu, hv)
        x_hi = np.minimum(ax0 + i * dt * av0 + 0.5 * (i * dt) ** 2 * hu, ax0 + i * dt * hv)
        return np.where(vel, v_hi, x_hi)

    hi = np.where(ok, up(a2, *pos), np.inf)
    lo = np.where(ok, -up(-a2, *neg), -np.inf)
    return lo, hi


def point_mass(b: MilpBuilder, s0: np.ndarray, N: int, dt: float, lb: np.ndarray, ub: np.ndarray,
               a_max: np.ndarray, n_accel: int, *, u_bound: np.ndarray | None = None) -> Layout:
    r"""State and input columns with the zero-order-hold point mass (eq. 4.2.2).

    .. math::
        x_{i+1} = x_i + \Delta t\, v_{x,i} + \tfrac12 \Delta t^2 u_{x,i}, \qquad
        v_{x,i+1} = v_{x,i} + \Delta t\, u_{x,i}

    (and the same in y), for every vehicle and step, as ``4 NV N`` equality rows.

    Parameters
    ----------
    b : MilpBuilder
    s0 : ndarray (NV, 4)
        Initial states [m, m/s].
    N : int
    dt : float
        [s].
    lb, ub : ndarray (NV, N+1, 4)
        State bounds (see :func:`reach_bounds`).
    a_max : ndarray (NV,)
        [m/s^2], bounds the input components.
    n_accel : int
    u_bound : ndarray (NV, 2), optional
        Bounds ``|u_x|, |u_y| <=`` of the input components; default the extent of the
        acceleration polygon (:func:`~uavtraj.milp.model.polygon_component_max` of
        ``a_max``).
    """
    NV = s0.shape[0]
    lb = lb.copy()
    ub = ub.copy()
    lb[:, 0], ub[:, 0] = s0, s0
    s = b.add_vars((NV, N + 1, 4), lb=lb, ub=ub)
    if u_bound is not None:
        A = np.broadcast_to(np.asarray(u_bound, dtype=float), (NV, 2))
    else:
        A = np.stack([polygon_component_max(a, n_accel) for a in np.atleast_1d(a_max)])
    u = b.add_vars((NV, N, 2), lb=-A[:, None, :], ub=A[:, None, :])
    # position rows: x_{i+1} - x_i - dt v_i - dt^2/2 u_i = 0 ; velocity rows: v_{i+1} - v_i - dt u_i = 0
    for c in range(2):
        cols = np.stack([s[:, 1:, c], s[:, :-1, c], s[:, :-1, 2 + c], u[:, :, c]], axis=-1).reshape(-1, 4)
        b.add_rows(cols, np.array([1.0, -1.0, -dt, -0.5 * dt * dt]), lo=0.0, hi=0.0)
        cols = np.stack([s[:, 1:, 2 + c], s[:, :-1, 2 + c], u[:, :, c]], axis=-1).reshape(-1, 3)
        b.add_rows(cols, np.array([1.0, -1.0, -dt]), lo=0.0, hi=0.0)
    return Layout(s=s, u=u, dt=float(dt))


def _polygon_rows(b: MilpBuilder, xy: np.ndarray, limit: np.ndarray, n_sides: int) -> None:
    """Rows ``c_m . xy <= limit`` for all ``N_C`` normals; ``xy`` (NV, n, 2), ``limit`` (NV,)."""
    C = polygon_directions(n_sides)
    NV, n, _ = xy.shape
    cols = np.broadcast_to(xy[:, :, None, :], (NV, n, n_sides, 2)).reshape(-1, 2)
    vals = np.broadcast_to(C[None, None], (NV, n, n_sides, 2)).reshape(-1, 2)
    hi = np.broadcast_to(np.asarray(limit, dtype=float)[:, None, None], (NV, n, n_sides)).reshape(-1)
    b.add_rows(cols, vals, hi=hi)


def speed_limit(b: MilpBuilder, lay: Layout, v_max: np.ndarray, n_sides: int) -> None:
    r"""Maximum speed as a circumscribed ``N_C``-gon, steps 1..N (eq. 4.5.12).

    .. math:: \dot x_{pi}\cos\tfrac{2\pi m}{N_C} + \dot y_{pi}\sin\tfrac{2\pi m}{N_C} \le v_{max}
    """
    _polygon_rows(b, lay.vel(), v_max, n_sides)


def accel_limit(b: MilpBuilder, lay: Layout, a_max: np.ndarray, n_sides: int) -> None:
    r"""Maximum acceleration as a circumscribed ``N_C``-gon on every input (eq. 4.5.15).

    With ``a_max = v^2 / r_min`` this is also the turn-rate limit of eq. 4.6.17.
    """
    _polygon_rows(b, lay.u, a_max, n_sides)


def heading_speed(b: MilpBuilder, lay: Layout, headings: np.ndarray, v_min: np.ndarray) -> None:
    r"""Minimum speed along given unit headings, one linear row per step (4.5.14 linearised).

    .. math:: \hat h_{pi} \cdot v_{pi} \ge v_{min,p}, \qquad i = 1..N,

    a half-plane inside the exterior of the minimum-speed circle: with the headings of a
    plan the vehicle already flies (which satisfies the rows), it replaces the binaries of
    :func:`min_speed` (the thesis notes in 4.6 that they make the problem hard).

    Parameters
    ----------
    headings : ndarray (NV, N, 2)
        Unit vectors of steps 1..N.
    v_min : ndarray (NV,)
        Minimum speeds.
    """
    V = lay.vel()
    NV, N = V.shape[:2]
    h = np.broadcast_to(np.asarray(headings, dtype=float), (NV, N, 2))
    lo = np.broadcast_to(-np.asarray(v_min, dtype=float).reshape(-1)[:, None], (NV, N))
    b.add_rows(V.reshape(-1, 2), -h.reshape(-1, 2), hi=lo.reshape(-1))


def polygon_distance_cost(b: MilpBuilder, lay: Layout, target: np.ndarray, n_sides: int, weight) -> np.ndarray:
    r"""Weighted distance of the positions to a target point, as a polygon (epigraph rows).

    .. math::
        J = \sum_{i=1}^{N} w_i e_{pi}, \qquad
        c_m \cdot (x_{pi} - x_{p,f}) \le e_{pi}, \quad m = 1..N_C,

    with the normals :math:`c_m` of :func:`~uavtraj.milp.model.polygon_directions`: ``e``
    is the gauge of the regular ``N_C``-gon inscribed in the unit circle, within a factor
    :math:`\cos(\pi/N_C)` of the 2-norm in every direction (the 1-norm of 4.8.29 is off
    by up to :math:`\sqrt 2` and bends paths towards the diagonals).

    Parameters
    ----------
    target : ndarray (NV, 2)
        Target positions.
    n_sides : int
    weight : array_like (N,) or (NV, N)
        Weight of each step's distance.

    Returns
    -------
    ndarray of int (NV, N)
        The distance columns.
    """
    NV, N = lay.NV, lay.N
    C = polygon_directions(n_sides)
    target = np.asarray(target, dtype=float).reshape(NV, 2)
    e = b.add_vars((NV, N), lb=0.0, ub=np.inf, cost=np.broadcast_to(np.asarray(weight, dtype=float), (NV, N)))
    P = lay.pos()
    kk = np.repeat(np.arange(N), n_sides)
    dd = np.tile(C, (N, 1))
    vals = np.column_stack([dd, -np.ones(len(kk))])
    for p in range(NV):
        cols = np.column_stack([P[p, kk, 0], P[p, kk, 1], np.repeat(e[p], n_sides)])
        b.add_rows(cols, vals, hi=dd @ target[p])
    return e


def input_one_norm(b: MilpBuilder, lay: Layout, r) -> np.ndarray:
    r"""The 1-norm of the inputs with slack variables, :math:`\sum_i r^T v_{pi}`, :math:`\pm u_{pik} \le v_{pik}`
    (the input part of eqs. 4.8.29-4.8.31).

    Parameters
    ----------
    r : array_like (2,) or (NV, 2)
        Weights.

    Returns
    -------
    ndarray of int (NV, N, 2)
        The slack columns of inputs 0..N-1.
    """
    NV, N = lay.NV, lay.N
    r = np.broadcast_to(np.asarray(r, dtype=float), (NV, 2))
    v = b.add_vars((NV, N, 2), lb=0.0, cost=np.repeat(r[:, None, :], N, axis=1))
    cols = np.stack([lay.u, v], axis=-1).reshape(-1, 2)
    b.add_rows(cols, np.array([1.0, -1.0]), hi=0.0)
    b.add_rows(cols, np.array([-1.0, -1.0]), hi=0.0)
    return v


def one_norm_cost(b: MilpBuilder, lay: Layout, s_final: np.ndarray, q, r, p) -> tuple[np.ndarray, np.ndarray]:
    r"""The 1-norm cost with slack variables (eqs. 4.8.29-4.8.31).

    .. math::
        \hat J_p = \sum_{i=1}^{N-1} q^T w_{pi} + \sum_{i=0}^{N-1} r^T v_{pi} + p^T w_{pN},\quad
        \pm(s_{pij} - s_{pfj}) \le w_{pij},\quad \pm u_{pik} \le v_{pik}

    Parameters
    ----------
    s_final : ndarray (NV, 4)
        Target states ``s_pf`` [m, m/s].
    q, p : array_like (4,) or (NV, 4)
    r : array_like (2,) or (NV, 2)

    Returns
    -------
    w, v : ndarray of int
        Slack columns, (NV, N, 4) for steps 1..N and (NV, N, 2) for inputs 0..N-1.
    """
    NV, N = lay.NV, lay.N
    q = np.broadcast_to(np.asarray(q, dtype=float), (NV, 4))
    p = np.broadcast_to(np.asarray(p, dtype=float), (NV, 4))
    wcost = np.repeat(q[:, None, :], N, axis=1)
    wcost[:, -1] = p
    w = b.add_vars((NV, N, 4), lb=0.0, cost=wcost)
    sf = np.broadcast_to(np.asarray(s_final, dtype=float)[:, None, :], (NV, N, 4)).reshape(-1)
    cols = np.stack([lay.s[:, 1:], w], axis=-1).reshape(-1, 2)
    b.add_rows(cols, np.array([1.0, -1.0]), hi=sf)       # s - w <= sf
    b.add_rows(cols, np.array([-1.0, -1.0]), hi=-sf)     # -s - w <= -sf
    v = input_one_norm(b, lay, r)
    return w, v


def _keys(NV: int, N: int, B: int) -> np.ndarray:
    p, i, k = np.meshgrid(np.arange(NV), np.arange(1, N + 1), np.arange(B), indexing="ij")
    return np.stack([p, i, k], axis=-1).reshape(-1, 3)


def boxes(lay: Layout, rects: np.ndarray, *, soft: str | None = None, weight: float | np.ndarray = 0.0,
          half: np.ndarray | None = None) -> Disjunction:
    r"""Stay out of axis-aligned rectangles at every step (eqs. 4.3.4-4.3.7).

    Hard (4.3.5): :math:`x \le x_{min} \lor x \ge x_{max} \lor y \le y_{min} \lor y \ge y_{max}`.

    ``soft="radius"`` (4.3.7, and the default soft form): one variable ``m`` per vehicle,
    box and step moves all four walls towards the centre by ``m`` times the half-width,
    ``x \le x_{min} + h_x m`` etc., at cost ``weight * m``.  This is 4.3.7 with the box's
    half-width for ``R`` (the 10 % enlarged box of 4.11 has ``h = 1.1 R``).

    ``soft="printed"`` (4.3.6 exactly as printed): ``x \le x_{min}(1 - m_1)``, ...,
    ``-x \le -x_{max}(1 - m_2)``, four variables per group.  The softening is a multiple
    of the wall's *coordinate*, so it depends on where the origin is: for a box in the
    positive quadrant ``m_1, m_3 > 0`` make the left and bottom walls *stricter* and only
    the right and top walls can be relaxed, all the way to the axes.

    Parameters
    ----------
    lay : Layout
    rects : ndarray (B, 4) or (N, B, 4)
        ``[xmin, xmax, ymin, ymax]`` [m], the same at every step or one set per step
        1..N (moving or changing threats, 4.3).
    soft : None, "radius" or "printed"
    weight : float or ndarray (B,)
        Cost of the soft variables (``w^{rad}`` / ``w^{obs}``, eq. 4.8.32).
    half : ndarray (B, 2), optional
        Half-widths for the radius form [m]; default from the rectangles.
    """
    rects = np.asarray(rects, dtype=float)
    rects = rects.reshape(-1, 4) if rects.ndim < 3 else rects
    NV, N, B = lay.NV, lay.N, rects.shape[-2]
    P = lay.pos()                                               # (NV, N, 2)
    colx = np.broadcast_to(P[:, :, None, 0], (NV, N, B))
    coly = np.broadcast_to(P[:, :, None, 1], (NV, N, B))
    cols = np.stack([colx, colx, coly, coly], axis=-1).reshape(-1, 4, 1)
    vals = np.array([1.0, -1.0, 1.0, -1.0])[None, :, None]
    R = np.broadcast_to(rects if rects.ndim == 3 else rects[None], (N, B, 4))
    R = np.broadcast_to(R[None], (NV, N, B, 4)).reshape(-1, 4)
    rhs = R * np.array([1.0, -1.0, 1.0, -1.0])
    key = _keys(NV, N, B)
    wgt = np.broadcast_to(np.asarray(weight, dtype=float), (B,))[key[:, 2]]
    if soft is None:
        return Disjunction("box", cols, vals, rhs, key)
    if soft == "radius":
        if half is None:
            hk = np.column_stack([(R[:, 1] - R[:, 0]) / 2, (R[:, 3] - R[:, 2]) / 2])
        else:
            hk = np.asarray(half, dtype=float).reshape(B, 2)[key[:, 2]]
        m_coef = -np.stack([hk[:, 0], hk[:, 0], hk[:, 1], hk[:, 1]], axis=-1)
        return Disjunction("radius", cols, vals, rhs, key, m_slot=np.zeros(4, dtype=int), m_coef=m_coef,
                           m_cost=wgt[:, None])
    if soft == "printed":
        # x <= xmin (1 - m1)  ->  x + xmin m1 <= xmin ;  -x <= -xmax (1 - m2)  ->  -x - xmax m2 <= -xmax
        m_coef = R * np.array([1.0, -1.0, 1.0, -1.0])
        return Disjunction("box_printed", cols, vals, rhs, key, m_slot=np.arange(4), m_coef=m_coef,
                           m_cost=np.repeat(wgt[:, None], 4, axis=1))
    raise ValueError(f"soft must be None, 'radius' or 'printed', got {soft!r}")


def collisions(lay: Layout, d_col: tuple[float, float], *, soft: bool = False, weight: float = 0.0) -> Disjunction:
    r"""Keep every pair of vehicles ``d_x`` apart in x or ``d_y`` in y at every step (4.4.10, 4.4.11).

    Hard (4.4.10, with the :math:`\sum_k b_k \le 3` the printed equation omits — without
    it setting every binary to 1 satisfies the constraint and avoids nothing):

    .. math:: x_p - x_q \ge d_x \lor x_q - x_p \ge d_x \lor y_p - y_q \ge d_y \lor y_q - y_p \ge d_y

    Soft (4.4.11): ``x_p - x_q >= d_x (1 - m_1)``, ..., with ``m_1`` for the x rows and
    ``m_2`` for the y rows at cost ``weight`` each (``w^{col}``, eq. 4.8.32).

    Parameters
    ----------
    lay : Layout
    d_col : (float, float)
        Safety distances ``(d_x, d_y)`` [m].
    """
    NV, N = lay.NV, lay.N
    pp, qq = np.triu_indices(NV, k=1)
    npair = pp.size
    P = lay.pos()
    dx, dy = (float(v) for v in d_col)
    xp, xq = P[pp, :, 0], P[qq, :, 0]        # (npair, N)
    yp, yq = P[pp, :, 1], P[qq, :, 1]
    cols = np.stack([np.stack([xp, xq], -1), np.stack([xp, xq], -1),
                     np.stack([yp, yq], -1), np.stack([yp, yq], -1)], axis=2).reshape(-1, 4, 2)
    vals = np.array([[-1.0, 1.0], [1.0, -1.0], [-1.0, 1.0], [1.0, -1.0]])[None]
    rhs = np.array([-dx, -dx, -dy, -dy])[None]
    i = np.broadcast_to(np.arange(1, N + 1)[None], (npair, N))
    key = np.stack([np.broadcast_to(pp[:, None], (npair, N)), i, np.broadcast_to(qq[:, None], (npair, N))],
                   axis=-1).reshape(-1, 3)
    if not soft:
        return Disjunction("collision", cols, vals, np.broadcast_to(rhs, (cols.shape[0], 4)), key)
    G = cols.shape[0]
    return Disjunction("collision_soft", cols, vals, np.broadcast_to(rhs, (G, 4)), key,
                       m_slot=np.array([0, 0, 1, 1]), m_coef=np.broadcast_to(np.array([-dx, -dx, -dy, -dy]), (G, 4)),
                       m_cost=np.full((G, 2), float(weight)))


def point_avoidance(lay: Layout, points: np.ndarray, d: tuple[float, float], *, soft: bool = False,
                    weight: float = 0.0, vehicle: int = 0) -> Disjunction:
    """Keep vehicle ``vehicle`` ``d`` away (in x or y) from given points at each step (7.4.1, type 1).

    Parameters
    ----------
    points : ndarray (K, N, 2)
        Positions of other objects at steps 1..N [m] (another UAV's plan); NaN rows are ignored.
    d : (float, float)
        Half-sides ``(d_x, d_y)`` of the square kept free around each point [m].
    """
    pts = np.asarray(points, dtype=float).reshape(-1, lay.N, 2)
    K, N = pts.shape[0], lay.N
    P = lay.pos()[vehicle]                                       # (N, 2)
    px = np.broadcast_to(P[None, :, 0], (K, N))
    py = np.broadcast_to(P[None, :, 1], (K, N))
    cols = np.stack([px, px, py, py], axis=-1).reshape(-1, 4, 1)
    vals = np.array([-1.0, 1.0, -1.0, 1.0])[None, :, None]
    dx, dy = (float(v) for v in d)
    # x >= ox + dx  ->  -x <= -ox - dx ;  x <= ox - dx ; same in y
    rhs = np.stack([-pts[..., 0] - dx, pts[..., 0] - dx, -pts[..., 1] - dy, pts[..., 1] - dy], axis=-1).reshape(-1, 4)
    k, i = np.meshgrid(np.arange(K), np.arange(1, N + 1), indexing="ij")
    key = np.stack([np.full(K * N, vehicle), i.ravel(), k.ravel()], axis=-1)
    ok = np.all(np.isfinite(rhs), axis=1)
    cols, rhs, key = cols[ok], rhs[ok], key[ok]
    if not soft:
        return Disjunction("points", cols, vals, rhs, key)
    G = cols.shape[0]
    return Disjunction("points_soft", cols, vals, rhs, key, m_slot=np.array([0, 0, 1, 1]),
                       m_coef=np.broadcast_to(np.array([-dx, -dx, -dy, -dy]), (G, 4)),
                       m_cost=np.full((G, 2), float(weight)))


def min_speed(lay: Layout, v_min: np.ndarray, n_sides: int) -> Disjunction:
    r"""Minimum speed with binaries (eq. 4.5.14), steps 1..N.

    At least one projection :math:`\dot x \cos\tfrac{2\pi m}{N_C} + \dot y \sin\tfrac{2\pi m}{N_C} \ge v_{min}`:
    the velocity lies outside the ``N_C``-gon circumscribed about the circle of radius
    ``v_min`` (so the speed is at least ``v_min``).
    """
    C = polygon_directions(n_sides)
    V = lay.vel()
    NV, N = V.shape[:2]
    cols = np.broadcast_to(V[:, :, None, :], (NV, N, n_sides, 2)).reshape(-1, n_sides, 2)
    vals = -C[None]
    rhs = np.broadcast_to(-np.asarray(v_min, dtype=float)[:, None, None], (NV, N, n_sides)).reshape(-1, n_sides)
    p, i = np.meshgrid(np.arange(NV), np.arange(1, N + 1), indexing="ij")
    key = np.stack([p.ravel(), i.ravel(), np.zeros(NV * N, dtype=int)], axis=-1)
    return Disjunction("min_speed", cols, vals, rhs, key)


def dynamic_boxes(lay: Layout, centres: np.ndarray, ranges: np.ndarray, los: np.ndarray,
                  w1: np.ndarray, w2: np.ndarray, *, obstacle_ids: np.ndarray | None = None) -> Disjunction:
    r"""Soft boxes aligned with each vehicle's line of sight to its goal (eqs. 4.12.34-4.12.37).

    With :math:`e_p` the unit vector from the current position to the goal and
    :math:`n_p = (e_{p,y}, -e_{p,x})`, the printed rows (4.12.36) divided by
    :math:`d_p^c > 0` (which changes no solution and keeps the coefficients of order 1) are

    .. math::
        n_p\cdot(x_{pi} - x_r) \le -R_r m_1 \lor n_p\cdot(x_{pi} - x_r) \ge R_r m_1 \lor
        e_p\cdot(x_{pi} - x_r) \le -R_r m_2 \lor e_p\cdot(x_{pi} - x_r) \ge R_r m_2,

    with :math:`0 \le m_1, m_2 \le 1` *rewarded* in the cost by :math:`-w_1 m_1 - w_2 m_2`
    (4.12.37).  ``m = 1`` is the full box of half-width ``R``; ``m = 0`` no constraint.

    Parameters
    ----------
    centres : ndarray (B, 2) or (N, B, 2)
        Radar positions [m] (per step for moving radars).
    ranges : ndarray (B,) or (N, B)
        Half-widths ``R`` [m].
    los : ndarray (NV, 2)
        Unit line-of-sight vectors.
    w1, w2 : ndarray (NV,)
        Rewards of ``m_1`` (walls parallel to the line of sight) and ``m_2`` (perpendicular).
    obstacle_ids : ndarray (B,), optional
        Stored as the object index of each group (default ``0..B-1``).
    """
    NV, N = lay.NV, lay.N
    c = np.asarray(centres, dtype=float)
    c = np.broadcast_to(c.reshape(-1, 2)[None] if c.ndim < 3 else c, (N, c.shape[-2] if c.ndim > 1 else 1, 2))
    B = c.shape[1]
    R = np.broadcast_to(np.asarray(ranges, dtype=float), (N, B))
    e = np.asarray(los, dtype=float).reshape(-1, 2)
    n = np.column_stack([e[:, 1], -e[:, 0]])
    P = lay.pos()
    cols = np.broadcast_to(P[:, :, None, None, :], (NV, N, B, 4, 2)).reshape(-1, 4, 2)
    dirs = np.stack([n, -n, e, -e], axis=1)                      # (NV, 4, 2)
    vals = np.broadcast_to(dirs[:, None, None], (NV, N, B, 4, 2)).reshape(-1, 4, 2)
    proj = np.einsum("pkj,ibj->pibk", dirs, c)                   # (NV, N, B, 4)
    rhs = proj.reshape(-1, 4)
    key = _keys(NV, N, B)
    if obstacle_ids is not None:
        key[:, 2] = np.asarray(obstacle_ids)[key[:, 2]]
    Rk = np.broadcast_to(R[None], (NV, N, B)).reshape(-1)
    m_coef = np.repeat(Rk[:, None], 4, axis=1)
    pk = key[:, 0]
    m_cost = -np.column_stack([np.asarray(w1, dtype=float)[pk], np.asarray(w2, dtype=float)[pk]])
    return Disjunction("dynamic", cols, vals, rhs, key, m_slot=np.array([0, 0, 1, 1]), m_coef=m_coef, m_cost=m_cost)


def loiter_boxes(lay: Layout, rects: np.ndarray, c: float, n_points: int, *,
                 vehicle: int = 0) -> tuple[Disjunction, Disjunction]:
    r"""The loiter circle after the last step outside axis-aligned rectangles (eqs. 7.4.9-7.4.10).

    From the terminal state :math:`(x_T, y_T, \dot x_T, \dot y_T)` the UAV parks on the
    right or the left circle tangent to its velocity, of radius :math:`c|v_T|`; its points
    at the angles :math:`\theta_k = 2\pi k/N_P`, ``k = 1..N_P-1`` (the point at
    :math:`\theta = 0` is :math:`p_T`), are linear in the terminal state (7.4.5-7.4.8,
    :math:`s = 1` right, :math:`s = -1` left):

    .. math::
        x_\theta = x_T - s c\,\dot y_T(\cos\theta - 1) - s c\,\dot x_T\sin\theta, \qquad
        y_\theta = y_T + s c\,\dot x_T(\cos\theta - 1) - s c\,\dot y_T\sin\theta,

    and each must lie outside every rectangle, as in (4.4.10):
    :math:`x_\theta \le x_{min} \lor x_\theta \ge x_{max} \lor y_\theta \le y_{min} \lor y_\theta \ge y_{max}`.
    The printed :math:`v_T/F_c` is the constant ``c`` (:func:`uavtraj.coop.loiter.loiter_coefficient`),
    which keeps the rows linear.  Enforce the pair with
    :meth:`~uavtraj.milp.model.MilpBuilder.add_switched_disjunction`: its switch is the
    :math:`b^{LR}` of 7.4.9-7.4.10 (0: right, 1: left) and the binaries of a group are
    shared by both circles.

    Parameters
    ----------
    rects : ndarray (B, 4)
        ``[xmin, xmax, ymin, ymax]``, grown by the safety distance and the arc between two
        samples (:func:`uavtraj.coop.loiter.arc_margin`) by the caller.
    c : float
        Loiter coefficient [s] (radius ``c |v_T|``).
    n_points : int
        Samples :math:`N_P` on the circle.
    vehicle : int

    Returns
    -------
    (right, left) : (Disjunction, Disjunction)
        ``B (N_P - 1)`` groups each (rectangle-major), family ``"loiter"``.
    """
    rects = np.asarray(rects, dtype=float).reshape(-1, 4)
    B = rects.shape[0]
    th = 2.0 * np.pi * np.arange(1, n_points) / n_points
    cm, sn = np.cos(th) - 1.0, np.sin(th)
    z = lay.s[vehicle, -1]                                     # (x_T, y_T, vx_T, vy_T)
    G = B * th.size
    cols = np.broadcast_to(z, (G, 4, 4))
    rhs = np.column_stack([np.repeat(rects[:, 0], th.size), -np.repeat(rects[:, 1], th.size),
                           np.repeat(rects[:, 2], th.size), -np.repeat(rects[:, 3], th.size)])
    key = np.column_stack([np.full(G, vehicle), np.full(G, lay.N), np.repeat(np.arange(B), th.size)])
    out = []
    for s in (1.0, -1.0):
        ax = np.column_stack([np.ones_like(th), np.zeros_like(th), -s * c * sn, -s * c * cm])
        ay = np.column_stack([np.zeros_like(th), np.ones_like(th), s * c * cm, -s * c * sn])
        vals = np.tile(np.stack([ax, -ax, ay, -ay], axis=1), (B, 1, 1))
        out.append(Disjunction("loiter", cols, vals, rhs, key))
    return out[0], out[1]


def waypoint_visits(b: MilpBuilder, lay: Layout, waypoints: np.ndarray, capability: np.ndarray,
                    dependencies: np.ndarray | None = None, intervals: np.ndarray | None = None,
                    tol: float = 0.0) -> np.ndarray:
    r"""Waypoint visits with a capability matrix and timing dependencies (eqs. 4.7.18-4.7.21).

    ``b_{piw} = 1`` forces vehicle ``p`` to be within ``tol`` (in x and in y) of waypoint
    ``w`` at step ``i`` (4.7.18, with the per-row big-M from the bounds); each waypoint
    is visited exactly once by a capable vehicle (4.7.20: the printed :math:`K_{pi}`
    is :math:`K_{pw}`; binaries of incapable pairs are fixed at 0); and each dependency row
    :math:`\Delta_d` requires :math:`\sum_w \Delta_{dw} T_w \ge T_{D_d}` with the visit time
    :math:`T_w = \sum_{i,p} i\,\Delta t\, b_{piw}` (4.7.21, in seconds).

    Parameters
    ----------
    waypoints : ndarray (W, 2)
        [m].
    capability : ndarray (NV, W)
        ``K_pw = 1`` when vehicle ``p`` may visit waypoint ``w``.
    dependencies : ndarray (D, W), optional
        -1 for the first waypoint, +1 for the second.
    intervals : ndarray (D,), optional
        Minimum times between the visits [s].
    tol : float
        Visit tolerance [m].

    Returns
    -------
    ndarray of int (NV, N, W)
        The visit binaries.
    """
    W = np.asarray(waypoints, dtype=float).reshape(-1, 2)
    Kc = np.asarray(capability, dtype=float).reshape(lay.NV, W.shape[0])
    NV, N, nW = lay.NV, lay.N, W.shape[0]
    bv = b.add_vars((NV, N, nW), lb=0.0, ub=np.broadcast_to((Kc > 0)[:, None, :], (NV, N, nW)).astype(float),
                    integer=True)
    P = lay.pos()
    lb, ub = b.lb, b.ub
    for c in range(2):
        col = np.broadcast_to(P[:, :, None, c], (NV, N, nW))
        wc = np.broadcast_to(W[None, None, :, c], (NV, N, nW))
        Mup = np.maximum(ub[col] - wc - tol, 0.0)       # x - W <= tol + M (1 - b)  ->  x + M b <= W + tol + M
        Mdn = np.maximum(wc - lb[col] - tol, 0.0)       # W - x <= tol + M (1 - b)  -> -x + M b <= -W + tol + M
        cols = np.stack([col, bv], axis=-1).reshape(-1, 2)
        b.add_rows(cols, np.stack([np.ones(Mup.size), Mup.ravel()], -1), hi=(wc + tol + Mup).ravel())
        b.add_rows(cols, np.stack([-np.ones(Mdn.size), Mdn.ravel()], -1), hi=(-wc + tol + Mdn).ravel())
    # each waypoint exactly once (4.7.20)
    b.add_rows(np.moveaxis(bv, 2, 0).reshape(nW, -1), 1.0, lo=1.0, hi=1.0)
    if dependencies is not None and len(dependencies):
        Dm = np.asarray(dependencies, dtype=float).reshape(-1, nW)
        TD = np.asarray(intervals, dtype=float).reshape(-1)
        tstep = (np.arange(1, N + 1) * lay.dt)[None, :, None]
        for d in range(Dm.shape[0]):
            coef = np.broadcast_to(tstep * Dm[d][None, None, :], (NV, N, nW))
            b.add_rows(bv.reshape(1, -1), coef.reshape(1, -1), lo=TD[d])
    return bv
