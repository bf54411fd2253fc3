"""Mixed-integer linear programming trajectory planners of thesis chapter 4, on HiGHS.

* :func:`plan_fixed_horizon`, :func:`minimum_horizon` — one MILP from the start (4.2-4.9);
* :func:`plan_receding`, :class:`RecedingHorizonPlanner` — receding horizon with fixed soft
  boxes (4.10-4.11) or line-of-sight dynamic boundaries (4.12), with the safe rescue of 7.4;
* :class:`TrajectoryProblem` — the model itself (constraint families in
  :mod:`uavtraj.milp.constraints`), solved by HiGHS' MILP solver or by the disjunctive
  branch and bound of :mod:`uavtraj.milp.disjunctive`;
* :func:`one_norm_basin`, :func:`basin_trap` — how far the printed 1-norm cost must rise
  before a UAV can leave a pocket among boxes (why Example 2's look-ahead is trapped);
* :func:`closest_approach`, :func:`late_arrivals`, :func:`u_turn_time` — numbers of a
  receding-horizon run (:mod:`uavtraj.milp.metrics`);
* :func:`drift_certificate`, :func:`path_state`, :func:`known_along` — what one step of a
  receding-horizon run can do at a state, proved with its MILP (why a UAV flies away from
  its goal; :mod:`uavtraj.milp.drift`).
"""

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:  # imported on first use (see uavtraj._lazy)
    from ._highs import SolveOutcome, SolverOptions, SparseMilp, solve
    from .basin import Basin, BasinTrap, basin_trap, one_norm_basin, one_norm_distance
    from .drift import DriftCertificate, PlanSummary, drift_certificate, known_along, path_state
    from .examples import example_1, example_2
    from .fixed import (FixedHorizonConfig, FixedHorizonPlan, MinimumHorizon, Mission, compare_formulations,
                        minimum_horizon, plan_fixed_horizon, threat_rects)
    from .metrics import ClosestApproach, closest_approach, late_arrivals, u_turn_time
    from .model import Disjunction, MilpBuilder
    from .problem import ProblemSolution, TrajectoryProblem
    from .rhc import RecedingHorizonPlanner, RhcConfig, RhcResult, StepRecord, plan_receding, turn_accel_limit

__all__ = [
    "Basin",
    "BasinTrap",
    "ClosestApproach",
    "Disjunction",
    "DriftCertificate",
    "FixedHorizonConfig",
    "FixedHorizonPlan",
    "MilpBuilder",
    "MinimumHorizon",
    "Mission",
    "PlanSummary",
    "ProblemSolution",
    "RecedingHorizonPlanner",
    "RhcConfig",
    "RhcResult",
    "SolveOutcome",
    "SolverOptions",
    "SparseMilp",
    "StepRecord",
    "TrajectoryProblem",
    "basin_trap",
    "closest_approach",
    "compare_formulations",
    "drift_certificate",
    "example_1",
    "example_2",
    "known_along",
    "late_arrivals",
    "minimum_horizon",
    "one_norm_basin",
    "one_norm_distance",
    "path_state",
    "plan_fixed_horizon",
    "plan_receding",
    "solve",
    "threat_rects",
    "turn_accel_limit",
    "u_turn_time",
]

__getattr__, __dir__ = lazy_exports(__name__, __file__)
