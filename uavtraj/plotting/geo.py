"""A plan on longitude/latitude axes: paths, threat range circles, start and goal; no map tiles.

The figure takes data only -- paths and circles as ``(lon, lat)`` arrays [deg], e.g. the
rings of :func:`uavtraj.export.geo.range_circle` or the ``threat-range`` polygons of an
exported GeoJSON -- and sets the axes' aspect to ``1 / cos(lat0)`` so that a degree of
longitude and a degree of latitude are drawn at their ground lengths near ``lat0``.

>>> import numpy as np
>>> ring = np.c_[8.0 + 0.1 * np.cos(np.linspace(0, 2 * np.pi, 9)), 47.0 + 0.07 * np.sin(np.linspace(0, 2 * np.pi, 9))]
>>> fig, ax = geo_plan_map([np.array([[7.8, 46.9], [8.2, 47.1]])], [ring], labels=["plan"])
>>> len(ax.patches), round(ax.get_aspect(), 4)
(1, 1.4663)
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from ._common import fig_ax

__all__ = ["geo_plan_map"]


def _lonlat(a: Any, what: str) -> np.ndarray:
    arr = np.asarray(a, dtype=float)
    if arr.ndim != 2 or arr.shape[1] < 2 or len(arr) == 0:
        raise ValueError(f"{what} must be an array (n, 2) of (lon, lat) [deg], got shape {arr.shape}")
    return arr[:, :2]


def geo_plan_map(paths: Sequence[Any], circles: Sequence[Any] = (), *, labels: Sequence[str] | None = None,
                 centres: Any = None, circle_labels: Sequence[str] | None = None, start: Any = None,
                 goal: Any = None, lat0: float | None = None, ax: Any = None,
                 figsize: tuple[float, float] = (7.0, 5.0)):
    """Draw paths and threat range circles on longitude/latitude axes.

    Parameters
    ----------
    paths : sequence of array (n, 2)
        Each path's ``(lon, lat)`` [deg] in the order flown (extra columns are ignored).
    circles : sequence of array (m, 2)
        Closed rings ``(lon, lat)`` [deg] of the threat ranges, drawn as unfilled red polygons.
    labels : sequence of str, optional
        Legend entry of each path.
    centres : array (k, 2), optional
        Threat centres ``(lon, lat)`` [deg], drawn as markers.
    circle_labels : sequence of str, optional
        A name written at each centre (needs ``centres``).
    start, goal : (lon, lat), optional
        Marked by a circle and a star; default the first and last point of ``paths[0]`` [deg].
    lat0 : float, optional
        Latitude [deg] of the aspect ``1 / cos(lat0)``; default the middle of the drawn latitudes.
    ax : matplotlib Axes, optional
    figsize : (float, float)
        Size of a new figure [in].

    Returns
    -------
    fig, ax
    """
    from matplotlib.patches import Polygon

    fig, ax = fig_ax(ax, figsize=figsize)
    P = [_lonlat(p, f"paths[{i}]") for i, p in enumerate(paths)]
    C = [_lonlat(c, f"circles[{i}]") for i, c in enumerate(circles)]
    if labels is not None and len(labels) != len(P):
        raise ValueError(f"labels has {len(labels)} entries for {len(P)} paths")
    for c in C:
        ax.add_patch(Polygon(c, closed=True, fill=False, color="tab:red", lw=1.0, ls="--"))
    if centres is not None:
        K = _lonlat(centres, "centres")
        ax.plot(K[:, 0], K[:, 1], "^", color="tab:red", ms=5, ls="none")
        if circle_labels is not None:
            if len(circle_labels) != len(K):
                raise ValueError(f"circle_labels has {len(circle_labels)} entries for {len(K)} centres")
            for (lo, la), name in zip(K, circle_labels):
                ax.annotate(name, (lo, la), xytext=(3, 3), textcoords="offset points", fontsize=8, color="tab:red")
    for i, p in enumerate(P):
        ax.plot(p[:, 0], p[:, 1], "-", lw=1.8, label=None if labels is None else labels[i])
    s = np.asarray(start, float) if start is not None else (P[0][0] if P else None)
    g = np.asarray(goal, float) if goal is not None else (P[0][-1] if P else None)
    if s is not None:
        ax.plot([s[0]], [s[1]], "o", color="k", ms=7, label="start")
    if g is not None:
        ax.plot([g[0]], [g[1]], "*", color="k", ms=11, label="goal")
    pts = np.vstack(P + C) if (P or C) else np.zeros((0, 2))
    if lat0 is None:
        lat0 = 0.5 * (pts[:, 1].min() + pts[:, 1].max()) if len(pts) else 0.0
    ax.set_aspect(1.0 / math.cos(math.radians(float(lat0))))
    ax.set_xlabel("longitude [deg]")
    ax.set_ylabel("latitude [deg]")
    ax.grid(True, lw=0.3, alpha=0.6)
    if labels is not None or s is not None or g is not None:
        ax.legend(fontsize=8, loc="best")
    return fig, ax
