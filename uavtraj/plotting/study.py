"""Figures of the five-planner comparison (thesis 6.6, figs. 6.11-6.22).

Every figure takes the scenario, paths [km] and per-scenario measurements it draws; the
registry targets of :mod:`uavtraj.reproduce.ch6_study` adapt their results to these
arguments.  Methods are named ``M1`` ... ``M5`` (and the extra runs of :data:`LABELS`).

>>> import numpy as np
>>> fig, ax = fig_6_19({"M1": np.array([0.2, 0.9])}, {"M1": np.array([1, 0])})
>>> ax.lines[0].get_xydata().tolist(), ax.lines[-1].get_xydata().tolist()   # the strip, the failure crossed
([[0.75, 0.2], [1.25, 0.9]], [[1.25, 0.9]])
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from ._common import fig_ax

__all__ = ["table_6_2", *[f"fig_6_{i}" for i in range(11, 23)], "COLOURS", "LABELS", "strip_offsets"]

COLOURS = {"M1": "tab:blue", "M2": "tab:orange", "M3": "tab:green", "M4": "tab:red", "M5": "tab:purple",
           "M5-0.1": "tab:pink", "M3-PA": "tab:olive", "line": "0.5"}
LABELS = {"M1": "M1 tuned Voronoi", "M2": "M2 visibility", "M3": "M3 probabilistic", "M4": "M4 MILP",
          "M5": "M5 bouncing", "M5-0.1": "M5 bouncing (0.1)", "M3-PA": "M3 with point-mass limits",
          "line": "straight line"}


def _scenario(scenario: Any, method: str | None, path: Any, number: int | None, ax: Any):
    from .maps import risk_map

    fig, ax = fig_ax(ax, figsize=(6.2, 5.2))
    risk_map(scenario, ax=ax, resolution=140)
    if method is not None and path is not None:
        P = np.asarray(path)
        ax.plot(P[:, 0], P[:, 1], "-", color="tab:cyan", lw=1.6, label=LABELS[method])
        ax.legend(loc="upper left", fontsize=8)
    head = f"scenario {number}" if number is not None else scenario.name
    ax.set_title(head + (f": {LABELS[method]}" if method else ""))
    return fig, ax


def fig_6_11(scenario: Any, *, number: int | None = None, ax: Any = None):
    """Fig. 6.11: the representative scenario (risk map, threats, start and goal).

    Parameters
    ----------
    scenario : Scenario
    number : int, optional
        The scenario's number in the study (the title; default the scenario's name).

    Returns
    -------
    (fig, ax)
    """
    return _scenario(scenario, None, None, number, ax)


_PATH_DOC = """Fig. {n}: the {what} trajectory on the representative scenario.

    Parameters
    ----------
    scenario : Scenario
    path : array (n, 2+) or None
        The flown path [km] (None: the method was not run; the map alone).
    number : int, optional
        The scenario's number in the study (the title).

    Returns
    -------
    (fig, ax)
    """


def _path_figure(n: int, method: str, what: str):
    def fig(scenario: Any, path: Any, *, number: int | None = None, ax: Any = None):
        return _scenario(scenario, method, path, number, ax)

    fig.__name__ = fig.__qualname__ = f"fig_6_{n}"
    fig.__module__ = __name__
    fig.__doc__ = _PATH_DOC.format(n=f"6.{n}", what=what)
    return fig


fig_6_12 = _path_figure(12, "M4", "MILP (M4)")
fig_6_13 = _path_figure(13, "M2", "visibility (M2)")
fig_6_14 = _path_figure(14, "M3", "probabilistic (M3)")
fig_6_15 = _path_figure(15, "M1", "tuned Voronoi (M1)")
fig_6_16 = _path_figure(16, "M5", "bouncing (M5, threshold 0.08)")
fig_6_17 = _path_figure(17, "M5-0.1", "bouncing, threshold relaxed to 0.1,")


def strip_offsets(n: int, width: float = 0.5) -> np.ndarray:
    """Horizontal offsets of ``n`` points of a strip, evenly spread over ``width``, in scenario order."""
    return (np.arange(n) / (n - 1) - 0.5) * width if n > 1 else np.zeros(n)


def _per_scenario(values: Mapping[str, Any], success: Mapping[str, Any], ylabel: str, log: bool, ax: Any):
    fig, ax = fig_ax(ax, figsize=(7.0, 3.8))
    names = list(values)
    for i, m in enumerate(names):
        y = np.asarray(values[m], dtype=float)
        ok = np.asarray(success[m]) > 0
        x = i + 1 + strip_offsets(len(y))
        ax.plot(x, y, ".", color=COLOURS[m], ms=4, alpha=0.8, label=LABELS[m])
        good = y[ok & np.isfinite(y)]
        if good.size:
            ax.boxplot([good], positions=[i + 1], widths=0.6, showfliers=False, manage_ticks=False,
                       medianprops={"color": "k"}, boxprops={"color": COLOURS[m]},
                       whiskerprops={"color": COLOURS[m]}, capprops={"color": COLOURS[m]})
        if np.any(~ok):
            ax.plot(x[~ok], y[~ok], "x", color="k", ms=6, label="failed run" if i == 0 else None)
    ax.set_xticks(np.arange(1, len(names) + 1), [LABELS[m].replace(" ", "\n", 1) for m in names], fontsize=8)
    ax.set_xlim(0.4, len(names) + 0.6)
    if log:
        ax.set_yscale("log")
    ax.set_ylabel(ylabel)
    return fig, ax


_PER_SCENARIO_DOC = """Fig. {n}: {what}, per method: one point per scenario and a box of the successful runs{log}.

    The points of a method are spread across its strip in scenario order; the box spans the
    quartiles of the successful runs, its whiskers 1.5 interquartile ranges, the line the median.

    Parameters
    ----------
    values : mapping
        Method -> the quantity on each scenario (NaN where not measured), in the order drawn.
    success : mapping
        Method -> whether it reached the goal on each scenario (failures are crossed).

    Returns
    -------
    (fig, ax)
    """


def _per_scenario_figure(n: int, what: str, ylabel: str, log: bool):
    def fig(values: Mapping[str, Any], success: Mapping[str, Any], ax: Any = None):
        return _per_scenario(values, success, ylabel, log, ax)

    fig.__name__ = fig.__qualname__ = f"fig_6_{n}"
    fig.__module__ = __name__
    fig.__doc__ = _PER_SCENARIO_DOC.format(n=f"6.{n}", what=what, log=" (log scale)" if log else "")
    return fig


fig_6_18 = _per_scenario_figure(18, "maximum time to compute a waypoint [s]", "peak waypoint time [s]", True)
fig_6_19 = _per_scenario_figure(19, "peak risk along the flown path", "peak risk", False)
fig_6_20 = _per_scenario_figure(20, "time-averaged risk along the flown path", "average risk", False)
fig_6_21 = _per_scenario_figure(21, "total computation time [s]", "total computation time [s]", True)
fig_6_22 = _per_scenario_figure(22, "flight time [s]", "flight time [s]", False)


def table_6_2(methods: Sequence[str], success: Sequence[int], scenarios: Sequence[int],
              success_thesis: Sequence[int], scenarios_thesis: Sequence[int], ax: Any = None):
    """Table 6.2 as bars: the share of scenarios each method succeeds on, ours beside the thesis'.

    Both are drawn in percent, each out of its own number of scenarios, which the legend names.

    Parameters
    ----------
    methods : sequence of str
    success, scenarios : sequence of int
        Our successes of each method and the scenarios they are out of.
    success_thesis, scenarios_thesis : sequence of int
        The printed successes and the scenarios they are out of.

    Returns
    -------
    (fig, ax)
    """
    fig, ax = fig_ax(ax, figsize=(5.5, 3.2))
    x = np.arange(len(methods))
    ours = 100.0 * np.asarray(success, dtype=float) / np.asarray(scenarios, dtype=float)
    printed = 100.0 * np.asarray(success_thesis, dtype=float) / np.asarray(scenarios_thesis, dtype=float)
    n, n_t = sorted(set(int(k) for k in scenarios)), sorted(set(int(k) for k in scenarios_thesis))
    ax.bar(x - 0.2, ours, 0.4, label=f"ours (of {'/'.join(map(str, n))} scenarios)", color="tab:blue")
    ax.bar(x + 0.2, printed, 0.4, label=f"thesis (of {'/'.join(map(str, n_t))})", color="0.6")
    ax.set_xticks(x, list(methods))
    ax.set_ylabel("success [%]")
    ax.set_ylim(0, 118)
    ax.legend(fontsize=8, loc="upper center", ncol=2, frameon=False)
    return fig, ax
