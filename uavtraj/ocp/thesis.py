r"""The two-radar scenarios of thesis 3.7-3.8 (table 3.1) as the printed tables imply them.

The thesis states (3.7.1) that the end points are (0, 0) and (20, 0) while P and Q vary,
that the radars are at (5, 5) and (15, -5) while R varies, and that P, Q, R are the
downrange and crossrange separations of the radars and the downrange separation of the
end points.  Taken literally (radar separation P) that reproduces no printed number
beyond the first row.  What the printed comparison and straight-line columns do fix is:

* the radars stay symmetric about (10, 0) and each moves by the step of the parameter,
  so the separation is ``2P - 10`` downrange (scenario 1), ``2Q - 10`` crossrange
  (scenario 2) and the end points are ``(20 - R, 0)`` and ``(R, 0)`` (scenario 3,
  separation ``2R - 20``; the table header prints ``Q`` for ``R``);
* every printed cost is **twice** the exposure :math:`\int\sum_k\alpha_k/d_k^4\,dt` at
  unit speed and unit strengths - Theorem 1 (eq. 3.3.24) without its leading
  :math:`1/2`.  The printed :math:`J^*_{grad}` is half the printed :math:`J^*_{dis}` on
  every row: it is the same exposure with the :math:`1/2`.

With these, all 112 printed comparison and straight-line numbers of tables 3.2-3.4 are
reproduced to their printed precision (``tests/test_ocp_thesis.py``).  For the unequal
powers of figs. 3.11, 3.13, ... (no table) radar 1 - the one at (x1, y1) - has
:math:`\alpha_1 = 2`, radar 2 :math:`\alpha_2 = 1`.

Examples
--------
>>> g = geometry(1, 9.5)
>>> g.radars.tolist(), g.start.tolist(), g.goal.tolist()
([[5.5, 5.0], [14.5, -5.0]], [0.0, 0.0], [20.0, 0.0])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ScenarioError
from ..scenario import _finite_number

__all__ = ["COST_FACTOR", "UNEQUAL", "Geometry", "geometry", "PARAMETER", "VALUES"]

#: Printed cost = COST_FACTOR x exposure (unit speed, unit strength).
COST_FACTOR = 2.0

#: Strengths (alpha_1, alpha_2) of the unequal-power figures.
UNEQUAL = (2.0, 1.0)

#: Name of the varied parameter of each scenario (table 3.1).
PARAMETER = {1: "P", 2: "Q", 3: "R"}

#: Parameter values of each scenario, as printed in tables 3.2-3.4 (table 3.1: range and step 0.5).
VALUES = {1: (10.0, 9.5, 9.0, 8.5, 8.0, 7.5, 7.0, 6.5),
          2: (10.0, 9.5, 9.0, 8.5, 8.0, 7.5, 7.0, 6.5, 6.0, 5.5),
          3: (20.0, 19.5, 19.0, 18.5, 18.0, 17.5, 17.0, 16.5, 16.0, 15.5)}


@dataclass(frozen=True)
class Geometry:
    """End points and radar positions [km] of one row of tables 3.2-3.4."""

    scenario: int
    value: float
    start: np.ndarray
    goal: np.ndarray
    radars: np.ndarray


def geometry(scenario: int, value: float) -> Geometry:
    """Geometry of scenario 1 (P), 2 (Q) or 3 (R) at the parameter ``value`` (inferred, see module doc).

    Parameters
    ----------
    scenario : {1, 2, 3}
    value : float
        P (5 < P), Q (5 < Q) or R (10 < R) [km].
    """
    if isinstance(scenario, bool) or scenario not in (1, 2, 3):
        raise ScenarioError(f"must be 1, 2 or 3 (table 3.1), got {scenario!r}", "scenario")
    v = _finite_number(value, "value", limit=1e6, unit=" [km]")
    if scenario == 1:
        if not v > 5:
            raise ScenarioError(f"P must exceed 5 (radars cross at P = 5), got {v}", "value")
        radars = [(15.0 - v, 5.0), (5.0 + v, -5.0)]
        a, b = (0.0, 0.0), (20.0, 0.0)
    elif scenario == 2:
        if not v > 5:
            raise ScenarioError(f"Q must exceed 5 (at Q = 5 both radars sit on the straight line), got {v}", "value")
        radars = [(5.0, v - 5.0), (15.0, 5.0 - v)]
        a, b = (0.0, 0.0), (20.0, 0.0)
    elif scenario == 3:
        if not v > 10:
            raise ScenarioError(f"R must exceed 10 (the end points meet at R = 10), got {v}", "value")
        radars = [(5.0, 5.0), (15.0, -5.0)]
        a, b = (20.0 - v, 0.0), (v, 0.0)
    else:
        raise ScenarioError(f"must be 1, 2 or 3 (table 3.1), got {scenario!r}", "scenario")
    return Geometry(scenario, v, np.array(a), np.array(b), np.array(radars))
