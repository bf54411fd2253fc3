r"""Loiter (parking) circles, their boxes and the conflict area (thesis 7.3-7.4, eqs. 7.4.1-7.4.10).

A plan ends at :math:`p_T` with velocity :math:`\vec v_T`; the UAV then parks on the right
or the left circle tangent to :math:`\vec v_T` at :math:`p_T`.  With
:math:`\vec v_T^\perp = (-\dot y_T, \dot x_T)` the circle points are (7.4.5-7.4.8)

.. math::
    x^{right}_\theta &= x_T - c\,\dot y_T(\cos\theta-1) - c\,\dot x_T\sin\theta, &
    y^{right}_\theta &= y_T + c\,\dot x_T(\cos\theta-1) - c\,\dot y_T\sin\theta,\\
    x^{left}_\theta &= x_T + c\,\dot y_T(\cos\theta-1) + c\,\dot x_T\sin\theta, &
    y^{left}_\theta &= y_T - c\,\dot x_T(\cos\theta-1) + c\,\dot y_T\sin\theta,

where the thesis writes :math:`c = v_T/F_c` (radius :math:`R = v_T^2/F_c`, eq. 7.4.2).

**The coefficient must be a constant.**  In 7.4.9-7.4.10 the circle points enter a MILP
whose variables are :math:`x_T, y_T, \dot x_T, \dot y_T`; with :math:`c = |v_T|/F_c` the
rows would be nonlinear.  We take :math:`c = v_{max}/F_c` [s]: the circle at terminal speed
:math:`|v_T|` has radius :math:`c|v_T| \le r_{max} = v_{max}^2/F_c` and needs the
centripetal acceleration :math:`|v_T|^2/(c|v_T|) = F_c|v_T|/v_{max} \le F_c`, so every
terminal state has a flyable loiter circle and the rows stay linear.  The angular rate on
the circle is :math:`1/c` whatever the speed.

**Conflict area (7.3, corrected).**  The printed radius
:math:`\sqrt{(T\Delta t v_{max})^2 + 4r_{max}^2}` is smaller than the reach of a straight run
ending in its loiter circle (``derivations/ch7_loiter.py`` shows a counterexample);
:func:`conflict_radius` uses the sound :math:`T\Delta t\,v_{max} + 2r_{max}`.

Units: positions [km], velocities [km/s] in this module (the MILP's units), times [s].

Examples
--------
>>> import numpy as np
>>> c = loiter_coefficient(300.0, 10.0)          # v_max [m/s], F_c [m/s^2] -> c [s]
>>> c
30.0
>>> centre = loiter_centre([0.0, 0.0], [0.2, 0.0], c, "right")   # flying east at 200 m/s
>>> centre.round(6).tolist()                      # the right circle lies to the south, R = 6 km
[0.0, -6.0]
>>> [round(float(v), 6) for v in loiter_box([0.0, 0.0], [0.2, 0.0], c, "right")]
[-6.0, 6.0, -12.0, 0.0]
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import ScenarioError

__all__ = [
    "SIDES",
    "loiter_coefficient",
    "loiter_centre",
    "loiter_points",
    "loiter_box",
    "loiter_state",
    "arc_margin",
    "conflict_radius",
    "conflict_radius_printed",
    "type1_half_side",
    "speed_bound",
]

SIDES = ("right", "left")


def _side_sign(side: str) -> float:
    if side not in SIDES:
        raise ScenarioError(f"must be 'right' or 'left', got {side!r}", "side")
    return 1.0 if side == "right" else -1.0


def loiter_coefficient(v_max: float, F_c: float) -> float:
    r"""The constant :math:`c = v_{max}/F_c` [s] that replaces :math:`v_T/F_c` of 7.4.2-7.4.10.

    Parameters
    ----------
    v_max : float
        Largest speed [m/s].
    F_c : float
        Largest centripetal acceleration of the unit-mass UAV [m/s^2].
    """
    if not (v_max > 0 and F_c > 0):
        raise ScenarioError(f"v_max and F_c must be > 0, got {v_max}, {F_c}", "F_c")
    return float(v_max) / float(F_c)


def loiter_centre(p_T: Any, v_T: Any, c: float, side: str = "right") -> np.ndarray:
    r"""Centre :math:`p_T \mp c\,\vec v_T^\perp` of the right / left circle (7.4.2) [km].

    Parameters
    ----------
    p_T : array_like (..., 2)
        Terminal position [km].
    v_T : array_like (..., 2)
        Terminal velocity [km/s].
    c : float
        :func:`loiter_coefficient` [s].
    side : {"right", "left"}
    """
    p = np.asarray(p_T, dtype=float)
    v = np.asarray(v_T, dtype=float)
    perp = np.stack([-v[..., 1], v[..., 0]], axis=-1)
    return p - _side_sign(side) * c * perp


def loiter_points(p_T: Any, v_T: Any, c: float, theta: Any, side: str = "right") -> np.ndarray:
    r"""Points at angles ``theta`` on the right / left circle (eqs. 7.4.5-7.4.8) [km].

    Returns
    -------
    ndarray (..., len(theta), 2)
        For ``p_T, v_T`` of shape (..., 2).
    """
    p = np.asarray(p_T, dtype=float)[..., None, :]
    v = np.asarray(v_T, dtype=float)[..., None, :]
    th = np.asarray(theta, dtype=float)
    s = _side_sign(side)
    cm, sn = np.cos(th) - 1.0, np.sin(th)
    x = p[..., 0] - s * c * v[..., 1] * cm - s * c * v[..., 0] * sn
    y = p[..., 1] + s * c * v[..., 0] * cm - s * c * v[..., 1] * sn
    return np.stack([x, y], axis=-1)


def loiter_box(p_T: Any, v_T: Any, c: float, side: str = "right") -> np.ndarray:
    """Axis-aligned square ``(xmin, xmax, ymin, ymax)`` [km] tight around the circle (type 2, 7.4.2)."""
    ctr = loiter_centre(p_T, v_T, c, side)
    R = c * np.linalg.norm(np.asarray(v_T, dtype=float), axis=-1)
    return np.stack([ctr[..., 0] - R, ctr[..., 0] + R, ctr[..., 1] - R, ctr[..., 1] + R], axis=-1)


def loiter_state(p_T: Any, v_T: Any, c: float, side: str, tau: Any) -> tuple[np.ndarray, np.ndarray]:
    r"""Position [km] and velocity [km/s] ``tau`` seconds after entering the circle.

    The right circle is flown clockwise (a right turn), the left one anticlockwise, at the
    terminal speed and the angular rate :math:`1/c`.

    Parameters
    ----------
    p_T, v_T : array_like (2,)
    c : float
    side : {"right", "left"}
    tau : array_like
        Times since the start of the loiter [s].

    Returns
    -------
    (positions (..., 2), velocities (..., 2))
    """
    p = np.asarray(p_T, dtype=float)
    v = np.asarray(v_T, dtype=float)
    ctr = loiter_centre(p, v, c, side)
    tau = np.asarray(tau, dtype=float)
    ang = -_side_sign(side) * tau / c  # clockwise for the right circle
    r0 = p - ctr
    cs, sn = np.cos(ang)[..., None], np.sin(ang)[..., None]
    rot = lambda w: np.concatenate([cs * w[0] - sn * w[1], sn * w[0] + cs * w[1]], axis=-1)  # noqa: E731
    return ctr + rot(r0), rot(v)


def arc_margin(radius: Any, n_points: int) -> np.ndarray:
    r"""Largest distance from a point of a circle to the nearest of ``n_points`` equally
    spaced samples, :math:`2R\sin(\pi/(2N_P))` [km] (the "continuous segments" of 7.4.2)."""
    if n_points < 3:
        raise ScenarioError(f"must be >= 3, got {n_points}", "n_loiter_points")
    return 2.0 * np.asarray(radius, dtype=float) * np.sin(np.pi / (2.0 * n_points))


def speed_bound(v_max: float, n_sides: int) -> float:
    r"""Largest speed the polygon of eq. 4.5.12 admits, :math:`v_{max}/\cos(\pi/N_C)`."""
    return float(v_max) / np.cos(np.pi / n_sides)


def conflict_radius(horizon: int, dt: float, v_max: float, r_max: float) -> float:
    r"""Radius of the conflict area :math:`\mathcal A_i`: :math:`T\Delta t\,v_{max} + 2r_{max}` [km] (7.3, corrected).

    Parameters
    ----------
    horizon : int
        Steps ``T`` of a plan.
    dt : float
        Step [s].
    v_max : float
        Largest speed [km/s].
    r_max : float
        Largest loiter radius [km].

    >>> round(conflict_radius(5, 5.0, 0.3, 9.0), 6)
    25.5
    """
    return horizon * dt * v_max + 2.0 * r_max


def conflict_radius_printed(horizon: int, dt: float, v_max: float, r_max: float) -> float:
    r"""The printed radius :math:`\sqrt{(T\Delta t v_{max})^2 + 4r_{max}^2}` [km] (7.3), for comparison."""
    return float(np.hypot(horizon * dt * v_max, 2.0 * r_max))


def type1_half_side(v_max: float, dt: float, d_safe: float) -> float:
    r"""Half side :math:`d_s/2 = \max(v_{max}\Delta t, d_{safe}) + v_{max}\Delta t` of a type-1 square (7.4.1) [km].

    If two UAVs sample their positions at the same instants, fly at most ``v_max`` and
    are at least ``d_s/2`` apart in the max-norm at every sample, they are at least
    ``d_safe`` apart at every instant: at any time each is within ``v_max dt / 2`` of its
    position at the nearer sample.

    >>> type1_half_side(0.3, 5.0, 1.0)
    3.0
    """
    step = v_max * dt
    return max(step, d_safe) + step
