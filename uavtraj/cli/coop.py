"""``uavtraj coop``: simulate the cooperative mission stored in a scenario file (thesis ch. 7).

::

    uavtraj coop --example mission.toml            # write the book's mission (full profile)
    uavtraj coop mission.toml                      # simulate it; per-UAV table and summary
    uavtraj coop mission.toml --json --out figs/   # the rows as JSON, the figures as PNG

``--json`` adds the plan-JSON keys (CONTRIBUTING.md, "Plan JSON"): ``vehicles`` (each UAV's
``name``, ``waypoints`` [km] and ``keep``), the scenario's ``threats`` and its ``origin``.

Exit status: 0 when the mission completed (every target location resolved, every UAV
down), 1 when it ended otherwise (time limit, targets not reached), 2 on bad input.
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from ._args import SEED, Num, output_dir, writable
from ._plan import with_context

__all__ = ["add_parser"]


def _run(args: argparse.Namespace) -> int:
    from .._atomic import atomic_savefig, jsonable
    from ..coop.mission import default_mission, mission_from_scenario
    from ..coop.simulation import simulate
    from ..errors import ScenarioError
    from ..scenario import load_scenario, save_scenario

    if args.example:
        if args.scenario:
            raise ScenarioError("give either SCENARIO or --example FILE, not both", "--example")
        path = writable(args.example, (".toml", ".json"))
        sc = default_mission(args.profile, seed=args.seed)
        save_scenario(sc, path)
        print(f"wrote {path} ({len(sc.vehicles)} UAVs, {len(sc.meta['coop']['targets'])} suspected targets, "
              f"{len(sc.threats)} threats)")
        return 0
    if not args.scenario:
        raise ScenarioError("give a SCENARIO file (or --example FILE to write one)", "SCENARIO")
    out = output_dir(args.out) if args.out else None
    sc = load_scenario(args.scenario)
    spec = mission_from_scenario(sc)
    if args.t_max is not None:
        from dataclasses import replace

        spec = replace(spec, t_max=float(args.t_max))
    res = simulate(spec, progress=False if args.json else None)
    rows = res.rows()
    js: dict[str, Any] = {"scenario": str(args.scenario), "completed": res.completed, "rows": rows,
                          "targets": [{k: v for k, v in t.items() if k != "history"} for t in res.targets],
                          "events": [[a, b] for a, b in res.events], "vehicles": _vehicles(res)}
    with_context(js, sc)
    if args.json:
        print(json.dumps(jsonable(js), indent=2))
    else:
        _print(res)
    if out is not None:
        from ..reproduce.ch7_coop import mission_figure

        d = res.to_data()
        for name, fn in (("mission", "mission_map"), ("target-maps", "map_snapshots"),
                         ("threat-maps", "threat_snapshots"), ("separation", "separation_plot"),
                         ("compute-time", "compute_time_plot"), ("tasks", "task_timeline")):
            fig, _ = mission_figure(fn, d)
            atomic_savefig(fig, out / f"{name}.png", dpi=110)
        if not args.json:
            print(f"wrote the figures to {out}/")
    return 0 if res.completed else 1


def _vehicles(res: Any) -> list[dict[str, Any]]:
    """Per UAV: ``name`` and ``waypoints`` (its position at each step while it flies [x, y] [km]);
    ``keep`` is empty (the simulation records no waypoint as a target's)."""
    from ._plan import waypoints_json

    return [{"name": str(n), "waypoints": waypoints_json(res.positions[:, j, :], 2), "keep": []}
            for j, n in enumerate(res.names)]


def _print(res: Any) -> None:
    print(f"{'uav':<8} {'class':<12} {'exposure':>10} {'tasks_done':>10} {'rescue_plans':>12}  status")
    for u in res.uavs:
        print(f"{u['uav']:<8} {u['class']:<12} {u['exposure']:>10.4g} {u['tasks_done']:>10d} {u['rescue_plans']:>12d}"
              f"  {u['status']}")
    s = res.summary
    print(f"targets neutralised {s['targets_neutralised']}/{s['targets_total']}, mission time {s['mission_time']:.0f} s, "
          f"min separation {s['min_separation']:.3f} km (safety distance {s['safety_distance']:g} km)")
    for t in res.targets:
        state = "neutralised" if t["neutralised"] else t["status"]
        extra = f" - not reached: {t['not_reached']}" if t["not_reached"] else ""
        print(f"  {t['name']:<4} ({t['position'][0]:.1f}, {t['position'][1]:.1f}) {state}{extra}")
    print("completed" if res.completed else "not completed")


def add_parser(sub: Any) -> None:
    """Add ``coop [SCENARIO]`` to the subparsers ``sub`` of ``uavtraj``."""
    p = sub.add_parser("coop", help="simulate the cooperative mission of a scenario (thesis ch. 7)")
    p.add_argument("scenario", nargs="?", help="scenario file (.toml or .json) with a [meta.coop] mission")
    p.add_argument("--example", metavar="FILE", help="write the book's mission to FILE (.toml or .json) and stop")
    p.add_argument("--profile", choices=["quick", "full"], default="full", help="size of the --example mission")
    p.add_argument("--seed", type=SEED, default=7, help="seed of the --example mission")
    p.add_argument("--t-max", type=Num(float, 0, 1e6, lo_open=True, unit="[s]"), default=None,
                   help="override the mission's time limit [s]")
    p.add_argument("--json", action="store_true", help="print the rows, targets and events as JSON")
    p.add_argument("--out", metavar="DIR", help="also write the mission figures to DIR as PNG")
    p.set_defaults(func=_run)
