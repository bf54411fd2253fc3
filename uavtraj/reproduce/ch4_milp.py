"""Chapter 4: MILP trajectory planning — Example 1 (4.9), Example 2 (4.11), dynamic boundaries (4.12).

Profiles: ``full`` solves the thesis' problems as printed (1 s steps); ``quick`` (the
smoke build) halves the resolution in time (2 s steps, 5 s for the random study) and
solves 5 random scenarios instead of 100, so its rows are *approximate* by construction.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .._atomic import jsonable
from .._env import workers
from .._pool import pmap
from ..errors import ScenarioError
from ..milp.basin import BasinTrap, basin_trap, one_norm_basin, one_norm_distance
from ..milp.drift import drift_certificate, known_along, path_state
from ..milp.examples import example_1, example_2
from ..milp.fixed import FixedHorizonConfig, compare_formulations, minimum_horizon, plan_fixed_horizon, threat_rects
from ..milp.metrics import closest_approach, late_arrivals, u_turn_time
from ..milp.rhc import NODE_BUDGET, RhcConfig, RhcResult, plan_receding, turn_accel_limit
from ..plotting import ch4 as plots
from ..plotting import placeholder
from ..risk import overall_risk
from ..scenario import random_scenarios
from ._facts import rule_status
from ._registry import register
from ._result import Result

#: Printed values of Example 1 (4.9).
EX1_THESIS = {
    ("one box", 120): {"cost": 3013492.086, "solve_time": 35.5160, "reached": False},
    ("one box", 130): {"cost": 2691453.035, "solve_time": 72.4680, "reached": True, "speed_at_goal": 203.4341},
    ("three boxes", 155): {"cost": 2953218.281, "solve_time": 652.2340, "reached": True},
}
EX1_NMIN_THESIS = {"one box": 130, "three boxes": 155}
#: Weights of Example 1's cost (4.8.30), which the thesis does not print: the running cost on the
#: positions only, the final position weighted 100, the inputs 1.  With them the three printed
#: costs and the speed at the goal are reproduced to a relative 1e-8 (the rows); with the
#: all-ones weights of Tables 4.1-4.2 the optimum rises with N, which the printed costs do not
#: (derivation verdict "4.9 (Example 1, costs)").
EX1_WEIGHTS = {"q": (1.0, 1.0, 0.0, 0.0), "r": (1.0, 1.0), "p": (100.0, 100.0, 0.0, 0.0)}
#: Relative gap of Example 1's plans: 0, so that a cost is the optimum the thesis' digits can be
#: checked against.
EX1_GAP = 0.0
#: Node budget of every Example 1 solve (no wall-clock limit, so the rows are the same on every
#: machine); far above what any of them needs, so a solve that reaches it says ``node_limit``.
EX1_NODE_LIMIT = 200_000

#: Printed values of Example 2 (4.11): flight time [s] and computation until arrival [s].
EX2_THESIS = {"UAV1": (1286.0, 27844.0), "UAV2": (1216.0, 27595.0), "UAV3": (856.0, 6386.3)}
EX2_MAX_STEP_THESIS = 5473.0
EX2_COST_THESIS = 1.1899e13
#: Example 2 is flown for this long [s]: the thesis' slowest UAV (UAV1) took 1286 s.
EX2_MAX_TIME = 1500.0
#: Work budget of one step of Example 2's three-UAV runs (ex-4.11): node LPs of the disjunctive
#: search (the budget of the RhcConfig presets), in place of a real-time limit, so that the rows are the same on
#: every machine and under any load.  UAV1 flown alone has no budget: HiGHS solves every step to
#: its gap.
EX2_NODE_LIMIT = NODE_BUDGET

#: 4.12: success rate of the 100 random scenarios and the thesis' per-step limit [s] (CPLEX, real time).
EX12_SUCCESS_THESIS = 0.99
EX12_TIME_LIMIT = 1.5
#: 4.12: the per-step work budget in its place (node LPs of the disjunctive search; deterministic).
EX12_NODE_LIMIT = NODE_BUDGET
#: 4.12: an arrival after this flight time [s] counts as one after a long loiter (the page counts them).
EX12_LATE_AFTER = 1500.0
#: 4.12: simulated time a random scenario may take to arrive [s].  The thesis prints no limit and
#: lets a UAV loiter "in order to find a safe path" (its scenario 24); 4000 s is 1.8 times the
#: straight 226 km at the minimum speed of 100 m/s.
EX12_MAX_TIME = 4000.0


# -- Example 1 -------------------------------------------------------------------------------
def _side(P: np.ndarray) -> str:
    """Which side of the first box (y in [7, 21] km) the path passes, from its extreme y."""
    if P[:, 1].min() < 7.0 - 1e-6:
        return "below"
    if P[:, 1].max() > 21.0 - 1e-6:
        return "above"
    return "through"


def _ex1_task(task: tuple) -> dict:
    kind, boxes, N, dt, extra, limit = task
    sc = example_1(boxes)
    cfg = FixedHorizonConfig(N=N, dt=dt, time_limit=None, node_limit=limit, mip_rel_gap=EX1_GAP, **EX1_WEIGHTS)
    if kind == "formulations":
        return {"kind": kind, "boxes": boxes, "N": N, "dt": dt,
                "runs": compare_formulations(sc, N, dt=dt, time_limit=None, node_limit=limit)}
    if kind == "plan":
        rects = threat_rects(sc)
        if extra in ("below", "above"):   # block the other side: force the side
            blk = (7.0, 21.0, 21.0, 60.0) if extra == "below" else (7.0, 21.0, -40.0, 7.0)
            rects = np.vstack([rects, blk])
        pl = plan_fixed_horizon(sc, cfg, rects=rects)
        out = {"kind": kind, "boxes": boxes, "N": N, "dt": dt, "force": extra, "status": pl.status,
               "cost": pl.cost, "bound": pl.bound, "solve_time": pl.solve_time, "nodes": pl.nodes,
               "reached": bool(pl.reached[0]), "reach_step": int(pl.reach_step[0]),
               "final_distance": float(pl.final_distance[0])}
        if pl.positions is not None:
            out["path"] = pl.positions[0]
            out["speed"] = pl.speeds()[0]
            out["accel"] = pl.accelerations()[0]
        return out
    mh = minimum_horizon(sc, cfg, N_hi=N)
    return {"kind": kind, "boxes": boxes, "N_min": mh.N_min, "proven": mh.proven, "search_time": mh.total_time,
            "trials": mh.trials, "dt": dt}


# -- figure adapters: a result's arrays -> the arguments of uavtraj.plotting.ch4 ------------------------------
def _not_computed(key: str, ax: Any, figsize: tuple[float, float]):
    return placeholder(f"'{key}' is computed in the full profile only", ax, figsize=figsize)


@dataclass(frozen=True)
class _FixedPlan:
    """One plan of ex-4.9 (``one120``, ``one130``, ``three``): path [km], speed, acceleration, boxes, radars, goal."""

    N: int
    dt: float
    path: np.ndarray
    speed: np.ndarray
    accel: np.ndarray
    boxes: np.ndarray
    centres: np.ndarray
    ranges: np.ndarray
    goal: np.ndarray
    v_max: float
    a_max: float

    @classmethod
    def from_data(cls, data: dict[str, Any], key: str) -> "_FixedPlan | None":
        """The plan ``key``, or None when the profile did not solve it."""
        if f"{key}_path" not in data:
            return None
        a = (lambda k: np.asarray(data[f"{key}_{k}"]))
        return cls(int(data[f"{key}_N"]), float(data[f"{key}_dt"]), a("path"), a("speed"), a("accel"), a("rects"),
                   a("centres"), a("ranges"), a("goal"), float(data["v_max"]), float(data["a_max"]))


def _plan_adapter(fn: Any, key: str) -> Any:
    def draw(res: Result, ax: Any = None):
        p = _FixedPlan.from_data(res.data, key)
        if p is None:
            return _not_computed(key, ax, (6.0, 4.6))
        return fn(p.path, boxes=p.boxes, centres=p.centres, ranges=p.ranges, goal=p.goal, N=p.N, ax=ax)

    return draw


def _profile_adapter(fn: Any, key: str, what: str) -> Any:
    def draw(res: Result, ax: Any = None):
        p = _FixedPlan.from_data(res.data, key)
        if p is None:
            return _not_computed(key, ax, (5.8, 3.4))
        if what == "speed":
            return fn(p.speed, dt=p.dt, v_max=p.v_max, ax=ax)
        return fn(p.accel, dt=p.dt, a_max=p.a_max, ax=ax)

    return draw


_EX_4_9_FIGURES = {"fig_4_1": _plan_adapter(plots.fig_4_1, "one120"), "fig_4_2": _plan_adapter(plots.fig_4_2, "one130"),
                   "fig_4_3": _profile_adapter(plots.fig_4_3, "one130", "speed"),
                   "fig_4_4": _profile_adapter(plots.fig_4_4, "one130", "accel"),
                   "fig_4_5": _plan_adapter(plots.fig_4_5, "three"),
                   "fig_4_6": _profile_adapter(plots.fig_4_6, "three", "speed"),
                   "fig_4_7": _profile_adapter(plots.fig_4_7, "three", "accel")}


@dataclass(frozen=True)
class _RhcRun:
    """A receding-horizon run as :func:`_rhc_data` stores it (under a prefix): per UAV and step."""

    t: np.ndarray
    positions: np.ndarray
    active: np.ndarray
    speeds: np.ndarray
    accels: np.ndarray
    turn_rates: np.ndarray
    solve_time: np.ndarray
    step_t: np.ndarray
    rescue: np.ndarray
    pair_distance: np.ndarray

    @classmethod
    def from_data(cls, data: dict[str, Any], prefix: str = "") -> "_RhcRun | None":
        """The run stored under ``prefix``, or None when the profile did not fly it."""
        if prefix + "positions" not in data:
            return None
        return cls(*(np.asarray(data[prefix + k]) for k in (
            "t", "positions", "active", "speeds", "accels", "turn_rates", "solve_time", "step_t", "rescue",
            "pair_distance")))

    @staticmethod
    def paths(data: dict[str, Any], prefix: str = "") -> tuple[np.ndarray, np.ndarray] | None:
        """Only ``(positions, active)`` of the run stored under ``prefix`` (None when not flown)."""
        if prefix + "positions" not in data:
            return None
        return np.asarray(data[prefix + "positions"]), np.asarray(data[prefix + "active"])

    def flown(self, k: int) -> int:
        """Number of positions of UAV ``k`` while it flies (its active steps and the start)."""
        return int(np.count_nonzero(self.active[k])) + 1


@dataclass(frozen=True)
class _Threats:
    """The radars of Example 2 [km], its goal and the limits of ex-4.11 / ex-4.12 (absent ones None)."""

    centres: np.ndarray
    ranges: np.ndarray
    goal: np.ndarray
    d_col: float
    box_scale: float | None = None
    v_min: float | None = None
    v_max: float | None = None
    a_max: float | None = None
    step_dt: float | None = None
    time_limit: float | None = None

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> "_Threats":
        opt = {k: float(data[k]) for k in ("box_scale", "v_min", "v_max", "a_max", "step_dt", "time_limit")
               if k in data}
        return cls(np.asarray(data["centres"]), np.asarray(data["ranges"]), np.asarray(data["goal"]),
                   float(data["d_col"]), **opt)


@dataclass(frozen=True)
class _BasinView:
    """The deepest basin of ex-4.11 as :func:`_basin_data` stores it (the attributes of :class:`Basin`)."""

    xs: np.ndarray
    ys: np.ndarray
    mask: np.ndarray
    floor_point: np.ndarray
    floor: float
    level: float
    passes: np.ndarray

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> "_BasinView | None":
        if "basin_mask" not in data:
            return None
        return cls(np.asarray(data["basin_xs"]), np.asarray(data["basin_ys"]), np.asarray(data["basin_mask"]),
                   np.asarray(data["basin_floor_point"]), float(data["basin_floor"]), float(data["basin_level"]),
                   np.asarray(data["basin_passes"]))


def _map_adapter(fn: Any, prefix: str, *, boxes: bool, basin: bool = False) -> Any:
    def draw(res: Result, ax: Any = None):
        flown = _RhcRun.paths(res.data, prefix)
        if flown is None:
            return _not_computed(prefix + "positions", ax, (6.2, 5.6))
        th = _Threats.from_data(res.data)
        kw: dict[str, Any] = {"box_scale": th.box_scale} if boxes else {}
        if basin:
            kw["basin"] = _BasinView.from_data(res.data)
        return fn(*flown, centres=th.centres, ranges=th.ranges, goal=th.goal, ax=ax, **kw)

    return draw


def _speed_accel_adapter(fn: Any, k: int) -> Any:
    def draw(res: Result, ax: Any = None):
        r, th = _RhcRun.from_data(res.data), _Threats.from_data(res.data)
        n = r.flown(k)
        return fn(r.t[:n], r.speeds[k, :n], r.accels[k, : n - 1], v_min=th.v_min, v_max=th.v_max, a_max=th.a_max,
                  ax=ax)

    return draw


def _fig_4_13(res: Result, ax: Any = None):
    r, th = _RhcRun.from_data(res.data), _Threats.from_data(res.data)
    return plots.fig_4_13(r.positions, r.solve_time, dt=float(r.t[1]), centres=th.centres, ranges=th.ranges,
                          box_scale=th.box_scale, ax=ax)


def _fig_4_14(res: Result, ax: Any = None):
    r = _RhcRun.from_data(res.data)
    return plots.fig_4_14(r.step_t, r.solve_time, r.rescue, step_dt=_Threats.from_data(res.data).step_dt, ax=ax)


def _fig_4_15(res: Result, ax: Any = None):
    return plots.fig_4_15(_RhcRun.from_data(res.data).solve_time, ax=ax)


def _fig_4_16(res: Result, ax: Any = None):
    r = _RhcRun.from_data(res.data)
    return plots.fig_4_16(r.t[1:], r.turn_rates, ax=ax)


def _distances_adapter(fn: Any, prefix: str) -> Any:
    def draw(res: Result, ax: Any = None):
        r = _RhcRun.from_data(res.data, prefix)
        return fn(r.t, r.pair_distance, d_col=_Threats.from_data(res.data).d_col, ax=ax)

    return draw


_EX_4_11_FIGURES = {
    "fig_4_9": _map_adapter(plots.fig_4_9, "", boxes=True),
    **{f"fig_4_{10 + k}": _speed_accel_adapter(getattr(plots, f"fig_4_{10 + k}"), k) for k in range(3)},
    "fig_4_13": _fig_4_13, "fig_4_14": _fig_4_14, "fig_4_15": _fig_4_15, "fig_4_16": _fig_4_16,
    "fig_4_distances": _distances_adapter(plots.fig_4_distances, ""),
    "fig_4_9_cost_to_go": _map_adapter(plots.fig_4_9_cost_to_go, "ctg_", boxes=True),
    "fig_4_9_basin": _map_adapter(plots.fig_4_9_basin, "", boxes=True, basin=True),
}


@dataclass(frozen=True)
class _RandomStudy:
    """The per-scenario arrays of ex-4.12's random scenarios (printed cost)."""

    peak_time: np.ndarray
    total_time: np.ndarray
    avg_risk: np.ndarray
    flight_time: np.ndarray
    reached: np.ndarray

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> "_RandomStudy":
        return cls(np.asarray(data["peak_time"]), np.asarray(data["total_time"]), np.asarray(data["avg_risk"]),
                   np.asarray(data["flight_time"]), np.asarray(data["reached"]).astype(bool))


def _fig_4_18(res: Result, ax: Any = None):
    s = _RandomStudy.from_data(res.data)
    return plots.fig_4_18(s.peak_time, s.total_time, time_limit=_Threats.from_data(res.data).time_limit, ax=ax)


def _fig_4_19(res: Result, ax: Any = None):
    s = _RandomStudy.from_data(res.data)
    return plots.fig_4_19(s.avg_risk, s.flight_time, s.reached, ax=ax)


_EX_4_12_FIGURES = {"fig_4_18": _fig_4_18, "fig_4_19": _fig_4_19,
                    "fig_4_20": _map_adapter(plots.fig_4_20, "mv_", boxes=False),
                    "fig_4_21": _distances_adapter(plots.fig_4_21, "mv_"),
                    "fig_4_20_cost_to_go": _map_adapter(plots.fig_4_20_cost_to_go, "mv_ctg_", boxes=False)}


@register("ex-4.9", "Example 1: fixed-horizon MILP around one and three boxes (4.9, figs. 4.1-4.7)", page="milp",
          figures=_EX_4_9_FIGURES)
def ex_4_9(profile: str) -> Result:
    quick = profile == "quick"
    dt = 2.0 if quick else 1.0
    n = (lambda N: int(round(N / dt)))
    nodes = EX1_NODE_LIMIT
    tasks = [("plan", 1, n(120), dt, None, nodes), ("plan", 1, n(130), dt, None, nodes),
             ("search", 1, n(130), dt, None, nodes)]
    if not quick:
        tasks = [("plan", 3, n(155), dt, None, nodes), ("search", 3, n(155), dt, None, nodes)] + tasks + \
                [("plan", 1, n(130), dt, "below", nodes), ("plan", 1, n(130), dt, "above", nodes),
                 ("formulations", 1, 60, 2.0, None, nodes)]
    res = pmap(_ex1_task, tasks, workers() if not quick else 1)
    rows: list[dict[str, Any]] = []
    data: dict[str, Any] = {"v_max": 300.0, "a_max": 10.0}
    names = {(1, n(120)): "one120", (1, n(130)): "one130", (3, n(155)): "three"}
    for r in res:
        case = "one box" if r["boxes"] == 1 else "three boxes"
        if r["kind"] == "plan" and r["force"] is None:
            thesis = EX1_THESIS.get((case, int(round(r["N"] * dt))), {})
            row = {"case": case, "N": r["N"], "dt": dt, "reached": r["reached"], "reached_thesis": thesis.get("reached"),
                   "cost": r["cost"], "cost_thesis": thesis.get("cost"), "solve_time": r["solve_time"],
                   "solve_time_thesis": thesis.get("solve_time"), "status": r["status"],
                   "side": _side(r["path"]) if "path" in r else None, "final_distance_km": r["final_distance"],
                   "nodes": r["nodes"]}
            if thesis.get("solve_time"):
                row["speedup"] = thesis["solve_time"] / max(r["solve_time"], 1e-9)
            if "speed_at_goal" in thesis:
                k = r["reach_step"]
                row["speed_at_goal"] = float(r["speed"][k]) if k >= 0 else None
                row["speed_at_goal_thesis"] = thesis["speed_at_goal"]
            rows.append(row)
            key = names[(r["boxes"], r["N"])]
            sc = example_1(r["boxes"])
            data[f"{key}_N"] = r["N"]
            data[f"{key}_dt"] = dt
            data[f"{key}_path"] = r.get("path", np.zeros((0, 2)))
            data[f"{key}_speed"] = r.get("speed", np.zeros(0))
            data[f"{key}_accel"] = r.get("accel", np.zeros(0))
            data[f"{key}_rects"] = threat_rects(sc)
            data[f"{key}_centres"] = np.array([t.position[:2] for t in sc.threats])
            data[f"{key}_ranges"] = np.array([t.range for t in sc.threats])
            data[f"{key}_goal"] = np.array(sc.vehicles[0].goal[:2])
        elif r["kind"] == "formulations":
            for f in r["runs"]:
                rows.append({"case": f"formulations, one box, N = {r['N']} x {r['dt']:g} s",
                             "method": f["method"], "omega": f["omega"], "presolve": f["presolve"],
                             "status": f["status"], "cost": f["cost"], "solve_time": f["solve_time"],
                             "nodes": f["nodes"], "n_binary": f["n_binary"],
                             "max_penetration_m": f["max_penetration_m"]})
        elif r["kind"] == "plan":
            rows.append({"case": case, "N": r["N"], "dt": dt, "side": f"forced {r['force']}", "cost": r["cost"],
                         "status": r["status"], "solve_time": r["solve_time"]})
        else:
            rows.append({"case": case, "dt": dt, "N_min": r["N_min"], "N_min_thesis": EX1_NMIN_THESIS[case],
                         "proven": r["proven"], "solve_time": r["search_time"],
                         "trials": "; ".join(f"N={t['N']}: {t['status']}" for t in r["trials"])})
    data["node_limit"] = EX1_NODE_LIMIT
    notes = [
        "The cost weights q = (1, 1, 0, 0), r = (1, 1) and p = (100, 100, 0, 0) are inferred: the thesis does not print "
        "them for Example 1 (derivation verdict '4.9 (Example 1, costs)').",
        "N_min is the exact minimum horizon of the constraints (bisection with feasibility MILPs), not the first "
        "horizon that worked when the thesis increased N by hand.",
        "Which side of the box an unforced plan passes is a tie broken by the solver: Example 1 is mirror-symmetric "
        "about y = 14 km.",
    ]
    if quick:
        notes.insert(0, "Quick profile: one box only, with 2 s steps (N halved) instead of 1 s, so the rows only "
                        "approximate the thesis; the three-box case (figs. 4.5-4.7) is solved in the full profile.")
    else:
        notes.append("The formulation rows use the all-ones weights of Table 4.1, not the inferred weights of the "
                     "other rows.")
    cost_rows = [r for r in rows if r.get("cost_thesis") and r.get("cost") is not None]
    dev = max((abs(r["cost"] / r["cost_thesis"] - 1.0) for r in cost_rows), default=float("nan"))
    cause = (f"costs within a relative {dev:.1e} of the printed ones with the weights q = (1, 1, 0, 0), r = (1, 1), "
             "p = (100, 100, 0, 0), which the thesis does not print for Example 1 (inferred: they reproduce all three "
             "printed costs and the speed at the goal)"
             + ("; quick profile: 2 s steps" if quick else ""))
    return Result("ex-4.9", "Example 1: fixed-horizon MILP around one and three boxes (4.9, figs. 4.1-4.7)", rows,
                  notes=notes, status="approximate", cause=cause, data=data)


# -- Example 2 and the receding horizon -----------------------------------------------------------------
def _pair_distances(res: RhcResult) -> np.ndarray:
    P = res.positions
    pairs = [(i, j) for i in range(P.shape[0]) for j in range(i + 1, P.shape[0])]
    D = [np.where(res.active[i] | res.active[j], np.hypot(*(P[i] - P[j]).T), np.nan) for i, j in pairs]
    return np.array(D).reshape(len(pairs), -1)


def _rhc_data(res: RhcResult, prefix: str = "") -> dict[str, Any]:
    st = res.step_status
    return {
        prefix + "t": res.t, prefix + "positions": res.positions, prefix + "active": res.active,
        prefix + "speeds": res.speeds(), prefix + "accels": res.accelerations(), prefix + "turn_rates": res.turn_rates(),
        prefix + "solve_time": res.solve_times, prefix + "step_t": np.array([s.t for s in res.steps]),
        prefix + "rescue": np.array([s == "rescue" for s in st]), prefix + "pair_distance": _pair_distances(res),
    }


def _end_basins(sc: Any, res: RhcResult, rects: np.ndarray) -> list[Any]:
    """The 1-norm basin (:func:`uavtraj.milp.one_norm_basin`) of each UAV's last position."""
    return [one_norm_basin(res.positions[k, -1], v.goal[:2], rects) for k, v in enumerate(sc.vehicles)]


def _basin_columns(b: Any) -> dict[str, Any]:
    """Where a UAV ended, in the landscape of the printed 1-norm, from its basin ``b``.

    ``climb_km``: how far the 1-norm must rise from there before the goal can be reached;
    ``basin_floor_km``, ``basin_pass_km``: the floor and pass level of its basin (None when it is in none).
    """
    inside = b.climb > 0.0
    return {"climb_km": b.climb, "basin_floor_km": b.floor if inside else None,
            "basin_pass_km": b.level if inside and np.isfinite(b.level) else None}


def _ex2_rows(sc: Any, res: RhcResult, variant: str, suffix: str, basins: list[Any],
              look_ahead: float) -> list[dict[str, Any]]:
    """Per-UAV rows and the summary row of an Example 2 run; ``vehicle`` gets ``suffix``.

    ``basins`` are the UAVs' end basins (:func:`_end_basins`) and ``look_ahead`` the distance
    a plan can fly (``v_max N dt``) [km], for the basin columns.
    """
    rows: list[dict[str, Any]] = []
    for k, v in enumerate(sc.vehicles):
        ft, ct = EX2_THESIS[v.name]
        end = res.positions[k, -1]
        rows.append({"vehicle": v.name + suffix, "variant": variant, "reached": bool(res.reached[k]),
                     "flight_time": float(res.flight_time[k]), "flight_time_thesis": ft,
                     "compute_time": _compute_until(res, k), "compute_time_thesis": ct,
                     "path_length_km": float(res.path_length()[k]),
                     "final_distance_km": float(np.hypot(*(end - np.asarray(v.goal[:2])))),
                     **_basin_columns(basins[k]), "look_ahead_km": look_ahead})
    st = res.solve_times
    D = _pair_distances(res)
    total = float(st.sum())
    flight = float(np.nanmax(res.flight_time))
    rows.append({"vehicle": "all" + suffix, "variant": variant, "steps": len(res.steps),
                 "step_time_p50": float(np.median(st)), "step_time_p95": float(np.percentile(st, 95)),
                 "step_time_max": float(st.max()), "step_time_max_thesis": EX2_MAX_STEP_THESIS,
                 "compute_time": total, "compute_time_thesis": 27844.0,
                 "flight_time": flight, "flight_time_thesis": 1286.0, "compute_per_flight_second": total / flight,
                 "compute_per_flight_second_thesis": 27844.0 / 1286.0,
                 "optimal_steps": res.counts()["optimal"], "node_limit_steps": res.counts()["node_limit"],
                 "rescue_steps": res.counts()["rescue"], "time_limit_steps": res.counts()["time_limit"],
                 "min_pair_distance_km": float(np.nanmin(D)), "min_pair_distance_flying_km": _min_flying(res),
                 "max_penetration_km": max(s.violation for s in res.steps)})
    return rows


def _min_flying(res: RhcResult) -> float | None:
    """Smallest distance [km] between two UAVs while both fly (an arrived UAV waits at its goal)."""
    c = closest_approach(res.positions, res.active, res.t)
    return None if c is None else c.distance


def _closest(sc: Any, res: RhcResult) -> dict[str, Any] | None:
    """The closest approach of two flying UAVs of ``res`` (:func:`uavtraj.milp.closest_approach`) for the page.

    Keys: ``distance`` [km], ``pair`` (the two names), ``time`` [s], ``steps_before`` and
    ``rescues_before`` (of the steps that led to it, those that flew the safe rescue), and
    ``d_col``, the collision distance [km]; None when no two UAVs fly together.
    """
    c = closest_approach(res.positions, res.active, res.t, res.step_status == "rescue")
    if c is None:
        return None
    names = [sc.vehicles[k].name for k in res.vehicles]
    return jsonable({"distance": c.distance, "pair": [names[c.pair[0]], names[c.pair[1]]], "time": c.time,
                     "steps_before": c.steps_before, "rescues_before": c.rescues_before,
                     "d_col": res.config.d_col[0]})


def _held(res: RhcResult, ends: list[Any]) -> list[int]:
    """The UAVs that did not arrive and end in a basin (``ends`` from :func:`_end_basins`)."""
    return [k for k, b in enumerate(ends) if b.climb > 0.0 and not res.reached[k]]


def _deepest(ends: list[Any], held: list[int]) -> Any:
    """The deepest of the basins ``ends[k]`` of the held UAVs ``k``."""
    return ends[max(held, key=lambda k: ends[k].depth)]


def _basin_data(ends: list[Any], held: list[int]) -> dict[str, Any]:
    """Figure data of the deepest basin a UAV is held in (every second grid node)."""
    b = _deepest(ends, held)
    return {"basin_xs": b.xs[::2], "basin_ys": b.ys[::2], "basin_mask": b.mask[::2, ::2],
            "basin_floor_point": b.floor_point, "basin_floor": b.floor, "basin_level": b.level,
            "basin_passes": b.passes}


def _trap_numbers(sc: Any, trap: BasinTrap, names: list[str], horizon_s: float) -> dict[str, Any]:
    """The numbers of a :class:`uavtraj.milp.BasinTrap` the page states, as JSON values.

    ``names`` are the names of the run's vehicles (``trap.held`` indexes them) and
    ``horizon_s`` the plan's duration ``N dt`` [s]; ``start_phi`` holds the 1-norm of every
    vehicle of ``sc`` at its start [km] and ``uturn_s`` the U-turn time of its first
    vehicle at minimum speed [s].
    """
    goal = np.asarray(sc.vehicles[0].goal[:2])
    b, lead = trap.basin, sc.vehicles[0]
    return jsonable({
        "held": [names[k] for k in trap.held], "climbs": trap.climbs, "entry_times": trap.entry_times,
        "floor": b.floor, "floor_point": b.floor_point, "level": b.level, "passes": b.passes, "depth": b.depth,
        "closed_level": trap.closed_level, "through_seams": trap.through_seams, "depth_ratio": trap.depth_ratio,
        "look_ahead": trap.look_ahead, "horizon_s": horizon_s, "resolution": trap.resolution,
        "start_phi": one_norm_distance([v.start[:2] for v in sc.vehicles], goal),
        "uturn_s": u_turn_time(lead.v_min, turn_accel_limit(lead)),
    })


def _alone_erratum(sc: Any, alone: RhcResult, rects: np.ndarray, look: float,
                   ctg_arrived: bool) -> tuple[BasinTrap, dict[str, Any], str, str] | None:
    """The basin, figure data, status and cause when the fleet left the basin but UAV1 ``alone`` did not.

    The fleet's steps stop at the node budget with plans not proven optimal; ``alone`` solves
    every step to its gap, so its basin is the one the printed cost holds exact plans in.
    None when UAV1 alone arrived or ends in no basin.
    """
    end = one_norm_basin(alone.positions[0, -1], sc.vehicles[0].goal[:2], rects)
    trap = basin_trap(alone.positions, alone.t, alone.reached, sc.vehicles[0].goal[:2], rects, look, ends=[end])
    if trap is None:
        return None
    cause = (f"the printed 1-norm cost (4.8.29) holds UAV1, each step solved to its gap, in a basin {end.depth:.1f} km "
             f"deep against a {look:g} km look-ahead (certificate: uavtraj.milp.one_norm_basin; derivation verdict "
             "'4.11 (Example 2, fig. 4.9)')" + ("; with the cost-to-go all three arrive" if ctg_arrived else ""))
    return trap, _basin_data([end], [0]), "erratum", cause


def _frozen_basin(sc: Any, res: RhcResult, cfg: RhcConfig) -> dict[str, Any] | None:
    """The 1-norm basin of the dynamic boxes as they stand for a line of sight along x (Example 2's y = 100 km).

    The boxes are frozen as the axis-aligned squares of half-width ``dynamic_scale R``; the
    numbers of :func:`_trap_numbers` and ``dynamic_scale``, or None when the UAVs that did
    not arrive end in no basin among them.
    """
    rects = threat_rects(sc, cfg.dynamic_scale)
    look = max(v.v_max for v in sc.vehicles) * cfg.horizon * cfg.dt / 1000.0
    trap = basin_trap(res.positions, res.t, res.reached, sc.vehicles[0].goal[:2], rects, look)
    if trap is None:
        return None
    names = [sc.vehicles[k].name for k in res.vehicles]
    return {**_trap_numbers(sc, trap, names, cfg.horizon * cfg.dt), "dynamic_scale": cfg.dynamic_scale}


def _ex2_task(task: tuple) -> RhcResult:
    """One run of ex-4.11: ``("fleet", config)``, the three UAVs, or ``("alone", config)``, UAV1 alone."""
    kind, cfg = task
    return plan_receding(example_2(), cfg, vehicles=[0] if kind == "alone" else None)


def _alone_row(sc: Any, res: RhcResult, rects: np.ndarray) -> dict[str, Any]:
    """The row of UAV1 flown alone: arrival, how each step ended, and the range of phi once in the basin."""
    v = sc.vehicles[0]
    goal = np.asarray(v.goal[:2])
    n = int(np.count_nonzero(res.active[0])) + 1
    phi = np.abs(res.positions[0, :n] - goal).sum(axis=1)
    end = one_norm_basin(res.positions[0, -1], goal, rects)
    inside = np.flatnonzero(phi < end.level) if np.isfinite(end.level) else np.array([], dtype=int)
    c = res.counts()
    return {"vehicle": v.name + " (alone)", "variant": "printed cost, alone, each step to its gap",
            "reached": bool(res.reached[0]), "flight_time": float(res.flight_time[0]),
            "final_distance_km": float(np.hypot(*(res.positions[0, -1] - goal))),
            **_basin_columns(end),
            "steps": len(res.steps), "optimal_steps": c["optimal"], "node_limit_steps": c["node_limit"],
            "time_limit_steps": c["time_limit"], "rescue_steps": c["rescue"], "step_time_max": float(res.solve_times.max()),
            "compute_time": float(res.solve_times.sum()),
            "start_phi_km": float(np.abs(np.asarray(v.start[:2]) - goal).sum()),
            "basin_entry_time": float(res.t[inside[0]]) if inside.size else None,
            "phi_min_in_basin_km": float(phi[inside[0]:].min()) if inside.size else None,
            "phi_max_in_basin_km": float(phi[inside[0]:].max()) if inside.size else None}


def _compute_until(res: RhcResult, k: int) -> float:
    """Computation time [s] spent until vehicle ``k`` arrived (or the end)."""
    t_end = res.arrival_time[k] if res.reached[k] else np.inf
    return float(sum(s.solve_time for s in res.steps if s.t < t_end))


@register("ex-4.11", "Example 2: receding-horizon MILP for three UAVs (4.11, figs. 4.9-4.16)", page="milp",
          figures=_EX_4_11_FIGURES, heavy=True)
def ex_4_11(profile: str) -> Result:
    quick = profile == "quick"
    if quick:
        cfg = RhcConfig.table_4_1(dt=2.0, horizon=5, max_time=400.0, node_limit=EX2_NODE_LIMIT, stall_time=None)
    else:   # 1500 s: the thesis' slowest UAV took 1286 s
        cfg = RhcConfig.table_4_1(max_time=EX2_MAX_TIME, node_limit=EX2_NODE_LIMIT, stall_time=None)
    sc = example_2()
    # beyond the thesis: the same run with the visibility-graph cost-to-go, long enough to arrive; and
    # UAV1 alone with the printed cost, every step solved by HiGHS to its gap (no other UAV, no budget)
    ctg_cfg = replace(cfg, cost_to_go="visibility", max_time=EX2_MAX_TIME)
    alone_cfg = replace(cfg, node_limit=None, method="highs")
    res, alone, ctg = pmap(_ex2_task, [("fleet", cfg), ("alone", alone_cfg), ("fleet", ctg_cfg)], workers())
    rects = threat_rects(sc, cfg.box_scale)
    look = max(v.v_max for v in sc.vehicles) * cfg.horizon * cfg.dt / 1000.0   # [km] a plan can fly
    ends = _end_basins(sc, res, rects)
    rows = (_ex2_rows(sc, res, "printed cost", "", ends, look)
            + _ex2_rows(sc, ctg, "cost-to-go", " (cost-to-go)", _end_basins(sc, ctg, rects), look)
            + [_alone_row(sc, alone, rects)])
    data = _rhc_data(res)
    data.update(_rhc_data(ctg, prefix="ctg_"))
    data["ctg_aims"] = ctg.aims
    data.update({"centres": np.array([t.position[:2] for t in sc.threats]),
                 "ranges": np.array([t.range for t in sc.threats]), "goal": np.array(sc.vehicles[0].goal[:2]),
                 "box_scale": cfg.box_scale, "v_min": 100.0, "v_max": 300.0, "a_max": 10.0,
                 "step_dt": cfg.dt, "d_col": cfg.d_col[0]})
    data.update({"max_time": cfg.max_time, "node_limit": cfg.node_limit, "gap_per_step": cfg.gap_per_step,
                 "ctg_margin": ctg_cfg.ctg_margin, "closest": _closest(sc, res)})
    notes = [
        f"Each step's MILP stops at a certified absolute gap of {cfg.gap_per_step:g} cost units per horizon step or "
        f"after {cfg.node_limit} node LPs, a work budget in place of the thesis' unlimited CPLEX, so a step in "
        "node_limit_steps flies a plan not proven optimal.",
        "Row 'UAV1 (alone)' flies UAV1 without the other UAVs, each step solved by HiGHS to its gap with no budget.",
        "climb_km, basin_floor_km and basin_pass_km are computed on a 0.25 km grid (uavtraj.milp.one_norm_basin), "
        "on which a gap between boxes narrower than the grid is closed, so a pass level is an upper bound.",
        "The thesis' trajectories (fig. 4.9) are not printed as numbers; they are compared as behaviour "
        "(who arrives, how fast the planning is), not digit by digit.",
    ]
    status, cause = "approximate", ("every UAV arrives, the flight times are compared as behaviour: the thesis' "
                                    "trajectories are not printed as numbers")
    if not bool(np.all(res.reached)):
        status, cause = "differs", f"{int(np.count_nonzero(~res.reached))} of 3 UAVs do not arrive with the printed cost"
        names = [v.name for v in sc.vehicles]
        trap = basin_trap(res.positions, res.t, res.reached, sc.vehicles[0].goal[:2], rects, look, ends=ends)
        held = [] if trap is None else list(trap.held)
        if held:
            data["trap"] = {"subject": "fleet", **_trap_numbers(sc, trap, names, cfg.horizon * cfg.dt)}
            data.update(_basin_data(ends, held))
            deep = _deepest(ends, held)
            status, cause = "erratum", (
                f"the printed 1-norm cost (4.8.29) holds the UAVs in a basin {deep.depth:.1f} km deep against a "
                f"{look:g} km look-ahead (certificate: uavtraj.milp.one_norm_basin; derivation verdict '4.11 (Example "
                "2, fig. 4.9)')" + ("; with the cost-to-go they arrive" if bool(np.all(ctg.reached)) else ""))
        if not held:
            found = _alone_erratum(sc, alone, rects, look, bool(np.all(ctg.reached)))
            if found is not None:
                trap, basin, status, cause = found
                data["trap"] = {"subject": "alone", **_trap_numbers(sc, trap, names[:1], cfg.horizon * cfg.dt)}
                data.update(basin)
    close = data["closest"]
    if close is not None and close["distance"] < close["d_col"]:
        notes.append(f"Two flying UAVs came {close['distance']:.2f} km apart, inside the {close['d_col']:g} km "
                     "collision distance, where the soft collision constraint (4.4.11) was violated.")
    if quick:
        notes.insert(0, "Quick profile: 2 s steps with a 5-step horizon (the same 10 s look-ahead).")
    return Result("ex-4.11", "Example 2: receding-horizon MILP for three UAVs (4.11, figs. 4.9-4.16)", rows, notes=notes,
                  status=status, cause=cause, data=data)


def _dynamic_task(task: tuple) -> dict:
    seed_index, seed, dt, max_time, nodes, ctg = task
    sc = random_scenarios("dynamic", seed_index + 1, seed)[seed_index]
    cfg = RhcConfig.table_4_2(dt=dt, max_time=max_time, stall_time=None, node_limit=nodes, cost_to_go=ctg)
    res = plan_receding(sc, cfg)
    z = sc.vehicles[0].start[2]
    n = int(np.count_nonzero(res.active[0])) + 1
    risk = overall_risk(res.positions[0, :n], sc, altitude=z)
    st = res.solve_times
    out = {"reached": bool(res.reached[0]), "flight_time": float(res.flight_time[0]), "peak_time": float(st.max()),
           "total_time": float(st.sum()), "avg_risk": float(np.mean(risk)), "peak_risk": float(np.max(risk)),
           "path_length": float(res.path_length()[0]), "rescue": res.counts()["rescue"],
           "node_limit_steps": res.counts()["node_limit"], "time_limit_steps": res.counts()["time_limit"],
           "steps": len(res.steps),
           "max_penetration": max(s.violation for s in res.steps)}
    out.update(_end_drift(sc, cfg, res, n) if not res.reached[0] else
               {"drift_proved": False, "drift_no_plan_nearer": False, "drift_turned_away_by_rewards": False})
    return out


def _end_drift(sc: Any, cfg: RhcConfig, res: RhcResult, n: int) -> dict[str, bool]:
    """What the step does at the end of a run that did not arrive, proved at two consecutive steps flown from
    its last state (:func:`uavtraj.milp.drift_certificate`)."""
    P, t = res.positions[0, :n], np.asarray(res.t[:n], dtype=float)
    try:
        st, tk = path_state(P, t)
        kn = known_along(sc, cfg, P, t)
        certs = [drift_certificate(sc, cfg, st, t=tk, known=kn, settle=k) for k in (40, 41)]
    except ScenarioError:   # a run too short to read a state from, or one that arrives while settling
        return {"drift_proved": False, "drift_no_plan_nearer": False, "drift_turned_away_by_rewards": False}
    return {"drift_proved": all(c.proved for c in certs), "drift_no_plan_nearer": all(c.no_plan_nearer for c in certs),
            "drift_turned_away_by_rewards": any(c.turned_away_by_rewards for c in certs)}


def _ex12_task(task: tuple) -> Any:
    """One task of ex-4.12: a random scenario (:func:`_dynamic_task`) or ``("three", config)``, Example 2's UAVs."""
    if task[0] == "three":
        return plan_receding(example_2(), task[1])
    return _dynamic_task(task)


def _dynamic_arrays(res: list[dict]) -> dict[str, np.ndarray]:
    """The per-scenario records of :func:`_dynamic_task` as one array per quantity."""
    return {k: np.array([r[k] for r in res]) for k in res[0]}


def _dynamic_summary(a: dict[str, np.ndarray]) -> dict[str, Any]:
    """One ex-4.12 row from the per-scenario arrays: success rate, computation, risk, flight time."""
    ok = a["reached"].astype(bool)
    return {
        "scenarios": int(ok.size), "scenarios_thesis": 100, "success": int(ok.sum()),
        "success_thesis": round(100 * EX12_SUCCESS_THESIS),
        "success_rate": float(ok.mean()), "success_rate_thesis": EX12_SUCCESS_THESIS,
        "peak_step_time": float(a["peak_time"].max()), "peak_step_time_thesis": EX12_TIME_LIMIT,
        "steps_over_limit": int(a["node_limit_steps"].sum() + a["time_limit_steps"].sum()),
        "node_limit_steps": int(a["node_limit_steps"].sum()), "rescue_steps": int(a["rescue"].sum()),
        "total_time_median": float(np.median(a["total_time"])), "total_time_max": float(a["total_time"].max()),
        "avg_risk_median": float(np.median(a["avg_risk"])), "avg_risk_max": float(a["avg_risk"].max()),
        "avg_risk_max_thesis": 0.16,
        "flight_time_median": float(np.median(a["flight_time"][ok])) if ok.any() else None,
        "max_penetration_km": float(a["max_penetration"].max()),
        # the runs that did not arrive whose end the drift certificate proves, and those among them whose step
        # turns back once its stopping rule is measured without the rewards' constant of eq. 4.12.37
        "failures_proved": int(np.sum(a["drift_proved"] & ~ok)),
        "failures_turned_away_by_rewards": int(np.sum(a["drift_proved"] & a["drift_turned_away_by_rewards"] & ~ok)),
    }


@register("ex-4.12", "Dynamic boundaries: 100 random scenarios and three UAVs (4.12, figs. 4.18-4.21)", page="milp",
          figures=_EX_4_12_FIGURES,
          heavy=True)
def ex_4_12(profile: str) -> Result:
    quick = profile == "quick"
    n, dt = (5, 5.0) if quick else (100, 1.0)
    seed = 0
    nodes = EX12_NODE_LIMIT
    # three loitering UAVs make hard MILPs (node-budget and rescue steps): 2000 s, which is also what the
    # cost-to-go needs
    mv_cfg = RhcConfig.table_4_2(dt=5.0, horizon=5, max_time=300.0 if quick else 2000.0, stall_time=None,
                                 node_limit=nodes)
    # the two three-UAV runs are the longest tasks: first into the pool, the random scenarios fill in around them
    tasks: list[tuple] = [("three", mv_cfg), ("three", replace(mv_cfg, cost_to_go="visibility"))]
    tasks += [(i, seed, dt, EX12_MAX_TIME, nodes, ctg) for ctg in ("none", "visibility") for i in range(n)]
    t0 = time.perf_counter()
    mv, ctg, *res_all = pmap(_ex12_task, tasks, workers())
    wall = time.perf_counter() - t0
    arr = _dynamic_arrays(res_all[:n])
    ctg_arr = _dynamic_arrays(res_all[n:])
    rows: list[dict[str, Any]] = [
        {"case": f"{n} random scenarios", "variant": "printed cost", **_dynamic_summary(arr), "wall_time": wall},
        {"case": f"{n} random scenarios (cost-to-go)", "variant": "cost-to-go", **_dynamic_summary(ctg_arr)},
    ]
    # the multi-vehicle case: Example 2 with dynamic boundaries, horizon 5 x 5 s
    sc = example_2()
    D = _pair_distances(mv)
    for k, v in enumerate(sc.vehicles):
        rows.append({"case": f"three UAVs, {v.name}", "reached": bool(mv.reached[k]),
                     "flight_time": float(mv.flight_time[k]), "path_length_km": float(mv.path_length()[k])})
    rows.append({"case": "three UAVs", "min_pair_distance_km": float(np.nanmin(D)),
                 "max_penetration_km": max(s.violation for s in mv.steps), "step_time_max": float(mv.solve_times.max()),
                 "compute_time": float(mv.solve_times.sum()), "flight_time": float(np.nanmax(mv.flight_time)),
                 "steps": len(mv.steps), "optimal_steps": mv.counts()["optimal"],
                 "node_limit_steps": mv.counts()["node_limit"], "rescue_steps": mv.counts()["rescue"],
                 "time_limit_steps": mv.counts()["time_limit"]})
    # beyond the thesis: the same with the visibility-graph cost-to-go
    for k, v in enumerate(sc.vehicles):
        rows.append({"case": f"three UAVs (cost-to-go), {v.name}", "variant": "cost-to-go",
                     "reached": bool(ctg.reached[k]), "flight_time": float(ctg.flight_time[k]),
                     "path_length_km": float(ctg.path_length()[k])})
    rows.append({"case": "three UAVs (cost-to-go)", "variant": "cost-to-go",
                 "min_pair_distance_flying_km": _min_flying(ctg),
                 "max_penetration_km": max(s.violation for s in ctg.steps), "step_time_max": float(ctg.solve_times.max()),
                 "compute_time": float(ctg.solve_times.sum()), "flight_time": float(np.nanmax(ctg.flight_time)),
                 "steps": len(ctg.steps), "optimal_steps": ctg.counts()["optimal"],
                 "node_limit_steps": ctg.counts()["node_limit"], "rescue_steps": ctg.counts()["rescue"],
                 "time_limit_steps": ctg.counts()["time_limit"]})
    data: dict[str, Any] = {k: v for k, v in arr.items()}
    data.update({f"ctg_{k}": v for k, v in ctg_arr.items()})
    data.update(_rhc_data(mv, prefix="mv_"))
    data.update(_rhc_data(ctg, prefix="mv_ctg_"))
    data.update({"centres": np.array([t.position[:2] for t in sc.threats]), "ranges": np.array([t.range for t in sc.threats]),
                 "goal": np.array(sc.vehicles[0].goal[:2]), "time_limit": EX12_TIME_LIMIT, "d_col": 1.0})
    late = late_arrivals(arr["reached"], arr["flight_time"], EX12_LATE_AFTER)
    data.update({"max_time": EX12_MAX_TIME, "node_limit": nodes, "gap_per_step": mv_cfg.gap_per_step,
                 "mv_max_time": mv_cfg.max_time,
                 "mv_node_limit": mv_cfg.node_limit, "mv_closest": _closest(sc, mv),
                 "late": {"after": EX12_LATE_AFTER, "flight_times": jsonable(arr["flight_time"][late])}})
    if not bool(np.all(mv.reached)):
        data["frozen"] = _frozen_basin(sc, mv, mv_cfg)
    notes = [
        "The thesis' random scenarios are not printed: these are seeded draws of the same generator "
        "(uavtraj.scenario.random_scenarios('dynamic', n, 0)), a different sample of the same distribution.",
        f"A UAV is never stopped for lack of progress: a scenario fails only when its UAV has not arrived after "
        f"{EX12_MAX_TIME:g} s of flight.",
        f"Each step stops after {nodes} node LPs or at a certified gap in place of the thesis' 1.5 s of CPLEX real "
        "time, so steps_over_limit counts the steps stopped by that budget, not by a clock.",
        "Average risk is the chapter-5 overall risk (eq. 5.2.7, library default RiskModel) averaged over the flown "
        "samples at 2 km altitude.",
    ]
    close = data["mv_closest"]
    if close is not None and close["distance"] < close["d_col"]:
        notes.append(f"Two of the three UAVs with dynamic boundaries came {close['distance']:.2f} km apart, inside "
                     f"the {close['d_col']:g} km collision distance, where the soft collision constraint (4.4.11) was "
                     "violated.")
    if quick:
        notes.insert(0, "Quick profile: 5 scenarios with 5 s steps, three UAVs for 300 s only "
                        "(the full profile: 100 scenarios, 1 s steps).")
    # the printed success rate (99 of 100) is of the printed cost; the rule tests our count like table 6.2's
    data["printed_success"] = {"printed cost": round(100 * EX12_SUCCESS_THESIS)}
    notes.append("Status: the success count of the printed cost is within the scatter of another draw of scenarios "
                 "when Fisher's exact test of ours (k of n) against the printed (99 of 100) does not reject equal "
                 "success rates at the 0.05 level, the rule of table 6.2.")
    res = Result("ex-4.12", "Dynamic boundaries: 100 random scenarios and three UAVs (4.12, figs. 4.18-4.21)", rows,
                 notes=notes, data=data)
    return res.set_status(*rule_status("ex-4.12", res))
