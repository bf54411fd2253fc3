"""Figures of thesis chapter 3 (optimal control) and of the certificates that go with them.

Each ``fig_3_N(..., ax=None) -> (fig, ax)`` redraws thesis figure 3.N from paths [km] and
costs (thesis normalisation); the registry targets of :mod:`uavtraj.reproduce.ch3_ocp`
adapt their results to these arguments.  The extra functions draw the book's
certificates: mesh refinement, the forward integration of the heading law, cost against
the allowed detour, the multi-start classes and terrain following.

>>> import numpy as np
>>> arc = np.column_stack([np.cos(np.linspace(0, 0.7, 20)), np.sin(np.linspace(0, 0.7, 20))])
>>> fig, ax = fig_3_3(arc, arc)
>>> np.array_equal(ax.lines[0].get_xydata(), arc), ax.get_xlabel()
(True, 'x [km]')
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from ._common import fig_ax

__all__ = ["fig_3_3", "fig_3_4", "fig_3_5", "fig_3_10", "fig_3_11", "fig_3_12", "fig_3_13", "fig_3_14",
           "fig_3_15", "fig_3_16", "fig_3_17", "fig_3_18", "fig_3_19", "fig_3_20", "fig_3_21",
           "single_radar_cost", "mesh_refinement", "forward_deviation", "detour", "multistart_paths",
           "terrain_following"]


# -- single radar -------------------------------------------------------------------------------------------
def _single(closed: Any, shooting: Any, ax: Any, title: str):
    fig, ax = fig_ax(ax, figsize=(5.0, 4.6))
    closed = np.asarray(closed)
    shot = np.asarray(shooting)
    ax.plot(closed[:, 0], closed[:, 1], "-", color="tab:blue", lw=2, label="closed form (3.6.76)")
    k = max(1, len(shot) // 25)
    ax.plot(shot[::k, 0], shot[::k, 1], "o", color="tab:orange", ms=4, mfc="none", label="indirect shooting")
    ax.plot([0.0], [0.0], "^", color="tab:red", ms=9, label="radar")
    for p, lab in ((closed[0], "A"), (closed[-1], "B")):
        ax.plot([0, p[0]], [0, p[1]], ":", color="0.6", lw=0.8)
        ax.annotate(lab, p, xytext=(4, 4), textcoords="offset points")
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8, loc="best")
    return fig, ax


def fig_3_3(closed: Any, shooting: Any, ax: Any = None):
    """Fig. 3.3: the least-exposure path past one radar at the origin (R0 = 1, Rf = 1.5, theta_f = 40 deg).

    Parameters
    ----------
    closed : array (n, 2)
        The closed-form extremal (eq. 3.6.76) [km], from A to B.
    shooting : array (m, 2)
        The path of indirect shooting on the heading law (eq. 3.5.59) [km] (every
        ``m // 25``-th point is marked).
    ax : matplotlib Axes, optional

    Returns
    -------
    (fig, ax)
    """
    return _single(closed, shooting, ax, r"$R_0=1,\ R_f=1.5,\ \theta_f=40^\circ$")


def fig_3_4(closed: Any, shooting: Any, ax: Any = None):
    """Fig. 3.4: R0 = Rf = 1, theta_f = 45 deg (symmetric, Theorem 2); arguments as :func:`fig_3_3`."""
    return _single(closed, shooting, ax, r"$R_0=R_f=1,\ \theta_f=45^\circ$")


def fig_3_5(closed: Any, shooting: Any, ax: Any = None):
    """Fig. 3.5: theta_f = 0, the radial segment; arguments as :func:`fig_3_3`."""
    fig, ax = _single(closed, shooting, ax, r"$\theta_f = 0$: $R_0=1,\ R_f=2$")
    ax.set_ylim(-0.6, 0.6)
    return fig, ax


def single_radar_cost(theta_f: Any, cost: Any, limit: float, ax: Any = None):
    """J*(theta_f) of the closed form (eq. 3.6.81) with its limit (eq. 3.6.83) at 60 deg.

    Parameters
    ----------
    theta_f : array
        End angles [rad].
    cost : array
        Optimal cost at each end angle (unit speed and strength).
    limit : float
        The limit of the cost as theta_f -> 60 deg (eq. 3.6.83).
    """
    fig, ax = fig_ax(ax, figsize=(5.0, 3.4))
    ax.plot(np.degrees(np.asarray(theta_f)), np.asarray(cost), color="tab:blue", label=r"$J^*(\theta_f)$ (3.6.81)")
    ax.axhline(float(limit), color="tab:red", ls="--", lw=1, label="limit (3.6.83)")
    ax.axvline(60.0, color="0.5", ls=":", lw=1)
    ax.set_xlabel(r"$\theta_f$ [deg]")
    ax.set_ylabel(r"$J^*$ (unit speed and strength)")
    ax.legend(fontsize=8)
    return fig, ax


# -- two radars ---------------------------------------------------------------------------------------------
def _paths(values: Any, paths: Sequence[Any], radars: Sequence[Any], comparisons: Sequence[Any], param: str,
           ax: Any, title: str, *, zoom: float | None = 1.0):
    import matplotlib as mpl

    fig, ax = fig_ax(ax, figsize=(6.4, 4.8))
    vals = np.asarray(values)
    cmap = mpl.colormaps["viridis"]
    norm = mpl.colors.Normalize(vals.min(), vals.max())
    for i, v in enumerate(vals):
        c = cmap(norm(v))
        P = np.asarray(paths[i])
        ax.plot(P[:, 0], P[:, 1], "-", color=c, lw=1.4)
        rad = np.asarray(radars[i])
        ax.plot(rad[:, 0], rad[:, 1], "^", color=c, ms=6, mec="k", mew=0.4)
        if i in (0, len(vals) - 1):
            C = np.asarray(comparisons[i])
            ax.plot(C[:, 0], C[:, 1], "--", color=c, lw=0.9)
    sm = mpl.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, label=param)
    ax.set_aspect("equal", adjustable="box")
    if zoom is not None:
        P0 = np.asarray(paths[0])
        ax.set_xlim(-5.0, 25.0)
        span = max(12.0, float(np.max(np.abs(P0[:, 1]))) + 3.0) * zoom
        ax.set_ylim(-span, span)
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.set_title(title + " (dashed: comparison path, first and last value)", fontsize=8)
    return fig, ax


_PATHS_DOC = """

    Parameters
    ----------
    values : array (k,)
        The varied parameter ({p}) of each path [km] (the colour scale).
    paths : sequence of k arrays (n, 2)
        The optimal path for each value [km].
    radars : sequence of k arrays (2, 2)
        The two radars for each value [km].
    comparisons : sequence of k arrays (m, 2)
        The comparison path for each value [km] (the first and the last are drawn dashed).
    param : str
        Name of the parameter (the colour-bar label).
    ax : matplotlib Axes, optional

    Returns
    -------
    (fig, ax)
    """


def _costs(x: Any, J_opt: Any, J_comp: Any, J_line: Any, printed: Mapping[str, Any] | None, param: str, ax: Any,
           title: str, *, log: bool = False):
    fig, ax = fig_ax(ax, figsize=(6.0, 4.0))
    x = np.asarray(x)
    ax.plot(x, np.asarray(J_opt), "o-", color="tab:blue", label="optimal (ours, exact)")
    ax.plot(x, np.asarray(J_comp), "s-", color="tab:green", label="comparison path")
    ax.plot(x, np.asarray(J_line), "d-", color="tab:red", label="straight line")
    if printed is not None:
        ax.plot(x, np.asarray(printed["J_dis"]), "x", color="tab:blue", ms=8, label=r"thesis $J^*_{dis}$")
        ax.plot(x, np.asarray(printed["J_grad"]), "+", color="tab:purple", ms=8,
                label=r"thesis $J^*_{grad}$ ($= J^*_{dis}/2$)")
        ax.plot(x, np.asarray(printed["J_comp"]), "x", color="tab:green", ms=6, label="thesis comparison")
        ax.plot(x, np.asarray(printed["J_line"]), "x", color="tab:red", ms=6, label="thesis line")
    if log:
        ax.set_yscale("log")
    ax.set_xlabel(f"{param} [km]")
    ax.set_ylabel("cost (thesis normalisation)")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8)
    return fig, ax


_COSTS_DOC = """

    Parameters
    ----------
    x : array (k,)
        The varied parameter ({p}) [km].
    J_opt, J_comp, J_line : array (k,)
        Cost of our optimal path, of the comparison path and of the straight line (thesis
        normalisation: twice the exposure at unit speed and strength).
    printed : mapping, optional
        The printed columns ``J_dis``, ``J_grad``, ``J_comp``, ``J_line`` (arrays (k,)), drawn
        as crosses.
    param : str
        Name of the parameter (the x label).
    ax : matplotlib Axes, optional

    Returns
    -------
    (fig, ax)
    """


def fig_3_10(values: Any, paths: Any, radars: Any, comparisons: Any, *, param: str = "P", ax: Any = None):
    return _paths(values, paths, radars, comparisons, param, ax, "equal powers, scenario 1")


def fig_3_11(values: Any, paths: Any, radars: Any, comparisons: Any, *, param: str = "P", ax: Any = None):
    return _paths(values, paths, radars, comparisons, param, ax, r"$\alpha_1/\alpha_2 = 2$, scenario 1")


def fig_3_12(x: Any, J_opt: Any, J_comp: Any, J_line: Any, *, printed: Mapping[str, Any] | None = None,
             param: str = "P", ax: Any = None):
    return _costs(x, J_opt, J_comp, J_line, printed, param, ax, "equal powers, scenario 1")


def fig_3_13(x: Any, J_opt: Any, J_comp: Any, J_line: Any, *, printed: Mapping[str, Any] | None = None,
             param: str = "P", ax: Any = None):
    return _costs(x, J_opt, J_comp, J_line, printed, param, ax, r"$\alpha_1/\alpha_2 = 2$, scenario 1")


def fig_3_14(values: Any, paths: Any, radars: Any, comparisons: Any, *, param: str = "Q", ax: Any = None):
    return _paths(values, paths, radars, comparisons, param, ax, "equal powers, scenario 2", zoom=2.5)


def fig_3_15(values: Any, paths: Any, radars: Any, comparisons: Any, *, param: str = "Q", ax: Any = None):
    return _paths(values, paths, radars, comparisons, param, ax, r"$\alpha_1/\alpha_2 = 2$, scenario 2", zoom=2.5)


def fig_3_16(x: Any, J_opt: Any, J_comp: Any, J_line: Any, *, printed: Mapping[str, Any] | None = None,
             param: str = "Q", ax: Any = None):
    return _costs(x, J_opt, J_comp, J_line, printed, param, ax, "equal powers, scenario 2", log=True)


def fig_3_17(x: Any, J_opt: Any, J_comp: Any, J_line: Any, *, printed: Mapping[str, Any] | None = None,
             param: str = "Q", ax: Any = None):
    return _costs(x, J_opt, J_comp, J_line, printed, param, ax, r"$\alpha_1/\alpha_2 = 2$, scenario 2", log=True)


def fig_3_18(values: Any, paths: Any, radars: Any, comparisons: Any, *, param: str = "R", ax: Any = None):
    return _paths(values, paths, radars, comparisons, param, ax, "equal powers, scenario 3")


def fig_3_19(values: Any, paths: Any, radars: Any, comparisons: Any, *, param: str = "R", ax: Any = None):
    return _paths(values, paths, radars, comparisons, param, ax, r"$\alpha_1/\alpha_2 = 2$, scenario 3")


def fig_3_20(x: Any, J_opt: Any, J_comp: Any, J_line: Any, *, printed: Mapping[str, Any] | None = None,
             param: str = "R", ax: Any = None):
    return _costs(x, J_opt, J_comp, J_line, printed, param, ax, "equal powers, scenario 3")


def fig_3_21(x: Any, J_opt: Any, J_comp: Any, J_line: Any, *, printed: Mapping[str, Any] | None = None,
             param: str = "R", ax: Any = None):
    return _costs(x, J_opt, J_comp, J_line, printed, param, ax, r"$\alpha_1/\alpha_2 = 2$, scenario 3")


for _f, _what, _p in ((fig_3_10, "Fig. 3.10: optimal trajectories, equal powers, scenario 1", "P"),
                      (fig_3_11, "Fig. 3.11: optimal trajectories, unequal powers (2:1), scenario 1", "P"),
                      (fig_3_14, "Fig. 3.14: optimal trajectories, equal powers, scenario 2; far-out paths clipped",
                       "Q"),
                      (fig_3_15, "Fig. 3.15: optimal trajectories, unequal powers, scenario 2; far-out paths clipped",
                       "Q"),
                      (fig_3_18, "Fig. 3.18: optimal trajectories, equal powers, scenario 3", "R"),
                      (fig_3_19, "Fig. 3.19: optimal trajectories, unequal powers, scenario 3", "R")):
    _f.__doc__ = _what + "." + _PATHS_DOC.format(p=_p)
for _f, _what, _p in ((fig_3_12, "Fig. 3.12: costs against P, equal powers, with the printed table 3.2", "P"),
                      (fig_3_13, "Fig. 3.13: costs against P, unequal powers", "P"),
                      (fig_3_16, "Fig. 3.16: costs against Q, equal powers, with the printed table 3.3 (log scale)",
                       "Q"),
                      (fig_3_17, "Fig. 3.17: costs against Q, unequal powers (log scale)", "Q"),
                      (fig_3_20, "Fig. 3.20: costs against R, equal powers, with the printed table 3.4", "R"),
                      (fig_3_21, "Fig. 3.21: costs against R, unequal powers", "R")):
    _f.__doc__ = _what + "." + _COSTS_DOC.format(p=_p)


# -- certificates -------------------------------------------------------------------------------------------
def mesh_refinement(n: Any, J: Any, J_ref: float, path_difference: Any, law_residual: Any, ax: Any = None):
    """Convergence at P = 10: |J_n - J_bvp|, path distance to the BVP extremal and heading-law residual vs n.

    Parameters
    ----------
    n : array (k,)
        Segments of each mesh.
    J : array (k,)
        Direct cost on each mesh (thesis normalisation).
    J_ref : float
        Cost of the extremal of the boundary-value problem of the heading law (eq. 3.5.58).
    path_difference : array (k,)
        Largest distance of each direct path to that extremal [km].
    law_residual : array (k,)
        Relative residual of the heading law (eq. 3.5.59) along each direct path.
    """
    fig, ax = fig_ax(ax, figsize=(5.6, 4.0))
    n = np.asarray(n, dtype=float)
    jb = float(J_ref)
    res = np.asarray(law_residual)
    ax.loglog(n, np.abs(np.asarray(J) - jb) / jb, "o-", label=r"$|J_n - J_{bvp}| / J_{bvp}$")
    ax.loglog(n, np.asarray(path_difference), "s-", label="max distance to the BVP extremal [km]")
    ax.loglog(n, res, "d-", label="heading-law residual (relative)")
    ax.loglog(n, 0.5 * (n / n[0]) ** -2.0 * res[0] * 2, "k:", lw=1, label=r"slope $-2$")
    ax.set_xticks(n, [str(int(v)) for v in n])
    ax.minorticks_off()
    ax.set_xlabel("segments n")
    ax.legend(fontsize=8)
    return fig, ax


def forward_deviation(deviations: Mapping[int, Any], ax: Any = None, *, min_n: int = 50):
    """Distance between the direct path and the heading law integrated from its initial heading.

    Parameters
    ----------
    deviations : mapping
        Mesh size n -> distance [km] of the integrated path to the direct one, sampled
        evenly along the path; meshes with fewer than ``min_n`` segments are left out.
    """
    fig, ax = fig_ax(ax, figsize=(5.6, 4.0))
    for n, d in deviations.items():
        if int(n) < min_n:
            continue
        d = np.asarray(d, dtype=float)
        s = np.linspace(0.0, 1.0, len(d))
        ax.semilogy(s, np.where(d > 0, d, np.nan), label=f"n = {int(n)}")
    ax.set_xlabel("fraction of the path length")
    ax.set_ylabel("distance to the direct path [km]")
    ax.set_ylim(1e-8, 50)
    ax.legend(fontsize=8)
    return fig, ax


#: Colour and legend of each passing class of :func:`detour` (Q = 10).
_DETOUR_CLASSES = {"between": ("tab:blue", "between the radars, Q = 10"),
                   "around-right": ("tab:red", "around both, Q = 10"),
                   "crossed": ("tab:green", "crossed, Q = 10")}


def detour(sweeps: Mapping[str, tuple[Any, Any, Any, Any]], between_q65: tuple[Any, Any, Any], ax: Any = None):
    """Optimal cost under a length bound l <= L against L, per passing class (Q = 10 = P = 10, and Q = 6.5).

    Parameters
    ----------
    sweeps : mapping
        Passing class (``"between"``, ``"around-right"``, ``"crossed"``) -> ``(L, J, active,
        classes)``: the length bounds [km], the optimal cost under each, whether the bound is
        active, and the passing class the solution ended in (points that left their class are
        not drawn).
    between_q65 : tuple
        ``(L, J, active)`` of the between-the-radars class at Q = 6.5.
    """
    fig, ax = fig_ax(ax, figsize=(6.0, 4.0))
    for label, (c, text) in _DETOUR_CLASSES.items():
        if label not in sweeps:
            continue
        Lc, J, act, cls = sweeps[label]
        Lc, J = np.asarray(Lc), np.asarray(J)
        act = np.asarray(act, dtype=bool)
        same = np.array([k == label for k in cls], dtype=bool)  # stayed in its class
        ax.plot(Lc[same], J[same], "-", color=c, label=text)
        ax.plot(Lc[same & act], J[same & act], "o", color=c, ms=4)
        ax.plot(Lc[same & ~act], J[same & ~act], "o", color=c, ms=5, mfc="white")
    L, J, act = (np.asarray(v) for v in between_q65)
    act = act.astype(bool)
    ax.plot(L, J, "-", color="tab:purple", label="between the radars, Q = 6.5")
    ax.plot(L[act], J[act], "o", color="tab:purple", ms=4)
    ax.plot(L[~act], J[~act], "o", color="tab:purple", ms=5, mfc="white")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ticks = [v for v in (25, 40, 80, 160, 320, 640) if L.min() <= v <= L.max()]
    ax.set_xticks(ticks, [str(v) for v in ticks])
    ax.xaxis.set_minor_formatter("")
    ax.set_xlabel("length bound L [km]")
    ax.set_ylabel("optimal cost (thesis normalisation)")
    ax.set_title("filled: bound active; open: bound inactive (a minimiser)", fontsize=8)
    ax.legend(fontsize=8)
    return fig, ax


_MULTISTART_COLOURS = {"between": "tab:blue", "around-right": "tab:red", "around-left": "tab:orange",
                       "crossed": "tab:green"}


def multistart_paths(classes: Sequence[str], paths: Sequence[Any], costs: Sequence[float], lengths: Sequence[float],
                     minimisers: Sequence[bool], *, q1: float = 0.0, radars: Any = ((5.0, 5.0), (15.0, -5.0)),
                     ax: Any = None):
    """The local optimum (or where IPOPT stopped) of each passing class, for time weight ``q1``.

    Parameters
    ----------
    classes : sequence of str
        Passing class of each run (``"between"``, ``"around-right"``, ...).
    paths : sequence of arrays (n, 2)
        Path of each run [km].
    costs, lengths : sequence of float
        Cost (thesis normalisation) and length [km] of each path.
    minimisers : sequence of bool
        Whether each path is a minimiser of its class.
    q1 : float
        The time weight of the runs (the title).
    radars : array (2, 2)
        The radars [km] (default: those of Q = 10).
    """
    fig, ax = fig_ax(ax, figsize=(6.0, 4.6))
    for cls, P, J, ln, ok in zip(classes, paths, costs, lengths, minimisers):
        P = np.asarray(P)
        tag = "" if ok else " (no minimiser)"
        ax.plot(P[:, 0], P[:, 1], color=_MULTISTART_COLOURS.get(cls, "k"),
                label=f"{cls}: J = {J:.4f}, l = {ln:.0f} km{tag}")
    rad = np.asarray(radars, dtype=float)
    ax.plot(rad[:, 0], rad[:, 1], "^", color="k", ms=8)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlim(-30, 50)
    ax.set_ylim(-40, 40)
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.set_title(f"q1 = {q1:g}", fontsize=9)
    ax.legend(fontsize=8, loc="lower left")
    return fig, ax


def terrain_following(problem: Any, direct: Any, shooting: Any, ax: Any = None):
    """3D view of the terrain (plus clearance) with the direct and the shooting trajectory."""
    fig, ax = fig_ax(ax, figsize=(7.0, 5.0), projection="3d")
    P = np.asarray(direct.points)
    x = np.linspace(min(P[:, 0].min(), 0) - 2, P[:, 0].max() + 2, 80)
    y = np.linspace(P[:, 1].min() - 5, P[:, 1].max() + 5, 60)
    X, Y = np.meshgrid(x, y)
    Z = problem.terrain.height(X, Y)
    ax.plot_surface(X, Y, Z, cmap="terrain", alpha=0.6, linewidth=0, antialiased=True)
    ax.plot(P[:, 0], P[:, 1], direct.heights, color="tab:blue", lw=2, label=f"direct, J = {direct.cost:.4f}")
    S = np.asarray(shooting.points)
    k = max(1, len(S) // 40)
    ax.plot(S[::k, 0], S[::k, 1], shooting.heights[::k], "o", color="tab:orange", ms=3,
            label=f"shooting, J = {shooting.cost:.4f}")
    line = np.linspace(P[0], P[-1], 100)
    ax.plot(line[:, 0], line[:, 1], problem.terrain.height(line[:, 0], line[:, 1]) + problem.clearance, "--",
            color="0.3", lw=1, label="straight ground track")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.set_zlabel("h [km]")
    ax.legend(fontsize=8)
    return fig, ax
