"""Figures of thesis chapter 5 (risk model, probabilistic local minimisation).

Every figure takes the curves, paths [km] and risk grids it draws; the registry targets of
:mod:`uavtraj.reproduce.ch5_risk` and :mod:`uavtraj.reproduce.ch5_probabilistic` adapt
their results to these arguments.

>>> import numpy as np
>>> x = np.linspace(0.0, 10.0, 11)
>>> fig, ax = fig_5_1(x, [0.5, 1.0], np.vstack([x / 10, x / 20]))
>>> len(ax.lines), [t.get_text() for t in ax.get_legend().get_texts()]
(3, ['s = 0.5', 's = 1'])
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from ._common import draw_threats, fig_ax, label_contours

__all__ = ["fig_5_1", "fig_5_2", "fig_5_3", "fig_5_6", "fig_5_7", "fig_5_8", "fig_5_9", "fig_5_10", "fig_5_11",
           "fig_5_12", "fig_5_13", "fig_5_14", "fig_5_15", "fig_5_20", "fig_5_21", "fig_5_22", "fig_5_23", "fig_5_24",
           "fig_5_25", "fig_5_26", "fig_5_27", "fig_5_28", "fig_5_29", "fig_5_30", "STRATEGY_STYLE"]


def fig_5_1(x: Any, s: Sequence[float], y: Any, ax: Any = None):
    """Fig. 5.1: softStep(x, 5, s) (eq. 5.2.3) for each softness ``s``.

    Parameters
    ----------
    x : array (n,)
    s : sequence of k floats
        The softness of each curve.
    y : array (k, n)
        softStep(x, 5, s) of each curve.

    Returns
    -------
    (fig, ax)
    """
    fig, ax = fig_ax(ax, figsize=(5.5, 3.6))
    x = np.asarray(x)
    for sk, yk in zip(np.asarray(s), np.asarray(y)):
        ax.plot(x, yk, label=f"s = {sk:g}")
    ax.axvline(5.0, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("x")
    ax.set_ylabel("softStep(x, 5, s)")
    ax.set_ylim(-0.02, 1.02)
    ax.legend()
    return fig, ax


def fig_5_2(ground: Any, height: Any, P: Any, ax: Any = None):
    """Fig. 5.2: contours of the hit probability (eq. 5.2.2) of a long-range SAM in its vertical plane.

    Parameters
    ----------
    ground : array (n,)
        Ground range from the radar [km].
    height : array (m,)
        Height above the radar [km].
    P : array (m, n)
        Hit probability on that grid.
    """
    fig, ax = fig_ax(ax, figsize=(6.5, 3.6))
    cs = ax.contour(np.asarray(ground), np.asarray(height), np.asarray(P),
                    levels=[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9], cmap="viridis")
    label_contours(ax, cs, fmt="%.1f")
    ax.set_xlabel("ground range from the radar [km]")
    ax.set_ylabel("height above the radar [km]")
    return fig, ax


def fig_5_3(h: Any, s: Sequence[float], p: Any, ax: Any = None):
    """Fig. 5.3: crash probability (eq. 5.2.5) for h_tree = 20 and each softness ``s``.

    Parameters
    ----------
    h : array (n,)
        Height (the figure's own unit).
    s : sequence of k floats
    p : array (k, n)
        Crash probability of each curve.
    """
    fig, ax = fig_ax(ax, figsize=(5.5, 3.6))
    h = np.asarray(h)
    for sk, pk in zip(np.asarray(s), np.asarray(p)):
        ax.plot(h, pk, label=f"s = {sk:g}")
    ax.axvline(20.0, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("height h")
    ax.set_ylabel(r"$p_{cr}(h)$")
    ax.legend()
    return fig, ax


# -- 5.3-5.7: probabilistic local minimisation ----------------------------------------------------------
_LEVELS = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9)
#: Line style and colour of each strategy of 5.7.
STRATEGY_STYLE = {"PA": ("-", "tab:blue"), "HCCM": ("--", "tab:green"), "HCIM": ("-.", "tab:red")}


def _risk_background(ax: Any, risk: tuple[Any, Any, Any]) -> None:
    X, Y, P = (np.asarray(a) for a in risk)
    ax.contourf(X, Y, P, levels=[0.0, *_LEVELS, 1.0], cmap="Greys", alpha=0.55)
    if np.ptp(P) > 0:
        ax.contour(X, Y, P, levels=list(_LEVELS), colors="0.35", linewidths=0.4)
    ax.set_xlim(float(X.min()), float(X.max()))
    ax.set_ylim(float(Y.min()), float(Y.max()))
    ax.set_aspect("equal")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")


_RISK_DOC = """risk : tuple (X, Y, P)
        Meshgrid [km] and overall risk (eq. 5.2.7) on it, drawn as grey contours."""


def fig_5_6(paths: Sequence[Any], alphas: Sequence[float], risk: tuple[Any, Any, Any], ax: Any = None):
    """Fig. 5.6: paths for several thresholds alpha over the risk contours at 10 km.

    Parameters
    ----------
    paths : sequence of arrays (n, 2+)
        Waypoints of each path [km], from the start (dot) to the goal (star).
    alphas : sequence of float
        The threshold of each path.
    risk : tuple (X, Y, P)
        Meshgrid [km] and overall risk (eq. 5.2.7) on it, drawn as grey contours.
    """
    fig, ax = fig_ax(ax, figsize=(6.2, 5.6))
    _risk_background(ax, risk)
    for w, a in zip(paths, alphas):
        w = np.asarray(w)
        ax.plot(w[:, 0], w[:, 1], lw=1.6, label=f"alpha = {a:g}")
    w0 = np.asarray(paths[0])
    ax.plot(*w0[0, :2], "ko", ms=5)
    ax.plot(*w0[-1, :2], "k*", ms=9)
    ax.legend(loc="lower right", fontsize=8)
    return fig, ax


def _sweep_plot(alpha: Any, y: Any, ax: Any, label: str):
    fig, ax = fig_ax(ax, figsize=(5.5, 3.6))
    ax.plot(np.asarray(alpha), np.asarray(y), "o-")
    ax.set_xlabel(r"risk threshold $\alpha$")
    ax.set_ylabel(label)
    ax.grid(True, lw=0.3)
    return fig, ax


def fig_5_7(alpha: Any, distance: Any, ax: Any = None):
    """Fig. 5.7: distance covered [km] against the risk threshold alpha."""
    return _sweep_plot(alpha, distance, ax, "distance covered [km]")


def fig_5_8(alpha: Any, average_risk: Any, ax: Any = None):
    """Fig. 5.8: average risk (a fraction, drawn in %) against the risk threshold alpha."""
    return _sweep_plot(alpha, 100.0 * np.asarray(average_risk), ax, "average risk [%]")


def _order_plot(path: Any, start: Any, targets: Any, order: Sequence[int], risk: tuple[Any, Any, Any], ax: Any):
    fig, ax = fig_ax(ax, figsize=(6.0, 5.4))
    _risk_background(ax, risk)
    w = np.asarray(path)
    ax.plot(w[:, 0], w[:, 1], color="tab:blue", lw=1.6)
    ax.plot(*np.asarray(start)[:2], "ko", ms=5)
    for k, p in enumerate(np.asarray(targets)):
        ax.plot(p[0], p[1], "D", color="tab:purple", ms=5)
        ax.annotate(str(k + 1), (p[0], p[1]), xytext=(4, 4), textcoords="offset points", fontsize=9)
    ax.set_title("order " + " ".join(str(int(k)) for k in np.asarray(order)), fontsize=9)
    return fig, ax


_ORDER_DOC = """Minimum-risk path for visit order {o} (Table 5.2).

    Parameters
    ----------
    path : array (n, 2+)
        Waypoints [km].
    start : array (2+,)
        Start [km] (dot).
    targets : array (4, 2+)
        The four targets [km] in their numbering (diamonds, numbered).
    order : sequence of int
        The visit order (the title).
    {risk}

    Returns
    -------
    (fig, ax)
    """


def fig_5_9(path: Any, start: Any, targets: Any, order: Sequence[int], risk: tuple[Any, Any, Any], ax: Any = None):
    return _order_plot(path, start, targets, order, risk, ax)


def fig_5_10(path: Any, start: Any, targets: Any, order: Sequence[int], risk: tuple[Any, Any, Any], ax: Any = None):
    return _order_plot(path, start, targets, order, risk, ax)


def fig_5_11(path: Any, start: Any, targets: Any, order: Sequence[int], risk: tuple[Any, Any, Any], ax: Any = None):
    return _order_plot(path, start, targets, order, risk, ax)


def fig_5_12(path: Any, start: Any, targets: Any, order: Sequence[int], risk: tuple[Any, Any, Any], ax: Any = None):
    return _order_plot(path, start, targets, order, risk, ax)


def fig_5_13(path: Any, start: Any, targets: Any, order: Sequence[int], risk: tuple[Any, Any, Any], ax: Any = None):
    return _order_plot(path, start, targets, order, risk, ax)


def _three_d_plot(path: Any, path_2d: Any, centres: Any, ranges: Any, targets: Any, ax: Any):
    fig, ax = fig_ax(ax, figsize=(7.0, 5.4), projection="3d")
    w = np.asarray(path)
    ax.plot(w[:, 0], w[:, 1], w[:, 2], color="tab:blue", lw=1.4, label="3D path")
    f = np.asarray(path_2d)
    ax.plot(f[:, 0], f[:, 1], f[:, 2], color="0.5", lw=0.8, ls="--", label="2D path (10 km)")
    draw_threats(ax, centres, ranges, marker=None, lw=0.5, ls="-")
    tg = np.asarray(targets)
    ax.scatter(tg[:, 0], tg[:, 1], tg[:, 2], marker="D", color="tab:purple")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.set_zlabel("z [km]")
    ax.legend(fontsize=8)
    return fig, ax


_THREE_D_DOC = """Fig. {n}: 3D path of order 5 {what}.  Returns ``(fig, ax)`` (3D axes).

    Parameters
    ----------
    path : array (n, 3)
        Waypoints of the 3D search [km].
    path_2d : array (m, 3)
        Waypoints of the 2D search at cruise altitude [km] (dashed).
    centres : array (k, 2)
        Radar positions [km]; ``ranges`` (k,) their ranges [km] (circles on the ground).
    targets : array (4, 3)
        The targets [km].
    """


def fig_5_14(path: Any, path_2d: Any, centres: Any, ranges: Any, targets: Any, ax: Any = None):
    return _three_d_plot(path, path_2d, centres, ranges, targets, ax)


def fig_5_15(path: Any, path_2d: Any, centres: Any, ranges: Any, targets: Any, ax: Any = None):
    return _three_d_plot(path, path_2d, centres, ranges, targets, ax)


def fig_5_20(times: Mapping[str, Any], risk: Mapping[str, Any], ax: Any = None):
    """Fig. 5.20: threat exposure (overall risk, eq. 5.2.7) against time for PA, HCCM and HCIM.

    Parameters
    ----------
    times : mapping
        Strategy name -> times of its waypoints [min].
    risk : mapping
        Strategy name -> overall risk at those waypoints.
    """
    fig, ax = fig_ax(ax, figsize=(6.5, 3.6))
    for s, (ls, c) in STRATEGY_STYLE.items():
        if s in times:
            ax.plot(np.asarray(times[s]), np.asarray(risk[s]), ls, color=c, lw=1.2, label=s)
    ax.set_xlabel("time [min]")
    ax.set_ylabel("threat exposure level $p^I$")
    ax.legend()
    return fig, ax


def _snapshot_plot(paths: Mapping[str, Any], centres: Any, ranges: Any, targets: Any, minute: int,
                   risk: tuple[Any, Any, Any], ax: Any):
    fig, ax = fig_ax(ax, figsize=(5.6, 4.6))
    _risk_background(ax, risk)
    draw_threats(ax, centres, ranges, lw=0.8, ls=":")
    for s, (ls, c) in STRATEGY_STYLE.items():
        if s not in paths:
            continue
        w = np.asarray(paths[s])
        ax.plot(w[:, 0], w[:, 1], ls, color=c, lw=1.3, label=s)
        ax.plot(w[-1, 0], w[-1, 1], "o", color=c, ms=4)
    tg = np.asarray(targets)
    ax.plot(tg[1:, 0], tg[1:, 1], "D", color="tab:purple", ms=5)
    ax.plot(tg[0, 0], tg[0, 1], "ks", ms=5)
    ax.set_title(f"t = {int(minute)} min", fontsize=9)
    ax.legend(loc="lower right", fontsize=8)
    return fig, ax


_SNAPSHOT_DOC = """Fig. {n}: the trajectories of PA, HCCM and HCIM at {m} min.  Returns ``(fig, ax)``.

    Parameters
    ----------
    paths : mapping
        Strategy name -> waypoints flown until then [km] (a dot at the last one).
    centres : array (k, 2)
        Threat positions at that time [km]; ``ranges`` (k,) their ranges [km].
    targets : array (n, 2+)
        Start (square), targets and goal (diamonds) [km].
    minute : int
        The time [min] (the title).
    {risk}
    """


def _snapshot_figure(n: int, minute: int):
    def fig(paths: Mapping[str, Any], centres: Any, ranges: Any, targets: Any, minute: int,
            risk: tuple[Any, Any, Any], ax: Any = None):
        return _snapshot_plot(paths, centres, ranges, targets, minute, risk, ax)

    fig.__name__ = fig.__qualname__ = f"fig_5_{n}"
    fig.__module__ = __name__
    fig.__doc__ = _SNAPSHOT_DOC.format(n=f"5.{n}", m=minute, risk=_RISK_DOC)
    return fig


#: Snapshot times [min] of figs. 5.21-5.30.
_SNAPSHOT_MINUTES = (6, 50, 60, 80, 90, 100, 110, 120, 130, 158)
(fig_5_21, fig_5_22, fig_5_23, fig_5_24, fig_5_25, fig_5_26, fig_5_27, fig_5_28, fig_5_29,
 fig_5_30) = (_snapshot_figure(21 + k, m) for k, m in enumerate(_SNAPSHOT_MINUTES))

for _k, _f in enumerate((fig_5_9, fig_5_10, fig_5_11, fig_5_12, fig_5_13)):
    _f.__doc__ = f"Fig. 5.{9 + _k}: " + _ORDER_DOC.format(o=_k + 1, risk=_RISK_DOC)
fig_5_14.__doc__ = _THREE_D_DOC.format(n="5.14", what="without a height cost")
fig_5_15.__doc__ = _THREE_D_DOC.format(n="5.15", what="with a height cost")
