"""Figure functions of data: ``f(..., ax=None) -> (fig, ax)``; no ``plt.show()``, no rcParams.

Thesis figures live in one module per chapter (``uavtraj.plotting.ch4.fig_4_9``) and take
the library's results as arrays, paths [km] and scenarios, in the style of
``nyquist_plot(data, ax=None)``; they never compute a registry target.  A target of
:mod:`uavtraj.reproduce` turns its result into these arguments (``result.figure("fig_4_9")``).
The scenario maps are in :mod:`uavtraj.plotting.maps`, a plan on longitude/latitude axes in
:mod:`uavtraj.plotting.geo`, the shared drawers in ``_common``.
"""

from . import ch3, ch4, ch5, ch6, ch7, geo, maps, study
from ._common import draw_boxes, draw_mission, draw_threats, fig_ax, label_contours, placeholder, tidy_legends
from .geo import geo_plan_map
from .maps import exposure_map, grid, risk_map

__all__ = ["ch3", "ch4", "ch5", "ch6", "ch7", "geo", "maps", "study", "draw_boxes", "draw_mission", "draw_threats",
           "exposure_map", "fig_ax", "geo_plan_map", "grid", "label_contours", "placeholder", "risk_map", "tidy_legends"]
