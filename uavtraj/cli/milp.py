"""``uavtraj milp ...``: receding-horizon and fixed-horizon MILP plans of a scenario file, as JSON.

::

    uavtraj milp rhc s23.toml -o plan.json --preset table-4.2
    uavtraj milp fixed example.toml -o plan.json -N 130

Each vehicle's entry of ``"vehicles"`` has its ``name``, ``waypoints`` [km] and ``keep``, and the
file has the scenario's ``threats`` and ``origin`` (CONTRIBUTING.md, "Plan JSON").

Bad input (file, scenario, parameters) is a :class:`~uavtraj.errors.ScenarioError`:
one line on stderr, exit status 2.  Exit status 0 when every planned vehicle reached its
goal, 1 when the run ended otherwise (infeasible, not reached, the simulated time limit).
"""

from __future__ import annotations

import argparse
from typing import Any

from .._atomic import write_json
from ..errors import ScenarioError
from ._args import Num, Parser, writable
from ._plan import vehicle_name, waypoints_json, with_context

__all__ = ["add_parser"]


def _rhc(args: argparse.Namespace) -> int:
    from ..milp.rhc import RhcConfig, plan_receding
    from ..scenario import load_scenario

    out = writable(args.output, (".json",))
    sc = load_scenario(args.scenario)
    kw = {k: v for k, v in (("horizon", args.horizon), ("dt", args.dt), ("boundaries", args.boundaries),
                            ("time_limit", args.time_limit), ("node_limit", args.node_limit),
                            ("max_time", args.max_time),
                            ("cost_to_go", args.cost_to_go)) if v is not None}
    preset = {"table-4.1": RhcConfig.table_4_1, "table-4.2": RhcConfig.table_4_2}[args.preset]
    cfg = preset(**kw)
    if args.vehicle is not None and args.vehicle >= len(sc.vehicles):
        raise ScenarioError(f"no vehicle {args.vehicle}; the scenario has {len(sc.vehicles)}", "--vehicle")
    vehicles = None if args.vehicle is None else [args.vehicle]
    res = plan_receding(sc, cfg, vehicles=vehicles, progress=None if not args.quiet else False)
    blob = res.to_dict()
    for entry in blob["vehicles"]:
        entry.setdefault("name", vehicle_name(sc, entry["index"]))
    write_json(out, with_context(blob, sc))
    c = res.counts()
    st = res.solve_times
    print(f"wrote {out}: {res.status}, {len(res.steps)} steps, solve time max {st.max():.3f} s, "
          f"total {st.sum():.1f} s; steps optimal {c['optimal']}, node limit {c['node_limit']}, time limit {c['time_limit']}, "
          f"rescue {c['rescue']}")
    return 0 if bool(res.reached.all()) else 1


def _fixed(args: argparse.Namespace) -> int:
    from ..milp.fixed import FixedHorizonConfig, plan_fixed_horizon
    from ..scenario import load_scenario

    out = writable(args.output, (".json",))
    sc = load_scenario(args.scenario)
    cfg = FixedHorizonConfig(N=args.N, dt=args.dt, time_limit=args.time_limit, node_limit=args.node_limit,
                             boxes=args.boxes, method=args.method)
    pl = plan_fixed_horizon(sc, cfg)
    write_json(out, with_context(_fixed_json(pl, cfg, sc), sc))
    print(f"wrote {out}: {pl.status}, cost {pl.cost:.6g}, {pl.solve_time:.2f} s, reached {pl.reached.tolist()}")
    return 0 if pl.positions is not None and bool(pl.reached.all()) else 1


def _fixed_json(pl: Any, cfg: Any, sc: Any) -> dict[str, Any]:
    """The ``uavtraj-milp-fixed/1`` file of a fixed-horizon plan: status, cost, bound, and each vehicle's
    times [s], positions [km] and velocities [m/s] when the solve found a plan, with its ``name``,
    ``waypoints`` [[x, y], ...] [km] and ``keep`` (none: the plan flies start to goal)."""
    import numpy as np

    blob: dict[str, Any] = {"format": "uavtraj-milp-fixed/1", "status": pl.status,
                            "cost": None if not np.isfinite(pl.cost) else pl.cost,
                            "bound": None if not np.isfinite(pl.bound) else pl.bound, "solve_time": pl.solve_time,
                            "reached": pl.reached.tolist(), "N": cfg.N, "dt": cfg.dt}
    if pl.positions is not None:
        blob["vehicles"] = [{"t": (cfg.dt * np.arange(cfg.N + 1)).tolist(), "x": pl.positions[k, :, 0].tolist(),
                             "y": pl.positions[k, :, 1].tolist(), "vx": pl.velocities[k, :, 0].tolist(),
                             "vy": pl.velocities[k, :, 1].tolist(), "name": vehicle_name(sc, k),
                             "waypoints": waypoints_json(pl.positions[k], 2), "keep": []}
                            for k in range(pl.positions.shape[0])]
    return blob


def add_parser(sub: Any) -> None:
    """Add ``milp rhc`` and ``milp fixed`` to the subparsers ``sub`` of ``uavtraj``."""
    mp = sub.add_parser("milp", help="MILP trajectory planning (thesis chapter 4), written as JSON")
    ms = mp.add_subparsers(dest="milp_command", metavar="PLANNER", parser_class=Parser)
    r = ms.add_parser("rhc", help="receding-horizon plan of a scenario file")
    r.add_argument("scenario")
    r.add_argument("-o", "--output", required=True, help="output .json")
    r.add_argument("--preset", choices=["table-4.1", "table-4.2"], default="table-4.2",
                   help="parameters of Table 4.1 (fixed soft boxes) or 4.2 (dynamic boundaries)")
    r.add_argument("--horizon", type=Num(int, 1, 200), default=None, help="steps per plan")
    r.add_argument("--dt", type=Num(float, 0, 600, lo_open=True, unit="[s]"), default=None, help="step [s]")
    r.add_argument("--boundaries", choices=["fixed", "dynamic", "none"], default=None)
    r.add_argument("--time-limit", type=Num(float, 0, 86400, lo_open=True, unit="[s]"), default=None,
                   help="per-step wall-clock safety net [s] (default none: the result then depends on no clock)")
    r.add_argument("--node-limit", type=Num(int, 1, 10**9), default=None,
                   help="per-step branch-and-bound node budget (deterministic; default: the preset's)")
    r.add_argument("--max-time", type=Num(float, 0, 1e6, lo_open=True, unit="[s]"), default=None,
                   help="simulated time limit [s]")
    r.add_argument("--cost-to-go", choices=["none", "visibility"], default=None,
                   help="terminal cost: 1-norm to the goal (none, the thesis) or to the visibility-graph aim point")
    r.add_argument("--vehicle", type=Num(int, 0, 10_000), default=None, help="plan only this vehicle (index)")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.set_defaults(func=_rhc)
    f = ms.add_parser("fixed", help="one fixed-horizon MILP from the start")
    f.add_argument("scenario")
    f.add_argument("-o", "--output", required=True, help="output .json")
    f.add_argument("-N", type=Num(int, 1, 2000), required=True, help="steps")
    f.add_argument("--dt", type=Num(float, 0, 600, lo_open=True, unit="[s]"), default=1.0, help="step [s]")
    f.add_argument("--time-limit", type=Num(float, 0, 86400, lo_open=True, unit="[s]"), default=600.0,
                   help="wall-clock safety net of the solve [s]")
    f.add_argument("--node-limit", type=Num(int, 1, 10**9), default=None,
                   help="branch-and-bound node budget (deterministic; default none)")
    f.add_argument("--boxes", choices=["hard", "radius", "printed"], default="hard")
    f.add_argument("--method", choices=["disjunctive", "highs"], default="disjunctive")
    f.set_defaults(func=_fixed)
