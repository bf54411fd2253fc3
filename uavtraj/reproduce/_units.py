"""The unit of every numeric column of the registry's rows, for the headers of the book's tables.

A column's unit is declared once by its name (:data:`UNITS`), and where one name means
another unit in some targets, for those targets (:data:`TARGET_UNITS`).  An empty unit is
declared too: a count, an index, an input that is a pure number.  ``NAME_thesis`` has the
unit of ``NAME``: both sides of a comparison are in the same unit, or the target converts.
"""

from __future__ import annotations

__all__ = ["UNITS", "TARGET_UNITS", "unit_of", "header"]

_KM = "km"
_S = "s"
_P = "fraction"        # a probability or a share, 0 to 1
_NORM = "normalised"   # chapter 3: the thesis' normalisation of lengths and costs (eqs. 3.7.85-3.7.86)

#: Unit of each numeric column by name ("" for counts, indices and pure numbers).
UNITS: dict[str, str] = {
    # chapter 3: the thesis' normalised lengths and exposure costs; angles; parameters of the radars
    **{k: _NORM for k in ("C1", "J_chord", "J_closed", "J_comp", "J_dis", "J_dis_coarse", "J_grad", "J_line", "J_opt",
                          "J_shooting", "l_closed", "l_coarse", "l_comp", "l_found", "l_line", "l_opt", "l_shooting",
                          "l_star", "R0", "Rf", "cost_error", "radius_error", "theorem2_error")},
    "P": "", "Q": "", "R": "", "n": "", "iterations": "", "shooting_iterations": "", "improvement_pct": "%",
    "psi0_shooting": "rad", "theta_f_deg": "deg", "solve_time": _S,
    # chapter 4
    "N": "", "N_min": "", "dt": _S, "cost": "", "speed_at_goal": "m/s", "speedup": "x", "nodes": "",
    "final_distance_km": _KM, "basin_floor_km": _KM, "basin_pass_km": _KM, "climb_km": _KM, "look_ahead_km": _KM,
    "max_penetration_km": _KM, "min_pair_distance_km": _KM, "min_pair_distance_flying_km": _KM,
    "path_length_km": _KM, "phi_max_in_basin_km": _KM, "phi_min_in_basin_km": _KM, "start_phi_km": _KM,
    "basin_entry_time": _S, "compute_time": _S, "compute_per_flight_second": "s/s", "flight_time": _S,
    "flight_time_max": _S, "flight_time_mean": _S, "flight_time_median": _S, "flight_time_min": _S,
    "peak_step_time": _S, "step_time_max": _S, "step_time_p50": _S, "step_time_p95": _S, "total_time_max": _S,
    "total_time_median": _S, "wall_time": _S, "steps": "", "optimal_steps": "", "node_limit_steps": "",
    "rescue_steps": "", "time_limit_steps": "", "steps_over_limit": "", "avg_risk_max": _P, "avg_risk_median": _P,
    "success": "", "scenarios": "", "success_rate": _P, "success_pct": "%", "failures_proved": "",
    "failures_turned_away_by_rewards": "",
    # chapter 5
    "alpha": "", "distance": _KM, "distance_flown": _KM, "straight_line": _KM, "time_per_waypoint": _S,
    "waypoints": "", "leg": "", "order": "", "target": "", "average_risk": _P, "peak_risk": _P, "risk": _P,
    "threat_risk": "", "x": _KM, "y": _KM, "z_max": _KM, "z_mean": _KM, "speed": "m/s", "v_max": "m/s",
    "v_min": "m/s", "time_min": "min", "s": "", "x0": "", "x_10": "", "x_90": "", "slope_x0": "", "softStep_x0": "",
    "h_p10": "", "h_tree": "", "p_cr_0": _P, "p_cr_h_tree": _P, "p_max": _P, "p_max_ground_range": _KM,
    "p_max_height": _KM, "half_max_outer_ground_range_h10": _KM, "sk1": "", "sk2": "", "sk3": "",
    # chapter 6: graphs and the study
    "area_side_km": _KM, "border_nodes": "", "cells": "", "corner_nodes": "", "edges": "", "edges_to_infinity": "",
    "finite_edges": "", "finite_nodes": "", "hull_sites": "", "nodes_outside_area": "", "threats": "",
    "triangles": "", "triangles_euler_2n_minus_2_minus_h": "", "voronoi_nodes": "", "sites_inside_a_circumcircle": "",
    "sites_outside_own_cell": "", "cell_area_error_rel": "", "edge_equidistance_km": _KM,
    "node_equidistance_km": _KM, "farthest_node_from_centre_km": _KM, "exposure": "", "max_excess": "",
    "median_excess_when_wrong": "", "start_cost_wrong_in": "", "length_km": _KM, "length_bound_km": _KM,
    "front_risk_at_bound": "", "labels": "", "labels_without_preprocessing": "", "arcs": "",
    "arcs_after_preprocessing": "", "exact_exposure_of_exact_path": "", "exact_exposure_of_three_point_path": "",
    "max_ratio": "", "min_ratio": "", "median_ratio_three_point_to_exact": "", "median_rel_error_of_rule_over_3": "",
    "p90_rel_error_of_rule_over_3": "", "scenario": "", "length": _KM, "kendall_tau": "",
    "kendall_tau_by_compute_time": "",
    **{f"{q}_{s}": _P for q in ("peak_risk", "average_risk", "peak_risk_floored", "average_risk_floored")
       for s in ("max", "mean", "median")},
    **{f"{q}_{s}": _S for q in ("peak_waypoint_time", "total_compute_time") for s in ("max", "mean", "median")},
    # chapter 7
    "min_separation": _KM, "safety_distance": _KM, "mission_time": _S, "rescue_comm": "", "rescue_plans": "",
    "targets_neutralised": "", "targets_total": "", "tasks_done": "",
}

#: Targets whose columns of a name are in another unit than :data:`UNITS` says.
TARGET_UNITS: dict[str, dict[str, str]] = {
    # the orders of the five targets, table 5.2 and the 3D paths: risks in percent, as the thesis prints them
    **{t: {"average_risk": "%", "threat_risk": "%"}
       for t in ("table-5.2", "fig-5.9", "fig-5.10", "fig-5.11", "fig-5.12", "fig-5.13", "fig-5.14", "fig-5.15")},
    # the radar of fig. 5.2: its range [km]
    "fig-5.2": {"R": _KM},
    # fig. 5.3 draws heights in the figure's own unit, which the thesis does not name
    "fig-5.3": {"h_tree": "", "h_p10": ""},
}


def unit_of(target: str, column: str) -> str | None:
    """The unit of ``column`` in the rows of ``target`` (``NAME_thesis`` as ``NAME``); ``None`` if undeclared."""
    name = column[: -len("_thesis")] if column.endswith("_thesis") else column
    over = TARGET_UNITS.get(target, {})
    if name in over:
        return over[name]
    return UNITS.get(name)


def header(target: str | None, column: str) -> str:
    """A table header: the column's name and its unit in brackets when it has one."""
    u = unit_of(target, column) if target else UNITS.get(column)
    return f"{column} [{u}]" if u else column
