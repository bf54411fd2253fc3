"""``uavtraj reproduce``: recompute a thesis table or figure from the registry of targets.

::

    uavtraj reproduce --list
    uavtraj reproduce fig-5.1 --json
    uavtraj reproduce table-6.2 --profile quick --out results/

Exit status 0 when the target was computed (whatever its status says).
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from ._args import UsageError, output_dir

__all__ = ["add_parser"]


def _run(args: argparse.Namespace) -> int:
    from .. import reproduce
    from .._atomic import atomic_savefig, atomic_write

    if args.list:
        for t in reproduce.targets():
            print(f"{t.id:<14} {t.title}  [book: {t.page}]")
        return 0
    if not args.target:
        raise UsageError("uavtraj reproduce: give a TARGET or --list (see --help)")
    out = output_dir(args.out) if args.out else None
    res = reproduce.run(args.target, args.profile, force=args.force)
    js = res.to_json()
    if out is not None:
        atomic_write(out / f"{res.target}.json", json.dumps(js, indent=2) + "\n")
        for name, fig in res.figures():
            atomic_savefig(fig, out / f"{name}.png", dpi=110)
    if args.json:
        print(json.dumps(js, indent=2))
    else:
        _print_result(js)
    return 0


def _print_result(js: dict) -> None:
    """Print a target's JSON (``Result.to_json()``) as text: title, status, cause, the rows as a table, the notes."""
    print(f"{js['target']}: {js['title']}")
    print(f"status: {js['status']}")
    if js.get("cause"):
        print(f"cause: {js['cause']}")
    rows = js["rows"]
    if rows:
        cols: list[str] = []
        for r in rows:
            cols += [k for k in r if k not in cols]

        def fmt(v: object) -> str:
            return f"{v:.6g}" if isinstance(v, float) else ("-" if v is None else str(v))

        cells = [[fmt(r.get(c)) for c in cols] for r in rows]
        widths = [max(len(c), *(len(row[i]) for row in cells)) for i, c in enumerate(cols)]
        print("  ".join(c.rjust(w) for c, w in zip(cols, widths)))
        for row in cells:
            print("  ".join(v.rjust(w) for v, w in zip(row, widths)))
    for n in js["notes"]:
        print(f"note: {n}")


def add_parser(sub: Any) -> None:
    """Add ``reproduce`` to the subparsers ``sub`` of ``uavtraj``."""
    rp = sub.add_parser("reproduce", help="recompute a thesis table or figure (see --list)")
    rp.add_argument("target", nargs="?", help="target id, e.g. fig-5.1")
    rp.add_argument("--list", action="store_true", help="list the registered targets")
    rp.add_argument("--json", action="store_true", help="print the result as JSON")
    rp.add_argument("--out", metavar="DIR", help="also write DIR/TARGET.json and the figures as PNG")
    rp.add_argument("--profile", choices=["quick", "full"], default=None,
                    help="fidelity (default: $UAVTRAJ_PROFILE or full)")
    rp.add_argument("--force", action="store_true", help="recompute even if cached")
    rp.set_defaults(func=_run)
