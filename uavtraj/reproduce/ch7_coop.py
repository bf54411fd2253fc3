"""Chapter 7: the cooperative control architecture, built and simulated (a new result).

The thesis proposes the architecture (7.1-7.9) and ends with "theoretically this
architecture looks promising but extensive simulation needs to be done"; it prints no
simulation, so there is nothing to compare with.  These targets run the seeded mission of
:func:`uavtraj.coop.default_mission` to the end and report what the thesis asks for; by the
rule (:mod:`uavtraj.reproduce._rules`) their status is ``new``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..coop.mission import default_mission, mission_from_scenario
from ..coop.simulation import MissionResult, simulate
from ..plotting import ch7 as plots
from ._facts import rule_status
from ._registry import register
from ._result import Result

_NEW = ("New result: the thesis proposes this architecture but reports no simulation of it (7.9), so no printed "
        "value exists; the columns are the metrics the architecture is judged by.")

_CHOICES = (
    "Corrections and choices (see the book page): J_2 of 7.7.25 as corrected in the derivations "
    "(softStep(m_j, 1, s_J2)); every factor of 7.7.29 floored at 0.01; the conflict radius of 7.3 as T dt v_max + "
    "2 r_max (the printed one is too small); the loiter coefficient v_T/F_c of 7.4.5-7.4.10 taken as the constant "
    "v_max/F_c so the rows stay linear; the minimum speed imposed along the headings of the previous plan (linear) "
    "instead of the binaries of 4.5.14; the distance to the waypoint as a 16-gon 2-norm instead of the 1-norm of "
    "4.8.29; the deadline of a solve as a branch-and-bound node limit, so the run is reproducible.")


def _notes(res: MissionResult, spec: Any) -> list[str]:
    s = res.summary
    resolved = [t["resolved_at"] for t in res.targets if np.isfinite(t["resolved_at"])]
    by_status: dict[str, int] = {}
    for t in res.targets:
        key = "neutralised" if t["neutralised"] else t["status"]
        by_status[key] = by_status.get(key, 0) + 1
    unreached = [f"{t['name']} ({t['not_reached']})" for t in res.targets if t["not_reached"]]
    oc: dict[str, int] = {}
    for u in res.uavs:
        for k, v in u["outcomes"].items():
            oc[k] = oc.get(k, 0) + v
    why = {"missed": "missed deadlines (node limit without an incumbent, or a solution failing the separation check)",
           "infeasible": "infeasible models", "forced": "steps without a link", "error": "solver errors"}
    reasons = ", ".join(f"{oc[k]} {why[k]}" for k in ("missed", "infeasible", "forced", "error") if oc.get(k))
    notes = [
        _NEW,
        f"Mission {spec.scenario.name}: {len(res.names)} UAVs ({', '.join(f'{n} {c}' for n, c in zip(res.names, res.classes))}), "
        f"{len(spec.targets)} suspected targets ({s['targets_total']} real), {len(spec.scenario.threats)} SAM sites "
        f"({sum(th.active_from > 0 for th in spec.scenario.threats)} pop-ups); steps of {spec.trajectory.dt:g} s, "
        f"horizon {spec.trajectory.horizon} steps, safety distance {spec.trajectory.d_safe:g} km, seed {spec.seed}.",
        "targets_neutralised and targets_total count real targets (ground truth) destroyed and present; "
        f"the information base ends with the target locations {by_status}"
        + (f"; not reached: {', '.join(unreached)}" if unreached else "; every location resolved") + ".",
        f"mission_time [s] is the landing of the last UAV; the last target location was resolved at "
        f"{max(resolved) if resolved else float('nan'):.0f} s.",
        "min_separation [km] is the smallest distance between two airborne UAVs over the continuous flight "
        f"(20 samples per step); safety_distance [km] the d_safe of the type-1/type-2 constraints.",
        "exposure is the exact radar exposure sum_k s_k int ds / d_k^4 (unit speed, km^-3) of the flown path against "
        "the threats active at each instant (pop-ups counted once they are on).",
        f"rescue_plans counts the steps a UAV flew the rest of its previous plan (a missed deadline, an infeasible "
        f"model or a lost link): {int(res.rescue.sum())} of {sum(oc.values())} UAV-steps"
        + (f" ({reasons})" if reasons else "") + f"; {oc.get('optimal', 0)} solves optimal, {oc.get('feasible', 0)} "
        "accepted at the node limit with an incumbent.",
        f"Maps stayed in [0, 1]: {res.maps_in_range}; mission completed: {res.completed}.",
        _CHOICES,
    ]
    return notes


def _mission(target: str, title: str, profile: str, *, events: bool) -> Result:
    sc = default_mission(profile)
    spec = mission_from_scenario(sc)
    if events:
        names = spec.uav_names
        t_loss = 700.0 if profile == "full" else 500.0
        spec = spec.with_events(losses=[(names[-1], t_loss)],
                                comm_skips=[("*", 400.0, 430.0), (names[0], 900.0, 960.0)])
    snaps = (0.0, 400.0, 1000.0, 2000.0) if profile == "full" else (0.0, 250.0, 500.0, 1000.0)
    res = simulate(spec, snapshot_times=snaps)
    notes = _notes(res, spec)
    if events:
        notes.insert(1, f"Robustness run: {spec.losses[0][0]} is lost at {spec.losses[0][1]:g} s (its task returns to "
                        "the pool), the whole team has no communication in [400, 430) s and "
                        f"{spec.comm_skips[1][0]} none in [900, 960) s; a UAV without a link keeps its broadcast plan "
                        "(the rescue plan), so the others' constraints stay valid.")
    rows = res.rows()
    if events:
        for r, u in zip(rows, res.uavs):
            r["status"] = u["status"]
            r["rescue_comm"] = u["rescue_comm"]
    data = res.to_data()
    data["uav_table"] = [{k: (v if not isinstance(v, float) or np.isfinite(v) else None) for k, v in u.items()}
                         for u in res.uavs]
    data["target_table"] = [{k: v for k, v in t.items() if k != "history"} for t in res.targets]
    out = Result(target, title, rows, notes=notes, data=data)
    return out.set_status(*rule_status(target, out))


# -- figure adapters: a mission's arrays (MissionResult.to_data) -> the arguments of uavtraj.plotting.ch7 ---------
@dataclass(frozen=True)
class _MissionData:
    """Figure data of a mission, read from :meth:`MissionResult.to_data` (the ``data`` of the targets)."""

    names: list[str]
    classes: list[str]
    area: np.ndarray
    times: np.ndarray
    dense_positions: np.ndarray
    separation: np.ndarray
    safety_distance: float
    step_time: np.ndarray
    milp_time: np.ndarray
    rescue: np.ndarray
    snap_t: np.ndarray
    snap_target: np.ndarray
    snap_threat: np.ndarray
    snap_pos: np.ndarray
    snap_threats: list[Any]
    threats: tuple[np.ndarray, np.ndarray, np.ndarray]
    targets: tuple[np.ndarray, list[str], list[str], np.ndarray]
    target_history: list[Any]

    @classmethod
    def from_data(cls, d: dict[str, Any]) -> "_MissionData":
        arr = np.asarray
        return cls(list(d["names"]), list(d["classes"]), arr(d["area"], dtype=float), arr(d["times"]),
                   arr(d["dense_positions"]), arr(d["separation"], dtype=float), float(d["safety_distance"]),
                   arr(d["step_time"]), arr(d["milp_time"], dtype=float), arr(d["rescue"], dtype=bool),
                   arr(d["snap_t"]), arr(d["snap_target"]), arr(d["snap_threat"]), arr(d["snap_pos"]),
                   list(d["snap_threats"]),
                   (arr(d["threat_xy"]), arr(d["threat_range"]), arr(d["threat_from"])),
                   (arr(d["target_xy"]), list(d["target_names"]), list(d["target_status"]),
                    arr(d["target_present"], dtype=bool)),
                   list(d["target_history"]))


def _draw(name: str, m: _MissionData, ax: Any) -> Any:
    if name == "mission_map":
        return plots.mission_map(m.dense_positions, m.names, m.classes, area=m.area, threats=m.threats,
                                 targets=m.targets, ax=ax)
    if name == "map_snapshots":
        return plots.map_snapshots(m.snap_t, m.snap_target, m.snap_pos, area=m.area, target_xy=m.targets[0], ax=ax)
    if name == "threat_snapshots":
        return plots.threat_snapshots(m.snap_t, m.snap_threat, m.snap_pos, m.snap_threats, area=m.area, ax=ax)
    if name == "separation_plot":
        return plots.separation_plot(m.times, m.separation, m.safety_distance, ax=ax)
    if name == "compute_time_plot":
        return plots.compute_time_plot(m.times, m.step_time, m.milp_time, m.rescue, m.names, ax=ax)
    return plots.task_timeline(m.target_history, m.targets[1], float(m.times[-1]), ax=ax)


#: The mission figures, in the order of the targets' figures.
MISSION_FIGURES = ("mission_map", "map_snapshots", "threat_snapshots", "separation_plot", "compute_time_plot",
                   "task_timeline")


def mission_figure(name: str, data: dict[str, Any], ax: Any = None):
    """Draw mission figure ``name`` (one of :data:`MISSION_FIGURES`) from a mission's data.

    Parameters
    ----------
    name : str
    data : dict
        :meth:`MissionResult.to_data` of a simulated mission (the ``data`` of ``ch7-mission``).
    ax : matplotlib Axes, optional

    Returns
    -------
    (fig, ax)
    """
    if name not in MISSION_FIGURES:
        raise ValueError(f"no mission figure {name!r}; the figures: {', '.join(MISSION_FIGURES)}")
    return _draw(name, _MissionData.from_data(data), ax)


def _adapter(name: str) -> Any:
    def draw(res: Result, ax: Any = None):
        return mission_figure(name, res.data, ax)

    return draw


_FIGURES = {name: _adapter(name) for name in MISSION_FIGURES}


@register("ch7-mission", "Cooperative mission of two recognition and two attack UAVs, simulated to the end",
          page="coop", figures=_FIGURES, heavy=True)
def ch7_mission(profile: str) -> Result:
    """The seeded mission of :func:`uavtraj.coop.default_mission`, simulated to the end."""
    return _mission("ch7-mission", "Cooperative mission of two recognition and two attack UAVs, simulated to the end",
                    profile, events=False)


@register("ch7-robustness", "The same mission with a UAV lost and communication outages", page="coop",
          figures=_FIGURES, heavy=True)
def ch7_robustness(profile: str) -> Result:
    """The mission of ``ch7-mission`` with a loss and two outages (the robustness of 7.4's rescue plan)."""
    return _mission("ch7-robustness", "The same mission with a UAV lost and communication outages", profile,
                    events=True)
