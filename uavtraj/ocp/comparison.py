r"""Comparison paths of thesis 3.8: the straight line, the perpendicular bisector (equal powers)
and the Apollonius circle (unequal powers).

* Equal powers (3.8.1): fly the perpendicular from A to the bisector of the two radars,
  along the bisector, and the perpendicular to B (eqs. 3.8.87-3.8.96).
* Unequal powers (3.8.2): the locus of equal received power
  :math:`\alpha_1/R_1^4 = \alpha_2/R_2^4` is the circle of Apollonius with
  :math:`R_2/R_1 = (\alpha_2/\alpha_1)^{1/4}`, centre
  :math:`(r_2 - k r_1)/(1-k)` and radius :math:`\sqrt{k}\,|r_2-r_1|/|1-k|`,
  :math:`k = \sqrt{\alpha_2/\alpha_1}` (eqs. 3.8.104-3.8.105); the path joins A and B to
  their nearest points on it (eqs. 3.8.107-3.8.110) and follows the shorter arc between.

Costs are exact: the straight parts by Theorem 1 (:func:`uavtraj.exposure.polyline_exposure`),
the arc by adaptive quadrature to a relative 1e-12.

Examples
--------
>>> c = bisector_path((0, 0), (20, 0), (5, 5), (15, -5))
>>> c.waypoints.round(6).tolist(), round(c.length, 4)     # table 3.2, P = 10: l_comp = 28.2843
([[0.0, 0.0], [5.0, -5.0], [15.0, 5.0], [20.0, 0.0]], 28.2843)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from ..errors import ScenarioError
from ..exposure import polyline_exposure, radar_cost, threat_positions
from ..scenario import _count, _finite_number
from .direct import _point

__all__ = ["ComparisonPath", "straight_line", "bisector_path", "apollonius_circle", "apollonius_path",
           "comparison_path", "bisector_intercepts_printed"]


@dataclass(frozen=True)
class ComparisonPath:
    """A comparison path and its exact cost.

    Attributes
    ----------
    kind : str
        ``line``, ``bisector`` or ``apollonius``.
    waypoints : ndarray (K, 2)
        A, the intercepts, B [km].
    points : ndarray (N, 2)
        Dense polyline for drawing (the arc sampled) [km].
    length : float
        Exact length [km].
    exposure : float
        Exact exposure :math:`\\int\\sum\\alpha_k/d_k^4 dt` at speed ``v``.
    circle : tuple or None
        ``(centre (2,), radius)`` of the Apollonius circle.
    """

    kind: str
    waypoints: np.ndarray
    points: np.ndarray
    length: float
    exposure: float
    circle: tuple[np.ndarray, float] | None = None


_pt = _point  # a finite (x, y) point [km], the check shared with the direct transcription


def _polylen(p: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))


def straight_line(start: Sequence[float], goal: Sequence[float], radars: Any, strengths: Any = None,
                  speed: float = 1.0) -> ComparisonPath:
    """The straight line AB and its exact exposure."""
    wp = np.array([_pt(start, "start"), _pt(goal, "goal")])
    pos, s = threat_positions(radars, strengths, name="radars")
    return ComparisonPath("line", wp, wp, _polylen(wp), polyline_exposure(wp, pos, s, speed))


def bisector_path(start: Sequence[float], goal: Sequence[float], r1: Sequence[float], r2: Sequence[float],
                  strengths: Any = (1.0, 1.0), speed: float = 1.0) -> ComparisonPath:
    """Comparison path for equal powers: A -> bisector -> along it -> B (eqs. 3.8.87-3.8.96).

    Written with vectors (the printed slope form fails for radars at equal x or y).
    """
    a, b = _pt(start, "start"), _pt(goal, "goal")
    p1, p2 = _pt(r1, "r1"), _pt(r2, "r2")
    d = p2 - p1
    if not np.any(d):
        raise ScenarioError("the two radars coincide: there is no bisector", "r2")
    m = 0.5 * (p1 + p2)
    u = np.array([-d[1], d[0]]) / np.linalg.norm(d)
    wp = np.array([a, m + np.dot(a - m, u) * u, m + np.dot(b - m, u) * u, b])
    return ComparisonPath("bisector", wp, wp, _polylen(wp), polyline_exposure(wp, [p1, p2], strengths, speed))


def bisector_intercepts_printed(start: Sequence[float], goal: Sequence[float], r1: Sequence[float],
                                r2: Sequence[float]) -> np.ndarray:
    """The intercepts by the printed slope formulas (3.8.88, 3.8.90-3.8.91, 3.8.93-3.8.96), for checks.

    Undefined (ZeroDivisionError) when the radars share an x coordinate.
    """
    (x0, y0), (xf, yf) = _pt(start, "start"), _pt(goal, "goal")
    (x1, y1), (x2, y2) = _pt(r1, "r1"), _pt(r2, "r2")
    if x1 == x2:
        raise ZeroDivisionError("the printed slope (3.8.88) is infinite: the radars share an x coordinate")
    m = (y2 - y1) / (x2 - x1)
    xm, ym = (x1 + x2) / 2, (y1 + y2) / 2
    xi1 = (m * m * x0 + m * (ym - y0) + xm) / (m * m + 1)
    yi1 = (m * m * ym + m * (xm - x0) + y0) / (m * m + 1)
    xi2 = (m * m * xf + m * (ym - yf) + xm) / (m * m + 1)
    yi2 = (m * m * ym + m * (xm - xf) + yf) / (m * m + 1)
    return np.array([[xi1, yi1], [xi2, yi2]])


def apollonius_circle(r1: Sequence[float], r2: Sequence[float], a1: float, a2: float) -> tuple[np.ndarray, float]:
    r"""Centre and radius of the equal-power locus :math:`\alpha_1/R_1^4 = \alpha_2/R_2^4` (3.8.104-3.8.105).

    >>> c, rho = apollonius_circle((0, 0), (1, 0), 16.0, 1.0)   # R2/R1 = 1/2
    >>> c.tolist(), round(rho, 12)
    ([1.3333333333333333, 0.0], 0.666666666667)
    """
    p1, p2 = _pt(r1, "r1"), _pt(r2, "r2")
    a1 = _finite_number(a1, "a1", low=0.0, strict=True)
    a2 = _finite_number(a2, "a2", low=0.0, strict=True)
    if a1 == a2:
        raise ScenarioError("equal strengths: the locus is the perpendicular bisector (use bisector_path)",
                            "strengths")
    k = math.sqrt(a2 / a1)
    centre = (p2 - k * p1) / (1.0 - k)
    return centre, math.sqrt(k) * float(np.linalg.norm(p2 - p1)) / abs(1.0 - k)


def apollonius_path(start: Sequence[float], goal: Sequence[float], r1: Sequence[float], r2: Sequence[float],
                    a1: float, a2: float, speed: float = 1.0, n_arc: int = 400) -> ComparisonPath:
    """Comparison path for unequal powers: A -> circle -> shorter arc -> B (eqs. 3.8.97-3.8.110).

    The intercepts are the points of the circle nearest to A and B (the printed
    3.8.107-3.8.110 with the sign that keeps the path between the radars).
    """
    from scipy.integrate import quad

    a, b = _pt(start, "start"), _pt(goal, "goal")
    n_arc = _count(n_arc, "n_arc", low=2, high=10_000_000)
    speed = _finite_number(speed, "speed", low=1e-12, unit=" [km per time unit]")
    c, rho = apollonius_circle(r1, r2, a1, a2)
    radars = np.array([r1, r2], dtype=float)
    s = np.array([a1, a2], dtype=float)
    ends = []
    for name, p in (("start", a), ("goal", b)):
        v = p - c
        nv = float(np.linalg.norm(v))
        if nv == 0:
            raise ScenarioError("lies at the centre of the Apollonius circle: the nearest point is undefined", name)
        ends.append(c + rho * v / nv)
    i1, i2 = ends
    f1 = math.atan2(i1[1] - c[1], i1[0] - c[0])
    f2 = math.atan2(i2[1] - c[1], i2[0] - c[0])
    dphi = (f2 - f1 + math.pi) % (2 * math.pi) - math.pi  # shorter arc
    phi = f1 + dphi * np.linspace(0.0, 1.0, n_arc)
    arc = c + rho * np.c_[np.cos(phi), np.sin(phi)]

    def rate(t: float) -> float:
        q = c + rho * np.array([math.cos(f1 + dphi * t), math.sin(f1 + dphi * t)])
        return float(radar_cost(q, radars, s))

    arc_cost, _ = quad(rate, 0.0, 1.0, epsabs=0.0, epsrel=1e-12, limit=200)
    arc_cost *= rho * abs(dphi) / speed
    lines = polyline_exposure([a, i1], radars, s, speed) + polyline_exposure([i2, b], radars, s, speed)
    length = float(np.linalg.norm(i1 - a) + rho * abs(dphi) + np.linalg.norm(b - i2))
    pts = np.r_[[a], arc, [b]]
    return ComparisonPath("apollonius", np.array([a, i1, i2, b]), pts, length, lines + arc_cost, (c, rho))


def comparison_path(start: Sequence[float], goal: Sequence[float], r1: Sequence[float], r2: Sequence[float],
                    a1: float = 1.0, a2: float = 1.0, speed: float = 1.0) -> ComparisonPath:
    """The thesis' comparison path: bisector for ``a1 == a2``, Apollonius arc otherwise."""
    a1 = _finite_number(a1, "a1", low=0.0, strict=True)
    a2 = _finite_number(a2, "a2", low=0.0, strict=True)
    if a1 == a2:
        return bisector_path(start, goal, r1, r2, (a1, a2), speed)
    return apollonius_path(start, goal, r1, r2, a1, a2, speed)
