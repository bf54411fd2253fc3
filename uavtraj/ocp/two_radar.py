r"""Two (or more) radars: passing classes, multi-start, existence and optimality certificates.

A path from A to B among point radars belongs to a *passing class*: on which side of the
path each radar lies (for simple paths; :func:`winding` counts the turns of the closed
loop path + BA around each radar).  Exposure is infinite at a radar, so a local method
never leaves the class of its initial guess, and every class has its own local optimum
- or none.  With exposure alone (:math:`q_1 = 0`, no length bound) a class whose paths
may swing wide has a cost that keeps falling as the detour grows: far from the radars
the exposure of a loop of radius :math:`\rho` is :math:`O(\rho^{-3})` per unit length,
so the infimum is approached only as :math:`\rho \to \infty`.  For one radar this is the
:math:`\theta_f \ge \pi/3` case of eq. 3.6.77; for two it is the class passing around
both radars, and - when the radars crowd the straight line (table 3.3, small Q) - even
the class passing *between* them, whose best path then runs out to infinity along one
side of the gap and back along the other.  A length bound or :math:`q_1 > 0` restores a
minimiser in every class.

Certificates that a direct solution is a true local optimum of the continuous problem:

* :func:`mesh_refinement` - the cost converges at second order as the mesh is refined,
  and the length converges too (an unbounded class shows a length that grows with the
  mesh instead, :func:`has_minimiser`);
* :func:`indirect_check` - the heading law (eq. 3.5.58), integrated from the direct
  solution's initial heading, retraces the direct path; Newton shooting from there
  converges to the extremal through B, whose cost the direct costs approach.

Examples
--------
>>> sides((np.array([(0, 0), (20, 0)])), [(5, 5), (15, -5)])
('L', 'R')
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from ..errors import NoSolutionError, ScenarioError
from ..exposure import polyline_exposure, threat_positions
from ..scenario import _count, _finite_array, _finite_number
from .direct import DirectSolution, _point, _polyline, resample, solve_direct
from .shooting import ShootingSolution

__all__ = ["winding", "sides", "passing_class", "class_guesses", "LocalOptimum", "multistart",
           "has_minimiser", "mesh_refinement", "MeshRow", "indirect_check", "IndirectCheck", "detour_sweep",
           "solve_between", "check_single_radar_existence"]


def winding(points: Any, radars: Any) -> np.ndarray:
    """Winding number of the closed loop (path, then straight back from B to A) about each radar.

    Parameters
    ----------
    points : (N, 2) [km]
    radars : (M, 2) [km]

    Returns
    -------
    ndarray of int (M,)
        0 for a radar on the same side as for the straight line AB.
    """
    pts = _polyline(points, "points")
    a, b = pts[0], pts[-1]
    d = b - a
    L = float(np.linalg.norm(d))
    # close the loop along BA, shifted a hair to the right of AB so that a radar on the line AB
    # counts as left of it (as in :func:`sides`)
    eps = 1e-9 * max(1.0, L)
    off = eps * np.array([d[1], -d[0]]) / L if L > 0 else np.zeros(2)
    loop = np.r_[pts, [b + off, a + off], pts[:1]]
    pos, _ = threat_positions(radars, name="radars")
    r = loop[None, :, :] - pos[:, None, :2]
    ang = np.arctan2(r[..., 1], r[..., 0])
    dth = np.diff(ang, axis=1)
    dth = (dth + np.pi) % (2 * np.pi) - np.pi
    return np.rint(dth.sum(axis=1) / (2 * np.pi)).astype(int)


def sides(points: Any, radars: Any) -> tuple[str, ...]:
    """Side of the path (``'L'`` left, ``'R'`` right, going from A to B) on which each radar lies.

    Exact for paths whose loop with BA winds at most once around each radar; a radar on
    the line AB counts as ``'L'`` for the straight line.
    """
    pts = _polyline(points, "points")
    pos, _ = threat_positions(radars, name="radars")
    a, b = pts[0], pts[-1]
    d = b - a
    cr = d[0] * (pos[:, 1] - a[1]) - d[1] * (pos[:, 0] - a[0])
    base = np.where(cr >= 0, 1, -1)  # +1: left of the straight line
    if len(pts) == 2:  # the straight line itself
        return tuple("L" if v > 0 else "R" for v in base)
    w = winding(pts, pos)
    # the loop is path + BA; a radar left of AB is enclosed counter-clockwise when the path passes right of it
    flip = np.where(w != 0, -1, 1)
    return tuple("L" if v > 0 else "R" for v in base * flip)


def passing_class(points: Any, radars: Any) -> str:
    """``'between'`` / ``'around'`` label of a path among two radars, from :func:`sides`.

    ``between``: the radars lie on opposite sides of the path in the same way as for the
    straight line AB, which passes between them (``crossed``: opposite sides the other way
    round; ``between-LR`` / ``between-RL`` when the straight line passes on one side of both);
    ``around-left`` / ``around-right``: both radars on the path's left / right.  For other
    numbers of radars the side string itself (``'LRL'``) is returned.
    """
    pts = _polyline(points, "points")
    sd = sides(pts, radars)
    if len(sd) != 2:
        return "".join(sd)
    if sd[0] == sd[1]:
        return "around-left" if sd[0] == "L" else "around-right"
    line = sides(np.array([pts[0], pts[-1]]), radars)
    if line[0] != line[1]:
        return "between" if sd == line else "crossed"
    return "between-" + "".join(sd)  # the straight line passes on one side of both


def class_guesses(start: Sequence[float], goal: Sequence[float], radars: Any) -> dict[str, np.ndarray]:
    """One initial polyline per passing class (``2**M`` side assignments), keyed by :func:`passing_class`.

    Each guess visits, in the order of the radars along AB, a waypoint beside each radar on
    the chosen side, at a margin of 0.4 times the smallest distance between radars or to
    an end point.
    """
    a, b = _point(start, "start"), _point(goal, "goal")
    pos, _ = threat_positions(radars, name="radars")
    d = b - a
    L = float(np.linalg.norm(d))
    if L == 0:
        raise ScenarioError("start and goal coincide: the optimal path is to stay put", "goal")
    if len(pos) == 0 or len(pos) > 16:
        raise ScenarioError(f"needs 1 to 16 radars (2**M classes), got {len(pos)}", "radars")
    u = d / L
    nrm = np.array([-u[1], u[0]])
    dist = [np.linalg.norm(pos - a, axis=1).min(), np.linalg.norm(pos - b, axis=1).min()]
    if len(pos) > 1:
        dd = np.linalg.norm(pos[:, None] - pos[None], axis=-1)
        dist.append(dd[np.triu_indices(len(pos), 1)].min())
    margin = 0.4 * float(min(dist))
    order = np.argsort((pos - a) @ u)
    out: dict[str, np.ndarray] = {}
    for code in range(2 ** len(pos)):
        wps = [a]
        for j, i in enumerate(order):
            side = 1.0 if (code >> j) & 1 else -1.0  # +1: path passes on the radar's left (radar on its right)
            wps.append(pos[i] + side * margin * nrm)
        wps.append(b)
        g = np.array(wps)
        if not np.isfinite(polyline_exposure(g, pos)):
            continue
        out.setdefault(passing_class(g, pos), g)
    return out


def _lengths(sol: DirectSolution) -> float:
    return float(np.sum(np.linalg.norm(np.diff(sol.points, axis=0), axis=1)))


def has_minimiser(sol: DirectSolution, *, factor: int = 2, grow: float = 0.01,
                  shrink: float = 0.1) -> tuple[bool, DirectSolution]:
    """Diagnose a direct solution: does its class have a minimiser, or did IPOPT stop at a mesh artefact?

    Re-solves on a mesh ``factor`` times finer, starting from ``sol``.  A true minimiser
    keeps its length up to the (second-order) discretisation error; in a class whose cost
    decreases as the detour grows, the discrete optimum exists only because the mesh is
    coarse, and its length grows with the mesh.  Verdict: a minimiser when the relative
    change of length lies in ``[-shrink, grow]``.  A solution at an active length
    bound is a minimiser of the bounded problem.

    Returns
    -------
    (bool, DirectSolution)
        The verdict and the finer solution.

    Raises
    ------
    ScenarioError
        ``sol`` has coincident end points (there is no detour to diagnose), or bad
        ``factor`` (an integer 2 to 100), ``grow`` or ``shrink`` (finite, >= 0).
    """
    if not isinstance(sol, DirectSolution):
        raise ScenarioError(f"must be a DirectSolution, got {type(sol).__name__}", "sol")
    factor = _count(factor, "factor", low=2, high=100)
    grow = _finite_number(grow, "grow", low=0.0)
    shrink = _finite_number(shrink, "shrink", low=0.0)
    if not np.any(sol.goal != sol.start):
        raise ScenarioError("start and goal coincide: the optimal path is to stay put, there is no passing class "
                            "to diagnose", "goal")
    if not sol.length > 0:
        raise ScenarioError(f"the solution has length {sol.length}: nothing to refine", "sol")
    kw = dict(q1=sol.q1, max_length=sol.max_length, n=factor * sol.n, init=sol.points, speed=sol.speed)
    fine = solve_direct(sol.start, sol.goal, sol.radars, sol.strengths, **kw)
    label = passing_class(sol.points, sol.radars)
    if not (fine.ok and passing_class(fine.points, sol.radars) == label):
        fine = solve_direct(sol.start, sol.goal, sol.radars, sol.strengths, guard=1.0, **kw)
    same_class = passing_class(fine.points, sol.radars) == label
    ok = (fine.ok and same_class and not sol.bound_active and not fine.bound_active
          and -shrink <= fine.length / sol.length - 1.0 <= grow)
    return bool(ok), fine


@dataclass(frozen=True)
class LocalOptimum:
    """One passing class explored by :func:`multistart`.

    Attributes
    ----------
    passing : str
        Class label (:func:`passing_class`).
    solution : DirectSolution
        The direct solution (for a class without minimiser: where IPOPT stopped).
    minimiser : bool
        True when the class has a local minimiser (:func:`has_minimiser`).
    refined : DirectSolution
        The solution on the refined mesh used for the verdict.
    note : str
    """

    passing: str
    solution: DirectSolution
    minimiser: bool
    refined: DirectSolution
    note: str = ""


def multistart(start: Sequence[float], goal: Sequence[float], radars: Any, strengths: Any = None, *,
               q1: float = 0.0, max_length: float | None = None, n: int = 200,
               classes: Sequence[str] | None = None) -> list[LocalOptimum]:
    """Solve from one initial guess per passing class and report each local optimum separately.

    Parameters
    ----------
    start, goal, radars, strengths, q1, max_length, n
        As :func:`~uavtraj.ocp.direct.solve_direct`.
    classes : sequence of str, optional
        Restrict to these class labels.

    Returns
    -------
    list of LocalOptimum
        Sorted by cost; classes without minimiser come last.
    """
    out = []
    for label, guess in class_guesses(start, goal, radars).items():
        if classes is not None and label not in classes:
            continue
        sol = solve_direct(start, goal, radars, strengths, q1=q1, max_length=max_length, n=n, init=guess)
        got = passing_class(sol.points, radars)
        ok, fine = has_minimiser(sol)
        note = ""
        if got != label:
            note = f"started in class {label}, converged in class {got}"
        elif not ok and sol.bound_active:
            note = f"no minimiser within the bound: l <= {sol.max_length:.4g} km is active (cost still falling)"
        elif not ok:
            note = (f"no minimiser: the length grows with the mesh ({sol.length:.4g} km at n = {sol.n}, "
                    f"{fine.length:.4g} km at n = {fine.n}) while the cost falls")
        out.append(LocalOptimum(got, sol, ok and got == label, fine, note))
    out.sort(key=lambda o: (not o.minimiser, o.solution.cost))
    return out


@dataclass(frozen=True)
class MeshRow:
    """One mesh of :func:`mesh_refinement`: ``n``, exposure, length, IPOPT iterations and time."""

    n: int
    exposure: float
    length: float
    iterations: int
    solve_time: float
    status: str


def mesh_refinement(start: Sequence[float], goal: Sequence[float], radars: Any, strengths: Any = None, *,
                    ns: Sequence[int] = (25, 50, 100, 200, 400), init: Any = None, q1: float = 0.0,
                    max_length: float | None = None) -> tuple[list[MeshRow], dict[str, float]]:
    """Solve on successively refined meshes, each started from the previous solution.

    Returns
    -------
    rows : list of MeshRow
    summary : dict
        ``order`` (observed convergence order of the exposure from the last three meshes),
        ``exposure_extrapolated`` (Richardson with that order), ``length_extrapolated``.
    """
    ns = [_count(n, "ns", low=2, high=100_000) for n in ns]
    if not ns:
        raise ScenarioError("give at least one mesh size", "ns")
    rows = []
    guess = init
    for n in ns:
        sol = solve_direct(start, goal, radars, strengths, q1=q1, max_length=max_length, n=n, init=guess)
        rows.append(MeshRow(n, sol.exposure, sol.length, sol.iterations, sol.solve_time, sol.status))
        guess = sol.points
    summary: dict[str, float] = {"order": math.nan, "exposure_extrapolated": rows[-1].exposure,
                                 "length_extrapolated": rows[-1].length}
    if len(rows) >= 3:
        e = [r.exposure for r in rows[-3:]]
        r1, r2 = e[0] - e[1], e[1] - e[2]
        ratio = ns[-2] / ns[-3]
        if r1 != 0 and r2 != 0 and r1 * r2 > 0:
            p = math.log(r1 / r2) / math.log(ratio)
            summary["order"] = p
            k = ratio**p
            summary["exposure_extrapolated"] = e[2] - r2 / (k - 1)
            l1, l2 = rows[-2].length, rows[-1].length
            summary["length_extrapolated"] = l2 + (l2 - l1) / (ratio**2 - 1)
    return rows, summary


@dataclass(frozen=True)
class IndirectCheck:
    r"""Agreement of a direct solution with the indirect (PMP) conditions, see :func:`indirect_check`.

    Attributes
    ----------
    law_residual : float
        Largest relative residual of the heading law (eq. 3.5.58) along the direct path:
        :math:`\max_j |(\psi_{j+1}-\psi_j)/h - \kappa(X_{j+1}, \bar\psi_j)| / \max_j|\kappa|`.
    psi0_direct : float
        Initial heading estimated from the direct solution [rad].
    forward_deviation : ndarray (n+1,)
        Distance between the direct vertices and the extremal integrated from
        ``psi0_direct`` at the same arc lengths [km] (``nan`` after that extremal ran
        into a radar).
    sensitivity : float
        :math:`|\partial x(l)/\partial\psi_0|` of the extremal [km/rad]: how much the
        end of the forward integration moves per radian of initial heading.
    bvp : ShootingSolution
        The boundary-value problem of the heading law solved by multiple shooting,
        started from the direct solution.
    psi0_difference : float
        ``|psi0_direct - bvp.psi0|`` [rad].
    path_difference : float
        Largest distance between the direct vertices and the BVP extremal [km].
    cost_difference : float
        ``(direct exposure - bvp exposure) / bvp exposure``.
    """

    law_residual: float
    psi0_direct: float
    forward_deviation: np.ndarray
    sensitivity: float
    bvp: ShootingSolution
    psi0_difference: float
    path_difference: float
    cost_difference: float

    @property
    def forward_agreement(self) -> float:
        """Fraction of the path length over which the forward extremal stays within 1e-3 km of the direct path."""
        d = self.forward_deviation
        bad = np.nonzero(~(d <= 1e-3))[0]
        return 1.0 if len(bad) == 0 else float(bad[0] - 1) / (len(d) - 1)


def _arcs_for(n: int) -> int:
    return max(k for k in range(1, 11) if n % k == 0)


def indirect_check(sol: DirectSolution, *, arcs: int | None = None) -> IndirectCheck:
    r"""Check a direct solution against the heading law of the adjoint-control transformation.

    Three views: (i) the discrete curvature of the direct path against the law
    :math:`d\psi/ds = 
abla F\cdot n/(q_1+F)` at every vertex (second-order small);
    (ii) the law integrated forward from the direct solution's initial heading - the
    headings of the direct solution are those of chords, i.e. mid-interval values, so
    :math:`\psi(0) pprox (3\psi_0 - \psi_1)/2` - compared with the direct path (it
    follows it until the instability of the extremals, ``sensitivity``, amplifies the
    :math:`O(h^2)` error of that heading); (iii) the two-point boundary-value problem of
    the law solved by multiple shooting from the direct solution, compared with it.
    """
    from scipy.integrate import solve_ivp

    from .shooting import _params, heading_rate, radar_ode, shoot_multiple

    if not isinstance(sol, DirectSolution):
        raise ScenarioError(f"must be a DirectSolution, got {type(sol).__name__}", "sol")
    if arcs is not None:
        arcs = _count(arcs, "arcs", low=1, high=10_000)
    if not (sol.length > 0 and len(sol.radars)):
        raise ScenarioError("needs a solution of positive length among radars", "sol")
    n = sol.n
    h = sol.length / n
    psi = np.unwrap(sol.psi)
    q1 = sol.q1 * sol.speed
    # (i) discrete heading law at the interior vertices
    kap = heading_rate(sol.points[1:-1], 0.5 * (psi[:-1] + psi[1:]), sol.radars, sol.strengths, q1)
    law = float(np.max(np.abs(np.diff(psi) / h - kap)) / np.max(np.abs(kap)))
    # (ii) forward integration from the direct initial heading
    psi0 = float(1.5 * psi[0] - 0.5 * psi[1])
    scale = float(np.min(np.linalg.norm(sol.radars - sol.start, axis=1)))

    def rhs(_s: float, z: np.ndarray) -> list[float]:
        return [math.cos(z[2]), math.sin(z[2]), float(heading_rate(z[:2], z[2], sol.radars, sol.strengths, q1))]

    def near(_s: float, z: np.ndarray) -> float:
        return float(np.min(np.linalg.norm(sol.radars - z[:2], axis=1))) - 1e-2 * scale

    near.terminal = True
    fw = solve_ivp(rhs, (0.0, sol.length), [*sol.start, psi0], method="DOP853", rtol=1e-12, atol=1e-12,
                   events=near, dense_output=True)
    sk = np.linspace(0.0, sol.length, n + 1)
    dev = np.full(n + 1, np.nan)
    ok = sk <= fw.t[-1]
    dev[ok] = np.linalg.norm(fw.sol(sk[ok])[:2].T - sol.points[ok], axis=1)
    # (iii) the BVP by multiple shooting
    K = arcs or _arcs_for(n)
    bvp = shoot_multiple(sol.start, sol.goal, sol.radars, sol.strengths, guess=sol.points, psi_guess=sol.psi,
                         length=sol.length, q1=q1, speed=sol.speed, arcs=K, n_out=n + 1)
    sens = math.nan
    if bvp.converged:
        pdiff = float(np.max(np.linalg.norm(bvp.extremal.points - sol.points, axis=1)))
        cdiff = float((sol.exposure - bvp.exposure) / bvp.exposure)
        try:  # the 2x2 Jacobian of the end point of the single-shooting extremal
            _, J, _ = radar_ode(len(sol.radars)).miss_function()([bvp.psi0, bvp.length], sol.start, sol.goal,
                                                      _params(sol.radars, sol.strengths, q1))
            sens = float(np.linalg.norm(np.array(J)[:, 0]))
        except RuntimeError:
            sens = math.inf
    else:
        pdiff, cdiff = math.inf, math.inf
    return IndirectCheck(law, psi0, dev, sens, bvp, abs(psi0 - bvp.psi0), pdiff, cdiff)


def detour_sweep(start: Sequence[float], goal: Sequence[float], radars: Any, strengths: Any = None, *,
                 lengths: Sequence[float], init: Any, n: int = 200, q1: float = 0.0) -> list[DirectSolution]:
    """Optimal cost under a length bound ``l <= L`` for each ``L`` (cost vs detour size).

    Each solve starts from the previous solution, in the passing class of ``init``.  In a
    class without minimiser the bound is active for every ``L`` and the cost decreases
    strictly; in a class with a minimiser of length ``l*`` the bound stops binding for
    ``L > l*`` and the cost is flat.
    """
    lengths = [_finite_number(L, "lengths", unit=" [km]") for L in lengths]
    out = []
    guess = init
    for L in lengths:
        sol = solve_direct(start, goal, radars, strengths, q1=q1, max_length=L, n=n, init=guess)
        out.append(sol)
        guess = sol.points
    return out


def check_single_radar_existence(start: Sequence[float], goal: Sequence[float], radar: Sequence[float]) -> None:
    """Raise :class:`NoSolutionError` when the angle AOB at a lone radar is >= pi/3 (eqs. 3.6.77, 3.6.83).

    With exposure alone and no length bound, a single radar admits a least-exposure path
    only if A and B subtend less than 60 degrees at it (either way round is worse).
    """
    r = _finite_array(radar, "radar", dims=(2, 3), unit=" [km]")
    if r.ndim != 1:
        raise ScenarioError(f"must be one radar (x, y[, z]) [km], got shape {r.shape}", "radar")
    r = r[:2]
    a = _point(start, "start") - r
    b = _point(goal, "goal") - r
    ang = math.atan2(abs(a[0] * b[1] - a[1] * b[0]), float(a @ b))
    if ang >= math.pi / 3:
        raise NoSolutionError(
            f"A and B subtend {math.degrees(ang):.2f} deg >= 60 deg at the only radar: no least-exposure path "
            "exists (the cost falls as the path swings wider; eqs. 3.6.77, 3.6.83). Add a path-length bound "
            "(max_length) or a time weight q1 > 0")


def solve_between(start: Sequence[float], goal: Sequence[float], radars: Any, strengths: Any = None, *,
                  q1: float = 0.0, max_length: float | None = None, n: int = 200, inits: Sequence[Any] = (),
                  max_iter: int = 300) -> DirectSolution:
    """Direct solution that passes between two radars.

    Initial guesses are tried in turn - the straight line (when it passes between), the
    class guess of :func:`class_guesses`, then any ``inits`` given (e.g. the comparison
    path) - and the first one that converges without leaving the class is returned.  If
    every one leaves the class (with long segments an IPOPT step can hop over a radar),
    the class guess is solved once more with the mesh guard of
    :func:`~uavtraj.ocp.direct.solve_direct` (no segment longer than its distance from a
    radar), which is slower but cannot hop.

    Raises
    ------
    ScenarioError
        If no initial guess passes between the radars.
    """
    pos, _ = threat_positions(radars, name="radars")
    guesses = []
    line = np.array([_point(start, "start"), _point(goal, "goal")])
    if passing_class(line, pos) == "between" and np.isfinite(polyline_exposure(line, pos)):
        guesses.append(line)
    cg = class_guesses(start, goal, pos).get("between")
    if cg is not None:
        guesses.append(cg)
    inits = [_polyline(g, f"inits[{i}]") for i, g in enumerate(inits)]
    guesses += [g for g in inits if passing_class(g, pos) == "between"]
    if not guesses:
        raise ScenarioError("no initial guess passes between the radars", "radars")
    for g in guesses:
        sol = solve_direct(start, goal, radars, strengths, q1=q1, max_length=max_length, n=n, init=g,
                           max_iter=max_iter)
        if sol.ok and passing_class(sol.points, pos) == "between":
            return sol
    return solve_direct(start, goal, radars, strengths, q1=q1, max_length=max_length, n=n, init=guesses[-1] if
                        cg is None else cg, max_iter=4 * max_iter, guard=1.0)
