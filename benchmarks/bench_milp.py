"""Time the chapter-4 MILPs against the thesis, and the formulation against the plain big-M one.

Example 1 (4.9), one box at N = 130 (thesis 72.5 s, goal < 1 s) and three boxes at
N = 155 (thesis 652 s, goal < 10 s), solved in the same run by

* the disjunctive branch and bound with HiGHS LPs (the library's default): one persistent
  node LP (1-norm variable split, redundant rows dropped, parent basis, Devex pricing),
  node bound propagation and the mirror-symmetry bound,
* the first version of that branch and bound (every node LP rebuilt and solved from scratch;
  ``_disjunctive_rebuild.py``),
* HiGHS' MILP solver on the big-M model with per-row constants and reachable-state bounds,
* HiGHS' MILP solver on the thesis' formulation: free states, one constant Omega = 8e5,

and Example 2 (4.11) by receding horizon, with the printed cost and with the visibility-graph
cost-to-go: per-step solve time p50/p95/max and total computation against the flight time
of the last UAV (thesis 27,844 s for 1,286 s).  First (``--ex2-compare S``, default 600 s of
flight; ``--only-compare`` for it alone) the receding-horizon step solver is timed side by side
against its baseline before the speed-up (``_rhc_baseline.py``: the same plan) and against the
step solver when the speed goal was set (HiGHS, lazy rounds, 0.5 s per step: another plan); then
(``--single-compare N``, default 4) the first random scenarios of ex-4.12, one UAV each, against
the same baseline (CPU time, alternated twice).  Both comparisons also print the floor: the
time HiGHS itself spends in the node LPs (:func:`highs_clock`), which no step solver that solves
the same node LPs (the search that makes the same plan under the node budget) can go below.

    python benchmarks/bench_milp.py [--limit S] [--ex2-time S] [--skip-three | --only-three] [--skip-highs] [--skip-ex2]
                                    [--ex2-compare S] [--single-compare N] [--only-compare]

Every run prints its cost, its proven lower bound and the relative gap computed from them
(``(cost - bound) / cost``, the true gap of the certificate; an "optimal" run stopped within
``mip_rel_gap``).  The machine is shared: the load average is printed with the numbers.
"""

from __future__ import annotations

import argparse
import os
import time
from contextlib import contextmanager
from dataclasses import replace
from types import SimpleNamespace

import numpy as np

from uavtraj.milp import SolverOptions, TrajectoryProblem, example_1, example_2
from uavtraj.milp import constraints as C
from uavtraj.milp._node_lp import NodeLp
from uavtraj.milp.fixed import threat_rects
from uavtraj.milp.rhc import NODE_BUDGET, RhcConfig, _initial_state, plan_receding

from _disjunctive_rebuild import solve_rebuild  # the baselines beside this script
from _rhc_baseline import baseline

THESIS = {(1, 130): 72.468, (3, 155): 652.234, (1, 120): 35.516}


def solve_example_1(boxes: int, N: int, method: str, bigm, limit: float):
    """Solve Example 1; ``method`` ``"disjunctive-rebuild"`` is the first disjunctive version
    (``_disjunctive_rebuild.py``).

    Returns ``(solution, wall time [s], LPs or None)``."""
    sc = example_1(boxes)
    v = sc.vehicles[0]
    s0 = _initial_state(v)[None]
    sf = np.array([[1000.0 * v.goal[0], 1000.0 * v.goal[1], 0.0, 0.0]])
    pb = TrajectoryProblem(s0, sf, N, 1.0, v.v_max, v.a_max, n_speed=20, n_accel=20, state_bounds=bigm == "tight")
    pb.add(C.boxes(pb.layout, 1000.0 * threat_rects(sc)))
    t0 = time.perf_counter()
    if method == "disjunctive-rebuild":
        o = solve_rebuild(pb, SolverOptions(time_limit=limit))
        sol = SimpleNamespace(status=o.status, objective=o.objective, bound=o.bound, gap=o.gap, nodes=o.nodes,
                              rounds=o.lps, message=o.message)
    else:
        sol = pb.solve(SolverOptions(time_limit=limit), method=method, bigm=bigm)
    return sol, time.perf_counter() - t0


#: The step solver when the speed goal was set: HiGHS' branch and bound on the big-M model with lazy
#: rounds (a new model and HiGHS instance per round), 0.5 s of wall clock per step, as ex-4.11 ran it.
FILING = dict(method="highs", node_limit=None, time_limit=0.5)


def _ex2_summary(res) -> str:
    sc = example_2()
    goal = np.array([v.goal[:2] for v in sc.vehicles])
    left = np.hypot(*(res.positions[:, -1, :2] - goal).T)
    return f"arrived {int(np.count_nonzero(res.reached))}/3, km to the goal {np.round(left, 1).tolist()}"


@contextmanager
def highs_clock():
    """Time spent inside HiGHS' ``run`` by every node LP solved within (``NodeLp.lp_time``) [s].

    Yields a one-element list that holds the sum.  The LPs, their bases and so HiGHS' pivots
    are those of the plan, so a step solver that solves the same LPs spends at least this long:
    it is the floor of any speed-up that keeps the search, and so the plans, as they are."""
    total = [0.0]
    orig = NodeLp.solve

    def solve(self, *args, **kwargs):
        before = self.lp_time
        try:
            return orig(self, *args, **kwargs)
        finally:
            total[0] += self.lp_time - before

    NodeLp.solve = solve
    try:
        yield total
    finally:
        NodeLp.solve = orig


def _floor(label: str, lp: float, new: float, base: float) -> str:
    return (f"  {label}: HiGHS' own LP time {lp:.1f} s of the new run's {new:.1f} s ({lp / new:.0%}); with the same "
            f"node LPs no step solver takes less, so new / baseline cannot fall below {lp / base:.2f} "
            f"(a speed-up of at most {new / lp:.2f}x over the new run)")


def compare_steps(seconds: float) -> None:
    """Example 2, Table 4.1, the first ``seconds`` of flight: wall time of ``plan_receding`` with the
    library's step solver (the registry's node budget), with its baseline before the speed-up
    (``_rhc_baseline``: same nodes and LPs, so the same plan), and with the step solver at the time
    the goal was set (:data:`FILING`: HiGHS with a wall-clock limit, a different plan), in one run."""
    cfg = RhcConfig.table_4_1(max_time=seconds, node_limit=NODE_BUDGET, stall_time=None)
    print(f"Example 2 (4.11), Table 4.1, first {seconds:.0f} s of flight: the step solver (disjunctive, {NODE_BUDGET} "
          f"node LPs per step) against its baselines (load average {os.getloadavg()[0]:.2f})")
    walls, plans, lp = {}, {}, {}
    runs = (("new", cfg), ("baseline", cfg), ("HiGHS, 0.5 s/step", replace(cfg, **FILING)), ("new again", cfg))
    for label, c in runs:
        t0 = time.perf_counter()
        with highs_clock() as clock:
            if label == "baseline":
                with baseline():
                    res = plan_receding(example_2(), c, progress=False)
            else:
                res = plan_receding(example_2(), c, progress=False)
        walls[label], plans[label], lp[label] = time.perf_counter() - t0, res, clock[0]
        print(f"  {label:18s} wall {walls[label]:7.1f} s  statuses {res.counts()}  {_ex2_summary(res)}")
    new = min(walls["new"], walls["new again"])
    same = all(np.array_equal(plans[k].positions, plans["baseline"].positions)
               and list(plans[k].step_status) == list(plans["baseline"].step_status) for k in ("new", "new again"))
    print(f"  new / baseline = {new / walls['baseline']:.2f} (best of the two new runs; plans identical: {same}); "
          f"new / HiGHS at 0.5 s per step = {new / walls['HiGHS, 0.5 s/step']:.2f}; "
          f"load average {os.getloadavg()[0]:.2f}")
    best = min(("new", "new again"), key=walls.get)
    print(_floor("the floor", lp[best], walls[best], walls["baseline"]))


def compare_single(n: int) -> None:
    """The random scenarios of ex-4.12 (4.12, Table 4.2: one UAV, dynamic boundaries, 5 x 1 s, the
    registry's node budget), the first ``n``: CPU time of ``plan_receding`` with the library's step
    solver and with its baseline (``_rhc_baseline``: the base model built at every step), alternated
    twice in one run; the plans must be identical."""
    from uavtraj.scenario import random_scenarios

    scs = random_scenarios("dynamic", n, 0)
    cfg = RhcConfig.table_4_2(dt=1.0, max_time=4000.0, stall_time=None, node_limit=NODE_BUDGET, cost_to_go="none")
    print(f"\nex-4.12's first {n} random scenarios (one UAV, dynamic boundaries, {NODE_BUDGET} node LPs per step): "
          f"the step solver against its baseline (load average {os.getloadavg()[0]:.2f})")
    cpu: dict[str, list[float]] = {"new": [], "baseline": []}
    lp: dict[str, list[float]] = {"new": [], "baseline": []}
    plans: dict[str, list] = {}
    for label in ("new", "baseline", "new", "baseline"):
        t0 = time.process_time()
        with highs_clock() as clock:
            if label == "baseline":
                with baseline():
                    res = [plan_receding(sc, cfg, progress=False) for sc in scs]
            else:
                res = [plan_receding(sc, cfg, progress=False) for sc in scs]
        cpu[label].append(time.process_time() - t0)
        lp[label].append(clock[0])
        plans.setdefault(label, res)
        steps = sum(len(r.steps) for r in res)
        print(f"  {label:9s} CPU {cpu[label][-1]:7.1f} s  {steps} steps, arrived {sum(bool(r.reached[0]) for r in res)}/{n}")
    same = all(np.array_equal(a.positions, b.positions) and list(a.step_status) == list(b.step_status)
               for a, b in zip(plans["new"], plans["baseline"]))
    print(f"  new / baseline = {min(cpu['new']) / min(cpu['baseline']):.2f} (best of two each; plans identical: "
          f"{same}); load average {os.getloadavg()[0]:.2f}")
    i = int(np.argmin(cpu["new"]))
    print(_floor("the floor", lp["new"][i], cpu["new"][i], min(cpu["baseline"])))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--limit", type=float, default=600.0, help="time limit per fixed-horizon solve [s]")
    p.add_argument("--ex2-time", type=float, default=1500.0, help="simulated time of Example 2 [s]")
    p.add_argument("--skip-three", action="store_true", help="skip the three-box case")
    p.add_argument("--only-three", action="store_true", help="only the three-box case")
    p.add_argument("--skip-highs", action="store_true", help="skip HiGHS' MILP solver (minutes per case)")
    p.add_argument("--skip-ex2", action="store_true", help="skip Example 2")
    p.add_argument("--ex2-compare", type=float, default=600.0,
                   help="simulated time of the Example 2 step-solver comparison with the baseline [s] (0: skip)")
    p.add_argument("--only-compare", action="store_true", help="only the step-solver comparisons")
    p.add_argument("--single-compare", type=int, default=4,
                   help="random ex-4.12 scenarios of the one-UAV step-solver comparison (0: skip)")
    args = p.parse_args()
    print(f"load average at start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    if args.ex2_compare > 0:
        compare_steps(args.ex2_compare)
    if args.single_compare > 0:
        compare_single(args.single_compare)
    if args.only_compare:
        print(f"load average at the end: {os.getloadavg()[0]:.2f}")
        return
    cases = ([] if args.only_three else [(1, 130)]) + ([] if args.skip_three else [(3, 155)])
    for boxes, N in cases:
        print(f"\nExample 1, {'one box' if boxes == 1 else 'three boxes'}, N = {N} (thesis {THESIS[(boxes, N)]:.1f} s "
              f"with AMPL/CPLEX)")
        times = {}
        runs = (("disjunctive B&B (default)", "disjunctive", "tight"),
                ("disjunctive B&B, first version", "disjunctive-rebuild", "tight"),
                ("HiGHS MILP, per-row big-M", "highs", "tight"),
                ("HiGHS MILP, Omega = 8e5, free states", "highs", 8e5))
        for label, method, bigm in runs:
            if method == "highs" and args.skip_highs:
                continue
            load = os.getloadavg()[0]
            sol, t = solve_example_1(boxes, N, method, bigm, args.limit)
            times[label] = (t, sol)
            lps = f"  LPs {sol.rounds}" if method.startswith("disjunctive") else ""
            # the proven bound and the gap computed from it (the true gap, also for "optimal")
            print(f"  {label:40s} {t:8.2f} s  {sol.status}  cost {sol.objective:.3f}  bound {sol.bound:.3f}"
                  f"  gap {sol.gap:.2e}  nodes {sol.nodes}{lps}  (load {load:.2f})")
        ours = times["disjunctive B&B (default)"][0]
        first = times["disjunctive B&B, first version"][0]
        line = (f"  thesis / default = {THESIS[(boxes, N)] / ours:.1f}x;  first version / default = {first / ours:.1f}x")
        if not args.skip_highs:
            tight = times["HiGHS MILP, per-row big-M"][0]
            plain = times["HiGHS MILP, Omega = 8e5, free states"][0]
            line += (f";  plain big-M / default = {plain / ours:.1f}x;  per-row big-M / default = {tight / ours:.1f}x;"
                     f"  plain / per-row big-M (same HiGHS) = {plain / tight:.2f}x")
        costs = [s.objective for _, s in times.values() if s.status == "optimal"]
        line += f";  optimal costs agree to {np.ptp(costs) / max(costs):.1e} (relative)" if len(costs) > 1 else ""
        print(line + ("  (times at the limit are lower bounds)"
                      if any(s.status != "optimal" for _, s in times.values()) else ""))
    if args.skip_ex2:
        print(f"load average at the end: {os.getloadavg()[0]:.2f}")
        return
    print(f"\nExample 2 (4.11), Table 4.1, receding horizon 10 x 1 s, {args.ex2_time:.0f} s simulated, each step the "
          f"disjunctive search within {NODE_BUDGET} node LPs (no wall-clock limit)")
    variants = (("printed cost", {}), ("visibility cost-to-go (beyond the thesis)", {"cost_to_go": "visibility"}))
    for label, extra in variants:
        cfg = RhcConfig.table_4_1(max_time=args.ex2_time, stall_time=None, **extra)   # the registry's node budget
        t0 = time.perf_counter()
        res = plan_receding(example_2(), cfg)
        wall = time.perf_counter() - t0
        st = res.solve_times
        flown = float(np.nanmax(res.flight_time))
        print(f"  {label}: steps {len(st)}: solve time p50 {np.median(st) * 1e3:.1f} ms, "
              f"p95 {np.percentile(st, 95) * 1e3:.1f} ms, max {st.max():.3f} s (thesis max 5473 s); "
              f"statuses {res.counts()}")
        print(f"    total computation {st.sum():.1f} s for {flown:.0f} s of flight: {st.sum() / flown:.4f} s per flight "
              f"second (thesis 27844 s / 1286 s = {27844 / 1286:.1f}, ratio {27844 / 1286 / (st.sum() / flown):.0f}x); "
              f"wall {wall:.1f} s; arrived {res.reached.tolist()}")
    print(f"load average at the end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
