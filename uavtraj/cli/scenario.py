"""``uavtraj scenario``: check a scenario file, or write a seeded random one.

::

    uavtraj scenario random --kind comparison --seed 23 -o s23.toml
    uavtraj scenario validate s23.toml

``validate`` exits 0 when the file is valid (its summary shows the geodetic origin, when the
scenario has one) and 2 naming the first bad field otherwise.
"""

from __future__ import annotations

import argparse
from typing import Any

from ._args import SEED, Parser, writable

__all__ = ["add_parser"]


def _validate(args: argparse.Namespace) -> int:
    from ..scenario import load_scenario

    sc = load_scenario(args.file)
    nv = len(sc.vehicles)
    o = sc.origin
    where = "" if o is None else f", origin {o.lat:g}, {o.lon:g} deg, {o.alt:g} m"
    print(f"{args.file}: valid ({len(sc.threats)} threats, {nv} vehicle{'s' if nv != 1 else ''}, "
          f"area {sc.area.width:g} x {sc.area.height:g} km{where})")
    return 0


def _random(args: argparse.Namespace) -> int:
    from ..scenario import random_scenario, save_scenario

    path = writable(args.output, (".toml", ".json"))
    sc = random_scenario(args.kind, args.seed)
    save_scenario(sc, path)
    print(f"wrote {path} ({len(sc.threats)} threats, seed {args.seed})")
    return 0


def add_parser(sub: Any) -> None:
    """Add ``scenario validate`` and ``scenario random`` to the subparsers ``sub`` of ``uavtraj``."""
    sc = sub.add_parser("scenario", help="validate or generate scenario files")
    scs = sc.add_subparsers(dest="scenario_command", metavar="ACTION", parser_class=Parser)
    v = scs.add_parser("validate", help="check a .toml/.json scenario and name the first bad field")
    v.add_argument("file")
    v.set_defaults(func=_validate)
    r = scs.add_parser("random", help="write a seeded random scenario (thesis 6.6.1 or 4.12)")
    r.add_argument("--kind", choices=["comparison", "dynamic"], default="comparison",
                   help="comparison: 6.6.1 (7 or 27 km SAMs); dynamic: 4.12 (7 or 25 km)")
    r.add_argument("--seed", type=SEED, required=True)
    r.add_argument("-o", "--output", required=True, help="output file, .toml or .json")
    r.set_defaults(func=_random)
