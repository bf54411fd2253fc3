"""``uavtraj voronoi``: plan with the graph planners of chapter 6 from a scenario file.

::

    uavtraj voronoi s23.toml --rule exact --k 0.5 -o s23-path.png
    uavtraj voronoi s23.toml --length-bound 120 --json
    uavtraj voronoi s23.toml --method visibility --sides 32

``--json`` prints the plan with its ``waypoints`` [x, y, z] [km], the scenario's ``threats``
and its ``origin`` (CONTRIBUTING.md, "Plan JSON").

Exit status 0 when a path was found (status ``optimal``), 1 when the planner ran and found
none (infeasible length bound, no path), 2 on bad input.
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from ._args import SEED, Num, writable
from ._plan import with_context

__all__ = ["add_parser"]


def _run(args: argparse.Namespace) -> int:
    from .._atomic import atomic_savefig
    from ..errors import ScenarioError
    from ..graph.planners import visibility_plan, voronoi_plan
    from ..scenario import load_scenario

    out = writable(args.output, (".png", ".pdf", ".svg")) if args.output else None
    sc = load_scenario(args.scenario)
    if not sc.vehicles:
        raise ScenarioError("the scenario has no vehicle to plan for", "vehicles")
    if args.vehicle >= len(sc.vehicles):
        raise ScenarioError(f"no vehicle {args.vehicle}; the scenario has {len(sc.vehicles)}", "--vehicle")
    if args.method == "visibility":
        if args.length_bound is not None:
            raise ScenarioError("the visibility planner has no length bound; use --method voronoi", "--length-bound")
        plan = visibility_plan(sc, args.vehicle, rule=args.rule, k=args.k, sides=args.sides)
    else:
        plan = voronoi_plan(sc, args.vehicle, rule=args.rule, k=args.k, refine=not args.no_refine,
                            length_bound=args.length_bound, n_fictitious=args.fictitious, seed=args.seed)
    js = with_context(plan.to_json(), sc)
    if args.json:
        print(json.dumps(js, indent=2))
    else:
        if plan.status != "optimal":
            print(f"{plan.method}: {plan.status}: {plan.info.get('reason', 'no path')} ({plan.elapsed:.3f} s)")
        else:
            print(f"{plan.method}: {plan.status}; {len(plan.waypoints)} waypoints, length {plan.length:.3f} km, "
                  f"exposure {plan.exposure:.6g}, risk ({args.rule}) {plan.risk:.6g}, {plan.elapsed:.3f} s")
        for p in plan.waypoints:
            print(f"  {p[0]:10.4f} {p[1]:10.4f} {p[2]:8.4f}")
    if out is not None:
        from ..plotting import draw_mission, draw_threats, fig_ax

        fig, ax = fig_ax(figsize=(6.0, 5.6))
        draw_threats(ax, sc.threats)
        draw_mission(ax, sc)
        W = plan.waypoints.reshape(-1, 3)
        ax.plot(W[:, 0], W[:, 1], "-", color="magenta", lw=2, label=f"{plan.method} ({plan.status})")
        a = sc.area
        ax.set_xlim(a.xmin, a.xmax)
        ax.set_ylim(a.ymin, a.ymax)
        ax.set_aspect("equal")
        ax.legend(fontsize=8)
        atomic_savefig(fig, out, dpi=120)
        print(f"wrote {out}")
    return 0 if plan.status == "optimal" else 1


def add_parser(sub: Any) -> None:
    """Add ``voronoi SCENARIO`` to the subparsers ``sub`` of ``uavtraj``."""
    p = sub.add_parser("voronoi", help="plan on the Voronoi graph (M1) or the visibility graph (M2) (thesis ch. 6)")
    p.add_argument("scenario", help="scenario file (.toml or .json)")
    p.add_argument("--method", choices=["voronoi", "visibility"], default="voronoi")
    p.add_argument("--vehicle", type=Num(int, 0, 10_000), default=0, help="index of the vehicle (default 0)")
    p.add_argument("--rule", choices=["exact", "three-point", "risk"], default="exact",
                   help="edge threat cost: exact exposure, eq. 6.3.1, or integrated ch.-5 risk")
    p.add_argument("--k", type=Num(float, 0, 1), default=0.5, help="threat weight of eq. 6.3.3 (default 0.5)")
    p.add_argument("--length-bound", type=Num(float, 0, 1e6, lo_open=True, unit="[km]"), default=None,
                   help="length-constrained least-risk path [km]")
    p.add_argument("--fictitious", type=Num(int, 0, 2000), default=0,
                   help="zero-strength fictitious threats (6.5.2)")
    p.add_argument("--seed", type=SEED, default=0, help="seed of the fictitious threats")
    p.add_argument("--sides", type=Num(int, 3, 1024), default=16, help="polygon sides of the visibility planner")
    p.add_argument("--no-refine", action="store_true", help="skip the local searches of 6.4.1")
    p.add_argument("--json", action="store_true", help="print the plan as JSON")
    p.add_argument("-o", "--output", help="also draw the plan to an image (.png, .pdf, .svg)")
    p.set_defaults(func=_run)
