"""Outcome of a probabilistic planner run: waypoints, timing, risk, status.

Risk figures of a path (``risk[i]`` is the true overall risk, eq. 5.2.7, at waypoint
``i`` at the time the UAV is there, whatever map the planner used):

* ``total_risk``   = sum_i risk[i] * l_i  [km], the waypoint (right-point) discretisation
  of the path integral of eq. 5.2.1 with ds in place of dt (``l_i`` the length of the
  step ending at waypoint ``i``);
* ``average_risk`` = total_risk / distance, the length-weighted mean (with a constant
  step this is the mean of the risk over the waypoints after the start);
* ``peak_risk``    = max_i risk[i].
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["PlanResult", "STATUSES"]

#: ``reached``: every target and the goal within tolerance; ``max_steps``: the step budget
#: ran out (the UAV loiters); ``blocked``: no admissible candidate (constrained search
#: boxed in by the area border).
STATUSES = ("reached", "max_steps", "blocked")


@dataclass
class PlanResult:
    """A planned path.

    Attributes
    ----------
    waypoints : ndarray (N+1, 3)
        Start and the N computed waypoints [km].
    times : ndarray (N+1,)
        Time at each waypoint [s].
    speeds : ndarray (N+1,)
        Speed on arrival at each waypoint [m/s].
    risk : ndarray (N+1,)
        Overall risk (eq. 5.2.7) at each waypoint at its time.
    compute_time : ndarray (N,)
        Wall-clock time spent computing each waypoint [s].
    searched : ndarray of bool (N,)
        Whether the waypoint needed a search (the risk ahead was >= the threshold).
    leg : ndarray of int (N+1,)
        Index of the target being flown to when the waypoint was computed (0 for the start).
    status : str
        One of :data:`STATUSES`.
    reached_targets : int
        Targets (and goal) reached, in order.
    method : str
        Planner name (``"disc-2d"``, ``"disc-3d"``, ``"PA"``, ``"HCCM"``, ``"HCIM"``).
    notes : list of str
        Observations (start inside a SAM's range, ...).
    params : dict
        The planner's parameters (JSON-able).
    """

    waypoints: np.ndarray
    times: np.ndarray
    speeds: np.ndarray
    risk: np.ndarray
    compute_time: np.ndarray
    searched: np.ndarray
    leg: np.ndarray
    status: str
    reached_targets: int
    method: str
    notes: list[str] = field(default_factory=list)
    params: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES}, got {self.status!r}")

    # -- path measures ------------------------------------------------------------------
    @property
    def n_waypoints(self) -> int:
        """Number of computed waypoints N (the start excluded)."""
        return len(self.waypoints) - 1

    @property
    def step_lengths(self) -> np.ndarray:
        """Length of each step [km], shape (N,)."""
        return np.linalg.norm(np.diff(self.waypoints, axis=0), axis=1)

    @property
    def distance(self) -> float:
        """Distance covered [km]."""
        return float(self.step_lengths.sum())

    @property
    def flight_time(self) -> float:
        """Time from the start to the last waypoint [s]."""
        return float(self.times[-1] - self.times[0])

    @property
    def total_risk(self) -> float:
        """``sum_i risk[i] * l_i`` [km] (eq. 5.2.1 discretised along the path)."""
        return float(np.dot(self.risk[1:], self.step_lengths))

    @property
    def average_risk(self) -> float:
        """Length-weighted mean risk (``total_risk / distance``); the start's risk when N = 0."""
        L = self.distance
        return self.total_risk / L if L > 0 else float(self.risk[0])

    @property
    def peak_risk(self) -> float:
        """Largest risk at a waypoint."""
        return float(self.risk.max())

    @property
    def time_per_waypoint(self) -> float:
        """Median compute time per waypoint [s] (0 when N = 0)."""
        return float(np.median(self.compute_time)) if len(self.compute_time) else 0.0

    @property
    def max_time_per_waypoint(self) -> float:
        """Largest compute time of one waypoint [s] (the 6.6.2 measure)."""
        return float(self.compute_time.max()) if len(self.compute_time) else 0.0

    @property
    def reached(self) -> bool:
        """Whether the whole mission was flown."""
        return self.status == "reached"

    def target_waypoints(self) -> list[int]:
        """Indices of the waypoints at which a target (or the goal, the last) was reached, in order.

        A waypoint that reached several targets at once is listed once.
        """
        return [i for i in range(len(self.leg) - 1) if self.leg[i + 1] != self.leg[i]] + \
            ([len(self.leg) - 1] if self.reached else [])

    def legs(self) -> list[dict[str, Any]]:
        """Per target: waypoints, distance [km] and average risk of the leg flown to it."""
        out = []
        L = self.step_lengths
        for k in np.unique(self.leg[1:]):
            sel = np.flatnonzero(self.leg[1:] == k)
            dist = float(L[sel].sum())
            out.append({"leg": int(k), "waypoints": int(len(sel)), "distance": dist,
                        "average_risk": float(np.dot(self.risk[1:][sel], L[sel]) / dist) if dist > 0 else 0.0})
        return out

    def summary(self) -> dict[str, Any]:
        """JSON-able scalars: status, distance [km], risks, timing [s]."""
        return {
            "method": self.method,
            "status": self.status,
            "reached_targets": self.reached_targets,
            "waypoints": self.n_waypoints,
            "distance": self.distance,
            "flight_time": self.flight_time,
            "total_risk": self.total_risk,
            "average_risk": self.average_risk,
            "peak_risk": self.peak_risk,
            "time_per_waypoint": self.time_per_waypoint,
            "max_time_per_waypoint": self.max_time_per_waypoint,
            "searched_fraction": float(self.searched.mean()) if len(self.searched) else 0.0,
            "notes": list(self.notes),
        }

    def to_dict(self) -> dict[str, Any]:
        """:meth:`summary` plus the arrays as lists (waypoints [km], times [s], speeds [m/s], risk)."""
        d = self.summary()
        d.update({
            "waypoints_km": self.waypoints.tolist(),
            "times_s": self.times.tolist(),
            "speeds_mps": self.speeds.tolist(),
            "risk": self.risk.tolist(),
            "compute_time_s": self.compute_time.tolist(),
            "params": dict(self.params),
        })
        return d
