"""``uavtraj study``: run (or resume) the five-planner comparison of thesis 6.6.

::

    uavtraj study --scenarios 100 --out results
    uavtraj study --scenarios 10 --methods M1,M5 --profile quick --workers 2
    uavtraj study --dask tcp://10.0.0.5:8786

Exit status 0 when every record was computed (whatever it says), 130 when interrupted
(the finished records are kept; the same command resumes).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ._args import Num, UsageError

__all__ = ["add_parser", "STUDY_MAX_SCENARIOS"]

#: Scenarios of one study: ``scenario_seed`` keeps them independent of the study size below 100 000.
STUDY_MAX_SCENARIOS = 100_000


def _run(args: argparse.Namespace) -> int:
    from ..study import METHODS, run_study
    from ..study import methods as _methods  # noqa: F401  (registers the planners M1..M5)

    if args.methods == "all":
        methods = [k for k in ("M1", "M2", "M3", "M4", "M5") if k in METHODS]
    else:
        methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    if args.workers is not None and args.dask:
        raise UsageError("uavtraj study: --workers and --dask exclude each other (see --help)")
    recs = run_study(args.scenarios, methods, seed=args.seed, out=args.out, workers=args.workers, dask=args.dask,
                     force=args.force, profile=args.profile)
    print(f"{len(recs)} records in {Path(args.out) / 'records.jsonl'}")
    for m in methods:
        rs = [r for r in recs if r["method"] == m]
        ok = sum(bool(r["success"]) for r in rs)
        pk = max((r["peak_waypoint_time"] or 0.0 for r in rs), default=0.0)
        print(f"  {m}: success {ok}/{len(rs)}, peak waypoint time {pk:.3g} s")
    return 0


def add_parser(sub: Any) -> None:
    """Add ``study`` to the subparsers ``sub`` of ``uavtraj``."""
    st = sub.add_parser("study", help="run the five-planner comparison of thesis 6.6 (resumable)")
    st.add_argument("--scenarios", type=Num(int, 0, STUDY_MAX_SCENARIOS), default=100,
                    help="number of seeded 6.6.1 scenarios")
    st.add_argument("--methods", default="all", help="'all' or a comma list of M1..M5, line")
    st.add_argument("--seed", type=Num(int, 0, 10**9), default=0, help="study seed")
    st.add_argument("--out", default="results", help="directory of records.jsonl")
    st.add_argument("--workers", type=Num(int, 1, 256), default=None, help="local processes (default: all CPUs)")
    st.add_argument("--dask", metavar="ADDRESS", default=None, help="run on a Dask scheduler, e.g. tcp://HOST:8786")
    st.add_argument("--profile", choices=["quick", "full"], default="full")
    st.add_argument("--force", action="store_true", help="recompute existing records")
    st.set_defaults(func=_run)
