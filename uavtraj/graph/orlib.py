"""Reader for the OR-Library resource-constrained shortest path files (Beasley & Christofides 1989).

Format (whitespace separated): ``n m K``; ``K`` lower limits; ``K`` upper limits; ``n``
lines of vertex resources (``K`` each); ``m`` lines ``from to cost resource...``.  In
uavtraj terms cost = risk and resource = length; the path runs from vertex 1 to vertex n.
"""

from __future__ import annotations

from pathlib import Path

import networkx as nx

from ..errors import ScenarioError

__all__ = ["read_rcsp"]


def read_rcsp(path: str | Path) -> tuple[nx.DiGraph, int, int, float]:
    """Read a single-resource RCSP file.

    Returns
    -------
    (G, source, target, upper)
        Directed graph with arc attributes ``risk`` (cost) and ``length`` (resource)
        and vertex attribute ``length``; source 1, target n; the upper resource limit.

    Raises
    ------
    ScenarioError
        Unreadable or non-text file, more than one resource, a non-zero lower limit or a
        truncated file.
    """
    path = Path(path)
    try:
        tok = path.read_text(encoding="ascii").split()
    except OSError as e:
        raise ScenarioError(f"cannot read: {e.strerror or e}", str(path)) from None
    except UnicodeDecodeError as e:
        raise ScenarioError(f"not a text file of numbers (byte {e.start} is not ASCII)", str(path)) from None
    try:
        it = iter(tok)
        n, m, k = int(next(it)), int(next(it)), int(next(it))
        if k != 1:
            raise ScenarioError(f"only single-resource problems are supported, got K = {k}", str(path))
        lower, upper = float(next(it)), float(next(it))
        if lower != 0:
            raise ScenarioError(f"lower resource limits are not supported, got {lower}", str(path))
        G = nx.DiGraph()
        for v in range(1, n + 1):
            G.add_node(v, length=float(next(it)))
        for _ in range(m):
            u, v, c, r = int(next(it)), int(next(it)), float(next(it)), float(next(it))
            G.add_edge(u, v, risk=c, length=r)
    except (StopIteration, ValueError):
        raise ScenarioError("truncated or malformed RCSP file", str(path)) from None
    return G, 1, n, upper
