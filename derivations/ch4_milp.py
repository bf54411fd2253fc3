r"""Chapter 4's MILP formulation: point mass, polygons, soft boxes, collisions, visits, dynamic boxes.

* 4.2.2 — the zero-order-hold discretisation of the double integrator 4.2.1, from the
  matrix exponential (``sympy.exp`` of :math:`A_c \Delta t` and its integral);
* 4.5.12 / 4.5.15 — the :math:`N_C` rows :math:`v\cdot(\cos 2\pi m/N_C, \sin 2\pi m/N_C)
  \le v_{max}` bound a regular polygon *circumscribed* about the circle (vertex radius
  :math:`v_{max}/\cos(\pi/N_C)`, so the speed can exceed :math:`v_{max}` by 1.25 % at
  :math:`N_C = 20` and 0.55 % at 30);
* 4.3.6 — the printed soft box scales the wall *coordinates*, so it depends on the origin;
* 4.4.10 — the hard collision rows lack :math:`\sum_k b_k \le 3` (exact enumeration);
* 4.7.20 — :math:`K_{pi}` where the capability :math:`K_{pw}` is meant (enumeration);
* 4.12.34-4.12.36 — the line-of-sight box: lines at distance :math:`R` from the radar,
  two parallel and two perpendicular to the line of sight (symbolic);
* 4.12.37 — the printed reward weights every softness variable by :math:`w_1 + w_2`;
* 4.9 — Example 1's printed costs fall from N = 120 to 130, which no weights with
  :math:`p \le q` allow (truncation argument, checked on the printed numbers); the
  unprinted weights :math:`q = (1,1,0,0)`, :math:`p = (100,100,0,0)` reproduce them
  (ex-4.9);
* 4.11 — Example 2's printed cost (4.8.29) over 10 s has a basin 37.5 km deep round the
  UAVs' way (:func:`uavtraj.milp.one_norm_basin`), which the printed arrivals would have
  had to climb out of against the cost.
"""

from __future__ import annotations

import functools
import itertools

import numpy as np
import sympy as sp

from ._claims import Claim, equal_to, holds, verdicts
from ._core import Verdict

__all__ = ["claims", "check", "example_1_costs", "example_2_basin", "zoh_matrices", "polygon_vertex_radius"]

dt, tau = sp.symbols("Delta_t tau", positive=True)
vmax = sp.Symbol("v_max", positive=True)
Nc = sp.Symbol("N_C", positive=True, integer=True)
m = sp.Symbol("m", integer=True)


# -- 4.2.2 ----------------------------------------------------------------------------
def _continuous():
    Ac = sp.zeros(4, 4)
    Ac[0, 2] = Ac[1, 3] = 1
    Bc = sp.zeros(4, 2)
    Bc[2, 0] = Bc[3, 1] = 1
    return Ac, Bc


def zoh_matrices():
    """Exact zero-order hold of 4.2.1: ``A = exp(A_c dt)``, ``B = int_0^dt exp(A_c tau) d tau B_c``."""
    Ac, Bc = _continuous()
    A = sp.simplify((Ac * dt).exp())
    B = sp.simplify(sp.integrate((Ac * tau).exp(), (tau, 0, dt)) * Bc)
    return A, B


def _printed_zoh():
    A = sp.Matrix([[1, 0, dt, 0], [0, 1, 0, dt], [0, 0, 1, 0], [0, 0, 0, 1]])
    B = sp.Matrix([[dt**2 / 2, 0], [0, dt**2 / 2], [dt, 0], [0, dt]])
    return (A, B)


# -- 4.5.12 ---------------------------------------------------------------------------
def _printed_vertex_radius():
    """Vertex of the polygon of the printed rows: faces m and m + 1 intersected (general N_C)."""
    x, y = sp.symbols("x y", real=True)
    th1, th2 = 2 * sp.pi * m / Nc, 2 * sp.pi * (m + 1) / Nc
    sol = sp.solve([x * sp.cos(th1) + y * sp.sin(th1) - vmax, x * sp.cos(th2) + y * sp.sin(th2) - vmax], [x, y],
                   dict=True)[0]
    return sp.sqrt(sp.trigsimp(sp.simplify(sol[x] ** 2 + sol[y] ** 2)))


def polygon_vertex_radius(radius: float, n_sides: int) -> float:
    """Vertex radius of the ``N_C``-gon circumscribed about a circle of ``radius`` [same unit]."""
    return float(radius / np.cos(np.pi / n_sides))


def _circumscribed_test(expr) -> tuple[bool, str]:
    # circumscribed about the circle of radius v_max: every face at distance v_max from the origin (the rows'
    # normals are unit vectors) and the vertices at v_max / cos(pi / N_C); compared at N_C = 3..40
    want = vmax / sp.cos(sp.pi / Nc)
    for n in range(3, 41):
        for mm in (1, n // 2, n - 1):
            a = complex(sp.N(sp.sympify(expr).subs({Nc: n, m: mm, vmax: 300}), 30))
            b = float(sp.N(want.subs({Nc: n, vmax: 300}), 30))
            if abs(a - b) > 1e-20 * b:
                return False, f"vertex radius {a.real:.9g} at N_C = {n}, m = {mm}, not v_max / cos(pi/N_C) = {b:.9g}"
    e20 = 1 / np.cos(np.pi / 20) - 1
    e30 = 1 / np.cos(np.pi / 30) - 1
    return True, (f"face distance v_max and vertex radius v_max / cos(pi/N_C) at N_C = 3..40 (exact solve of two "
                  f"adjacent rows): the polygon contains the circle and touches it, so speeds up to "
                  f"{100 * e20:.3f} % (N_C = 20, Table 4.1) and {100 * e30:.3f} % (N_C = 30, Table 4.2) above v_max are "
                  "admitted; an inscribed polygon (rows <= v_max cos(pi/N_C)) would guarantee |v| <= v_max")


# -- 4.3.6 ----------------------------------------------------------------------------
xmin, xmax, m1, m2, shift = sp.symbols("x_min x_max m_1 m_2 c", real=True)


def _printed_soft_walls():
    # x <= x_min (1 - m1) and -x <= -x_max (1 - m2): relaxed left and right walls
    return (xmin * (1 - m1), xmax * (1 - m2))


def _radius_walls():
    h = (xmax - xmin) / 2
    return (xmin + h * m1, xmax - h * m2)


def _soft_wall_test(expr) -> tuple[bool, str]:
    left, right = (sp.sympify(e) for e in expr)
    f = sp.lambdify((xmin, xmax, m1, m2), [left, right], "numpy")
    rng = np.random.default_rng(43)
    for _ in range(200):
        a = rng.uniform(-50.0, 50.0)
        b = a + rng.uniform(1.0, 40.0)
        u, w = rng.uniform(0.0, 1.0, 2)
        c = rng.uniform(-100.0, 100.0)
        lo, hi = f(a, b, u, w)
        lo_s, hi_s = f(a + c, b + c, u, w)
        if lo < a - 1e-9 or hi > b + 1e-9:
            return False, (f"softening tightens a wall (box [{a:.3g}, {b:.3g}], m = {u:.2f}, {w:.2f}: walls "
                           f"{lo:.4g}, {hi:.4g}); for a box in the positive quadrant only the right and top walls relax, "
                           "and they relax towards the axes, not the box")
        if abs(lo_s - lo - c) > 1e-9 or abs(hi_s - hi - c) > 1e-9:
            return False, f"the walls do not move with the box (shift {c:.3g})"
    one = f(0.0, 2.0, 1.0, 1.0)
    if not one[0] >= one[1] - 1e-12:
        return False, "at m = 1 the box does not vanish"
    return True, "relaxes every wall, moves with the box (200 random boxes and shifts) and vanishes at m = 1"


# -- 4.4.10 ---------------------------------------------------------------------------
ddx, ddy, dcol, Om = sp.symbols("Delta_x Delta_y d Omega", real=True)
bs = sp.symbols("b_1:5", integer=True)


def _printed_collision():
    return (sp.Ge(ddx, dcol - Om * bs[0]), sp.Ge(-ddx, dcol - Om * bs[1]), sp.Ge(ddy, dcol - Om * bs[2]),
            sp.Ge(-ddy, dcol - Om * bs[3]))


def _corrected_collision():
    return _printed_collision() + (sp.Le(sum(bs), 3),)


def _collision_test(expr) -> tuple[bool, str]:
    # premise 4.4.9: the pair is d apart in x or in y; the MILP rows must be feasible in b exactly then
    rows = [sp.lambdify((ddx, ddy, dcol, Om) + bs, r) for r in expr]
    grid = [-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0]
    for dx_, dy_ in itertools.product(grid, grid):
        want = abs(dx_) >= 1.0 or abs(dy_) >= 1.0
        got = any(all(bool(r(dx_, dy_, 1.0, 100.0, *b)) for r in rows) for b in itertools.product((0, 1), repeat=4))
        if got != want:
            return False, (f"at relative position ({dx_:g}, {dy_:g}) d the rows are {'feasible' if got else 'infeasible'} "
                           f"in b in {{0,1}}^4 although the pair is {'closer than' if want is False else 'at least'} d "
                           "apart (b = 1111 satisfies every row: nothing is avoided)")
    return True, "exact enumeration of b in {0,1}^4 on a 7 x 7 grid of relative positions (d = 1, Omega = 100)"


# -- 4.7.20 ---------------------------------------------------------------------------
_K = sp.IndexedBase("K")
_b = sp.IndexedBase("b")
_NV, _N, _NW = 2, 2, 2          # N = N_W, so the printed K_{pi} is defined (and still wrong)
_KVAL = np.array([[1, 0], [1, 1]])


def _printed_visits():
    return tuple(sp.Eq(sum(_K[p, i] * _b[p, i, w] for p in range(_NV) for i in range(_N)), 1) for w in range(_NW))


def _corrected_visits():
    return tuple(sp.Eq(sum(_K[p, w] * _b[p, i, w] for p in range(_NV) for i in range(_N)), 1) for w in range(_NW))


def _visits_test(expr) -> tuple[bool, str]:
    # premise: waypoint w is visited exactly once by a capable vehicle (K_pw = 1, K of order N_V x N_W)
    ksub = {_K[p, q]: int(_KVAL[p, q]) for p in range(_NV) for q in range(_NW)}
    eqs = [sp.sympify(e).subs(ksub) for e in expr]
    idx = [(p, i, w) for p in range(_NV) for i in range(_N) for w in range(_NW)]
    for bits in itertools.product((0, 1), repeat=len(idx)):
        bv = dict(zip(idx, bits))
        sub = {_b[k]: v for k, v in bv.items()}
        got = tuple(bool(e.subs(sub)) for e in eqs)
        want = tuple(sum(bv[p, i, w] * _KVAL[p, w] for p in range(_NV) for i in range(_N)) == 1 for w in range(_NW))
        if got != want:
            return False, (f"disagrees with 'visited once by a capable vehicle' at b = {bits} (K = {_KVAL.tolist()}): "
                           "K_{pi} weights a visit by the time step, not by the waypoint")
    return True, f"exact enumeration of all 2^{len(idx)} visit binaries with K = {_KVAL.tolist()}, N = N_W = 2"


# -- 4.12.34-4.12.36 -----------------------------------------------------------------------
xp, yp, xr, yr, xc, yc, xf, yf = sp.symbols("x_p y_p x_r y_r x_c y_c x_f y_f", real=True)
Rr = sp.Symbol("R_r", positive=True)


def _dist():
    return sp.sqrt((xc - xf) ** 2 + (yc - yf) ** 2)


def _printed_los_lines():
    d = _dist()
    par = (yf - yc) * (xp - xr) - (xf - xc) * (yp - yr)
    per = (xf - xc) * (xp - xr) + (yf - yc) * (yp - yr)
    return (par - Rr * d, par + Rr * d, per - Rr * d, per + Rr * d)


def _los_test(expr) -> tuple[bool, str]:
    d2 = (xc - xf) ** 2 + (yc - yf) ** 2
    los = sp.Matrix([xf - xc, yf - yc])
    for k, e in enumerate(expr):
        e = sp.sympify(e)
        grad = sp.Matrix([sp.diff(e, xp), sp.diff(e, yp)])
        if any(sp.diff(g, v) != 0 for g in grad for v in (xp, yp)):
            return False, f"line {k + 1} is not a straight line in (x_p, y_p)"
        # distance of the radar from the line: |e(x_r, y_r)| / |grad e| must be R_r
        dist2 = sp.simplify(e.subs({xp: xr, yp: yr}) ** 2 / (grad.dot(grad)))
        if not sp.simplify(dist2 - Rr**2) == 0:
            return False, f"line {k + 1} is at distance sqrt({dist2}) from the radar, not R_r"
        # lines 1-2 parallel to the line of sight (normal orthogonal to it), 3-4 perpendicular (normal along it)
        cross = sp.expand(grad[0] * los[1] - grad[1] * los[0]) if k >= 2 else sp.expand(grad.dot(los))
        if cross != 0:
            return False, f"line {k + 1} has the wrong orientation to the line of sight"
    # the two lines of each pair are on opposite sides of the radar
    s = [sp.simplify(sp.sympify(e).subs({xp: xr, yp: yr}) / sp.sqrt(d2)) for e in expr]
    if not (sp.simplify(s[0] + s[1]) == 0 and sp.simplify(s[2] + s[3]) == 0):
        return False, "a pair of lines is not symmetric about the radar"
    return True, ("symbolically: four straight lines at distance R_r from the radar, on both sides, two with normals "
                  "orthogonal to the line of sight (parallel walls, 4.12.34) and two along it (4.12.35): the square "
                  "of half-width R_r rotated to the line of sight, which contains the range circle; dividing the rows "
                  "of 4.12.36 by d_p^c > 0 gives unit normals (as uavtraj.milp.constraints.dynamic_boxes does)")


# -- 4.12.37 --------------------------------------------------------------------------
w1, w2 = sp.symbols("w_1 w_2", positive=True)


def _printed_reward():
    # - sum_h w_h sum_f m_f, with the two softness variables that exist (f = 1, 2)
    return -(w1 + w2) * (m1 + m2)


def _reward_test(expr) -> tuple[bool, str]:
    e = sp.expand(sp.sympify(expr))
    c1, c2 = e.coeff(m1), e.coeff(m2)
    rest = sp.simplify(e - c1 * m1 - c2 * m2)
    if sp.simplify(c1 + w1) != 0 or sp.simplify(c2 + w2) != 0 or rest != 0:
        return False, (f"the reward of m_1 is {c1} and of m_2 is {c2}, not -w_1 and -w_2 (the text: w_1 for the walls "
                       "parallel to the line of sight, w_2 for the perpendicular ones, alpha < beta)")
    return True, "coefficient of m_1 is -w_1 and of m_2 is -w_2"


@functools.lru_cache(maxsize=None)
def claims() -> tuple[Claim, ...]:
    return (
        Claim("4.2.2", _printed_zoh, equal_to(zoh_matrices, n=6),
              "Zero-order hold of the double integrator 4.2.1: A = exp(A_c Delta_t), B = int_0^Delta_t exp(A_c tau) "
              "d tau B_c with sympy's matrix exponential and integral (the printed left side's index k is i)."),
        Claim("4.5.12 / 4.5.15", _printed_vertex_radius, holds(_circumscribed_test, "circumscribed polygon"),
              "The polygon of the N_C rows v . (cos 2 pi m/N_C, sin 2 pi m/N_C) <= v_max (and u_max for 4.5.15): "
              "vertex from two adjacent rows solved exactly, for general N_C, m.",
              derived=lambda: vmax / sp.cos(sp.pi / Nc)),
        Claim("4.3.6", _printed_soft_walls, holds(_soft_wall_test, "soft box"),
              "Soft box as printed, x <= x_min (1 - m_1), -x <= -x_max (1 - m_2): the relaxed left and right walls "
              "(y likewise) must relax, move with the box and reach its centre at m = 1 (200 random boxes).",
              corrected=_radius_walls,
              consequence=("the softening is a multiple of the wall coordinate: for boxes in the positive quadrant "
                           "(all of the thesis' examples) the left and bottom walls become stricter and only the right "
                           "and top ones relax, towards the axes. uavtraj.milp.constraints.boxes(soft='radius') uses "
                           "the half-width instead (the form of 4.3.7); soft='printed' keeps the printed rows.")),
        Claim("4.4.10", _printed_collision, holds(_collision_test, "collision avoidance"),
              "Hard collision avoidance between two UAVs with d_x = d_y = d: the printed rows with binaries b_1..b_4, "
              "against the disjunction 4.4.9.",
              corrected=_corrected_collision,
              consequence=("without sum_k b_k <= 3 (which 4.3.4-4.3.7 and 4.4.11 have) b = 1111 satisfies every row "
                           "and the constraint avoids nothing; uavtraj.milp.constraints.collisions is enforced through "
                           "MilpBuilder.add_disjunction, which adds the sum row.")),
        Claim("4.7.20", _printed_visits, holds(_visits_test, "visit once"),
              "Each waypoint visited exactly once by a capable vehicle: sum_i sum_p K b_piw = 1 with the capability "
              "matrix K of order N_V x N_W.",
              corrected=_corrected_visits,
              consequence=("K_{pi} must be K_{pw}; uavtraj.milp.constraints.waypoint_visits uses K_pw and fixes the "
                           "binaries of incapable pairs at 0.")),
        Claim("4.12.34-4.12.36", _printed_los_lines, holds(_los_test, "line-of-sight box"),
              "The four boundary lines of a radar's dynamic box (4.12.34-4.12.35, the rows of 4.12.36 at m = 1).",
              derived=_printed_los_lines),
        Claim("4.12.37", _printed_reward, holds(_reward_test, "rewards"),
              "Reward of the dynamic boxes' softness variables, -sum_h w_h sum_f m_f, with the two variables "
              "m_1, m_2 of 4.12.36 (the printed f = 1..4 has two undefined terms).",
              corrected=lambda: -w1 * m1 - w2 * m2,
              consequence=("as printed both variables are weighted by w_1 + w_2 and the different weights of the "
                           "parallel and perpendicular walls (alpha < beta) have no effect; "
                           "uavtraj.milp.constraints.dynamic_boxes uses -w_1 m_1 - w_2 m_2.")),
    )


def example_1_costs() -> dict:
    """Example 1's printed optimal costs (4.9) and what the truncation argument says of them.

    For weights with ``p <= q`` componentwise the optimal cost of (4.8.30) is non-decreasing
    in the horizon: the first ``N`` steps of an optimal ``N + 1`` plan are a plan of horizon
    ``N`` whose cost drops the (nonnegative) terms of steps ``N + 1`` and replaces the state
    term ``q |s_N - s_f|`` by ``p |s_N - s_f| <= q |s_N - s_f|``.  ``monotone_violated``:
    the printed costs fall with ``N``, so the thesis' weights have ``p > q`` somewhere.
    """
    from uavtraj.reproduce.ch4_milp import EX1_THESIS, EX1_WEIGHTS

    c120 = EX1_THESIS[("one box", 120)]["cost"]
    c130 = EX1_THESIS[("one box", 130)]["cost"]
    return {"c120": c120, "c130": c130, "monotone_violated": c130 < c120, "weights": EX1_WEIGHTS}


def _example_1_verdict() -> Verdict:
    """4.9: the printed costs are not optima of (4.8.30) with the all-ones weights; which weights are."""
    e = example_1_costs()
    w = e["weights"]
    detail = (
        "Example 1 (4.9) prints the optimal costs 3,013,492.086 at N = 120 and 2,691,453.035 at N = 130 of the same "
        "one-box problem, but not the weights q, r, p of (4.8.30). For p <= q componentwise the optimum cannot fall "
        "as N grows: the first N steps of an optimal N + 1 plan are a plan of horizon N that drops nonnegative terms "
        "and weighs its last state by p instead of q. The printed cost falls by "
        f"{e['c120'] - e['c130']:,.3f}, so the weights are not the all-ones of Tables 4.1-4.2: the final state weighs "
        f"more than the others. The weights q = {w['q']}, r = {w['r']}, p = {w['p']} (positions only, the final "
        "position weighted 100) reproduce all three printed costs and the speed at the goal, 203.4341 m/s, to a "
        "relative 1e-8 (ex-4.9, solved to a zero gap).")
    if not e["monotone_violated"]:
        return Verdict("4.9 (Example 1, costs)", "mismatch", detail + " The printed costs do not fall with N, so the "
                       "argument does not apply.", topic="ch4_milp")
    return Verdict(
        "4.9 (Example 1, costs)", "convention",
        detail + f" Corrected form: q = {w['q']}, r = {w['r']}, p = {w['p']} for Example 1, used by ex-4.9; "
        "Tables 4.1-4.2's all-ones weights stay those of Example 2. Consequence: the thesis' remark that the states in the cost make the path below the box cheaper "
        "cannot hold either way: the problem is mirror-symmetric about y = 14 km (ex-4.9, forced-side rows).",
        printed=r"\hat J = \sum_{i=1}^{N-1} q^T \lvert s_i - s_f \rvert + \sum_{i=0}^{N-1} r^T \lvert u_i \rvert"
                r" + p^T \lvert s_N - s_f \rvert,\ "
                r"q, r, p\ \text{not printed}:\ J_{120} = 3013492.086 > J_{130} = 2691453.035",
        derived=r"q = (1, 1, 0, 0),\ r = (1, 1),\ p = (100, 100, 0, 0)",
        topic="ch4_milp")


def example_2_basin() -> dict:
    """The 1-norm basin Example 2's UAVs descend into (4.11), in km: floor, pass, depth, look-ahead.

    The boxes are the radars' squares enlarged by 10 % (4.10.3), the cost the 1-norm to the
    goal (4.8.29), the look-ahead ``v_max T`` with ``T = 10 s`` and ``v_max = 300 m/s``
    (Table 4.1); the floor is the west face of the (100, 100) box, where every UAV of our
    runs ends.
    """
    from uavtraj.milp import example_2, one_norm_basin, threat_rects

    sc = example_2()
    rects = threat_rects(sc, 1.1)
    goal = sc.vehicles[0].goal[:2]
    b = one_norm_basin([72.5, 100.0], goal, rects)
    closed = one_norm_basin([72.5, 100.0], goal, rects, closed=True)
    starts = [abs(v.start[0] - goal[0]) + abs(v.start[1] - goal[1]) for v in sc.vehicles]
    return {"floor": b.floor, "pass": b.level, "depth": b.depth, "pass_closed": closed.level,
            "passes": b.passes.tolist(), "look_ahead": 300.0 * 10.0 / 1000.0, "starts": starts}


def _example_2_verdict() -> Verdict:
    """4.11: the printed cost and horizon cannot bring Example 2's UAVs to the goal by descent."""
    e = example_2_basin()
    deep = e["depth"] > 3.0 * e["look_ahead"] and min(e["starts"]) > e["pass"]
    detail = (
        "Example 2 with the printed cost: each plan minimises the 1-norm to the goal, phi = |x - x_f| + |y - y_f| "
        f"(4.8.29), over T = 10 s, so it sees v_max T = {e['look_ahead']:g} km ahead. Among the boxes of 4.11 "
        "(enlarged by 10 %) phi has a basin west of the (100, 100) radar, open to the UAVs' side: its floor is "
        f"phi = {e['floor']:g} km on the box's west face at y = 100 km, and every free path from it to the goal rises "
        f"to phi = {e['pass']:g} km or more (passes at "
        + " and ".join(f"({x:g}, {y:g})" for x, y in e["passes"])
        + f" km, through the zero-width seams where the boxes touch; {e['pass_closed']:g} km if the seams are closed), "
        f"a depth of {e['depth']:g} km, {e['depth'] / e['look_ahead']:g} times the look-ahead "
        "(uavtraj.milp.one_norm_basin on a 0.25 km grid; the floor and passes also by hand in "
        "tests/test_milp_basin.py). The UAVs start at phi = "
        + ", ".join(f"{x:g}" for x in e["starts"])
        + " km, above the pass, and the descent of phi takes them below it. Printed form fails: the printed "
        "arrivals (856-1,286 s, fig. 4.9) need each UAV to rise that far against the printed cost, which never "
        "rewards a climb; only the slide along a wall that the minimum speed forces (a U-turn at 100 m/s takes "
        "31 s, three plans) carries a UAV uphill, and only by chance towards a pass (ex-4.11 measures it: the "
        "rows 'UAV1'-'UAV3' and 'UAV1 (alone)', each step of the latter solved to its gap).")
    if not deep:
        return Verdict("4.11 (Example 2, fig. 4.9)", "mismatch", detail + " The basin is not deeper than three "
                       "look-aheads, so the argument does not hold.", topic="ch4_milp")
    return Verdict(
        "4.11 (Example 2, fig. 4.9)", "erratum",
        detail + " Corrected form: RhcConfig(cost_to_go='visibility'), beyond the thesis, the shortest-path "
        "cost-to-go of Bellingham, Richards & How (2002), which has no basins; with it all three UAVs arrive "
        "(ex-4.11, rows '(cost-to-go)'). Consequence: the printed cost, weights (Table 4.1: q = p = [1, 1, 1, 1]) "
        "and horizon do not explain fig. 4.9 and its arrival times; the text says the other parameters 'are tuned "
        "to get the desired response', and what was tuned is not printed. The thesis itself notes the loiter: its "
        "dynamic boundaries (4.12) remove 'long time loitering of a UAV with the boundary' compared with fig. 4.9.",
        printed=r"J_p = \sum_i \lVert s_{pi} - s_{pf} \rVert_1\ (4.8.29),\ T = 10\,\mathrm{s}:"
                r"\ \text{UAVs arrive in } 856\text{-}1286\,\mathrm{s}",
        derived=(r"\varphi = \lvert x-x_f \rvert + \lvert y-y_f \rvert:\ "
                 rf"\text{{basin floor }} {e['floor']:g}\,\mathrm{{km}},\ "
                 rf"\text{{pass }} {e['pass']:g}\,\mathrm{{km}},\ \text{{depth }} {e['depth']:g}\,\mathrm{{km}}"
                 rf" \gg v_{{max}} T = {e['look_ahead']:g}\,\mathrm{{km}}"),
        topic="ch4_milp")


def check():
    """Verdicts of chapter 4's formulation, Example 1's weights (4.9) and the basin of Example 2 (4.11)."""
    return verdicts(claims()) + [_example_1_verdict(), _example_2_verdict()]
