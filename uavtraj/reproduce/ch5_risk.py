"""Chapter 5.2: the risk functions of figures 5.1-5.3.

The thesis prints these figures with their parameters but no numbers; the rows give
characteristic values that follow from eqs. 5.2.3, 5.2.2 and 5.2.5 in closed form, and
the figures redraw the curves.  A picture without numbers is ``illustrative`` by the rule
(:mod:`uavtraj.reproduce._rules`; the facts: :data:`uavtraj.reproduce._facts.FACTS`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..plotting import ch5 as plots
from ..risk import RiskModel, crash_probability, hit_probability, soft_step
from ..scenario import Threat
from ._facts import rule_status
from ._registry import register
from ._result import Result

# -- figure adapters: a result's arrays -> the arguments of uavtraj.plotting.ch5 ------------------------------
@dataclass(frozen=True)
class _Curves:
    """Figure data of figs. 5.1 and 5.3: one curve per softness ``s`` over the abscissa ``x``."""

    x: np.ndarray
    s: np.ndarray
    y: np.ndarray

    @classmethod
    def from_data(cls, data: dict[str, Any], x: str, y: str) -> "_Curves":
        return cls(np.asarray(data[x]), np.asarray(data["s"]), np.asarray(data[y]))


def _fig_5_1(res: Result, ax: Any = None):
    c = _Curves.from_data(res.data, "x", "y")
    return plots.fig_5_1(c.x, c.s, c.y, ax=ax)


def _fig_5_2(res: Result, ax: Any = None):
    d = res.data
    return plots.fig_5_2(np.asarray(d["ground"]), np.asarray(d["height"]), np.asarray(d["P"]), ax=ax)


def _fig_5_3(res: Result, ax: Any = None):
    c = _Curves.from_data(res.data, "h", "p")
    return plots.fig_5_3(c.x, c.s, c.y, ax=ax)


#: Parameters printed with fig. 5.2 (long-range SAM).
FIG_5_2 = {"range": 65.0, "sk1": 12.0, "sk2": 2.4, "sk3": 0.1}


@register("fig-5.1", "softStep(x, 5, s) for s = 0.5, 1, 2 (eq. 5.2.3)", page="risk",
          figures={"fig_5_1": _fig_5_1})
def fig_5_1(profile: str) -> Result:
    x = np.linspace(0.0, 10.0, 201 if profile == "quick" else 1001)
    rows = []
    curves = []
    for s in (0.5, 1.0, 2.0):
        y = soft_step(x, 5.0, s)
        curves.append(y)
        # softStep = 0.1 / 0.9 where (x-x0)/sqrt(s^2+(x-x0)^2) = -/+ 0.8, i.e. x - x0 = -/+ 4s/3
        rows.append({"s": s, "x0": 5.0, "softStep_x0": float(soft_step(5.0, 5.0, s)),
                     "x_10": 5.0 - 4.0 * s / 3.0, "x_90": 5.0 + 4.0 * s / 3.0,
                     "slope_x0": float(1.0 / (2.0 * s))})
    res = Result("fig-5.1", "softStep(x, 5, s) for s = 0.5, 1, 2 (eq. 5.2.3)", rows,
                  notes=["The thesis prints the figure only; the 10 %/90 % points x0 -/+ 4s/3 and the slope 1/(2s) "
                         "at x0 follow from eq. 5.2.3 and are checked against the code."],
                  data={"x": x, "y": np.array(curves), "s": np.array([0.5, 1.0, 2.0])})
    return res.set_status(*rule_status("fig-5.1", res))


@register("fig-5.2", "Hit probability of a long-range SAM, R = 65 km (eq. 5.2.2)", page="risk",
          figures={"fig_5_2": _fig_5_2})
def fig_5_2(profile: str) -> Result:
    n = 121 if profile == "quick" else 401
    model = RiskModel(sk1=FIG_5_2["sk1"], sk2=FIG_5_2["sk2"], sk3=FIG_5_2["sk3"], reference_range=65.0)
    th = [Threat((0.0, 0.0, 0.0), FIG_5_2["range"])]
    ground = np.linspace(0.0, 110.0, n)
    h = np.linspace(0.0, 40.0, n // 2 + 1)
    G, H = np.meshgrid(ground, h)
    P = hit_probability(np.stack([G, np.zeros_like(G), H], axis=-1), th, model=model)[..., 0]
    # profile along the ground at 10 km altitude: where does p cross 1/2 ?
    g = np.linspace(0.0, 110.0, 22001)
    p10 = hit_probability(np.stack([g, 0 * g, np.full_like(g, 10.0)], axis=-1), th, model=model)[:, 0]
    above = p10 >= 0.5 * p10.max()
    outer = float(g[above][-1])
    rows = [{"R": 65.0, "sk1": 12.0, "sk2": 2.4, "sk3": 0.1, "p_max": float(P.max()),
             "p_max_ground_range": float(G.flat[P.argmax()]), "p_max_height": float(H.flat[P.argmax()]),
             "half_max_outer_ground_range_h10": outer}]
    res = Result("fig-5.2", "Hit probability of a long-range SAM, R = 65 km (eq. 5.2.2)", rows,
                  notes=["Drawn in the vertical plane through the radar (ground range vs height), with the printed "
                         "softness sk1 = 12, sk2 = 2.4, sk3 = 0.1 and the lower coverage angle gamma = 0 "
                         "(gamma is not printed). The thesis prints no numbers for the contours."],
                  data={"ground": ground, "height": h, "P": P})
    return res.set_status(*rule_status("fig-5.2", res))


@register("fig-5.3", "Crash probability, h_tree = 20 and s = 1, 2, 3 (eq. 5.2.5)", page="risk",
          figures={"fig_5_3": _fig_5_3})
def fig_5_3(profile: str) -> Result:
    hgrid = np.linspace(0.0, 40.0, 201 if profile == "quick" else 801)
    rows, curves = [], []
    for s in (1.0, 2.0, 3.0):
        curves.append(crash_probability(hgrid, 20.0, s))
        rows.append({"s": s, "h_tree": 20.0, "p_cr_h_tree": float(crash_probability(20.0, 20.0, s)),
                     "h_p10": 20.0 + 4.0 * s / 3.0, "p_cr_0": float(crash_probability(0.0, 20.0, s))})
    res = Result("fig-5.3", "Crash probability, h_tree = 20 and s = 1, 2, 3 (eq. 5.2.5)", rows,
                  notes=["The thesis prints the figure only. Heights in the figure's own unit (h_tree = 20, "
                         "metres in practice; the library's RiskModel uses km: h_cr = 0.02). The crash risk falls "
                         "to 10 % at h_tree + 4s/3 and is 1/2 at h_tree."],
                  data={"h": hgrid, "p": np.array(curves), "s": np.array([1.0, 2.0, 3.0])})
    return res.set_status(*rule_status("fig-5.3", res))
