"""Thesis 6.6: the five-planner comparison (tables 6.1-6.2, figures 6.11-6.22).

One study run (``uavtraj.study.run_study``: 100 seeded 6.6.1 scenarios at full
fidelity, 10 in the quick profile) feeds every target; its records are kept in the
cache directory (``cache_dir()/study/PROFILE/records.jsonl``, with the inputs' hash and
the package version) so a rebuilt book reuses them and a changed planner recomputes
only its own records.

Every target sets its status by the rule (:mod:`uavtraj.reproduce._rules`, facts in
:data:`uavtraj.reproduce._facts.FACTS`): the study's scenarios are another draw of the 6.6.1
generator, so the figures of one scenario are ``illustrative`` (another scenario) and so are
the computation times (they measure the machine); Table 6.2's counts are compared by Fisher's
exact test, Table 6.1's measured rankings by Kendall's tau (``KENDALL_MIN``), and the claims
of figs. 6.19, 6.20 and 6.22 hold or fail.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from ..plotting import study as plots
from ..scenario import random_scenario
from ..study.runner import scenario_seed
from ._cache import cache_dir
from ._facts import rule_status
from ._registry import register
from ._result import Result, is_timing
from ._rules import KENDALL_MIN, SUCCESS_LEVEL, Evidence, kendall_tau

#: The methods of 6.6.3 and the extra runs the figures need.
THESIS_METHODS = ("M1", "M2", "M3", "M4", "M5")
EXTRA_METHODS = ("M5-0.1", "M3-PA", "line")
NAMES = {"M1": "tuned Voronoi", "M2": "visibility line", "M3": "probabilistic local minimisation",
         "M4": "MILP receding horizon", "M5": "bouncing", "M5-0.1": "bouncing, threshold 0.1",
         "M3-PA": "probabilistic with point-mass limits", "line": "straight line"}
QUANTITIES = ("success", "peak_waypoint_time", "total_compute_time", "peak_risk", "average_risk", "length",
              "flight_time", "peak_risk_floored", "average_risk_floored")
REPRESENTATIVE = 23  # the thesis' representative scenario (fig. 6.11)


# -- figure adapters: a result's arrays -> the arguments of uavtraj.plotting.study ----------------------------
@dataclass(frozen=True)
class _StudyData:
    """Figure data of the study targets: the thesis' methods present, per-scenario measurements, the
    representative scenario's number and each method's path on it [km]."""

    methods: tuple[str, ...]
    quantities: dict[str, dict[str, np.ndarray]]
    representative: int
    paths: dict[str, np.ndarray]

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> "_StudyData":
        have = set(np.asarray(data["methods"]).tolist())
        methods = tuple(m for m in THESIS_METHODS if m in have)
        qs = {q: {m: np.asarray(data[f"{q}_{m}"], dtype=float) for m in methods} for q in QUANTITIES}
        paths = {m: np.asarray(data[f"path_{m}"]) for m in (*THESIS_METHODS, *EXTRA_METHODS) if f"path_{m}" in data}
        return cls(methods, qs, int(np.asarray(data["representative"])), paths)


def _scenario_adapter(fn: Any, method: str | None) -> Any:
    def draw(res: Result, ax: Any = None):
        v = _StudyData.from_data(res.data)
        sc = random_scenario("comparison", v.representative)
        if method is None:
            return fn(sc, number=v.representative, ax=ax)
        return fn(sc, v.paths.get(method), number=v.representative, ax=ax)

    return draw


def _per_scenario_adapter(fn: Any, q: str) -> Any:
    def draw(res: Result, ax: Any = None):
        v = _StudyData.from_data(res.data)
        return fn(v.quantities[q], v.quantities["success"], ax=ax)

    return draw


def _table_6_2(res: Result, ax: Any = None):
    rows = [row for row in res.rows if row["method"] in THESIS_METHODS]
    return plots.table_6_2([row["method"] for row in rows], [row["success"] for row in rows],
                           [row["scenarios"] for row in rows], [row["success_thesis"] for row in rows],
                           [row["scenarios_thesis"] for row in rows], ax=ax)


def n_scenarios(profile: str) -> int:
    return 100 if profile == "full" else 10


@lru_cache(maxsize=2)
def study_records(profile: str) -> tuple[dict[str, Any], ...]:
    """All records of the study for a profile (computed once; resumable on disk)."""
    from ..study import METHODS, run_study
    from ..study.runner import _method

    _method("M5")  # registers the planners
    methods = [m for m in (*THESIS_METHODS, *EXTRA_METHODS) if m in METHODS]
    out = cache_dir() / "study" / profile
    recs = run_study(n_scenarios(profile), methods, seed=0, out=out, workers=os.cpu_count() or 1, profile=profile,
                     quiet=True, wait=True)
    return tuple(recs)


def _arrays(profile: str) -> dict[str, Any]:
    recs = study_records(profile)
    n = n_scenarios(profile)
    data: dict[str, Any] = {"methods": np.array(sorted({r["method"] for r in recs})), "n": np.array(n)}
    for m in data["methods"]:
        rs = sorted((r for r in recs if r["method"] == m and r["scenario"] < n), key=lambda r: r["scenario"])
        for q in QUANTITIES:
            data[f"{q}_{m}"] = np.array([np.nan if r.get(q) is None else float(r[q]) for r in rs])
    rep = REPRESENTATIVE if profile == "full" else 3
    data["representative"] = np.array(rep)
    for r in recs:
        if r["scenario"] == rep and r.get("path"):
            data[f"path_{r['method']}"] = np.array(r["path"], dtype=float)
            data[f"status_{r['method']}"] = np.array(r["status"])
    return data


def _present(data: dict[str, Any]) -> list[str]:
    return [m for m in (*THESIS_METHODS, *EXTRA_METHODS) if m in set(data["methods"].tolist())]


def _missing_note(data: dict[str, Any]) -> list[str]:
    miss = [m for m in THESIS_METHODS if m not in set(data["methods"].tolist())]
    return [f"Not yet in the study: {', '.join(miss)}."] if miss else []


def _median(data: dict[str, Any], q: str, m: str) -> float:
    x = data[f"{q}_{m}"]
    return float(np.nanmedian(x)) if np.any(np.isfinite(x)) else float("nan")


# -- table 6.2 --------------------------------------------------------------------------------
TABLE_6_2 = {"M1": 100, "M2": 100, "M3": 100, "M4": 99, "M5": 98}
#: Methods whose waypoints are one receding-horizon step apart in time.
STEP_TIMED = ("M4",)
#: Receding-horizon steps a drift certificate flies from a failed M4 run's last state before it
#: proves what the step does (two, one step apart: both phases of a cycle of two steps).
DRIFT_SETTLE = (40, 41)


def _m4_config(profile: str):
    """The receding-horizon configuration of the study's M4 (``uavtraj.study.methods``) in ``profile``."""
    from ..milp.rhc import RhcConfig
    from ..study import METHODS
    from ..study import methods  # noqa: F401  (registers the planners)

    c = METHODS["M4"].config
    return RhcConfig.table_4_2(dt=2.0 if profile == "quick" else 1.0, node_limit=c["node_limit"], method=c["method"],
                               max_time=c["max_time"], stall_time=c["stall_time"])


def drift(record: dict[str, Any], profile: str) -> dict[str, Any]:
    """What the receding-horizon step does where a failed M4 run goes wrong, proved (:func:`uavtraj.milp.drift_certificate`).

    The state is the run's first waypoint outside the operating area when it leaves it (the
    flight as it leaves), else its last.  From it the planner flies :data:`DRIFT_SETTLE` steps and
    each step is then proved: whether it moves away from the goal, whether any plan of it could
    end nearer, the proven optimum, and the excess over the optimum that the step's stopping
    rule accepted with and without the constant of the rewards of eq. 4.12.37.

    Returns
    -------
    dict
        ``proved`` (both proofs of every certificate ended optimal or infeasible), ``step_recedes``,
        ``optimum_recedes``, ``no_plan_nearer`` (each: at every certificate), ``turned_away_by_rewards``
        (at some certificate), ``reversal_time`` [s], ``excess`` and ``tolerance``,
        ``tolerance_without_rewards`` (the largest over the certificates, cost units), ``at_time``
        [s] and ``where`` (``"leaving the area"`` or ``"at the end"``: the state the steps were flown
        from), ``claim`` (the first certificate in words); or ``{"error": message}`` when no
        certificate can be made.
    """
    from ..errors import ScenarioError
    from ..milp import drift_certificate, known_along, path_state

    sc = random_scenario("comparison", scenario_seed(0, record["scenario"]))
    P = np.asarray(record.get("path") or np.zeros((0, 2)), dtype=float).reshape(-1, 2)
    if len(P) < 3:
        return {"error": "the run has fewer than 3 waypoints"}
    cfg = _m4_config(profile)
    t = float(record["flight_time"]) * np.arange(len(P)) / (len(P) - 1)
    out_of = [i for i, p in enumerate(P) if i > 0 and not sc.area.contains(p, check_altitude=False)]
    k = out_of[0] if out_of else len(P) - 1
    try:
        st, tk = path_state(P, t, index=k)
        kn = known_along(sc, cfg, P[: k + 1], t[: k + 1])
        certs = [drift_certificate(sc, cfg, st, t=tk, known=kn, settle=n) for n in DRIFT_SETTLE]
    except ScenarioError as e:
        return {"error": str(e)}
    return {"proved": all(c.proved for c in certs), "step_recedes": all(c.step_recedes for c in certs),
            "optimum_recedes": all(c.optimum_recedes for c in certs),
            "no_plan_nearer": all(c.no_plan_nearer for c in certs),
            "turned_away_by_rewards": any(c.turned_away_by_rewards for c in certs),
            "reversal_time": max(c.reversal_time for c in certs), "excess": max(c.step_excess for c in certs),
            "tolerance": max(c.tolerance for c in certs),
            "tolerance_without_rewards": max(c.tolerance_without_rewards for c in certs), "at_time": float(tk),
            "where": "leaving the area" if out_of else "at the end", "claim": certs[0].claim()}


def failures(records: Any, method: str, n: int) -> list[dict[str, Any]]:
    """How each failed run of ``method`` on the first ``n`` scenarios ended, from its flown path.

    The records keep the path, not the times: the waypoints of a receding-horizon run
    (:data:`STEP_TIMED`) are one step apart, so waypoint ``i`` of ``K`` is flown at
    ``flight_time * i / (K - 1)``; the other methods fly at a constant speed, so a waypoint's
    time is ``flight_time`` times the share of the path's length flown before it.

    Returns
    -------
    list of dict
        Per failed scenario: ``scenario``, the planner's ``status``, ``flight_time`` [s], ``final_distance_km``
        and ``closest_km`` to the goal with the time of the closest approach ``closest_time`` [s],
        ``left_area_time`` [s] (``None`` when the path stays in the operating area), the end point
        ``end_x_km``, ``end_y_km``, the mean rate at which the distance to the goal grew over the last
        quarter of the flight ``receding_m_s`` [m/s], the steps stopped by the node budget
        (``budget_steps``) or rescued (``rescue_steps``), and ``ending``: ``"left the area"`` or
        ``"inside the area"``.
    """
    out = []
    for r in sorted((r for r in records if r["method"] == method and r["scenario"] < n and not r["success"]),
                    key=lambda r: r["scenario"]):
        sc = random_scenario("comparison", scenario_seed(0, r["scenario"]))
        P = np.asarray(r.get("path") or np.zeros((0, 2)), dtype=float).reshape(-1, 2)
        T = float(r.get("flight_time") or 0.0)
        extra = r.get("extra") or {}
        row: dict[str, Any] = {"scenario": r["scenario"], "status": r["status"], "flight_time": T}
        if len(P) >= 2:
            if method in STEP_TIMED:
                t = T * np.arange(len(P)) / (len(P) - 1)
            else:
                s_ = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))])
                t = T * s_ / s_[-1] if s_[-1] > 0 else np.zeros(len(P))
            d = np.linalg.norm(P - np.asarray(sc.vehicles[0].goal[:2]), axis=1)
            out_of = [i for i, p in enumerate(P) if not sc.area.contains(p, check_altitude=False)]
            k = (3 * len(P)) // 4
            rate = 1000.0 * (d[-1] - d[k]) / (t[-1] - t[k]) if t[-1] > t[k] else 0.0
            row.update({"final_distance_km": float(d[-1]), "closest_km": float(d.min()),
                        "closest_time": float(t[int(np.argmin(d))]),
                        "left_area_time": float(t[out_of[0]]) if out_of else None,
                        "end_x_km": float(P[-1, 0]), "end_y_km": float(P[-1, 1]), "receding_m_s": float(rate)})
        row.update({"budget_steps": int(extra.get("node_limit_steps", 0)), "rescue_steps": int(extra.get("rescue", 0)),
                    "ending": "left the area" if row.get("left_area_time") is not None else "inside the area"})
        out.append(row)
    return out


@register("table-6.2", "Success rate of the five methods", page="study", group="study", heavy=True,
          figures={"table_6_2": _table_6_2})
def table_6_2(profile: str) -> Result:
    data = _arrays(profile)
    data["printed_success"] = dict(TABLE_6_2)   # out of 100: what the rule compares the counts with
    n = int(data["n"])
    rows = []
    for m in _present(data):
        ok = int(np.nansum(data[f"success_{m}"]))
        row = {"method": m, "name": NAMES[m], "scenarios": n, "success": ok, "success_pct": 100.0 * ok / n}
        if m in TABLE_6_2:
            row.update({"scenarios_thesis": 100, "success_thesis": TABLE_6_2[m],
                        "success_pct_thesis": float(TABLE_6_2[m])})
        rows.append(row)
    data["failures"] = {m: failures(study_records(profile), m, n) for m in THESIS_METHODS if m in _present(data)}
    by_scenario = {r["scenario"]: r for r in study_records(profile) if r["method"] == "M4"}
    for f in data["failures"].get("M4", []):
        if f["ending"] == "left the area" or f["status"] == "max_time":
            f["drift"] = drift(by_scenario[f["scenario"]], profile)
    notes = _missing_note(data)
    if n != 100:
        notes.append(f"Quick profile: {n} scenarios; the thesis counts successes out of 100 "
                     f"({', '.join(f'{m} {k}' for m, k in TABLE_6_2.items())}).")
    diffs = [r for r in rows if r["method"] in TABLE_6_2 and r["success"] != TABLE_6_2[r["method"]] * n / 100]
    if diffs:
        notes.append("Success counts differ for " + ", ".join(f"{r['method']} ({r['success']} of {n} vs "
                                                               f"{TABLE_6_2[r['method']]} of 100)" for r in diffs) +
                     ". Our scenarios are drawn by our seeded 6.6.1 generator, not the thesis' (which is not "
                     "printed); M5 fails exactly when the 0.08-risk cells wall the goal off (tested against a "
                     "flood fill), which some draws do.")
    notes.append(f"Status: a count is within the scatter of another draw of scenarios when Fisher's exact test of "
                 f"ours (k of {n}) against the printed (K of 100) does not reject equal success rates at the "
                 f"{SUCCESS_LEVEL:g} level: 'approximate' when every count is, 'differs' otherwise.")
    res = Result("table-6.2", "Success rate of the five methods", rows, notes, data=data)
    return res.set_status(*rule_status("table-6.2", res))


# -- table 6.1 --------------------------------------------------------------------------------
TABLE_6_1 = {  # most positive first, as printed
    "Threat modelling": "M3 M1 M5 M2 M4",
    "Safety": "M5 M2 M4 M3 M1",
    "Fast convergence": "M3 M1 M2 M4 M5",
    "Simplicity": "M5 M3 M2 M1 M4",
    "Global optimality": "M2 M1 M4 M3 M5",
    "Fast computation": "M3 M1 M2 M4 M5",
    "Flexibility": "M4 M3 M5 M1 M2",
}
#: How each measurable parameter is measured: (quantity, lower is better, description)
MEASURES = {
    "Safety": ("average_risk", "mean of the average risk over the successful runs"),
    "Fast convergence": ("flight_time", "median flight time to the goal"),
    "Fast computation": ("peak_waypoint_time", "median of the maximum time to compute a waypoint"),
    "Global optimality": ("risk_regret", "median excess of the path's risk integral over the best method's"),
}


@register("table-6.1", "Summarised comparison of the five methods (ranked from the measurements)", page="study",
          group="study",
          heavy=True)
def table_6_1(profile: str) -> Result:
    data = _arrays(profile)
    present = [m for m in THESIS_METHODS if m in set(data["methods"].tolist())]
    rows = []
    # risk integral per scenario: average risk x flight time (a regret against the best method per scenario)
    integ = np.array([data[f"average_risk_{m}"] * data[f"flight_time_{m}"] for m in present])
    ok = np.array([data[f"success_{m}"] > 0 for m in present])
    integ = np.where(ok, integ, np.nan)
    best = np.nanmin(integ, axis=0)
    for param, printed in TABLE_6_1.items():
        row: dict[str, Any] = {"parameter": param}
        if param in MEASURES:
            q, how = MEASURES[param]
            if q == "risk_regret":
                score = {m: float(np.nanmedian(integ[i] - best)) for i, m in enumerate(present)}
            elif q == "average_risk":
                score = {m: float(np.nanmean(np.where(data[f"success_{m}"] > 0, data[f"average_risk_{m}"], np.nan)))
                         for m in present}
            else:
                score = {m: _median(data, q, m) for m in present}
            ranking = sorted(present, key=lambda m: (np.nan_to_num(score[m], nan=np.inf), m))
            if is_timing(q):  # a measurement of the machine: shown under timing columns, no status rests on it
                row.update({"ranking": None, "measured_by": how + " (a measurement of the machine)",
                            "kendall_tau": None, "ranking_by_compute_time": " ".join(ranking),
                            "kendall_tau_by_compute_time": kendall_tau(ranking, printed.split())})
            else:
                row.update({"ranking": " ".join(ranking), "measured_by": how,
                            "kendall_tau": kendall_tau(ranking, printed.split())})
        else:
            row.update({"ranking": None, "measured_by": "qualitative (not measurable from runs)",
                        "kendall_tau": None})
        row["ranking_thesis"] = printed
        rows.append(row)
    notes = _missing_note(data) + [
        "The thesis' table is a qualitative ranking. Four of its rows can be measured from the runs and are "
        "ranked from our measurements (most positive first); Kendall's tau compares each with the printed order "
        "(1: same order, -1: reversed). Threat modelling, simplicity and flexibility are properties of the "
        "methods, not of runs: the printed order is kept and discussed in the book.",
        "Fast computation is ranked from measured computation times, which depend on the machine and its load: "
        "its ranking is shown under timing columns and the status does not rest on it.",
        f"Status: 'approximate' when every measured ranking agrees with the printed one, Kendall's tau at least "
        f"{KENDALL_MIN:g} (at most two of the ten pairs of methods in the other order, which 12 % of random "
        "orders reach; tau >= 0 passes 59 % of them), 'differs' otherwise."]
    missing = [m for m in THESIS_METHODS if m not in present]
    res = Result("table-6.1", "Summarised comparison of the five methods (ranked from the measurements)", rows,
                 notes, data=data)
    evidence = (Evidence("outside", f"not every method is in the study yet (missing: {', '.join(missing)})")
                if missing else None)
    return res.set_status(*rule_status("table-6.1", res, evidence))


# -- figures 6.11-6.17: the representative scenario ---------------------------------------------
def _scenario_fig(target: str, method: str | None, title: str):
    name = "fig_" + target[4:].replace(".", "_")

    @register(target, title, page="study", group="study", heavy=True,
              figures={name: _scenario_adapter(getattr(plots, name), method)})
    def f(profile: str) -> Result:
        data = _arrays(profile)
        rep = int(data["representative"])
        sc = random_scenario("comparison", rep)
        rows = [{"scenario": rep, "threats": len(sc.threats)}]
        notes = [f"Scenario {rep} of our seeded generator (seed {rep}); the thesis' scenario 23 is not printed, so "
                 "only the kind of picture can be compared."]
        if method is not None:
            if f"path_{method}" not in data:
                rows[0].update({"method": method, "reached": None})
                notes += _missing_note(data)
            else:
                i = rep
                rows[0].update({"method": method, "reached": bool(data[f"success_{method}"][i] > 0) if i < len(
                    data[f"success_{method}"]) else None,
                    "length": float(data[f"length_{method}"][i]), "peak_risk": float(data[f"peak_risk_{method}"][i]),
                    "average_risk": float(data[f"average_risk_{method}"][i]),
                    "flight_time": float(data[f"flight_time_{method}"][i])})
        res = Result(target, title, rows, notes, data=data)
        return res.set_status(*rule_status(target, res))

    return f


_scenario_fig("fig-6.11", None, "Scenario 23")
_scenario_fig("fig-6.12", "M4", "Scenario 23: MILP")
_scenario_fig("fig-6.13", "M2", "Scenario 23: visibility")
_scenario_fig("fig-6.14", "M3", "Scenario 23: probabilistic local minimisation")
_scenario_fig("fig-6.15", "M1", "Scenario 23: tuned Voronoi")
_scenario_fig("fig-6.16", "M5", "Scenario 23: bouncing, threshold 0.08")
_scenario_fig("fig-6.17", "M5-0.1", "Scenario 23: bouncing, threshold 0.1")


# -- figures 6.18-6.22: the hundred runs ---------------------------------------------------------
CLAIMS = {
    "fig-6.18": ("peak_waypoint_time", "Peak computation time for one hundred simulations",
                 "M3 is the fastest waypoint generator (lowest median peak time)",
                 lambda d, p: min(p, key=lambda m: _median(d, "peak_waypoint_time", m)) == "M3"),
    "fig-6.19": ("peak_risk", "Peak risk for one hundred simulations",
                 "M1 (Voronoi) sometimes passes through highly risky areas (max peak risk above 0.5)",
                 lambda d, p: float(np.nanmax(d["peak_risk_M1"])) > 0.5),
    "fig-6.20": ("average_risk", "Average risk for one hundred simulations",
                 "M5 (bouncing) finds the safest paths (lowest mean average risk over its successful runs)",
                 lambda d, p: min(p, key=lambda m: float(np.nanmean(np.where(d[f"success_{m}"] > 0,
                                                                              d[f"average_risk_{m}"], np.nan)))) == "M5"),
    "fig-6.21": ("total_compute_time", "Total computation time for one hundred simulations",
                 "M4 (MILP) is the most expensive (highest median total computation time)",
                 lambda d, p: max(p, key=lambda m: _median(d, "total_compute_time", m)) == "M4"),
    "fig-6.22": ("flight_time", "Flight time for one hundred simulations",
                 "M5 (bouncing) has the highest flight time (highest mean over the hundred runs)",
                 lambda d, p: max(p, key=lambda m: float(np.nanmean(d[f"flight_time_{m}"]))) == "M5"),
}


def _evidence(target: str, data: dict[str, Any], present: list[str]) -> str:
    """The number behind a claim of CLAIMS, for the cause."""
    q = CLAIMS[target][0]
    if target == "fig-6.19":
        return f"largest peak risk of M1 {float(np.nanmax(data['peak_risk_M1'])):.2f}"
    if target == "fig-6.20":
        vals = {m: float(np.nanmean(np.where(data[f"success_{m}"] > 0, data[f"average_risk_{m}"], np.nan)))
                for m in present}
        what = "mean average risk"
    elif target == "fig-6.22":
        vals = {m: float(np.nanmean(data[f"{q}_{m}"])) for m in present}
        return "mean flight time [s] " + ", ".join(f"{m} {v:.0f}" for m, v in vals.items())
    else:
        vals = {m: _median(data, q, m) for m in present}
        what = "median " + q.replace("_", " ") + " [s]"
    return what + " " + ", ".join(f"{m} {v:.3g}" for m, v in vals.items())


def _hundred_fig(target: str):
    q, title, claim, test = CLAIMS[target]

    name = "fig_" + target[4:].replace(".", "_")

    @register(target, title, page="study", group="study", heavy=True, figures={name: _per_scenario_adapter(getattr(plots, name), q)})
    def f(profile: str) -> Result:
        data = _arrays(profile)
        present = [m for m in THESIS_METHODS if m in set(data["methods"].tolist())]
        rows = [{"method": m, f"{q}_median": _median(data, q, m), f"{q}_mean": float(np.nanmean(data[f"{q}_{m}"])),
                 f"{q}_max": float(np.nanmax(data[f"{q}_{m}"]))} for m in present]
        if f"{q}_floored_{present[0] if present else ''}" in data:   # the thesis' scoring (6.6.1), beside ours
            for row in rows:
                x = data[f"{q}_floored_{row['method']}"]
                row.update({f"{q}_floored_mean": float(np.nanmean(x)), f"{q}_floored_max": float(np.nanmax(x))})
        needed = {"fig-6.19": ["M1"], "fig-6.20": ["M5"], "fig-6.21": ["M4"], "fig-6.18": ["M3"],
                  "fig-6.22": ["M5"]}[target]
        holds = bool(test(data, present)) if all(m in present for m in needed) and present else None
        timed = is_timing(q)
        # a claim about computation times is checked on this machine's measurements: a timing column
        evidence = _evidence(target, data, present) if holds is not None and not timed else None
        rows.append({"claim": claim, "holds_by_compute_time": holds, "holds_by_compute_time_thesis": True} if timed
                    else {"claim": claim, "holds": holds, "holds_thesis": True, "evidence": evidence})
        notes = _missing_note(data)
        if timed:
            notes.append("Computation times depend on the machine and its load: the claim is checked on this run's "
                         "measurements (a timing column) and the status does not rest on it.")
        elif holds is None:
            notes.append("The claim cannot be checked before every method it names is in the study.")
        elif not holds:
            notes.append(f"The thesis' statement does not hold in the study's runs: {claim}.")
        else:
            notes.append("The thesis prints these as plots without numbers; its statement about them holds in the "
                         "study's runs.")
        res = Result(target, title, rows, notes, data=data)
        return res.set_status(*rule_status(target, res))

    return f


for _t in CLAIMS:
    _hundred_fig(_t)
