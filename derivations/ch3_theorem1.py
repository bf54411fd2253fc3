r"""Theorem 1: the exposure of a straight segment to one radar (thesis 3.3, eqs. 3.3.21-3.3.24).

The cost rate of a UAV at distance :math:`d` from a radar of strength :math:`s` is
:math:`s/d^4` (the radar equation); along the line :math:`y = mx + c` the segment
integral is (3.3.23)

.. math:: J_{ij} = \int_{x_1}^{x_2} \frac{\sqrt{1+m^2}\,dx}{\big[(x-x_i)^2 + (mx+c-y_i)^2\big]^2}.

We re-derive each step of the proof (completing the square, the substitutions
:math:`X = (x+a)/c` and :math:`X = \tan\theta`) and prove the closed form by
differentiating it.  The printed theorem has ``(1+m)`` for :math:`(1+m^2)` in
:math:`\theta_2`, in :math:`b` and in intermediate lines, :math:`d_i^i` for
:math:`d_i^4`; the closed form only equals the exposure for :math:`x_1 < x_2` (the
sign flips otherwise) and is undefined for vertical segments.  The segment-frame form
used by :mod:`uavtraj.exposure` has none of these defects.

The lambdified closed forms (:func:`exposure_slope_form`, :func:`exposure_frame_form`)
are tied to :func:`uavtraj.exposure.segment_exposure` in the tests.
"""

from __future__ import annotations

import functools

import mpmath as mp
import numpy as np
import sympy as sp

from ._claims import Claim, all_of, equal_to, holds, verdicts

__all__ = ["integrand", "closed_form", "frame_form", "exposure_slope_form", "exposure_frame_form",
           "printed_exposure", "claims", "check"]

x, x1, x2, y1, y2, xi, yi, m, c = sp.symbols("x x_1 x_2 y_1 y_2 x_i y_i m c", real=True)
t, t1, t2 = sp.symbols("t t_1 t_2", real=True)
cp = sp.Symbol("c_perp", positive=True)
s, v, d = sp.symbols("s v d", positive=True)
i_ = sp.Symbol("i", real=True)  # the radar index the theorem prints as an exponent

#: LaTeX of the segment-frame form (for display)
FRAME_TEX = (r"J_{ij} = \frac{(\delta-\sin\delta) + 2\cos^2\frac{\sigma}{2}\,\sin\delta}{2c_\perp^3},\ "
             r"\delta = \theta_2-\theta_1,\ \sigma = \theta_1+\theta_2,\ \theta_k = \arctan\frac{t_k}{c_\perp}")

_DOM = {m: (-2.0, 2.0), c: (-2.0, 2.0), xi: (-2.0, 2.0), yi: (-2.0, 2.0), x: (-2.0, 2.0),
        x1: (-2.0, 2.0), x2: (-2.0, 2.0)}


def _K():
    """:math:`c - y_i + m x_i`: (1+m^2)^{1/2} times the signed distance of the radar from the line."""
    return c - yi + m * xi


def integrand(var: sp.Symbol = x) -> sp.Expr:
    """Integrand of 3.3.23 with the line y = m x + c substituted (derived: ds = sqrt(1+m^2) dx)."""
    y = m * var + c
    ds_dx = sp.sqrt(1 + sp.diff(y, var) ** 2)
    return ds_dx / ((var - xi) ** 2 + (y - yi) ** 2) ** 2


def _theta(xk: sp.Expr, one_plus: sp.Expr) -> sp.Expr:
    return sp.atan((xk * one_plus + m * c - m * yi - xi) / _K())


def closed_form(one_plus_theta2: sp.Expr | None = None) -> sp.Expr:
    r"""3.3.24 for one segment at unit strength and speed, in terms of (m, c, x_1, x_2).

    ``one_plus_theta2`` replaces the :math:`1+m^2` of :math:`\theta_2` (the theorem
    statement prints ``1+m``).
    """
    q = 1 + m**2
    th1 = _theta(x1, q)
    th2 = _theta(x2, q if one_plus_theta2 is None else one_plus_theta2)
    return q ** sp.Rational(3, 2) / (2 * _K() ** 3) * ((th2 - th1) + sp.cos(th2 + th1) * sp.sin(th2 - th1))


def frame_form(tt1: sp.Expr = t1, tt2: sp.Expr = t2, cc: sp.Expr = cp) -> sp.Expr:
    r"""The segment-frame form of :mod:`uavtraj.exposure`: with :math:`\theta_k = \arctan(t_k/c)`,
    :math:`\delta = \theta_2-\theta_1`, :math:`\sigma = \theta_1+\theta_2`,

    .. math:: \int_{t_1}^{t_2}\frac{dt}{(t^2+c^2)^2} = \frac{1}{2c^3}\big[(\delta-\sin\delta) + 2\cos^2\tfrac{\sigma}{2}\sin\delta\big].
    """
    th1, th2 = sp.atan(tt1 / cc), sp.atan(tt2 / cc)
    dl, sg = th2 - th1, th1 + th2
    return ((dl - sp.sin(dl)) + 2 * sp.cos(sg / 2) ** 2 * sp.sin(dl)) / (2 * cc**3)


def _endpoint_slope_form(ordered: bool = False) -> sp.Expr:
    """3.3.24 in terms of the end points (x1, y1), (x2, y2) and the radar (x_i, y_i)."""
    mm = (y2 - y1) / (x2 - x1)
    cc = y1 - mm * x1
    return closed_form().subs({m: mm, c: cc}, simultaneous=True)


def _endpoint_frame_form() -> sp.Expr:
    """Frame form in terms of the end points: t_k along the segment from the foot, c_perp the distance."""
    L = sp.sqrt((x2 - x1) ** 2 + (y2 - y1) ** 2)
    ux, uy = (x2 - x1) / L, (y2 - y1) / L
    tt1 = (x1 - xi) * ux + (y1 - yi) * uy
    cc = sp.Abs((x1 - xi) * (y2 - yi) - (y1 - yi) * (x2 - xi)) / L
    return frame_form(tt1, tt1 + L, cc)


# -- the reference: adaptive quadrature of ds / d^4 ------------------------------------
#: segments (x1, y1, x2, y2) against the radar at (x_i, y_i) = (0.3, -0.2): ordinary,
#: reversed (x1 > x2), vertical, and close to the radar
_SEGMENTS = ((-1.0, 0.5, 2.0, 1.3), (2.0, 1.3, -1.0, 0.5), (0.7, -1.5, 0.7, 2.0), (1.9, -0.4, -1.2, 0.9),
             (-2.0, -0.1, 1.5, -0.15))
_RADAR = (0.3, -0.2)


@functools.lru_cache(maxsize=None)
def _reference_exposure(seg: tuple[float, float, float, float]) -> mp.mpf:
    with mp.workdps(40):
        a = [mp.mpf(seg[0]), mp.mpf(seg[1])]
        b = [mp.mpf(seg[2]), mp.mpf(seg[3])]
        p = [mp.mpf(_RADAR[0]), mp.mpf(_RADAR[1])]
        L = mp.sqrt((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2)

        def f(u):
            px, py = a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])
            return L / ((px - p[0]) ** 2 + (py - p[1]) ** 2) ** 2

        # break at the foot of the perpendicular, where the integrand peaks
        foot = ((p[0] - a[0]) * (b[0] - a[0]) + (p[1] - a[1]) * (b[1] - a[1])) / L**2
        pts = [0, foot, 1] if 0 < foot < 1 else [0, 1]
        return mp.quad(f, pts)


def _matches_quadrature(expr: sp.Expr):
    fn = sp.lambdify((x1, y1, x2, y2, xi, yi), expr, "mpmath")
    for seg in _SEGMENTS:
        ref = _reference_exposure(seg)
        with mp.workdps(40):
            try:
                val = fn(*[mp.mpf(q) for q in seg], mp.mpf(_RADAR[0]), mp.mpf(_RADAR[1]))
            except ZeroDivisionError:
                return False, f"division by zero for the segment {seg[:2]} -> {seg[2:]}"
            if abs(val - ref) > mp.mpf(10) ** -25 * abs(ref):
                return False, (f"gives {mp.nstr(val, 8)} for the segment {seg[:2]} -> {seg[2:]}, "
                               f"the quadrature {mp.nstr(ref, 8)}")
    return True, (f"equals 40-digit adaptive quadrature of ds/d^4 on {len(_SEGMENTS)} segments "
                  "(forward, reversed, vertical, near the radar) to 1e-25")


# -- claims --------------------------------------------------------------------------
@functools.lru_cache(maxsize=None)
def claims() -> tuple[Claim, ...]:
    P, G, sig, Ae, pi = sp.symbols("P G sigma A_e pi", positive=True)
    q = 1 + m**2
    a_ = (m * c - m * yi - xi) / q

    def b_(one_plus):
        return (xi**2 + (c - yi) ** 2) / one_plus

    def completed(bb):
        return q ** sp.Rational(-3, 2) / (x**2 + 2 * a_ * x + bb) ** 2

    def power_law(e):
        return equal_to(sp.Integer(-4), domain={i_: (-2.0, 2.0)})(sp.simplify(d * sp.diff(e, d) / e))

    def is_integral(e):
        ok, note = equal_to(integrand(x2), domain=_DOM, symbolic=False)(sp.diff(e, x2))
        if not ok:
            return False, "d/dx_2 of the closed form is not the integrand: " + note
        ok0, note0 = equal_to(sp.Integer(0), domain=_DOM)(e.subs(x2, x1))
        if not ok0:
            return False, "the closed form does not vanish at x_2 = x_1: " + note0
        return True, ("d/dx_2 of the closed form equals the integrand of 3.3.23 at 10 random points "
                      "(40 digits) and it vanishes at x_2 = x_1")

    def frame_is_integral(e):
        th = sp.atan(t / cp)
        F = (th + sp.sin(th) * sp.cos(th)) / (2 * cp**3)
        ok, note = equal_to(1 / (t**2 + cp**2) ** 2)(sp.diff(F, t))
        if not ok:
            return False, note
        return equal_to(F.subs(t, t2) - F.subs(t, t1), domain={t1: (-2, 2), t2: (-2, 2)})(e)

    th1, th2 = sp.symbols("theta_1 theta_2", real=True)
    bracket_printed = (th2 - th1) + sp.cos(th2 + th1) * sp.sin(th2 - th1)
    bracket_def = (2 * th2 + sp.sin(2 * th2)) / 2 - (2 * th1 + sp.sin(2 * th1)) / 2  # int (1 + cos 2 theta)

    def _printed_in_frame(br):
        return br.subs({th1: sp.atan(t1 / cp), th2: sp.atan(t2 / cp)}, simultaneous=True) / (2 * cp**3)

    return (
        Claim("3.3 (radar equation)", lambda: G * sig * Ae / ((4 * pi) ** 2 * d**4),
              equal_to(lambda: (P * G / (4 * pi * d**2)) * sig * (1 / (4 * pi * d**2)) * Ae / P),
              "Received over transmitted power derived from the power density PG/(4 pi d^2) at the target, "
              "re-radiated by the cross section sigma and collected by the aperture A_e."),
        Claim("Theorem 1 (cost rate)", lambda: s / d**i_, holds(power_law, "d ln J / d ln d = -4"),
              "The theorem's cost rate must follow the radar equation, d ln J / d ln d = -4.",
              corrected=lambda: s / d**4,
              display=lambda: (r"J = \frac{\alpha_i}{d_i^{\,i}}", r"J = \frac{\alpha_i}{d_i^{4}}"),
              kind="transcription",
              why=("the exponent i is a misread 4: the paragraph just before the theorem derives the radar "
                   "equation, received over transmitted power = constant/d^4, and the first line of the proof "
                   "(3.3.21) integrates alpha_i/d_i^4."),
              consequence="none: the proof and the library use s/d^4."),
        Claim("3.3.23 (b)", lambda: completed(b_(1 + m)), equal_to(lambda: integrand(x), domain=_DOM),
              "Completing the square: the printed (1+m^2)^(-3/2) / (x^2 + 2 a x + b)^2 with the printed a, b "
              "compared with the integrand of 3.3.23 after substituting y = m x + c.",
              corrected=lambda: completed(b_(q)),
              display=lambda: (sp.Eq(sp.Symbol("b"), b_(1 + m)), sp.Eq(sp.Symbol("b"), b_(q))),
              kind="transcription",
              why=("a lost superscript 2: the line it abbreviates, and a in the same sentence, divide by 1+m^2 "
                   "(the text writes m^{j^2}, the superscripts j and 2 stacked), and b - a^2 two lines further "
                   "on divides the same b by 1+m^2; the same b also shows 'y i' for y_i, another conversion "
                   "defect."),
              consequence="none: b must be divided by 1+m^2, and the next line (b - a^2) and 3.3.24 are right."),
        Claim("3.3.23 (b - a^2)", lambda: ((c - yi + m * xi) / q) ** 2,
              equal_to(lambda: sp.expand(b_(q) - a_**2), domain=_DOM),
              "b - a^2 with the corrected b expanded and compared."),
        Claim("3.3.23 (prefactor after X = tan theta)", lambda: (1 + m) ** sp.Rational(3, 2) / _K() ** 3,
              equal_to(lambda: 1 / (q ** sp.Rational(3, 2) * (_K() / q) ** 3), domain=_DOM),
              "Prefactor after X = (x+a)/c and X = tan(theta): 1 / ((1+m^2)^(3/2) c^3) with c = K/(1+m^2), "
              "K = c^j - y_i + m x_i.",
              corrected=lambda: q ** sp.Rational(3, 2) / _K() ** 3,
              kind="transcription",
              why=("a lost superscript 2: the prefactor changes from (1+m^2) to (1+m) and back within one "
                   "four-line computation (1+m in its first, second and fourth lines, 1+m^2 in its third), and "
                   "the line before it (1/((1+m^2)^(3/2) c^3)) and the sum after it (3.3.24) have 1+m^2."),
              consequence="none: the final 3.3.24 is right."),
        Claim("3.3.24 (bracket)", lambda: bracket_printed, equal_to(bracket_def),
              "The bracket from the integral of (1 + cos 2 theta)/2: (theta_2-theta_1) + (sin 2theta_2 - sin 2theta_1)/2."),
        Claim("3.3.24", closed_form, holds(is_integral, "derivative test"),
              "The printed closed form (proof's last line, 1+m^2 in both thetas) differentiated with respect to "
              "x_2 and compared with the integrand of 3.3.23 (sympy.diff).",
              derived=lambda: closed_form()),
        Claim("Theorem 1 (statement, theta_2)", lambda: closed_form(1 + m), holds(is_integral, "derivative test"),
              "The theorem statement's closed form (theta_2 with (1+m)) differentiated with respect to x_2.",
              corrected=closed_form,
              display=lambda: (sp.Eq(sp.Symbol("theta_2"), _theta(x2, 1 + m)), sp.Eq(sp.Symbol("theta_2"), _theta(x2, q))),
              kind="transcription",
              why=("a lost superscript 2: theta_1 in the line above has x_1 (1+m^2), and the proof's own theta_2, "
                   "after 3.3.24, has x_2 (1+m^2)."),
              consequence="read literally, the statement is wrong for every sloped segment; the proof has 1+m^2."),
        Claim("3.3.24 (orientation, vertical segments)", _endpoint_slope_form, holds(_matches_quadrature),
              "3.3.24 written with the end points (m, c from 3.3.24's definitions) compared with quadrature.",
              corrected=_endpoint_frame_form,
              display=lambda: (r"J_{ij}\ \text{of 3.3.24 with}\ m = \frac{y_2-y_1}{x_2-x_1},\ c = y_1 - m x_1",
                               FRAME_TEX + r",\quad t_k = (P_k - P_i)\cdot\hat u,\ "
                               r"c_\perp = \lvert (P_1-P_i)\times(P_2-P_i)\rvert / L"),
              consequence=("the slope form is the exposure only for x_1 < x_2 (its sign flips otherwise), is "
                           "undefined for vertical segments and cancels catastrophically near the radar's line. "
                           "uavtraj.exposure.segment_exposure uses the segment-frame form (theta_k = arctan(t_k/c) "
                           "from the foot of the perpendicular), in which every term is non-negative.")),
        Claim("3.3.24 (segment-frame form)", lambda: _printed_in_frame(bracket_printed),
              holds(frame_is_integral),
              "3.3.24 in the segment's own frame (m = 0, c = perpendicular distance, theta_k = arctan(t_k/c)) "
              "compared with F(t_2) - F(t_1), F = (theta + sin theta cos theta)/(2c^3), whose derivative "
              "1/(t^2+c^2)^2 is checked with sympy.diff. Derived: the same integral as the sum of non-negative "
              "terms [(delta - sin delta) + 2cos^2(sigma/2) sin delta]/(2c^3), delta = theta_2 - theta_1, "
              "sigma = theta_1 + theta_2, used by uavtraj.exposure.",
              derived=frame_form,
              display=lambda: (r"\frac{(\theta_2-\theta_1)+\cos(\theta_2+\theta_1)\sin(\theta_2-\theta_1)}{2c_\perp^3},\ "
                               r"\theta_k = \arctan\frac{t_k}{c_\perp}", FRAME_TEX)),
    )


def check():
    """Verdicts of 3.3.21-3.3.24."""
    return verdicts(claims())


# -- numeric forms ---------------------------------------------------------------------
@functools.lru_cache(maxsize=None)
def _slope_fn():
    return sp.lambdify((x1, y1, x2, y2, xi, yi), _endpoint_slope_form(), "numpy")


@functools.lru_cache(maxsize=None)
def _frame_fn():
    return sp.lambdify((x1, y1, x2, y2, xi, yi), _endpoint_frame_form(), "numpy")


def printed_exposure(a, b, radar, strength: float = 1.0, speed: float = 1.0) -> np.ndarray:
    r"""Eq. 3.3.24 exactly as printed in the proof (slope form, no reordering).

    Negative when ``a[0] > b[0]``; undefined (division by zero) for vertical segments.

    Parameters
    ----------
    a, b : array_like (..., 2)
        Segment end points [km].
    radar : array_like (2,)
        Radar position [km].
    strength, speed : float
        Radar strength and UAV speed.
    """
    a, b, r = (np.asarray(q, dtype=float) for q in (a, b, radar))
    with np.errstate(divide="ignore", invalid="ignore"):
        return strength / speed * _slope_fn()(a[..., 0], a[..., 1], b[..., 0], b[..., 1], r[..., 0], r[..., 1])


def exposure_slope_form(a, b, radar, strength: float = 1.0, speed: float = 1.0) -> np.ndarray:
    r"""Corrected 3.3.24 (slope form with :math:`1+m^2`, end points ordered so that :math:`x_1 < x_2`).

    Undefined for vertical segments; inaccurate when the radar is near the segment's line.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    swap = a[..., :1] > b[..., :1]
    lo, hi = np.where(swap, b, a), np.where(swap, a, b)
    return printed_exposure(lo, hi, radar, strength, speed)


def exposure_frame_form(a, b, radar, strength: float = 1.0, speed: float = 1.0) -> np.ndarray:
    """The segment-frame form (any orientation, vertical segments), lambdified from :func:`frame_form`."""
    a, b, r = (np.asarray(q, dtype=float) for q in (a, b, radar))
    with np.errstate(divide="ignore", invalid="ignore"):
        return strength / speed * _frame_fn()(a[..., 0], a[..., 1], b[..., 0], b[..., 1], r[..., 0], r[..., 1])
