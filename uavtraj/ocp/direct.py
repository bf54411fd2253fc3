r"""Direct transcription of the least-exposure flight at constant speed (CasADi + IPOPT).

The continuous problem (eq. 3.5.34 with :math:`q_2 = 0`, :math:`q_3 = 1`, flat ground):
fly from A to B at constant speed :math:`v`, free final time :math:`T`, heading
:math:`\psi(t)` free, minimising

.. math:: J = q_1 T + \int_0^T \sum_k \frac{s_k}{d_k(t)^4}\,dt,

optionally with a path-length bound :math:`vT \le l_{max}`.

Transcription: multiple shooting on :math:`n` intervals of equal duration
:math:`T/n` with a piecewise-constant heading :math:`\psi_j`.  The dynamics
:math:`\dot x = v(\cos\psi, \sin\psi)` are then integrated *exactly* (each interval is a
straight segment of length :math:`h = vT/n`) and so is the cost: each interval
contributes the exact Theorem-1 integral of its segment (eq. 3.3.24), written in CasADi
symbols (:mod:`uavtraj.ocp._sx`).  The NLP

.. math:: \min_{X_0..X_n,\ \psi_0..\psi_{n-1},\ h}\ \sum_{j,k} s_k I(X_j, X_{j+1}; p_k) + q_1 n h
          \quad\text{s.t.}\quad X_{j+1} = X_j + h(\cos\psi_j, \sin\psi_j),\ X_0 = A,\ X_n = B

is solved by IPOPT with exact second derivatives.  Its optimum is the least-exposure
*polyline* with :math:`n` equal segments; it converges to the continuous optimum at
second order as :math:`n` grows (:func:`uavtraj.ocp.two_radar.mesh_refinement`), and the
reported exposure is recomputed from the vertices by :func:`uavtraj.exposure.polyline_exposure`.

IPOPT finds a *local* optimum in the passing class of its initial guess (which side of
each radar the path goes): see :func:`uavtraj.ocp.two_radar.multistart`.  With
:math:`q_1 = 0` and no length bound some classes have no minimiser at all (the cost
keeps falling as the path swings wider); there IPOPT stops at a mesh-dependent point,
and the class is diagnosed by refining the mesh
(:func:`~uavtraj.ocp.two_radar.has_minimiser`).

Two cheap verdicts are applied to every answer, whatever IPOPT says (its own status is
kept in ``ipopt_status``), with :math:`D` the diameter of the set {start, goal, radars}:

* ``degenerate`` - the path comes within :data:`DEGENERATE_CLEARANCE` :math:`\cdot D` of a
  radar (at a vertex or along a segment; the end points count), or its exposure, cost or
  length is not finite: the answer runs through (or onto) a radar and is not a minimum;
* ``unbounded`` - with :math:`q_1 = 0` and no length bound, the path is longer than
  :data:`UNBOUNDED_FACTOR` :math:`\cdot D`: the detour ran away (the class has no minimiser
  and the mesh alone stopped it).  A true minimiser stays within a few :math:`D` (one
  radar: within about :math:`6D` up to :math:`\theta_f = 59.9` deg, eq. 3.6.77).

Examples
--------
>>> sol = solve_direct((0.0, 0.0), (20.0, 0.0), [(5.0, 5.0), (15.0, -5.0)], n=60)
>>> sol.status, round(2 * sol.exposure, 4)     # thesis table 3.2, P = 10 (printed J_dis 0.0217)
('optimal', 0.0206)
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Sequence

import casadi as ca
import numpy as np

from ..errors import ScenarioError
from ..exposure import polyline_exposure, threat_positions
from ..scenario import NUMBER_LIMIT, _count, _finite_array, _finite_number
from ._sx import segment_exposure_sx

__all__ = ["DirectSolution", "solve_direct", "resample", "shooting_variables", "IPOPT_QUIET", "UNBOUNDED_FACTOR",
           "DEGENERATE_CLEARANCE"]

#: IPOPT options that silence its banner and iteration output.
IPOPT_QUIET = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes"}

_STATUS = {"Solve_Succeeded": "optimal", "Solved_To_Acceptable_Level": "acceptable",
           "Maximum_Iterations_Exceeded": "max-iter"}

#: ``unbounded``: with q1 = 0 and no length bound, a path longer than this times the diameter of
#: {start, goal, radars} is a runaway detour, not a minimum.
UNBOUNDED_FACTOR = 100.0
#: ``degenerate``: a path closer to a radar than this times the diameter of {start, goal, radars}.
DEGENERATE_CLEARANCE = 1e-9


@dataclass(frozen=True)
class DirectSolution:
    """Result of :func:`solve_direct`.

    Attributes
    ----------
    points : ndarray (n+1, 2)
        Vertices [km], equally spaced in time (and arc length).
    psi : ndarray (n,)
        Heading of each segment [rad].
    length : float
        Path length :math:`vT` [km].
    exposure : float
        Exact exposure :math:`\\int\\sum s_k/d_k^4 dt` of the polyline at speed ``speed``
        (:func:`~uavtraj.exposure.polyline_exposure`).
    cost : float
        ``q1 * T + exposure``.
    nlp_cost : float
        The NLP objective at the solution (the same integral, from the CasADi form).
    status : str
        ``optimal``, ``acceptable``, ``max-iter`` or ``failed: <IPOPT status>`` from IPOPT,
        overridden by ``degenerate`` (the path touches a radar, or a non-finite result) and
        ``unbounded`` (a runaway detour) as the module text defines them.
    iterations : int
        IPOPT iterations.
    solve_time : float
        Wall time of the IPOPT call [s].
    bound_active : bool
        Whether the length bound is active at the solution.
    length_multiplier : float
        Multiplier of the length bound (d cost / d l_max, unit speed), 0 without bound.
    ipopt_status : str
        IPOPT's own return status (empty when no NLP was solved).
    """

    points: np.ndarray
    psi: np.ndarray
    length: float
    exposure: float
    cost: float
    nlp_cost: float
    status: str
    iterations: int
    solve_time: float
    n: int
    q1: float
    max_length: float | None
    speed: float
    bound_active: bool
    length_multiplier: float
    radars: np.ndarray
    strengths: np.ndarray
    ipopt_status: str = ""

    @property
    def ok(self) -> bool:
        """An optimum (possibly to IPOPT's acceptable tolerance): not degenerate, not unbounded."""
        return self.status in ("optimal", "acceptable")

    @property
    def start(self) -> np.ndarray:
        return self.points[0]

    @property
    def goal(self) -> np.ndarray:
        return self.points[-1]


def resample(points: Any, n: int) -> np.ndarray:
    """``n + 1`` points equally spaced in arc length along the polyline ``points`` (N, 2).

    >>> resample([(0, 0), (1, 0), (1, 1)], 4)[:, 0].tolist()
    [0.0, 0.5, 1.0, 1.0, 1.0]
    """
    pts = _polyline(points, "points", 1)
    n = _count(n, "n", low=1, high=10_000_000)
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))]
    if s[-1] == 0:
        return np.repeat(pts[:1], n + 1, axis=0)
    t = np.linspace(0.0, s[-1], n + 1)
    return np.c_[np.interp(t, s, pts[:, 0]), np.interp(t, s, pts[:, 1])]


@lru_cache(maxsize=64)
def _solver(n: int, m: int, tol: float, max_iter: int, guard: float) -> ca.Function:
    """The IPOPT solver for ``n`` segments and ``m`` radars; parameters are passed at call time.

    Parameters p = [radar xy (2m), strengths (m), q1, objective scale].
    """
    X = ca.MX.sym("X", 2, n + 1)
    psi = ca.MX.sym("psi", n)
    h = ca.MX.sym("h")
    par = ca.MX.sym("par", 3 * m + 2)
    a = ca.SX.sym("a", 2)
    b = ca.SX.sym("b", 2)
    pp = ca.SX.sym("pp", 2 * m)
    ss = ca.SX.sym("ss", m)
    e = 0
    for k in range(m):
        e += ss[k] * segment_exposure_sx(a, b, pp[2 * k:2 * k + 2])
    seg = ca.Function("seg", [a, b, pp, ss], [e])
    q1, scale = par[3 * m], par[3 * m + 1]
    J = ca.sum2(seg.map(n)(X[:, :-1], X[:, 1:], par[:2 * m], par[2 * m:3 * m])) + q1 * n * h
    g = ca.vec(X[:, 1:] - X[:, :-1] - ca.repmat(h, 2, n) * ca.vertcat(ca.cos(psi).T, ca.sin(psi).T))
    if guard > 0:  # mesh guard: no segment longer than guard x the distance of its start from a radar
        P = ca.reshape(par[:2 * m], 2, m)
        for k in range(m):
            dk = X[:, :-1] - ca.repmat(P[:, k], 1, n)
            g = ca.vertcat(g, (ca.sum1(dk * dk) - (h / guard) ** 2).T)
    w = ca.vertcat(ca.vec(X), psi, h)
    opts = dict(IPOPT_QUIET)
    opts.update({"ipopt.tol": tol, "ipopt.acceptable_tol": 1e3 * tol, "ipopt.max_iter": max_iter})
    return ca.nlpsol("direct", "ipopt", {"x": w, "f": scale * J, "g": g, "p": par}, opts)


def shooting_variables(pts: np.ndarray, max_length: float | None = None
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Initial point and bounds of the NLP variables ``(X_0..X_n, psi_0..psi_{n-1}, h)`` from ``n + 1`` points.

    The end points are fixed, ``h >= 0`` and, with ``max_length``, ``n h <= max_length``.
    """
    pts = _polyline(pts, "pts")
    if max_length is not None:
        max_length = _finite_number(max_length, "max_length", low=0.0, unit=" [km]")
    n = len(pts) - 1
    d = np.diff(pts, axis=0)
    h0 = float(np.linalg.norm(d, axis=1).mean())
    if max_length is not None:
        h0 = min(h0, max_length / n)
    w0 = np.r_[pts.ravel(), np.arctan2(d[:, 1], d[:, 0]), h0]
    nx = 2 * (n + 1)
    lbx = np.full(nx + n + 1, -np.inf)
    ubx = np.full(nx + n + 1, np.inf)
    lbx[:2] = ubx[:2] = pts[0]
    lbx[nx - 2:nx] = ubx[nx - 2:nx] = pts[-1]
    lbx[-1] = 0.0
    if max_length is not None:
        ubx[-1] = max_length / n
    return w0, lbx, ubx


def _point(v: Any, name: str) -> np.ndarray:
    """A finite (x, y) point [km] of magnitude <= NUMBER_LIMIT (shared by the ocp modules)."""
    p = _finite_array(v, name, dims=(2,), unit=" [km]")
    if p.shape != (2,):
        raise ScenarioError(f"must be a finite (x, y) point [km], got shape {p.shape}", name)
    return p


def _polyline(v: Any, name: str, min_points: int = 2) -> np.ndarray:
    """A finite (K, 2) polyline [km], K >= ``min_points``."""
    p = _finite_array(v, name, dims=(2,), unit=" [km]")
    if p.ndim != 2 or len(p) < min_points:
        raise ScenarioError(f"must have shape (K >= {min_points}, 2) [km], got {p.shape}", name)
    return p


def _verdict(status: str, pts: np.ndarray, pos: np.ndarray, length: float, expo: float, cost: float,
             q1: float, max_length: float | None) -> str:
    """``degenerate`` / ``unbounded`` / IPOPT's ``status``, by the criteria of the module text."""
    cloud = np.r_[pts[:1], pts[-1:], pos]
    diam = float(np.max(np.linalg.norm(cloud[:, None] - cloud[None], axis=-1)))
    if not (np.all(np.isfinite(pts)) and math.isfinite(length) and math.isfinite(expo) and math.isfinite(cost)):
        return "degenerate"
    if len(pos) and _clearance(pts, pos) <= DEGENERATE_CLEARANCE * diam:
        return "degenerate"
    if q1 == 0 and max_length is None and length > UNBOUNDED_FACTOR * diam:
        return "unbounded"
    return status


def _clearance(pts: np.ndarray, pos: np.ndarray) -> float:
    """Smallest distance from the polyline ``pts`` (segments included) to a radar [km]."""
    a, d = pts[:-1], np.diff(pts, axis=0)
    dd = np.einsum("nk,nk->n", d, d)
    t = np.einsum("nmk,nk->nm", pos[None] - a[:, None], d) / np.where(dd > 0, dd, 1.0)[:, None]
    near = a[:, None] + np.clip(t, 0.0, 1.0)[..., None] * d[:, None]
    return float(np.min(np.linalg.norm(near - pos[None], axis=-1)))


def _straight_guess(a: np.ndarray, b: np.ndarray, pos: np.ndarray, s: np.ndarray) -> np.ndarray:
    """The straight line, or - when it runs through a radar - a path bent to its left around it."""
    line = np.array([a, b])
    if np.isfinite(polyline_exposure(line, pos, s)):
        return line
    d = b - a
    L = float(np.linalg.norm(d))
    nrm = np.array([-d[1], d[0]]) / L
    # radars on the segment: go round the farthest-out one with a margin
    off = 0.25 * L
    for p in pos:
        off = max(off, abs(float(np.dot(p - a, nrm))) + 0.25 * L)
    return np.array([a, 0.5 * (a + b) + off * nrm, b])


def solve_direct(start: Sequence[float], goal: Sequence[float], radars: Any, strengths: Any = None, *,
                 q1: float = 0.0, max_length: float | None = None, n: int = 200, init: Any = None,
                 speed: float = 1.0, tol: float = 1e-10, max_iter: int = 1000, guard: float = 0.0) -> DirectSolution:
    r"""Least-exposure path from ``start`` to ``goal`` among point radars (direct transcription).

    Parameters
    ----------
    start, goal : (2,) [km]
    radars : array_like (M, 2), Threats or Scenario
        Radar positions [km].
    strengths : array_like (M,), optional
        Radar strengths (>= 0; default 1).  Radars of zero strength are ignored.
    q1 : float
        Time weight of eq. 3.5.34 [cost per unit time], >= 0.
    max_length : float, optional
        Path-length bound [km].
    n : int
        Number of segments (shooting intervals), 2 to 100000.
    init : array_like (K, 2), optional
        Initial path (its passing class selects the local optimum found); default the
        straight line (bent to its left if it runs through a radar).
    speed : float
        Constant speed ``v`` [km per time unit].
    tol : float
        IPOPT tolerance on the objective scaled by the initial exposure, in (0, 1).
    max_iter : int
        IPOPT iteration limit, 1 to 1000000.
    guard : float
        Mesh guard (>= 0; 0 = off): no segment longer than ``guard`` times the distance
        of its start from a radar.

    Every coordinate, length and weight must be a finite number of magnitude at most
    :data:`~uavtraj.scenario.NUMBER_LIMIT`; ``speed`` at least its inverse.

    Returns
    -------
    DirectSolution
        Solver failures and iteration limits are a ``status``, not an exception; so are
        answers that are no minimum (``degenerate``, ``unbounded``: see the module text).

    Raises
    ------
    ScenarioError
        Bad input: an end point on a radar (infinite exposure), negative strength or q1,
        a length bound shorter than the distance between the end points, an initial path
        through a radar, ``n < 2``.
    """
    a, b = _point(start, "start"), _point(goal, "goal")
    pos, s = threat_positions(radars, strengths, name="radars")
    if pos.shape[1] != 2:
        raise ScenarioError("the flat-ground problem needs 2D radar positions (x, y) [km]", "radars")
    q1 = _finite_number(q1, "q1", low=0.0)
    speed = _finite_number(speed, "speed", low=1.0 / NUMBER_LIMIT, unit=" [km per time unit]")
    n = _count(n, "n", low=2, high=100_000)
    tol = _finite_number(tol, "tol", low=0.0, strict=True)
    if tol >= 1.0:
        raise ScenarioError(f"must lie in (0, 1), got {tol}", "tol")
    max_iter = _count(max_iter, "max_iter", low=1, high=1_000_000)
    guard = _finite_number(guard, "guard", low=0.0)
    if max_length is not None:
        max_length = _finite_number(max_length, "max_length", unit=" [km]")
    keep = s > 0
    pos, s = pos[keep], s[keep]
    for name, p in (("start", a), ("goal", b)):
        if len(pos) and np.min(np.linalg.norm(pos - p, axis=1)) == 0:
            raise ScenarioError("lies on a radar: every path from it has infinite exposure; move it", name)
    chord = float(np.linalg.norm(b - a))
    if max_length is not None and not (max_length >= chord):
        raise ScenarioError(f"must be >= the distance {chord:.6g} km between start and goal, got {max_length}",
                            "max_length")
    if chord == 0.0 or len(pos) == 0:
        # coincident end points (stay put) or no radar: the straight line is optimal
        pts = resample(np.array([a, b]), n)
        d = np.diff(pts, axis=0)
        expo = 0.0
        return DirectSolution(pts, np.arctan2(d[:, 1], d[:, 0]), chord, expo, q1 * chord / speed, q1 * chord,
                              "optimal", 0, 0.0, n, q1, max_length, speed, max_length is not None and
                              max_length <= chord, 0.0, pos, s)
    guess = _straight_guess(a, b, pos, s) if init is None else _polyline(init, "init")
    guess = np.r_[[a], guess[1:-1], [b]] if len(guess) > 2 else np.array([a, b])
    pts0 = resample(guess, n)
    e0 = polyline_exposure(pts0, pos, s)
    if not (np.isfinite(e0) and np.isfinite(polyline_exposure(guess, pos, s))):
        raise ScenarioError("the initial path runs through a radar; give one that avoids every radar", "init")
    w0, lbx, ubx = shooting_variables(pts0, max_length)
    nx = 2 * (n + 1)
    h0 = float(w0[-1])
    scale = 1.0 / (e0 + q1 * h0 * n)
    solver = _solver(n, len(pos), float(tol), int(max_iter), float(guard))
    ng = 2 * n + (n * len(pos) if guard > 0 else 0)
    ubg = np.zeros(ng)
    ubg[2 * n:] = np.inf
    t0 = time.perf_counter()
    r = solver(x0=w0, p=np.r_[pos.ravel(), s, q1, scale], lbx=lbx, ubx=ubx, lbg=0.0, ubg=ubg)
    elapsed = time.perf_counter() - t0
    st = solver.stats()
    w = np.array(r["x"]).ravel()
    pts = w[:nx].reshape(n + 1, 2)
    psi = w[nx:nx + n]
    h = float(w[-1])
    length = n * h
    expo = polyline_exposure(pts, pos, s, speed)
    cost = q1 * length / speed + expo
    status = _verdict(_STATUS.get(st["return_status"], f"failed: {st['return_status']}"), pts, pos, length, expo,
                      cost, q1, max_length)
    active = max_length is not None and h >= max_length / n * (1 - 1e-5)
    mult = float(np.array(r["lam_x"]).ravel()[-1]) / (scale * n) if max_length is not None else 0.0
    return DirectSolution(pts, psi, length, expo, cost, float(r["f"]) / scale / speed, status,
                          int(st["iter_count"]), elapsed, n, q1, max_length, speed, bool(active), mult, pos, s,
                          str(st["return_status"]))
