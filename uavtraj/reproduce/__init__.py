"""Reproduction registry: thesis tables and figures as computed targets, and the rule that gives each its status.

>>> from uavtraj import reproduce
>>> "fig-5.1" in [t.id for t in reproduce.targets()]
True
>>> reproduce.run("fig-5.1", "quick", cache=False).status   # the thesis prints the picture only
'illustrative'
>>> reproduce.decide(reproduce.Facts("numbers"), reproduce.Evidence("agrees")).status
'reproduced'
"""

from ._cache import cache_dir
from ._catalogue import item_verdict
from ._compare import decimals_of, same_to_printed
from ._display import caption_values, catalogue_rows, show, status_counts, status_report, status_rows, table
from ._facts import FACTS, TARGET_FACTS, facts_of, rule_status
from ._prefetch import Computed, compute_all
from ._registry import PROFILES, Target, current_profile, figure, get, register, run, targets
from ._result import STATUSES, Result, is_timing
from ._rules import NOT_YET, STATUS_RULES, Evidence, Facts, Verdict, decide

__all__ = [
    "Computed",
    "Evidence",
    "FACTS",
    "Facts",
    "NOT_YET",
    "PROFILES",
    "STATUSES",
    "STATUS_RULES",
    "Result",
    "TARGET_FACTS",
    "Target",
    "Verdict",
    "cache_dir",
    "caption_values",
    "catalogue_rows",
    "compute_all",
    "current_profile",
    "decide",
    "decimals_of",
    "facts_of",
    "figure",
    "get",
    "is_timing",
    "item_verdict",
    "register",
    "rule_status",
    "run",
    "same_to_printed",
    "show",
    "status_counts",
    "status_report",
    "status_rows",
    "table",
    "targets",
]
