r"""The backward dynamic programme of thesis 6.3.2 (Steps 1-4): the labels it stops with.

The thesis labels every node with its least cost to the destination :math:`P_e`.  Step 2
scans the neighbours of the nodes :math:`p \in \Phi_i - \Phi_{i-1}`, the nodes first
reached in the previous round; Step 3 lowers a label when an edge gives a cheaper one;
Step 4 stops when no new node is reached, :math:`\Phi_{i+1} = \Phi_i`.  The text then
says that the second component of each label "gives the optimal total cost to reach
:math:`P_e` from that node".  A label lowered after its node's round is never passed on,
so the claim fails; the label-correcting form (Bellman-Ford-Moore) scans the nodes whose
label was lowered in the previous round and stops when no label changes.

Both are written here from the text, independently of :mod:`uavtraj.graph.search`
(whose ``printed_dp`` and ``backward_dp`` the tests compare with them), and judged
against Dijkstra's least costs (:func:`networkx.single_source_dijkstra_path_length`) on
the five-node graph of the book's page on graphs and on seeded random graphs.
"""

from __future__ import annotations

import functools
from typing import Any, Hashable

import networkx as nx
import numpy as np
import sympy as sp

from ._claims import Claim, holds, verdicts

__all__ = ["printed_labels", "corrected_labels", "graphs", "claims", "check", "N_RANDOM"]

#: seeded random connected graphs the programmes are run on, besides the five-node example
N_RANDOM = 40

_PRINTED_TEX = (r"\Phi_{i+1} = \Phi_i \cup \Psi_i:\ \text{scan } p \in \Phi_i \setminus \Phi_{i-1},\ "
                r"\text{stop when } \Phi_{i+1} = \Phi_i")
_CORRECTED_TEX = (r"C_1 = \{P_e\},\ C_{i+1} = \{q : \text{label lowered in round } i\}:\ "
                  r"\text{scan } p \in C_i,\ \text{stop when } C_{i+1} = \emptyset")


def printed_labels(G: nx.Graph, target: Hashable, weight: str = "cost") -> dict[Hashable, Any]:
    """Second label components after Steps 1-4 of 6.3.2 as printed (nodes of a round in ``G``'s order).

    Parameters
    ----------
    G : networkx.Graph
        Undirected, non-negative edge costs in ``weight``.
    target : node
        The destination :math:`P_e`.
    weight : str
        Edge attribute holding the cost.

    Returns
    -------
    dict
        Node -> cost label (``inf`` for a node never reached).
    """
    order = {v: i for i, v in enumerate(G)}
    label = {v: float("inf") for v in G}
    label[target] = 0                                   # Step 1
    before: set = set()                                 # Phi_0
    phi = {target}                                      # Phi_1
    while True:
        psi: set = set()
        for p in sorted(phi - before, key=order.__getitem__):    # Step 2: p in Phi_i - Phi_{i-1}
            for q in G.neighbors(p):
                psi.add(q)
                c = G.edges[p, q][weight]
                if label[p] + c < label[q]:                      # Step 3
                    label[q] = label[p] + c
                elif label[q] + c < label[p]:
                    label[p] = label[q] + c
        grown = phi | psi                               # Step 4
        if grown == phi:
            return label
        before, phi = phi, grown


def corrected_labels(G: nx.Graph, target: Hashable, weight: str = "cost") -> dict[Hashable, Any]:
    """Labels of the label-correcting programme: scan the nodes lowered in the last round, stop when none is.

    Parameters
    ----------
    G : networkx.Graph
        Undirected, non-negative edge costs in ``weight``.
    target : node
        The destination.
    weight : str
        Edge attribute holding the cost.

    Returns
    -------
    dict
        Node -> least cost to ``target`` (``inf`` for a node not connected to it).
    """
    order = {v: i for i, v in enumerate(G)}
    label = {v: float("inf") for v in G}
    label[target] = 0
    changed = {target}
    for _ in range(G.number_of_nodes() + 1):    # with costs >= 0 a label is final after |V| rounds
        if not changed:
            break
        lowered: set = set()
        for p in sorted(changed, key=order.__getitem__):
            for q in G.neighbors(p):
                c = G.edges[p, q][weight]
                if label[p] + c < label[q]:
                    label[q] = label[p] + c
                    lowered.add(q)
        changed = lowered
    return label


def _random_graph(rng: np.random.Generator) -> tuple[nx.Graph, int]:
    """A connected graph of 6-14 nodes with integer costs 1-20: a random spanning tree plus random chords."""
    n = int(rng.integers(6, 15))
    G = nx.Graph()
    G.add_nodes_from(range(n))
    for v in range(1, n):                       # spanning tree: each node joins an earlier one
        G.add_edge(v, int(rng.integers(0, v)), cost=int(rng.integers(1, 21)))
    for _ in range(int(rng.integers(n // 2, 2 * n))):
        u, v = (int(x) for x in rng.choice(n, size=2, replace=False))
        if not G.has_edge(u, v):
            G.add_edge(u, v, cost=int(rng.integers(1, 21)))
    return G, 0


@functools.lru_cache(maxsize=None)
def graphs() -> tuple[tuple[nx.Graph, Hashable], ...]:
    """``((G, target), ...)``: the five-node example of the graph page first, then :data:`N_RANDOM` random graphs."""
    from uavtraj.graph import printed_dp_counterexample

    G, _, t = printed_dp_counterexample()
    rng = np.random.default_rng(632)
    return ((G, t), *(_random_graph(rng) for _ in range(N_RANDOM)))


def _as_matrix(label: dict, G: nx.Graph) -> sp.Matrix:
    return sp.Matrix([sp.nsimplify(label[v]) if label[v] != float("inf") else sp.oo for v in G])


def _labels(algorithm) -> tuple[sp.Matrix, ...]:
    """The labels of ``algorithm`` on every graph of :func:`graphs`, one column per graph, in node order."""
    return tuple(_as_matrix(algorithm(G, t), G) for G, t in graphs())


def _least_costs(labels: tuple[sp.Matrix, ...]) -> tuple[bool, str]:
    """Labels equal to Dijkstra's least cost to the target at every node of every graph?"""
    gs = graphs()
    if len(labels) != len(gs):
        return False, f"{len(labels)} label vectors for {len(gs)} graphs"
    wrong = []
    for k, ((G, t), lab) in enumerate(zip(gs, labels)):
        dist = nx.single_source_dijkstra_path_length(G, t, weight="cost")
        bad = [(v, lab[i], dist[v]) for i, v in enumerate(G) if float(lab[i]) != float(dist[v])]
        if bad:
            wrong.append((k, bad))
    if not wrong:
        return True, f"equal to Dijkstra's least cost at every node of all {len(gs)} graphs"
    k0, bad0 = wrong[0]
    v, got, true = bad0[-1]
    where = "the five-node example" if k0 == 0 else f"random graph {k0}"
    names = {0: "t", 1: "a", 2: "b", 3: "s", 4: "c"} if k0 == 0 else {}
    random_wrong = sum(1 for k, _ in wrong if k > 0)
    return False, (f"on {where} node {names.get(v, v)} gets {got}, its least cost is {true:g}; wrong labels on "
                   f"{random_wrong} of {len(gs) - 1} random graphs")


@functools.lru_cache(maxsize=None)
def claims() -> tuple[Claim, ...]:
    return (
        Claim("6.3.2 (backward DP)", lambda: _labels(printed_labels), holds(_least_costs),
              "The text says the labels of the backward dynamic programme (Steps 1-4) are the least costs to the "
              "destination. Its labels, run as printed (the nodes of a round in the graph's order), on the five-node "
              "graph of the page on graphs (t - a costs 10, t - b - c - a costs 3, s hangs off a) and on "
              f"{N_RANDOM} seeded random connected graphs of 6-14 nodes with integer costs 1-20, compared exactly "
              "with Dijkstra's least costs (networkx).",
              corrected=lambda: _labels(corrected_labels),
              display=lambda: (_PRINTED_TEX, _CORRECTED_TEX),
              consequence=("a label lowered after its node's round is never passed on, so the programme can stop "
                           "with costs above the optimum and paths that are not the least-risk ones; the fix "
                           "re-scans the nodes whose label changed and stops when no label changes "
                           "(Bellman-Ford-Moore), which with non-negative costs ends within |V| rounds. "
                           "uavtraj.graph.backward_dp is the corrected programme; uavtraj.graph.printed_dp replays "
                           "the printed one.")),
    )


def check():
    """Verdict of the backward dynamic programme of 6.3.2."""
    return verdicts(claims())
