r"""Edge costs of the graph planners (thesis 6.3.1, eqs. 6.3.1-6.3.3).

Three threat costs, all vectorised over every edge at once:

``"exact"``
    the exact radar exposure :math:`\sum_k s_k\int ds/d_k^4` of the straight edge
    (Theorem 1, :func:`uavtraj.exposure.segment_exposure`);
``"three-point"``
    the three-point rule of eq. 6.3.1, as printed (no factor 1/3, so about three times
    the exact value on long edges far from radars);
``"risk"``
    the integral :math:`\int p^I\,ds` [km] of the chapter-5 overall risk (eq. 5.2.7)
    along the edge, by the midpoint rule with steps of at most ``step`` km — the
    "exact risk function" that section 6.6 says M1 and M2 use.

With a flight ``height`` the edges are lifted to that altitude and the distances to the
radars are slant ranges (Appendix A's ``height`` of ``CostCalculation``).  The total
cost is eq. 6.3.3, :math:`J_i = k\,J_{t,i} + (1-k)\,L_i`, with an optional ``scale``
that expresses the threat cost in kilometres (``"auto"``: the median exposure per km of
the graph's edges counts as 1, so that ``k = 1/2`` weighs a typical edge's threat and
length equally; the thesis prints no normalisation, and with radar strengths of order
one the raw exposure of a 10 km edge is ~1e-4, so ``k`` would have to be within 1e-4
of 1 to matter).
"""

from __future__ import annotations

from typing import Any

import networkx as nx
import numpy as np

from ..errors import ScenarioError
from ..exposure import segment_exposure, three_point_edge_cost, weighted_edge_cost
from ..scenario import NUMBER_LIMIT, _finite_array, _finite_number
from .voronoi import node_xy

__all__ = ["RULES", "segment_threat_cost", "edge_segments", "assign_costs", "risk_integral"]

RULES = ("exact", "three-point", "risk")

#: Largest number of midpoint-rule points :func:`risk_integral` evaluates in one call.
MAX_RISK_POINTS = 10_000_000


def risk_integral(A: Any, B: Any, threats: Any, *, model: Any = None, step: float = 0.5, t: float = 0.0,
                  altitude: float | None = None) -> np.ndarray:
    r"""Integral of the overall risk (eq. 5.2.7) along straight segments, :math:`\int_a^b p^I ds` [km].

    Parameters
    ----------
    A, B : array_like (N, 2|3)
        Segment ends [km] (2D ends need ``altitude``).
    threats : Scenario, sequence of Threat or ThreatArrays
    model : RiskModel, optional
    step : float
        Largest sub-interval of the midpoint rule [km], >= 1e-12; at most
        :data:`MAX_RISK_POINTS` points in all.
    t : float
        Time [s] at which time-varying threats are evaluated.

    Returns
    -------
    ndarray (N,)
    """
    from ..risk import DEFAULT_MODEL, overall_risk

    step = _finite_number(step, "step", low=1.0 / NUMBER_LIMIT, unit=" [km]")
    t = _finite_number(t, "t", unit=" [s]")
    A = np.atleast_2d(_finite_array(A, "A", dims=(2, 3), unit=" [km]"))
    B = np.atleast_2d(_finite_array(B, "B", dims=(2, 3), unit=" [km]"))
    if A.shape != B.shape or A.ndim != 2:
        raise ScenarioError(f"segment ends must both have shape (N, 2|3), got {A.shape} and {B.shape}", "B")
    if A.shape[1] == 2:
        if altitude is None:
            raise ScenarioError("2D segments need an altitude [km]", "altitude")
        alt = _finite_number(altitude, "altitude", unit=" [km]")
        A = np.column_stack([A, np.full(len(A), alt)])
        B = np.column_stack([B, np.full(len(B), alt)])
    L = np.linalg.norm(B - A, axis=1)
    total = float(np.sum(np.maximum(1.0, np.ceil(L / step))))
    if total > MAX_RISK_POINTS:
        raise ScenarioError(f"the segments ({float(L.sum()):.6g} km) need {total:.3g} quadrature points at this "
                            f"step; the limit is {MAX_RISK_POINTS:.0e}: use a larger step", "step")
    n = np.maximum(1, np.ceil(L / step).astype(int))
    seg = np.repeat(np.arange(len(A)), n)
    start = np.concatenate([[0], np.cumsum(n)[:-1]])
    frac = (np.arange(n.sum()) - np.repeat(start, n) + 0.5) / np.repeat(n, n)
    pts = A[seg] + frac[:, None] * (B - A)[seg]
    p = overall_risk(pts, threats, t=t, model=model or DEFAULT_MODEL)
    return np.bincount(seg, weights=p, minlength=len(A)) * L / n


def segment_threat_cost(A: Any, B: Any, threats: Any, strengths: Any = None, *, rule: str = "exact",
                        speed: float = 1.0, model: Any = None, step: float = 0.5) -> np.ndarray:
    """Threat cost of straight segments ``A[i] -> B[i]`` by one of :data:`RULES`.

    Parameters
    ----------
    A, B : array_like (N, 2|3)
        Segment ends [km]; 3D ends give slant ranges to the (3D) radar positions.
    threats : Scenario, Threats or array (M, 2|3)
        Radars [km]; the ``"risk"`` rule needs Threat objects or a Scenario.
    strengths : array_like (M,), optional
        Radar strengths (``"exact"``, ``"three-point"``).
    rule : {"exact", "three-point", "risk"}
    speed : float
        Speed of the exact exposure [km per time unit].
    model : RiskModel, optional
        Risk model of the ``"risk"`` rule.
    step : float
        Quadrature step of the ``"risk"`` rule [km].

    Returns
    -------
    ndarray (N,)

    Raises
    ------
    ScenarioError
        An unknown rule, or bad numbers (every argument is checked, used by the rule or not).
    """
    if rule not in RULES:
        raise ScenarioError(f"unknown rule {rule!r}; use one of {RULES}", "rule")
    A = np.atleast_2d(_finite_array(A, "A", dims=(2, 3), unit=" [km]"))
    B = np.atleast_2d(_finite_array(B, "B", dims=(2, 3), unit=" [km]"))
    speed = _finite_number(speed, "speed", low=1.0 / NUMBER_LIMIT, unit=" [km per time unit]")
    step = _finite_number(step, "step", low=1.0 / NUMBER_LIMIT, unit=" [km]")
    if rule == "exact":
        return segment_exposure(A, B, threats, strengths, speed)
    if rule == "three-point":
        from ..exposure import threat_positions

        pos, s = threat_positions(threats, strengths)
        if A.shape[1] == 2:
            pos = pos[:, :2]
        return three_point_edge_cost(A, B, pos, s)
    return risk_integral(A, B, threats, model=model, step=step)


def edge_segments(G: nx.Graph, height: float | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(edges (E, 2) int, A, B)``: the edge list of ``G`` and its end points [km].

    With ``height`` the ends are ``(x, y, height)``.
    """
    xy = node_xy(G)
    E = np.array(list(G.edges()), dtype=int).reshape(-1, 2)
    A, B = xy[E[:, 0]], xy[E[:, 1]]
    if height is not None:
        h = _finite_number(height, "height", unit=" [km]")
        A = np.column_stack([A, np.full(len(A), h)])
        B = np.column_stack([B, np.full(len(B), h)])
    return E, A, B


def assign_costs(G: nx.Graph, threats: Any, strengths: Any = None, *, rule: str = "exact", k: float = 1.0,
                 height: float | None = None, scale: float | str | None = None, speed: float = 1.0,
                 model: Any = None, step: float = 0.5) -> dict[str, np.ndarray]:
    r"""Set ``length``, ``risk`` (threat cost) and ``cost`` (eq. 6.3.3) on every edge of ``G``.

    .. math:: J_i = k\,\sigma\,J_{t,i} + (1-k)\,L_i

    Parameters
    ----------
    G : networkx.Graph
        Nodes ``0..n-1`` with ``pos``.
    threats, strengths, rule, speed, model, step
        See :func:`segment_threat_cost`.
    k : float
        Weight of the threat cost, in [0, 1] (eq. 6.3.3).
    height : float, optional
        Flight altitude [km]; ``None`` keeps the edges in the plane of the radars.
    scale : float, "auto" or None
        :math:`\sigma` [km per threat-cost unit], finite and >= 0 (no magnitude limit: the
        automatic scale of a faint radar can be large); ``None`` is 1 (as printed).

    Returns
    -------
    dict
        ``edges`` (E, 2), ``length``, ``risk``, ``cost`` (E,) in the order of ``G.edges()``;
        ``scale``: the :math:`\sigma` used.
    """
    if rule not in RULES:
        raise ScenarioError(f"unknown rule {rule!r}; use one of {RULES}", "rule")
    if rule == "risk" and height is None:
        raise ScenarioError("the 'risk' rule needs a flight height [km]", "height")
    k = _finite_number(k, "k", low=0.0)
    if k > 1.0:
        raise ScenarioError(f"must lie in [0, 1], got {k}", "k")
    E, A, B = edge_segments(G, height)
    L = np.linalg.norm(B - A, axis=1)
    J = segment_threat_cost(A, B, threats, strengths, rule=rule, speed=speed, model=model, step=step)
    if scale is None:
        sigma = 1.0
    elif scale == "auto":
        rate = J[(L > 0) & np.isfinite(J)] / L[(L > 0) & np.isfinite(J)]
        med = float(np.median(rate)) if rate.size else 0.0
        sigma = 1.0 / med if med > 0 else 1.0
    elif isinstance(scale, str):
        raise ScenarioError(f"must be >= 0, 'auto' or None, got {scale!r}", "scale")
    else:
        sigma = _finite_number(scale, "scale", low=0.0, limit=np.inf)
    C = weighted_edge_cost(sigma * J, L, k) if k > 0 else weighted_edge_cost(np.zeros_like(J), L, k)
    for (u, v), li, ji, ci in zip(E.tolist(), L.tolist(), J.tolist(), C.tolist()):
        d = G.edges[u, v]
        d["length"] = li
        d["risk"] = ji
        d["cost"] = ci
    return {"edges": E, "length": L, "risk": J, "cost": C, "scale": sigma}
