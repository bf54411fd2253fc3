"""Time the chapter-6 graph planners (printed against their goals, never asserted).

1. Bounded Voronoi diagram + extended graph for 1,000 threats (goal < 0.5 s), beside
   one plain scipy Voronoi call on the same sites.
2. LCLR on scenario 23 with 200 fictitious threats (goal < 0.2 s): graph, costs and
   search, with the label counts with and without preprocessing.
3. The twelve OR-Library RCSP problems together (goal < 0.2 s), with label counts with
   and without preprocessing, and plain enumeration of simple paths (networkx) run in
   the same process with a time cap.

    python benchmarks/bench_graph.py [--repeat 5] [--enum-cap 2.0]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

import networkx as nx
import numpy as np
from scipy.spatial import Voronoi

from uavtraj import random_scenario
from uavtraj.graph import (
    assign_costs,
    backward_dp,
    bounded_voronoi,
    dijkstra_path,
    extended_graph,
    fictitious_sites,
    lclr_solve,
)
from uavtraj.graph.orlib import read_rcsp
from uavtraj.scenario import Area

RCSP = Path(__file__).resolve().parents[1] / "tests" / "data" / "rcsp"
OPTIMA = {1: 131, 2: 131, 3: 2, 4: 2, 9: 420, 10: 420, 11: 6, 12: 6, 17: 652, 18: 652, 19: 6, 20: 6}


def median_time(f, repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def enumerate_simple_paths(G: nx.Graph, s, t, bound: float, cap: float) -> tuple[float, int, float, bool]:
    """Best risk within the bound by plain depth-first enumeration of simple paths (no pruning
    other than the bound itself); stops after ``cap`` seconds."""
    t0 = time.perf_counter()
    best, count, steps = np.inf, 0, 0
    adj = {u: [(v, d["risk"], d["length"]) for v, d in G[u].items()] for u in G}
    on_path = {s}
    stack = [(s, iter(adj[s]), 0.0, 0.0)]
    while stack:
        steps += 1
        if steps % 4096 == 0 and time.perf_counter() - t0 > cap:
            return time.perf_counter() - t0, count, best, False
        u, it, R, L = stack[-1]
        nxt = next(it, None)
        if nxt is None:
            stack.pop()
            on_path.discard(u)
            continue
        v, r, l = nxt
        if v in on_path:
            continue
        if v == t:
            count += 1
            if L + l <= bound:
                best = min(best, R + r)
            continue
        on_path.add(v)
        stack.append((v, iter(adj[v]), R + r, L + l))
    return time.perf_counter() - t0, count, best, True


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--enum-cap", type=float, default=2.0, help="seconds allowed to plain enumeration per problem")
    args = p.parse_args()
    load = os.getloadavg()[0]
    print(f"machine load (1 min): {load:.2f} on {os.cpu_count()} cores" + ("  [loaded: timings noisy]" if load > 1.5 else ""))

    # 1. bounded Voronoi + extended graph, 1,000 threats
    rng = np.random.default_rng(0)
    P = rng.uniform(0, 200, (1000, 2))
    area = Area(0, 200, 0, 200)
    t_vor, H = median_time(lambda: extended_graph(bounded_voronoi(P, area), (20.0, 20.0), (180.0, 180.0)), args.repeat)
    t_scipy, _ = median_time(lambda: Voronoi(P), args.repeat)
    print(f"\n[1] bounded Voronoi + extended graph, 1000 threats: median {t_vor:.3f} s over {args.repeat} runs "
          f"(goal < 0.5 s); {H.number_of_nodes()} nodes, {H.number_of_edges()} edges")
    print(f"    one plain scipy Voronoi call (unbounded, no graph): {t_scipy:.3f} s -> ratio {t_vor / t_scipy:.1f}")
    t_cost, _ = median_time(lambda: assign_costs(H, P, height=2.0), 1)
    s1, t1 = H.graph["source"], H.graph["target"]
    t_dij, (_, c_dij) = median_time(lambda: dijkstra_path(H, s1, t1, "risk"), args.repeat)
    t_dp, (dist, _) = median_time(lambda: backward_dp(H, t1, "risk"), args.repeat)
    print(f"    exact exposure of all {H.number_of_edges()} edges against 1000 radars: {t_cost:.3f} s; "
          f"Dijkstra (one pair) {t_dij * 1e3:.1f} ms, backward DP (all nodes) {t_dp * 1e3:.1f} ms, "
          f"same cost: {abs(dist[s1] - c_dij) <= 1e-12 * c_dij}")

    # 2. LCLR with 200 fictitious threats
    sc = random_scenario("comparison", 23)
    v = sc.vehicles[0]
    ta = sc.threat_arrays()

    def build():
        sites = np.concatenate([ta.positions[:, :2], fictitious_sites(sc.area, 200, np.random.default_rng(1))])
        G = extended_graph(bounded_voronoi(sites, sc.area), v.start, v.goal)
        assign_costs(G, ta.positions, ta.strengths, height=2.0)
        return G

    t_build, G = median_time(build, args.repeat)
    s, t = G.graph["source"], G.graph["target"]
    _, Lmin = dijkstra_path(G, s, t, "length")
    bound = 1.15 * Lmin
    t_lclr, res = median_time(lambda: lclr_solve(G, s, t, bound), args.repeat)
    t_plain, plain = median_time(lambda: lclr_solve(G, s, t, bound, preprocess=False), max(1, args.repeat // 2))
    print(f"\n[2] LCLR, scenario 23 + 200 fictitious threats ({G.number_of_nodes()} nodes, {G.number_of_edges()} edges), "
          f"bound = 1.15 x shortest = {bound:.1f} km")
    print(f"    graph + costs {t_build:.3f} s, lclr {t_lclr:.3f} s, total {t_build + t_lclr:.3f} s (goal < 0.2 s); "
          f"solved by {res.solved_by}")
    print(f"    labels: {res.labels_created} with preprocessing ({res.rounds} rounds, arcs {res.arcs[0]} -> {res.arcs[1]}), "
          f"{plain.labels_created} without ({t_plain:.3f} s); same risk: {plain.risk == res.risk}")
    t_en, cnt, best, done = enumerate_simple_paths(G, s, t, bound, args.enum_cap)
    print(f"    plain enumeration of simple paths: {'finished' if done else 'stopped'} after {t_en:.2f} s, "
          f"{cnt} paths, best risk so far {best:.6g} vs optimum {res.risk:.6g} "
          f"({'equal' if best == res.risk else 'not reached'})")

    # 3. OR-Library
    print("\n[3] OR-Library RCSP (Beasley & Christofides 1989)")
    print(f"    {'file':<7} {'n':>4} {'m':>5} {'ub':>4} {'opt':>4} {'ours':>5} {'ms':>6} {'labels':>7} {'plain':>6} {'plain ms':>8}  how")
    tot, tot_plain = 0.0, 0.0
    probs = []
    for k in sorted(OPTIMA):
        Gk, sk, tk, ub = read_rcsp(RCSP / f"rcsp{k}.txt")
        probs.append((k, Gk, sk, tk, ub))
        tk_, r = median_time(lambda: lclr_solve(Gk, sk, tk, ub), args.repeat)
        tp_, rp = median_time(lambda: lclr_solve(Gk, sk, tk, ub, preprocess=False), max(1, args.repeat // 2))
        tot += tk_
        tot_plain += tp_
        flag = "" if r.risk == OPTIMA[k] == rp.risk else "  MISMATCH"
        print(f"    rcsp{k:<3} {Gk.number_of_nodes():>4} {Gk.number_of_edges():>5} {ub:>4g} {OPTIMA[k]:>4} {r.risk:>5g} "
              f"{tk_ * 1e3:>6.1f} {r.labels_created:>7} {rp.labels_created:>6} {tp_ * 1e3:>8.1f}  {r.solved_by}{flag}")
    print(f"    all twelve: {tot:.3f} s with preprocessing (goal < 0.2 s), {tot_plain:.3f} s plain label setting")
    k, Gk, sk, tk, ub = probs[0]
    t_en, cnt, best, done = enumerate_simple_paths(Gk, sk, tk, ub, args.enum_cap)
    print(f"    plain enumeration of simple paths on rcsp{k}: {'finished' if done else 'stopped'} after {t_en:.2f} s "
          f"and {cnt} paths (best risk so far {best:g}, optimum {OPTIMA[k]})")


if __name__ == "__main__":
    main()
