"""``uavtraj ocp``: solve a single-radar or a two-radar least-exposure problem from the command line.

::

    uavtraj ocp single-radar --r0 1 --rf 1 --theta-f 45
    uavtraj ocp two-radar --start 0,0 --goal 20,0 --radar 5,5 --radar 15,-5 [--strength 2 --strength 1]
                          [--q1 1e-4] [--max-length 40] [-n 200] [--json]

``two-radar --json`` prints the plan with the plan-JSON keys (CONTRIBUTING.md, "Plan JSON"):
``waypoints`` [[x, y], ...] [km], ``threats`` (empty: a point radar of chapter 3 has a
strength and no range, so it is no threat circle), ``radars`` (``name`` ``radar1``, ...,
``position`` [x, y] [km], ``strength``) and, with ``--origin LAT,LON[,ALT_M]``, ``origin``.

Bad input is reported in one line with exit status 2.  ``two-radar`` exits 0 when IPOPT
found a minimiser, 1 when it ran and found none (a geometry without a minimiser in its
passing class, an unbounded detour, a path through a radar, a solver failure).
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from ..errors import ScenarioError
from ._args import ORIGIN, Num, Parser

__all__ = ["add_parser", "COORD_MAX"]


#: Largest coordinate of a point option [km].
COORD_MAX = 1e6


def _point(s: str) -> tuple[float, float]:
    """``"x,y"`` [km] with finite coordinates of magnitude at most :data:`COORD_MAX`.

    >>> _point("5,-2.5")
    (5.0, -2.5)
    """
    try:
        x, y = (float(v) for v in s.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a point x,y [km], got {s!r}") from None
    if not (math.isfinite(x) and math.isfinite(y) and abs(x) <= COORD_MAX and abs(y) <= COORD_MAX):
        raise argparse.ArgumentTypeError(f"expected coordinates in [-{COORD_MAX:g}, {COORD_MAX:g}] [km], got {s!r}")
    return x, y


def _single(args: argparse.Namespace) -> int:
    from ..ocp.single_radar import single_radar_path

    p = single_radar_path(args.r0, args.rf, math.radians(args.theta_f), strength=args.strength, speed=args.speed)
    out = {"R0": p.r0, "Rf": p.rf, "theta_f_deg": args.theta_f, "C1": None if p.radial else p.c1, "cost": p.cost,
           "length": p.length}
    _emit(out, args.json)
    return 0


def _two(args: argparse.Namespace) -> int:
    from ..ocp.direct import solve_direct
    from ..ocp.two_radar import check_single_radar_existence, has_minimiser, passing_class

    radars = args.radar or []
    if not radars:
        raise ScenarioError("give at least one --radar x,y", "radar")
    strengths = args.strength or [1.0] * len(radars)
    if len(strengths) != len(radars):
        raise ScenarioError(f"give one --strength per --radar ({len(radars)}), got {len(strengths)}", "strength")
    live = [r for r, s in zip(radars, strengths) if s > 0]
    if len(live) == 1 and args.q1 == 0 and args.max_length is None:
        check_single_radar_existence(args.start, args.goal, live[0])
    sol = solve_direct(args.start, args.goal, radars, strengths, q1=args.q1, max_length=args.max_length, n=args.n,
                       speed=args.speed)
    ok, _ = has_minimiser(sol) if sol.ok else (False, sol)
    out = {"status": sol.status, "minimiser": ok, "class": passing_class(sol.points, radars), "exposure": sol.exposure,
           "cost": sol.cost, "length": sol.length, "bound_active": sol.bound_active, "iterations": sol.iterations,
           "solve_time": sol.solve_time}
    if not ok:
        out["note"] = ("no minimiser in this passing class: the cost keeps falling as the path swings wider; "
                       "add --max-length or --q1")
    if args.points:
        out["points"] = sol.points.tolist()
    if args.json:
        from ._plan import waypoints_json, with_context

        out["waypoints"] = waypoints_json(sol.points, 2)
        out["radars"] = [{"name": f"radar{i + 1}", "position": [float(x), float(y)], "strength": float(s)}
                         for i, ((x, y), s) in enumerate(zip(radars, strengths))]
        with_context(out, None, origin=args.origin, threats=[])
    _emit(out, args.json)
    return 0 if ok and sol.status == "optimal" else 1


def _emit(out: dict, as_json: bool) -> None:
    if as_json:
        from .._atomic import jsonable

        print(json.dumps(jsonable(out), indent=2, allow_nan=False))
        return
    for k, v in out.items():
        print(f"{k}: {v:.10g}" if isinstance(v, float) else f"{k}: {v}")


def add_parser(sub: Any) -> None:
    """Add ``ocp single-radar`` and ``ocp two-radar`` to the subparsers ``sub`` of ``uavtraj``."""
    dist = Num(float, 0, COORD_MAX, lo_open=True, unit="[km]")
    o = sub.add_parser("ocp", help="least-exposure flight by optimal control (thesis ch. 3)")
    oo = o.add_subparsers(dest="ocp_command", metavar="PROBLEM", parser_class=Parser)
    s = oo.add_parser("single-radar", help="closed-form path past one radar at the origin (3.6)")
    s.add_argument("--r0", type=dist, required=True, help="distance of A from the radar [km]")
    s.add_argument("--rf", type=dist, required=True, help="distance of B from the radar [km]")
    s.add_argument("--theta-f", type=Num(float, 0, 60, hi_open=True, unit="[deg]"), required=True,
                   help="angle AOB [deg], below 60")
    s.add_argument("--strength", type=Num(float, 0, 1e6, lo_open=True), default=1.0, help="radar strength")
    s.add_argument("--speed", type=Num(float, 0, 1e6, lo_open=True), default=1.0, help="[km per time unit]")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_single)
    t = oo.add_parser("two-radar", help="direct transcription among point radars (CasADi + IPOPT)")
    t.add_argument("--start", type=_point, required=True, help="x,y [km]")
    t.add_argument("--goal", type=_point, required=True, help="x,y [km]")
    t.add_argument("--radar", type=_point, action="append", help="x,y [km]; repeat per radar")
    t.add_argument("--strength", type=Num(float, 0, 1e6), action="append", help="one per radar (default 1)")
    t.add_argument("--q1", type=Num(float, 0, 1e6), default=0.0, help="time weight of eq. 3.5.34")
    t.add_argument("--max-length", type=dist, default=None, help="path-length bound [km]")
    t.add_argument("-n", type=Num(int, 4, 20_000), default=200, help="segments")
    t.add_argument("--speed", type=Num(float, 0, 1e6, lo_open=True), default=1.0, help="[km per time unit]")
    t.add_argument("--points", action="store_true", help="also print the path")
    t.add_argument("--origin", type=ORIGIN, default=None, metavar="LAT,LON[,ALT_M]",
                   help="geodetic origin of the local frame [deg, deg, m AMSL], written to the --json plan "
                        "(a negative latitude needs the form --origin=-33.9,151.2)")
    t.add_argument("--json", action="store_true")
    t.set_defaults(func=_two)
