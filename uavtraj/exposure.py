r"""Radar exposure: the ``1/d^4`` radar equation and its exact integral along polylines.

The cost rate of a UAV at distance :math:`d_k` from radar :math:`k` of strength
:math:`s_k` is :math:`\sum_k s_k / d_k^4` (thesis 3.3, "radar equation").  Along a
straight segment flown at constant speed :math:`v` the integral has a closed form
(Theorem 1, eq. 3.3.24).  The printed form is written with the slope :math:`m` of the
segment, so it fails for vertical segments, it has typos (``(1+m)`` for ``(1+m^2)``)
and it loses every significant digit when a segment passes close to a radar.  Here the
same integral is written in the segment's own frame: with the along-track coordinates
:math:`t_1 < t_2` of the end points relative to the foot of the perpendicular from the
radar, and the perpendicular distance :math:`c`,

.. math::

    \int_{t_1}^{t_2} \frac{dt}{(t^2+c^2)^2} = \frac{1}{2c^3}\Big[(\delta-\sin\delta)
    + 2\cos^2\tfrac{\sigma}{2}\,\sin\delta\Big],

where :math:`\theta_i = \arctan(t_i/c)`, :math:`\delta = \theta_2-\theta_1` and
:math:`\sigma = \theta_1+\theta_2`.  This equals the thesis' bracket
:math:`\delta + \cos\sigma\sin\delta` (eq. 3.3.24) but is a sum of non-negative terms.
When both ends lie on the same side of the foot, :math:`c^3` is divided out
analytically, so the formula stays exact down to :math:`c = 0` (where it becomes
:math:`\tfrac13(t_1^{-3}-t_2^{-3})`).  Everything works in 2D or 3D.

Every coordinate, strength and speed must be a finite number of magnitude at most
:data:`~uavtraj.scenario.NUMBER_LIMIT` (speeds at least its inverse); anything else raises
:class:`~uavtraj.errors.ScenarioError` naming the argument, so the result is never ``nan``.

Examples
--------
>>> import numpy as np
>>> # straight pass at distance 1 from a unit radar, from -inf..inf would be pi/2
>>> round(polyline_exposure([(-1e6, 1.0), (1e6, 1.0)], [(0.0, 0.0)]), 9)
1.570796327
>>> float(radar_cost([2.0, 0.0], [(0.0, 0.0)], strengths=[16.0]))
1.0
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from .errors import ScenarioError
from .scenario import NUMBER_LIMIT, _finite_array, _finite_number

__all__ = [
    "radar_cost",
    "segment_exposure",
    "polyline_exposure",
    "three_point_edge_cost",
    "weighted_edge_cost",
    "threat_positions",
    "quadrature_exposure",
    "theorem1_printed",
]


def threat_positions(threats: Any, strengths: Any = None, *, name: str = "threats") -> tuple[np.ndarray, np.ndarray]:
    """Normalise ``threats`` to ``(positions (M, D), strengths (M,))``.

    Parameters
    ----------
    threats : array_like (M, 2|3), sequence of :class:`~uavtraj.scenario.Threat`,
        :class:`~uavtraj.scenario.Scenario` or :class:`~uavtraj.scenario.ThreatArrays`
        Radar positions [km].
    strengths : array_like (M,), optional
        Radar strengths (>= 0); default: the threats' own strengths, or 1.
    name : str
        Name of the threats argument in error messages (``"radars"`` in :mod:`uavtraj.ocp`).

    Raises
    ------
    ScenarioError
        Non-finite, non-numeric or too large (see :data:`~uavtraj.scenario.NUMBER_LIMIT`)
        positions or strengths, a negative strength, a wrong shape.
    """
    from .scenario import Scenario, Threat, ThreatArrays

    own = None
    if isinstance(threats, Scenario):
        threats = threats.threat_arrays()
    if isinstance(threats, ThreatArrays):
        pos, own = threats.positions, threats.strengths
    elif isinstance(threats, (list, tuple)) and threats and all(isinstance(t, Threat) for t in threats):
        pos = np.array([t.position for t in threats], dtype=float)
        own = np.array([t.strength for t in threats], dtype=float)
    else:
        pos = _finite_array(threats, name, unit=" [km]")
        if pos.size == 0:
            pos = pos.reshape(0, 2)
    pos = np.atleast_2d(pos)
    if pos.ndim != 2 or pos.shape[1] not in (2, 3):
        raise ScenarioError(f"threat positions must have shape (M, 2) or (M, 3), got {pos.shape}", name)
    if strengths is None:
        s = own if own is not None else np.ones(len(pos))
    else:
        s = _finite_array(strengths, "strengths", low=0.0)
        try:
            s = np.broadcast_to(s, (len(pos),)).copy()
        except ValueError:
            raise ScenarioError(f"must be one number or one per threat ({len(pos)}), got shape {s.shape}",
                                "strengths") from None
    return pos, np.asarray(s, dtype=float)


def _match_dims(p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pad the 2D one of two coordinate arrays with z = 0."""
    if p.shape[-1] == q.shape[-1]:
        return p, q
    if p.shape[-1] == 2:
        p = np.concatenate([p, np.zeros(p.shape[:-1] + (1,))], axis=-1)
    else:
        q = np.concatenate([q, np.zeros(q.shape[:-1] + (1,))], axis=-1)
    return p, q


def radar_cost(points: Any, threats: Any, strengths: Any = None) -> np.ndarray:
    r"""Radar-equation cost rate :math:`\sum_k s_k / d_k^4` at points (thesis 3.3).

    Parameters
    ----------
    points : array_like (..., 2|3)
        Positions [km].
    threats, strengths
        See :func:`threat_positions`.

    Returns
    -------
    ndarray (...)
        Cost rate [km^-4]; ``inf`` at a radar.
    """
    pts = _finite_array(points, "points", dims=(2, 3), unit=" [km]")
    pos, s = threat_positions(threats, strengths)
    pts, pos = _match_dims(pts, pos)
    d2 = np.sum((pts[..., None, :] - pos) ** 2, axis=-1)
    with np.errstate(divide="ignore"):
        return np.sum(np.where(s > 0, s / d2**2, 0.0), axis=-1)


# -- stable special functions -------------------------------------------------------
_S_SERIES = (1 / 6, -1 / 120, 1 / 5040, -1 / 362880, 1 / 39916800)


def _x_minus_sin_over_x3(x: np.ndarray) -> np.ndarray:
    """(x - sin x) / x^3 for x >= 0: series below 0.1 (truncation < 1e-19), direct above."""
    x = np.asarray(x, dtype=float)
    xs = x * x
    acc = np.full_like(xs, _S_SERIES[-1])
    for c in _S_SERIES[-2::-1]:
        acc = acc * xs + c
    with np.errstate(divide="ignore", invalid="ignore"):
        direct = (x - np.sin(x)) / (xs * x)
    return np.where(x < 0.1, acc, direct)


def _sinc(x: np.ndarray) -> np.ndarray:
    """sin(x)/x with sinc(0) = 1."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(x > 0, np.sin(x) / x, 1.0)


def _same_side(a: np.ndarray, b: np.ndarray, c: np.ndarray, L: np.ndarray) -> np.ndarray:
    r"""``\int_a^b dt/(t^2+c^2)^2`` for ``0 < a <= b``, ``L = b - a``, with ``c^3`` divided out.

    With :math:`\delta = \arctan\frac{Lc}{c^2+ab}` and :math:`\varphi_{a,b} = \arctan(c/a), \arctan(c/b)`,
    the integral is :math:`\tfrac12\big[A^3 S(\delta) + 2AB^2\operatorname{sinc}\delta\big]` where
    :math:`A = \delta/c`, :math:`B = \sin\frac{\varphi_a+\varphi_b}{2}/c` and
    :math:`S(x) = (x-\sin x)/x^3`; at :math:`c = 0`, :math:`A = L/(ab)` and
    :math:`B = (1/a+1/b)/2` (the limits), giving :math:`\tfrac13(a^{-3}-b^{-3})`.
    """
    pos = c > 0
    # evaluated on whole blocks: entries outside 0 < a (straddling pairs) are overwritten later
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        den = c * c + a * b
        delta = np.arctan(L * c / den)
        A = np.where(pos, delta / c, L / den)
        m = 0.5 * (np.arctan2(c, a) + np.arctan2(c, b))
        B = np.where(pos, np.sin(m) / c, 0.5 * (1.0 / a + 1.0 / b))
        return 0.5 * A * (A * A * _x_minus_sin_over_x3(delta) + 2.0 * B * B * _sinc(delta))


def _straddle(t1: np.ndarray, t2: np.ndarray, c: np.ndarray, L: np.ndarray) -> np.ndarray:
    r"""``\int_{t1}^{t2} dt/(t^2+c^2)^2`` for ``t1 <= 0 <= t2``: :math:`D/(2c^3)`, ``inf`` at ``c = 0``.

    :math:`D = (\delta-\sin\delta) + 2\cos^2\frac{\theta_1+\theta_2}{2}\sin\delta` with
    :math:`\theta_i = \arctan(t_i/c)`: both terms are non-negative, and
    :math:`\cos^2 \ge 1/2` here, so nothing cancels.
    """
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        delta = np.arctan2(L * c, c * c + t1 * t2)
        half = np.cos(0.5 * (np.arctan2(t1, c) + np.arctan2(t2, c)))
        D = delta**3 * _x_minus_sin_over_x3(delta) + 2.0 * half * half * np.sin(delta)
        val = D / (2.0 * c**3)
    return np.where(c > 0, val, np.inf)


def _segment_integral(t1: np.ndarray, t2: np.ndarray, c: np.ndarray, L: np.ndarray) -> np.ndarray:
    r"""``\int_{t1}^{t2} dt / (t^2 + c^2)^2`` for ``t1 <= t2`` (``t2 - t1 = L``), elementwise."""
    t1, t2, c, L = np.broadcast_arrays(t1, t2, c, L)
    a = np.minimum(np.abs(t1), np.abs(t2))
    b = np.maximum(np.abs(t1), np.abs(t2))
    out = _same_side(a, b, c, L)  # valid where t1 * t2 > 0; the rest is overwritten
    cross = t1 * t2 <= 0
    if np.any(cross):
        out[cross] = _straddle(t1[cross], t2[cross], c[cross], L[cross])
    return np.where(L > 0, out, 0.0)


def _speed(speed: Any) -> float:
    return _finite_number(speed, "speed", low=1.0 / NUMBER_LIMIT, unit=" [km per time unit]")


_CHUNK = 1 << 15  # (segment, threat) pairs per block: keeps temporaries in cache


def segment_exposure(a: Any, b: Any, threats: Any, strengths: Any = None, speed: float = 1.0,
                     *, per_threat: bool = False) -> np.ndarray:
    r"""Exact exposure of straight segments ``a[i] -> b[i]`` flown at constant speed.

    .. math:: J_i = \frac{1}{v}\sum_k s_k \int_{a_i}^{b_i} \frac{ds}{d_k(s)^4}
              \qquad \text{(eqs. 3.3.21-3.3.24)}

    Parameters
    ----------
    a, b : array_like (N, 2|3)
        Segment end points [km].
    threats, strengths
        See :func:`threat_positions`.
    speed : float
        Constant speed ``v`` [km per time unit]; the result is in time units x km^-4.
    per_threat : bool
        Return the ``(N, M)`` matrix instead of its row sums.

    Returns
    -------
    ndarray (N,) or (N, M)
        Exposure; ``inf`` for a segment through (or ending at) a radar of positive
        strength; 0 for zero-length segments.
    """
    speed = _speed(speed)
    A = np.atleast_2d(_finite_array(a, "a", dims=(2, 3), unit=" [km]"))
    B = np.atleast_2d(_finite_array(b, "b", dims=(2, 3), unit=" [km]"))
    if A.shape != B.shape or A.ndim != 2:
        raise ScenarioError(f"segment ends must both have shape (N, 2|3), got {A.shape} and {B.shape}", "b")
    pos, s = threat_positions(threats, strengths)
    A, pos = _match_dims(A, pos)
    B, _ = _match_dims(B, pos)
    N, M = len(A), len(pos)
    out = np.zeros((N, M)) if per_threat else np.zeros(N)
    if N == 0 or M == 0:
        return out
    step = max(1, _CHUNK // M)
    for lo in range(0, N, step):
        sl = slice(lo, min(N, lo + step))
        J = _exposure_block(A[sl], B[sl], pos, s) / speed
        if per_threat:
            out[sl] = J
        else:
            out[sl] = J.sum(axis=1)
    return out


def _exposure_block(A: np.ndarray, B: np.ndarray, pos: np.ndarray, s: np.ndarray) -> np.ndarray:
    """(n, M) exposures at unit speed of segments A->B against radars pos."""
    D = A.shape[1]
    AB = B - A
    L = np.sqrt(np.einsum("nk,nk->n", AB, AB))
    Ls = np.where(L > 0, L, 1.0)
    u = AB / Ls[:, None]
    pa = [A[:, k, None] - pos[None, :, k] for k in range(D)]  # (n, M) each
    uk = [u[:, k, None] for k in range(D)]
    t1 = sum(pa[k] * uk[k] for k in range(D))
    # perpendicular distance = twice the area of (P, A, B) over the base L
    pb = [B[:, k, None] - pos[None, :, k] for k in range(D)]
    if D == 2:
        c = np.abs(pa[0] * pb[1] - pa[1] * pb[0]) / Ls[:, None]
    else:
        cx = pa[1] * pb[2] - pa[2] * pb[1]
        cy = pa[2] * pb[0] - pa[0] * pb[2]
        cz = pa[0] * pb[1] - pa[1] * pb[0]
        c = np.sqrt(cx * cx + cy * cy + cz * cz) / Ls[:, None]
    Lm = np.broadcast_to(L[:, None], t1.shape)
    I = _segment_integral(t1, t1 + Lm, c, Lm)
    with np.errstate(invalid="ignore"):
        return np.where(s > 0, I * s, 0.0)


def polyline_exposure(points: Any, threats: Any, strengths: Any = None, speed: float = 1.0) -> float:
    r"""Exact radar exposure of a piecewise-linear path at constant speed (Theorem 1, eq. 3.3.24).

    Parameters
    ----------
    points : array_like (N, 2|3)
        Vertices of the path [km]; N >= 1.
    threats : see :func:`threat_positions`
        Radar positions [km].
    strengths : array_like (M,), optional
        Radar strengths ``s_i`` (default 1, or the threats' own).
    speed : float
        Constant speed ``v`` [km per time unit].

    Returns
    -------
    float
        :math:`\frac{1}{v}\sum_i s_i \int ds / d_i^4`; ``inf`` when the path goes
        through a radar.

    >>> polyline_exposure([(0, 1), (0, 1)], [(0, 0)])
    0.0
    """
    pts = _finite_array(points, "points", dims=(2, 3), unit=" [km]")
    if pts.ndim != 2 or len(pts) == 0:
        raise ScenarioError(f"points must have shape (N, 2) or (N, 3) with N >= 1, got {pts.shape}", "points")
    if len(pts) == 1:
        threat_positions(threats, strengths)  # checked all the same
        _speed(speed)
        return 0.0
    return float(np.sum(segment_exposure(pts[:-1], pts[1:], threats, strengths, speed)))


def three_point_edge_cost(a: Any, b: Any, threats: Any, strengths: Any = None) -> np.ndarray:
    r"""Threat cost of Voronoi edges by the three-point rule (eq. 6.3.1).

    .. math:: J_{t,i} = L_i \sum_j s_j\left(d_{1/6,i,j}^{-4} + d_{1/2,i,j}^{-4}
              + d_{5/6,i,j}^{-4}\right)

    as printed (the thesis has no strengths: they default to 1).  Note the missing
    factor 1/3: this is three times the midpoint-rule estimate of the exact integral
    :func:`segment_exposure` (at unit speed).

    Parameters
    ----------
    a, b : array_like (N, 2|3)
        Edge end points [km].

    Returns
    -------
    ndarray (N,)
        [km^-3].
    """
    A = np.atleast_2d(_finite_array(a, "a", dims=(2, 3), unit=" [km]"))
    B = np.atleast_2d(_finite_array(b, "b", dims=(2, 3), unit=" [km]"))
    if A.shape != B.shape or A.ndim != 2:
        raise ScenarioError(f"edge ends must both have shape (N, 2|3), got {A.shape} and {B.shape}", "b")
    L = np.linalg.norm(B - A, axis=1)
    tot = np.zeros(len(A))
    for f in (1 / 6, 1 / 2, 5 / 6):
        tot += radar_cost(A + f * (B - A), threats, strengths)
    return L * tot


def weighted_edge_cost(threat_cost: Any, length: Any, k: float) -> np.ndarray:
    r"""Weighted threat + fuel cost of an edge (eqs. 6.3.2-6.3.3): :math:`k J_t + (1-k) L`.

    Parameters
    ----------
    threat_cost : array_like
        :math:`J_{t,i}` (e.g. from :func:`three_point_edge_cost`), >= 0; ``+inf`` (an edge
        through a radar) is allowed and gives an infinite cost when ``k > 0``.
    length : array_like
        :math:`J_{f,i} = L_i` [km], >= 0.
    k : float
        Weight in [0, 1].
    """
    k = _finite_number(k, "k", low=0.0)
    if k > 1.0:
        raise ScenarioError(f"must lie in [0, 1], got {k}", "k")
    J = _finite_array(threat_cost, "threat_cost", low=0.0, allow_inf=True, limit=np.inf)
    L = _finite_array(length, "length", low=0.0, unit=" [km]")
    if k == 0.0:  # 0 * inf would be nan: an infinite threat cost does not count at k = 0
        return np.zeros(np.broadcast_shapes(J.shape, L.shape)) + L
    return k * J + (1.0 - k) * L


def quadrature_exposure(points: Any, threats: Any, strengths: Any = None, speed: float = 1.0,
                        *, rtol: float = 1e-12) -> float:
    """Reference exposure by adaptive quadrature (``scipy.integrate.quad``), for checks.

    Each segment is integrated per radar, split at the foot of the perpendicular so the
    peak of the integrand is a break point.  Slow; use :func:`polyline_exposure`.

    Parameters
    ----------
    points, threats, strengths, speed
        As :func:`polyline_exposure`.
    rtol : float
        Relative tolerance asked of ``quad``.
    """
    from scipy.integrate import quad

    pts = _finite_array(points, "points", dims=(2, 3), unit=" [km]")
    speed = _speed(speed)
    rtol = _finite_number(rtol, "rtol", low=0.0, strict=True)
    pos, s = threat_positions(threats, strengths)
    pts, pos = _match_dims(pts, pos)
    total = 0.0
    for a, b in zip(pts[:-1], pts[1:]):
        L = float(np.linalg.norm(b - a))
        if L == 0:
            continue
        u = (b - a) / L
        for p, sk in zip(pos, s):
            if sk == 0:
                continue
            t1 = float(np.dot(a - p, u))
            c2 = float(np.sum((a - p - t1 * u) ** 2))

            def f(t: float) -> float:
                return 1.0 / ((t1 + t) ** 2 + c2) ** 2

            # break points at the foot and geometrically away from it (the peak has width ~c)
            foot, c = -t1, max(np.sqrt(c2), 1e-300)
            offs = c * 2.0 ** np.arange(-2, 80)
            cand = np.concatenate([[0.0, L, foot], foot - offs, foot + offs])
            cuts = np.unique(np.clip(cand, 0.0, L))
            val = sum(quad(f, lo, hi, epsabs=0.0, epsrel=rtol, limit=200)[0] for lo, hi in zip(cuts[:-1], cuts[1:]))
            total += sk * val
    return total / speed


def theorem1_printed(a: Sequence[float], b: Sequence[float], radar: Sequence[float], strength: float = 1.0,
                     speed: float = 1.0) -> float:
    r"""One segment's exposure by eq. 3.3.24 *as printed* (slope form), for comparison only.

    .. math:: J = \frac{s}{2v}\frac{(1+m^2)^{3/2}}{(c-y_i+m x_i)^3}
              \big[(\theta_2-\theta_1)+\cos(\theta_2+\theta_1)\sin(\theta_2-\theta_1)\big]

    with the typo ``(1+m)`` of :math:`\theta_2` read as ``(1+m^2)``, and the end points
    ordered so that ``x1 < x2`` (the printed form is negative otherwise).  Undefined for
    vertical segments (``x1 == x2``: division by zero) and for radars on the segment's
    line (``c - y_i + m x_i = 0``); inaccurate when the segment passes close to a radar.
    Use :func:`polyline_exposure`.
    """
    a = _finite_array(a, "a", dims=(2, 3), unit=" [km]")
    b = _finite_array(b, "b", dims=(2, 3), unit=" [km]")
    radar = _finite_array(radar, "radar", dims=(2, 3), unit=" [km]")
    strength = _finite_number(strength, "strength", low=0.0)
    speed = _speed(speed)
    (x1, y1), (x2, y2) = sorted([tuple(map(float, a[:2])), tuple(map(float, b[:2]))])
    xi, yi = map(float, radar[:2])
    if x1 == x2:
        raise ZeroDivisionError("eq. 3.3.24 is undefined for vertical segments (slope m = inf)")
    m = (y2 - y1) / (x2 - x1)
    c = y1 - m * x1
    den = c - yi + m * xi
    th1 = np.arctan((x1 * (1 + m * m) + m * c - m * yi - xi) / den)
    th2 = np.arctan((x2 * (1 + m * m) + m * c - m * yi - xi) / den)
    return float(strength / (2 * speed) * (1 + m * m) ** 1.5 / den**3
                 * ((th2 - th1) + np.cos(th2 + th1) * np.sin(th2 - th1)))
