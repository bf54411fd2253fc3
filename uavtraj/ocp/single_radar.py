r"""Least-exposure path past one radar: the closed form of thesis 3.6 (eqs. 3.6.74-3.6.84).

A radar of strength :math:`s` sits at the origin; the path runs from
:math:`A = (R_0, 0)` to :math:`B = R_f(\cos\theta_f, \sin\theta_f)` at constant speed
:math:`v` and minimises :math:`J = \frac{s}{v}\int ds/R^4` (eq. 3.6.78).  The heading
law :math:`\dot\psi = 4v\sin(\psi-\theta)/R` (eq. 3.5.59) integrates to
:math:`\psi = 4\theta + C_1` (3.6.69) and the extremal is

.. math::

    R(\theta) = R_f\left[\frac{\sin 3\theta - (R_0/R_f)^3\sin(3\theta - 3\theta_f)}
                {\sin 3\theta_f}\right]^{1/3}        \qquad (3.6.77)

with cost :math:`J^* = s\sin 3\theta_f / (3vR_f^3\sin C_1)` (3.6.81) and
:math:`\cot C_1 = (1-\rho^3\cos 3\theta_f)/(\rho^3\sin 3\theta_f)`,
:math:`\rho = R_0/R_f` (3.6.75 with :math:`\theta_0 = 0`).

An independent view, used as a check: the exposure metric is conformal,
:math:`|dz|/|z|^4 = |dw|/3` with :math:`w = z^{-3}`, so extremals are straight lines
in the :math:`w`-plane and :math:`J^* = \frac{s}{3v}|w_B - w_A|`
(:func:`chord_cost`).  The chord avoids :math:`w = 0` (the point at infinity of the
:math:`z`-plane) exactly when :math:`3\theta_f < \pi`: for :math:`\theta_f \ge \pi/3`
no minimiser exists and the infimum :math:`\frac{s}{3v}(R_0^{-3}+R_f^{-3})`
(eq. 3.6.83) is approached only by paths that run off to infinity.

Examples
--------
>>> p = single_radar_path(1.0, 1.0, np.pi / 4)          # fig. 3.4
>>> round(p.cost, 10) == round(chord_cost(1.0, 1.0, np.pi / 4), 10)
True
>>> round(float(p.radius(np.pi / 8)), 6)                 # Theorem 2 (3.6.84) at mid-angle
1.377379
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..errors import NoSolutionError, ScenarioError
from ..scenario import NUMBER_LIMIT, _count, _finite_array, _finite_number

__all__ = ["SingleRadarPath", "single_radar_path", "chord_cost", "theorem2_radius", "infimum_cost", "POSITIVE_MIN",
           "POSITIVE_MAX"]

THETA_MAX = math.pi / 3  #: no minimiser for theta_f >= pi/3 (3.6.77, 3.6.83)


#: Distances, strengths and speeds of the closed form lie in [POSITIVE_MIN, POSITIVE_MAX]: then
#: (R0/Rf)^3 and R^-3 stay within 1e72 and nothing in eqs. 3.6.74-3.6.84 overflows.
POSITIVE_MIN, POSITIVE_MAX = 1.0 / NUMBER_LIMIT, NUMBER_LIMIT


def _positive(value: float, name: str) -> float:
    unit = " [km]" if name in ("r0", "rf") else (" [km per time unit]" if name == "speed" else "")
    try:
        return _finite_number(value, name, low=POSITIVE_MIN, limit=POSITIVE_MAX, unit=unit)
    except ScenarioError as e:
        at_radar = isinstance(value, (int, float)) and not isinstance(value, bool) and value < POSITIVE_MIN
        if name not in ("r0", "rf") or not at_radar:
            raise
        msg = str(e)[len(name) + 2:]
        raise ScenarioError(f"{msg} (an end point on the radar has infinite exposure)", name) from None


def _angle(value: float, name: str) -> float:
    return _finite_number(value, name, unit=" [rad]")


@dataclass(frozen=True)
class SingleRadarPath:
    r"""The least-exposure path past one radar (thesis 3.6).

    Attributes
    ----------
    r0, rf : float
        Distances of A and B from the radar [km].
    theta_f : float
        Angle AOB [rad], ``0 <= theta_f < pi/3``.
    strength : float
        Radar strength ``s``.
    speed : float
        Constant speed ``v`` [km per time unit].
    c1 : float
        Integration constant :math:`C_1` of eq. 3.6.69 [rad] (``nan`` for the radial
        special case ``theta_f = 0``).
    """

    r0: float
    rf: float
    theta_f: float
    strength: float = 1.0
    speed: float = 1.0
    c1: float = field(default=float("nan"))

    @property
    def radial(self) -> bool:
        """True for ``theta_f = 0``: A, O, B collinear and the path is the segment AB (fig. 3.5)."""
        return self.theta_f == 0.0

    def radius(self, theta: float | np.ndarray) -> np.ndarray:
        r"""Distance from the radar at polar angle ``theta`` [km] (eq. 3.6.76 with :math:`\theta_0 = 0`).

        Parameters
        ----------
        theta : float or ndarray
            Polar angle(s) in ``[0, theta_f]`` [rad].
        """
        th = _finite_array(theta, "theta", unit=" [rad]")
        if np.any(th < -1e-15) or np.any(th > self.theta_f + 1e-15):
            raise ScenarioError(f"must lie in [0, theta_f = {self.theta_f}]", "theta")
        if self.radial:
            raise ScenarioError("the radial path (theta_f = 0) is not a function of theta; use points()", "theta")
        rho3 = (self.r0 / self.rf) ** 3
        tf3 = 3.0 * self.theta_f
        num = np.sin(3.0 * th) - rho3 * np.sin(3.0 * th - tf3)
        return self.rf * np.cbrt(num / math.sin(tf3))

    def heading(self, theta: float | np.ndarray) -> np.ndarray:
        r"""Heading :math:`\psi = 4\theta + C_1` [rad] at polar angle ``theta`` (eq. 3.6.69)."""
        if self.radial:
            return np.zeros_like(np.asarray(theta, dtype=float)) + (0.0 if self.rf >= self.r0 else math.pi)
        return 4.0 * np.asarray(theta, dtype=float) + self.c1

    @cached_property
    def cost(self) -> float:
        r""":math:`J^* = \frac{s\sin 3\theta_f}{3vR_f^3\sin C_1}` (eq. 3.6.81); radial case
        :math:`\frac{s}{3v}|R_0^{-3}-R_f^{-3}|`."""
        k = self.strength / (3.0 * self.speed)
        if self.radial:
            return k * abs(self.r0**-3 - self.rf**-3)
        return k * math.sin(3.0 * self.theta_f) / (self.rf**3 * math.sin(self.c1))

    @cached_property
    def length(self) -> float:
        r"""Path length [km]: :math:`\int_0^{\theta_f} R/\sin(3\theta+C_1)\,d\theta` (from 3.6.80), numerically.

        The thesis gives no closed form for :math:`l^*`; adaptive quadrature to 1e-12.
        """
        if self.radial:
            return abs(self.rf - self.r0)
        from scipy.integrate import quad

        val, _ = quad(lambda t: float(self.radius(t)) / math.sin(3.0 * t + self.c1), 0.0, self.theta_f,
                      epsabs=0.0, epsrel=1e-12, limit=200)
        return float(val)

    def points(self, n: int = 200) -> np.ndarray:
        """``(n, 2)`` points of the path [km], radar at the origin, A on the positive x-axis.

        Equally spaced in polar angle (in distance for the radial case).
        """
        n = _count(n, "n", low=2, high=10_000_000)
        if self.radial:
            r = np.linspace(self.r0, self.rf, n)
            return np.c_[r, np.zeros(n)]
        th = np.linspace(0.0, self.theta_f, n)
        r = self.radius(th)
        return np.c_[r * np.cos(th), r * np.sin(th)]

    @property
    def start(self) -> np.ndarray:
        """A [km]."""
        return np.array([self.r0, 0.0])

    @property
    def goal(self) -> np.ndarray:
        """B [km]."""
        return self.rf * np.array([math.cos(self.theta_f), math.sin(self.theta_f)])


def single_radar_path(r0: float, rf: float, theta_f: float, *, strength: float = 1.0,
                      speed: float = 1.0) -> SingleRadarPath:
    r"""Least-exposure path from A to B past one radar (thesis 3.6).

    Parameters
    ----------
    r0, rf : float
        Distances of A and B from the radar [km], in ``[1e-12, 1e12]``
        (:data:`POSITIVE_MIN`, :data:`POSITIVE_MAX`).
    theta_f : float
        Angle AOB [rad] in ``[0, pi/3)``.
    strength : float
        Radar strength ``s``, in ``[1e-12, 1e12]``.
    speed : float
        Constant speed ``v`` [km per time unit], in ``[1e-12, 1e12]``.

    Returns
    -------
    SingleRadarPath

    Raises
    ------
    NoSolutionError
        For ``theta_f >= pi/3`` (no minimiser: eq. 3.6.77 is undefined and the infimum,
        eq. 3.6.83, needs paths of unbounded length); the message names the missing
        constraint.
    ScenarioError
        For distances, strength or speed that are not numbers in ``[1e-12, 1e12]``, or an
        angle outside ``[0, pi]``.

    Examples
    --------
    >>> round(single_radar_path(1.0, 2.0, 0.0).cost, 15) == round((1 - 1 / 8) / 3, 15)   # radial, fig. 3.5
    True
    >>> single_radar_path(1.0, 1.0, 1.1)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    uavtraj.errors.NoSolutionError: theta_f = 1.1 rad (63.03 deg) >= pi/3: ...
    """
    r0 = _positive(r0, "r0")
    rf = _positive(rf, "rf")
    strength = _positive(strength, "strength")
    speed = _positive(speed, "speed")
    th = _angle(theta_f, "theta_f")
    if th < 0 or th > math.pi:
        raise ScenarioError(f"must be the angle AOB in [0, pi] rad, got {theta_f!r}", "theta_f")
    if th >= THETA_MAX:
        inf = infimum_cost(r0, rf, strength=strength, speed=speed)
        raise NoSolutionError(
            f"theta_f = {th:.4g} rad ({math.degrees(th):.2f} deg) >= pi/3: no least-exposure path exists; the cost "
            f"only approaches its infimum {inf:.6g} (eq. 3.6.83) as the path runs off to infinity. Add a path-length "
            "bound or a flight-time weight q1 > 0 (eq. 3.5.34), or split the leg at a waypoint so that each part "
            "subtends less than 60 deg at the radar")
    if th == 0.0:
        return SingleRadarPath(r0, rf, 0.0, strength, speed)
    rho3 = (r0 / rf) ** 3
    s3, c3 = math.sin(3.0 * th), math.cos(3.0 * th)
    c1 = math.atan2(rho3 * s3, 1.0 - rho3 * c3)  # cot C1 = (1 - rho^3 cos 3th)/(rho^3 sin 3th), C1 in (0, pi - 3th)
    return SingleRadarPath(r0, rf, th, strength, speed, c1)


def chord_cost(r0: float, rf: float, theta_f: float, *, strength: float = 1.0, speed: float = 1.0) -> float:
    r"""Cost of the extremal by the conformal map :math:`w = z^{-3}`: :math:`\frac{s}{3v}|w_B - w_A|`.

    :math:`|w_B-w_A| = \sqrt{R_0^{-6} + R_f^{-6} - 2R_0^{-3}R_f^{-3}\cos 3\theta_f}`.  An independent
    closed form of eq. 3.6.81 (and of 3.6.83 at :math:`\theta_f = \pi/3`).

    >>> round(chord_cost(1.0, 1.0, np.pi / 3), 12) == round(infimum_cost(1.0, 1.0), 12)
    True
    """
    r0, rf, strength, speed = (_positive(v, k) for v, k in ((r0, "r0"), (rf, "rf"), (strength, "strength"),
                                                            (speed, "speed")))
    theta_f = _angle(theta_f, "theta_f")
    a, b = r0**-3, rf**-3
    return strength / (3.0 * speed) * math.sqrt(max(a * a + b * b - 2.0 * a * b * math.cos(3.0 * theta_f), 0.0))


def infimum_cost(r0: float, rf: float, *, strength: float = 1.0, speed: float = 1.0) -> float:
    r""":math:`\frac{s}{3v}(R_0^{-3} + R_f^{-3})` (eq. 3.6.83): the cost of flying radially out from A to
    infinity and back in to B, the infimum for every :math:`\theta_f \ge \pi/3`."""
    r0, rf, strength, speed = (_positive(v, k) for v, k in ((r0, "r0"), (rf, "rf"), (strength, "strength"),
                                                            (speed, "speed")))
    return strength / (3.0 * speed) * (r0**-3 + rf**-3)


def theorem2_radius(r0: float, theta_f: float, theta: float | np.ndarray) -> np.ndarray:
    r"""Theorem 2 (eq. 3.6.84): :math:`R^* = R_0\sqrt[3]{\cos(3\theta - 3\theta_f/2)/\cos(3\theta_f/2)}`
    for :math:`R_0 = R_f`."""
    r0 = _positive(r0, "r0")
    theta_f = _angle(theta_f, "theta_f")
    th = _finite_array(theta, "theta", unit=" [rad]")
    return r0 * np.cbrt(np.cos(3.0 * th - 1.5 * theta_f) / math.cos(1.5 * theta_f))
