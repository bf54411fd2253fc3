"""Figures of thesis chapter 4 (MILP): drawn from the results of ``ex-4.9``, ``ex-4.11``, ``ex-4.12``.

Each function takes the target's :class:`~uavtraj.reproduce.Result` (computed when
omitted) and an optional axes, and returns ``(fig, ax)`` (``ax`` an array for the
two-panel figures).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._common import fig_ax

__all__ = ["fig_4_1", "fig_4_2", "fig_4_3", "fig_4_4", "fig_4_5", "fig_4_6", "fig_4_7", "fig_4_9",
           "fig_4_9_cost_to_go", "fig_4_9_basin", "fig_4_10", "fig_4_11", "fig_4_12", "fig_4_13", "fig_4_14",
           "fig_4_15", "fig_4_16",
           "fig_4_18", "fig_4_19", "fig_4_20", "fig_4_20_cost_to_go", "fig_4_21", "fig_4_distances"]

_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple")


def _result(result: Any, target: str):
    if result is None:
        from ..reproduce import run

        result = run(target)
    return result


def _boxes(ax: Any, rects: np.ndarray, **kw: Any) -> None:
    from matplotlib.patches import Rectangle

    style = {"fill": True, "facecolor": "0.85", "edgecolor": "0.3", "lw": 0.8}
    style.update(kw)
    for x0, x1, y0, y1 in np.asarray(rects).reshape(-1, 4):
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, **style))


def _circles(ax: Any, centres: np.ndarray, ranges: np.ndarray, **kw: Any) -> None:
    from matplotlib.patches import Circle

    style = {"fill": False, "color": "tab:red", "lw": 0.8}
    style.update(kw)
    for (x, y), r in zip(np.asarray(centres).reshape(-1, 2), np.asarray(ranges).reshape(-1)):
        ax.add_patch(Circle((x, y), r, **style))


def _missing(ax: Any, key: str, figsize: tuple[float, float]):
    fig, ax = fig_ax(ax, figsize=figsize)
    ax.text(0.5, 0.5, f"'{key}' is computed in the full profile only", ha="center", va="center",
            transform=ax.transAxes, fontsize=9)
    ax.set_axis_off()
    return fig, ax


def _path_figure(r: Any, key: str, ax: Any, title: str):
    if f"{key}_path" not in r.data:
        return _missing(ax, key, (6.0, 4.6))
    fig, ax = fig_ax(ax, figsize=(6.0, 4.6))
    d = r.data
    _boxes(ax, d[f"{key}_rects"])
    _circles(ax, d[f"{key}_centres"], d[f"{key}_ranges"], ls="--")
    P = np.asarray(d[f"{key}_path"])
    ax.plot(P[:, 0], P[:, 1], ".-", ms=2.5, lw=0.8, color="tab:blue", label="MILP path")
    ax.plot(*P[0], "o", color="black", ms=5, label="start")
    g = np.asarray(d[f"{key}_goal"])
    ax.plot(*g, "*", color="black", ms=10, label="goal")
    ax.set_aspect("equal")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    return fig, ax


def _profile_figure(r: Any, key: str, ax: Any, what: str):
    if f"{key}_speed" not in r.data:
        return _missing(ax, key, (5.8, 3.4))
    fig, ax = fig_ax(ax, figsize=(5.8, 3.4))
    d = r.data
    dt = float(d[f"{key}_dt"])
    if what == "speed":
        y = np.asarray(d[f"{key}_speed"])
        t = dt * np.arange(y.size)
        ax.plot(t, y, color="tab:blue")
        ax.axhline(float(d["v_max"]), color="0.5", ls=":", lw=0.8)
        ax.set_ylabel("speed [m/s]")
    else:
        y = np.asarray(d[f"{key}_accel"])
        t = dt * np.arange(y.size)
        ax.step(t, y, where="post", color="tab:orange")
        ax.axhline(float(d["a_max"]), color="0.5", ls=":", lw=0.8)
        ax.set_ylabel("acceleration [m/s$^2$]")
    ax.set_xlabel("time [s]")
    return fig, ax


def fig_4_1(result: Any = None, ax: Any = None):
    """Fig. 4.1: one box, N = 120 (the goal is not reached)."""
    r = _result(result, "ex-4.9")
    return _path_figure(r, "one120", ax, f"one box, N = {int(r.data['one120_N'])}")


def fig_4_2(result: Any = None, ax: Any = None):
    """Fig. 4.2: one box, N = 130 (the goal is reached)."""
    r = _result(result, "ex-4.9")
    return _path_figure(r, "one130", ax, f"one box, N = {int(r.data['one130_N'])}")


def fig_4_3(result: Any = None, ax: Any = None):
    """Fig. 4.3: speed, one box, N = 130."""
    return _profile_figure(_result(result, "ex-4.9"), "one130", ax, "speed")


def fig_4_4(result: Any = None, ax: Any = None):
    """Fig. 4.4: acceleration, one box, N = 130."""
    return _profile_figure(_result(result, "ex-4.9"), "one130", ax, "accel")


def fig_4_5(result: Any = None, ax: Any = None):
    """Fig. 4.5: three boxes, N = 155."""
    r = _result(result, "ex-4.9")
    return _path_figure(r, "three", ax, f"three boxes, N = {int(r.data.get('three_N', 155))}")


def fig_4_6(result: Any = None, ax: Any = None):
    """Fig. 4.6: speed, three boxes."""
    return _profile_figure(_result(result, "ex-4.9"), "three", ax, "speed")


def fig_4_7(result: Any = None, ax: Any = None):
    """Fig. 4.7: acceleration, three boxes."""
    return _profile_figure(_result(result, "ex-4.9"), "three", ax, "accel")


def _rhc_map(r: Any, ax: Any, *, boxes_scale: float | None, title: str, prefix: str = ""):
    fig, ax = fig_ax(ax, figsize=(6.2, 5.6))
    d = r.data
    c, R = np.asarray(d["centres"]), np.asarray(d["ranges"])
    _circles(ax, c, R)
    if boxes_scale is not None:
        for s, ls in ((1.0, "-"), (boxes_scale, ":")):
            h = s * R
            _boxes(ax, np.column_stack([c[:, 0] - h, c[:, 0] + h, c[:, 1] - h, c[:, 1] + h]), fill=False,
                   edgecolor="0.4", ls=ls)
    P, act = np.asarray(d[prefix + "positions"]), np.asarray(d[prefix + "active"])
    for k in range(P.shape[0]):
        n = int(np.count_nonzero(act[k])) + 1
        ax.plot(P[k, :n, 0], P[k, :n, 1], lw=1.0, color=_COLORS[k % 5], label=f"UAV{k + 1}")
        ax.plot(*P[k, 0], "o", color=_COLORS[k % 5], ms=4)
    ax.plot(*np.asarray(d["goal"]), "*", color="black", ms=11, label="goal")
    ax.set_aspect("equal")
    ax.set_xlim(0, 200)
    ax.set_ylim(0, 200)
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    return fig, ax


def fig_4_9(result: Any = None, ax: Any = None):
    """Fig. 4.9: Example 2, three UAVs by receding horizon, soft boxes enlarged by 10 %."""
    r = _result(result, "ex-4.11")
    return _rhc_map(r, ax, boxes_scale=float(r.data["box_scale"]), title="Example 2: receding horizon, soft boxes")


def fig_4_9_cost_to_go(result: Any = None, ax: Any = None):
    """Example 2 as fig. 4.9, with the visibility-graph cost-to-go (beyond the thesis)."""
    r = _result(result, "ex-4.11")
    if "ctg_positions" not in r.data:
        return _missing(ax, "ctg_positions", (6.2, 5.6))
    return _rhc_map(r, ax, boxes_scale=float(r.data["box_scale"]), prefix="ctg_",
                    title="Example 2: receding horizon with a visibility-graph cost-to-go")


def fig_4_9_basin(result: Any = None, ax: Any = None):
    """Example 2 with the printed cost: the 1-norm basin that holds the UAVs (beyond the thesis).

    Shaded: the basin (:func:`uavtraj.milp.one_norm_basin`) of the deepest-held UAV's last
    position; dashed: the contour ``phi = `` pass level; crosses: the passes; the UAVs' paths.
    """
    r = _result(result, "ex-4.11")
    d = r.data
    if "basin_mask" not in d:
        fig, ax = fig_ax(ax, figsize=(6.2, 5.6))
        ax.text(0.5, 0.5, "every UAV arrived or is in no basin: nothing holds them", ha="center", va="center",
                transform=ax.transAxes, fontsize=9)
        ax.set_axis_off()
        return fig, ax
    own = ax is None
    fig, ax = _rhc_map(r, ax, boxes_scale=float(d["box_scale"]),
                       title="Example 2, printed cost: the basin of the 1-norm that holds the UAVs")
    if own:   # room for the legend on the right
        fig.set_size_inches(8.0, 5.6)
    xs, ys, mask = np.asarray(d["basin_xs"]), np.asarray(d["basin_ys"]), np.asarray(d["basin_mask"])
    ax.contourf(xs, ys, mask.T.astype(float), levels=[0.5, 1.5], colors=["tab:cyan"], alpha=0.25)
    g = np.asarray(d["goal"])
    X, Y = np.meshgrid(np.linspace(0, 200, 401), np.linspace(0, 200, 401))
    ax.contour(X, Y, np.abs(X - g[0]) + np.abs(Y - g[1]), levels=[float(d["basin_level"])], colors="0.2",
               linestyles="--", linewidths=0.8)
    fx, fy = np.asarray(d["basin_floor_point"])
    ax.plot(fx, fy, "v", color="black", ms=7, label=f"floor, phi = {float(d['basin_floor']):.1f} km")
    P = np.asarray(d["basin_passes"]).reshape(-1, 2)
    if len(P):
        ax.plot(P[:, 0], P[:, 1], "X", color="black", ms=8, ls="none",
                label=f"pass, phi = {float(d['basin_level']):.1f} km")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig, ax


def _two_panels(ax: Any, figsize: tuple[float, float]):
    """A figure with two stacked axes sharing x, or the given pair of axes."""
    if ax is not None:
        axes = np.atleast_1d(ax)
        return axes[0].figure, axes
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.subplots(2, 1, sharex=True)


def _speed_accel(r: Any, k: int, ax: Any):
    d = r.data
    fig, axes = _two_panels(ax, (6.0, 4.4))
    act = np.asarray(d["active"])[k]
    n = int(np.count_nonzero(act)) + 1
    t = np.asarray(d["t"])[:n]
    axes[0].plot(t, np.asarray(d["speeds"])[k, :n], color=_COLORS[k % 5])
    for v in (float(d["v_min"]), float(d["v_max"])):
        axes[0].axhline(v, color="0.5", ls=":", lw=0.8)
    axes[0].set_ylabel("speed [m/s]")
    a = np.asarray(d["accels"])[k, : n - 1]
    axes[-1].plot(t[:-1], a, color=_COLORS[k % 5], lw=0.7)
    axes[-1].axhline(float(d["a_max"]), color="0.5", ls=":", lw=0.8)
    axes[-1].set_ylabel("acceleration [m/s$^2$]")
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title(f"UAV{k + 1}", fontsize=9)
    return fig, axes


def fig_4_10(result: Any = None, ax: Any = None):
    """Fig. 4.10: speed and acceleration of UAV1 (Example 2)."""
    return _speed_accel(_result(result, "ex-4.11"), 0, ax)


def fig_4_11(result: Any = None, ax: Any = None):
    """Fig. 4.11: speed and acceleration of UAV2."""
    return _speed_accel(_result(result, "ex-4.11"), 1, ax)


def fig_4_12(result: Any = None, ax: Any = None):
    """Fig. 4.12: speed and acceleration of UAV3."""
    return _speed_accel(_result(result, "ex-4.11"), 2, ax)


def fig_4_13(result: Any = None, ax: Any = None):
    """Fig. 4.13: where the UAVs are at the step with the longest solve time (Example 2)."""
    r = _result(result, "ex-4.11")
    d = r.data
    st = np.asarray(d["solve_time"])
    k = int(np.argmax(st))
    fig, ax = fig_ax(ax, figsize=(5.6, 4.6))
    P, act = np.asarray(d["positions"]), np.asarray(d["active"])
    lo, hi = P[:, k].min(axis=0) - 6.0, P[:, k].max(axis=0) + 6.0
    c, R = np.asarray(d["centres"]), np.asarray(d["ranges"])
    _circles(ax, c, R)
    h = float(d["box_scale"]) * R
    _boxes(ax, np.column_stack([c[:, 0] - h, c[:, 0] + h, c[:, 1] - h, c[:, 1] + h]), fill=False, edgecolor="0.4",
           ls=":")
    for j in range(P.shape[0]):
        a, b = max(0, k - 60), min(P.shape[1], k + 30)
        ax.plot(P[j, a:b, 0], P[j, a:b, 1], lw=0.8, color=_COLORS[j % 5])
        ax.plot(*P[j, k], "o", color=_COLORS[j % 5], ms=6, label=f"UAV{j + 1} at t = {k * float(d['t'][1]):.0f} s")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.set_title(f"slowest step: {st[k]:.3f} s", fontsize=9)
    ax.legend(fontsize=7)
    return fig, ax


def fig_4_14(result: Any = None, ax: Any = None):
    """Fig. 4.14: MILP solve time of every receding-horizon step (Example 2)."""
    r = _result(result, "ex-4.11")
    fig, ax = fig_ax(ax, figsize=(6.0, 3.4))
    d = r.data
    st = np.asarray(d["solve_time"])
    t = np.asarray(d["step_t"])
    ax.semilogy(t, np.maximum(st, 1e-4), lw=0.6, color="tab:blue", label="our step time")
    ax.axhline(float(d["step_dt"]), color="tab:red", ls=":", lw=0.8, label="one step of flight (real time)")
    resc = np.asarray(d["rescue"]).astype(bool)
    if resc.any():
        ax.plot(t[resc], np.maximum(st[resc], 1e-4), "x", color="tab:red", ms=4, label="rescue")
    ax.set_xlabel("simulated time [s]")
    ax.set_ylabel("solve time [s]")
    ax.legend(fontsize=7)
    return fig, ax


def fig_4_15(result: Any = None, ax: Any = None):
    """Fig. 4.15: distribution of the step solve times (the thesis zooms into two time ranges)."""
    r = _result(result, "ex-4.11")
    fig, ax = fig_ax(ax, figsize=(5.6, 3.4))
    st = np.asarray(r.data["solve_time"]) * 1e3
    bins = np.logspace(np.log10(max(st.min(), 0.1)), np.log10(max(st.max(), 1.0)), 40)
    ax.hist(st, bins=bins, color="tab:blue")
    ax.set_xscale("log")
    ax.set_xlabel("step solve time [ms]")
    ax.set_ylabel("steps")
    return fig, ax


def fig_4_16(result: Any = None, ax: Any = None):
    """Fig. 4.16: turning rates of the three UAVs (Example 2)."""
    r = _result(result, "ex-4.11")
    fig, ax = fig_ax(ax, figsize=(6.0, 3.4))
    d = r.data
    tr = np.asarray(d["turn_rates"])
    t = np.asarray(d["t"])[1:]
    for k in range(tr.shape[0]):
        ax.plot(t, np.degrees(tr[k]), lw=0.6, color=_COLORS[k % 5], label=f"UAV{k + 1}")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("turn rate [deg/s]")
    ax.legend(fontsize=7)
    return fig, ax


def fig_4_distances(result: Any = None, ax: Any = None, *, target: str = "ex-4.11", prefix: str = ""):
    """Distances between each pair of UAVs over time (fig. 4.21 for the dynamic case)."""
    r = _result(result, target)
    fig, ax = fig_ax(ax, figsize=(6.0, 3.4))
    d = r.data
    D = np.asarray(d[prefix + "pair_distance"])
    t = np.asarray(d[prefix + "t"])
    labels = ("UAV1-UAV2", "UAV1-UAV3", "UAV2-UAV3")
    for k in range(D.shape[0]):
        ax.plot(t, D[k], lw=0.9, color=_COLORS[k % 5], label=labels[k] if k < 3 else f"pair {k}")
    ax.axhline(float(d["d_col"]), color="tab:red", ls=":", lw=0.8, label="d_col")
    ax.set_yscale("log")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("distance [km]")
    ax.legend(fontsize=7)
    return fig, ax


def fig_4_18(result: Any = None, ax: Any = None):
    """Fig. 4.18: peak (a) and total (b) computation time of each random scenario."""
    r = _result(result, "ex-4.12")
    d = r.data
    fig, axes = _two_panels(ax, (6.4, 4.6))
    k = np.arange(1, np.asarray(d["peak_time"]).size + 1)
    axes[0].bar(k, np.asarray(d["peak_time"]), color="tab:blue")
    axes[0].axhline(float(d["time_limit"]), color="tab:red", ls=":", lw=0.8, label="thesis' real-time limit")
    axes[0].legend(fontsize=7)
    axes[0].set_ylabel("peak step time [s]")
    axes[1].bar(k, np.asarray(d["total_time"]), color="tab:orange")
    axes[1].set_ylabel("total computation [s]")
    axes[1].set_xlabel("scenario")
    return fig, axes


def fig_4_19(result: Any = None, ax: Any = None):
    """Fig. 4.19: average risk (a, chapter-5 model) and flight time (b) of each random scenario."""
    r = _result(result, "ex-4.12")
    d = r.data
    fig, axes = _two_panels(ax, (6.4, 4.6))
    k = np.arange(1, np.asarray(d["avg_risk"]).size + 1)
    ok = np.asarray(d["reached"]).astype(bool)
    axes[0].bar(k, np.asarray(d["avg_risk"]), color=np.where(ok, "tab:blue", "tab:red"))
    axes[0].set_ylabel("average risk")
    axes[1].bar(k, np.asarray(d["flight_time"]), color=np.where(ok, "tab:orange", "tab:red"))
    axes[1].set_ylabel("flight time [s]")
    axes[1].set_xlabel("scenario (red: goal not reached)")
    return fig, axes


def fig_4_20(result: Any = None, ax: Any = None):
    """Fig. 4.20: the three UAVs of Example 2 with dynamic boundaries (4.12)."""
    r = _result(result, "ex-4.12")
    d = r.data
    view = type("V", (), {})()
    view.data = {"centres": d["centres"], "ranges": d["ranges"], "positions": d["mv_positions"],
                 "active": d["mv_active"], "goal": d["goal"]}
    return _rhc_map(view, ax, boxes_scale=None, title="dynamic boundaries, three UAVs")


def fig_4_20_cost_to_go(result: Any = None, ax: Any = None):
    """The three UAVs of fig. 4.20 with the visibility-graph cost-to-go (beyond the thesis)."""
    r = _result(result, "ex-4.12")
    d = r.data
    if "mv_ctg_positions" not in d:
        return _missing(ax, "mv_ctg_positions", (6.2, 5.6))
    view = type("V", (), {})()
    view.data = {"centres": d["centres"], "ranges": d["ranges"], "positions": d["mv_ctg_positions"],
                 "active": d["mv_ctg_active"], "goal": d["goal"]}
    return _rhc_map(view, ax, boxes_scale=None, title="dynamic boundaries with a visibility-graph cost-to-go")


def fig_4_21(result: Any = None, ax: Any = None):
    """Fig. 4.21: distances between the UAVs (dynamic boundaries)."""
    return fig_4_distances(_result(result, "ex-4.12"), ax, target="ex-4.12", prefix="mv_")
