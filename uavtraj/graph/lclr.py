r"""Length-constrained least-risk paths (thesis 6.5; the resource-constrained shortest path).

Find the least-risk path from ``s`` to ``t`` whose length does not exceed
:math:`l_{ub}`.  The problem is NP-hard in general {cite}`handler1980`; the thesis
solves it exactly by preprocessing followed by label setting with dominance
{cite}`joksch1966,beasley1989,dumitrescu2003` (its ref. [24]):

1. *Preprocessing* (6.5.2 steps 4-11).  Four shortest-path trees
   {cite}`dijkstra1959` — least length and least risk, from ``s`` and to ``t`` — give
   lower bounds :math:`L_{si}, L_{it}, R_{si}, R_{it}` for every node.  The least-length
   path is feasible, so its risk is an incumbent bound :math:`M`; if the least-risk
   path meets the bound it is optimal.  A node is deleted when
   :math:`L_{sj}+L_{jt} > l_{ub}` or :math:`R_{sj}+R_{jt} \ge M`, an arc when
   :math:`L_{si}+l_{ij}+L_{jt} > l_{ub}` or :math:`R_{si}+r_{ij}+R_{jt} \ge M`; an arc
   whose least-risk completion (:math:`\mathcal P^r_{si}`, arc, :math:`\mathcal P^r_{jt}`)
   meets the length bound improves :math:`M` (the completion is a walk; erasing its
   loops gives a simple path no worse in either measure).  Repeat while the graph
   shrinks.
2. *Label setting* (steps 12-16).  Labels (length, risk) leave ``s``; they are made
   permanent in order of increasing length (a binary heap instead of the thesis'
   buckets, so lengths need not be integers).  A label is extended along an arc only if
   it can still meet the bound (:math:`L+l_{ij}+L_{jt}\le l_{ub}`), can still beat the
   incumbent (:math:`R+r_{ij}+R_{jt}<M`) and is not dominated at its head.  Because
   permanent labels at a node arrive with non-decreasing length, a new label is
   dominated exactly when its risk is not below the last permanent risk there, so the
   dominance test is one comparison.  Every label reaching ``t`` lowers :math:`M`; the
   last one is optimal.

**Corrections to 6.5.2 as printed.**  Step 10 sets :math:`M = R_{si}+r_{ij}+R_{jt}`
for every arc whose least-risk completion meets the bound, which can *raise* the
incumbent; it must be the minimum.  Steps 9-10 delete every node and arc whose bound is
:math:`\ge M` — including those of the incumbent path itself — and step 16 then
selects from the labels at the target only, which may be empty although the incumbent
is optimal: the incumbent path has to be kept and returned when no label beats it
(here ``solved_by="incumbent"``).  The completion through an arc is a walk, not
necessarily a path (its loops are erased here).  Step 5's :math:`l_*` is :math:`l_{ub}`.

The result is exact (no tolerance other than floating-point sums): the tests compare it
with brute-force enumeration of all simple paths and with the known optima of the
twelve single-resource OR-Library problems of {cite}`beasley1989`.

Vertex weights (node attributes of the same names, default 0) count once for every
vertex of the path, ``s`` and ``t`` included (the OR-Library convention); they are
moved onto the arcs entering each vertex.  Directed, undirected and multi-graphs work;
an undirected edge is two opposite arcs.

Examples
--------
>>> import networkx as nx
>>> G = nx.DiGraph()
>>> G.add_edge("s", "a", risk=1.0, length=5.0); G.add_edge("a", "t", risk=1.0, length=5.0)
>>> G.add_edge("s", "t", risk=5.0, length=3.0)
>>> lclr_path(G, "s", "t", 10.0)
(['s', 'a', 't'], 2.0, 10.0)
>>> lclr_path(G, "s", "t", 9.0)
(['s', 't'], 5.0, 3.0)
"""

from __future__ import annotations

import heapq
import numbers
import time
from dataclasses import dataclass, field
from typing import Any, Hashable

import networkx as nx
import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from ..errors import InfeasibleError, ScenarioError
from ..scenario import _count, _describe, _finite_array

__all__ = ["LCLRResult", "lclr_path", "lclr_solve", "lclr_arrays", "pareto_front", "brute_force_lclr"]


@dataclass
class LCLRResult:
    """Outcome of :func:`lclr_solve`.

    Attributes
    ----------
    path : list
        Nodes from source to target.
    risk, length : float
        Totals of the path (vertex weights included).
    solved_by : str
        ``"least-risk"`` (the least-risk path meets the bound, step 5),
        ``"incumbent"`` (preprocessing found a path no label could beat) or
        ``"labels"`` (label setting found it).
    labels_created, labels_permanent : int
        Labels pushed and made permanent by the label setting.
    rounds : int
        Preprocessing rounds (each: four shortest-path trees and one elimination scan).
    nodes, arcs : tuple of int
        Sizes before and after preprocessing.
    time_preprocess, time_labels : float
        Wall-clock times [s].
    """

    path: list
    risk: float
    length: float
    solved_by: str = "labels"
    labels_created: int = 0
    labels_permanent: int = 0
    rounds: int = 0
    nodes: tuple[int, int] = (0, 0)
    arcs: tuple[int, int] = (0, 0)
    time_preprocess: float = 0.0
    time_labels: float = 0.0
    info: dict = field(default_factory=dict)


# -- graph -> arrays ----------------------------------------------------------------------
def _weight(value: Any, attr: str, where: str) -> float:
    """An arc or vertex weight: a real number (not a boolean, not a string); the range is checked later."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ScenarioError(f"{where} has {attr} = {_describe(value)}; it must be a number", attr)
    return float(value)


def _graph_arrays(G: nx.Graph, risk: str, length: str):
    """Index arrays of ``G``; every arc must carry both attributes (a missing one is an error, not 0)."""
    if not isinstance(G, nx.Graph):
        raise ScenarioError(f"must be a networkx graph, got {type(G).__name__}", "G")
    nodes = list(G.nodes())
    index = {v: i for i, v in enumerate(nodes)}
    rows = []
    for u, v, d in G.edges(data=True):
        for attr in (risk, length):
            if attr not in d:
                raise ScenarioError(f"edge ({u!r}, {v!r}) has no {attr!r} attribute; every edge needs both "
                                    f"{risk!r} and {length!r}", attr)
        rows.append((index[u], index[v], _weight(d[risk], risk, f"edge ({u!r}, {v!r})"),
                     _weight(d[length], length, f"edge ({u!r}, {v!r})")))
    arr = np.array(rows, dtype=float).reshape(-1, 4)
    tail, head = arr[:, 0].astype(np.int64), arr[:, 1].astype(np.int64)
    r, l = arr[:, 2].copy(), arr[:, 3].copy()
    if not G.is_directed():
        tail, head = np.concatenate([tail, head]), np.concatenate([head, tail])
        r, l = np.concatenate([r, r]), np.concatenate([l, l])
    nr = np.array([_weight(G.nodes[v].get(risk, 0.0), risk, f"node {v!r}") for v in nodes])
    nl = np.array([_weight(G.nodes[v].get(length, 0.0), length, f"node {v!r}") for v in nodes])
    return nodes, index, tail, head, r, l, nr, nl


def _check_weights(r: np.ndarray, l: np.ndarray, what: str, risk: str, length: str) -> None:
    if np.any(np.isnan(r)) or np.any(r < 0):
        raise ScenarioError(f"{what} risks must be >= 0 (inf: unusable)", risk)
    _finite_array(l, length, low=0.0)  # finite, >= 0, of magnitude <= NUMBER_LIMIT


def _length_bound(value: Any) -> float:
    """A length bound: a number >= 0, or +inf for none."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ScenarioError(f"must be a number >= 0 (inf: no bound), got {_describe(value)}", "length_bound")
    b = float(value)
    if np.isnan(b) or b < 0:
        raise ScenarioError(f"must be a number >= 0 (inf: no bound), got {b}", "length_bound")
    return b


# -- shortest-path trees ------------------------------------------------------------------------
class _Trees:
    """Least length / least risk trees from s and to t over the alive arcs (scipy Dijkstra)."""

    def __init__(self, n, tail, head, r, l, alive, s, t):
        self.n = n
        a = np.flatnonzero(alive)
        key = tail[a] * n + head[a]
        # one representative arc per (u, v) pair and criterion: the lexicographic minimum
        arc_r = self._best(a, key, r[a], l[a])
        arc_l = self._best(a, key, l[a], r[a])
        self.Rs, self.pred_rs, self.arc_rs = self._run(tail, head, r, arc_r, s, False)
        self.Rt, self.succ_rt, self.arc_rt = self._run(tail, head, r, arc_r, t, True)
        self.Ls, self.pred_ls, self.arc_ls = self._run(tail, head, l, arc_l, s, False)
        self.Lt, _, _ = self._run(tail, head, l, arc_l, t, True)
        # lengths along the least-risk trees
        self.LRs = self._along(self.pred_rs, self.arc_rs, l)
        self.LRt = self._along(self.succ_rt, self.arc_rt, l)

    @staticmethod
    def _best(a, key, first, second):
        order = np.lexsort((second, first, key))
        k = key[order]
        keep = np.concatenate([[True], k[1:] != k[:-1]])[: len(k)]
        return a[order[keep]]

    def _run(self, tail, head, w, arcs, root, reverse):
        n = self.n
        u, v = (head[arcs], tail[arcs]) if reverse else (tail[arcs], head[arcs])
        A = csr_matrix((w[arcs], (u, v)), shape=(n, n))
        dist, pred = dijkstra(A, directed=True, indices=root, return_predecessors=True)
        pred = np.where(pred >= 0, pred, -1)
        arc_of = np.full(n, -1)
        has = np.flatnonzero(pred >= 0)
        if len(has):  # the arc of each tree edge (pred[q], q), by binary search on the pair keys
            kk = u * n + v
            o = np.argsort(kk)
            arc_of[has] = arcs[o[np.searchsorted(kk[o], pred[has] * n + has)]]
        return dist, pred, arc_of

    @staticmethod
    def _along(pred, arc_of, l):
        """Sum of ``l`` along each node's tree path (pointer doubling)."""
        acc = np.concatenate([l, [0.0]])[arc_of]  # arc -1 (the root, unreached nodes) adds 0
        anc = pred.copy()
        while np.any(anc >= 0):
            has = anc >= 0
            acc = acc + np.where(has, acc[np.maximum(anc, 0)], 0.0)
            anc = np.where(has, anc[np.maximum(anc, 0)], -1)
        return acc

    @staticmethod
    def path_arcs(pred, arc_of, v):
        """Arcs of the tree path from ``v`` to the root, in the order walked."""
        out = []
        while pred[v] >= 0:
            out.append(int(arc_of[v]))
            v = int(pred[v])
        return out


def _loop_erase(start: int, arcs: list[int], head: np.ndarray) -> tuple[list[int], list[int]]:
    """Nodes and arcs of the walk from ``start`` along ``arcs`` with its cycles removed."""
    nodes, kept = [start], []
    where = {start: 0}
    for a in arcs:
        v = int(head[a])
        if v in where:  # a cycle closes: cut back to the first visit
            k = where[v]
            for x in nodes[k + 1:]:
                del where[x]
            nodes, kept = nodes[:k + 1], kept[:k]
        else:
            where[v] = len(nodes)
            nodes.append(v)
            kept.append(a)
    return nodes, kept


# -- the solver --------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Instance:
    """A checked LCLR instance on index arrays, vertex weights folded into the arcs entering each vertex.

    ``r0, l0`` are the source's own weights (the start label); ``slack`` is the length bound
    the pruning compares against (see :func:`_instance`)."""

    n: int
    tail: np.ndarray
    head: np.ndarray
    r: np.ndarray
    l: np.ndarray
    s: int
    t: int
    r0: float
    l0: float
    bound: float
    slack: float


def _instance(n, tail, head, risk, length, source, target, length_bound, node_risk, node_length) -> _Instance:
    """Check the arguments of :func:`lclr_arrays` (each error names its argument) and fold the vertex weights."""
    n = _count(n, "n", low=1, high=10**9)
    tail, head = _indices(tail, "tail", n), _indices(head, "head", n)
    if tail.shape != head.shape:
        raise ScenarioError(f"tail and head must have the same length, got {len(tail)} and {len(head)}", "head")
    m = len(tail)
    r = _finite_array(risk, "risk", low=0.0, allow_inf=True, limit=np.inf).reshape(-1).copy()
    l = _finite_array(length, "length", low=0.0).reshape(-1).copy()
    nr = np.zeros(n) if node_risk is None else _finite_array(node_risk, "node_risk", low=0.0, limit=np.inf).reshape(-1)
    nl = np.zeros(n) if node_length is None else _finite_array(node_length, "node_length", low=0.0).reshape(-1)
    for name, arr, size in (("risk", r, m), ("length", l, m), ("node_risk", nr, n), ("node_length", nl, n)):
        if len(arr) != size:
            raise ScenarioError(f"must have {size} entries, got {len(arr)}", name)
    s = _count(source, "source", high=n - 1)
    t = _count(target, "target", high=n - 1)
    bound = _length_bound(length_bound)
    # Pruning compares lower bounds summed along *other* paths (the trees), whose rounding
    # differs from a label's own sum by a few ulps: prune against a slightly larger bound
    # and decide feasibility on the label's (path-order) sum itself, exactly.
    slack = bound + 1e-9 * abs(bound) if np.isfinite(bound) else bound
    # vertex weights onto the arcs entering each vertex; the source's is the start label
    return _Instance(n, tail, head, r + nr[head], l + nl[head], s, t, float(nr[s]), float(nl[s]), bound, slack)


@dataclass
class _Reduction:
    """What the preprocessing (steps 4-11) leaves for the label setting.

    Attributes
    ----------
    alive : ndarray of bool (m,)
        Arcs not eliminated.
    Lt, Rt : ndarray (n,)
        Least length and least risk from each node to the target (zeros without preprocessing).
    M : float
        Risk of the incumbent (``inf``: none).
    best_arcs : list of int or None
        Arcs of the incumbent path.
    least_risk : list of int or None
        Arcs of the least-risk path when it meets the bound (step 5): the answer.
    """

    alive: np.ndarray
    Lt: np.ndarray
    Rt: np.ndarray
    M: float = np.inf
    best_arcs: list[int] | None = None
    least_risk: list[int] | None = None


def _reduce(g: _Instance, res: LCLRResult, alive: np.ndarray, *, prune_risk: bool, front: bool,
            names: tuple) -> _Reduction:
    """Steps 4-11: shortest-path trees, the incumbent, eliminations, until the graph no longer changes.

    Counts the rounds in ``res.rounds``; ``names`` are the source and target as given (for
    the messages).

    Raises
    ------
    InfeasibleError
        No path, or the shortest one over the bound.
    """
    red = _Reduction(alive, np.zeros(g.n), np.zeros(g.n))
    tail, head, r, l, r0, l0 = g.tail, g.head, g.r, g.l, g.r0, g.l0
    while True:
        res.rounds += 1
        tr = _Trees(g.n, tail, head, r, l, red.alive, g.s, g.t)
        if not l0 + tr.Ls[g.t] <= g.slack:
            if res.rounds > 1:  # the reduced graph holds no better path: keep the incumbent
                red.alive[:] = False
                return red
            if not np.isfinite(tr.Ls[g.t]):
                raise InfeasibleError(f"no path from {names[0]} to {names[1]}")
            raise InfeasibleError(f"the shortest path has length {l0 + tr.Ls[g.t]:.6g} > bound {g.bound:.6g}")
        if res.rounds == 1:  # step 4: the least-length path is the first incumbent
            arcs = tr.path_arcs(tr.pred_ls, tr.arc_ls, g.t)[::-1]
            if prune_risk and _sum(l, arcs, l0) <= g.bound:
                red.best_arcs, red.M = arcs, _sum(r, arcs, r0)
        if res.rounds == 1 and not front:  # step 5: the least-risk path meets the bound
            arcs = tr.path_arcs(tr.pred_rs, tr.arc_rs, g.t)[::-1]
            if _sum(l, arcs, l0) <= g.bound:
                red.least_risk = arcs
                return red
        red.Lt, red.Rt = tr.Lt, tr.Rt
        if prune_risk:
            _improve_incumbent(g, tr, red)
        new_alive = red.alive & ~_eliminated(g, tr, red.M)
        if new_alive.sum() == red.alive.sum():
            return red  # step 11: the graph no longer changes
        red.alive = new_alive
        if not red.alive.any():
            return red


def _improve_incumbent(g: _Instance, tr: _Trees, red: _Reduction) -> None:
    """Step 10, second half: the best least-risk completion through an arc that meets the bound, loops erased."""
    tail, head, r, l = g.tail, g.head, g.r, g.l
    cand = red.alive & (g.l0 + tr.LRs[tail] + l + tr.LRt[head] <= g.slack)
    if not cand.any():
        return
    val = np.where(cand, g.r0 + tr.Rs[tail] + r + tr.Rt[head], np.inf)
    k = int(np.argmin(val))
    if not val[k] < red.M:
        return
    walk = (tr.path_arcs(tr.pred_rs, tr.arc_rs, int(tail[k]))[::-1] + [k]
            + tr.path_arcs(tr.succ_rt, tr.arc_rt, int(head[k])))
    _, kept = _loop_erase(g.s, walk, head)
    rk = _sum(r, kept, g.r0)
    if rk < red.M and _sum(l, kept, g.l0) <= g.bound:
        red.M, red.best_arcs = rk, kept


def _eliminated(g: _Instance, tr: _Trees, M: float) -> np.ndarray:
    """Steps 9-10: the arcs that cannot be on a path within the bound and below the incumbent risk ``M``."""
    tail, head, r, l, r0, l0 = g.tail, g.head, g.r, g.l, g.r0, g.l0
    Ls, Rs, Lt, Rt = tr.Ls, tr.Rs, tr.Lt, tr.Rt
    with np.errstate(invalid="ignore"):
        bad_node = (l0 + Ls + Lt > g.slack) | (r0 + Rs + Rt >= M)
    bad_node[[g.s, g.t]] = False
    with np.errstate(invalid="ignore"):
        bad_arc = (l0 + Ls[tail] + l + Lt[head] > g.slack) | (r0 + Rs[tail] + r + Rt[head] >= M)
    return bad_arc | bad_node[tail] | bad_node[head]


@dataclass
class _Labels:
    """The labels of a label-setting run: each label's parent and the arc that created it (label 0: the source)."""

    parent: list[int]
    arc: list[int]
    best: int = -1                                   # the last efficient label at the target (-1: none)
    front: list[tuple[float, float, int]] = field(default_factory=list)
    created: int = 1
    permanent: int = 0

    def arcs_of(self, lid: int) -> list[int]:
        """Arcs of the path of label ``lid``, from the source."""
        out = []
        while lid > 0:
            out.append(self.arc[lid])
            lid = self.parent[lid]
        return out[::-1]


def _adjacency(g: _Instance, alive: np.ndarray) -> list[list[tuple]]:
    """Per node, its live out-arcs as ``(head, risk, length, arc)`` in arc order."""
    a = np.flatnonzero(alive)
    order = a[np.argsort(g.tail[a], kind="stable")]
    starts = np.searchsorted(g.tail[order], np.arange(g.n + 1))
    return [list(zip(g.head[order[starts[i]:starts[i + 1]]].tolist(), g.r[order[starts[i]:starts[i + 1]]].tolist(),
                     g.l[order[starts[i]:starts[i + 1]]].tolist(), order[starts[i]:starts[i + 1]].tolist()))
            for i in range(g.n)]


def _label_setting(g: _Instance, red: _Reduction, prune_risk: bool) -> _Labels:
    """Steps 12-16: labels (length, risk) made permanent in order of increasing length."""
    adj = _adjacency(g, red.alive)
    Lt_l, Rt_l = red.Lt.tolist(), red.Rt.tolist()
    t, bound, slack, M = g.t, g.bound, g.slack, red.M
    best_r = [np.inf] * g.n
    lab = _Labels(parent=[-1], arc=[-1])
    heap = [(g.l0, g.r0, g.s, 0)]
    push, pop = heapq.heappush, heapq.heappop
    while heap:
        L, R, i, lid = pop(heap)
        if R >= best_r[i]:
            continue  # dominated by a permanent label of no greater length
        previous = best_r[i]
        best_r[i] = R
        lab.permanent += 1
        if i == t:  # an efficient path to t: strictly less risky than every earlier one
            if L > bound:
                best_r[i] = previous
                continue  # within the pruning slack but over the bound
            if prune_risk:
                M = R
            lab.best = lid
            lab.front.append((L, R, lid))
            continue
        for j, rij, lij, arc in adj[i]:
            L2 = L + lij
            if L2 + Lt_l[j] > slack:
                continue
            R2 = R + rij
            if R2 >= best_r[j] or R2 + Rt_l[j] >= M:
                continue
            lab.parent.append(lid)
            lab.arc.append(arc)
            push(heap, (L2, R2, j, lab.created))
            lab.created += 1
    return lab


def lclr_arrays(n: int, tail: Any, head: Any, risk: Any, length: Any, source: int, target: int,
                length_bound: float, *, node_risk: Any = None, node_length: Any = None,
                preprocess: bool = True, prune_risk: bool = True, front: bool = False) -> LCLRResult:
    """:func:`lclr_path` on index arrays (arcs ``tail[k] -> head[k]``), nodes ``0..n-1``.

    Parameters
    ----------
    n : int
        Number of nodes.
    tail, head : array_like of int (m,)
    risk, length : array_like (m,)
        Arc risks (>= 0, ``inf`` allowed: the arc is unusable) and lengths (>= 0).
    source, target : int
    length_bound : float
    node_risk, node_length : array_like (n,), optional
        Vertex weights, counted for every vertex of the path.
    preprocess : bool
        Run steps 4-11 (off: plain label setting with the length bound only).
    prune_risk : bool
        Use the incumbent bound M (off: keep every efficient label, for the Pareto front).
    front : bool
        Record the efficient labels reaching the target in ``info["front"]``.

    Returns
    -------
    LCLRResult
        Path as node indices.

    Raises
    ------
    InfeasibleError
        No path, or no path within the bound.
    """
    t0 = time.perf_counter()
    g = _instance(n, tail, head, risk, length, source, target, length_bound, node_risk, node_length)
    alive = np.isfinite(g.r) & (g.tail != g.head)
    res = LCLRResult(path=[], risk=np.inf, length=np.inf, nodes=(g.n, g.n), arcs=(int(alive.sum()), int(alive.sum())))
    finish = (lambda arcs, how: _finish(res, g.s, arcs, g.head, g.r, g.l, g.r0, g.l0, how))
    if g.s == g.t:
        if g.l0 > g.bound:
            raise InfeasibleError(f"the source alone has length {g.l0:g} > bound {g.bound:g}")
        res.path, res.risk, res.length, res.solved_by = [g.s], g.r0, g.l0, "least-risk"
        return res
    red = _Reduction(alive, np.zeros(g.n), np.zeros(g.n))
    if preprocess:
        red = _reduce(g, res, alive, prune_risk=prune_risk, front=front, names=(source, target))
        if red.least_risk is not None:
            res.time_preprocess = time.perf_counter() - t0
            return finish(red.least_risk, "least-risk")
        live = np.concatenate([g.tail[red.alive], g.head[red.alive]])
        res.nodes = (g.n, int(np.count_nonzero(np.bincount(live, minlength=g.n))))
        res.arcs = (res.arcs[0], int(red.alive.sum()))
    t1 = time.perf_counter()
    res.time_preprocess = t1 - t0
    lab = _label_setting(g, red, prune_risk)
    res.labels_created, res.labels_permanent = lab.created, lab.permanent
    res.time_labels = time.perf_counter() - t1
    if front:
        res.info["front"] = [(L, R, [g.s] + g.head[lab.arcs_of(k)].tolist()) for L, R, k in lab.front]
    if lab.best >= 0:
        return finish(lab.arcs_of(lab.best), "labels")
    if red.best_arcs is not None:
        return finish(red.best_arcs, "incumbent")
    raise InfeasibleError(f"no path from {source} to {target} of length <= {g.bound:g}")


def _indices(value: Any, name: str, n: int) -> np.ndarray:
    """Node indices in ``[0, n)`` as an int64 array."""
    arr = _finite_array(value, name, low=0.0).reshape(-1)
    if np.any(arr != np.floor(arr)) or np.any(arr >= n):
        k = int(np.flatnonzero((arr != np.floor(arr)) | (arr >= n))[0])
        raise ScenarioError(f"must hold node indices in [0, {n}); got {arr[k]:g} at index {k}", name)
    return arr.astype(np.int64)


def _sum(w: np.ndarray, arcs: list[int], w0: float) -> float:
    """Total of ``w`` along ``arcs`` in path order, starting from ``w0`` (as a label sums it)."""
    tot = w0
    for a in arcs:
        tot += float(w[a])
    return tot


def _finish(res: LCLRResult, s: int, arcs: list[int], head, r, l, r0, l0, how: str) -> LCLRResult:
    res.path = [s] + [int(head[a]) for a in arcs]
    res.risk = _sum(r, arcs, r0)
    res.length = _sum(l, arcs, l0)
    res.solved_by = how
    return res


def _checked_arrays(G: nx.Graph, source: Hashable, target: Hashable, risk: str, length: str) -> tuple:
    """:func:`_graph_arrays` of ``G`` once the end nodes are in it and every weight is usable."""
    for name, v in (("source", source), ("target", target)):
        if v not in G:
            raise ScenarioError(f"node {v!r} is not in the graph", name)
    arrays = _graph_arrays(G, risk, length)
    r, l, nr, nl = arrays[4:]
    _check_weights(r, l, "arc", risk, length)
    _check_weights(nr, nl, "vertex", risk, length)
    return arrays


def lclr_solve(G: nx.Graph, source: Hashable, target: Hashable, length_bound: float, *, risk: str = "risk",
               length: str = "length", preprocess: bool = True) -> LCLRResult:
    """:func:`lclr_path` with the solver's statistics (label counts, sizes, times)."""
    nodes, index, tail, head, r, l, nr, nl = _checked_arrays(G, source, target, risk, length)
    if np.any(~np.isfinite(nr)):
        raise ScenarioError("vertex risks must be finite", risk)
    length_bound = _length_bound(length_bound)
    res = lclr_arrays(len(nodes), tail, head, r, l, index[source], index[target], length_bound,
                      node_risk=nr, node_length=nl, preprocess=preprocess)
    res.path = [nodes[i] for i in res.path]
    return res


def lclr_path(G: nx.Graph, source: Hashable, target: Hashable, length_bound: float, *, risk: str = "risk",
              length: str = "length") -> tuple[list, float, float]:
    """Least-risk path from ``source`` to ``target`` of length at most ``length_bound`` (6.5).

    Parameters
    ----------
    G : networkx.Graph, DiGraph, MultiGraph or MultiDiGraph
        Arc (edge) attributes ``risk`` >= 0 (``inf``: unusable) and ``length`` >= 0
        (finite), both required on every edge; optional vertex attributes of the same
        names (default 0), counted for every vertex on the path.
    source, target : node
    length_bound : float
        :math:`l_{ub}` >= 0, in the unit of ``length``; ``inf`` for no bound.
    risk, length : str
        Attribute names.

    Returns
    -------
    (path, risk, length)
        An optimal path (list of nodes) and its totals.

    Raises
    ------
    InfeasibleError
        No path from source to target, or none within the bound.
    ScenarioError
        Unknown nodes, an edge without the ``risk`` or ``length`` attribute (named),
        weights that are not numbers, negative or ``nan`` weights, an infinite length,
        a negative or ``nan`` bound.
    """
    res = lclr_solve(G, source, target, length_bound, risk=risk, length=length)
    return res.path, res.risk, res.length


def pareto_front(G: nx.Graph, source: Hashable, target: Hashable, *, risk: str = "risk", length: str = "length",
                 length_bound: float = np.inf) -> list[tuple[float, float, list]]:
    """All efficient (length, risk) trade-offs from ``source`` to ``target`` (one label run).

    The permanent labels at the target, without the incumbent bound, are exactly the
    Pareto-efficient paths: sweeping the bound of :func:`lclr_path` over
    ``[shortest length, length of the least-risk path]`` visits the same points.

    Returns
    -------
    list of (length, risk, path)
        In increasing length and strictly decreasing risk.
    """
    length_bound = _length_bound(length_bound)
    nodes, index, tail, head, r, l, nr, nl = _checked_arrays(G, source, target, risk, length)
    s, t = index[source], index[target]
    if not np.isfinite(length_bound):
        # the least-risk path's length bounds every efficient label
        tr = _Trees(len(nodes), tail, head, r + nr[head], l + nl[head], np.isfinite(r), s, t)
        if not np.isfinite(tr.Rs[t]):
            raise InfeasibleError(f"no path from {source!r} to {target!r}")
        length_bound = float(nl[s] + tr.LRs[t]) * (1 + 1e-12) + 1e-300
    res = lclr_arrays(len(nodes), tail, head, r, l, s, t, length_bound, node_risk=nr, node_length=nl,
                      preprocess=True, prune_risk=False, front=True)
    pts = res.info.get("front") or []
    return [(L, R, [nodes[i] for i in p]) for L, R, p in pts]


def brute_force_lclr(G: nx.Graph, source: Hashable, target: Hashable, length_bound: float, *, risk: str = "risk",
                     length: str = "length") -> tuple[list, float, float]:
    """Reference solution by enumerating every simple path (exponential: small graphs only).

    The weights are checked as in :func:`lclr_path`.
    """
    length_bound = _length_bound(length_bound)
    _, _, _, _, r, l, nr, nl = _checked_arrays(G, source, target, risk, length)
    best: tuple[list, float, float] | None = None
    multi = G.is_multigraph()
    for p in nx.all_simple_edge_paths(G, source, target) if multi else nx.all_simple_paths(G, source, target):
        if multi:
            arcs = [G.edges[e] for e in p]
            nodes = [source] + [e[1] for e in p]
        else:
            arcs = [G.edges[u, v] for u, v in zip(p[:-1], p[1:])]
            nodes = p
        R = sum(float(G.nodes[v].get(risk, 0.0)) for v in nodes) + sum(float(d.get(risk, 0.0)) for d in arcs)
        L = sum(float(G.nodes[v].get(length, 0.0)) for v in nodes) + sum(float(d.get(length, 0.0)) for d in arcs)
        if L <= length_bound and (best is None or R < best[1]):
            best = (list(nodes), R, L)
    if best is None:
        raise InfeasibleError(f"no path from {source!r} to {target!r} of length <= {length_bound:g}")
    return best
