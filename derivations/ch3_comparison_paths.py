r"""Comparison paths between two radars (thesis 3.7-3.8, eqs. 3.7.86 and 3.8.87-3.8.110).

For equal radars the comparison path runs along the perpendicular bisector of the
radars, joined to the end points by perpendiculars (3.8.89-3.8.96).  For unequal
strengths the locus of equal received power :math:`\alpha_1/R_1^4 = \alpha_2/R_2^4` is
an Apollonius circle (3.8.102, 3.8.104-3.8.105); the path joins the end points to it
along the shortest lines (3.8.106-3.8.110).  We derive the intercepts with
``sympy.solve`` and the circle by completing the square.

:func:`bisector_intercepts`, :func:`apollonius_circle` and :func:`circle_intercepts`
are the lambdified results, for ties with the numeric comparison-path code.
"""

from __future__ import annotations

import functools

import numpy as np
import sympy as sp

from ._claims import Claim, all_of, equal_to, holds, sample_points, verdicts

__all__ = ["bisector_intercepts", "apollonius_circle", "circle_intercepts", "claims", "check"]

x, y, x0, y0, xf, yf, x1, y1, x2, y2, phi = sp.symbols("x y x_0 y_0 x_f y_f x_1 y_1 x_2 y_2 phi", real=True)
a1, a2, d1, d2 = sp.symbols("alpha_1 alpha_2 d_1 d_2", positive=True)
w = sp.sqrt(a2 / a1)
D = sp.sqrt((x2 - x1) ** 2 + (y2 - y1) ** 2)
m = (y2 - y1) / (x2 - x1)
xm, ym = (x1 + x2) / 2, (y1 + y2) / 2

#: alpha_1 > alpha_2 (the thesis' case 2/1): the circle bends round radar 2
_DOM = {a1: (1.3, 2.2), a2: (0.3, 1.0), phi: (-3.0, 3.0)}


def _perpendicular_intercept(px: sp.Expr, py: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """Foot of the perpendicular from (px, py) on the bisector 3.8.89, with sympy.solve."""
    ybis = -(x - xm) / m + ym
    ytil = m * (x - px) + py  # 3.8.92: slope m is perpendicular to the bisector's -1/m
    e = ytil - ybis  # linear in x
    xs = sp.cancel(-e.subs(x, 0) / sp.diff(e, x))
    return xs, sp.cancel(ytil.subs(x, xs))


def _completed_square(sign: int) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Centre and squared radius of sqrt(a1)|P-X2|^2 = sign sqrt(a2)|P-X1|^2, by completing the square."""
    k = sign * w
    poly = sp.expand(((x - x2) ** 2 + (y - y2) ** 2) - k * ((x - x1) ** 2 + (y - y1) ** 2))
    lead = poly.coeff(x, 2)
    cx = -poly.coeff(x, 1) / (2 * lead)
    cy = -poly.coeff(y, 1) / (2 * lead)
    const = poly.subs({x: 0, y: 0}) / lead
    return cx, cy, cx**2 + cy**2 - const


def _centre() -> tuple[sp.Expr, sp.Expr]:
    return (x2 - w * x1) / (1 - w), (y2 - w * y1) / (1 - w)


def _radius_printed() -> sp.Expr:
    return sp.sqrt(w) / (1 - w) * D


def _nearest_on_circle(px: sp.Expr, py: sp.Expr, r: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    cx, cy = _centre()
    n = sp.sqrt((cx - px) ** 2 + (cy - py) ** 2)
    return cx + r * (px - cx) / n, cy + r * (py - cy) / n


def _printed_3_8_107(px: sp.Expr, py: sp.Expr, numerator: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    cx, cy = _centre()
    n = sp.sqrt((cx - px) ** 2 + (cy - py) ** 2)
    return cx - numerator * (cx - px) / n, cy - numerator * (cy - py) / n


def _intercept_display(px: sp.Expr, py: sp.Expr, printed_3_8_109: bool = False) -> sp.Matrix:
    """The intercept with k = sqrt(alpha_2/alpha_1), the centre (c_x, c_y) and D = |X_2 - X_1| as symbols."""
    kk, cx, cy, DD = sp.symbols("k c_x c_y D", positive=True)
    n = sp.sqrt((cx - px) ** 2 + (cy - py) ** 2)
    num = sp.sqrt(kk) * sp.sqrt(1 - kk) * DD if printed_3_8_109 else sp.sqrt(kk) * DD / (1 - kk)
    return sp.Matrix([cx - num * (cx - px) / n, cy - num * (cy - py) / n])


@functools.lru_cache(maxsize=None)
def claims() -> tuple[Claim, ...]:
    def on_locus(e):
        cx, cy, r2 = e
        Px, Py = cx + sp.sqrt(r2) * sp.cos(phi), cy + sp.sqrt(r2) * sp.sin(phi)
        locus = sp.sqrt(a1) * ((Px - x2) ** 2 + (Py - y2) ** 2) - sp.sqrt(a2) * ((Px - x1) ** 2 + (Py - y1) ** 2)
        return equal_to(0, domain=_DOM, symbolic=False)(locus)

    def positive_radius(e):
        # the radius is the positive square root of the squared radius found by completing the square
        r2 = _completed_square(+1)[2]
        return equal_to(sp.sqrt(r2), domain={a1: (0.3, 2.2), a2: (0.3, 2.2)}, n=12, symbolic=False)(e)

    def equidistant(e):
        return equal_to(0)(sp.expand((x - x1) ** 2 + (e - y1) ** 2 - (x - x2) ** 2 - (e - y2) ** 2))

    def line_through_centre(e):
        cx, cy = _centre()
        return equal_to(cy, domain=_DOM)(e.subs(x, cx))

    k = sp.sqrt(w)
    return (
        Claim("3.7.86", lambda: a1 / d1 + a2 / d2, equal_to(lambda: a1 / d1**4 + a2 / d2**4),
              "Integrand of the two-radar index: the received power 3.7.85 (P_t/d^4) summed over both radars.",
              corrected=lambda: a1 / d1**4 + a2 / d2**4,
              kind="transcription",
              why=("a lost exponent 4 on d_1(t) and d_2(t): the section opens with the received power of each radar, "
                   "3.7.85, P_r = P_t/d^4, just above, and every other cost of the chapter (3.3.21, 3.6.78) has "
                   "d^4."),
              consequence=("none: the tables use 1/d^4 (the text also refers to a non-existent eq. 3.3.25 for the "
                           "discrete cost, meaning the unnumbered multi-radar remark after 3.3.24).")),
        Claim("3.8.89-3.8.91", lambda: -(x - xm) / m + ym, holds(equidistant, "equidistance"),
              "Every point (x, y_perp(x)) of the printed bisector must be equidistant from both radars "
              "(|P-X_1|^2 - |P-X_2|^2 expanded to 0)."),
        Claim("3.8.93-3.8.94",
              lambda: ((m**2 * x0 + m * (ym - y0) + xm) / (m**2 + 1), (m**2 * ym + m * (xm - x0) + y0) / (m**2 + 1)),
              equal_to(lambda: _perpendicular_intercept(x0, y0)),
              "Intersection of the perpendicular 3.8.92 from (x_0, y_0) with the bisector 3.8.89, solved (linear in x)."),
        Claim("3.8.95-3.8.96",
              lambda: ((m**2 * xf + m * (ym - yf) + xm) / (m**2 + 1), (m**2 * ym + m * (xm - xf) + yf) / (m**2 + 1)),
              equal_to(lambda: _perpendicular_intercept(xf, yf)),
              "Intersection of the perpendicular from (x_f, y_f) with the bisector, solved (linear in x)."),
        Claim("3.8.102, 3.8.104", lambda: (*_centre(), _radius_printed() ** 2),
              all_of(equal_to(lambda: _completed_square(+1), domain=_DOM), holds(on_locus, "locus")),
              "Centre and squared radius from completing the square in sqrt(alpha_1)|P-X_2|^2 = +sqrt(alpha_2)|P-X_1|^2 "
              "(3.8.101); every point c + r(cos phi, sin phi) checked to lie on the equal-power locus.",
              derived=lambda: _completed_square(+1)),
        Claim("3.8.105 (sign of the radius)", _radius_printed, holds(positive_radius),
              "The radius must be the positive root of the squared radius from completing the square, for either "
              "strength larger (12 random (alpha_1, alpha_2)).",
              corrected=lambda: k / sp.Abs(1 - w) * D, kind="convention",
              consequence=("the printed radius is negative when alpha_2 > alpha_1: the thesis labels the radars so "
                           "that alpha_1 > alpha_2 (its ratio 2/1); for alpha_1 = alpha_2 the circle degenerates to "
                           "the bisector of 3.8.1.")),
        Claim("3.8.103", lambda: ((x2 + w * x1) / (1 + w), (y2 + w * y1) / (1 + w), (sp.I * k / (1 + w) * D) ** 2),
              equal_to(lambda: _completed_square(-1), domain=_DOM),
              "Completing the square with the minus sign of 3.8.101: the squared radius is -sqrt(a2/a1) D^2/(1+sqrt(a2/a1))^2 "
              "< 0, so this branch has no real points."),
        Claim("3.8.106", lambda: y0 + (y2 - w * y1 - y0 * (1 - w)) / (x2 - w * x1 - x0 * (1 - w)) * (x - x0),
              holds(line_through_centre, "through the centre"),
              "The line from (x_0, y_0) must pass through the centre 3.8.104."),
        Claim("3.8.107-3.8.108", lambda: _printed_3_8_107(x0, y0, _radius_printed()),
              equal_to(lambda: _nearest_on_circle(x0, y0, _radius_printed()), domain=_DOM),
              "Nearest point of the circle to (x_0, y_0): c + r (P_0 - c)/|P_0 - c| (alpha_1 > alpha_2, r > 0). Shown with "
              "k = sqrt(alpha_2/alpha_1), centre (c_x, c_y) of 3.8.104 and D = |X_2 - X_1|.",
              display=lambda: (_intercept_display(x0, y0),) * 2),
        Claim("3.8.109-3.8.110", lambda: _printed_3_8_107(xf, yf, k * sp.sqrt(1 - w) * D),
              equal_to(lambda: _nearest_on_circle(xf, yf, _radius_printed()), domain=_DOM),
              "Nearest point of the circle to (x_f, y_f): c + r (P_f - c)/|P_f - c|. Shown with k = sqrt(alpha_2/alpha_1), "
              "centre (c_x, c_y) and D = |X_2 - X_1|.",
              corrected=lambda: _printed_3_8_107(xf, yf, _radius_printed()),
              display=lambda: (_intercept_display(xf, yf, True), _intercept_display(xf, yf)),
              kind="transcription",
              why=("a fraction read as a product: the text introduces the intercept as 'similarly' to the one "
                   "from the start point, and that one (3.8.107-3.8.108) and the radius (3.8.105) have "
                   "sqrt(sqrt(a2/a1))/(1-sqrt(a2/a1)) D, the bar of the fraction here read as the bar of a square "
                   "root; the same equations show other conversion defects (sqrt(a2/a2) in 3.8.109, "
                   "sqrt(a1/a1) in 3.8.108 and 3.8.110)."),
              consequence=("read literally, the intercept scales the direction by sqrt(sqrt(a2/a1)) sqrt(1-sqrt(a2/a1)) "
                           "D instead of the radius sqrt(sqrt(a2/a1)) D/(1-sqrt(a2/a1)), and the point is not on the "
                           "circle; uavtraj.ocp.comparison joins both end points to the circle with the radius of "
                           "3.8.105.")),
    )


def check():
    """Verdicts of 3.7.86 and 3.8.89-3.8.110."""
    return verdicts(claims())


# -- numeric forms -------------------------------------------------------------------------
@functools.lru_cache(maxsize=None)
def _fns():
    args = (x0, y0, xf, yf, x1, y1, x2, y2)
    i1, i2 = _perpendicular_intercept(x0, y0), _perpendicular_intercept(xf, yf)
    r = sp.sqrt(w) / sp.Abs(1 - w) * D
    return (sp.lambdify(args, [*i1, *i2], "numpy"),
            sp.lambdify((x1, y1, x2, y2, a1, a2), [*_centre(), r], "numpy"))


def bisector_intercepts(p0, pf, r1, r2):
    """Intercepts (3.8.93-3.8.96) of the equal-power comparison path with the radars' bisector.

    Parameters
    ----------
    p0, pf : array_like (2,)
        Start and end points [km].
    r1, r2 : array_like (2,)
        Radar positions [km] (not on a horizontal or vertical line: the printed form uses the slope).

    Returns
    -------
    ndarray (2, 2)
        ``[(x_i1, y_i1), (x_i2, y_i2)]`` [km].
    """
    vals = _fns()[0](*p0, *pf, *r1, *r2)
    return np.array(vals, dtype=float).reshape(2, 2)


def apollonius_circle(r1, r2, alpha1, alpha2):
    """Centre and radius (3.8.104-3.8.105, radius taken positive) of the equal-power circle [km]."""
    cx, cy, r = _fns()[1](*r1, *r2, alpha1, alpha2)
    return np.array([cx, cy], dtype=float), float(r)


def circle_intercepts(p0, pf, r1, r2, alpha1, alpha2):
    """Nearest points of the equal-power circle to the start and end points (3.8.107-3.8.110, corrected) [km]."""
    c, r = apollonius_circle(r1, r2, alpha1, alpha2)
    out = []
    for p in (np.asarray(p0, dtype=float), np.asarray(pf, dtype=float)):
        u = p - c
        out.append(c + r * u / np.linalg.norm(u))
    return np.array(out)
