r"""Probabilistic risk model of thesis chapter 5.2 (eqs. 5.2.2-5.2.7).

All functions are vectorised: points of shape ``(..., 3)`` [km] against ``M`` threats
give arrays of shape ``(..., M)`` (per threat) or ``(...)`` (combined).  Threats may be
a :class:`~uavtraj.scenario.Scenario`, a sequence of
:class:`~uavtraj.scenario.Threat` or :class:`~uavtraj.scenario.ThreatArrays`; with a
time ``t`` [s] the moving, shrinking and pop-up threats of 5.7 are evaluated at that
instant.

Inputs: every position, height, distance, time and parameter must be a finite number (not
a boolean, not a string) of magnitude at most :data:`~uavtraj.scenario.NUMBER_LIMIT`;
anything else raises :class:`~uavtraj.errors.ScenarioError` naming the argument, so a
``nan`` never comes back as a probability.

Distances: ``d`` in (5.2.2) is the slant range from the radar to the UAV and ``h`` the
UAV's height above the radar, so ``arcsin(h/d)`` is the elevation angle (computed as
``arctan2(h, ground range)``, which is the same for ``d > 0`` and defined at ``d = 0``).

Examples
--------
>>> float(soft_step(5.0, 5.0, 1.0))
0.5
>>> from uavtraj.scenario import Threat
>>> p = overall_risk([[0.0, 30.0, 2.0]], [Threat((0.0, 0.0, 0.0), 27.0)])
>>> 0.0 < float(p[0]) < 1.0
True
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from .errors import ScenarioError
from .scenario import Scenario, Threat, ThreatArrays, _finite_array, _finite_number

__all__ = [
    "RiskModel",
    "soft_step",
    "hit_probability",
    "destruction_probability",
    "crash_probability",
    "survival_risk",
    "collision_probability",
    "overall_risk",
    "as_threat_arrays",
]


@dataclass(frozen=True)
class RiskModel:
    r"""Parameters of the chapter-5 risk model.

    Parameters
    ----------
    sk1, sk2 : float
        Softness of the outer (range) and inner (0.1 R) steps of eq. 5.2.2 [km], as
        printed for the long-range SAM of fig. 5.2 (R = 65 km: 12 and 2.4).
    sk3 : float
        Softness of the elevation step of eq. 5.2.2 [rad] (fig. 5.2: 0.1).
    reference_range : float
        Range at which ``sk1, sk2`` hold [km] (65 km, fig. 5.2).
    scale_softness : bool
        Scale ``sk1, sk2`` by ``R / reference_range`` for each SAM.  The thesis gives the
        softness only for the 65 km SAM; a 7 km SAM with a 12 km soft edge would have no
        edge at all, so by default the softness is a fixed fraction of the range.
    inner_fraction : float
        The ``0.1`` of ``softStep(d, 0.1 R, sk2)`` (eq. 5.2.2).
    gamma : float
        Lower coverage angle of the radar :math:`\gamma` [rad] (not printed; default 0).
    h_cr, s_cr : float
        Critical height and softness of the crash probability (eq. 5.2.5) [km]; fig. 5.3
        uses h_tree = 20 m and s = 1, 2, 3 m.
    h_sur, s_sur : float or None
        Height above which the fuel ("survival") penalty of 5.2.2 rises, and its softness
        [km]; ``None`` switches it off (the thesis gives no numbers).
    d_co, s_co : float
        Safety distance and softness of the collision probability (eq. 5.2.6) [km].
    """

    sk1: float = 12.0
    sk2: float = 2.4
    sk3: float = 0.1
    reference_range: float = 65.0
    scale_softness: bool = True
    inner_fraction: float = 0.1
    gamma: float = 0.0
    h_cr: float = 0.02
    s_cr: float = 0.002
    h_sur: float | None = None
    s_sur: float = 1.0
    d_co: float = 1.0
    s_co: float = 0.2

    def __post_init__(self) -> None:
        for name in ("sk1", "sk2", "sk3", "s_cr", "s_sur", "s_co", "d_co", "inner_fraction"):
            object.__setattr__(self, name, _finite_number(getattr(self, name), f"RiskModel.{name}", low=0.0))
        object.__setattr__(self, "reference_range", _finite_number(self.reference_range, "RiskModel.reference_range",
                                                                   low=0.0, strict=True, unit=" [km]"))
        for name in ("gamma", "h_cr"):
            object.__setattr__(self, name, _finite_number(getattr(self, name), f"RiskModel.{name}"))
        if self.h_sur is not None:
            object.__setattr__(self, "h_sur", _finite_number(self.h_sur, "RiskModel.h_sur", unit=" [km]"))
        if not isinstance(self.scale_softness, (bool, np.bool_)):
            raise ScenarioError(f"must be True or False, got {self.scale_softness!r}", "RiskModel.scale_softness")

    def softness(self, ranges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(sk1, sk2)`` for SAMs of the given ranges [km]."""
        r = np.asarray(ranges, dtype=float)
        f = r / self.reference_range if self.scale_softness else np.ones_like(r)
        return self.sk1 * f, self.sk2 * f

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


DEFAULT_MODEL = RiskModel()


def soft_step(x: Any, x0: Any, s: Any) -> np.ndarray:
    r"""The smooth step of eq. 5.2.3.

    .. math:: \operatorname{softStep}(x, x_0, s) = \frac12\Big(1 + \frac{x-x_0}{\sqrt{s^2+(x-x_0)^2}}\Big)

    Parameters
    ----------
    x, x0 : array_like
        Argument and step location (same unit).
    s : array_like
        Softness (same unit), >= 0; ``s = 0`` is the hard step with value 1/2 at ``x0``.

    Returns
    -------
    ndarray
        Values in [0, 1], increasing in ``x``.
    """
    x = _finite_array(x, "x")
    x0 = _finite_array(x0, "x0")
    s = _finite_array(s, "s", low=0.0)
    return _soft_step(x, x0, s)


def _soft_step(x: np.ndarray, x0: Any, s: Any) -> np.ndarray:
    """:func:`soft_step` on arrays already checked."""
    u = x - x0
    den = np.hypot(s, u)
    with np.errstate(invalid="ignore", divide="ignore"):
        r = np.where(den > 0, u / np.where(den > 0, den, 1.0), 0.0)
    return 0.5 * (1.0 + r)


def as_threat_arrays(threats: Any, t: float = 0.0) -> ThreatArrays:
    """Threats (scenario, sequence of :class:`Threat`, or arrays) active at time ``t`` [s]."""
    if isinstance(threats, ThreatArrays):  # checked when it was made
        return threats
    if isinstance(threats, Scenario):
        return threats.threat_arrays(t)
    if not isinstance(threats, (list, tuple)):
        raise ScenarioError(f"must be a Scenario, a list of Threat objects or ThreatArrays, got "
                            f"{type(threats).__name__}", "threats")
    threats = list(threats)
    if threats and not all(isinstance(th, Threat) for th in threats):
        raise ScenarioError("threats must be Threat objects, a Scenario or ThreatArrays", "threats")
    return ThreatArrays.from_threats(threats, t)


def _points3(points: Any, altitude: float | None) -> np.ndarray:
    p = _finite_array(points, "points", dims=(2, 3), unit=" [km]")
    if p.shape[-1] == 2:
        if altitude is None:
            raise ScenarioError("2D points need an altitude [km] (pass altitude=...)", "points")
        alt = _finite_number(altitude, "altitude", unit=" [km]")
        p = np.concatenate([p, np.full(p.shape[:-1] + (1,), alt)], axis=-1)
    return p


def _model(model: Any) -> "RiskModel":
    if not isinstance(model, RiskModel):
        raise ScenarioError(f"must be a RiskModel, got {type(model).__name__}", "model")
    return model


def hit_probability(points: Any, threats: Any, t: float = 0.0, model: RiskModel = DEFAULT_MODEL,
                    *, altitude: float | None = None) -> np.ndarray:
    r"""Hit probability of each SAM at each point (eq. 5.2.2).

    .. math::
        p_k(h, d) = \big(1-\operatorname{softStep}(d, R, s_{k_1})\big)\,
        \operatorname{softStep}(d, 0.1R, s_{k_2})\,
        \operatorname{softStep}(\arcsin(h/d), \gamma, s_{k_3})

    Parameters
    ----------
    points : array_like (..., 3), or (..., 2) with ``altitude``
        UAV positions [km].
    threats : Scenario, sequence of Threat or ThreatArrays
    t : float
        Time [s] at which time-varying threats are evaluated.
    model : RiskModel
    altitude : float, optional
        Altitude of 2D points [km].

    Returns
    -------
    ndarray (..., M)
    """
    t = _finite_number(t, "t", unit=" [s]")
    model = _model(model)
    p = _points3(points, altitude)
    ta = as_threat_arrays(threats, t)
    if len(ta) == 0:
        return np.zeros(p.shape[:-1] + (0,))
    diff = p[..., None, :] - ta.positions
    ground = np.hypot(diff[..., 0], diff[..., 1])
    h = diff[..., 2]
    d = np.hypot(ground, h)
    elev = np.arctan2(h, ground)
    sk1, sk2 = model.softness(ta.ranges)
    R = ta.ranges
    return (
        (1.0 - _soft_step(d, R, sk1))
        * _soft_step(d, model.inner_fraction * R, sk2)
        * _soft_step(elev, model.gamma, model.sk3)
    )


def destruction_probability(points: Any, threats: Any, t: float = 0.0, model: RiskModel = DEFAULT_MODEL,
                            *, altitude: float | None = None) -> np.ndarray:
    r"""Probability of destruction by cooperating SAM sites (eq. 5.2.4):
    :math:`1-\prod_j (1-p_k^j)`.

    Returns
    -------
    ndarray (...)
    """
    pk = hit_probability(points, threats, t, model, altitude=altitude)
    return 1.0 - np.prod(1.0 - pk, axis=-1)


def crash_probability(h: Any, h_cr: float = DEFAULT_MODEL.h_cr, s_cr: float = DEFAULT_MODEL.s_cr) -> np.ndarray:
    r"""Probability of crashing into ground objects at height ``h`` (eq. 5.2.5):
    :math:`1-\operatorname{softStep}(h, h_{cr}, s_{cr})`.

    Parameters
    ----------
    h : array_like
        Height above ground [km] (any unit, the same as ``h_cr`` and ``s_cr``).
    h_cr, s_cr : float
        Critical height and softness.
    """
    return 1.0 - _soft_step(_finite_array(h, "h"), _finite_number(h_cr, "h_cr"), _finite_number(s_cr, "s_cr", low=0.0))


def survival_risk(h: Any, h_sur: float | None, s_sur: float = 1.0) -> np.ndarray:
    r"""Fuel ("survival", 5.2.2) penalty of flying high: :math:`\operatorname{softStep}(h, h_{sur}, s_{sur})`.

    The thesis describes it as "similar to the crash probability" without a formula;
    this is that mirror image.  ``h_sur=None`` gives zeros.
    """
    h = _finite_array(h, "h")
    s_sur = _finite_number(s_sur, "s_sur", low=0.0)
    if h_sur is None:
        return np.zeros_like(h)
    return _soft_step(h, _finite_number(h_sur, "h_sur"), s_sur)


def collision_probability(D: Any, d_co: float = DEFAULT_MODEL.d_co, s_co: float = DEFAULT_MODEL.s_co) -> np.ndarray:
    r"""Probability of colliding with another UAV at distance ``D`` (eq. 5.2.6):
    :math:`1-\operatorname{softStep}(D, d_{co}, s_{co})`.

    Parameters
    ----------
    D : array_like
        Distance between the vehicles [km].
    d_co, s_co : float
        Safety distance and softness [km].
    """
    return 1.0 - _soft_step(_finite_array(D, "D"), _finite_number(d_co, "d_co"), _finite_number(s_co, "s_co", low=0.0))


def overall_risk(points: Any, threats: Any, *, others: Any = None, t: float = 0.0,
                 model: RiskModel = DEFAULT_MODEL, altitude: float | None = None) -> np.ndarray:
    r"""Overall risk of UAV ``I`` (eq. 5.2.7).

    .. math::
        p^I = 1 - \Big[(1-p_{cr})(1-p_{sur})\prod_j (1-p_k^j)\prod_{i\neq I}(1-p_{co}^i)\Big]

    (the survival factor is 1 unless ``model.h_sur`` is set).

    Parameters
    ----------
    points : array_like (..., 3), or (..., 2) with ``altitude``
        Positions of UAV ``I`` [km].
    threats : Scenario, sequence of Threat or ThreatArrays
    others : array_like (K, 3), optional
        Positions of the other UAVs [km].
    t : float
        Time [s].
    model : RiskModel
    altitude : float, optional
        Altitude of 2D points [km].

    Returns
    -------
    ndarray (...)
        Values in [0, 1].
    """
    p = _points3(points, altitude)
    model = _model(model)
    keep = np.prod(1.0 - hit_probability(p, threats, t, model), axis=-1)
    keep = keep * _soft_step(p[..., 2], model.h_cr, model.s_cr)
    if model.h_sur is not None:
        keep = keep * (1.0 - _soft_step(p[..., 2], model.h_sur, model.s_sur))
    if others is not None:
        o = _finite_array(others, "others", dims=(3,), unit=" [km]").reshape(-1, 3)
        if len(o):
            D = np.linalg.norm(p[..., None, :] - o, axis=-1)
            keep = keep * np.prod(_soft_step(D, model.d_co, model.s_co), axis=-1)
    return np.clip(1.0 - keep, 0.0, 1.0)
