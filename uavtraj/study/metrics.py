"""The measured quantities of thesis 6.6.2, evaluated with one risk model for every method.

Every path, whichever planner produced it, is scored with the chapter-5 risk model
(eq. 5.2.7) sampled densely along the flown polyline.  The peak and average risk are of
that risk as it is; the thesis' own scoring (6.6.1: risk below 0.08 counted as 0) is kept
beside them (``peak_risk_floored``, ``average_risk_floored``).  That scoring is not the
same for every method: the bouncing method (M5) never enters a cell above 0.08, so its
floored risk is 0 by construction whatever path it flies.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from ..errors import ScenarioError
from ..risk import DEFAULT_MODEL, RiskModel, overall_risk
from ..scenario import Scenario

__all__ = ["Plan", "Metrics", "evaluate", "resample", "RISK_FLOOR"]

#: Risk below this is counted as 0 in the thesis' scoring (6.6.1), the ``*_floored`` quantities.
RISK_FLOOR = 0.08


@dataclass
class Plan:
    """What a planner returns.

    Attributes
    ----------
    waypoints : ndarray (K, 3)
        Flown positions [km], start first.
    times : ndarray (K,) or None
        Time at each waypoint [s]; ``None``: flown at the vehicle's initial speed.
    compute_times : ndarray (K-1,)
        Wall-clock time spent computing each waypoint after the start [s].
    status : str
        ``"reached"`` when the goal was reached; otherwise the planner's reason
        (``"max_steps"``, ``"time_limit"``, ``"no_path"``, ``"error"``, ...).
    message : str
        Details (the exception text for ``"error"``).
    extra : dict
        Method-specific JSON-able diagnostics.
    """

    waypoints: np.ndarray
    times: np.ndarray | None
    compute_times: np.ndarray
    status: str
    message: str = ""
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def reached(self) -> bool:
        return self.status == "reached"


@dataclass(frozen=True)
class Metrics:
    """6.6.2 quantities of one flown plan.

    Attributes
    ----------
    success : bool
    peak_waypoint_time : float
        Maximum time to compute a waypoint [s].
    total_compute_time : float
        Sum of the waypoint compute times [s] (fig. 6.21).
    peak_risk : float
        Maximum of the risk (eq. 5.2.7) along the path.
    average_risk : float
        Time average of the risk along the path.
    length : float
        Total flight length [km].
    flight_time : float
        [s].
    peak_risk_floored, average_risk_floored : float
        The same with risk below ``floor`` counted as 0 (the thesis' scoring, 6.6.1).
    """

    success: bool
    peak_waypoint_time: float
    total_compute_time: float
    peak_risk: float
    average_risk: float
    length: float
    flight_time: float
    peak_risk_floored: float
    average_risk_floored: float

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def resample(waypoints: np.ndarray, times: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Points every ``step`` [km] or closer along a polyline, with interpolated times.

    Every original vertex is kept.
    """
    P = np.asarray(waypoints, dtype=float)
    T = np.asarray(times, dtype=float)
    if len(P) < 2:
        return P.copy(), T.copy()
    seg = np.linalg.norm(np.diff(P, axis=0), axis=1)
    n = np.maximum(1, np.ceil(seg / step).astype(int))
    frac = np.concatenate([np.arange(k) / k for k in n])  # (sum n,)
    idx = np.repeat(np.arange(len(seg)), n)
    pts = P[idx] + frac[:, None] * (P[idx + 1] - P[idx])
    ts = T[idx] + frac * (T[idx + 1] - T[idx])
    return np.vstack([pts, P[-1:]]), np.concatenate([ts, T[-1:]])


def evaluate(plan: Plan, scenario: Scenario, vehicle: int = 0, *, model: RiskModel = DEFAULT_MODEL,
             floor: float = RISK_FLOOR, step: float = 0.25, goal_tolerance: float = 2.0) -> Metrics:
    """Score a plan with the chapter-5 risk model (eq. 5.2.7), as every method is in 6.6.

    Parameters
    ----------
    plan : Plan
    scenario : Scenario
    vehicle : int
        Index of the vehicle that flew the plan.
    model : RiskModel
    floor : float
        Risk below ``floor`` counts as 0 in the ``*_floored`` quantities (6.6.1: 0.08).
    step : float
        Sampling step along the path [km].
    goal_tolerance : float
        Distance to the goal that counts as arrival [km].

    Returns
    -------
    Metrics
    """
    if step <= 0:
        raise ScenarioError(f"must be > 0 [km], got {step}", "step")
    v = scenario.vehicles[vehicle]
    P = np.asarray(plan.waypoints, dtype=float).reshape(-1, 3)
    if len(P) == 0:
        nan = float("nan")
        return Metrics(False, float(np.max(plan.compute_times, initial=0.0)), float(np.sum(plan.compute_times)),
                       nan, nan, 0.0, 0.0, nan, nan)
    if plan.times is None:
        d = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))])
        T = d * 1000.0 / v.speed  # km -> m, at the initial speed [m/s]
    else:
        T = np.asarray(plan.times, dtype=float)
    pts, ts = resample(P, T, step)
    if scenario.is_time_varying:
        risk = np.array([overall_risk(p[None], scenario, t=t, model=model)[0] for p, t in zip(pts, ts)])
    else:
        risk = overall_risk(pts, scenario, model=model)
    floored = np.where(risk < floor, 0.0, risk)
    duration = float(ts[-1] - ts[0])
    avg, avg_floored = (_time_average(r, ts) for r in (risk, floored))
    length = float(np.sum(np.linalg.norm(np.diff(P, axis=0), axis=1)))
    arrived = bool(np.linalg.norm(P[-1, :2] - np.asarray(v.goal[:2])) <= goal_tolerance)
    ct = np.asarray(plan.compute_times, dtype=float)
    return Metrics(
        success=bool(plan.reached and arrived),
        peak_waypoint_time=float(ct.max()) if ct.size else 0.0,
        total_compute_time=float(ct.sum()),
        peak_risk=float(risk.max()),
        average_risk=avg,
        length=length,
        flight_time=duration,
        peak_risk_floored=float(floored.max()),
        average_risk_floored=avg_floored,
    )


def _time_average(risk: np.ndarray, ts: np.ndarray) -> float:
    """Trapezoidal time average of samples ``risk`` at times ``ts`` [s] (their mean for a zero duration)."""
    duration = float(ts[-1] - ts[0])
    if duration > 0:
        return float(np.sum(0.5 * (risk[1:] + risk[:-1]) * np.diff(ts)) / duration)
    return float(risk.mean())
