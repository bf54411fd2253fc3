"""Figures of thesis chapter 4 (MILP): Example 1 (4.9), Example 2 (4.11), dynamic boundaries (4.12).

Every figure takes the paths [km], speed and acceleration profiles and per-step records it
draws, and an optional axes, and returns ``(fig, ax)`` (``ax`` a pair for the two-panel
figures); the registry targets ``ex-4.9``, ``ex-4.11`` and ``ex-4.12``
(:mod:`uavtraj.reproduce.ch4_milp`) adapt their results to these arguments.  Threats are
given as centres [km] and ranges [km]; boxes as rows ``(x0, x1, y0, y1)`` [km].

>>> import numpy as np
>>> P = np.array([[[0.0, 0.0], [50.0, 20.0], [90.0, 90.0]]])
>>> fig, ax = fig_4_9(P, np.array([[True, True, False]]), centres=[[60.0, 60.0]], ranges=[10.0],
...                   goal=[100.0, 100.0], box_scale=1.1)
>>> ax.lines[0].get_xydata().tolist(), len(ax.patches)     # the active part; circle and two boxes
([[0.0, 0.0], [50.0, 20.0], [90.0, 90.0]], 3)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._common import draw_boxes, draw_threats, fig_ax

__all__ = ["fig_4_1", "fig_4_2", "fig_4_3", "fig_4_4", "fig_4_5", "fig_4_6", "fig_4_7", "fig_4_9",
           "fig_4_9_cost_to_go", "fig_4_9_basin", "fig_4_10", "fig_4_11", "fig_4_12", "fig_4_13", "fig_4_14",
           "fig_4_15", "fig_4_16",
           "fig_4_18", "fig_4_19", "fig_4_20", "fig_4_20_cost_to_go", "fig_4_21", "fig_4_distances"]

_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple")


def _square_boxes(centres: Any, ranges: Any, scale: float) -> np.ndarray:
    c, R = np.asarray(centres, dtype=float).reshape(-1, 2), np.asarray(ranges, dtype=float).reshape(-1)
    h = scale * R
    return np.column_stack([c[:, 0] - h, c[:, 0] + h, c[:, 1] - h, c[:, 1] + h])


# -- Example 1: fixed horizon ---------------------------------------------------------------------------------
def _path_figure(path: Any, boxes: Any, centres: Any, ranges: Any, goal: Any, ax: Any, title: str):
    fig, ax = fig_ax(ax, figsize=(6.0, 4.6))
    draw_boxes(ax, boxes)
    draw_threats(ax, centres, ranges, marker=None, lw=0.8)
    P = np.asarray(path)
    ax.plot(P[:, 0], P[:, 1], ".-", ms=2.5, lw=0.8, color="tab:blue", label="MILP path")
    ax.plot(*P[0], "o", color="black", ms=5, label="start")
    ax.plot(*np.asarray(goal), "*", color="black", ms=10, label="goal")
    ax.set_aspect("equal")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8, loc="upper left")
    return fig, ax


_PATH_DOC = """Fig. {n}: the fixed-horizon MILP plan {what}.

    Parameters
    ----------
    path : array (N+1, 2)
        Planned positions [km], from the start.
    boxes : array (B, 4)
        The obstacle boxes ``(x0, x1, y0, y1)`` [km] (grey).
    centres, ranges : array (B, 2), (B,)
        The radars and their ranges [km] (dashed circles).
    goal : array (2,)
        The goal [km].
    N : int
        The horizon (steps; the title).

    Returns
    -------
    (fig, ax)
    """


def fig_4_1(path: Any, *, boxes: Any, centres: Any, ranges: Any, goal: Any, N: int, ax: Any = None):
    return _path_figure(path, boxes, centres, ranges, goal, ax, f"one box, N = {int(N)}")


def fig_4_2(path: Any, *, boxes: Any, centres: Any, ranges: Any, goal: Any, N: int, ax: Any = None):
    return _path_figure(path, boxes, centres, ranges, goal, ax, f"one box, N = {int(N)}")


def fig_4_5(path: Any, *, boxes: Any, centres: Any, ranges: Any, goal: Any, N: int, ax: Any = None):
    return _path_figure(path, boxes, centres, ranges, goal, ax, f"three boxes, N = {int(N)}")


fig_4_1.__doc__ = _PATH_DOC.format(n="4.1", what="round one box, N = 120 (the goal is not reached)")
fig_4_2.__doc__ = _PATH_DOC.format(n="4.2", what="round one box, N = 130 (the goal is reached)")
fig_4_5.__doc__ = _PATH_DOC.format(n="4.5", what="round three boxes, N = 155")


def _speed(speed: Any, dt: float, v_max: float, ax: Any):
    fig, ax = fig_ax(ax, figsize=(5.8, 3.4))
    y = np.asarray(speed)
    ax.plot(float(dt) * np.arange(y.size), y, color="tab:blue")
    ax.axhline(float(v_max), color="0.5", ls=":", lw=0.8)
    ax.set_ylabel("speed [m/s]")
    ax.set_xlabel("time [s]")
    return fig, ax


def _accel(accel: Any, dt: float, a_max: float, ax: Any):
    fig, ax = fig_ax(ax, figsize=(5.8, 3.4))
    y = np.asarray(accel)
    ax.step(float(dt) * np.arange(y.size), y, where="post", color="tab:orange")
    ax.axhline(float(a_max), color="0.5", ls=":", lw=0.8)
    ax.set_ylabel("acceleration [m/s$^2$]")
    ax.set_xlabel("time [s]")
    return fig, ax


def fig_4_3(speed: Any, *, dt: float, v_max: float, ax: Any = None):
    """Fig. 4.3: speed [m/s] of the plan round one box, N = 130, at steps of ``dt`` [s] (dotted: ``v_max``)."""
    return _speed(speed, dt, v_max, ax)


def fig_4_4(accel: Any, *, dt: float, a_max: float, ax: Any = None):
    """Fig. 4.4: acceleration [m/s^2] of the plan round one box, N = 130 (dotted: ``a_max``)."""
    return _accel(accel, dt, a_max, ax)


def fig_4_6(speed: Any, *, dt: float, v_max: float, ax: Any = None):
    """Fig. 4.6: speed [m/s] of the plan round three boxes, at steps of ``dt`` [s] (dotted: ``v_max``)."""
    return _speed(speed, dt, v_max, ax)


def fig_4_7(accel: Any, *, dt: float, a_max: float, ax: Any = None):
    """Fig. 4.7: acceleration [m/s^2] of the plan round three boxes (dotted: ``a_max``)."""
    return _accel(accel, dt, a_max, ax)


# -- Example 2 and 4.12: receding horizon ----------------------------------------------------------------------
def _rhc_map(positions: Any, active: Any, centres: Any, ranges: Any, goal: Any, ax: Any, *,
             box_scale: float | None, title: str):
    fig, ax = fig_ax(ax, figsize=(6.2, 5.6))
    draw_threats(ax, centres, ranges, marker=None, lw=0.8, ls="-")
    if box_scale is not None:
        for s, ls in ((1.0, "-"), (box_scale, ":")):
            draw_boxes(ax, _square_boxes(centres, ranges, s), fill=False, edgecolor="0.4", ls=ls)
    P, act = np.asarray(positions), np.asarray(active)
    for k in range(P.shape[0]):
        n = int(np.count_nonzero(act[k])) + 1
        ax.plot(P[k, :n, 0], P[k, :n, 1], lw=1.0, color=_COLORS[k % 5], label=f"UAV{k + 1}")
        ax.plot(*P[k, 0], "o", color=_COLORS[k % 5], ms=4)
    ax.plot(*np.asarray(goal), "*", color="black", ms=11, label="goal")
    ax.set_aspect("equal")
    ax.set_xlim(0, 200)
    ax.set_ylim(0, 200)
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8, loc="lower right")
    return fig, ax


_RHC_DOC = """

    Parameters
    ----------
    positions : array (NV, T+1, 2)
        Positions of the UAVs [km] at each step (:attr:`uavtraj.milp.RhcResult.positions`).
    active : array (NV, T+1) of bool
        Whether each UAV was flying at each step (its path is drawn that far).
    centres, ranges : array (B, 2), (B,)
        The radars and their ranges [km].
    goal : array (2,)
        The goal [km].{box}

    Returns
    -------
    (fig, ax)
    """
_BOX_DOC = """
    box_scale : float
        The soft boxes are squares of half-width ``box_scale * range`` (dotted; solid: the range)."""


def fig_4_9(positions: Any, active: Any, *, centres: Any, ranges: Any, goal: Any, box_scale: float,
            ax: Any = None):
    return _rhc_map(positions, active, centres, ranges, goal, ax, box_scale=box_scale,
                    title="Example 2: receding horizon, soft boxes")


def fig_4_9_cost_to_go(positions: Any, active: Any, *, centres: Any, ranges: Any, goal: Any, box_scale: float,
                       ax: Any = None):
    return _rhc_map(positions, active, centres, ranges, goal, ax, box_scale=box_scale,
                    title="Example 2: receding horizon with a visibility-graph cost-to-go")


def fig_4_20(positions: Any, active: Any, *, centres: Any, ranges: Any, goal: Any, ax: Any = None):
    return _rhc_map(positions, active, centres, ranges, goal, ax, box_scale=None,
                    title="dynamic boundaries, three UAVs")


def fig_4_20_cost_to_go(positions: Any, active: Any, *, centres: Any, ranges: Any, goal: Any, ax: Any = None):
    return _rhc_map(positions, active, centres, ranges, goal, ax, box_scale=None,
                    title="dynamic boundaries with a visibility-graph cost-to-go")


fig_4_9.__doc__ = ("Fig. 4.9: Example 2, three UAVs by receding horizon, soft boxes enlarged by 10 %."
                   + _RHC_DOC.format(box=_BOX_DOC))
fig_4_9_cost_to_go.__doc__ = ("Example 2 as fig. 4.9, with the visibility-graph cost-to-go (beyond the thesis)."
                              + _RHC_DOC.format(box=_BOX_DOC))
fig_4_20.__doc__ = ("Fig. 4.20: the three UAVs of Example 2 with dynamic boundaries (4.12)."
                    + _RHC_DOC.format(box=""))
fig_4_20_cost_to_go.__doc__ = ("The three UAVs of fig. 4.20 with the visibility-graph cost-to-go (beyond the thesis)."
                               + _RHC_DOC.format(box=""))


def fig_4_9_basin(positions: Any, active: Any, *, centres: Any, ranges: Any, goal: Any, box_scale: float,
                  basin: Any, ax: Any = None):
    """Example 2 with the printed cost: the 1-norm basin that holds the UAVs (beyond the thesis).

    Shaded: the basin (:func:`uavtraj.milp.one_norm_basin`) of the deepest-held UAV's last
    position; dashed: the contour ``phi = `` pass level; crosses: the passes; the UAVs' paths.

    Parameters
    ----------
    positions, active, centres, ranges, goal, box_scale
        As :func:`fig_4_9`.
    basin : Basin or None
        A :class:`uavtraj.milp.basin.Basin` (or any object with its attributes ``xs``, ``ys``,
        ``mask``, ``floor_point``, ``floor``, ``level``, ``passes``); None when no UAV is held
        (a message instead of the map).

    Returns
    -------
    (fig, ax)
    """
    if basin is None:
        fig, ax = fig_ax(ax, figsize=(6.2, 5.6))
        ax.text(0.5, 0.5, "every UAV arrived or is in no basin: nothing holds them", ha="center", va="center",
                transform=ax.transAxes, fontsize=9)
        ax.set_axis_off()
        return fig, ax
    own = ax is None
    fig, ax = _rhc_map(positions, active, centres, ranges, goal, ax, box_scale=box_scale,
                       title="Example 2, printed cost: the basin of the 1-norm that holds the UAVs")
    if own:   # room for the legend on the right
        fig.set_size_inches(8.0, 5.6)
    xs, ys, mask = np.asarray(basin.xs), np.asarray(basin.ys), np.asarray(basin.mask)
    ax.contourf(xs, ys, mask.T.astype(float), levels=[0.5, 1.5], colors=["tab:cyan"], alpha=0.25)
    g = np.asarray(goal)
    X, Y = np.meshgrid(np.linspace(0, 200, 401), np.linspace(0, 200, 401))
    ax.contour(X, Y, np.abs(X - g[0]) + np.abs(Y - g[1]), levels=[float(basin.level)], colors="0.2",
               linestyles="--", linewidths=0.8)
    fx, fy = np.asarray(basin.floor_point)
    ax.plot(fx, fy, "v", color="black", ms=7, label=f"floor, phi = {float(basin.floor):.1f} km")
    P = np.asarray(basin.passes).reshape(-1, 2)
    if len(P):
        ax.plot(P[:, 0], P[:, 1], "X", color="black", ms=8, ls="none",
                label=f"pass, phi = {float(basin.level):.1f} km")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig, ax


def _two_panels(ax: Any, figsize: tuple[float, float]):
    """A figure with two stacked axes sharing x, or the given pair of axes."""
    if ax is not None:
        axes = np.atleast_1d(ax)
        return axes[0].figure, axes
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.subplots(2, 1, sharex=True)


def _speed_accel(k: int, t: Any, speed: Any, accel: Any, v_min: float, v_max: float, a_max: float, ax: Any):
    fig, axes = _two_panels(ax, (6.0, 4.4))
    t = np.asarray(t)
    axes[0].plot(t, np.asarray(speed), color=_COLORS[k % 5])
    for v in (float(v_min), float(v_max)):
        axes[0].axhline(v, color="0.5", ls=":", lw=0.8)
    axes[0].set_ylabel("speed [m/s]")
    axes[-1].plot(t[:-1], np.asarray(accel), color=_COLORS[k % 5], lw=0.7)
    axes[-1].axhline(float(a_max), color="0.5", ls=":", lw=0.8)
    axes[-1].set_ylabel("acceleration [m/s$^2$]")
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title(f"UAV{k + 1}", fontsize=9)
    return fig, axes


_SPEED_DOC = """Fig. {n}: speed and acceleration of UAV{k} (Example 2).

    Parameters
    ----------
    t : array (n,)
        Times [s] while it flies.
    speed : array (n,)
        Speed [m/s] (dotted: ``v_min``, ``v_max``).
    accel : array (n-1,)
        Acceleration [m/s^2] applied in each step (dotted: ``a_max``).
    ax : pair of axes, optional

    Returns
    -------
    (fig, axes)
    """


def fig_4_10(t: Any, speed: Any, accel: Any, *, v_min: float, v_max: float, a_max: float, ax: Any = None):
    return _speed_accel(0, t, speed, accel, v_min, v_max, a_max, ax)


def fig_4_11(t: Any, speed: Any, accel: Any, *, v_min: float, v_max: float, a_max: float, ax: Any = None):
    return _speed_accel(1, t, speed, accel, v_min, v_max, a_max, ax)


def fig_4_12(t: Any, speed: Any, accel: Any, *, v_min: float, v_max: float, a_max: float, ax: Any = None):
    return _speed_accel(2, t, speed, accel, v_min, v_max, a_max, ax)


for _k, _f in enumerate((fig_4_10, fig_4_11, fig_4_12)):
    _f.__doc__ = _SPEED_DOC.format(n=f"4.{10 + _k}", k=_k + 1)


def fig_4_13(positions: Any, solve_time: Any, *, dt: float, centres: Any, ranges: Any, box_scale: float,
             ax: Any = None):
    """Fig. 4.13: where the UAVs are at the step with the longest solve time (Example 2).

    Parameters
    ----------
    positions : array (NV, T+1, 2)
        Positions [km] at each step.
    solve_time : array (T,)
        Solve time of each step [s].
    dt : float
        Step [s].
    centres, ranges, box_scale
        As :func:`fig_4_9`.

    Returns
    -------
    (fig, ax)
    """
    st = np.asarray(solve_time)
    k = int(np.argmax(st))
    fig, ax = fig_ax(ax, figsize=(5.6, 4.6))
    P = np.asarray(positions)
    lo, hi = P[:, k].min(axis=0) - 6.0, P[:, k].max(axis=0) + 6.0
    draw_threats(ax, centres, ranges, marker=None, lw=0.8, ls="-")
    draw_boxes(ax, _square_boxes(centres, ranges, float(box_scale)), fill=False, edgecolor="0.4", ls=":")
    for j in range(P.shape[0]):
        a, b = max(0, k - 60), min(P.shape[1], k + 30)
        ax.plot(P[j, a:b, 0], P[j, a:b, 1], lw=0.8, color=_COLORS[j % 5])
        ax.plot(*P[j, k], "o", color=_COLORS[j % 5], ms=6, label=f"UAV{j + 1} at t = {k * float(dt):.0f} s")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.set_title(f"slowest step: {st[k]:.3f} s", fontsize=9)
    ax.legend(fontsize=8)
    return fig, ax


def fig_4_14(step_t: Any, solve_time: Any, rescue: Any, *, step_dt: float, ax: Any = None):
    """Fig. 4.14: MILP solve time [s] of every receding-horizon step (Example 2).

    Parameters
    ----------
    step_t : array (T,)
        Simulated time of each step [s].
    solve_time : array (T,)
        Its solve time [s].
    rescue : array (T,) of bool
        Steps that flew the rescue plan (crossed).
    step_dt : float
        One step of flight [s] (the real-time line).
    """
    fig, ax = fig_ax(ax, figsize=(6.0, 3.4))
    st = np.asarray(solve_time)
    t = np.asarray(step_t)
    ax.semilogy(t, np.maximum(st, 1e-4), lw=0.6, color="tab:blue", label="our step time")
    ax.axhline(float(step_dt), color="tab:red", ls=":", lw=0.8, label="one step of flight (real time)")
    resc = np.asarray(rescue).astype(bool)
    if resc.any():
        ax.plot(t[resc], np.maximum(st[resc], 1e-4), "x", color="tab:red", ms=4, label="rescue")
    ax.set_xlabel("simulated time [s]")
    ax.set_ylabel("solve time [s]")
    ax.legend(fontsize=8)
    return fig, ax


def fig_4_15(solve_time: Any, ax: Any = None):
    """Fig. 4.15: distribution of the step solve times [s] (the thesis zooms into two time ranges)."""
    fig, ax = fig_ax(ax, figsize=(5.6, 3.4))
    st = np.asarray(solve_time) * 1e3
    bins = np.logspace(np.log10(max(st.min(), 0.1)), np.log10(max(st.max(), 1.0)), 40)
    ax.hist(st, bins=bins, color="tab:blue")
    ax.set_xscale("log")
    ax.set_xlabel("step solve time [ms]")
    ax.set_ylabel("steps")
    return fig, ax


def fig_4_16(t: Any, turn_rates: Any, ax: Any = None):
    """Fig. 4.16: turning rates of the UAVs (Example 2).

    Parameters
    ----------
    t : array (T,)
        Times [s] of the steps.
    turn_rates : array (NV, T)
        Turn rate of each UAV [rad/s] (drawn in deg/s).
    """
    fig, ax = fig_ax(ax, figsize=(6.0, 3.4))
    tr = np.asarray(turn_rates)
    for k in range(tr.shape[0]):
        ax.plot(np.asarray(t), np.degrees(tr[k]), lw=0.6, color=_COLORS[k % 5], label=f"UAV{k + 1}")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("turn rate [deg/s]")
    ax.legend(fontsize=8)
    return fig, ax


def fig_4_distances(t: Any, pair_distance: Any, *, d_col: float, ax: Any = None):
    """Distances between each pair of UAVs over time (fig. 4.21 for the dynamic case).

    Parameters
    ----------
    t : array (T+1,)
        Times [s].
    pair_distance : array (pairs, T+1)
        Distance [km] of each pair (UAV1-UAV2, UAV1-UAV3, UAV2-UAV3, ...), NaN when neither flies.
    d_col : float
        The collision distance [km] (dotted).
    """
    fig, ax = fig_ax(ax, figsize=(6.0, 3.4))
    D = np.asarray(pair_distance)
    t = np.asarray(t)
    labels = ("UAV1-UAV2", "UAV1-UAV3", "UAV2-UAV3")
    for k in range(D.shape[0]):
        ax.plot(t, D[k], lw=0.9, color=_COLORS[k % 5], label=labels[k] if k < 3 else f"pair {k}")
    ax.axhline(float(d_col), color="tab:red", ls=":", lw=0.8, label="d_col")
    ax.set_yscale("log")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("distance [km]")
    ax.legend(fontsize=8)
    return fig, ax


def fig_4_21(t: Any, pair_distance: Any, *, d_col: float, ax: Any = None):
    """Fig. 4.21: distances between the UAVs with dynamic boundaries; arguments as :func:`fig_4_distances`."""
    return fig_4_distances(t, pair_distance, d_col=d_col, ax=ax)


def fig_4_18(peak_time: Any, total_time: Any, *, time_limit: float, ax: Any = None):
    """Fig. 4.18: peak step time (a) and total computation time (b) [s] of each random scenario.

    ``time_limit`` [s] is the thesis' real-time limit per step (dotted).  Returns ``(fig, axes)``.
    """
    fig, axes = _two_panels(ax, (6.4, 4.6))
    pk = np.asarray(peak_time)
    k = np.arange(1, pk.size + 1)
    axes[0].bar(k, pk, color="tab:blue")
    axes[0].axhline(float(time_limit), color="tab:red", ls=":", lw=0.8, label="thesis' real-time limit")
    axes[0].legend(fontsize=8)
    axes[0].set_ylabel("peak step time [s]")
    axes[1].bar(k, np.asarray(total_time), color="tab:orange")
    axes[1].set_ylabel("total computation [s]")
    axes[1].set_xlabel("scenario")
    return fig, axes


def fig_4_19(avg_risk: Any, flight_time: Any, reached: Any, ax: Any = None):
    """Fig. 4.19: average risk (a, chapter-5 model) and flight time (b) [s] of each random scenario.

    Scenarios whose UAV did not reach the goal (``reached`` False) are red.  Returns ``(fig, axes)``.
    """
    fig, axes = _two_panels(ax, (6.4, 4.6))
    ar = np.asarray(avg_risk)
    k = np.arange(1, ar.size + 1)
    ok = np.asarray(reached).astype(bool)
    axes[0].bar(k, ar, color=np.where(ok, "tab:blue", "tab:red"))
    axes[0].set_ylabel("average risk")
    axes[1].bar(k, np.asarray(flight_time), color=np.where(ok, "tab:orange", "tab:red"))
    axes[1].set_ylabel("flight time [s]")
    axes[1].set_xlabel("scenario (red: goal not reached)")
    return fig, axes
