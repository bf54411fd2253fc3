"""Every numbered table and figure of thesis chapters 3-7, classified.

``kind`` is ``"results"`` (the item carries computed results: it must be reproduced),
``"illustrative"`` (a diagram or a sketch of a method) or ``"input"`` (parameters or
data the thesis gives; the library ships or uses them).  ``shown_by`` names the
registry target that shows the item when it is not registered under its own id
(e.g. figures 4.1-4.7 belong to Example 1, target ``ex-4.9``).

Each item gets its own status, by the rule (:func:`uavtraj.reproduce._rules.decide`) on its
own facts (:attr:`Item.facts`: :data:`uavtraj.reproduce._facts.FACTS` for a results item)
and the rows of the target that shows it: :func:`item_verdict`.
"""

from __future__ import annotations

from dataclasses import dataclass

from ._facts import FACTS
from ._result import Result
from ._rules import Facts, Verdict

__all__ = ["Item", "CATALOGUE", "catalogue", "item_verdict"]


@dataclass(frozen=True)
class Item:
    """One numbered table or figure of the thesis.

    Attributes
    ----------
    id : str
        ``"fig-4.14"``, ``"table-6.2"``.
    caption : str
    kind : str
        ``results``, ``illustrative`` (a diagram) or ``input``.
    shown_by : tuple of str
        The targets that show it when it is not registered under its own id.
    used_by : str
        For an input item: where the library uses it.
    """

    id: str
    caption: str
    kind: str  # results | illustrative | input
    shown_by: tuple[str, ...] = ()
    used_by: str = ""  # for input items: where the library uses it

    @property
    def chapter(self) -> int:
        """Thesis chapter of the item."""
        return int(self.id.split("-", 1)[1].split(".")[0])

    @property
    def facts(self) -> Facts:
        """What its status rests on: the declared facts of a results item, else those of its kind."""
        if self.kind == "results":
            return FACTS[self.id]
        if self.kind == "input":
            return Facts("input", on=self.used_by)
        return Facts("diagram")


def item_verdict(item: Item, result: Result | None) -> Verdict:
    """The item's own status and cause, by the rule, from ``result`` (the target that shows it; None: none).

    Parameters
    ----------
    item : Item
    result : Result or None
        The result of the target that shows the item (:attr:`Item.shown_by` or its own id).

    Returns
    -------
    Verdict
    """
    return item.facts.verdict(result)


def _figs(chapter: int, rng: range, kind: str, captions: dict[int, str], shown_by: tuple[str, ...] = ()) -> list[Item]:
    return [Item(f"fig-{chapter}.{i}", captions[i], kind, shown_by) for i in rng]


_C3 = {
    1: "Coordinate system", 2: "Relation between the local and inertial frames",
    3: "Optimal trajectory (single radar)", 4: "Optimal trajectory for several end angles",
    5: "Optimal trajectory for the special case theta_f = 0", 6: "Possible locations of radars and end points",
    7: "Geometry of the two-radar problem", 8: "Comparison path for radars of equal power",
    9: "Comparison path for radars of unequal power",
    10: "Optimal trajectories, equal powers, scenario 1", 11: "Optimal trajectories, unequal powers, scenario 1",
    12: "Cost of the optimal trajectories, equal powers, scenario 1",
    13: "Cost of the optimal trajectories, unequal powers, scenario 1",
    14: "Optimal trajectories, equal powers, scenario 2", 15: "Optimal trajectories, unequal powers, scenario 2",
    16: "Cost of the optimal trajectories, equal powers, scenario 2",
    17: "Cost of the optimal trajectories, unequal powers, scenario 2",
    18: "Optimal trajectories, scenario 3, equal powers", 19: "Optimal trajectories, scenario 3, unequal powers",
    20: "Cost of optimal trajectories, scenario 3, equal powers",
    21: "Cost of optimal trajectories, scenario 3, unequal powers",
}
_C4 = {
    1: "One vehicle, one obstacle, N = 120", 2: "One vehicle, one obstacle, N = 130",
    3: "One obstacle: speed", 4: "One obstacle: acceleration", 5: "One vehicle, three obstacles: path",
    6: "Three obstacles: speed", 7: "Three obstacles: acceleration", 8: "Model predictive control scheme",
    9: "Receding-horizon trajectories of three UAVs", 10: "Speed and acceleration of UAV1",
    11: "Speed and acceleration of UAV2", 12: "Speed and acceleration of UAV3",
    13: "Trajectory points at the maximum solution time", 14: "MILP solve time per step, full simulation",
    15: "MILP solve time per step, two time ranges", 16: "Turning rates of the three UAVs",
    17: "Dynamic boundaries of a risk area", 18: "Peak and total computation time, 100 scenarios",
    19: "Average risk and total flight time, 100 scenarios", 20: "Multi-vehicle scenario with dynamic boundaries",
    21: "Distances between the UAVs during flight",
}
_C5 = {
    1: "softStep(x, 5, s)", 2: "Hit probability of a long-range SAM", 3: "Crash probabilities",
    4: "Search disc", 5: "Local minimisation and maximum turn angle",
    6: "Paths for thresholds alpha = 0.01, 0.5, 1", 7: "Distance covered vs threshold",
    8: "Average risk vs threshold", 9: "Minimum-risk path, order 1", 10: "Minimum-risk path, order 2",
    11: "Minimum-risk path, order 3", 12: "Minimum-risk path, order 4", 13: "Minimum-risk path, order 5",
    14: "3D path, no height cost", 15: "3D path with a height cost",
    16: "Constrained scheme: target left of the cone", 17: "Constrained scheme: target inside the cone",
    18: "Constrained scheme: target right of the cone", 19: "Incremental distance in one step",
    20: "Threat exposure along each strategy's trajectory",
    **{i: f"PA vs HCCM vs HCIM at {m} min" for i, m in zip(range(21, 31), (6, 50, 60, 80, 90, 100, 110, 120, 130, 158))},
}
_C6 = {
    1: "Incomplete Voronoi diagram, 30 threats", 2: "Delaunay triangulation, 30 threats",
    3: "Complete Voronoi diagram, 30 threats", 4: "Incomplete Voronoi graph, 50 threats",
    5: "Complete Voronoi graph, 50 threats", 6: "Incomplete Voronoi graph, 100 threats",
    7: "Complete Voronoi graph, 100 threats", 8: "Threat cost calculation (three points)",
    9: "Voronoi path and tuned path", 10: "Typical waypoints of the bouncing algorithm",
    11: "Scenario 23", 12: "Scenario 23: MILP", 13: "Scenario 23: visibility", 14: "Scenario 23: probabilistic",
    15: "Scenario 23: modified Voronoi", 16: "Scenario 23: bouncing, threshold 0.08",
    17: "Scenario 23: bouncing, threshold 0.1", 18: "Peak computation time, 100 simulations",
    19: "Peak risk, 100 simulations", 20: "Average risk, 100 simulations",
    21: "Total computation time, 100 simulations", 22: "Flight time, 100 simulations",
}
_C7 = {1: "Cooperative control architecture", 2: "Parking (loiter) circles"}

CATALOGUE: tuple[Item, ...] = tuple(
    [
        *_figs(3, range(1, 3), "illustrative", _C3),
        *_figs(3, range(3, 6), "results", _C3),
        *_figs(3, range(6, 10), "illustrative", _C3),
        *_figs(3, range(10, 22), "results", _C3),
        Item("table-3.1", "Scenarios for trajectory optimisation against two radars", "input",
             used_by="tables 3.2-3.4"),
        Item("table-3.2", "Two equal-power radars, scenario 1", "results"),
        Item("table-3.3", "Two equal-power radars, scenario 2", "results"),
        Item("table-3.4", "Two equal-power radars, scenario 3", "results"),
        *_figs(4, range(1, 8), "results", _C4, ("ex-4.9",)),
        *_figs(4, range(8, 9), "illustrative", _C4),
        *_figs(4, range(9, 17), "results", _C4, ("ex-4.11",)),
        *_figs(4, range(17, 18), "illustrative", _C4),
        *_figs(4, range(18, 22), "results", _C4, ("ex-4.12",)),
        Item("table-4.1", "Parameters of the receding-horizon simulation", "input", used_by="ex-4.11"),
        Item("table-4.2", "Parameters of the dynamic-boundary simulation", "input", used_by="ex-4.12"),
        *_figs(5, range(1, 4), "results", _C5),
        *_figs(5, range(4, 6), "illustrative", _C5),
        *_figs(5, range(6, 16), "results", _C5, ("table-5.2",)),
        *_figs(5, range(16, 20), "illustrative", _C5),
        *_figs(5, range(20, 31), "results", _C5),
        Item("table-5.1", "Radar locations and ranges (23 threats)", "input", used_by="fig-5.6 ... fig-5.15"),
        Item("table-5.2", "Distance and average risk for five visit orders", "results"),
        *_figs(6, range(1, 8), "results", _C6),
        *_figs(6, range(8, 9), "illustrative", _C6),
        *_figs(6, range(9, 10), "results", _C6),
        *_figs(6, range(10, 11), "illustrative", _C6),
        *_figs(6, range(11, 23), "results", _C6),
        Item("table-6.1", "Summarised comparison of the five methods", "results"),
        Item("table-6.2", "Success rate of the five methods", "results"),
        *_figs(7, range(1, 3), "illustrative", _C7),
    ]
)


def catalogue() -> list[Item]:
    """All numbered tables and figures of chapters 3-7, in thesis order."""
    return list(CATALOGUE)
