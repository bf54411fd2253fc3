"""Reproduction registry: thesis tables and figures as computed targets.

>>> from uavtraj import reproduce
>>> "fig-5.1" in [t.id for t in reproduce.targets()]
True
>>> reproduce.run("fig-5.1", "quick", cache=False).status
'reproduced'
"""

from ._registry import (
    PROFILES,
    STATUSES,
    Result,
    Target,
    cache_dir,
    catalogue_rows,
    current_profile,
    decimals_of,
    figure,
    get,
    is_timing,
    register,
    run,
    same_to_printed,
    show,
    status_rows,
    table,
    targets,
)

__all__ = [
    "PROFILES",
    "STATUSES",
    "Result",
    "Target",
    "cache_dir",
    "catalogue_rows",
    "current_profile",
    "decimals_of",
    "figure",
    "get",
    "is_timing",
    "register",
    "run",
    "same_to_printed",
    "show",
    "status_rows",
    "table",
    "targets",
]
