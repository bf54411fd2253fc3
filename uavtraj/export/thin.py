"""Thinning a path to the few hundred waypoints an autopilot takes (Douglas-Peucker).

Receding-horizon and probabilistic plans have one point per second.  :func:`thin` keeps a
subset of the waypoints: the start, the goal and every ``keep`` index always survive; the
path is split at them and each piece is simplified by Douglas-Peucker
(:func:`shapely.simplify`) on the horizontal path in metres.  For a path with altitudes a
dropped point whose altitude is more than the tolerance from the replacing segment's is put
back (the worst of each segment, until none is left), so the tolerance bounds the vertical
deviation as well.

The deviation reported is computed here, independently of shapely: for every dropped point,
its horizontal distance to the segment of the thinned path that replaced it [m]; the
vertical deviation is the distance from its altitude to the segment's altitude at the
point's horizontal projection onto the segment (at its fraction of the path length when the
segment is vertical) [m].

>>> import numpy as np
>>> line = np.c_[np.linspace(0, 3, 3601), np.zeros(3601)]           # 1-m spacing [km]
>>> t = thin(line, max_waypoints=300)
>>> [int(i) for i in t.indices], round(t.deviation_m, 6)
([0, 3600], 0.0)
"""

from __future__ import annotations

import math
import numbers
from typing import Any, Iterable, NamedTuple

import numpy as np

from ..errors import ScenarioError

__all__ = ["Thinned", "thin", "deviation"]

#: Slack [m] of the tolerance test against GEOS' own distances.
_SLACK = 1e-10


class Thinned(NamedTuple):
    """What :func:`thin` kept and what it cost.

    Attributes
    ----------
    indices : ndarray of int
        Kept waypoint indices, increasing; the first is 0, the last ``n - 1``.
    deviation_m : float
        Largest horizontal distance of a dropped point from the thinned path [m].
    vertical_deviation_m : float
        Largest vertical distance of a dropped point from the thinned path [m] (0 in 2-D).
    tolerance_m : float
        The tolerance used: the one given, or the smallest found that meets ``max_waypoints`` [m].
    """

    indices: np.ndarray
    deviation_m: float
    vertical_deviation_m: float
    tolerance_m: float


def _segment_errors(P: np.ndarray, kept: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For every dropped index: (index, horizontal, vertical distance to its replacing segment) [m]."""
    n = len(P)
    mask = np.ones(n, dtype=bool)
    mask[kept] = False
    j = np.flatnonzero(mask)
    if len(j) == 0:
        z = np.zeros(0)
        return j, z, z
    s = np.searchsorted(kept, j)  # kept[s-1] < j < kept[s]
    a, b = kept[s - 1], kept[s]
    A, B, Q = P[a, :2], P[b, :2], P[j, :2]
    d = B - A
    dd = np.einsum("ij,ij->i", d, d)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(dd > 0, np.einsum("ij,ij->i", Q - A, d) / np.where(dd > 0, dd, 1.0), 0.0)
    t = np.clip(t, 0.0, 1.0)
    horiz = np.hypot(*(Q - (A + t[:, None] * d)).T)
    if P.shape[1] < 3:
        return j, horiz, np.zeros_like(horiz)
    L = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))])
    span = L[b] - L[a]
    frac = np.where(span > 0, (L[j] - L[a]) / np.where(span > 0, span, 1.0), 0.0)
    t = np.where(dd > 0, t, frac)
    vert = np.abs(P[j, 2] - (P[a, 2] + t * (P[b, 2] - P[a, 2])))
    return j, horiz, vert


def deviation(path_m: Any, indices: Iterable[int]) -> tuple[float, float]:
    """Largest horizontal and vertical distance [m] of the dropped points from the thinned path.

    Parameters
    ----------
    path_m : array_like, shape (n, 2) or (n, 3)
        The full path [m].
    indices : iterable of int
        Kept indices, increasing, holding ``0`` and ``n - 1``.
    """
    P = np.asarray(path_m, dtype=float)
    _, h, v = _segment_errors(P, np.asarray(sorted(set(int(i) for i in indices)), dtype=int))
    return (float(h.max()) if len(h) else 0.0), (float(v.max()) if len(v) else 0.0)


def _douglas_peucker(P: np.ndarray, keep: np.ndarray, tol: float) -> np.ndarray:
    """Kept indices of shapely's Douglas-Peucker on each piece between consecutive ``keep`` indices."""
    import shapely

    out = [keep]
    for a, b in zip(keep[:-1], keep[1:]):
        if b - a < 2:
            continue
        piece = P[a:b + 1, :2]
        coords = shapely.get_coordinates(shapely.simplify(shapely.linestrings(piece), tol, preserve_topology=False))
        found, k = [], 0
        for c in coords[1:-1]:  # a subsequence of the piece's vertices, in order
            k += 1
            while k < len(piece) - 1 and not (piece[k, 0] == c[0] and piece[k, 1] == c[1]):
                k += 1
            if k >= len(piece) - 1:
                break
            found.append(a + k)
        out.append(np.asarray(found, dtype=int))
    return np.unique(np.concatenate(out))


def _thin_at(P: np.ndarray, keep: np.ndarray, tol: float) -> np.ndarray:
    """Douglas-Peucker at ``tol`` [m], then the worst offender of each segment put back until
    no dropped point is farther than ``tol`` horizontally or vertically."""
    kept = keep
    while True:
        kept = _douglas_peucker(P, kept, tol)
        j, h, v = _segment_errors(P, kept)
        bad = (h > tol + _SLACK) | (v > tol + _SLACK)
        if not bad.any():
            return kept
        err = np.maximum(h, v)
        seg = np.searchsorted(kept, j)
        worst = {}
        for jj, s, e in zip(j[bad], seg[bad], err[bad]):
            if e > worst.get(s, (None, -1.0))[1]:
                worst[s] = (jj, e)
        kept = np.unique(np.concatenate([kept, [w[0] for w in worst.values()]]))


def _check(path_km: Any, max_waypoints: Any, tolerance_m: Any, keep: Iterable[Any]) -> tuple[np.ndarray, np.ndarray]:
    P = np.asarray(path_km, dtype=float)
    if P.ndim != 2 or P.shape[1] not in (2, 3) or len(P) < 2:
        raise ScenarioError(f"must be an (n, 2) or (n, 3) array with n >= 2, got shape {P.shape}", "path_km")
    if not np.all(np.isfinite(P)):
        raise ScenarioError("must be finite", "path_km")
    if isinstance(max_waypoints, bool) or not isinstance(max_waypoints, numbers.Integral) or max_waypoints < 2:
        raise ScenarioError(f"must be an integer >= 2, got {max_waypoints!r}", "max_waypoints")
    if tolerance_m is not None and (isinstance(tolerance_m, bool) or not isinstance(tolerance_m, numbers.Real)
                                    or not math.isfinite(tolerance_m) or tolerance_m < 0):
        raise ScenarioError(f"must be a finite number >= 0 [m], got {tolerance_m!r}", "tolerance_m")
    n = len(P)
    ks = {0, n - 1}
    for k in keep:
        if isinstance(k, bool) or not isinstance(k, numbers.Integral) or not 0 <= k < n:
            raise ScenarioError(f"must hold waypoint indices in [0, {n - 1}], got {k!r}", "keep")
        ks.add(int(k))
    K = np.asarray(sorted(ks), dtype=int)
    if len(K) > max_waypoints:
        raise ScenarioError(f"a maximum of {max_waypoints} waypoints is less than the {len(K)} that must be kept "
                            "(start, goal and keep indices)", "max_waypoints")
    return P * 1000.0, K


def thin(path_km: Any, max_waypoints: int = 300, tolerance_m: float | None = None,
         keep: Iterable[int] = ()) -> Thinned:
    """Thin a path by Douglas-Peucker, never dropping the start, the goal or a ``keep`` index.

    Parameters
    ----------
    path_km : array_like, shape (n, 2) or (n, 3)
        The path in the local frame [km].
    max_waypoints : int
        Most waypoints to keep (>= 2 and >= the number of kept indices).
    tolerance_m : float, optional
        Douglas-Peucker tolerance [m].  Given: simplify at it and fail if more than
        ``max_waypoints`` remain.  ``None``: the smallest tolerance (to 1e-6 m, by bisection)
        that leaves at most ``max_waypoints``.
    keep : iterable of int
        Indices that must survive (targets).

    Returns
    -------
    Thinned
        The kept indices and the true largest horizontal and vertical deviations [m].

    Raises
    ------
    ScenarioError
        Bad arguments, more kept indices than ``max_waypoints``, or a tolerance that leaves
        more than ``max_waypoints`` waypoints.
    """
    P, K = _check(path_km, max_waypoints, tolerance_m, keep)
    if tolerance_m is not None:
        tol = float(tolerance_m)
        kept = _thin_at(P, K, tol)
        if len(kept) > max_waypoints:
            raise ScenarioError(f"tolerance {tol:g} m leaves {len(kept)} waypoints, more than the maximum of "
                                f"{max_waypoints}; raise either, or leave the tolerance out to find it",
                                "tolerance_m")
    else:
        lo, kept = 0.0, _thin_at(P, K, 0.0)
        tol = 0.0
        if len(kept) > max_waypoints:
            hi = float(np.linalg.norm(P.max(axis=0) - P.min(axis=0))) + 1.0  # every piece collapses
            best = _thin_at(P, K, hi)
            while hi - lo > 1e-6 + 1e-12 * hi:
                mid = 0.5 * (lo + hi)
                k = _thin_at(P, K, mid)
                if len(k) <= max_waypoints:
                    hi, best = mid, k
                else:
                    lo = mid
            kept, tol = best, hi
    h, v = deviation(P, kept)
    return Thinned(kept, h, v, tol)
