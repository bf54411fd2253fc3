r"""Indirect method: the heading law of the adjoint-control transformation and shooting on it.

With the cost rate :math:`q_1 + F(x)` and :math:`F = \sum_k s_k/d_k^4` (eq. 3.5.34 with
:math:`q_2 = 0`, :math:`q_3 = 1`, flat ground), constant speed :math:`v` and free final
time, :math:`H_\psi = 0` and :math:`H \equiv 0` express the costates through the heading
(eqs. 3.5.45-3.5.48: :math:`\lambda = -(q_1+F)(\cos\psi, \sin\psi)/v`), and the costate
equation (3.2.13) becomes a law for the heading alone,

.. math::

    \frac{d\psi}{ds} = \frac{\nabla F\cdot n}{q_1 + F},\qquad n = (-\sin\psi, \cos\psi),

per unit arc length :math:`s = vt`.  For one radar this is eq. 3.5.58 (and 3.5.59 for
:math:`q_1 = 0`); for several radars it is its sum form.  (It is the geodesic equation of
the conformal metric :math:`(q_1+F)|dx|`: the curvature equals the normal derivative of
:math:`\log(q_1+F)`.)  The optimal control problem is thus reduced to a search for the
initial heading (thesis 3.5): :func:`shoot` finds :math:`\psi_0` and the length
:math:`l` that hit the goal, by Newton's method on a CasADi/CVODES integration with
exact sensitivities.

Examples
--------
>>> ext = integrate_extremal((1.0, 0.0), 0.0, 10.0, [(0.0, 0.0)])   # radially away from a radar: a ray
>>> bool(np.abs(ext.points[-1] - (11.0, 0.0)).max() < 1e-9)
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Sequence

import casadi as ca
import numpy as np

from ..errors import ScenarioError, SolverError
from ..exposure import threat_positions
from ..scenario import NUMBER_LIMIT, _count, _finite_array, _finite_number

__all__ = ["heading_rate", "Extremal", "ShootingSolution", "integrate_extremal", "shoot", "shoot_multiple",
           "single_radar_shooting"]

_TOL = 1e-12  # CVODES relative and absolute tolerance


def _radars(radars: Any, strengths: Any) -> tuple[np.ndarray, np.ndarray]:
    pos, s = threat_positions(radars, strengths, name="radars")
    if pos.shape[1] != 2:
        raise ScenarioError("the flat-ground heading law needs 2D radar positions (x, y) [km]", "radars")
    keep = s > 0  # a radar of zero strength costs nothing: drop it
    return pos[keep], s[keep]


def heading_rate(points: Any, psi: Any, radars: Any, strengths: Any = None, q1: float = 0.0) -> np.ndarray:
    r"""Curvature :math:`d\psi/ds` of an extremal [rad/km] (eq. 3.5.58, summed over radars).

    Parameters
    ----------
    points : array_like (..., 2)
        Positions [km].
    psi : array_like (...)
        Headings [rad].
    radars, strengths
        Radar positions [km] and strengths (see :func:`uavtraj.exposure.threat_positions`).
    q1 : float
        Time weight of eq. 3.5.34 (per unit speed).

    Returns
    -------
    ndarray (...)
        Multiply by the speed ``v`` for :math:`\dot\psi` [rad per time unit].

    >>> float(heading_rate([1.0, 0.0], np.pi / 2, [(0.0, 0.0)]))   # eq. 3.6.66: 4 sin(alpha)/R
    4.0
    """
    p = _finite_array(points, "points", dims=(2,), unit=" [km]")
    ps = _finite_array(psi, "psi", unit=" [rad]")
    q1 = _finite_number(q1, "q1", low=0.0)
    pos, s = _radars(radars, strengths)
    r = p[..., None, :] - pos  # (..., M, 2)
    d2 = np.sum(r * r, axis=-1)
    F = np.sum(s / d2**2, axis=-1)
    # grad F . n with n = (-sin, cos):  -4 s (r . n) / d^6
    rn = -r[..., 0] * np.sin(ps)[..., None] + r[..., 1] * np.cos(ps)[..., None]
    gn = np.sum(-4.0 * s * rn / d2**3, axis=-1)
    return gn / (q1 + F)


class OdeSpec:
    r"""A heading-law ODE for shooting: state ``z = (x, y, psi, J)``, parameters ``p = [T, ...]``.

    ``rhs`` is the right-hand side over the normalised time :math:`\tau \in [0, 1]`
    (already multiplied by the duration ``T = p[0]``: arc length or time).  CVODES
    integrators and the shooting residuals built from it are cached on the instance.
    """

    def __init__(self, name: str, z: ca.SX, p: ca.SX, rhs: ca.SX):
        self.name, self.z, self.p, self.rhs = name, z, p, rhs
        self.np = int(p.numel())
        self._cache: dict[tuple, ca.Function] = {}

    def integrator(self, tau: float, n_out: int) -> ca.Function:
        """CVODES over ``[0, tau]``, output at ``n_out - 1`` equally spaced times after 0."""
        key = ("int", float(tau), int(n_out))
        if key not in self._cache:
            grid = np.linspace(0.0, tau, n_out)
            self._cache[key] = ca.integrator(f"{self.name}_int", "cvodes", {"x": self.z, "p": self.p, "ode": self.rhs},
                                             0.0, grid[1:], {"reltol": _TOL, "abstol": _TOL, "max_num_steps": 50000,
                                                             "disable_internal_warnings": True})
        return self._cache[key]

    def miss_function(self) -> ca.Function:
        """``(u = (psi0, T), a, b, q) -> (end - b, d/du, J)``: single shooting."""
        key = ("miss",)
        if key not in self._cache:
            I = self.integrator(1.0, 2)
            u, a, b = ca.MX.sym("u", 2), ca.MX.sym("a", 2), ca.MX.sym("b", 2)
            q = ca.MX.sym("q", self.np - 1)
            out = I(x0=ca.vertcat(a, u[0], 0), p=ca.vertcat(u[1], q))["xf"]
            miss = out[0:2] - b
            self._cache[key] = ca.Function("miss", [u, a, b, q], [miss, ca.jacobian(miss, u), out[3]])
        return self._cache[key]

    def ms_function(self, K: int) -> ca.Function:
        """Multiple-shooting residual over K arcs: unknowns ``(psi0, T, (x, y, psi) at K - 1 nodes)``."""
        key = ("ms", int(K))
        if key not in self._cache:
            I = self.integrator(1.0 / K, 2).map(K)
            u = ca.MX.sym("u", 3 * K - 1)
            a, b = ca.MX.sym("a", 2), ca.MX.sym("b", 2)
            q = ca.MX.sym("q", self.np - 1)
            nodes = [ca.vertcat(a, u[0])] + [u[2 + 3 * (k - 1):2 + 3 * k] for k in range(1, K)]
            Z0 = ca.horzcat(*[ca.vertcat(zk, 0) for zk in nodes])
            out = I(x0=Z0, p=ca.repmat(ca.vertcat(u[1], q), 1, K))["xf"]  # (4, K)
            R = ca.vertcat(*([out[0:3, k] - nodes[k + 1] for k in range(K - 1)] + [out[0:2, K - 1] - b]))
            self._cache[key] = ca.Function("ms", [u, a, b, q], [R, ca.jacobian(R, u), ca.sum2(out[3, :])])
        return self._cache[key]


@lru_cache(maxsize=16)
def radar_ode(m: int) -> OdeSpec:
    """The heading law among ``m`` radars in arc length: ``p = [l, radar x (m), radar y (m), strengths (m), q1]``."""
    z = ca.SX.sym("z", 4)
    p = ca.SX.sym("p", 3 * m + 2)
    L = p[0]
    px, py, s, q1 = p[1:1 + m], p[1 + m:1 + 2 * m], p[1 + 2 * m:1 + 3 * m], p[1 + 3 * m]
    x, y, psi = z[0], z[1], z[2]
    F = 0
    gn = 0
    for k in range(m):
        rx, ry = x - px[k], y - py[k]
        d2 = rx * rx + ry * ry
        F += s[k] / (d2 * d2)
        gn += -4.0 * s[k] * (-rx * ca.sin(psi) + ry * ca.cos(psi)) / (d2 * d2 * d2)
    return OdeSpec(f"radars{m}", z, p, L * ca.vertcat(ca.cos(psi), ca.sin(psi), gn / (q1 + F), F))


def _start(v: Any, name: str) -> np.ndarray:
    p = _finite_array(v, name, dims=(2,), unit=" [km]")
    if p.shape != (2,):
        raise ScenarioError(f"must be a finite (x, y) point [km], got shape {p.shape}", name)
    return p


def _length(v: Any) -> float:
    return _finite_number(v, "length", low=1.0 / NUMBER_LIMIT, unit=" [km]")


def _shooting_args(start: Any, goal: Any, q1: Any, speed: Any, tol: Any, max_iter: Any, n_out: Any
                   ) -> tuple[np.ndarray, np.ndarray, float, float, float, int, int]:
    """The checked common arguments of :func:`shoot` and :func:`shoot_multiple`."""
    return (_start(start, "start"), _start(goal, "goal"), _finite_number(q1, "q1", low=0.0),
            _finite_number(speed, "speed", low=1.0 / NUMBER_LIMIT, unit=" [km per time unit]"),
            _finite_number(tol, "tol", low=0.0, strict=True, unit=" [km]"), _count(max_iter, "max_iter", high=10_000),
            _count(n_out, "n_out", low=2, high=1_000_000))


def _params(pos: np.ndarray, s: np.ndarray, q1: float) -> np.ndarray:
    return np.r_[pos[:, 0], pos[:, 1], s, q1]


@dataclass(frozen=True)
class Extremal:
    """A solution of the heading law from a given start and initial heading.

    Attributes
    ----------
    s : ndarray (n,)
        Arc length [km] at the output points.
    points : ndarray (n, 2)
        Positions [km].
    psi : ndarray (n,)
        Headings [rad].
    exposure : ndarray (n,)
        Accumulated :math:`\\int F ds` at unit speed [km^-3] (divide by ``v``).
    """

    s: np.ndarray
    points: np.ndarray
    psi: np.ndarray
    exposure: np.ndarray


def integrate_extremal(start: Sequence[float], psi0: float, length: float, radars: Any, strengths: Any = None,
                       *, q1: float = 0.0, n_out: int = 201) -> Extremal:
    """Integrate the heading law from ``start`` with heading ``psi0`` over arc length ``length``.

    Parameters
    ----------
    start : (2,) [km]
    psi0 : float
        Initial heading [rad] from the x-axis.
    length : float
        Arc length [km], > 0.
    radars, strengths, q1
        As :func:`heading_rate`.
    n_out : int
        Number of output points, equally spaced in arc length (including both ends).

    Returns
    -------
    Extremal
    """
    pos, s = _radars(radars, strengths)
    length = _length(length)
    a = _start(start, "start")
    psi0 = _finite_number(psi0, "psi0", unit=" [rad]")
    q1 = _finite_number(q1, "q1", low=0.0)
    n_out = _count(n_out, "n_out", low=2, high=1_000_000)
    return integrate_ode(radar_ode(len(pos)), a, psi0, length, _params(pos, s, q1), n_out)


def integrate_ode(ode: OdeSpec, start: np.ndarray, psi0: float, duration: float, q: np.ndarray, n_out: int
                  ) -> Extremal:
    """Integrate ``ode`` from ``(start, psi0)`` over ``duration`` with parameters ``q`` (without ``T``)."""
    res = ode.integrator(1.0, int(n_out))(x0=np.r_[start, psi0, 0.0], p=np.r_[duration, q])
    Z = np.c_[np.r_[start, psi0, 0.0], np.array(res["xf"])]  # (4, n_out)
    return Extremal(np.linspace(0.0, duration, n_out), Z[:2].T.copy(), Z[2].copy(), Z[3].copy())


@dataclass(frozen=True)
class ShootingSolution:
    """Result of :func:`shoot`.

    Attributes
    ----------
    psi0 : float
        Initial heading [rad].
    length : float
        Path length [km].
    cost : float
        :math:`(q_1 l + \\int F ds)/v` [time units x km^-4 ... as the exposure].
    exposure : float
        :math:`\\int F ds / v` alone.
    miss : float
        Distance of the end of the extremal from the goal [km].
    iterations : int
        Newton iterations.
    converged : bool
        ``miss`` below ``tol``.
    extremal : Extremal
        The path, ``n_out`` points.
    """

    psi0: float
    length: float
    cost: float
    exposure: float
    miss: float
    iterations: int
    converged: bool
    extremal: Extremal


def _newton(f: ca.Function, args: tuple, u: np.ndarray, tol: float, max_iter: int
            ) -> tuple[np.ndarray, np.ndarray, float, int]:
    """Damped Newton on ``R(u) = f(u, *args)[0]`` (Jacobian ``[1]``, exposure ``[2]``); ``u[1]`` (the
    length) stays positive, and a failed integration (a path into a radar) counts as an infinite residual."""
    nu = len(u)

    def ev(u: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        try:
            R, J, e = f(u, *args)
        except RuntimeError:
            return np.full(nu, np.inf), np.full((nu, nu), np.nan), np.inf
        return np.array(R).ravel(), np.array(J), float(e)

    R, J, e = ev(u)
    it = 0
    while it < max_iter and np.max(np.abs(R)) > tol and np.all(np.isfinite(R)):
        it += 1
        try:
            du = np.linalg.solve(J, -R)
        except np.linalg.LinAlgError:
            break
        step, ok = 1.0, False
        for _ in range(30):
            un = u + step * du
            if un[1] > 0:
                Rn, Jn, en = ev(un)
                if np.all(np.isfinite(Rn)) and np.linalg.norm(Rn) < (1 - 1e-4 * step) * np.linalg.norm(R):
                    ok = True
                    break
            step *= 0.5
        if not ok:
            break
        u, R, J, e = un, Rn, Jn, en
    return u, R, e, it


def shoot(start: Sequence[float], goal: Sequence[float], radars: Any, strengths: Any = None, *, psi0: float,
          length: float, q1: float = 0.0, speed: float = 1.0, tol: float = 1e-10, max_iter: int = 50,
          n_out: int = 201) -> ShootingSolution:
    r"""Find the initial heading and length whose extremal ends at ``goal`` (indirect shooting).

    Newton's method with a backtracking line search on the 2-vector miss distance,
    Jacobian from CVODES forward sensitivities.  Extremals of this problem are unstable
    (a slightly wrong heading makes the path spiral into a radar), so give a good
    initial guess, e.g. from the direct transcription (:mod:`uavtraj.ocp.two_radar`).

    Parameters
    ----------
    start, goal : (2,) [km]
    radars, strengths, q1
        As :func:`heading_rate`.
    psi0, length : float
        Initial guess [rad], [km].
    speed : float
        Constant speed [km per time unit] (scales the cost only).
    tol : float
        Miss distance accepted [km].

    Returns
    -------
    ShootingSolution
        ``converged`` says whether ``tol`` was met; never raises on non-convergence.
    """
    pos, s = _radars(radars, strengths)
    a, b, q1, speed, tol, max_iter, n_out = _shooting_args(start, goal, q1, speed, tol, max_iter, n_out)
    psi0 = _finite_number(psi0, "psi0", unit=" [rad]")
    length = _length(length)
    q = _params(pos, s, q1)
    f = radar_ode(len(pos)).miss_function()
    u, m, e, it = _newton(f, (a, b, q), np.array([psi0, length], dtype=float), tol, max_iter)
    miss = float(np.max(np.abs(m)))
    ext = integrate_extremal(a, u[0], u[1], pos, s, q1=q1, n_out=n_out) if np.isfinite(miss) else None
    expo = e / speed
    return ShootingSolution(float(u[0]), float(u[1]), (q1 * u[1] + e) / speed, expo, miss, it,
                            bool(miss <= tol), ext)


def single_radar_shooting(r0: float, rf: float, theta_f: float, *, strength: float = 1.0, speed: float = 1.0,
                          n_scan: int = 32, n_out: int = 401) -> ShootingSolution:
    r"""Single radar at the origin: find the initial heading by shooting on the heading law (3.5.59).

    The path starts at :math:`A = (R_0, 0)`; a scan over :math:`\psi_0` in
    :math:`(0, \pi)` of the miss distance, followed by Newton on
    :math:`(\psi_0, l)` (:func:`shoot`), finds the extremal through
    :math:`B = R_f(\cos\theta_f, \sin\theta_f)`.  It must agree with the closed form
    (:func:`uavtraj.ocp.single_radar.single_radar_path`): :math:`\psi_0 = C_1`.

    Parameters
    ----------
    r0, rf, theta_f, strength, speed
        As :func:`~uavtraj.ocp.single_radar.single_radar_path`.
    n_scan : int
        Initial headings tried before Newton.
    """
    from .single_radar import single_radar_path

    ref = single_radar_path(r0, rf, theta_f, strength=strength, speed=speed)  # validates; raises for >= pi/3
    r0, rf, theta_f = ref.r0, ref.rf, ref.theta_f
    n_scan = _count(n_scan, "n_scan", low=2, high=100_000)
    n_out = _count(n_out, "n_out", low=2, high=1_000_000)
    a = ref.start
    b = ref.goal
    radar = [(0.0, 0.0)]
    if ref.radial:
        return shoot(a, b, radar, [strength], psi0=0.0 if rf >= r0 else math.pi, length=abs(rf - r0),
                     speed=speed, n_out=n_out)
    # scan the initial heading: integrate (scipy, with events) until the path crosses the ray
    # theta = theta_f (residual R - R_f), falls towards the radar (-inf) or escapes (+inf), and
    # bracket the sign change of the residual
    psis = np.linspace(0.0, math.pi, n_scan)
    psis[0], psis[-1] = 1e-9, math.pi - 1e-9
    res = [_ray_residual(p, r0, rf, theta_f) for p in psis]
    guess = None
    for k in range(len(psis) - 1):
        lo, hi = (psis[k], res[k]), (psis[k + 1], res[k + 1])
        if lo[1][0] * hi[1][0] > 0:  # same sign (a pair of equal infinities included)
            continue
        for _ in range(60):  # bisect until both ends of the bracket have a finite residual
            if np.isfinite(lo[1][0]) and np.isfinite(hi[1][0]):
                break
            mid = 0.5 * (lo[0] + hi[0])
            rm = _ray_residual(mid, r0, rf, theta_f)
            if rm[0] == 0:
                lo = hi = (mid, rm)
                break
            if rm[0] * lo[1][0] > 0:
                lo = (mid, rm)
            else:
                hi = (mid, rm)
        (p0, (f0, l0)), (p1, (f1, l1)) = lo, hi
        if np.isfinite(f0) and np.isfinite(f1):
            w = 0.5 if f1 == f0 else f0 / (f0 - f1)
            guess = (p0 + w * (p1 - p0), l0 + w * (l1 - l0))
            break
    if guess is None:
        raise SolverError(f"no initial heading among {n_scan} tried brackets the goal; increase n_scan "
                          f"(theta_f = {theta_f} is close to pi/3?)")
    return shoot(a, b, radar, [strength], psi0=float(guess[0]), length=float(guess[1]), speed=speed, n_out=n_out)


def _ray_residual(psi0: float, r0: float, rf: float, theta_f: float) -> tuple[float, float]:
    """(R - R_f, arc length) where the extremal from (r0, 0) with heading psi0 crosses theta = theta_f.

    ``(-inf, nan)`` if it falls towards the radar first, ``(+inf, nan)`` if it escapes.
    """
    from scipy.integrate import solve_ivp

    big = 1e3 * max(r0, rf)

    def rhs(_s: float, z: np.ndarray) -> list[float]:
        return [math.cos(z[2]), math.sin(z[2]), float(heading_rate(z[:2], z[2], [(0.0, 0.0)]))]

    def cross(_s: float, z: np.ndarray) -> float:
        return math.atan2(z[1], z[0]) - theta_f

    def fall(_s: float, z: np.ndarray) -> float:
        return math.hypot(z[0], z[1]) - 0.05 * min(r0, rf)

    def escape(_s: float, z: np.ndarray) -> float:
        return math.hypot(z[0], z[1]) - big

    cross.terminal = fall.terminal = escape.terminal = True
    cross.direction = 1.0
    sol = solve_ivp(rhs, (0.0, 4.0 * big), [r0, 0.0, psi0], method="DOP853", rtol=1e-9, atol=1e-12,
                    events=[cross, fall, escape])
    if len(sol.t_events[0]):
        z = sol.y_events[0][0]
        return math.hypot(z[0], z[1]) - rf, float(sol.t_events[0][0])
    if len(sol.t_events[1]):
        return -math.inf, math.nan
    return math.inf, math.nan


def shoot_multiple(start: Sequence[float], goal: Sequence[float], radars: Any, strengths: Any = None, *,
                   guess: Any, psi_guess: Any, length: float, q1: float = 0.0, speed: float = 1.0, arcs: int = 8,
                   tol: float = 1e-10, max_iter: int = 50, n_out: int = 201) -> ShootingSolution:
    r"""Solve the boundary-value problem of the heading law by multiple shooting.

    The extremals are violently unstable (on the two-radar paths of table 3.2 a heading
    error of 1e-4 rad at A moves the end by kilometres), so single shooting needs an
    impractically accurate guess.  Splitting the path into ``arcs`` pieces, with the
    state :math:`(x, y, \psi)` at the interior nodes as extra unknowns, keeps each
    integration short and Newton's method well conditioned.

    Parameters
    ----------
    start, goal, radars, strengths, q1, speed
        As :func:`shoot`.
    guess : (N+1, 2)
        Positions at equal arc-length spacing (e.g. a direct solution's vertices) [km].
    psi_guess : (N,) or (N+1,)
        Headings along ``guess`` [rad] (unwrapped internally).
    length : float
        Length guess [km].
    arcs : int
        Number of shooting arcs.
    n_out : int
        Points of the returned extremal (equally spaced in arc length).

    Returns
    -------
    ShootingSolution
        ``psi0`` and ``length`` of the extremal; ``miss`` is the largest continuity or
        terminal residual [km, rad].
    """
    pos, s = _radars(radars, strengths)
    a, b, q1, speed, tol, max_iter, n_out = _shooting_args(start, goal, q1, speed, tol, max_iter, n_out)
    q = _params(pos, s, q1)
    G = _finite_array(guess, "guess", dims=(2,), unit=" [km]")
    if G.ndim != 2 or len(G) < 2:
        raise ScenarioError(f"must have shape (N + 1 >= 2, 2) [km], got {G.shape}", "guess")
    ps = _finite_array(psi_guess, "psi_guess", unit=" [rad]").ravel()
    if len(ps) not in (len(G), len(G) - 1) or len(ps) < 2:
        raise ScenarioError(f"must hold {len(G) - 1} or {len(G)} headings, got {len(ps)}", "psi_guess")
    length = _length(length)
    K = _count(arcs, "arcs", low=1, high=10_000)
    u, R, e, it, ext = ms_solve(radar_ode(len(pos)), a, b, q, guess=G, psi_guess=ps, duration=length, arcs=K,
                                tol=tol, max_iter=max_iter, n_out=n_out)
    miss = float(np.max(np.abs(R)))
    return ShootingSolution(float(u[0]), float(u[1]), (q1 * u[1] + e) / speed, e / speed, miss, it,
                            bool(miss <= tol), ext)


def ms_solve(ode: OdeSpec, a: np.ndarray, b: np.ndarray, q: np.ndarray, *, guess: np.ndarray, psi_guess: np.ndarray,
             duration: float, arcs: int, tol: float, max_iter: int, n_out: int
             ) -> tuple[np.ndarray, np.ndarray, float, int, Extremal | None]:
    """Multiple shooting for any :class:`OdeSpec`: ``(u, residual, J, iterations, extremal)``."""
    G = np.asarray(guess, dtype=float)
    ps = np.unwrap(np.asarray(psi_guess, dtype=float))
    tg = np.linspace(0.0, 1.0, len(G))
    tp = np.linspace(0.0, 1.0, len(ps)) if len(ps) == len(G) else (tg[:-1] + tg[1:]) / 2
    K = int(arcs)
    tk = np.arange(1, K) / K
    nodes = np.c_[np.interp(tk, tg, G[:, 0]), np.interp(tk, tg, G[:, 1]), np.interp(tk, tp, ps)]
    psi0 = float(ps[0] - (ps[1] - ps[0]) / 2) if len(ps) != len(G) else float(ps[0])
    u, R, e, it = _newton(ode.ms_function(K), (a, b, q), np.r_[psi0, duration, nodes.ravel()], tol, max_iter)
    ext = _ms_extremal(ode, u, a, q, K, n_out) if np.all(np.isfinite(R)) else None
    return u, R, e, it, ext


def _ms_extremal(ode: OdeSpec, u: np.ndarray, a: np.ndarray, q: np.ndarray, K: int, n_out: int) -> Extremal:
    """Points of a multiple-shooting solution, ``n_out`` equally spaced in ``tau``."""
    per = (n_out - 1) // K
    if per * K != n_out - 1:
        raise ScenarioError(f"n_out - 1 = {n_out - 1} must be a multiple of arcs = {K}", "n_out")
    I = ode.integrator(1.0 / K, per + 1)
    p = np.r_[u[1], q]
    nodes = [np.r_[a, u[0]]] + [u[2 + 3 * (k - 1):2 + 3 * k] for k in range(1, K)]
    cols = [np.r_[nodes[0], 0.0][:, None]]
    acc = 0.0
    for k in range(K):
        z0 = np.r_[nodes[k], 0.0]
        Z = np.array(I(x0=z0, p=p)["xf"])
        Z[3] += acc
        acc = float(Z[3, -1])
        cols.append(Z)
    Z = np.hstack(cols)
    return Extremal(np.linspace(0.0, u[1], n_out), Z[:2].T.copy(), Z[2].copy(), Z[3].copy())
