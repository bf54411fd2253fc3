"""Chapter 5.3-5.7: probabilistic local minimisation (figs. 5.6-5.15, Table 5.2, figs. 5.20-5.30).

The thesis does not print every input of these runs.  Our choices, used throughout:

* risk model: the library's default :class:`~uavtraj.risk.RiskModel` -- the printed
  softness of the 65 km SAM of fig. 5.2 (sk1 = 12, sk2 = 2.4 km, sk3 = 0.1 rad) scaled to
  each SAM's range, and a lower coverage angle gamma = 0 (flat earth, radars see down to
  the horizon).  With it every SAM of Table 5.1 has the 0.1 ... 0.9 contours the text of
  5.4 describes at 10 km altitude (with the unscaled 12 km softness a 15 km SAM never
  reaches 0.9 there);
* Table 5.2 and figs. 5.9-5.15: threshold alpha = 0.01, the smallest alpha of fig. 5.6
  (the thesis does not say which alpha it used; below 0.01 nothing changes because the
  risk is above 0.01 everywhere on these paths) and the search inputs of 5.4;
* 3D (figs. 5.14, 5.15): 8 search lines at 22.5 deg, each with the 60 deg maximum search
  angle, altitude band 0-100 km ("no restriction to maximum height"); the height cost of
  fig. 5.15 is a soft altitude band: the fuel term p_sur = softStep(h, 15 km, 1 km) and a
  crash term raised to h_cr = 5 km, s_cr = 1 km (eq. 5.2.5 with a critical height for
  this 10 km cruise);
* 5.7: the scenario, risk model and search inputs of
  :func:`uavtraj.probabilistic.scenarios.dynamic_5_7_scenario`.

Statuses are computed from the runs: Table 5.2 and figs. 5.9-5.13 are ``approximate``
when the totals are within :data:`DISTANCE_TOL` and :data:`RISK_TOL_PP` of the printed
ones (inputs unprinted) and ``differs`` otherwise; the curves without printed numbers are
``approximate`` while the thesis' claims about them hold (figs. 5.6-5.8; fig. 5.14: the
altitude of the legs, :func:`_level_claim`; fig. 5.20: the ordering of the strategies),
``differs`` when a claim fails; the pictures of which the thesis claims nothing we check
(fig. 5.15, the snapshots of figs. 5.21-5.30) are ``illustrative`` by the rule
(:mod:`uavtraj.reproduce._rules`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from ..plotting import ch5 as plots
from ..probabilistic import (
    ConstrainedParams,
    DiscParams,
    PlanResult,
    plan,
    plan_constrained,
)
from ..probabilistic.scenarios import (
    PARAMS_5_7,
    RISK_5_7,
    SNAPSHOT_MINUTES_5_7,
    TABLE_5_2_START,
    TABLE_5_2_TARGETS,
    dynamic_5_7_scenario,
    table_5_1_scenario,
    table_5_2_orders,
    table_5_2_scenario,
)
from ..risk import DEFAULT_MODEL, RiskModel, destruction_probability, overall_risk
from ..scenario import Scenario
from ._facts import rule_status
from ._registry import register
from ._result import Result

#: Thresholds of the sweep of 5.4 (figs. 5.7, 5.8).
ALPHAS = (0.001, 0.01, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0)
#: Thresholds of the paths of fig. 5.6.
FIG_5_6_ALPHAS = (0.01, 0.5, 1.0)
#: Our threshold for Table 5.2 and figs. 5.9-5.15 (not printed).
ALPHA_TABLE = 0.01
#: Table 5.2 as printed: order -> (distance covered [km], average risk [%]).
TABLE_5_2_PRINTED = {1: ("924", "19.48"), 2: ("767", "23.52"), 3: ("838", "20.45"), 4: ("914", "16.02"),
                     5: ("845", "16.85")}
#: Our height cost of fig. 5.15 (a soft altitude band 5-15 km).
HEIGHT_MODEL = RiskModel(h_sur=15.0, s_sur=1.0, h_cr=5.0, s_cr=1.0)
#: Top of the altitude band of the 3D runs [km].
ZMAX_3D = 100.0
#: Perturbations of the unprinted 5.7 inputs for the robustness count: (moving threat speed [m/s], UAV speed [m/s]).
PERTURBATIONS_5_7 = tuple((mv, v) for mv in (9.0, 10.0, 11.0, 12.0, 13.0) for v in (18.0, 20.0, 22.0))
STRATEGY_NAMES = ("PA", "HCCM", "HCIM")

_COMMON_NOTE = ("Risk model: the library default (fig. 5.2's softness scaled to each SAM's range, gamma = 0; "
                "the thesis prints neither for Table 5.1's SAMs). Search inputs as printed in 5.4: maximum "
                "lateral search angle 60 deg, lateral step 5.7 deg, path step 1 km, tolerance 2 km.")


# -- figure adapters: a result's arrays -> the arguments of uavtraj.plotting.ch5 ------------------------------
def _grid(data: dict[str, Any]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The risk grid ``(X, Y, P)`` of a result (see :func:`_risk_grid`)."""
    return np.asarray(data["X"]), np.asarray(data["Y"]), np.asarray(data["P"])


@dataclass(frozen=True)
class _ThresholdPaths:
    """Figure data of fig. 5.6: one path per threshold over the risk grid."""

    alphas: np.ndarray
    paths: tuple[np.ndarray, ...]
    risk: tuple[np.ndarray, np.ndarray, np.ndarray]

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> "_ThresholdPaths":
        a = np.asarray(data["alphas"])
        return cls(a, tuple(np.asarray(data[f"path_{i}"]) for i in range(len(a))), _grid(data))


@dataclass(frozen=True)
class _OrderPath:
    """Figure data of one visit order (figs. 5.9-5.13): path, start, targets, order and risk grid."""

    path: np.ndarray
    start: np.ndarray
    targets: np.ndarray
    order: np.ndarray
    risk: tuple[np.ndarray, np.ndarray, np.ndarray]

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> "_OrderPath":
        return cls(np.asarray(data["path"]), np.asarray(data["start"]), np.asarray(data["targets"]),
                   np.asarray(data["order"]), _grid(data))


@dataclass(frozen=True)
class _ThreeD:
    """Figure data of figs. 5.14, 5.15: the 3D and 2D paths, the threats (centres, ranges) and targets."""

    path: np.ndarray
    path_2d: np.ndarray
    centres: np.ndarray
    ranges: np.ndarray
    targets: np.ndarray

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> "_ThreeD":
        th = np.asarray(data["threats"]).reshape(-1, 3)
        return cls(np.asarray(data["path"]), np.asarray(data["path_2d"]), th[:, :2], th[:, 2],
                   np.asarray(data["targets"]))


@dataclass(frozen=True)
class _Snapshot:
    """Figure data of figs. 5.21-5.30: each strategy's path until the minute, threats, targets, risk grid."""

    paths: dict[str, np.ndarray]
    centres: np.ndarray
    ranges: np.ndarray
    targets: np.ndarray
    minute: int
    risk: tuple[np.ndarray, np.ndarray, np.ndarray]

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> "_Snapshot":
        th = np.asarray(data["threats"]).reshape(-1, 3)
        return cls({s: np.asarray(data[f"path_{s}"]) for s in STRATEGY_NAMES}, th[:, :2], th[:, 2],
                   np.asarray(data["targets"]), int(np.asarray(data["minute"])), _grid(data))


def _fig_5_6(res: Result, ax: Any = None):
    v = _ThresholdPaths.from_data(res.data)
    return plots.fig_5_6(v.paths, v.alphas, v.risk, ax=ax)


def _fig_5_7(res: Result, ax: Any = None):
    return plots.fig_5_7(np.asarray(res.data["alpha"]), np.asarray(res.data["distance"]), ax=ax)


def _fig_5_8(res: Result, ax: Any = None):
    return plots.fig_5_8(np.asarray(res.data["alpha"]), np.asarray(res.data["average_risk"]), ax=ax)


def _order_adapter(fn: Any) -> Any:
    def draw(res: Result, ax: Any = None):
        v = _OrderPath.from_data(res.data)
        return fn(v.path, v.start, v.targets, v.order, v.risk, ax=ax)

    return draw


def _three_d_adapter(fn: Any) -> Any:
    def draw(res: Result, ax: Any = None):
        v = _ThreeD.from_data(res.data)
        return fn(v.path, v.path_2d, v.centres, v.ranges, v.targets, ax=ax)

    return draw


def _fig_5_20(res: Result, ax: Any = None):
    d = res.data
    return plots.fig_5_20({s: np.asarray(d[f"t_{s}"]) for s in STRATEGY_NAMES},
                          {s: np.asarray(d[f"risk_{s}"]) for s in STRATEGY_NAMES}, ax=ax)


def _snapshot_adapter(fn: Any) -> Any:
    def draw(res: Result, ax: Any = None):
        v = _Snapshot.from_data(res.data)
        return fn(v.paths, v.centres, v.ranges, v.targets, v.minute, v.risk, ax=ax)

    return draw


def _risk_grid(scenario: Scenario, altitude: float, n: int, *, t: float = 0.0,
               model: RiskModel = DEFAULT_MODEL) -> dict[str, np.ndarray]:
    a = scenario.area
    x = np.linspace(a.xmin, a.xmax, n)
    y = np.linspace(a.ymin, a.ymax, max(2, int(round(n * a.height / a.width))))
    X, Y = np.meshgrid(x, y)
    P = overall_risk(np.stack([X, Y], axis=-1), scenario, t=t, model=model, altitude=altitude)
    return {"X": X, "Y": Y, "P": P}


def _n(profile: str) -> int:
    return 90 if profile == "quick" else 240


def _row(alpha: float, r: PlanResult) -> dict[str, Any]:
    return {"alpha": alpha, "distance": r.distance, "average_risk": r.average_risk, "waypoints": r.n_waypoints,
            "time_per_waypoint": r.time_per_waypoint, "peak_risk": r.peak_risk, "status": r.status}


# -- figs. 5.6-5.8: the threshold sweep ---------------------------------------------------------------
@lru_cache(maxsize=1)
def _sweep() -> dict[float, PlanResult]:
    sc = table_5_1_scenario()
    return {a: plan(sc, params=DiscParams(threshold=a)) for a in ALPHAS}


def _trends(runs: dict[float, PlanResult]) -> tuple[bool, bool, bool, float]:
    d = np.array([runs[a].distance for a in ALPHAS])
    rk = np.array([runs[a].average_risk for a in ALPHAS])
    sc = table_5_1_scenario()
    v = sc.vehicles[0]
    straight = float(np.linalg.norm(np.subtract(v.goal, v.start)))
    w = runs[1.0].waypoints - np.asarray(v.start)
    g = np.subtract(v.goal, v.start)
    off = np.abs(w[:, 0] * g[1] - w[:, 1] * g[0]) / straight
    return bool(np.all(np.diff(d) <= 1e-9)), bool(np.all(np.diff(rk) >= -1e-12)), bool(off.max() < 1e-9), straight


@register("fig-5.6", "Paths for thresholds alpha = 0.01, 0.5, 1 (Table 5.1 threats, 2D at 10 km)",
          page="probabilistic", group="probabilistic", figures={"fig_5_6": _fig_5_6})
def fig_5_6(profile: str) -> Result:
    runs = _sweep()
    *_, straight_ok, straight = _trends(runs)
    rows = []
    for a in FIG_5_6_ALPHAS:
        row = _row(a, runs[a])
        if a == 1.0:
            row.update(straight_line=straight_ok, straight_line_thesis=True)
        rows.append(row)
    printed = plan(table_5_1_scenario(), params=DiscParams(threshold=0.01, lateral="printed"))
    data = _risk_grid(table_5_1_scenario(), 10.0, _n(profile))
    for i, a in enumerate(FIG_5_6_ALPHAS):
        data[f"path_{i}"] = runs[a].waypoints
    data["alphas"] = np.array(FIG_5_6_ALPHAS)
    notes = [
        _COMMON_NOTE,
        f"alpha = 1 flies the straight line ({runs[1.0].distance:.1f} km; start-goal distance {straight:.1f} km, "
        f"minus the last step inside the 2 km tolerance), as the thesis states.",
        "The thesis prints no numbers for these paths; the contours it describes (0.1 outermost ... 0.9 innermost "
        "around each threat) are drawn from the same model.",
        "Step 8 as printed moves the lateral point cumulatively (x_L = x_L - r dx with r = h tan(dpsi) growing), "
        f"which reaches 82 deg off the line of sight: run that way (alpha = 0.01) the UAV ends with status "
        f"'{printed.status}' after {printed.n_waypoints} waypoints, {printed.reached_targets} of 1 target reached "
        "(it circles the goal outside the 2 km tolerance), so the printed update cannot be what produced the "
        "thesis' paths; we place the k-th point at search angle k dpsi (r = h tan(k dpsi)).",
    ]
    if straight_ok:
        status, cause = "approximate", (
            "no printed numbers: the alpha = 1 straight line is reproduced, the other paths come from our choice of "
            "the unprinted risk model (softness, gamma) with step 8 of 5.3.2 corrected (erratum verdict 5.3.2 step 8)")
    else:
        status, cause = "differs", "the alpha = 1 path is not the straight line the thesis says it is"
    return Result("fig-5.6", "Paths for thresholds alpha = 0.01, 0.5, 1 (Table 5.1 threats, 2D at 10 km)", rows,
                  notes=notes, status=status, cause=cause, data=data)


def _sweep_result(target: str, title: str, figure: str) -> Result:
    runs = _sweep()
    dec, inc, straight_ok, _ = _trends(runs)
    rows = [_row(a, runs[a]) for a in ALPHAS]
    data = {"alpha": np.array(ALPHAS), "distance": np.array([runs[a].distance for a in ALPHAS]),
            "average_risk": np.array([runs[a].average_risk for a in ALPHAS]),
            "time_per_waypoint": np.array([runs[a].time_per_waypoint for a in ALPHAS])}
    notes = [
        _COMMON_NOTE,
        f"The thesis prints the {figure} curve only (no numbers). Its claims hold here: the distance covered "
        f"{'never increases' if dec else 'does NOT decrease monotonically'} with alpha, the average risk "
        f"{'never decreases' if inc else 'does NOT increase monotonically'}, and alpha = 1 "
        f"{'gives' if straight_ok else 'does NOT give'} the straight line.",
        "average_risk is the length-weighted mean of the overall risk (eq. 5.2.7) at the waypoints; "
        "time_per_waypoint the median compute time of one waypoint [s] on this machine.",
    ]
    if dec and inc and straight_ok:
        status, cause = "approximate", (
            f"the thesis prints the {figure} curve only; its three claims (distance never increasing and average "
            "risk never decreasing with alpha, the straight line at alpha = 1) hold with our choice of the "
            "unprinted risk model")
    else:
        failed = [c for c, ok in (("distance never increasing", dec), ("average risk never decreasing", inc),
                                  ("straight line at alpha = 1", straight_ok)) if not ok]
        status, cause = "differs", f"the thesis' claims about the {figure} curve fail here: {', '.join(failed)}"
    return Result(target, title, rows, notes=notes, status=status, cause=cause, data=data)


@register("fig-5.7", "Distance covered vs threshold alpha", page="probabilistic", group="probabilistic",
          figures={"fig_5_7": _fig_5_7})
def fig_5_7(profile: str) -> Result:
    return _sweep_result("fig-5.7", "Distance covered vs threshold alpha", "distance-vs-alpha")


@register("fig-5.8", "Average risk vs threshold alpha", page="probabilistic", group="probabilistic",
          figures={"fig_5_8": _fig_5_8})
def fig_5_8(profile: str) -> Result:
    return _sweep_result("fig-5.8", "Average risk vs threshold alpha", "average-risk-vs-alpha")


# -- Table 5.2 and figs. 5.9-5.13: the visit orders --------------------------------------------------
@lru_cache(maxsize=1)
def _orders() -> dict[int, PlanResult]:
    return {o: plan(table_5_2_scenario(o), params=DiscParams(threshold=ALPHA_TABLE)) for o in range(1, 6)}


#: Variants of the unprinted inputs tried against Table 5.2: (label, DiscParams changes, RiskModel changes).
SENSITIVITY_5_2 = (
    ("alpha = 0.1", {"threshold": 0.1}, {}),
    ("alpha = 0.3", {"threshold": 0.3}, {}),
    ("unscaled softness 12 / 2.4 km", {}, {"scale_softness": False}),
    ("gamma = 0.1 rad", {}, {"gamma": 0.1}),
    ("psi = 75 deg", {"max_search_angle": np.radians(75.0)}, {}),
)


@lru_cache(maxsize=2)
def _sensitivity(profile: str) -> list[dict[str, Any]]:
    from dataclasses import replace

    variants = SENSITIVITY_5_2 if profile == "full" else SENSITIVITY_5_2[:1]
    out = []
    for label, pch, mch in variants:
        params = DiscParams(**{"threshold": ALPHA_TABLE, **pch})
        model = replace(DEFAULT_MODEL, **mch)
        runs = [plan(table_5_2_scenario(o), params=params, model=model) for o in range(1, 6)]
        out.append({"variant": label, "distance": [r.distance for r in runs],
                    "average_risk": [100.0 * r.average_risk for r in runs]})
    return out


@lru_cache(maxsize=1)
def _permutation_scan() -> list[dict[str, Any]]:
    """Every order of the four targets, planned like Table 5.2's: is a printed row another order's?"""
    from itertools import permutations

    from ..scenario import Vehicle

    base = table_5_2_scenario(1)
    out = []
    for perm in permutations((1, 2, 3, 4)):
        seq = [TABLE_5_2_TARGETS[k - 1] for k in perm]
        uav = Vehicle(start=TABLE_5_2_START, targets=tuple(seq[:-1]), goal=seq[-1], speed=200.0, name="UAV1")
        r = plan(Scenario(base.area, base.threats, (uav,), name="table-5.2-permutation"),
                 params=DiscParams(threshold=ALPHA_TABLE))
        out.append({"targets": " ".join(map(str, perm)), "distance": r.distance,
                    "average_risk": 100.0 * r.average_risk, "status": r.status})
    return out


def _straight_length(order: int) -> float:
    pts = [TABLE_5_2_START] + [TABLE_5_2_TARGETS[k - 1] for k in table_5_2_orders()[order - 1]]
    return float(sum(np.linalg.norm(np.subtract(b, a)) for a, b in zip(pts, pts[1:])))


#: Tolerances of Table 5.2 and figs. 5.9-5.13 against the printed totals (the inputs are not printed):
#: relative distance and average risk in percentage points.
DISTANCE_TOL = 0.05
RISK_TOL_PP = 3.0


def _close(dist: float, risk_pct: float, order: int) -> bool:
    d_p, r_p = (float(x) for x in TABLE_5_2_PRINTED[order])
    return abs(dist - d_p) <= DISTANCE_TOL * d_p and abs(risk_pct - r_p) <= RISK_TOL_PP


def _rank(v: np.ndarray) -> np.ndarray:
    return np.argsort(np.argsort(v))


@register("table-5.2", "Distance covered and average risk for five visit orders", page="probabilistic", group="probabilistic")
def table_5_2(profile: str) -> Result:
    runs = _orders()
    rows = []
    for o, seq in zip(range(1, 6), table_5_2_orders()):
        r = runs[o]
        d_p, r_p = TABLE_5_2_PRINTED[o]
        rows.append({"order": o, "targets": " ".join(map(str, seq)), "distance": r.distance,
                     "distance_thesis": float(d_p), "average_risk": 100.0 * r.average_risk,
                     "average_risk_thesis": float(r_p), "straight_line": _straight_length(o),
                     "waypoints": r.n_waypoints, "time_per_waypoint": r.time_per_waypoint, "status": r.status})
    d = np.array([r["distance"] for r in rows])
    dp = np.array([r["distance_thesis"] for r in rows])
    rk = np.array([r["average_risk"] for r in rows])
    rp = np.array([r["average_risk_thesis"] for r in rows])
    rel = (d - dp) / dp
    rho_d = float(np.corrcoef(_rank(d), _rank(dp))[0, 1])
    rho_r = float(np.corrcoef(_rank(rk), _rank(rp))[0, 1])
    notes = [
        _COMMON_NOTE + f" Threshold alpha = {ALPHA_TABLE} (not printed; see the page).",
        "Distance covered: our paths are shorter than the printed ones for orders 1, 3 and 4 and longer for order 2 "
        f"(relative differences {', '.join(f'{100 * x:+.0f} %' for x in rel)}); order 4 is a third shorter "
        f"than printed ({d[3]:.0f} vs 914 km).",
        f"Average risk [%] is within {np.max(np.abs(rk - rp)):.1f} percentage points of the printed values. "
        f"Rank correlation of the five orders with the printed ones: distance {rho_d:+.2f}, average risk "
        f"{rho_r:+.2f} (both tables agree that order 2 is the riskiest and order 4 the safest).",
        "Target 4 (130, 160) lies 12 km from SAM 4 (118.17, 156.23, range 25 km): every order must enter a "
        "lethal zone, which is why average risks of 15-25 % are unavoidable.",
        "The printed distances exclude a return to the start (order 2 would otherwise be shorter than its "
        "straight-line tour).",
    ]
    sens = _sensitivity(profile)
    notes.append("Other choices of the unprinted inputs (distance of orders 1-5 [km]; average risk [%]): " + "; ".join(
        f"{v['variant']}: " + "/".join(f"{x:.0f}" for x in v["distance"]) + " km, "
        + "/".join(f"{x:.1f}" for x in v["average_risk"]) + " %" for v in sens)
        + ". " + ("None brings order 4 within 10 % of 914 km." if not any(abs(v["distance"][3] - 914.0) <= 91.4
                                                                     for v in sens)
                  else "Some variant brings order 4 within 10 % of 914 km (see the data)."))
    data: dict[str, Any] = {}
    for o in range(1, 6):
        data[f"path_{o}"] = runs[o].waypoints
    data["targets"] = np.array(TABLE_5_2_TARGETS)
    data["start"] = np.array(TABLE_5_2_START)
    data["orders"] = np.array(table_5_2_orders())
    data["sensitivity"] = sens
    if profile == "full":
        scan = _permutation_scan()
        match = {o: [p["targets"] for p in scan if _close(p["distance"], p["average_risk"], o)] for o in range(1, 6)}
        notes.append(
            "All 24 visit orders planned the same way; those whose totals fall within the tolerance of each printed "
            "row: " + "; ".join(f"order {o} ({' '.join(map(str, table_5_2_orders()[o - 1]))}): "
                                + (", ".join(m) if m else "none") for o, m in match.items())
            + ". A printed row matched by several orders, or by one unrelated to the printed order, is no evidence "
              "of a misprinted order.")
        data["permutations"] = scan
    else:
        notes.append("The scan of all 24 visit orders against the printed rows runs in the full profile.")
    close = [_close(r["distance"], r["average_risk"], r["order"]) for r in rows]
    if all(close):
        status, cause = "approximate", (
            f"risk model and threshold not printed (ours: alpha = {ALPHA_TABLE}): every distance within "
            f"{100 * DISTANCE_TOL:g} % and every average risk within {RISK_TOL_PP:g} points of the printed ones")
    else:
        worst = int(np.argmax(np.abs(rel)))
        status, cause = "differs", (
            f"order {worst + 1} covers {d[worst]:.0f} km against the printed {dp[worst]:.0f} "
            f"({100 * rel[worst]:+.0f} %), {len(close) - sum(close)} of 5 orders are outside "
            f"{100 * DISTANCE_TOL:g} % / {RISK_TOL_PP:g} points, and no variant of the unprinted inputs we tried "
            "closes the gap (investigation on the page)")
    return Result("table-5.2", "Distance covered and average risk for five visit orders", rows, notes=notes,
                  status=status, cause=cause, data=data)


def _order_figure(order: int, profile: str) -> Result:
    runs = _orders()
    r = runs[order]
    seq = table_5_2_orders()[order - 1]
    d_p, r_p = TABLE_5_2_PRINTED[order]
    rows = []
    for leg in r.legs():
        rows.append({"leg": leg["leg"] + 1, "target": seq[leg["leg"]], "distance": leg["distance"],
                     "average_risk": 100.0 * leg["average_risk"], "waypoints": leg["waypoints"]})
    rows.append({"leg": "total", "target": " ".join(map(str, seq)), "distance": r.distance,
                 "distance_thesis": float(d_p), "average_risk": 100.0 * r.average_risk,
                 "average_risk_thesis": float(r_p), "waypoints": r.n_waypoints})
    ok = _close(r.distance, 100.0 * r.average_risk, order)
    tid = f"fig-5.{8 + order}"
    notes = [_COMMON_NOTE + f" Threshold alpha = {ALPHA_TABLE}.",
             "Per-leg figures are ours (the thesis prints only the totals of Table 5.2). Status: 'approximate' when "
             "the total distance is within 5 % and the average risk within 3 percentage points of Table 5.2, "
             "'differs' otherwise."]
    data = {"path": r.waypoints, "leg": r.leg, "targets": np.array(TABLE_5_2_TARGETS),
            "order": np.array(seq), "start": np.array(TABLE_5_2_START)}
    data.update(_risk_grid(table_5_1_scenario(), 10.0, _n(profile)))
    rel = 100.0 * (r.distance / float(d_p) - 1.0)
    nums = (f"total {r.distance:.0f} km vs printed {d_p} ({rel:+.0f} %), average risk "
            f"{100.0 * r.average_risk:.1f} vs {r_p} %")
    if ok:
        status, cause = "approximate", (f"risk model and threshold not printed: {nums}, within "
                                        f"{100 * DISTANCE_TOL:g} % / {RISK_TOL_PP:g} points")
    else:
        status, cause = "differs", (f"{nums}: outside {100 * DISTANCE_TOL:g} % / {RISK_TOL_PP:g} points, "
                                    "unexplained like Table 5.2 (investigation there)")
    return Result(tid, f"Minimum risk path for order {order}", rows, notes=notes, status=status, cause=cause,
                  data=data)


def _register_orders() -> None:
    # figs. 5.9-5.13: one target per visit order, sharing the runs of Table 5.2
    for order in range(1, 6):
        n = 8 + order

        def target(profile: str, _o: int = order) -> Result:
            return _order_figure(_o, profile)

        target.__qualname__ = target.__name__ = f"fig_5_{n}"
        register(f"fig-5.{n}", f"Minimum risk path for order {order}", page="probabilistic", group="probabilistic",
                 figures={f"fig_5_{n}": _order_adapter(getattr(plots, f"fig_5_{n}"))})(target)


_register_orders()


# -- figs. 5.14, 5.15: order 5 in 3D ------------------------------------------------------------------
@lru_cache(maxsize=8)
def _three_d(height_cost: bool, alpha: float = ALPHA_TABLE, gamma: float | None = None) -> PlanResult:
    from dataclasses import replace

    model = HEIGHT_MODEL if height_cost else DEFAULT_MODEL
    if gamma is not None:
        model = replace(model, gamma=gamma)
    return plan(table_5_2_scenario(5, zmax=ZMAX_3D), params=DiscParams.disc(8, threshold=alpha), model=model)


#: Tolerance of "close to the horizontal plane" in the thesis' reading of fig. 5.14 [km].
LEVEL_TOL = 2.0
#: Other unprinted inputs tried for fig. 5.14: (threshold alpha, lower coverage angle gamma [rad]) per profile.
VARIANTS_3D = {"quick": ((0.1, None), (ALPHA_TABLE, 0.1)),
               "full": ((0.1, None), (0.5, None), (ALPHA_TABLE, 0.1), (ALPHA_TABLE, 0.3), (0.1, 0.1))}


def _leg_altitudes(r: PlanResult) -> list[tuple[float, float]]:
    """(median, maximum) altitude of each leg [km]."""
    z, leg = r.waypoints[1:, 2], r.leg[1:]
    return [(float(np.median(z[leg == k])), float(z[leg == k].max())) for k in range(int(leg.max()) + 1)]


def _level_claim(r: PlanResult, cruise: float) -> bool:
    """The thesis on fig. 5.14: near the horizontal plane on the approach to the third target, higher on the
    others.  Read with either meaning of "the third target" (target 3, leg 1 of order 5; or the third one
    visited, leg 3): that leg's median altitude within LEVEL_TOL of the cruise altitude, every other leg
    climbing above cruise + LEVEL_TOL."""
    alt = _leg_altitudes(r)
    for k in (0, 2):
        if k < len(alt) and abs(alt[k][0] - cruise) <= LEVEL_TOL and all(
                m > cruise + LEVEL_TOL for j, (_, m) in enumerate(alt) if j != k):
            return True
    return False


def _three_d_result(target: str, title: str, height_cost: bool, profile: str) -> Result:
    r = _three_d(height_cost)
    flat = _orders()[5]
    sc = table_5_2_scenario(5, zmax=ZMAX_3D)
    model = HEIGHT_MODEL if height_cost else DEFAULT_MODEL
    pd = destruction_probability(r.waypoints, sc, model=model)
    L = r.step_lengths
    seq = table_5_2_orders()[4]
    rows = []
    for k in range(len(seq)):
        sel = np.flatnonzero(r.leg[1:] == k)
        if len(sel) == 0:
            continue
        z = r.waypoints[1:, 2][sel]
        rows.append({"leg": k + 1, "target": seq[k], "distance": float(L[sel].sum()),
                     "threat_risk": 100.0 * float(np.dot(pd[1:][sel], L[sel]) / L[sel].sum()),
                     "z_mean": float(z.mean()), "z_max": float(z.max())})
    thr = 100.0 * float(np.dot(pd[1:], L) / L.sum())
    rows.append({"leg": "total", "target": " ".join(map(str, seq)), "distance": r.distance,
                 "threat_risk": thr, "average_risk": 100.0 * r.average_risk,
                 "z_mean": float(r.waypoints[:, 2].mean()), "z_max": float(r.waypoints[:, 2].max()),
                 "waypoints": r.n_waypoints, "time_per_waypoint": r.time_per_waypoint})
    notes = [
        "3D disc search: 8 search lines (theta_j = j 22.5 deg), 60 deg maximum search angle on every line, "
        f"alpha = {ALPHA_TABLE}, altitude band 0-{ZMAX_3D:g} km; the thesis prints none of these for the 3D runs.",
        f"threat_risk is the destruction probability (eq. 5.2.4) averaged along the path [%]; the 2D path of "
        f"order 5 has {100 * flat.average_risk:.2f} % over {flat.distance:.0f} km.",
    ]
    if height_cost:
        notes.append("Height cost (not printed): a soft altitude band from the fuel term p_sur = softStep(h, 15, 1) "
                     "and a crash term with h_cr = 5 km, s_cr = 1 km (eqs. 5.2.5, 5.2.7); average_risk [%] includes "
                     "these terms. Without the crash term the search dives to about 100 m, where the elevation "
                     "factor of eq. 5.2.2 (gamma = 0, sk3 = 0.1 rad) halves every hit probability.")
    else:
        notes.append("Without a height cost the local search climbs on every leg (the soft steps' tails make the "
                     f"risk fall with height all the way up), to {r.waypoints[:, 2].max():.0f} km. The thesis "
                     "reports that the UAV stayed near the horizontal plane on its approach to the third target "
                     "and climbed on the others; here it climbs on all four legs.")
    cruise = float(sc.vehicles[0].start[2])
    alt = _leg_altitudes(r)
    med = ", ".join(f"{m:.0f}" for m, _ in alt)
    status, cause = "", ""   # fig. 5.15: a picture, by the rule (below)
    if not height_cost:
        others = {(a, g): _three_d(False, a, g) for a, g in VARIANTS_3D[profile]}
        notes.append("Other choices of the unprinted inputs (median altitude of legs 1-4 [km]; whether the thesis' "
                     "reading holds): " + "; ".join(
                         f"alpha = {a:g}" + (f", gamma = {g:g} rad" if g is not None else "") + ": "
                         + ", ".join(f"{m:.0f}" for m, _ in _leg_altitudes(o))
                         + f" ({'holds' if _level_claim(o, cruise) else 'fails'})" for (a, g), o in others.items())
                     + ".")
        if _level_claim(r, cruise):
            status, cause = "approximate", (
                "the 3D search inputs are not printed: as the thesis says, the approach to the third target stays "
                f"within {LEVEL_TOL:g} km of the {cruise:g} km plane and the other legs climb (median altitudes "
                f"{med} km)")
        else:
            status, cause = "differs", (
                f"the thesis' UAV stays near its {cruise:g} km plane on the approach to the third target and climbs "
                f"on the others; ours climbs on all four legs (median altitudes {med} km), for reasons not yet known "
                "(investigation on the page)")
    data = {"path": r.waypoints, "leg": r.leg, "targets": np.array(TABLE_5_2_TARGETS), "start": np.array(TABLE_5_2_START),
            "threats": np.array([(*th.position[:2], th.range) for th in sc.threats]), "path_2d": flat.waypoints}
    if height_cost:
        notes.append(f"With these inputs the path keeps a median altitude of {med} km on the four legs and "
                     f"{r.distance:.0f} km length (2D: {flat.distance:.0f} km).")
        res = Result(target, title, rows, notes=notes, data=data)
        return res.set_status(*rule_status(target, res))
    return Result(target, title, rows, notes=notes, status=status, cause=cause, data=data)


@register("fig-5.14", "Order 5 in 3D without a height cost", page="probabilistic", group="probabilistic",
          figures={"fig_5_14": _three_d_adapter(plots.fig_5_14)})
def fig_5_14(profile: str) -> Result:
    return _three_d_result("fig-5.14", "Order 5 in 3D without a height cost", False, profile)


@register("fig-5.15", "Order 5 in 3D with a height cost", page="probabilistic", group="probabilistic",
          figures={"fig_5_15": _three_d_adapter(plots.fig_5_15)})
def fig_5_15(profile: str) -> Result:
    return _three_d_result("fig-5.15", "Order 5 in 3D with a height cost", True, profile)


# -- 5.7: time-varying threats, PA vs HCCM vs HCIM ----------------------------------------------------
@lru_cache(maxsize=4)
def _strategies(moving_speed: float = 11.0, speed: float = 20.0,
                params: ConstrainedParams = PARAMS_5_7) -> dict[str, PlanResult]:
    sc = dynamic_5_7_scenario(moving_speed=moving_speed, speed=speed)
    return {s: plan_constrained(sc, strategy=s, params=params, model=RISK_5_7) for s in STRATEGY_NAMES}


@lru_cache(maxsize=2)
def _robustness(profile: str) -> list[dict[str, Any]]:
    grid = PERTURBATIONS_5_7 if profile == "full" else PERTURBATIONS_5_7[::7]
    out = []
    for mv, v in grid:
        runs = _strategies(mv, v)
        out.append({"moving_speed": mv, "speed": v, **{f"avg_{s}": runs[s].average_risk for s in STRATEGY_NAMES},
                    **{f"status_{s}": runs[s].status for s in STRATEGY_NAMES},
                    "pa_speed_range": float(np.ptp(runs["PA"].speeds))})
    return out


def _divergence(a: PlanResult, b: PlanResult, tol: float = 0.05) -> float | None:
    n = min(len(a.waypoints), len(b.waypoints))
    d = np.linalg.norm(a.waypoints[:n] - b.waypoints[:n], axis=1)
    return float(a.times[int(np.argmax(d > tol))] / 60.0) if np.any(d > tol) else None


@register("fig-5.20", "Threat exposure along the trajectory of PA, HCCM and HCIM", page="probabilistic", group="probabilistic",
          figures={"fig_5_20": _fig_5_20})
def fig_5_20(profile: str) -> Result:
    runs = _strategies()
    rows = []
    for s in STRATEGY_NAMES:
        r = runs[s]
        rows.append({"strategy": s, "status": r.status, "flight_time_min": r.flight_time / 60.0,
                     "distance": r.distance, "average_risk": r.average_risk, "peak_risk": r.peak_risk,
                     "v_min": float(r.speeds.min()), "v_max": float(r.speeds.max()),
                     "time_per_waypoint": r.time_per_waypoint})
    order_ok = runs["PA"].average_risk <= runs["HCCM"].average_risk <= runs["HCIM"].average_risk
    rob = _robustness(profile)
    n_ok = sum(r["avg_PA"] <= r["avg_HCCM"] <= r["avg_HCIM"] for r in rob)
    n_pa = sum(r["avg_PA"] <= min(r["avg_HCCM"], r["avg_HCIM"]) for r in rob)
    n_hcim = sum(r["avg_HCIM"] >= max(r["avg_PA"], r["avg_HCCM"]) for r in rob)
    d_hcim = _divergence(runs["HCCM"], runs["HCIM"])
    d_pa = _divergence(runs["PA"], runs["HCCM"])
    notes = [
        "Printed: the moving threat from (-2, 4) along +y, the threat at (-20, 0) shrinking from 30 to 15 km "
        "between 90 and 120 min and recovering by 150 min, alpha = 0.0001 and beta = 0.005. Not printed and "
        "chosen (see the page): start, targets, the other SAMs, speeds, the moving threat's speed (11 m/s) and "
        "range (15 km), the step (1 min), and a near-hard risk model (softness 0.3 km) without which alpha = 1e-4 "
        "is exceeded everywhere. beta is undefined in the text: we read it as the risk above which PA adjusts its "
        "speed. The layout and the 11 m/s were picked, after trying a handful of values, as a run in which the "
        "thesis' story can be followed; the robustness line below says how typical that run is.",
        f"Ordering of the average exposure in our run: PA {runs['PA'].average_risk:.4f}, HCCM "
        f"{runs['HCCM'].average_risk:.4f}, HCIM {runs['HCIM'].average_risk:.4f} "
        f"({'PA <= HCCM <= HCIM as the thesis finds' if order_ok else 'NOT the thesis ordering PA <= HCCM <= HCIM'}).",
        f"Robustness: over {len(rob)} perturbations of the two unprinted speeds (moving threat 9-13 m/s, UAV "
        f"18-22 m/s) the full ordering PA <= HCCM <= HCIM holds in {n_ok}, PA is the least exposed in {n_pa} and "
        f"HCIM the most exposed in {n_hcim}: the comparison is sensitive to inputs the thesis does not give.",
        f"The strategies separate later than in the thesis' 50 min for PA vs HCCM ({d_pa} min) and earlier for "
        f"HCIM ({d_hcim} min: HCIM keeps the moving threat at its initial position). "
        + (f"In our run PA never changes speed (its risk stays below beta = 0.005; {rows[0]['v_min']:g} m/s "
           "throughout), so the thesis' 9 % speed-up at 60 min and its slow-down before the second target are "
           "not reproduced; "
           if rows[0]["v_min"] == rows[0]["v_max"] else
           f"In our run PA's speed varies between {rows[0]['v_min']:g} and {rows[0]['v_max']:g} m/s; ")
        + f"PA changes speed in {sum(r['pa_speed_range'] > 0 for r in rob)} of the {len(rob)} perturbed runs.",
        "Flight times " + ", ".join(f"{r['strategy']} {r['flight_time_min']:.0f}" for r in rows)
        + " min against the thesis' 158 min.",
    ]
    data: dict[str, Any] = {}
    for s in STRATEGY_NAMES:
        data[f"t_{s}"] = runs[s].times / 60.0
        data[f"risk_{s}"] = runs[s].risk
        data[f"v_{s}"] = runs[s].speeds
    data["robustness"] = rob
    if order_ok:
        status, cause = "approximate", (
            "start, targets, SAMs, speeds and risk softness are not printed and were chosen: the thesis' ordering "
            f"PA <= HCCM <= HCIM of the average exposure holds in our run and in {n_ok} of {len(rob)} perturbed "
            "runs; PA's speed changes and the 158 min flight are not reproduced")
    else:
        status, cause = "differs", (
            f"the thesis' ordering PA <= HCCM <= HCIM of the average exposure fails in our run (PA "
            f"{runs['PA'].average_risk:.4f}, HCCM {runs['HCCM'].average_risk:.4f}, HCIM "
            f"{runs['HCIM'].average_risk:.4f}; it holds in {n_ok} of {len(rob)} perturbed runs)")
    return Result("fig-5.20", "Threat exposure along the trajectory of PA, HCCM and HCIM", rows, notes=notes,
                  status=status, cause=cause, data=data)


def _snapshot(minute: int, profile: str) -> Result:
    runs = _strategies()
    sc = dynamic_5_7_scenario()
    t = 60.0 * minute
    rows = []
    data: dict[str, Any] = {}
    for s in STRATEGY_NAMES:
        r = runs[s]
        i = min(int(np.searchsorted(r.times, t - 1e-9)), len(r.times) - 1)
        flown = float(np.sum(r.step_lengths[:i]))
        rows.append({"strategy": s, "time_min": r.times[i] / 60.0, "x": float(r.waypoints[i, 0]),
                     "y": float(r.waypoints[i, 1]), "speed": float(r.speeds[i]), "risk": float(r.risk[i]),
                     "distance_flown": flown, "arrived": bool(r.times[-1] < t)})
        data[f"path_{s}"] = r.waypoints[: i + 1]
    ta = sc.threat_arrays(t)
    data["threats"] = np.column_stack([ta.positions[:, :2], ta.ranges])
    data.update(_risk_grid(sc, sc.vehicles[0].start[2], 70 if profile == "quick" else 160, t=t, model=RISK_5_7))
    data["minute"] = minute
    data["targets"] = np.array([sc.vehicles[0].start, *sc.vehicles[0].targets, sc.vehicles[0].goal])
    notes = ["Positions, speed [m/s] and exposure (overall risk, eq. 5.2.7, on the true map) of each strategy at "
             f"{minute} min; the thesis prints only the picture. Inputs as for fig-5.20 (chosen, see there)."]
    n = SNAPSHOT_MINUTES_5_7.index(minute) + 21
    res = Result(f"fig-5.{n}", f"PA, HCCM and HCIM trajectories at {minute} min", rows, notes=notes, data=data)
    return res.set_status(*rule_status(res.target, res))


def _register_snapshots() -> None:
    for k, minute in enumerate(SNAPSHOT_MINUTES_5_7):
        n = 21 + k
        fig = {f"fig_5_{n}": _snapshot_adapter(getattr(plots, f"fig_5_{n}"))}

        def target(profile: str, _m: int = minute) -> Result:
            return _snapshot(_m, profile)

        target.__qualname__ = target.__name__ = f"fig_5_{n}"
        register(f"fig-5.{n}", f"PA, HCCM and HCIM trajectories at {minute} min", page="probabilistic", group="probabilistic",
                 figures=fig)(target)


_register_snapshots()
