"""``uavtraj reproduce``: recompute a thesis table or figure from the registry of targets.

::

    uavtraj reproduce --list
    uavtraj reproduce fig-5.1 --json
    uavtraj reproduce table-6.2 --profile quick --out results/
    uavtraj reproduce --all --jobs 2            # fill the cache, two targets at a time

Exit status 0 when the target was computed (whatever its status says); with ``--all``, 0
when every target was computed and 1 when one raised (each such target is named on stderr).
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from ._args import Num, UsageError, output_dir

__all__ = ["add_parser"]


def _run(args: argparse.Namespace) -> int:
    from .. import reproduce
    from .._atomic import atomic_savefig, atomic_write

    if args.list:
        for t in reproduce.targets():
            print(f"{t.id:<14} {t.title}  [book: {t.page}]")
        return 0
    if args.all:
        if args.target or args.json or args.out or args.force:
            raise UsageError("uavtraj reproduce: --all takes no TARGET, --json, --out or --force")
        return _run_all(args)
    if args.jobs is not None:
        raise UsageError("uavtraj reproduce: --jobs goes with --all")
    if not args.target:
        raise UsageError("uavtraj reproduce: give a TARGET, --all or --list (see --help)")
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


def _run_all(args: argparse.Namespace) -> int:
    """Compute every target not in the cache (``--jobs`` at a time); one line per target."""
    import sys
    import time

    from .. import reproduce

    t0 = time.perf_counter()

    def echo(c: "reproduce.Computed") -> None:
        if c.status == "failed":
            print(f"{c.target}: failed after {c.elapsed:.1f} s: {c.error}", file=sys.stderr)
        elif c.status == "cached":
            print(f"{c.target:<16} cached")
        else:
            print(f"{c.target:<16} {c.elapsed:8.1f} s  {c.status}", flush=True)

    done = reproduce.compute_all(args.profile, jobs=args.jobs or 1, echo=echo)
    failed = [c for c in done if c.status == "failed"]
    computed = [c for c in done if c.status not in ("cached", "failed")]
    print(f"{len(computed)} computed ({sum(c.elapsed for c in computed):.1f} s of compute), "
          f"{len(done) - len(computed) - len(failed)} cached, {len(failed)} failed; "
          f"{time.perf_counter() - t0:.1f} s wall with {args.jobs or 1} job(s)")
    return 1 if failed else 0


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
    rp.add_argument("--all", action="store_true", help="compute every target that is not cached (fills the cache)")
    rp.add_argument("--jobs", type=Num(int, 1, 64), default=None, metavar="N",
                    help="with --all: targets computed at a time, in N processes (default 1)")
    rp.set_defaults(func=_run)
