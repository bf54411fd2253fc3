r"""Numbers of receding-horizon runs: closest approach of two UAVs, late arrivals, U-turn time.

A run's trajectories (:class:`uavtraj.milp.RhcResult`) are summarised here as numbers and
small frozen dataclasses; what the numbers mean is said by the book.  Positions are in km,
times in s, speeds in m/s and accelerations in m/s^2.

Examples
--------
Two UAVs head-on along parallel lines 0.6 km apart: they are closest, 0.6 km, at t = 2 s,
after two steps, of which the second flew the safe rescue.

>>> import numpy as np
>>> t = np.arange(5.0)
>>> P = np.stack([np.column_stack([t, 0 * t]), np.column_stack([t[::-1], 0 * t + 0.6])])
>>> c = closest_approach(P, np.ones((2, 5), bool), t, [False, True, True, False])
>>> round(c.distance, 2), c.pair, c.time, c.steps_before, c.rescues_before
(0.6, (0, 1), 2.0, 2, 1)
>>> round(u_turn_time(100.0, 10.0), 1)   # half a circle at 100 m/s and 10 m/s^2
31.4
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ScenarioError

__all__ = ["ClosestApproach", "closest_approach", "late_arrivals", "u_turn_time"]


@dataclass(frozen=True)
class ClosestApproach:
    """The closest approach of two vehicles while both fly (:func:`closest_approach`).

    Attributes
    ----------
    distance : float
        Euclidean distance between the two [km].
    pair : tuple of int
        The two vehicles' indices, the smaller first.
    index : int
        Sample index of the approach.
    time : float
        Its time [s].
    steps_before : int
        Steps in the window that led to it (``min(index, window)``).
    rescues_before : int
        Of those, the steps that flew the safe rescue (7.4).
    window : int
        Steps looked back from the approach.
    """

    distance: float
    pair: tuple[int, int]
    index: int
    time: float
    steps_before: int
    rescues_before: int
    window: int


def closest_approach(positions: Any, active: Any, t: Any, rescue: Any = None, *,
                     window: int = 20) -> ClosestApproach | None:
    """Where two vehicles came closest while both flew, and how many rescues led there.

    A vehicle that arrived waits at its goal and does not count (``active`` is False).

    Parameters
    ----------
    positions : array_like (V, T, 2)
        Trajectories [km], sampled at ``t``.
    active : array_like of bool (V, T)
        Vehicle flying at each sample.
    t : array_like (T,)
        Sample times [s].
    rescue : array_like of bool (steps,), optional
        Whether step ``i`` (from sample ``i`` to ``i + 1``) flew the safe rescue
        (``RhcResult.step_status == "rescue"``); default none did.
    window : int
        Steps looked back from the approach for the rescue count.

    Returns
    -------
    ClosestApproach or None
        None when no two vehicles fly at the same time.

    Raises
    ------
    ScenarioError
        For arrays whose shapes do not match or a window that is not a positive integer.
    """
    P = np.asarray(positions, dtype=float)
    A = np.asarray(active, dtype=bool)
    times = np.asarray(t, dtype=float).reshape(-1)
    if P.ndim != 3 or P.shape[2] < 2:
        raise ScenarioError(f"must have the shape (vehicles, samples, 2), got {P.shape}", "positions")
    if A.shape != P.shape[:2]:
        raise ScenarioError(f"must have the shape {P.shape[:2]} of positions, got {A.shape}", "active")
    if times.shape != (P.shape[1],):
        raise ScenarioError(f"must have one time per sample ({P.shape[1]}), got {times.shape[0]}", "t")
    if not (isinstance(window, (int, np.integer)) and window > 0):
        raise ScenarioError(f"must be a number of steps > 0, got {window!r}", "window")
    best = (np.inf, 0, 0, 0)
    for i in range(P.shape[0]):
        for j in range(i + 1, P.shape[0]):
            d = np.where(A[i] & A[j], np.hypot(*(P[i, :, :2] - P[j, :, :2]).T), np.inf)
            k = int(np.argmin(d))
            if d[k] < best[0]:
                best = (float(d[k]), i, j, k)
    dist, i, j, k = best
    if not np.isfinite(dist):
        return None
    flags = np.zeros(0, dtype=bool) if rescue is None else np.asarray(rescue, dtype=bool).reshape(-1)
    lo = max(0, k - int(window))
    return ClosestApproach(dist, (i, j), k, float(times[k]), k - lo, int(np.count_nonzero(flags[lo:k])),
                           int(window))


def late_arrivals(reached: Any, flight_time: Any, after: float) -> np.ndarray:
    """Indices of the runs that arrived, but only after flying longer than ``after`` [s].

    Parameters
    ----------
    reached : array_like of bool (n,)
    flight_time : array_like (n,)
        Flight time of each run [s].
    after : float
        Flight time beyond which an arrival counts as late [s].

    Returns
    -------
    ndarray of int

    Raises
    ------
    ScenarioError
        For a threshold that is not a flight time, or arrays of different lengths.

    Examples
    --------
    >>> late_arrivals([True, True, False, True], [900.0, 2100.0, 4000.0, 1600.0], 1500.0).tolist()
    [1, 3]
    """
    if isinstance(after, bool) or not (isinstance(after, (int, float)) and np.isfinite(after) and after >= 0):
        raise ScenarioError(f"must be a flight time >= 0 [s], got {after!r}", "after")
    ok = np.asarray(reached, dtype=bool).reshape(-1)
    ft = np.asarray(flight_time, dtype=float).reshape(-1)
    if ok.shape != ft.shape:
        raise ScenarioError(f"must have one flight time per run ({ok.size}), got {ft.size}", "flight_time")
    return np.flatnonzero(ok & (ft > float(after)))


def u_turn_time(speed: float, accel: float) -> float:
    r"""Time of a U-turn, half a circle of radius :math:`v^2/a` flown at speed ``v`` [s].

    .. math:: t = \pi \frac{v^2 / a}{v} = \frac{\pi v}{a}

    Parameters
    ----------
    speed : float
        Speed [m/s] (the minimum speed for the tightest U-turn).
    accel : float
        Lateral acceleration [m/s^2] (:func:`uavtraj.milp.turn_accel_limit`).

    Returns
    -------
    float

    Raises
    ------
    ScenarioError
        For a speed or acceleration that is not a positive number.
    """
    for name, v in (("speed", speed), ("accel", accel)):
        if isinstance(v, bool) or not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
            raise ScenarioError(f"must be a number > 0, got {v!r}", name)
    return float(np.pi * speed / accel)
