r"""Least-cost paths on the graphs: Dijkstra and the backward dynamic programme of 6.3.2.

:func:`dijkstra_path` is Dijkstra's algorithm {cite}`dijkstra1959` (networkx), the
``OptAlg`` of 6.3.2.  :func:`backward_dp` labels every node with its least cost to the
destination at once — the thesis' "dynamic programming-like" algorithm, useful when
several UAVs share a goal.

**Erratum (6.3.2).**  As printed, the DP visits each node's neighbours only in the round
in which the node is first reached (Step 2 takes :math:`p \in \Phi_i - \Phi_{i-1}`) and
stops when no new node is reached (Step 4).  A label lowered after its node's round is
never passed on, so the printed algorithm can stop with labels above the true cost-to-go
(:func:`printed_dp` reproduces it; :func:`printed_dp_counterexample` is a five-node
graph where it fails).  The fix is to re-scan the nodes whose label *changed* and to
stop when no label changes (Bellman–Ford–Moore label correcting); with non-negative
costs it ends after at most :math:`|V|` rounds with the exact cost-to-go, equal to
Dijkstra's.  :func:`backward_dp` is that corrected version, vectorised over arcs.

Examples
--------
>>> G, s, t = printed_dp_counterexample()
>>> dist, _ = backward_dp(G, t)
>>> printed, _ = printed_dp(G, t)
>>> float(dist[s]), float(printed[s]), dijkstra_path(G, s, t)[1]
(4.0, 11.0, 4.0)
"""

from __future__ import annotations

import numbers
from typing import Any, Hashable

import networkx as nx
import numpy as np

from ..errors import InfeasibleError, ScenarioError
from ..scenario import _describe, _finite_array

__all__ = ["dijkstra_path", "backward_dp", "dp_path", "printed_dp", "printed_dp_counterexample", "arc_arrays"]


def arc_arrays(G: nx.Graph, weight: str = "cost") -> tuple[list[Hashable], np.ndarray, np.ndarray, np.ndarray]:
    """``(nodes, tail, head, w)``: arcs of ``G`` as index arrays (both directions if undirected).

    Missing weights count as 1 (networkx's convention); a weight that is not a number, is
    ``nan`` or negative raises :class:`ScenarioError` naming the attribute (``inf``: an
    unusable arc).
    """
    nodes = list(G.nodes())
    index = {v: i for i, v in enumerate(nodes)}
    E = [(index[u], index[v], _cost(d.get(weight, 1.0), weight, u, v)) for u, v, d in G.edges(data=True)]
    arr = np.array(E, dtype=float).reshape(-1, 3)
    tail, head, w = arr[:, 0].astype(int), arr[:, 1].astype(int), arr[:, 2]
    if not G.is_directed():
        tail, head, w = np.concatenate([tail, head]), np.concatenate([head, tail]), np.concatenate([w, w])
    return nodes, tail, head, w


def _cost(value: Any, weight: str, u: Any, v: Any) -> float:
    """An arc cost: a number >= 0 (``inf`` allowed), never ``nan``, a boolean or a string."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real) or not float(value) >= 0:
        raise ScenarioError(f"edge ({u!r}, {v!r}) has {weight} = {_describe(value)}; costs must be numbers >= 0",
                            weight)
    return float(value)


def dijkstra_path(G: nx.Graph, source: Hashable, target: Hashable, weight: str = "cost") -> tuple[list, float]:
    """Least-cost path by Dijkstra's algorithm (6.3.2, ``OptAlg``).

    Returns
    -------
    (path, cost)
        Node list from ``source`` to ``target`` and its total ``weight``.

    Raises
    ------
    InfeasibleError
        ``target`` cannot be reached.
    ScenarioError
        Unknown nodes; a cost that is not a number, is ``nan`` or negative (missing costs
        count as 1).
    """
    for name, v in (("source", source), ("target", target)):
        if v not in G:
            raise ScenarioError(f"node {v!r} is not in the graph", name)
    for u, v, d in G.edges(data=True):
        _cost(d.get(weight, 1.0), weight, u, v)
    try:
        cost, path = nx.single_source_dijkstra(G, source, target, weight=weight)
    except nx.NetworkXNoPath:
        raise InfeasibleError(f"no path from {source!r} to {target!r}") from None
    return path, float(cost)


def backward_dp(G: nx.Graph, target: Hashable, weight: str = "cost") -> tuple[np.ndarray, np.ndarray]:
    """Least cost from every node to ``target`` (6.3.2, corrected: see the module erratum).

    Parameters
    ----------
    G : networkx.Graph or DiGraph
        Non-negative weights.
    target : node
    weight : str
        Edge attribute of the cost.

    Returns
    -------
    (dist, succ)
        Arrays over ``list(G.nodes())``: the least cost to ``target`` (``inf`` if none)
        and the index of the next node on a least-cost path (-1 at the target and at
        unreachable nodes).
    """
    if target not in G:
        raise ScenarioError(f"node {target!r} is not in the graph", "target")
    nodes, tail, head, w = arc_arrays(G, weight)
    if np.any(w < 0):
        raise ScenarioError("costs must be >= 0", weight)
    n = len(nodes)
    t = nodes.index(target)
    dist = np.full(n, np.inf)
    succ = np.full(n, -1)
    dist[t] = 0.0
    active = np.zeros(n, dtype=bool)
    active[t] = True
    for _ in range(n + 1):
        sel = active[head]  # arcs q -> p whose head p changed: relax q
        if not sel.any():
            break
        q, p = tail[sel], head[sel]
        cand = dist[p] + w[sel]
        order = np.lexsort((cand, q))
        q, p, cand = q[order], p[order], cand[order]
        first = np.concatenate([[True], q[1:] != q[:-1]])
        q, p, cand = q[first], p[first], cand[first]
        better = cand < dist[q]
        active[:] = False
        dist[q[better]] = cand[better]
        succ[q[better]] = p[better]
        active[q[better]] = True
    return dist, succ


def dp_path(G: nx.Graph, source: Hashable, succ: np.ndarray) -> list:
    """Follow the successors of :func:`backward_dp` from ``source`` to the target."""
    if source not in G:
        raise ScenarioError(f"node {source!r} is not in the graph", "source")
    nodes = list(G.nodes())
    arr = _finite_array(succ, "succ")
    if arr.shape != (len(nodes),) or np.any(arr != np.floor(arr)) or np.any((arr < -1) | (arr >= len(nodes))):
        raise ScenarioError(f"must be {len(nodes)} node indices (or -1), as backward_dp returns them", "succ")
    succ = arr.astype(int)
    i = nodes.index(source)
    path = [i]
    while succ[path[-1]] >= 0:
        path.append(int(succ[path[-1]]))
        if len(path) > len(nodes):  # pragma: no cover - succ of backward_dp is a tree
            raise ScenarioError("successor array has a cycle", "succ")
    return [nodes[k] for k in path]


def printed_dp(G: nx.Graph, target: Hashable, weight: str = "cost") -> tuple[dict, dict]:
    """The DP of 6.3.2 exactly as printed (Steps 1-4), for the erratum: may be wrong.

    Nodes of a level are scanned in ``G``'s node order.  Costs are checked as in
    :func:`arc_arrays`.

    Returns
    -------
    (cost, pred)
        Dicts node -> the label's cost and the label's first component.
    """
    if target not in G:
        raise ScenarioError(f"node {target!r} is not in the graph", "target")
    for u, v, d in G.edges(data=True):
        _cost(d.get(weight, 1.0), weight, u, v)
    cost: dict[Any, float] = {v: np.inf for v in G}
    pred: dict[Any, Any] = {v: None for v in G}
    cost[target] = 0.0
    order = {v: i for i, v in enumerate(G)}
    phi_prev: set = set()
    phi = {target}
    while True:
        psi: set = set()
        for p in sorted(phi - phi_prev, key=order.__getitem__):
            for q in G.neighbors(p):
                psi.add(q)
                c = float(G.edges[p, q].get(weight, 1.0))
                if cost[p] + c < cost[q]:
                    cost[q], pred[q] = cost[p] + c, p
                elif cost[q] + c < cost[p]:
                    cost[p], pred[p] = cost[q] + c, q
        new = phi | psi
        if new == phi:
            return cost, pred
        phi_prev, phi = phi, new


def printed_dp_counterexample() -> tuple[nx.Graph, int, int]:
    """``(G, s, t)``: five nodes on which the printed DP of 6.3.2 stops too early.

    ``t - a`` costs 10 but ``t - b - c - a`` costs 3; ``s`` hangs off ``a`` (cost 1) and
    is scanned before ``c`` lowers ``a``: the printed DP gives ``s`` the cost 11, the
    true cost-to-go is 4.
    """
    G = nx.Graph()
    G.add_nodes_from([0, 1, 2, 3, 4])  # t, a, b, s, c: s is scanned before c
    t, a, b, s, c = 0, 1, 2, 3, 4
    G.add_edge(t, a, cost=10.0)
    G.add_edge(t, b, cost=1.0)
    G.add_edge(b, c, cost=1.0)
    G.add_edge(c, a, cost=1.0)
    G.add_edge(a, s, cost=1.0)
    return G, s, t
