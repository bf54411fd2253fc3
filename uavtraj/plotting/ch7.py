"""Figures of chapter 7: the cooperative mission (trajectories, map snapshots, metrics) and the loiter circles.

Every mission figure takes the arrays of a simulated mission (those of
:class:`~uavtraj.coop.simulation.MissionResult`); the registry targets of
:mod:`uavtraj.reproduce.ch7_coop` adapt their results to these arguments.  ``area`` is
``(xmin, xmax, ymin, ymax)`` [km].

>>> import numpy as np
>>> t = np.array([0.0, 10.0, 20.0])
>>> fig, ax = separation_plot(t, np.array([3.0, 2.5]), 1.0)
>>> ax.lines[0].get_xydata().tolist(), ax.lines[1].get_ydata()[0]
([[0.0, 3.0], [10.0, 2.5]], 1.0)
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from ._common import draw_threats, fig_ax

__all__ = ["mission_map", "map_snapshots", "threat_snapshots", "separation_plot", "compute_time_plot",
           "task_timeline", "loiter_circles", "STATUS_COLOURS"]

STATUS_COLOURS = {"ignore": "0.45", "search": "tab:olive", "confirm": "tab:orange", "attack": "tab:red",
                  "loss assessment": "tab:purple"}
_UAV_COLOURS = ("tab:blue", "tab:green", "tab:cyan", "tab:brown", "tab:pink", "tab:gray", "tab:olive", "navy")


def _frame(ax: Any, area: Any) -> None:
    xmin, xmax, ymin, ymax = (float(v) for v in area)
    ax.plot([xmin, xmax, xmax, xmin, xmin], [ymin, ymin, ymax, ymax, ymin], color="0.3", lw=0.8)
    ax.set_xlim(xmin - 5, xmax + 5)
    ax.set_ylim(ymin - 5, ymax + 5)
    ax.set_aspect("equal")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")


def _targets(ax: Any, xy: Any, names: Sequence[str], status: Sequence[str], present: Any) -> None:
    present = np.asarray(present, dtype=bool)
    for k, (p, s) in enumerate(zip(np.asarray(xy), status)):
        ax.plot(*p, "s" if present[k] else "D", mfc="none" if not present[k] else STATUS_COLOURS.get(s, "k"),
                mec=STATUS_COLOURS.get(s, "k"), ms=7, mew=1.5)
        ax.annotate(names[k], p, fontsize=8, xytext=(4, 4), textcoords="offset points")


def mission_map(positions: Any, names: Sequence[str], classes: Sequence[str], *, area: Any,
                threats: tuple[Any, Any, Any], targets: tuple[Any, Any, Any, Any], ax: Any = None):
    """Trajectories of the team over the threats (solid: known, dashed: pop-ups) and the
    target locations (filled square: a real target, open diamond: none; colour: final status).

    Parameters
    ----------
    positions : array (T, N, 2)
        Positions of the N UAVs [km] over time (NaN where a UAV is not airborne).
    names, classes : sequence of N str
        Name and class of each UAV (the legend).
    area : (xmin, xmax, ymin, ymax)
        The mission area [km].
    threats : tuple ``(xy, ranges, active_from)``
        Threat positions (k, 2) [km], ranges (k,) [km] and the time each appears (k,) [s]
        (``> 0``: a pop-up).
    targets : tuple ``(xy, names, status, present)``
        Target locations (m, 2) [km], their names, final statuses (colours of
        :data:`STATUS_COLOURS`) and whether a real target is there.

    Returns
    -------
    (fig, ax)
    """
    fig, ax = fig_ax(ax, figsize=(6.4, 6.0))
    _frame(ax, area)
    xy, rng, since = threats
    draw_threats(ax, xy, rng, t=None, active_from=since, ls="-")
    P = np.asarray(positions)
    for i, (n, c) in enumerate(zip(names, classes)):
        col = _UAV_COLOURS[i % len(_UAV_COLOURS)]
        ax.plot(P[:, i, 0], P[:, i, 1], "-", color=col, lw=1.1, label=f"{n} ({c})")
        ok = np.flatnonzero(np.all(np.isfinite(P[:, i]), axis=1))
        if ok.size:
            ax.plot(*P[ok[0], i], "o", color=col, ms=5)
    _targets(ax, *targets)
    ax.legend(fontsize=8, loc="lower right")
    ax.set_title("cooperative mission: trajectories")
    return fig, ax


def map_snapshots(times: Any, maps: Any, positions: Any, *, area: Any, which: str = "target", target_xy: Any = None,
                  threats: Sequence[Sequence[tuple[Any, float]]] | None = None, ax: Any = None):
    """Target map (``which="target"``, target locations as squares) or threat map (declared
    threats as circles) at each snapshot time, with the UAVs then (triangles).

    Parameters
    ----------
    times : array (K,)
        Snapshot times [s].
    maps : array (K, ny, nx)
        The target (or threat) probability map at each snapshot.
    positions : array (K, N, 2)
        The UAVs' positions at each snapshot [km].
    area : (xmin, xmax, ymin, ymax)
        The mission area [km] (the maps' extent).
    which : {"target", "threat"}
    target_xy : array (m, 2), optional
        Target locations [km] (drawn on the target maps).
    threats : sequence of K sequences of (position, range), optional
        The threats declared at each snapshot [km] (drawn on the threat maps).
    ax : sequence of K axes, optional

    Returns
    -------
    (fig, axes)
    """
    K = len(times)
    if ax is None:
        from matplotlib.figure import Figure

        cols = min(K, 3)                       # rows of at most three: the figure fits the text column
        rows = -(-K // cols)
        fig = Figure(figsize=(2.4 * cols + 0.9, 2.5 * rows), layout="constrained")
        axes = [fig.add_subplot(rows, cols, k + 1) for k in range(K)]
    else:
        axes = list(np.atleast_1d(ax))
        fig = axes[0].figure
    a = np.asarray(area, dtype=float)
    mesh = None
    for k, axk in enumerate(axes[:K]):
        M = np.asarray(maps[k])
        mesh = axk.imshow(M, origin="lower", extent=(a[0], a[1], a[2], a[3]), vmin=0.0, vmax=1.0,
                          cmap="viridis" if which == "target" else "magma", interpolation="nearest")
        if which == "target":
            if target_xy is not None:
                xy = np.asarray(target_xy)
                axk.plot(xy[:, 0], xy[:, 1], "s", mfc="none", mec="w", ms=7, mew=0.8)
        elif threats is not None and len(threats[k]):
            xy = np.array([[float(p[0]), float(p[1])] for p, _ in threats[k]])
            draw_threats(axk, xy, [float(r) for _, r in threats[k]], marker=None, color="w", lw=0.8, ls="-")
        pos = np.asarray(positions[k])
        axk.plot(pos[:, 0], pos[:, 1], "w^", ms=5, mec="k")
        axk.set_xlim(a[0], a[1])
        axk.set_ylim(a[2], a[3])
        axk.set_title(f"t = {float(times[k]):.0f} s", fontsize=9)
        axk.set_xticks([])
        axk.set_yticks([])
    if mesh is not None:
        fig.colorbar(mesh, ax=axes, shrink=0.8, label=f"{which} probability")
    return fig, axes


def threat_snapshots(times: Any, maps: Any, positions: Any, threats: Sequence[Sequence[tuple[Any, float]]], *,
                     area: Any, ax: Any = None):
    """Threat map at each snapshot time (pop-ups appear as they are sensed); see :func:`map_snapshots`."""
    return map_snapshots(times, maps, positions, area=area, which="threat", threats=threats, ax=ax)


def separation_plot(times: Any, separation: Any, safety_distance: float, ax: Any = None):
    """Smallest distance between two airborne UAVs in each step, against the safety distance.

    Parameters
    ----------
    times : array (T+1,)
        Step times [s] (the last one ends the mission).
    separation : array (T,)
        Smallest separation [km] in each step (NaN: fewer than two airborne).
    safety_distance : float
        The safety distance d_safe [km].
    """
    fig, ax = fig_ax(ax, figsize=(6.4, 3.2))
    t = np.asarray(times)[:-1]
    s = np.asarray(separation, dtype=float)
    ok = np.isfinite(s)
    ax.semilogy(t[ok], s[ok], "-", color="tab:blue", lw=1.0, label="min separation")
    ax.axhline(float(safety_distance), color="tab:red", ls="--", label="safety distance $d_{safe}$")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("distance [km]")
    ax.legend(fontsize=8)
    return fig, ax


def compute_time_plot(times: Any, step_time: Any, milp_time: Any, rescue: Any, names: Sequence[str], ax: Any = None):
    """Wall-clock time per simulation step and per trajectory MILP; rescue-plan uses marked.

    Parameters
    ----------
    times : array (T+1,)
        Step times [s].
    step_time : array (T,)
        Wall-clock time of each whole step [s].
    milp_time : array (T, N)
        Wall-clock time of each UAV's MILP in each step [s] (NaN: none solved).
    rescue : array (T, N) of bool
        Whether the UAV flew its rescue plan in that step.
    names : sequence of N str
    """
    fig, ax = fig_ax(ax, figsize=(6.4, 3.2))
    t = np.asarray(times)[:-1]
    ax.semilogy(t, np.asarray(step_time), "-", color="0.4", lw=0.8, label="whole step")
    M = np.asarray(milp_time, dtype=float)
    R = np.asarray(rescue, dtype=bool)
    for i, n in enumerate(names):
        col = _UAV_COLOURS[i % len(_UAV_COLOURS)]
        ax.semilogy(t, M[:, i], ".", color=col, ms=2, label=f"MILP {n}")
        r = np.flatnonzero(R[:, i])
        if r.size:
            y = np.where(np.isfinite(M[r, i]), M[r, i], np.nanmax(M))
            ax.plot(t[r], y, "x", color=col, ms=5)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("wall-clock time [s]")
    ax.legend(fontsize=8, ncol=3, title="x: rescue plan used", title_fontsize=8)
    return fig, ax


def task_timeline(histories: Sequence[Sequence[tuple[float, str]]], names: Sequence[str], t_end: float,
                  ax: Any = None):
    """Status of every target location over time (the task-status map of 7.7).

    Parameters
    ----------
    histories : sequence of sequences of (time, status)
        Per target location, each status change: the time [s] and the new status.
    names : sequence of str
        The target locations' names.
    t_end : float
        End of the mission [s].
    """
    fig, ax = fig_ax(ax, figsize=(6.4, 0.5 + 0.35 * len(names)))
    for k, hist in enumerate(histories):
        h = [(float(a), str(b)) for a, b in hist]
        for j, (a, s) in enumerate(h):
            b = h[j + 1][0] if j + 1 < len(h) else float(t_end)
            ax.barh(k, max(b - a, 1e-9), left=a, color=STATUS_COLOURS.get(s, "k"), height=0.6)
    ax.set_yticks(range(len(names)), list(names))
    ax.set_xlabel("t [s]")
    from matplotlib.patches import Patch

    ax.legend(handles=[Patch(color=c, label=s) for s, c in STATUS_COLOURS.items()], fontsize=8, ncol=5,
              loc="upper center", bbox_to_anchor=(0.5, -0.35 if len(names) < 5 else -0.2))
    ax.invert_yaxis()
    return fig, ax


def loiter_circles(p_T: Any = (0.0, 0.0), v_T: Any = (0.2, 0.1), c: float = 30.0, n_points: int = 12, ax: Any = None):
    """The right and left loiter circles of a terminal state, their squares and the sample points
    of the type-2 constraints (thesis fig. 7.2, drawn from :mod:`uavtraj.coop.loiter`)."""
    from matplotlib.patches import Rectangle

    from ..coop.loiter import loiter_box, loiter_centre, loiter_points

    fig, ax = fig_ax(ax, figsize=(5.0, 5.0))
    th = np.linspace(0.0, 2.0 * np.pi, 200)
    samples = 2.0 * np.pi * np.arange(1, n_points) / n_points
    for side, col in (("right", "tab:blue"), ("left", "tab:green")):
        P = loiter_points(p_T, v_T, c, th, side)
        ax.plot(P[:, 0], P[:, 1], "-", color=col, label=f"{side} circle")
        S = loiter_points(p_T, v_T, c, samples, side)
        ax.plot(S[:, 0], S[:, 1], "o", color=col, ms=3)
        b = loiter_box(p_T, v_T, c, side)
        ax.add_patch(Rectangle((b[0], b[2]), b[1] - b[0], b[3] - b[2], fill=False, ls=":", color=col))
        ctr = loiter_centre(p_T, v_T, c, side)
        ax.plot(*ctr, "+", color=col)
    p = np.asarray(p_T, dtype=float)
    v = np.asarray(v_T, dtype=float)
    ax.annotate("", xy=p + 15 * v, xytext=p, arrowprops={"arrowstyle": "->", "color": "k"})
    ax.plot(*p, "ko", ms=4)
    ax.annotate("$p_T$, $\\vec v_T$", p, xytext=(6, -10), textcoords="offset points", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.legend(fontsize=8)
    return fig, ax
