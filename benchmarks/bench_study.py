"""Throughput of the five-planner comparison study (thesis 6.6) with 1 and 2 workers.

Runs the same study (``--scenarios`` seeded 6.6.1 scenarios, every method) twice from
scratch into temporary directories, once in this process (1 worker) and once on a pool of
``--workers`` processes, and prints

* scenarios per minute (one scenario = every method on it) for each, and the speed-up,
  which should be close to the number of workers on an otherwise idle machine;
* the per-method share of the planning time (sum of the records' wall times);
* that the two runs produced identical records apart from compute times (the study's
  determinism claim).

    python benchmarks/bench_study.py [--scenarios 10] [--profile quick] [--methods M1,M2,M3,M5]

The machine is shared: the load average is printed with the numbers.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from collections import defaultdict

from uavtraj.study import METHODS, run_study

#: Record fields that measure time (they differ between runs by construction).
TIMED = {"peak_waypoint_time", "total_compute_time", "wall_time", "extra"}


def _run(n: int, methods: list[str], profile: str, workers: int) -> tuple[float, list[dict]]:
    with tempfile.TemporaryDirectory(prefix="bench-study-") as out:
        t0 = time.perf_counter()
        recs = run_study(n, methods, seed=0, out=out, workers=workers, profile=profile, force=True, quiet=True)
        return time.perf_counter() - t0, recs


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenarios", type=int, default=10)
    p.add_argument("--profile", choices=("quick", "full"), default="quick")
    p.add_argument("--methods", default="all", help="comma-separated keys, or 'all' (default)")
    p.add_argument("--workers", type=int, default=2, help="pool size of the parallel run (default 2)")
    args = p.parse_args()
    from uavtraj.study import methods as _registered  # noqa: F401  (fills METHODS)

    methods = sorted(METHODS) if args.methods == "all" else [m.strip() for m in args.methods.split(",")]
    print(f"load average at start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    print(f"study: {args.scenarios} scenarios x {len(methods)} methods ({', '.join(methods)}), profile {args.profile}")
    t1, r1 = _run(args.scenarios, methods, args.profile, 1)
    print(f"  1 worker : {t1:7.1f} s  {60 * args.scenarios / t1:6.2f} scenarios/min")
    tn, rn = _run(args.scenarios, methods, args.profile, args.workers)
    print(f"  {args.workers} workers: {tn:7.1f} s  {60 * args.scenarios / tn:6.2f} scenarios/min")
    print(f"  speed-up {t1 / tn:.2f}x with {args.workers} workers (ideal {args.workers}x); "
          f"load average now {os.getloadavg()[0]:.2f}")

    share: dict[str, float] = defaultdict(float)
    for r in r1:
        share[r["method"]] += r.get("wall_time") or 0.0
    total = sum(share.values()) or 1.0
    print("\nper-method share of the planning time (1-worker run):")
    for m in sorted(share, key=share.get, reverse=True):
        print(f"  {m:6s} {share[m]:8.2f} s  {100 * share[m] / total:5.1f} %  "
              f"({1e3 * share[m] / args.scenarios:.0f} ms per scenario)")

    def strip(r: dict) -> dict:
        return {k: v for k, v in r.items() if k not in TIMED}

    # M4 stops a step at a wall-clock limit, so its records may legitimately depend on load
    same = [strip(a) == strip(b) for a, b in zip(r1, rn)]
    diff = sorted({a["method"] for a, b, s in zip(r1, rn, same) if not s})
    print(f"\nrecords identical (apart from times) with 1 and {args.workers} workers: {sum(same)}/{len(same)}"
          + (f"; differing: {', '.join(diff)} (time-limited steps depend on load)" if diff else ""))


if __name__ == "__main__":
    main()
