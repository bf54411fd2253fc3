"""Risk and exposure maps of a scenario."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..exposure import radar_cost
from ..risk import DEFAULT_MODEL, RiskModel, overall_risk
from ..scenario import Area, Scenario
from ._common import draw_mission, draw_threats, fig_ax, label_contours

__all__ = ["risk_map", "exposure_map", "grid"]


def grid(area: Area, resolution: int = 200) -> tuple[np.ndarray, np.ndarray]:
    """Cell-centre meshgrid ``(X, Y)`` over the area [km], ``resolution`` cells along the longer side."""
    if resolution < 2:
        from ..errors import ScenarioError

        raise ScenarioError(f"must be >= 2, got {resolution}", "resolution")
    n = resolution
    nx = max(2, int(round(n * area.width / max(area.width, area.height))))
    ny = max(2, int(round(n * area.height / max(area.width, area.height))))
    x = np.linspace(area.xmin, area.xmax, nx)
    y = np.linspace(area.ymin, area.ymax, ny)
    return np.meshgrid(x, y)


#: Cells x threats evaluated at once by :func:`risk_map` (bounds its memory at any resolution).
_BLOCK_CELLS = 2_000_000


def risk_map(scenario: Scenario, ax: Any = None, *, t: float = 0.0, altitude: float | None = None,
             resolution: int = 200, model: RiskModel = DEFAULT_MODEL, levels: Any = (0.1, 0.3, 0.5, 0.7, 0.9)):
    """Overall risk (eq. 5.2.7) over the area at one altitude, with threat circles and mission.

    Parameters
    ----------
    scenario : Scenario
    ax : matplotlib Axes, optional
    t : float
        Time [s] for time-varying threats.
    altitude : float, optional
        Flight altitude [km]; default: the first vehicle's start altitude (2 km without vehicles).
    resolution : int
        Grid cells along the longer side.

    Returns
    -------
    (fig, ax)
    """
    fig, ax = fig_ax(ax)
    if altitude is None:
        altitude = scenario.vehicles[0].start[2] if scenario.vehicles else 2.0
    X, Y = grid(scenario.area, resolution)
    XY = np.stack([X, Y], axis=-1)
    # in blocks of rows: the risk model holds a few arrays of (cells x threats) at a time
    rows = max(1, _BLOCK_CELLS // max(1, X.shape[1] * max(1, len(scenario.threats))))
    P = np.concatenate([overall_risk(XY[i:i + rows], scenario, t=t, model=model, altitude=altitude)
                        for i in range(0, X.shape[0], rows)], axis=0)
    mesh = ax.pcolormesh(X, Y, P, shading="auto", cmap="magma_r", vmin=0.0, vmax=1.0)
    if levels is not None and np.ptp(P) > 0:
        cs = ax.contour(X, Y, P, levels=list(levels), colors="k", linewidths=0.5)
        label_contours(ax, cs, fmt="%.1f")
    fig.colorbar(mesh, ax=ax, label="overall risk $p^I$ (eq. 5.2.7)")
    draw_threats(ax, scenario.threats, t=t, color="tab:blue")
    draw_mission(ax, scenario)
    ax.set_xlim(scenario.area.xmin, scenario.area.xmax)
    ax.set_ylim(scenario.area.ymin, scenario.area.ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    ax.set_title(f"risk at z = {altitude:g} km" + (f", t = {t:g} s" if t else ""))
    return fig, ax


def exposure_map(scenario: Scenario, ax: Any = None, *, resolution: int = 200, floor: float = 1e-8):
    """log10 of the radar-equation cost rate ``sum s_k / d_k^4`` (3.3) over the area.

    Returns
    -------
    (fig, ax)
    """
    fig, ax = fig_ax(ax)
    X, Y = grid(scenario.area, resolution)
    C = radar_cost(np.stack([X, Y], axis=-1), [th.position[:2] for th in scenario.threats],
                   [th.strength for th in scenario.threats]) if scenario.threats else np.zeros_like(X)
    L = np.log10(np.maximum(C, floor))
    mesh = ax.pcolormesh(X, Y, L, shading="auto", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label=r"$\log_{10}\sum_k s_k/d_k^4$ [km$^{-4}$]")
    draw_threats(ax, scenario.threats, color="white", lw=0.6)
    draw_mission(ax, scenario)
    ax.set_xlim(scenario.area.xmin, scenario.area.xmax)
    ax.set_ylim(scenario.area.ymin, scenario.area.ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("x [km]")
    ax.set_ylabel("y [km]")
    return fig, ax
