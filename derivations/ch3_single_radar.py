r"""Single-radar exposure minimisation in closed form (thesis 3.6, eqs. 3.6.60-3.6.84).

With the radar at the origin, polar coordinates :math:`(R, \theta)` and
:math:`\psi = \theta + \alpha`, the heading law 3.5.59 becomes
:math:`d\psi = 4\,d\theta`, so :math:`\alpha = 3\theta + C_1` and
:math:`R^3 \propto \sin(3\theta + C_1)`.  We check every step, the trajectory
3.6.76 (it solves the optimality ODE and meets both end points), the cost 3.6.81
against quadrature, the limit 3.6.83 with ``sympy.limit`` and Theorem 2 (3.6.84).

The cost has a form without :math:`C_1` (derived here, not in the thesis): a law of
cosines in the reciprocal cubes of the end radii,

.. math:: J = \frac{s}{3v}\sqrt{R_0^{-6} + R_f^{-6} - 2\cos(3\theta_f)\,R_0^{-3}R_f^{-3}},

which tends to :math:`\frac{s}{3v}(R_0^{-3} + R_f^{-3})` at :math:`\theta_f = \pi/3`
(3.6.83) without the indeterminate 0/0.

The plain functions :func:`radius`, :func:`cost`, :func:`initial_heading`,
:func:`c1` and :func:`heading_rate` are the lambdified closed forms, for ties with a
numerical optimal-control solver.
"""

from __future__ import annotations

import functools

import mpmath as mp
import numpy as np
import sympy as sp

from ._claims import Claim, equal_to, holds, verdicts

__all__ = ["radius_expr", "cost_expr", "cost_law_of_cosines", "c1_expr", "radius", "cost", "cost_printed",
           "c1", "initial_heading", "heading_rate", "theorem2_radius", "claims", "check"]

th, thf, th0 = sp.symbols("theta theta_f theta_0", real=True)
r0, rf, v, s = sp.symbols("R_0 R_f v s", positive=True)
R, Rp, c1s, c2s = sp.symbols("R R' C_1 C_2", positive=True)
psi = sp.Symbol("psi", real=True)
rho3 = (r0 / rf) ** 3

_DOM = {th: (0.05, 0.9), thf: (0.1, 0.95), th0: (-0.3, 0.0), r0: (0.5, 2.0), rf: (0.5, 2.0),
        c1s: (0.2, 1.9), psi: (-3.0, 3.0)}


def radius_expr(theta_0: sp.Expr = th0) -> sp.Expr:
    """The optimal trajectory R(theta) of 3.6.76 (3.6.77 for theta_0 = 0)."""
    return rf * ((sp.sin(3 * th - 3 * theta_0) - rho3 * sp.sin(3 * th - 3 * thf)) / sp.sin(3 * thf - 3 * theta_0)) ** sp.Rational(1, 3)


def c1_expr() -> sp.Expr:
    r"""The constant :math:`C_1` of 3.6.75 for :math:`\theta_0 = 0`, on the branch with
    :math:`\sin C_1 > 0` and :math:`\sin(3\theta_f + C_1) > 0` (the path exists for
    :math:`0 < \theta_f < \pi/3`)."""
    return sp.atan2(rho3 * sp.sin(3 * thf), 1 - rho3 * sp.cos(3 * thf))


def cost_expr() -> sp.Expr:
    """The printed optimal cost 3.6.81 (theta_0 = 0), C_1 as a symbol."""
    return s * sp.sin(3 * thf) / (3 * v * rf**3 * sp.sin(c1s))


def cost_law_of_cosines() -> sp.Expr:
    """3.6.81 without C_1 (derived here): (s / 3v) sqrt(R0^-6 + Rf^-6 - 2 cos(3 theta_f) R0^-3 Rf^-3)."""
    return s / (3 * v) * sp.sqrt(r0**-6 + rf**-6 - 2 * sp.cos(3 * thf) / (r0**3 * rf**3))


def _polar_kinematics():
    """(Rdot, thetadot) of a point moving with speed v and heading psi, from x = R cos th, y = R sin th."""
    t = sp.Symbol("t")
    Rt, tht = sp.Function("R")(t), sp.Function("theta")(t)
    xx, yy = Rt * sp.cos(tht), Rt * sp.sin(tht)
    Rd, thd = sp.symbols("Rdot thetadot")
    sol = sp.solve([sp.diff(xx, t).subs({sp.diff(Rt, t): Rd, sp.diff(tht, t): thd}) - v * sp.cos(psi),
                    sp.diff(yy, t).subs({sp.diff(Rt, t): Rd, sp.diff(tht, t): thd}) - v * sp.sin(psi)],
                   [Rd, thd], dict=True)[0]
    return tuple(sp.simplify(sol[q].subs({Rt: R, tht: th})) for q in (Rd, thd))


@functools.lru_cache(maxsize=None)
def claims() -> tuple[Claim, ...]:
    Rdot, thdot = _polar_kinematics()
    from . import ch3_hamiltonian as H

    law359 = H.printed_3_5_59().subs({H.x: R * sp.cos(th), H.y: R * sp.sin(th), H.xk: 0, H.yk: 0,
                                      H.psi: psi, H.v: v})
    R372 = c2s * sp.sin(3 * th + c1s) ** sp.Rational(1, 3)

    def solves_ode(e):
        return equal_to(0, domain=_DOM)(sp.diff(e, th) - e / sp.tan(3 * th + c1s))

    def through_end(e):
        ok, note = equal_to(rf, domain=_DOM)(e.subs(th, thf))
        if not ok:
            return False, "R(theta_f) != R_f: " + note
        ok2, note2 = equal_to(0, domain=_DOM)(sp.diff(e / sp.sin(3 * th + c1s) ** sp.Rational(1, 3), th))
        return ok2, ("R(theta_f) = R_f and R / sin(3 theta + C_1)^(1/3) is constant" if ok2
                     else "not of the form 3.6.72: " + note2)

    def trajectory_test(e):
        # the family R^3 = K sin(3 theta + C) <=> (R^3)'' + 9 R^3 = 0, plus both end points
        cube = e**3
        dom = {**_DOM, th: (0.0, 0.9)}
        for ok, note in (equal_to(0, domain=dom)(sp.diff(cube, th, 2) + 9 * cube),
                         equal_to(r0, domain=dom)(e.subs(th, th0)),
                         equal_to(rf, domain=dom)(e.subs(th, thf))):
            if not ok:
                return False, note
        return True, "(R^3)'' + 9 R^3 = 0 (so R = C_2 sin(3 theta + C_1)^(1/3)), R(theta_0) = R_0, R(theta_f) = R_f"

    def cot_c1_derived():
        cC, sC = sp.symbols("cosC sinC")
        bc = sp.expand(rho3 * (sp.sin(3 * thf) * cC + sp.cos(3 * thf) * sC) - (sp.sin(3 * th0) * cC + sp.cos(3 * th0) * sC))
        return sp.solve(bc.subs(cC, sp.Symbol("k") * sC) / sC, sp.Symbol("k"))[0]

    def integrand_derived():
        Rf_ = sp.Function("R")(th)
        xx, yy = Rf_ * sp.cos(th), Rf_ * sp.sin(th)
        ds = sp.sqrt(sp.simplify(sp.diff(xx, th) ** 2 + sp.diff(yy, th) ** 2))
        return (s / v * ds / Rf_**4).subs(sp.diff(Rf_, th), Rp).subs(Rf_, R)

    def cost_by_quadrature(e):
        J = e.subs(c1s, c1_expr())
        Jf = sp.lambdify((r0, rf, thf, s, v), J, "mpmath")
        Rx = radius_expr(0)
        f = sp.lambdify((th, r0, rf, thf), sp.sqrt(Rx**2 + sp.diff(Rx, th) ** 2) / Rx**4, "mpmath")
        rng = np.random.default_rng(7)
        with mp.workdps(30):
            for _ in range(6):
                a, b, tf = (mp.mpf(float(q)) for q in (rng.uniform(0.5, 2.0), rng.uniform(0.5, 2.0),
                                                       rng.uniform(0.05, np.pi / 3 - 0.05)))
                ref = mp.quad(lambda q: f(q, a, b, tf), [0, tf / 2, tf])
                val = Jf(a, b, tf, 1, 1)
                if abs(val - ref) > mp.mpf(10) ** -20 * abs(ref):
                    return False, f"at R_0={float(a):.3f}, R_f={float(b):.3f}, theta_f={float(tf):.3f}: {mp.nstr(val, 10)} vs quadrature {mp.nstr(ref, 10)}"
        return True, ("equals 30-digit quadrature of sqrt(R^2+R'^2)/R^4 along 3.6.77 at 6 random (R_0, R_f, theta_f) "
                      "to 1e-20, with C_1 from 3.6.75")

    tanC1 = rho3 * sp.sin(3 * thf) / (1 - rho3 * sp.cos(3 * thf))
    return (
        Claim("3.6.62-3.6.65", lambda: (sp.sin(psi - th), sp.cos(psi - th)),
              equal_to(lambda: (R * thdot / v, Rdot / v), domain=_DOM),
              "sin(alpha) = R dtheta/ds and cos(alpha) = dR/ds with alpha = psi - theta, derived from "
              "x = R cos(theta), y = R sin(theta), (xdot, ydot) = v (cos psi, sin psi)."),
        Claim("3.6.66", lambda: 4 * v * sp.sin(psi - th) / R, equal_to(law359, domain=_DOM),
              "The heading law 3.5.59 (radar at the origin) in polar coordinates 3.6.60-3.6.61."),
        Claim("3.6.67-3.6.69", lambda: sp.Integer(4), equal_to(lambda: sp.simplify(law359 / thdot), domain=_DOM),
              "dpsi/dtheta = psidot / thetadot with psidot from 3.5.59 and thetadot from the polar kinematics "
              "(so psi = 4 theta + C_1, alpha = 3 theta + C_1)."),
        Claim("3.6.70-3.6.72", lambda: R372, holds(solves_ode, "dR/dtheta = R cot(3 theta + C_1)"),
              "R = C_2 sin(3 theta + C_1)^(1/3) substituted in tan(alpha) = R dtheta/dR (3.6.65, 3.6.71) with "
              "alpha = 3 theta + C_1."),
        Claim("3.6.73-3.6.74", lambda: rf * (sp.sin(3 * th + c1s) / sp.sin(3 * thf + c1s)) ** sp.Rational(1, 3),
              holds(through_end), "3.6.74 must be of the form 3.6.72 and pass through R(theta_f) = R_f."),
        Claim("3.6.75", lambda: (sp.cos(3 * th0) - rho3 * sp.cos(3 * thf)) / (rho3 * sp.sin(3 * thf) - sp.sin(3 * th0)),
              equal_to(cot_c1_derived, domain={**_DOM, th0: (-0.3, -0.05)}),
              "cot C_1 solved with sympy from the end condition (R_0/R_f)^3 sin(3 theta_f + C_1) = sin(3 theta_0 + C_1) "
              "expanded in cos C_1, sin C_1."),
        Claim("3.6.76", radius_expr, holds(trajectory_test),
              "The trajectory must satisfy the optimality ODE of 3.6.71 and meet both end points.",
              derived=radius_expr),
        Claim("3.6.77", lambda: rf * ((sp.sin(3 * th) - rho3 * sp.sin(3 * th - 3 * thf)) / sp.sin(3 * thf)) ** sp.Rational(1, 3),
              equal_to(lambda: radius_expr(0), domain=_DOM), "3.6.76 with theta_0 = 0."),
        Claim("3.6.79", lambda: s / v * sp.sqrt(R**2 + Rp) / R**4, equal_to(integrand_derived, domain={Rp: (-2.0, 2.0)}),
              "Integrand of J = int s/d^4 dt in polar coordinates: ds derived from x = R cos theta, y = R sin theta "
              "(ds^2 = R'^2 dtheta^2 + R^2 dtheta^2), dt = ds/v.",
              corrected=lambda: s / v * sp.sqrt(R**2 + Rp**2) / R**4,
              kind="transcription",
              why=("a lost exponent: 3.6.80, a few lines further on, evaluates R^2 + (dR/dtheta)^2, the same "
                   "square root, and is then put 'in (3.6.79)'; the upper limit theta_j for theta_f is another "
                   "misread letter."),
              consequence="none: 3.6.81 follows from the squared form."),
        Claim("3.6.80", lambda: R372 / sp.sin(3 * th + c1s),
              equal_to(lambda: sp.sqrt(R372**2 + sp.diff(R372, th) ** 2), domain={**_DOM, th: (0.0, 0.3)}),
              "sqrt(R^2 + R'^2) for R = C_2 sin(3 theta + C_1)^(1/3), where 0 < 3 theta + C_1 < pi."),
        Claim("3.6.81", cost_expr, holds(cost_by_quadrature),
              "The printed optimal cost compared with numeric quadrature of the cost integral along the trajectory.",
              derived=cost_law_of_cosines),
        Claim("3.6.81 (without C_1)", lambda: cost_expr().subs(c1s, c1_expr()),
              equal_to(cost_law_of_cosines, domain=_DOM),
              "3.6.81 with C_1 from 3.6.75 on the branch sin C_1 > 0 compared with the law-of-cosines form "
              "(s/3v) sqrt(R_0^-6 + R_f^-6 - 2 cos(3 theta_f)/(R_0^3 R_f^3)) derived from "
              "sin C_1 = rho^3 sin 3theta_f / |1 - rho^3 e^{3i theta_f}|, rho = R_0/R_f.",
              derived=cost_law_of_cosines),
        Claim("3.6.82 (d tan C_1 / d theta_f)",
              lambda: ((1 - rho3 * sp.cos(3 * thf)) * 3 * rho3 * sp.cos(3 * thf) - 3 * rho3**2 * sp.sin(3 * thf) ** 2)
              / (1 - rho3 * sp.cos(3 * thf)) ** 2,
              equal_to(lambda: sp.diff(tanC1, thf), domain=_DOM),
              "d/dtheta_f of tan C_1 = rho^3 sin 3theta_f / (1 - rho^3 cos 3theta_f) (3.6.75, theta_0 = 0), with sympy.diff."),
        Claim("3.6.82 (limit of dC_1/dtheta_f)", lambda: -3 * rho3 / (1 + rho3),
              equal_to(lambda: sp.limit(sp.diff(sp.atan(tanC1), thf), thf, sp.pi / 3), domain=_DOM),
              "sympy.limit of dC_1/dtheta_f as theta_f -> pi/3."),
        Claim("3.6.83", lambda: s / (3 * v) * (1 / r0**3 + 1 / rf**3),
              equal_to(lambda: sp.limit(cost_expr().subs(c1s, sp.atan(tanC1)), thf, sp.pi / 3, "-"), domain=_DOM),
              "sympy.limit of the printed 3.6.81 (C_1 from 3.6.75) as theta_f -> pi/3 from below."),
        Claim("3.6.84", lambda: r0 * (sp.cos(3 * th - 3 * thf / 2) / sp.cos(3 * thf / 2)) ** sp.Rational(1, 3),
              equal_to(lambda: radius_expr(0).subs(rf, r0), domain={**_DOM, th: (0.0, 0.9)},
                       where=lambda p: p[th] < p[thf]),
              "Theorem 2: 3.6.77 with R_f = R_0 (0 <= theta <= theta_f < pi/3)."),
    )


def check():
    """Verdicts of 3.6.62-3.6.84."""
    return verdicts(claims())


# -- numeric closed forms -------------------------------------------------------------------
@functools.lru_cache(maxsize=None)
def _fns():
    return {
        "cube": sp.lambdify((th, r0, rf, thf), (radius_expr(0) / rf) ** 3, "numpy"),
        "c1": sp.lambdify((r0, rf, thf), c1_expr(), "numpy"),
        "cost": sp.lambdify((r0, rf, thf, s, v), cost_law_of_cosines(), "numpy"),
        "cost_printed": sp.lambdify((r0, rf, thf, s, v), cost_expr().subs(c1s, c1_expr()), "numpy"),
    }


def radius(theta, r0, rf, theta_f, theta_0=0.0):
    r"""Optimal trajectory :math:`R(\theta)` against one radar at the origin (eq. 3.6.76).

    Parameters
    ----------
    theta : array_like
        Polar angle [rad], between ``theta_0`` and ``theta_f``.
    r0, rf : float
        Radii of the start and end points [km].
    theta_f, theta_0 : float
        Polar angles of the end and start points [rad];
        :math:`0 < \theta_f - \theta_0 < \pi/3` (no optimal path otherwise).

    Returns
    -------
    ndarray
        :math:`R` [km]; ``nan`` outside the range of existence.
    """
    dt = np.asarray(theta_f, dtype=float) - theta_0
    with np.errstate(invalid="ignore", divide="ignore"):
        cube = _fns()["cube"](np.asarray(theta, dtype=float) - theta_0, r0, rf, dt)
        out = rf * np.cbrt(cube)
    return np.where((dt > 0) & (dt < np.pi / 3) & (cube > 0), out, np.nan)


def c1(r0, rf, theta_f, theta_0=0.0):
    r"""The constant :math:`C_1` of :math:`\psi = 4\theta + C_1` (3.6.69, 3.6.75) [rad]."""
    return _fns()["c1"](r0, rf, np.asarray(theta_f, dtype=float) - theta_0) - 3.0 * theta_0


def initial_heading(r0, rf, theta_f, theta_0=0.0):
    r"""Heading at the start point, :math:`\psi_0 = 4\theta_0 + C_1` (3.6.69) [rad], measured from the x axis."""
    return 4.0 * theta_0 + c1(r0, rf, theta_f, theta_0)


def cost(r0, rf, theta_f, theta_0=0.0, s=1.0, v=1.0):
    r"""Optimal exposure (3.6.81, in its form without :math:`C_1`) [s/v km^-3].

    .. math:: J = \frac{s}{3v}\sqrt{R_0^{-6} + R_f^{-6} - 2\cos(3\Delta\theta)R_0^{-3}R_f^{-3}}
    """
    return _fns()["cost"](r0, rf, np.asarray(theta_f, dtype=float) - theta_0, s, v)


def cost_printed(r0, rf, theta_f, theta_0=0.0, s=1.0, v=1.0):
    """Optimal exposure by 3.6.81 as printed, with C_1 from 3.6.75 (0/0 at theta_f = pi/3)."""
    return _fns()["cost_printed"](r0, rf, np.asarray(theta_f, dtype=float) - theta_0, s, v)


def theorem2_radius(theta, r0, theta_f):
    r"""Theorem 2 (3.6.84): :math:`R_0\sqrt[3]{\cos(3\theta - 3\theta_f/2)/\cos(3\theta_f/2)}` [km]."""
    return r0 * np.cbrt(np.cos(3 * np.asarray(theta) - 1.5 * theta_f) / np.cos(1.5 * theta_f))


def heading_rate(xy, psi, v=1.0, q1=0.0, q3=1.0, radar=(0.0, 0.0)):
    r"""Optimal heading rate against one radar (3.5.58; 3.5.59 when ``q1 = 0``) [rad per time unit].

    .. math:: \dot\psi = \frac{4 q_3 v [(x-x_1)\sin\psi - (y-y_1)\cos\psi]}{d^2 (q_1 d^4 + q_3)}

    Parameters
    ----------
    xy : array_like (..., 2)
        Position [km].
    psi : array_like
        Heading [rad].
    v : float
        Speed [km per time unit].
    """
    p = np.asarray(xy, dtype=float)
    dx, dy = p[..., 0] - radar[0], p[..., 1] - radar[1]
    d2 = dx * dx + dy * dy
    return 4 * q3 * v * (dx * np.sin(psi) - dy * np.cos(psi)) / (d2 * (q1 * d2 * d2 + q3))
