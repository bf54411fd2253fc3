"""What the status of every numbered result of chapters 3-7 (and of the targets that are no numbered item) rests on.

One :class:`~uavtraj.reproduce._rules.Facts` per item of the catalogue that carries results
(:data:`FACTS`, keyed by the thesis id) and per registered target that is no numbered item
(:data:`TARGET_FACTS`): what the thesis prints for it, on which inputs we compute it, and how
its own rows are compared.  The diagrams and the input tables take their facts from the
catalogue's ``kind``.  :func:`rule_status` is how a target registered under one of these ids
sets its status, by the same rule (:func:`~uavtraj.reproduce._rules.decide`) the catalogue
applies to the item.
"""

from __future__ import annotations

from ..errors import TargetError
from ._result import Result
from ._rules import NOT_YET, Claim, Columns, Drawn, Evidence, Facts, Ranking, SuccessCounts, Tol, Verdict, decide

__all__ = ["FACTS", "TARGET_FACTS", "facts_of", "rule_status", "rule_verdict"]

# -- chapter 3 ----------------------------------------------------------------------------------------------
_TABLES_3 = ("the geometry and the cost normalisation, which reproduce the printed comparison and straight-line "
             "columns")
_POWER = "the power ratio alpha1/alpha2 = 2 with the stronger radar at (x1, y1), not printed"
_SINGLE = Drawn(checks={"radius_error": 1e-6, "cost_error": 1e-6})

_CH3 = {
    "fig-3.3": Facts("picture", "assumed", "R0 = 1, Rf = 1.5, theta_f = 40 deg: the geometry is not printed", _SINGLE),
    "fig-3.4": Facts("picture", compare=_SINGLE),
    "fig-3.5": Facts("picture", "assumed", "R0 = 1, Rf = 2 for the printed case theta_f = 0, Rf > R0", _SINGLE),
    **{f"fig-3.{i}": Facts("numbers", "inferred", _TABLES_3) for i in (10, 12, 14, 16, 18, 20)},
    **{f"fig-3.{i}": Facts("picture", "assumed", _POWER) for i in (11, 15, 17, 19, 21)},
    "fig-3.13": Facts("claim", "assumed", _POWER,
                      independent="whatever the powers: the line passes between the radars, so the optimum never "
                                  "costs more than it"),
    **{f"table-3.{i}": Facts("numbers", "inferred", _TABLES_3) for i in (2, 3, 4)},
}

# -- chapter 4 ----------------------------------------------------------------------------------------------
_EX1 = "the cost weights of Example 1, not printed; they reproduce its three printed costs"
_EX1_DT = {"dt": 1.0}   # the printed step [s]; the quick profile takes 2 s


def _ex1_row(case: str, cost: float) -> dict:
    """The rows of Example 1 whose printed cost is ``cost``: the plan of one figure."""
    return {"case": case, "cost_thesis": cost}


_EX1_COST = {"cost": Tol(rel=1e-6), "reached": Tol()}
_EX2 = "Table 4.1 and our work budget of node LPs per step in place of the thesis' unlimited CPLEX"
_EX2_DT = {"step_dt": 1.0}
_EX12 = "seeded draws of the 4.12 generator: the thesis' 100 scenarios are not printed"
_EX12_MV = "Example 2 with Table 4.2 and our work budget per step in place of 1.5 s of CPLEX"

_CH4 = {
    "fig-4.1": Facts("numbers", "inferred", _EX1, Columns(_EX1_COST, _ex1_row("one box", 3013492.086), _EX1_DT)),
    "fig-4.2": Facts("numbers", "inferred", _EX1, Columns(_EX1_COST, _ex1_row("one box", 2691453.035), _EX1_DT)),
    "fig-4.3": Facts("numbers", "inferred", _EX1, Columns({"speed_at_goal": Tol(rel=1e-6, unit="m/s")},
                                                           _ex1_row("one box", 2691453.035), _EX1_DT)),
    "fig-4.4": Facts("picture", "inferred", _EX1, Drawn(_ex1_row("one box", 2691453.035), inputs=_EX1_DT)),
    "fig-4.5": Facts("numbers", "inferred", _EX1, Columns(_EX1_COST, _ex1_row("three boxes", 2953218.281), _EX1_DT)),
    "fig-4.6": Facts("picture", "inferred", _EX1, Drawn(_ex1_row("three boxes", 2953218.281), inputs=_EX1_DT)),
    "fig-4.7": Facts("picture", "inferred", _EX1, Drawn(_ex1_row("three boxes", 2953218.281), inputs=_EX1_DT)),
    # the trajectories: who arrives, and the certificate of the basin that holds them
    "fig-4.9": Facts("numbers", "assumed", _EX2),
    **{f"fig-4.{i}": Facts("picture", "assumed", _EX2, Drawn({"vehicle": f"UAV{i - 9}", "variant": "printed cost"},
                                                            inputs=_EX2_DT)) for i in (10, 11, 12)},
    "fig-4.13": Facts("picture", "assumed", _EX2, timing=True),   # the points where a step took longest
    "fig-4.14": Facts("picture", "assumed", _EX2, timing=True),
    "fig-4.15": Facts("picture", "assumed", _EX2, timing=True),
    "fig-4.16": Facts("picture", "assumed", _EX2, Drawn(inputs=_EX2_DT)),
    "fig-4.18": Facts("picture", "other", _EX12, timing=True),
    "fig-4.19": Facts("picture", "other", _EX12),
    "fig-4.20": Facts("picture", "assumed", _EX12_MV),
    "fig-4.21": Facts("picture", "assumed", _EX12_MV),
}

# -- chapter 5 ----------------------------------------------------------------------------------------------
_RISK = "the risk model's softness and coverage angle, not printed; step 8 of 5.3.2 corrected"
_ORDERS = "the risk model and the threshold alpha, not printed"
_TOTALS = {"distance": Tol(rel=0.05), "average_risk": Tol(abs=3.0, unit="points")}
_5_7 = "those of fig-5.20: start, targets, SAMs and speeds are not printed"

_CH5 = {
    "fig-5.1": Facts("picture"),
    "fig-5.2": Facts("picture", "assumed", "the lower coverage angle gamma = 0, not printed"),
    "fig-5.3": Facts("picture"),
    "fig-5.6": Facts("claim", "assumed", _RISK),
    "fig-5.7": Facts("claim", "assumed", _RISK),
    "fig-5.8": Facts("claim", "assumed", _RISK),
    **{f"fig-5.{i}": Facts("numbers", "assumed", _ORDERS, Columns(_TOTALS, {"leg": "total"})) for i in range(9, 14)},
    "table-5.2": Facts("numbers", "assumed", _ORDERS, Columns(_TOTALS)),
    "fig-5.14": Facts("claim", "assumed", "the inputs of the 3D search, not printed"),
    "fig-5.15": Facts("picture", "assumed", "the height cost and the inputs of the 3D search, not printed"),
    "fig-5.20": Facts("claim", "assumed", "start, targets, SAMs, speeds and the risk softness, not printed"),
    **{f"fig-5.{i}": Facts("picture", "assumed", _5_7) for i in range(21, 31)},
}

# -- chapter 6 ----------------------------------------------------------------------------------------------
_RANDOM = "random threats of our seeded draw: the thesis prints no coordinates"
_COMPLETE = Drawn(checks={"cell_area_error_rel": 1e-9, "node_equidistance_km": 1e-9, "edge_equidistance_km": 1e-9,
                          "sites_outside_own_cell": 0})
_STUDY = "our seeded draws of the 6.6.1 scenarios, the thesis' are not printed"
_SCENARIO = "a scenario of our seeded 6.6.1 generator: the thesis' scenario 23 is not printed"

_CH6 = {
    **{f"fig-6.{i}": Facts("picture", "other", _RANDOM) for i in (1, 4, 6)},
    "fig-6.2": Facts("picture", "other", _RANDOM, Drawn(checks={"sites_inside_a_circumcircle": 0})),
    **{f"fig-6.{i}": Facts("picture", "other", _RANDOM, _COMPLETE) for i in (3, 5, 7)},
    "fig-6.9": Facts("picture", "other", "scenario 23 of our 6.6.1 generator; the thesis prints neither its scenario, "
                                         "its cost normalisation, LocMinPer2 nor PathGen3D"),
    **{f"fig-6.{i}": Facts("picture", "other", _SCENARIO) for i in range(11, 18)},
    "fig-6.18": Facts("picture", "other", _STUDY, timing=True),
    "fig-6.19": Facts("claim", "other", _STUDY, Claim()),
    "fig-6.20": Facts("claim", "other", _STUDY, Claim()),
    "fig-6.21": Facts("picture", "other", _STUDY, timing=True),
    "fig-6.22": Facts("claim", "other", _STUDY, Claim()),
    "table-6.1": Facts("claim", "other", _STUDY, Ranking()),
    "table-6.2": Facts("numbers", "other", _STUDY, SuccessCounts("printed_success")),
}

#: The facts of every numbered item that carries results, keyed by its thesis id.
FACTS: dict[str, Facts] = {**_CH3, **_CH4, **_CH5, **_CH6}

#: The facts of the registered targets that are no numbered item and whose status follows the rule.
TARGET_FACTS: dict[str, Facts] = {
    "ch7-mission": Facts("nothing", on="the architecture of 7.1-7.8, simulated to the end of a seeded mission"),
    "ch7-robustness": Facts("nothing", on="the mission of ch7-mission with a UAV lost and communication outages"),
    "lclr-demo": Facts("nothing", on="the length-constrained least-risk paths of 6.5.2, exact, on scenario 23"),
    # the success rate of 4.12's random scenarios, tested like table 6.2's counts
    "ex-4.12": Facts("numbers", "other", "seeded draws of the 4.12 generator: the thesis' 100 scenarios are not "
                                         "printed", SuccessCounts("printed_success", key="variant")),
}


def facts_of(target_id: str) -> Facts:
    """The facts of a numbered result item or of a target of :data:`TARGET_FACTS`.

    Raises
    ------
    TargetError
        When ``target_id`` has no facts here.
    """
    try:
        return FACTS[target_id] if target_id in FACTS else TARGET_FACTS[target_id]
    except KeyError:
        raise TargetError(f"no facts for {target_id!r}: declare them in uavtraj.reproduce._facts") from None


def rule_verdict(target_id: str, result: Result) -> Verdict:
    """The verdict of the rule on ``result``, the result of the target registered as ``target_id``.

    Raises
    ------
    TargetError
        When the rule finds nothing computed (a target always computes its item) or the facts
        and the evidence cannot go together.
    """
    v = facts_of(target_id).verdict(result)
    if v.status == NOT_YET:
        raise TargetError(f"{target_id}: the rule finds no rows of it in its own result ({v.cause})")
    return v


def rule_status(target_id: str, result: Result, evidence: Evidence | None = None) -> tuple[str, str]:
    """``(status, cause)`` of a target's result by the rule of its facts, for :meth:`Result.set_status`.

    Parameters
    ----------
    target_id : str
    result : Result
        The target's result, its rows complete.
    evidence : Evidence, optional
        What the rows show when the target has measured it itself (a missing method); by
        default the facts' comparison measures it.
    """
    if evidence is not None:
        v = decide(facts_of(target_id), evidence)
    else:
        v = rule_verdict(target_id, result)
    return v.status, v.cause
