"""Global planning on graphs (thesis chapter 6 and Appendix A).

* :mod:`~uavtraj.graph.voronoi` — the complete (bounded) Voronoi diagram (6.2.3);
* :mod:`~uavtraj.graph.extended` — the extended graph with start and goal (6.2.4);
* :mod:`~uavtraj.graph.costs` — edge costs: exact exposure, three-point rule, risk (6.3.1);
* :mod:`~uavtraj.graph.search` — Dijkstra and the backward DP of 6.3.2 (with its erratum);
* :mod:`~uavtraj.graph.refine` — local refinement (6.4.1) and 3D paths (``PathGen3D``);
* :mod:`~uavtraj.graph.lclr` — exact length-constrained least-risk paths (6.5);
* :mod:`~uavtraj.graph.visibility` — the visibility graph of threat polygons (M2, 6.6);
* :mod:`~uavtraj.graph.planners` — :func:`voronoi_plan` (M1) and :func:`visibility_plan` (M2);
* :mod:`~uavtraj.graph.orlib` — reader of the OR-Library RCSP test problems.
"""

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:  # imported on first use (see uavtraj._lazy)
    from .costs import RULES, assign_costs, edge_segments, risk_integral, segment_threat_cost
    from .extended import containing_cell, extended_graph
    from .lclr import LCLRResult, brute_force_lclr, lclr_arrays, lclr_path, lclr_solve, pareto_front
    from .orlib import read_rcsp
    from .planners import GraphPlan, fictitious_sites, visibility_plan, voronoi_plan
    from .refine import Path3DResult, RefineResult, path_3d, polyline_cost, refine_path
    from .search import backward_dp, dijkstra_path, dp_path, printed_dp, printed_dp_counterexample
    from .visibility import threat_polygons, visibility_graph
    from .voronoi import bounded_voronoi, cell_area, node_xy, unbounded_voronoi, voronoi_residuals

__all__ = [
    "GraphPlan",
    "LCLRResult",
    "Path3DResult",
    "RULES",
    "RefineResult",
    "assign_costs",
    "backward_dp",
    "bounded_voronoi",
    "brute_force_lclr",
    "cell_area",
    "containing_cell",
    "dijkstra_path",
    "dp_path",
    "edge_segments",
    "extended_graph",
    "fictitious_sites",
    "lclr_arrays",
    "lclr_path",
    "lclr_solve",
    "node_xy",
    "pareto_front",
    "path_3d",
    "polyline_cost",
    "printed_dp",
    "printed_dp_counterexample",
    "read_rcsp",
    "refine_path",
    "risk_integral",
    "segment_threat_cost",
    "threat_polygons",
    "unbounded_voronoi",
    "visibility_graph",
    "visibility_plan",
    "voronoi_plan",
    "voronoi_residuals",
]

__getattr__, __dir__ = lazy_exports(__name__, __file__)
