"""Cooperative control of a team of UAVs (thesis chapter 7).

The architecture of 7.2-7.8:
:mod:`~uavtraj.coop.bayes` (the Bayesian map updates, eqs. 7.5.20, 7.5.21 corrected,
7.6.22 corrected, 7.6.23),
:mod:`~uavtraj.coop.information` (information base, UAV states, 7.3),
:mod:`~uavtraj.coop.maps` (sensors and map dynamics, 7.5-7.6),
:mod:`~uavtraj.coop.tasks` (task automaton and thresholds, 7.6),
:mod:`~uavtraj.coop.assignment` (7.7.24-7.7.29, sequential semi-greedy assignment),
:mod:`~uavtraj.coop.paths` (Voronoi path planner, 7.2),
:mod:`~uavtraj.coop.loiter` and :mod:`~uavtraj.coop.trajectory` (receding-horizon MILP
with loiter circles, collision constraints, planning order, rescue plan, 7.4; the MILP
is built from the constraint families of :mod:`uavtraj.milp`),
:mod:`~uavtraj.coop.mission` (a mission in a Scenario) and
:mod:`~uavtraj.coop.simulation` (the mission simulated to the end).
"""

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:  # imported on first use (see uavtraj._lazy)
    from .bayes import (
        alpha_from_accuracy,
        likelihood_ratios,
        update,
        update_attack,
        update_detection,
        update_no_detection,
        update_no_detection_printed,
    )
    from .assignment import DEFAULT_CLASSES, UAVClass, check_expertise, combined_cost, sequential_assignment
    from .information import Grid, InformationBase, UAVState
    from .mission import MissionSpec, default_mission, mission_from_scenario, mission_to_scenario
    from .paths import PathPlanner
    from .simulation import MissionResult, simulate
    from .tasks import Thresholds
    from .trajectory import Limits, Plan, TrajectoryConfig, sequential_planning, solve_plan

__all__ = [
    "alpha_from_accuracy",
    "likelihood_ratios",
    "update",
    "update_attack",
    "update_detection",
    "update_no_detection",
    "update_no_detection_printed",
    "DEFAULT_CLASSES",
    "Grid",
    "InformationBase",
    "Limits",
    "MissionResult",
    "MissionSpec",
    "PathPlanner",
    "Plan",
    "Thresholds",
    "TrajectoryConfig",
    "UAVClass",
    "UAVState",
    "check_expertise",
    "combined_cost",
    "default_mission",
    "mission_from_scenario",
    "mission_to_scenario",
    "sequential_assignment",
    "sequential_planning",
    "simulate",
    "solve_plan",
]

__getattr__, __dir__ = lazy_exports(__name__, __file__)
