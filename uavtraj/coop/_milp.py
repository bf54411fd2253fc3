"""The sparse MILP builder and HiGHS wrapper of :mod:`uavtraj.milp`, as used by the trajectory layer.

:mod:`uavtraj.coop.trajectory` talks to a MILP through ``MilpBuilder.add_vars``,
``MilpBuilder.add_rows``, ``MilpBuilder.build`` and ``solve(model, SolverOptions)``.
It re-exports the library's own classes.
"""

from __future__ import annotations

from ..milp._highs import SolveOutcome, SolverOptions, SparseMilp, solve
from ..milp.model import MilpBuilder

__all__ = ["MilpBuilder", "SparseMilp", "SolverOptions", "SolveOutcome", "solve"]
