"""``uavtraj probabilistic SCENARIO``: plan with the probabilistic local minimisation of chapter 5.

::

    uavtraj probabilistic s23.toml --threshold 0.01              # 2D disc search, thesis 5.4 inputs
    uavtraj probabilistic s23.toml --mode 3d --lines 8 --json
    uavtraj probabilistic s23.toml --mode constrained --strategy HCCM --dt 10 -o path.json

``--json`` prints one summary per vehicle and ``-o`` writes one full result per vehicle, each
with the plan-JSON keys (CONTRIBUTING.md, "Plan JSON"): ``waypoints`` (the path [km]; the
number of computed waypoints is ``n_waypoints``), ``name``, ``keep``, ``threats`` and
``origin``.  :func:`plan_item` builds one item, for a caller that plans through the library
and wants the same document.

Bad input (unreadable scenario, invalid parameter) -> one line on stderr, exit 2 (raised
as :class:`~uavtraj.errors.ScenarioError` and reported by :func:`uavtraj.cli.main`);
a run that ends with ``max_steps`` or ``blocked`` is a result with that status, exit 1;
exit 0 when every planned vehicle reached its goal.
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from ._args import Num, writable

__all__ = ["add_parser", "plan_item"]


def add_parser(sub: Any) -> None:
    """Add ``probabilistic SCENARIO`` to the subparsers ``sub`` of ``uavtraj``."""
    p = sub.add_parser("probabilistic", help="plan with the probabilistic local minimisation of chapter 5")
    p.add_argument("scenario", help="scenario file (.toml or .json)")
    p.add_argument("--vehicle", type=Num(int, 0, 10_000), default=None,
                   help="vehicle index; default: every vehicle (a decentralised team when there are several)")
    p.add_argument("--mode", choices=["2d", "3d", "constrained"], default="2d",
                   help="2d: reference line only; 3d: disc of --lines lines; constrained: heading+speed search (5.5)")
    p.add_argument("--lines", type=Num(int, 1, 360), default=8, help="search lines of the 3D disc (default 8)")
    p.add_argument("--threshold", type=Num(float, 0, 1, lo_open=True), default=0.1,
                   help="risk threshold alpha (default 0.1)")
    p.add_argument("--step", type=Num(float, 0, 1000, lo_open=True, unit="[km]"), default=1.0,
                   help="forward step h [km] (2d/3d; default 1)")
    p.add_argument("--search-angle", type=Num(float, 0, 180, lo_open=True, unit="[deg]"), default=60.0,
                   help="maximum search angle [deg] (default 60)")
    p.add_argument("--lateral-step", type=Num(float, 0, 90, lo_open=True, unit="[deg]"), default=5.7,
                   help="lateral step angle [deg] (2d/3d; default 5.7)")
    p.add_argument("--tolerance", type=Num(float, 0, 1000, lo_open=True, unit="[km]"), default=2.0,
                   help="stopping tolerance [km] (default 2)")
    p.add_argument("--max-steps", type=Num(int, 1, 1_000_000), default=None,
                   help="bound on the number of waypoints")
    p.add_argument("--strategy", choices=["PA", "HCCM", "HCIM"], default="PA", help="constrained mode (5.7)")
    p.add_argument("--dt", type=Num(float, 0, 600, lo_open=True, unit="[s]"), default=1.0,
                   help="simulation step [s] (constrained; default 1)")
    p.add_argument("--speed-threshold", type=Num(float, 0, 1), default=0.0,
                   help="beta of PA (constrained; default 0)")
    p.add_argument("--json", action="store_true", help="print the summaries as JSON")
    p.add_argument("-o", "--output", default=None, help="write the full results (waypoints, times, risk) as .json")
    p.set_defaults(func=_run)


def _params(args: argparse.Namespace):
    from ..probabilistic.constrained import ConstrainedParams
    from ..probabilistic.disc import DiscParams

    if args.mode == "constrained":
        return ConstrainedParams(dt=args.dt, threshold=args.threshold, speed_threshold=args.speed_threshold,
                                 tolerance=args.tolerance, max_search_angle=math.radians(args.search_angle),
                                 max_steps=args.max_steps)
    kw = dict(step=args.step, lateral_step=math.radians(args.lateral_step),
              max_search_angle=math.radians(args.search_angle), threshold=args.threshold,
              tolerance=args.tolerance, max_steps=args.max_steps)
    if args.mode == "3d":
        return DiscParams.disc(args.lines, **kw)
    return DiscParams(**kw)


def plan_item(d: dict[str, Any], r: Any, sc: Any, vehicle: int, mode: str = "2d") -> dict[str, Any]:
    """One vehicle's item of the plan JSON (CONTRIBUTING.md, "Plan JSON"), as ``--json`` and ``-o`` write it.

    ``waypoints`` becomes the path ``[[x, y], ...]`` ([x, y, z] in mode 3d) [km]; the
    count it held moves to ``n_waypoints``.  Added: ``name``, ``keep`` (the waypoints at
    which a target was reached, the goal excepted), ``threats`` and ``origin``.

    Parameters
    ----------
    d : dict
        ``r.summary()`` (what ``--json`` prints) or ``r.to_dict()`` (what ``-o`` writes);
        changed in place and returned.
    r : PlanResult
        The planner's result.
    sc : Scenario
        The planned scenario (threats, origin, vehicle names).
    vehicle : int
        Index of the planned vehicle in ``sc.vehicles``.
    mode : {"2d", "3d", "constrained"}
        The command's ``--mode``: ``"3d"`` keeps the altitude column [km].

    Returns
    -------
    dict
        ``d`` with the plan-JSON keys.
    """
    from ._plan import vehicle_name, waypoints_json, with_context

    keep = [i for i in r.target_waypoints() if 0 < i < len(r.waypoints) - 1]
    d.update({"n_waypoints": d["waypoints"], "waypoints": waypoints_json(r.waypoints, 3 if mode == "3d" else 2),
              "name": vehicle_name(sc, vehicle), "keep": keep})
    return with_context(d, sc)


def _run(args: argparse.Namespace) -> int:
    from .._atomic import write_json
    from ..errors import ScenarioError
    from ..probabilistic.constrained import ConstrainedParams, plan_constrained
    from ..probabilistic.disc import plan
    from ..probabilistic.team import plan_team
    from ..scenario import load_scenario

    out = writable(args.output, (".json",)) if args.output else None
    sc = load_scenario(args.scenario)
    params = _params(args)
    if not sc.vehicles:
        raise ScenarioError("the scenario has no vehicles", "vehicles")
    if args.vehicle is not None and args.vehicle >= len(sc.vehicles):
        raise ScenarioError(f"no vehicle {args.vehicle}; the scenario has {len(sc.vehicles)}", "--vehicle")
    constrained = isinstance(params, ConstrainedParams)
    if args.vehicle is not None:
        if constrained:
            results = [plan_constrained(sc, args.vehicle, strategy=args.strategy, params=params)]
        else:
            results = [plan(sc, args.vehicle, params=params)]
    elif len(sc.vehicles) == 1:
        results = [plan_constrained(sc, 0, strategy=args.strategy, params=params) if constrained
                   else plan(sc, 0, params=params)]
    else:
        results = plan_team(sc, params=params, strategy=args.strategy)
    index = [args.vehicle] if args.vehicle is not None else list(range(len(results)))
    if out is not None:
        write_json(out, [plan_item(r.to_dict(), r, sc, j, args.mode) for r, j in zip(results, index)])
    if args.json:
        print(json.dumps([plan_item(r.summary(), r, sc, j, args.mode) for r, j in zip(results, index)], indent=2))
    else:
        for i, r in enumerate(results):
            s = r.summary()
            print(f"vehicle {index[i]}: {s['method']} {s['status']} "
                  f"({s['reached_targets']} targets), {s['waypoints']} waypoints, {s['distance']:.1f} km, "
                  f"average risk {s['average_risk']:.4f}, peak {s['peak_risk']:.4f}, "
                  f"{1e3 * s['time_per_waypoint']:.3f} ms/waypoint (median)")
            for n in s["notes"]:
                print(f"  note: {n}")
        if out is not None:
            print(f"wrote {out}")
    return 0 if all(r.reached for r in results) else 1
