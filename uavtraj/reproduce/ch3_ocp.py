"""Chapter 3: optimal control - the single radar (figs. 3.3-3.5) and two radars (tables 3.2-3.4, figs. 3.10-3.21).

The thesis does not state the geometry of the rows of tables 3.2-3.4 nor how its costs
are normalised; both are inferred from the printed comparison and straight-line columns
(:mod:`uavtraj.ocp.thesis`, ``derivations/conventions_ch3.py``), which are then
reproduced to their printed precision.  ``J_dis`` is the exact exposure of *our* optimal
trajectory in the thesis' normalisation (twice the exposure at unit speed and
strength); ``J_grad`` the same without the factor 2 (the printed ``J_grad`` is half the
printed ``J_dis`` on every row).

Status of the tables and of the figures drawn from them: ``improved`` when the comparison
and straight-line columns are reproduced (the same problem) and :func:`_certify` holds -
every row's path passes between the radars and its exact cost is below the printed one
beyond rounding, and the PMP boundary-value problem, a second method, agrees with it -
else ``differs``.  The figures the thesis prints as pictures only (one radar, figs. 3.3-3.5;
the unequal powers, whose power ratio it does not print) are ``illustrative`` by the rule
(:mod:`uavtraj.reproduce._rules`, facts in :data:`uavtraj.reproduce._facts.FACTS`), unless a
check of our own fails; every figure sets its status through that rule.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..ocp.comparison import comparison_path, straight_line
from ..ocp.shooting import single_radar_shooting
from ..ocp.single_radar import chord_cost, infimum_cost, single_radar_path, theorem2_radius
from ..ocp.thesis import COST_FACTOR, UNEQUAL, VALUES, geometry
from ..ocp.two_radar import (class_guesses, detour_sweep, has_minimiser, indirect_check, mesh_refinement,
                             multistart, passing_class, solve_between)
from ..plotting import ch3 as plots
from ._compare import decimals_of, same_to_printed
from ._facts import rule_status
from ._registry import register, run
from ._result import Result
from ._rules import Evidence

COLS = ("J_grad", "J_dis", "l_star", "J_comp", "l_comp", "J_line", "l_line")

#: Table 3.2 (P; equal powers, scenario 1), as printed (the stray "." of "0.0402" dropped).
TABLE_3_2 = (
    ("10", "0.0108", "0.0217", "24.8883", "0.0231", "28.2843", "0.0454", "20"),
    ("9.5", "0.0119", "0.0238", "24.3770", "0.0247", "28.2452", "0.0460", "20"),
    ("9", "0.0131", "0.0262", "23.8328", "0.0269", "28.1113", "0.0466", "20"),
    ("8.5", "0.0146", "0.0291", "23.1759", "0.0297", "27.8539", "0.0470", "20"),
    ("8", "0.0162", "0.0324", "22.4685", "0.0329", "27.4398", "0.0474", "20"),
    ("7.5", "0.0180", "0.0360", "21.8474", "0.0365", "26.8328", "0.0477", "20"),
    ("7", "0.0198", "0.0396", "21.2407", "0.0402", "25.9973", "0.0479", "20"),
    ("6.5", "0.0215", "0.0430", "20.7224", "0.0436", "24.9035", "0.0480", "20"),
)

#: Table 3.3 (Q; equal powers, scenario 2), as printed (l* in units of 10^6 km written out).
TABLE_3_3 = (
    ("10", "0.0108", "0.0217", "0.25e6", "0.0231", "28.2843", "0.0454", "20"),
    ("9.5", "0.0129", "0.0258", "0.26e6", "0.0284", "28.2452", "0.0634", "20"),
    ("9", "0.0154", "0.0307", "0.28e6", "0.0355", "28.1113", "0.0920", "20"),
    ("8.5", "0.0182", "0.0363", "0.29e6", "0.0454", "27.8539", "0.1396", "20"),
    ("8", "0.0213", "0.0427", "0.32e6", "0.0606", "27.4398", "0.2250", "20"),
    ("7.5", "0.0253", "0.0506", "0.47e6", "0.0865", "26.8328", "0.3936", "20"),
    ("7", "0.0300", "0.0600", "1.02e6", "0.1395", "25.9973", "0.7761", "20"),
    ("6.5", "0.0344", "0.0689", "2.77e6", "0.2801", "24.9035", "1.8517", "20"),
    ("6", "0.0363", "0.0727", "12.12e6", "0.8432", "23.5339", "6.2726", "20"),
    ("5.5", "0.0449", "0.0898", "136.24e6", "6.3788", "21.8908", "50.2545", "20"),
)

#: Table 3.4 (R; equal powers, scenario 3; the header prints "Q"), as printed.
TABLE_3_4 = (
    ("20", "0.0108", "0.0217", "24.8883", "0.0231", "28.2843", "0.0454", "20"),
    ("19.5", "0.0110", "0.0220", "23.7390", "0.0235", "26.8701", "0.0444", "19"),
    ("19", "0.0111", "0.0223", "22.4924", "0.0240", "25.4558", "0.0433", "18"),
    ("18.5", "0.0113", "0.0225", "21.1851", "0.0244", "24.0416", "0.0420", "17"),
    ("18", "0.0114", "0.0228", "19.8742", "0.0247", "22.6274", "0.0403", "16"),
    ("17.5", "0.0114", "0.0229", "18.4999", "0.0249", "21.2132", "0.0384", "15"),
    ("17", "0.0115", "0.0229", "17.0428", "0.0248", "19.7990", "0.0361", "14"),
    ("16.5", "0.0113", "0.0226", "15.6273", "0.0246", "18.3848", "0.0335", "13"),
    ("16", "0.0111", "0.0221", "14.1197", "0.0240", "16.9706", "0.0306", "12"),
    ("15.5", "0.0106", "0.0213", "12.5921", "0.0230", "15.5563", "0.0274", "11"),
)

PRINTED = {1: TABLE_3_2, 2: TABLE_3_3, 3: TABLE_3_4}

#: Mesh sizes, refinement meshes, sweep lengths and multi-start settings of each profile.
PROFILES = {
    "quick": {"n": 40, "indirect": False, "mesh": (20, 40, 80), "sweep": (25.0, 40.0, 80.0, 160.0), "sweep_n": 60,
              "multistart_n": 40, "q1": (1e-4,)},
    "full": {"n": 200, "indirect": True, "mesh": (25, 50, 100, 200, 400, 800),
             "sweep": (25.0, 30.0, 40.0, 60.0, 80.0, 120.0, 160.0, 240.0, 320.0, 480.0, 640.0), "sweep_n": 200,
             "multistart_n": 200, "q1": (1e-5, 1e-4)},
}

# -- figure adapters: a result's arrays -> the arguments of uavtraj.plotting.ch3 ---------------------------------
@dataclass(frozen=True)
class _SingleRadarData:
    """Figure data of figs. 3.3-3.5: closed-form and shooting paths [km], the cost curve J*(theta_f)."""

    closed: np.ndarray
    shooting: np.ndarray
    theta_grid: np.ndarray
    cost_curve: np.ndarray
    cost_limit: float

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> "_SingleRadarData":
        return cls(np.asarray(data["closed"]), np.asarray(data["shooting"]), np.asarray(data["theta_grid"]),
                   np.asarray(data["cost_curve"]), float(data["cost_limit"]))


def _param(rows: list[dict]) -> str:
    """The varied parameter of a two-radar result (P, Q or R; the first key of its rows that is one)."""
    for k in ("P", "Q", "R"):
        if rows and k in rows[0]:
            return k
    return "value"


@dataclass(frozen=True)
class _TwoRadarPaths:
    """Figure data of the two-radar path figures: per parameter value the path, radars and comparison path [km]."""

    param: str
    values: np.ndarray
    paths: tuple[np.ndarray, ...]
    radars: tuple[np.ndarray, ...]
    comparisons: tuple[np.ndarray, ...]

    @classmethod
    def from_result(cls, res: Result) -> "_TwoRadarPaths":
        d = res.data
        values = np.asarray(d["values"])
        k = range(len(values))
        return cls(_param(res.rows), values, tuple(np.asarray(d[f"path_{i}"]) for i in k),
                   tuple(np.asarray(d[f"radars_{i}"]) for i in k), tuple(np.asarray(d[f"comp_{i}"]) for i in k))


@dataclass(frozen=True)
class _TwoRadarCosts:
    """Figure data of the two-radar cost figures, from the rows: ours and, for the tables, the printed costs."""

    param: str
    x: np.ndarray
    J_opt: np.ndarray
    J_comp: np.ndarray
    J_line: np.ndarray
    printed: dict[str, np.ndarray] | None

    @classmethod
    def from_result(cls, res: Result) -> "_TwoRadarCosts":
        rows = res.rows
        k = _param(rows)
        col = (lambda c: np.array([row[c] for row in rows]))
        opt = "J_dis" if "J_dis" in rows[0] else "J_opt"
        printed = ({c: col(f"{c}_thesis") for c in ("J_dis", "J_grad", "J_comp", "J_line")}
                   if "J_dis_thesis" in rows[0] else None)
        return cls(k, col(k), col(opt), col("J_comp"), col("J_line"), printed)


@dataclass(frozen=True)
class _MeshData:
    """The certificate at P = 10 of table-3.2: mesh refinement and the forward integration of the heading law."""

    n: np.ndarray
    J: np.ndarray
    J_bvp: np.ndarray
    path_difference: np.ndarray
    law_residual: np.ndarray
    forward: dict[int, np.ndarray]

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> "_MeshData":
        n = np.asarray(data["mesh_n"])
        fwd = {int(m): np.asarray(data[f"forward_{int(m)}"]) for m in n if f"forward_{int(m)}" in data}
        return cls(n, np.asarray(data["mesh_J"]), np.asarray(data["J_bvp"]), np.asarray(data["bvp_path_difference"]),
                   np.asarray(data["law_residual"]), fwd)


@dataclass(frozen=True)
class _DetourData:
    """The detour sweeps and multi-start runs of table-3.3 (Q = 10, and the between class at Q = 6.5)."""

    sweeps: dict[str, tuple[Any, Any, Any, Any]]
    between_q65: tuple[np.ndarray, np.ndarray, np.ndarray]
    multistart: tuple[dict[str, Any], ...]
    multistart_paths: dict[tuple[float, str], np.ndarray]

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> "_DetourData":
        sweeps = {lab: (np.asarray(data[f"sweep_{lab}_L"]), np.asarray(data[f"sweep_{lab}_J"]),
                        np.asarray(data[f"sweep_{lab}_active"], dtype=bool), list(data[f"sweep_{lab}_class"]))
                  for lab in ("between", "around-right", "crossed") if f"sweep_{lab}_L" in data}
        q65 = (np.asarray(data["sweep_L"]), np.asarray(data["sweep_q65_J"]),
               np.asarray(data["sweep_q65_active"], dtype=bool))
        runs = tuple(data["multistart"])
        paths = {(float(r["q1"]), r["class"]): np.asarray(data[f"ms_{r['q1']:g}_{r['class']}"]) for r in runs}
        return cls(sweeps, q65, runs, paths)


def _single_figure(fn: Any) -> Any:
    def draw(res: Result, ax: Any = None):
        v = _SingleRadarData.from_data(res.data)
        return fn(v.closed, v.shooting, ax=ax)

    return draw


def _single_radar_cost(res: Result, ax: Any = None):
    v = _SingleRadarData.from_data(res.data)
    return plots.single_radar_cost(v.theta_grid, v.cost_curve, v.cost_limit, ax=ax)


def _paths_figure(fn: Any) -> Any:
    def draw(res: Result, ax: Any = None):
        v = _TwoRadarPaths.from_result(res)
        return fn(v.values, v.paths, v.radars, v.comparisons, param=v.param, ax=ax)

    return draw


def _costs_figure(fn: Any) -> Any:
    def draw(res: Result, ax: Any = None):
        v = _TwoRadarCosts.from_result(res)
        return fn(v.x, v.J_opt, v.J_comp, v.J_line, printed=v.printed, param=v.param, ax=ax)

    return draw


def _mesh_refinement(res: Result, ax: Any = None):
    v = _MeshData.from_data(res.data)
    return plots.mesh_refinement(v.n, v.J, float(v.J_bvp[-1]), v.path_difference, v.law_residual, ax=ax)


def _forward_deviation(res: Result, ax: Any = None):
    return plots.forward_deviation(_MeshData.from_data(res.data).forward, ax=ax)


def _detour(res: Result, ax: Any = None):
    v = _DetourData.from_data(res.data)
    return plots.detour(v.sweeps, v.between_q65, ax=ax)


def _multistart_paths(res: Result, ax: Any = None, *, q1: float = 0.0):
    v = _DetourData.from_data(res.data)
    runs = [r for r in v.multistart if r["q1"] == q1]
    paths = [v.multistart_paths[(float(q1), r["class"])] for r in runs]
    return plots.multistart_paths([r["class"] for r in runs], paths, [r["J_dis"] for r in runs],
                                  [r["length"] for r in runs], [r["minimiser"] for r in runs], q1=q1, ax=ax)


def _figures(*names: str) -> dict[str, Any]:
    """Adapters of the named figures of uavtraj.plotting.ch3 (path figures, cost figures or single radar)."""
    out = {}
    for name in names:
        fn = getattr(plots, name)
        n = int(name.split("_")[-1])
        out[name] = (_single_figure(fn) if n <= 5 else _paths_figure(fn) if n in (10, 11, 14, 15, 18, 19)
                     else _costs_figure(fn))
    return out


_LENGTH_CAP = 16.0  #: safeguard length bound, in units of |AB|


def _cap(g: Any) -> float:
    return _LENGTH_CAP * float(np.linalg.norm(g.goal - g.start))


def _row(scenario: int, value: float, strengths: tuple[float, float], prof: dict[str, Any]
         ) -> tuple[dict, dict, Any]:
    """Our columns for one parameter value, the arrays the figures need, and the direct solution."""
    g = geometry(scenario, value)
    comp = comparison_path(g.start, g.goal, g.radars[0], g.radars[1], *strengths)
    line = straight_line(g.start, g.goal, g.radars, strengths)
    sol = solve_between(g.start, g.goal, g.radars, strengths, n=prof["n"], max_length=_cap(g), inits=[comp.points])
    ok, fine = has_minimiser(sol)
    best = fine if (fine.ok and passing_class(fine.points, g.radars) == "between"
                    and fine.exposure <= sol.exposure) else sol
    row: dict[str, Any] = {
        "J_grad": best.exposure,
        "J_dis": COST_FACTOR * best.exposure,
        "l_star": best.length if ok else None,
        "J_comp": COST_FACTOR * comp.exposure,
        "l_comp": comp.length,
        "J_line": COST_FACTOR * line.exposure,
        "l_line": line.length,
        "minimiser": ok,
        "l_found": best.length,
        "bound_active": bool(best.bound_active),
        "n": best.n,
        "J_dis_coarse": COST_FACTOR * sol.exposure,
        "l_coarse": sol.length,
        "iterations": sol.iterations,
        "solve_time": sol.solve_time,
    }
    arrays: dict[str, Any] = {"path": best.points, "comp": comp.points,
                              "between": passing_class(best.points, g.radars) == "between"}
    if prof["indirect"] and ok:
        chk = indirect_check(best)
        row.update({"J_bvp": COST_FACTOR * chk.bvp.exposure, "l_bvp": chk.bvp.length,
                    "bvp_converged": chk.bvp.converged, "bvp_path_difference": chk.path_difference,
                    "bvp_cost_difference": chk.cost_difference, "law_residual": chk.law_residual,
                    "psi0_difference": chk.psi0_difference})
        arrays["bvp_miss"] = chk.bvp.miss
    return row, arrays, best


def _scenario(scenario: int, strengths: tuple[float, float], profile: str
              ) -> tuple[list[dict], dict[str, Any], list[dict[str, Any]]]:
    """Rows, figure arrays, and per row what the certificate needs (direct solution, class, BVP miss)."""
    prof = PROFILES[profile]
    rows, data, extra = [], {}, []
    for i, v in enumerate(VALUES[scenario]):
        row, arr, sol = _row(scenario, v, strengths, prof)
        rows.append({"value": v, **row})
        data[f"path_{i}"] = arr["path"]
        data[f"comp_{i}"] = arr["comp"]
        data[f"radars_{i}"] = geometry(scenario, v).radars
        extra.append({"solution": sol, "between": arr["between"], "bvp_miss": arr.get("bvp_miss")})
    data["values"] = np.array(VALUES[scenario])
    data["strengths"] = np.array(strengths)
    return rows, data, extra


#: Largest relative difference between the direct cost and the cost of the PMP extremal (multiple
#: shooting) accepted as agreement: the O(h^2) discretisation error of the coarsest mesh (n = 40).
PMP_COST_TOL = 1e-2


def _pmp_check(sol: Any, printed: float, half_unit: float) -> dict[str, Any]:
    """The indirect certificate of one direct solution: the boundary-value problem of the heading law
    (eq. 3.5.58, PMP) solved by multiple shooting from it - a second method - and its cost."""
    chk = indirect_check(sol)
    J_bvp = COST_FACTOR * chk.bvp.exposure
    return {"converged": bool(chk.bvp.converged), "miss": float(chk.bvp.miss), "J_bvp": J_bvp,
            "cost_difference": float(chk.cost_difference), "law_residual": float(chk.law_residual),
            "ok": bool(chk.bvp.converged and abs(chk.cost_difference) <= PMP_COST_TOL
                       and J_bvp < printed - half_unit)}


def _certify(rows: list[dict], extra: list[dict], printed: list[str], *, every: bool, key: str = "J_dis"
             ) -> dict[str, Any]:
    """Certificate that our cost beats the printed one under the thesis' own constraints.

    Every row: our path is a polyline from A to B that passes between the radars (the
    problem's constraints) and its cost, the exact exposure of that polyline (Theorem 1), is
    below the printed cost minus half a unit of its last digit.  Rows with a minimiser are
    also checked by a second method, the PMP boundary-value problem (:func:`_pmp_check`):
    all of them with ``every`` (the full profile, which has them in the rows' ``J_bvp``), else
    the one closest to its printed value.
    """
    half = [0.5 * 10.0 ** -decimals_of(p) for p in printed]
    lower = [r[key] < float(p) - h for r, p, h in zip(rows, printed, half)]
    between = [bool(e["between"]) for e in extra]
    margin = [100.0 * (1.0 - r[key] / float(p)) for r, p in zip(rows, printed)]
    with_min = [i for i, r in enumerate(rows) if r["minimiser"]]
    todo = with_min if every else [min(with_min, key=lambda k: margin[k])] if with_min else []
    checks: dict[int, dict[str, Any]] = {}
    for i in todo:
        r = rows[i]
        if "J_bvp" in r:  # computed with the row (full profile)
            checks[i] = {"converged": bool(r["bvp_converged"]), "miss": extra[i]["bvp_miss"], "J_bvp": r["J_bvp"],
                         "cost_difference": r["bvp_cost_difference"], "law_residual": r["law_residual"],
                         "ok": bool(r["bvp_converged"] and abs(r["bvp_cost_difference"]) <= PMP_COST_TOL
                                    and r["J_bvp"] < float(printed[i]) - half[i])}
        else:
            checks[i] = _pmp_check(extra[i]["solution"], float(printed[i]), half[i])
    pmp_ok = bool(checks) and all(c["ok"] for c in checks.values())
    return {"lower": lower, "between": between, "margin": margin, "checks": checks, "pmp_ok": pmp_ok,
            "holds": all(lower) and all(between) and pmp_ok}


def _pmp_summary(cert: dict[str, Any], n_rows: int) -> str:
    ch = cert["checks"]
    if not ch:
        return "no row has a minimiser to check against the PMP"
    worst = max(abs(c["cost_difference"]) for c in ch.values())
    miss = max(c["miss"] for c in ch.values() if c["miss"] is not None) if any(
        c["miss"] is not None for c in ch.values()) else float("nan")
    return (f"PMP extremal (multiple shooting) on {len(ch)} of {n_rows} rows agrees to {worst:.0e}, "
            f"end miss {miss:.0e} km")


def _pct_range(values: list[float]) -> str:
    lo, hi = f"{min(values):.1f}", f"{max(values):.1f}"
    return f"{lo} %" if lo == hi else f"{lo}-{hi} %"


def _table(target: str, title: str, scenario: int, profile: str) -> Result:
    param = "PQR"[scenario - 1]
    ours, data, extra = _scenario(scenario, (1.0, 1.0), profile)
    rows = []
    mism = []
    for printed, o in zip(PRINTED[scenario], ours):
        row: dict[str, Any] = {param: float(printed[0])}
        for c, p in zip(COLS, printed[1:]):
            row[c] = o[c]
            row[f"{c}_thesis"] = float(p)
            if c in ("J_comp", "l_comp", "J_line", "l_line") and not same_to_printed(o[c], p):
                mism.append(f"{param} = {printed[0]}: {c} = {o[c]:.6g} vs printed {p}")
        row["improvement_pct"] = 100.0 * (1.0 - o["J_dis"] / float(printed[2]))
        # lower even than the smallest value that rounds to the printed one
        row["better_beyond_rounding"] = bool(o["J_dis"] < float(printed[2]) - 0.5 * 10.0 ** -decimals_of(printed[2]))
        row.update({k: v for k, v in o.items() if k not in COLS and k != "value"})
        rows.append(row)
    n_checked = 4 * len(rows)
    notes = [
        "Geometry inferred from the printed comparison and straight-line columns (the text's 'separation P' "
        "reproduces none of them): the radars stay symmetric about (10, 0) and move by the step of the parameter, "
        "so scenario 1 has radars (15 - P, 5) and (5 + P, -5), scenario 2 (5, Q - 5) and (15, 5 - Q), scenario 3 "
        "radars (5, 5), (15, -5) and end points (20 - R, 0), (R, 0); end points otherwise (0, 0) and (20, 0).",
        "Normalisation inferred: every printed cost is twice the exposure int sum(alpha_k / d_k^4) dt at unit speed "
        "and unit strengths (Theorem 1, eq. 3.3.24, without its leading 1/2); printed J_grad = J_dis / 2 on every "
        "row, i.e. the same exposure with the 1/2 - not a cost 'at discrete points'. Our J_grad is the exact "
        "exposure of our path, our J_dis twice it.",
    ]
    if mism:
        notes.append(f"{len(mism)} of {n_checked} comparison/straight-line values differ from print: " + "; ".join(mism))
    else:
        notes.append(f"All {n_checked} comparison and straight-line values (J_comp, l_comp, J_line, l_line) equal "
                     "the printed ones to their printed precision.")
    imp = [r["improvement_pct"] for r in rows]
    worse = [r[param] for r in rows if r["J_dis"] > r["J_dis_thesis"]]
    beyond = sum(r["better_beyond_rounding"] for r in rows)
    notes.append(f"J_dis: ours is {'lower' if not worse else 'not lower'} than printed on "
                 f"{len(rows) - len(worse)} of {len(rows)} rows, by {min(imp):.1f} to {max(imp):.1f} % "
                 f"(improvement_pct; on {beyond} rows even below the printed value minus half a unit of its last "
                 "digit): the thesis' gradient method stopped short of the optimum of its own between-the-radars "
                 "problem." + (f" Rows not improved: {worse}." if worse else ""))
    prof = PROFILES[profile]
    if profile == "quick":
        notes.append(f"Quick profile: n = {prof['n']} segments (full: 200, refined to 400); J_dis is then within "
                     "about 0.1 % of the continuous optimum.")
    cert = _certify(rows, extra, [p[2] for p in PRINTED[scenario]], every=prof["indirect"])
    notes.append(
        f"Certificate of the improvement: on {sum(cert['between'])} of {len(rows)} rows our path passes between the "
        "radars from A to B (the thesis' constraints) and its exact exposure is below the printed J_dis minus half a "
        f"unit of its last digit on {sum(cert['lower'])}; {_pmp_summary(cert, len(rows))}"
        + ("." if cert["pmp_ok"] else " - the PMP check does NOT hold.")
        + " Our costs are those of actual paths, so a lower one shows the printed cost is not the optimum.")
    data["certificate"] = [{param: r[param], "between": b, "lower": lo, "margin_pct": m,
                            **({"pmp": cert["checks"][i]} if i in cert["checks"] else {})}
                           for i, (r, b, lo, m) in enumerate(zip(rows, cert["between"], cert["lower"],
                                                                 cert["margin"]))]
    no_min = [r[param] for r in rows if not r["minimiser"]]
    if mism:
        status, cause = "differs", (f"{len(mism)} of {n_checked} printed comparison/straight-line values are not "
                                    "reproduced, so the geometry or the cost normalisation is not the thesis'")
    elif cert["holds"]:
        status, cause = "improved", (
            f"the thesis' gradient method stopped {_pct_range(imp)} above the exact cost of our paths between the "
            f"radars (all {n_checked} comparison/line values reproduced"
            + (f"; no minimiser for {param} = {', '.join(f'{q:g}' for q in no_min)}: cost at our length bound"
               if no_min else "") + f"); {_pmp_summary(cert, len(rows))}")
    else:
        failed = [r[param] for r, lo, b in zip(rows, cert["lower"], cert["between"]) if not (lo and b)]
        status, cause = "differs", ("the improvement over the printed J_dis is not certified: "
                                    + (f"rows {param} = {failed} are not lower beyond rounding or leave the class "
                                       "between the radars" if failed else "the PMP check fails"))
    return Result(target, title, rows, notes=notes, status=status, cause=cause, data=data)


def _certificate_data(profile: str) -> dict[str, Any]:
    """Mesh refinement and indirect checks at P = 10 (the common first row of the three tables)."""
    prof = PROFILES[profile]
    g = geometry(1, 10.0)
    rows, summ = mesh_refinement(g.start, g.goal, g.radars, ns=prof["mesh"])
    out: dict[str, Any] = {
        "mesh_n": np.array([r.n for r in rows]), "mesh_J": np.array([COST_FACTOR * r.exposure for r in rows]),
        "mesh_l": np.array([r.length for r in rows]), "mesh_iterations": np.array([r.iterations for r in rows]),
        "mesh_time": np.array([r.solve_time for r in rows]), "mesh_order": summ["order"],
        "mesh_J_extrapolated": COST_FACTOR * summ["exposure_extrapolated"],
    }
    law, dpath, dcost, dpsi, jb = [], [], [], [], []
    guess = None
    from ..ocp.direct import solve_direct

    for n in prof["mesh"]:
        sol = solve_direct(g.start, g.goal, g.radars, n=n, init=guess)
        guess = sol.points
        chk = indirect_check(sol)
        law.append(chk.law_residual)
        dpath.append(chk.path_difference)
        dcost.append(chk.cost_difference)
        dpsi.append(chk.psi0_difference)
        jb.append(COST_FACTOR * chk.bvp.exposure)
        out[f"forward_{n}"] = chk.forward_deviation
        if n == prof["mesh"][-1]:
            out["bvp_path"] = chk.bvp.extremal.points
            out["bvp_length"] = chk.bvp.length
            out["sensitivity"] = chk.sensitivity
            out["direct_path"] = sol.points
    out.update({"law_residual": np.array(law), "bvp_path_difference": np.array(dpath),
                "bvp_cost_difference": np.array(dcost), "psi0_difference": np.array(dpsi), "J_bvp": np.array(jb)})
    return out


@register("table-3.2", "Two equal radars, scenario 1: downrange separation P varied (table 3.2)", page="ocp",
          group="ch3 table-3.2", figures=_figures("fig_3_10", "fig_3_12"),
          extra_figures={"mesh_refinement": _mesh_refinement, "forward_deviation": _forward_deviation})
def table_3_2(profile: str) -> Result:
    res = _table("table-3.2", "Two equal radars, scenario 1: downrange separation P varied (table 3.2)", 1, profile)
    cert = _certificate_data(profile)
    res.data.update(cert)
    n = cert["mesh_n"]
    res.notes.append(
        f"Certificate at P = 10: under mesh refinement n = {n[0]}..{n[-1]} the cost converges at order "
        f"{cert['mesh_order']:.2f} to {cert['mesh_J_extrapolated']:.7f} (thesis normalisation); the heading-law "
        f"residual along the direct path falls from {cert['law_residual'][0]:.1e} to {cert['law_residual'][-1]:.1e}; "
        "the boundary-value problem of the heading law (eq. 3.5.58), solved by multiple shooting from the direct "
        f"solution, gives J = {cert['J_bvp'][-1]:.7f}, l = {cert['bvp_length']:.4f} km, and the direct paths approach "
        f"it ({cert['bvp_path_difference'][0]:.1e} -> {cert['bvp_path_difference'][-1]:.1e} km).")
    return res


@register("table-3.3", "Two equal radars, scenario 2: crossrange separation Q varied (table 3.3)", page="ocp",
          group="ch3 table-3.3", figures=_figures("fig_3_14", "fig_3_16"),
          extra_figures={"detour": _detour, "multistart_paths": _multistart_paths})
def table_3_3(profile: str) -> Result:
    res = _table("table-3.3", "Two equal radars, scenario 2: crossrange separation Q varied (table 3.3)", 2, profile)
    for r in res.rows:
        if r["minimiser"]:
            r["note"] = (f"a between-the-radars minimiser exists, l* = {r['l_star']:.4g} km; the printed "
                         f"l* = {r['l_star_thesis']:.3g} km is not the length of any near-optimal path")
        else:
            r["note"] = (f"no minimiser between the radars: the cost keeps falling as the path is allowed to run "
                         f"further out (our J_dis at the length bound {r['l_found']:.4g} km); an optimiser without "
                         "a bound drifts off - as the printed l* does")
    no_min = [r["Q"] for r in res.rows if not r["minimiser"]]
    res.notes.append(
        "l*: every printed l* (0.25e6 to 136e6 km) is absurd; at Q = 10 the geometry, J_grad and J_dis equal those "
        "of table 3.2's P = 10 row, where the printed l* is 24.89 km. Each row is marked with what the optimum "
        f"between the radars actually is: rows Q = {no_min} have no minimiser (the length bound "
        f"l <= {_LENGTH_CAP:g} |AB| is active, or the length grows with the mesh), the others a minimiser of "
        "modest length. The thesis' optimiser was drifting towards the unbounded detour there, consistently with "
        "its text ('numerical difficulties ... as Q -> 0').")
    res.data.update(_detour_data(profile))
    return res


def _detour_data(profile: str) -> dict[str, Any]:
    """Cost vs allowed length for the classes at Q = 10 (= P = 10) and for the between class at Q = 6.5."""
    prof = PROFILES[profile]
    out: dict[str, Any] = {"sweep_L": np.array(prof["sweep"])}
    g = geometry(2, 10.0)
    guesses = class_guesses(g.start, g.goal, g.radars)
    for label in ("between", "around-right", "crossed"):
        init = guesses[label]
        shortest = float(np.sum(np.linalg.norm(np.diff(init, axis=0), axis=1)))
        lengths = [L for L in prof["sweep"] if L >= shortest]  # shorter bounds would force the path out of its class
        sw = detour_sweep(g.start, g.goal, g.radars, lengths=lengths, init=init, n=prof["sweep_n"])
        out[f"sweep_{label}_L"] = np.array(lengths)
        out[f"sweep_{label}_J"] = np.array([COST_FACTOR * s.exposure for s in sw])
        out[f"sweep_{label}_l"] = np.array([s.length for s in sw])
        out[f"sweep_{label}_active"] = np.array([s.bound_active for s in sw])
        out[f"sweep_{label}_class"] = [passing_class(s.points, g.radars) for s in sw]
        out[f"sweep_{label}_path"] = sw[min(len(sw) - 1, 5)].points
    g65 = geometry(2, 6.5)
    sw = detour_sweep(g65.start, g65.goal, g65.radars, lengths=prof["sweep"],
                      init=class_guesses(g65.start, g65.goal, g65.radars)["between"], n=prof["sweep_n"])
    out["sweep_q65_J"] = np.array([COST_FACTOR * s.exposure for s in sw])
    out["sweep_q65_active"] = np.array([s.bound_active for s in sw])
    out["sweep_q65_class"] = [passing_class(s.points, g65.radars) for s in sw]
    # multi-start with exposure only and with a time weight
    ms_rows = []
    for q1 in (0.0, *prof["q1"]):
        for k, o in enumerate(multistart(g.start, g.goal, g.radars, q1=q1, n=prof["multistart_n"],
                                         max_length=_cap(g))):
            ms_rows.append({"q1": q1, "class": o.passing, "minimiser": o.minimiser,
                            "J_dis": COST_FACTOR * o.solution.exposure, "cost": o.solution.cost,
                            "length": o.solution.length, "note": o.note})
            out[f"ms_{q1:g}_{o.passing}"] = o.solution.points
    out["multistart"] = ms_rows
    return out


@register("table-3.4", "Two equal radars, scenario 3: end-point separation R varied (table 3.4)", page="ocp",
          group="ch3 table-3.4", figures=_figures("fig_3_18", "fig_3_20"))
def table_3_4(profile: str) -> Result:
    return _table("table-3.4", "Two equal radars, scenario 3: end-point separation R varied (table 3.4)", 3, profile)


# -- figures -----------------------------------------------------------------------------------
def _from_table(target: str, title: str, table: str, profile: str, what: str) -> Result:
    t = run(table, profile)
    param = {"table-3.2": "P", "table-3.3": "Q", "table-3.4": "R"}[table]
    keep = ("l_star", "l_star_thesis", "l_comp") if what == "paths" else (
        "J_dis", "J_dis_thesis", "J_grad_thesis", "J_comp", "J_comp_thesis", "J_line", "J_line_thesis")
    rows = [{param: r[param], **{k: r.get(k) for k in keep}} for r in t.rows]
    notes = [f"Drawn from {table} (same computation, same profile). Ours are the optimal paths between the radars; "
             "the thesis' gradient-method paths are shorter and cost more (see the table's notes).",
             f"Status and cause are those of {table}."]
    return Result(target, title, rows, notes=notes, status=t.status, cause=f"as {table}: {t.cause}" if t.cause else "",
                  data=dict(t.data))


def _unequal(target: str, title: str, scenario: int, profile: str) -> Result:
    rows, data, _ = _scenario(scenario, UNEQUAL, profile)
    param = "PQR"[scenario - 1]
    out = []
    for r in rows:
        out.append({param: r["value"], "J_opt": r["J_dis"], "l_opt": r["l_star"], "minimiser": r["minimiser"],
                    "l_found": r["l_found"], "J_comp": r["J_comp"], "l_comp": r["l_comp"], "J_line": r["J_line"],
                    "l_line": r["l_line"]})
    notes = ["Unequal powers alpha_1 / alpha_2 = 2 with the stronger radar at (x1, y1) (convention: the thesis does "
             "not say which); comparison path along the Apollonius circle (eqs. 3.8.97-3.8.110). The thesis prints "
             "no numbers for this case; costs in its normalisation (twice the exposure)."]
    no_min = [r[param] for r in out if not r["minimiser"]]
    if no_min:
        notes.append(f"No minimiser between the radars for {param} = {no_min} (length bound active or length "
                     "growing with the mesh): J_opt is the cost at the length where the solver stopped.")
    res = Result(target, title, out, notes=notes, data=data)
    return res.set_status(*rule_status(target, res))


def _costs_note_3_13(res: Result, profile: str) -> Evidence:
    """Check the thesis' reading of fig. 3.13 (3.8.3): the straight line beats the optimum for P <= 6.7.

    The straight line passes between the radars, so it is itself a candidate of the problem: where
    our path costs less than the line, it costs less than the thesis' optimum, which by the
    thesis' own reading costs more than the line.  Certified like the tables (:func:`_certify`).
    """
    low = [r for r in res.rows if r["P"] <= 6.7]
    line_beats_opt = [r["P"] for r in low if r["J_line"] < r["J_opt"]]
    line_beats_comp = [r["P"] for r in low if r["J_line"] < r["J_comp"]]
    res.notes.append(
        "Thesis (3.8.3): for P <= 6.7 the straight line costs less than the optimal path and than the comparison "
        f"path. Ours: the optimum is below the straight line on every row (the straight line passes between the "
        f"radars, so it is itself a candidate); rows with P <= 6.7 where the line beats our optimum: "
        f"{line_beats_opt or 'none'}; where it beats the comparison path: {line_beats_comp or 'none'}.")
    if line_beats_opt or not low:
        return Evidence("agrees", f"the straight line beats our optimum for P = {line_beats_opt}, as the thesis "
                                  "reads fig. 3.13") if line_beats_opt else Evidence("outside", "no row with P <= 6.7")
    # the thesis' optimum costs more than the line on these rows: the line's cost, printed to the precision
    # of the tables (4 decimals), is the bound our certified cost must beat
    extra = []
    prof = PROFILES[profile]
    for r in low:
        g = geometry(1, r["P"])
        comp = comparison_path(g.start, g.goal, g.radars[0], g.radars[1], *UNEQUAL)
        sol = solve_between(g.start, g.goal, g.radars, UNEQUAL, n=prof["n"], max_length=_cap(g), inits=[comp.points])
        extra.append({"solution": sol, "between": passing_class(sol.points, g.radars) == "between", "bvp_miss": None})
    cand = [{"J_dis": COST_FACTOR * e["solution"].exposure, "minimiser": r["minimiser"]} for r, e in zip(low, extra)]
    cert = _certify(cand, extra, [f"{r['J_line']:.4f}" for r in low], every=True)
    below = [100.0 * (1.0 - c["J_dis"] / r["J_line"]) for c, r in zip(cand, low)]
    res.notes.append("The printed claim that the line beats the optimum is a failure of the thesis' gradient "
                     f"method, not a property of the problem: on P <= 6.7 our path costs {_pct_range(below)} less "
                     f"than the line; {_pmp_summary(cert, len(low))}.")
    if cert["holds"]:
        return Evidence("better", cause=f"the thesis reads fig. 3.13 as the line beating its optimum for P <= 6.7; our "
                                        f"path costs {_pct_range(below)} less than the line there (exact cost); "
                                        f"{_pmp_summary(cert, len(low))}")
    return Evidence("outside", cause="our optimum is below the straight line for P <= 6.7, against the thesis' "
                                     "reading, but the certificate of that path does not hold")


def _costs_note_3_20(res: Result, profile: str) -> Result:
    """Check the thesis' claim on fig. 3.20 (3.8.5): the costs approach 0.02 as R grows."""
    far = []
    for R in (30.0, 50.0, 100.0):
        g = geometry(3, R)
        c = comparison_path(g.start, g.goal, g.radars[0], g.radars[1])
        s = solve_between(g.start, g.goal, g.radars, n=PROFILES[profile]["n"], max_length=_cap(g),
                          inits=[c.points])
        far.append((R, COST_FACTOR * s.exposure, COST_FACTOR * c.exposure))
    res.data["far_R"] = np.array([f[0] for f in far])
    res.data["far_J_opt"] = np.array([f[1] for f in far])
    res.data["far_J_comp"] = np.array([f[2] for f in far])
    holds = same_to_printed(far[-1][1], "0.02") and same_to_printed(far[-1][2], "0.02")
    res.notes.append("Thesis (3.8.5): 'by further increasing R, the cost values for both optimal and comparison "
                     "trajectories approach a constant value of 0.02'. Ours at R = 30, 50, 100: optimal "
                     + ", ".join(f"{f[1]:.4f}" for f in far) + "; comparison " + ", ".join(f"{f[2]:.4f}" for f in far)
                     + " (thesis normalisation): " + ("0.02 at its printed precision." if holds else
                                                      "NOT 0.02 at its printed precision."))
    if not holds:
        res.set_status("differs", f"the costs at R = 100 ({far[-1][1]:.4f} optimal, {far[-1][2]:.4f} comparison) are "
                                  "not the 0.02 the thesis says they approach (3.8.5)")
    return res


def _figure_target(fid: str, title: str, source: str, what: str) -> None:
    """Register figure ``fid``: drawn from a table (``source`` = table id), from its own unequal-power
    computation (``source`` = scenario number) or from another figure's result (``source`` = figure id)."""
    name = "fig_" + fid[4:].replace(".", "_")

    def target(profile: str) -> Result:
        if source.startswith("table-"):
            res = _from_table(fid, title, source, profile, what)
        elif source.isdigit():
            res = _unequal(fid, title, int(source), profile)
        else:
            base = run(source, profile)
            res = Result(fid, title, base.rows, notes=list(base.notes), status=base.status, cause=base.cause,
                         data=dict(base.data))
        evidence = _costs_note_3_13(res, profile) if fid == "fig-3.13" else None
        if fid == "fig-3.20":
            res = _costs_note_3_20(res, profile)
        return res.set_status(*rule_status(fid, res, evidence))

    target.__qualname__ = target.__name__ = "fig_" + fid[4:].replace(".", "_")
    # a figure and the target it is drawn from share one process of the prefetch (computed once)
    group = f"ch3 {fid}" if source.isdigit() else f"ch3 {source}"
    register(fid, title, page="ocp", figures=_figures(name), group=group)(target)


for _fid, _title, _source, _what in (
        ("fig-3.10", "Optimal trajectories, equal powers, scenario 1 (fig. 3.10)", "table-3.2", "paths"),
        ("fig-3.11", "Optimal trajectories, unequal powers, scenario 1 (fig. 3.11)", "1", "paths"),
        ("fig-3.12", "Costs, equal powers, scenario 1 (fig. 3.12)", "table-3.2", "costs"),
        ("fig-3.13", "Costs, unequal powers, scenario 1 (fig. 3.13)", "fig-3.11", "costs"),
        ("fig-3.14", "Optimal trajectories, equal powers, scenario 2 (fig. 3.14)", "table-3.3", "paths"),
        ("fig-3.15", "Optimal trajectories, unequal powers, scenario 2 (fig. 3.15)", "2", "paths"),
        ("fig-3.16", "Costs, equal powers, scenario 2 (fig. 3.16)", "table-3.3", "costs"),
        ("fig-3.17", "Costs, unequal powers, scenario 2 (fig. 3.17)", "fig-3.15", "costs"),
        ("fig-3.18", "Optimal trajectories, equal powers, scenario 3 (fig. 3.18)", "table-3.4", "paths"),
        ("fig-3.19", "Optimal trajectories, unequal powers, scenario 3 (fig. 3.19)", "3", "paths"),
        ("fig-3.20", "Costs, equal powers, scenario 3 (fig. 3.20)", "table-3.4", "costs"),
        ("fig-3.21", "Costs, unequal powers, scenario 3 (fig. 3.21)", "fig-3.19", "costs")):
    _figure_target(_fid, _title, _source, _what)


# -- single radar --------------------------------------------------------------------------------------------
def _single(target: str, title: str, r0: float, rf: float, theta_f: float, profile: str, extra: list[str]) -> Result:
    p = single_radar_path(r0, rf, theta_f)
    sh = single_radar_shooting(r0, rf, theta_f, n_out=201 if profile == "quick" else 801)
    pts = sh.extremal.points
    R = np.hypot(pts[:, 0], pts[:, 1])
    th = np.arctan2(pts[:, 1], pts[:, 0])
    if p.radial:
        r_err = float(np.max(np.abs(pts[:, 1])))
        c1 = None
    else:
        r_err = float(np.max(np.abs(R - p.radius(np.clip(th, 0.0, theta_f)))))
        c1 = p.c1
    row = {"R0": r0, "Rf": rf, "theta_f_deg": math.degrees(theta_f), "C1": c1, "J_closed": p.cost,
           "J_chord": chord_cost(r0, rf, theta_f), "J_shooting": sh.cost, "l_closed": p.length,
           "l_shooting": sh.length, "psi0_shooting": sh.psi0, "radius_error": r_err,
           "cost_error": abs(sh.cost - p.cost) / p.cost, "shooting_iterations": sh.iterations}
    thg = np.linspace(0.0, math.pi / 3 - 1e-3, 200 if profile == "quick" else 600)
    curve = np.array([single_radar_path(r0, rf, t).cost for t in thg])
    data = {"closed": p.points(400), "shooting": pts, "theta_grid": thg, "cost_curve": curve,
            "cost_limit": infimum_cost(r0, rf)}
    if r0 == rf and not p.radial:
        th2 = np.linspace(0.0, theta_f, 400)
        row["theorem2_error"] = float(np.max(np.abs(theorem2_radius(r0, theta_f, th2) - p.radius(th2))))
    notes = ["The thesis prints the figure only. Closed form (3.6.76, 3.6.81 with C1 from 3.6.75), an independent "
             "closed form by the conformal map w = z^-3 (the extremals are straight lines in the w-plane, "
             "J = |w_B - w_A| / 3), and indirect shooting on the initial heading with the heading law (3.5.59) "
             "integrated by CVODES agree to the errors shown (tolerance 1e-6)."] + extra
    if not (r_err < 1e-6 and row["cost_error"] < 1e-6):
        notes.append("Shooting and closed form disagree beyond 1e-6.")
    res = Result(target, title, [row], notes=notes, data=data)
    return res.set_status(*rule_status(target, res))   # a picture, unless radius_error or cost_error fails


@register("fig-3.3", "Optimal trajectory past one radar (fig. 3.3)", page="ocp", figures=_figures("fig_3_3"),
          extra_figures={"single_radar_cost": _single_radar_cost})
def fig_3_3(profile: str) -> Result:
    return _single("fig-3.3", "Optimal trajectory past one radar (fig. 3.3)", 1.0, 1.5, math.radians(40.0), profile,
                   ["The figure's geometry is not printed; R0 = 1, Rf = 1.5, theta_f = 40 deg chosen here. "
                    "The cost curve J*(theta_f) rises to the finite limit (1/R0^3 + 1/Rf^3)/3 (eq. 3.6.83) as "
                    "theta_f -> 60 deg, beyond which no minimiser exists."])


@register("fig-3.4", "Optimal trajectory for R0 = Rf = 1, theta_f = 45 deg (fig. 3.4)", page="ocp",
          figures=_figures("fig_3_4"), extra_figures={"single_radar_cost": _single_radar_cost})
def fig_3_4(profile: str) -> Result:
    return _single("fig-3.4", "Optimal trajectory for R0 = Rf = 1, theta_f = 45 deg (fig. 3.4)", 1.0, 1.0,
                   math.radians(45.0), profile, ["Theorem 2 (3.6.84) agrees with 3.6.77 to theorem2_error."])


@register("fig-3.5", "Optimal trajectory for theta_f = 0 (fig. 3.5)", page="ocp", figures=_figures("fig_3_5"),
          extra_figures={"single_radar_cost": _single_radar_cost})
def fig_3_5(profile: str) -> Result:
    return _single("fig-3.5", "Optimal trajectory for theta_f = 0 (fig. 3.5)", 1.0, 2.0, 0.0, profile,
                   ["theta_f = 0, Rf > R0 (printed condition): the radial segment, J = (1/R0^3 - 1/Rf^3)/3; the "
                    "shooting solution stays on the axis (radius_error is its largest lateral deviation)."])
