r"""Terrain following (thesis 3.4-3.5.1): minimum time and altitude over a terrain of Gaussian hills.

The vehicle flies at constant speed :math:`v` in the local tangent plane of the surface
:math:`h = G(x, y) = g(x, y) + h_c` (terrain plus clearance, eq. 3.4.27); with heading
:math:`\psi` measured in that plane from the :math:`x_l`-axis the inertial velocity is
(eq. 3.4.32)

.. math::

    \dot x = \frac{v\cos\psi}{C_1} - \frac{G_xG_y v\sin\psi}{C_1C_2},\qquad
    \dot y = \frac{C_1 v\sin\psi}{C_2},\qquad
    C_1 = \sqrt{1+G_x^2},\ C_2 = \sqrt{1+G_x^2+G_y^2}.

Case 1 of the thesis (:math:`q_3 = 0`, no radars) minimises
:math:`J = \int_0^{t_f}(q_1 + q_2 G)\,dt` (eq. 3.5.34).  The heading law is derived here
from the printed Hamiltonian (3.5.40) by CasADi's automatic differentiation rather than
from the printed simplification (3.5.54-3.5.57, whose equation is incomplete in the
text): :math:`H_\psi = 0` and :math:`H = 0` give the costates as functions of
:math:`(x, y, \psi)` (the thesis' 3.5.47-3.5.48, checked in the tests), and equating
their total time derivative with the costate equation (3.2.13) gives

.. math:: \dot\psi = -\frac{\lambda_\psi\cdot\big(H_x + \lambda_x f\big)}{|\lambda_\psi|^2}

(the projection of the two scalar equations 3.5.50 = 3.5.51 onto
:math:`\lambda_\psi`, which never divides by :math:`\sin\psi`).  Trajectories follow by
shooting on the initial heading (:func:`solve_terrain_shooting`) and are cross-checked by
a direct transcription of the same cost (:func:`solve_terrain_direct`): a polyline over
the ground whose segments' cost :math:`\int (q_1+q_2G)\,ds_{3D}/v` is integrated by
4-point Gauss-Legendre quadrature.

Examples
--------
>>> t = GaussianTerrain(((0.0, 0.0, 1.0, 1.0),))
>>> float(t.height(0.0, 0.0)), round(float(t.height(1.0, 0.0)), 6)
(1.0, 0.606531)
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, Sequence

import casadi as ca
import numpy as np

from ..errors import ScenarioError
from ..scenario import NUMBER_LIMIT, _count, _finite_array, _finite_number
from .direct import IPOPT_QUIET, _point, _polyline, resample, shooting_variables
from .shooting import Extremal, OdeSpec, ms_solve

__all__ = ["GaussianTerrain", "TerrainProblem", "TerrainSolution", "terrain_ode", "heading_rate_terrain",
           "costates", "solve_terrain_direct", "solve_terrain_shooting", "DEMO_TERRAIN", "local_heading",
           "heading_rate_printed", "track_distance"]


@dataclass(frozen=True)
class GaussianTerrain:
    """Terrain :math:`g(x, y) = b + \\sum_i H_i \\exp(-((x-x_i)^2+(y-y_i)^2)/(2\\sigma_i^2))`.

    Attributes
    ----------
    hills : tuple of (x, y, height, width)
        Centre [km], height [km] and standard deviation ``sigma`` [km] of each hill.
    base : float
        Ground level [km].
    """

    hills: tuple[tuple[float, float, float, float], ...]
    base: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.hills, (list, tuple)):
            raise ScenarioError(f"must be a list of (x, y, height, width), got {type(self.hills).__name__}", "hills")
        hills = []
        for i, hl in enumerate(self.hills):
            if not isinstance(hl, (list, tuple, np.ndarray)) or len(hl) != 4:
                raise ScenarioError("must be four finite numbers (x, y, height, width)", f"hills[{i}]")
            x, y, h = (_finite_number(v, f"hills[{i}]", unit=" [km]") for v in hl[:3])
            w = _finite_number(hl[3], f"hills[{i}]", low=1.0 / NUMBER_LIMIT, unit=" [km]")
            hills.append((x, y, h, w))
        object.__setattr__(self, "hills", tuple(hills))
        object.__setattr__(self, "base", _finite_number(self.base, "base", unit=" [km]"))

    @property
    def params(self) -> np.ndarray:
        """Flat parameter vector ``[x_i, y_i, H_i, sigma_i]*`` (for the CasADi functions)."""
        return np.array(self.hills, dtype=float).ravel()

    def height(self, x: Any, y: Any) -> np.ndarray:
        """:math:`g(x, y)` [km]."""
        return _g(np.asarray(x, dtype=float), np.asarray(y, dtype=float), self.params, self.base, np)

    def gradient(self, x: Any, y: Any) -> tuple[np.ndarray, np.ndarray]:
        """:math:`(g_x, g_y)` [km/km]."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        gx = np.zeros(np.broadcast(x, y).shape)
        gy = np.zeros_like(gx)
        for (xi, yi, hi, si) in self.hills:
            e = hi * np.exp(-((x - xi) ** 2 + (y - yi) ** 2) / (2 * si * si))
            gx -= e * (x - xi) / (si * si)
            gy -= e * (y - yi) / (si * si)
        return gx, gy


def _g(x: Any, y: Any, par: Any, base: float, lib: Any) -> Any:
    out = base
    nh = (len(par) if lib is np else par.numel()) // 4
    for i in range(nh):
        xi, yi, hi, si = par[4 * i], par[4 * i + 1], par[4 * i + 2], par[4 * i + 3]
        out = out + hi * lib.exp(-((x - xi) ** 2 + (y - yi) ** 2) / (2 * si * si))
    return out


#: The terrain of the book's example: three hills between (0, 0) and (20, 4).
DEMO_TERRAIN = GaussianTerrain(((6.0, 1.0, 0.9, 2.0), (12.0, 4.5, 1.2, 2.5), (14.0, -1.5, 0.7, 1.8)))


@dataclass(frozen=True)
class TerrainProblem:
    """Case 1 of thesis 3.5.1: ``J = int (q1 + q2 G) dt`` over ``G = g + h_c``.

    Attributes
    ----------
    terrain : GaussianTerrain
    clearance : float
        :math:`h_c` [km] (eq. 3.4.27).
    q1, q2 : float
        Weights of flight time and altitude (eq. 3.5.34); ``q1 + q2 G > 0`` is needed.
    speed : float
        :math:`v` [km per time unit].
    """

    terrain: GaussianTerrain
    clearance: float = 0.1
    q1: float = 1.0
    q2: float = 1.0
    speed: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.terrain, GaussianTerrain):
            raise ScenarioError(f"must be a GaussianTerrain, got {type(self.terrain).__name__}", "terrain")
        object.__setattr__(self, "q1", _finite_number(self.q1, "q1", low=0.0))
        object.__setattr__(self, "q2", _finite_number(self.q2, "q2", low=0.0))
        if self.q1 == 0 and self.q2 == 0:
            raise ScenarioError("q1 and q2 are both 0: every path costs nothing", "q1")
        object.__setattr__(self, "speed", _finite_number(self.speed, "speed", low=1.0 / NUMBER_LIMIT,
                                                         unit=" [km per time unit]"))
        object.__setattr__(self, "clearance", _finite_number(self.clearance, "clearance", unit=" [km]"))

    def params(self) -> np.ndarray:
        """``[hills..., base + h_c, q1, q2, v]`` for :func:`terrain_ode`."""
        return np.r_[self.terrain.params, self.terrain.base + self.clearance, self.q1, self.q2, self.speed]


def _surface(nh: int) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX, dict[str, ca.SX]]:
    """Symbols x, y, psi, parameters q and the expressions of the surface model (3.4.27-3.4.32)."""
    x, y, psi = ca.SX.sym("x"), ca.SX.sym("y"), ca.SX.sym("psi")
    q = ca.SX.sym("q", 4 * nh + 4)
    hills, off, q1, q2, v = q[:4 * nh], q[4 * nh], q[4 * nh + 1], q[4 * nh + 2], q[4 * nh + 3]
    G = _g(x, y, hills, 0.0, ca) + off
    Gx, Gy = ca.gradient(G, x), ca.gradient(G, y)
    C1 = ca.sqrt(1 + Gx * Gx)
    C2 = ca.sqrt(1 + Gx * Gx + Gy * Gy)
    f = v * ca.vertcat(ca.cos(psi) / C1 - Gx * Gy * ca.sin(psi) / (C1 * C2), C1 * ca.sin(psi) / C2)
    L = q1 + q2 * G
    return x, y, psi, q, {"G": G, "Gx": Gx, "Gy": Gy, "C1": C1, "C2": C2, "f": f, "L": L, "v": v}


def _law(nh: int) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX, ca.SX, ca.SX]:
    """(x, y, psi, q, lambda(x, y, psi), psi_dot) by automatic differentiation of H (3.5.40)."""
    x, y, psi, q, e = _surface(nh)
    f, L = e["f"], e["L"]
    X = ca.vertcat(x, y)
    fp = ca.jacobian(f, psi)
    det = f[0] * fp[1] - f[1] * fp[0]
    lam = ca.vertcat(-L * fp[1], L * fp[0]) / det  # lambda . f = -L (H = 0), lambda . f_psi = 0 (H_psi = 0)
    ls = ca.SX.sym("l", 2)
    Hx = ca.substitute(ca.jacobian(L + ca.dot(ls, f), X).T, ls, lam)  # dH/dX at fixed lambda, psi
    lam_X = ca.jacobian(lam, X)
    lam_p = ca.jacobian(lam, psi)
    rhs = Hx + ca.mtimes(lam_X, f)  # lambda_psi * psi_dot = -(H_x + lambda_X f)  (3.2.13)
    psidot = -ca.dot(lam_p, rhs) / ca.dot(lam_p, lam_p)
    return x, y, psi, q, lam, psidot


@lru_cache(maxsize=8)
def terrain_ode(nh: int) -> OdeSpec:
    """Shooting ODE of case 1 in time: ``p = [T, hills (4 nh), base + h_c, q1, q2, v]``."""
    x, y, psi, q, _, psidot = _law(nh)
    z = ca.SX.sym("z", 4)
    p = ca.SX.sym("p", 4 * nh + 5)
    fe = _surface_f(nh)(z[0], z[1], z[2], p[1:])
    Le = _surface_L(nh)(z[0], z[1], p[1:])
    pd = ca.substitute(psidot, ca.vertcat(x, y, psi, q), ca.vertcat(z[0], z[1], z[2], p[1:]))
    return OdeSpec(f"terrain{nh}", z, p, p[0] * ca.vertcat(fe, pd, Le))


@lru_cache(maxsize=8)
def _surface_f(nh: int) -> ca.Function:
    x, y, psi, q, e = _surface(nh)
    return ca.Function("f", [x, y, psi, q], [e["f"]])


@lru_cache(maxsize=8)
def _surface_L(nh: int) -> ca.Function:
    x, y, psi, q, e = _surface(nh)
    return ca.Function("L", [x, y, q], [e["L"]])


@lru_cache(maxsize=8)
def _law_functions(nh: int) -> tuple[ca.Function, ca.Function]:
    x, y, psi, q, lam, psidot = _law(nh)
    return (ca.Function("psidot", [x, y, psi, q], [psidot]), ca.Function("lam", [x, y, psi, q], [lam]))


def heading_rate_terrain(problem: TerrainProblem, x: float, y: float, psi: float) -> float:
    r""":math:`\dot\psi` of case 1 at ``(x, y, psi)`` [rad per time unit]."""
    x, y, psi = _xy_psi(x, y, psi)
    return float(_law_functions(len(problem.terrain.hills))[0](x, y, psi, problem.params()))


def _xy_psi(x: Any, y: Any, psi: Any) -> tuple[float, float, float]:
    return (_finite_number(x, "x", unit=" [km]"), _finite_number(y, "y", unit=" [km]"),
            _finite_number(psi, "psi", unit=" [rad]"))


def costates(problem: TerrainProblem, x: float, y: float, psi: float) -> np.ndarray:
    r""":math:`(\lambda_x, \lambda_y)` from :math:`H_\psi = 0`, :math:`H = 0` (computed; cf. eqs. 3.5.47-3.5.48)."""
    x, y, psi = _xy_psi(x, y, psi)
    return np.array(_law_functions(len(problem.terrain.hills))[1](x, y, psi, problem.params())).ravel()


def local_heading(problem: TerrainProblem, points: Any) -> np.ndarray:
    r"""Local-frame heading :math:`\psi` (3.4.26) of the ground track ``points`` (N, 2), per segment.

    The 3D tangent :math:`t = (\cos\phi, \sin\phi, G_x\cos\phi + G_y\sin\phi)/\|\cdot\|` of a
    ground direction :math:`\phi` is resolved on the local unit vectors :math:`i, j` of
    eqs. 3.4.29-3.4.30: :math:`\psi = \operatorname{atan2}(t\cdot j, t\cdot i)`.
    """
    P = _polyline(points, "points")
    d = np.diff(P, axis=0)
    mid = 0.5 * (P[1:] + P[:-1])
    gx, gy = problem.terrain.gradient(mid[:, 0], mid[:, 1])
    t = np.c_[d, gx * d[:, 0] + gy * d[:, 1]]
    t /= np.linalg.norm(t, axis=1)[:, None]
    c1 = np.sqrt(1 + gx * gx)
    c2 = np.sqrt(1 + gx * gx + gy * gy)
    i = np.c_[1 / c1, np.zeros_like(gx), gx / c1]
    j = np.c_[-gx * gy, 1 + gx * gx, gy] / (c1 * c2)[:, None]
    return np.unwrap(np.arctan2(np.sum(t * j, axis=1), np.sum(t * i, axis=1)))


@dataclass(frozen=True)
class TerrainSolution:
    """A terrain-following trajectory.

    Attributes
    ----------
    points : ndarray (n+1, 2)
        Ground track [km].
    heights : ndarray (n+1,)
        :math:`G(x, y)` along it [km].
    cost : float
        :math:`\\int (q_1 + q_2 G) dt`.
    time : float
        Flight time [time units].
    length : float
        3D length [km].
    method : str
        ``direct`` or ``shooting``.
    status : str
    iterations : int
    solve_time : float
        [s].
    psi0 : float
        Initial local-frame heading [rad].
    """

    points: np.ndarray
    heights: np.ndarray
    cost: float
    time: float
    length: float
    method: str
    status: str
    iterations: int
    solve_time: float
    psi0: float = float("nan")
    extra: dict[str, Any] = field(default_factory=dict)


_GL_X, _GL_W = np.polynomial.legendre.leggauss(4)


@lru_cache(maxsize=16)
def _direct_solver(n: int, nh: int) -> ca.Function:
    X = ca.MX.sym("X", 2, n + 1)
    phi = ca.MX.sym("phi", n)
    h = ca.MX.sym("h")
    q = ca.MX.sym("q", 4 * nh + 4)
    a, b = ca.SX.sym("a", 2), ca.SX.sym("b", 2)
    qs = ca.SX.sym("qs", 4 * nh + 4)
    hills, off, q1, q2, v = qs[:4 * nh], qs[4 * nh], qs[4 * nh + 1], qs[4 * nh + 2], qs[4 * nh + 3]
    t = ca.SX.sym("t")  # position along the segment, 0..1
    p = a + t * (b - a)
    G = _g(p[0], p[1], hills, 0.0, ca) + off
    dG = ca.jacobian(G, t)  # exact dG/dt along the segment
    rate = (q1 + q2 * G) * ca.sqrt(ca.sumsqr(b - a) + dG * dG) / v
    c = 0
    for xg, wg in zip(_GL_X, _GL_W):
        c += 0.5 * wg * ca.substitute(rate, t, 0.5 * (xg + 1.0))
    seg = ca.Function("seg", [a, b, qs], [c])
    J = ca.sum2(seg.map(n)(X[:, :-1], X[:, 1:], q))
    g = ca.vec(X[:, 1:] - X[:, :-1] - ca.repmat(h, 2, n) * ca.vertcat(ca.cos(phi).T, ca.sin(phi).T))
    opts = dict(IPOPT_QUIET)
    opts.update({"ipopt.tol": 1e-10, "ipopt.max_iter": 1000})
    return ca.nlpsol("terrain", "ipopt", {"x": ca.vertcat(ca.vec(X), phi, h), "f": J, "g": g, "p": q}, opts)


def _heights(problem: TerrainProblem, P: np.ndarray) -> np.ndarray:
    return problem.terrain.height(P[:, 0], P[:, 1]) + problem.clearance


def _path_cost(problem: TerrainProblem, P: np.ndarray) -> tuple[float, float]:
    """(cost, 3D length) of a ground polyline by 8-point Gauss-Legendre per segment."""
    xg, wg = np.polynomial.legendre.leggauss(8)
    lam = 0.5 * (xg + 1.0)
    a, b = P[:-1], P[1:]
    pts = a[:, None, :] + lam[None, :, None] * (b - a)[:, None, :]
    G = problem.terrain.height(pts[..., 0], pts[..., 1]) + problem.clearance
    gx, gy = problem.terrain.gradient(pts[..., 0], pts[..., 1])
    d = b - a
    dG = gx * d[:, None, 0] + gy * d[:, None, 1]
    ds = np.sqrt(np.sum(d * d, axis=1)[:, None] + dG * dG)
    length = float(np.sum(0.5 * wg * ds))
    cost = float(np.sum(0.5 * wg * (problem.q1 + problem.q2 * G) * ds)) / problem.speed
    return cost, length


def solve_terrain_direct(problem: TerrainProblem, start: Sequence[float], goal: Sequence[float], *, n: int = 100,
                         init: Any = None) -> TerrainSolution:
    """Direct transcription of case 1: a ground polyline of ``n`` equal segments, IPOPT.

    Parameters
    ----------
    problem : TerrainProblem
    start, goal : (2,) [km]
    n : int
        Segments.
    init : (K, 2), optional
        Initial ground track (default the straight line).
    """
    a, b = _point(start, "start"), _point(goal, "goal")
    if not np.any(b - a):
        raise ScenarioError("start and goal coincide: the optimal flight is no flight", "goal")
    n = _count(n, "n", low=2, high=100_000)
    guess = resample(np.array([a, b]) if init is None else np.r_[[a], _polyline(init, "init")[1:-1], [b]], n)
    w0, lbx, ubx = shooting_variables(guess)
    nx = 2 * (n + 1)
    solver = _direct_solver(int(n), len(problem.terrain.hills))
    t0 = time.perf_counter()
    r = solver(x0=w0, p=problem.params(), lbx=lbx, ubx=ubx, lbg=0, ubg=0)
    el = time.perf_counter() - t0
    st = solver.stats()
    P = np.array(r["x"]).ravel()[:nx].reshape(n + 1, 2)
    cost, length = _path_cost(problem, P)
    psi = local_heading(problem, P)
    return TerrainSolution(P, _heights(problem, P), cost, length / problem.speed, length, "direct",
                           "optimal" if st["return_status"] == "Solve_Succeeded" else st["return_status"],
                           int(st["iter_count"]), el, float(1.5 * psi[0] - 0.5 * psi[1]),
                           {"nlp_cost": float(r["f"]), "psi": psi})


def solve_terrain_shooting(problem: TerrainProblem, start: Sequence[float], goal: Sequence[float], *,
                           guess: TerrainSolution | None = None, arcs: int = 1, n_out: int = 201) -> TerrainSolution:
    """Case-1 trajectory from the heading law by shooting on the initial heading and the flight time.

    Newton's method on the miss distance at ``goal``, Jacobian from CVODES sensitivities.
    Over smooth terrain the extremals are benign: single shooting (``arcs = 1``) converges
    from the straight ground track.

    Parameters
    ----------
    guess : TerrainSolution, optional
        Initial guess of the track, headings and flight time (e.g. the direct solution);
        default the straight ground track flown at its own local headings.
    arcs : int
        Shooting arcs (1 = single shooting on the initial heading; more = multiple shooting).
    """
    a, b = _point(start, "start"), _point(goal, "goal")
    if not np.any(b - a):
        raise ScenarioError("start and goal coincide: the optimal flight is no flight", "goal")
    arcs = _count(arcs, "arcs", low=1, high=10_000)
    n_out = _count(n_out, "n_out", low=2, high=1_000_000)
    if guess is not None and not isinstance(guess, TerrainSolution):
        raise ScenarioError(f"must be a TerrainSolution, got {type(guess).__name__}", "guess")
    if guess is None:
        P = np.linspace(a, b, n_out)
        cost, length = _path_cost(problem, P)
        guess = TerrainSolution(P, _heights(problem, P), cost, length / problem.speed, length, "line", "guess", 0,
                                0.0, extra={"psi": local_heading(problem, P)})
    ode = terrain_ode(len(problem.terrain.hills))
    q = problem.params()
    t0 = time.perf_counter()
    u, R, e, it, ext = ms_solve(ode, a, b, q, guess=guess.points, psi_guess=guess.extra["psi"],
                                duration=guess.time, arcs=arcs, tol=1e-10, max_iter=50, n_out=n_out)
    el = time.perf_counter() - t0
    miss = float(np.max(np.abs(R)))
    if ext is None:
        return TerrainSolution(np.array([a, b]), _heights(problem, np.array([a, b])), math.inf, math.nan, math.nan,
                               "shooting", "failed", it, el)
    P = ext.points
    return TerrainSolution(P, _heights(problem, P), e, float(u[1]), float(u[1]) * problem.speed, "shooting",
                           "optimal" if miss <= 1e-8 else f"miss {miss:.2e}", it, el, float(u[0]),
                           {"miss": miss, "extremal": ext})


def heading_rate_printed(problem: TerrainProblem, x: float, y: float, psi: float) -> float:
    r"""Case-1 heading law as printed: :math:`\dot\psi = (A\cos\psi + B\sin\psi)/C` (eqs. 3.5.54-3.5.57).

    The text of eq. 3.5.54 breaks off before its final line; with
    :math:`C\dot\psi = A\cos\psi + B\sin\psi` and the printed :math:`A, B, C` it agrees
    with the law derived by automatic differentiation (:func:`heading_rate_terrain`).
    Second derivatives of :math:`G` by central differences (step 1e-6 km).
    """
    x, y, psi = _xy_psi(x, y, psi)
    t = problem.terrain
    gx, gy = (float(v) for v in t.gradient(x, y))
    e = 1e-6
    gxx = float(t.gradient(x + e, y)[0] - t.gradient(x - e, y)[0]) / (2 * e)
    gxy = float(t.gradient(x, y + e)[0] - t.gradient(x, y - e)[0]) / (2 * e)
    G = float(t.height(x, y)) + problem.clearance
    c1s, c2 = 1 + gx * gx, math.sqrt(1 + gx * gx + gy * gy)
    v, q1, q2 = problem.speed, problem.q1, problem.q2
    A = c1s * c2 * v * q2 * (c1s * gy - gx * gx * gy) - c2 * v * (q1 + q2 * G) * gy * gxx       # (3.5.55)
    B = v * (q1 + q2 * G) * (gx * gy * gy * gxx - c1s * gy * gxy) - c1s * c2 * c2 * v * q2 * gx  # (3.5.56)
    C = c1s**1.5 * c2 * c2 * (q1 + q2 * G)                                                        # (3.5.57)
    return (A * math.cos(psi) + B * math.sin(psi)) / C


def track_distance(P: Any, Q: Any) -> float:
    """Largest distance from a point of track ``P`` (N, 2) to the polyline ``Q`` (K, 2) [km]."""
    P = _polyline(P, "P", 1)
    Q = _polyline(Q, "Q")
    a, d = Q[:-1], np.diff(Q, axis=0)
    dd = np.maximum(np.sum(d * d, axis=1), 1e-300)
    t = np.clip(np.einsum("nkd,kd->nk", P[:, None, :] - a[None], d) / dd, 0.0, 1.0)
    near = a[None] + t[..., None] * d[None]
    return float(np.max(np.min(np.linalg.norm(P[:, None, :] - near, axis=-1), axis=1)))
