"""SymPy derivations of the thesis' equations, each returning a verdict.

``python -m derivations --json`` prints every verdict as JSON; ``python -m derivations``
prints a table.  See :mod:`derivations._core` for the record format.
"""

from ._book import derivations_markdown, errata_counts, errata_markdown, summary_markdown
from ._core import STATUSES, Verdict, all_verdicts, cached_verdicts, topic_modules

__all__ = ["STATUSES", "Verdict", "all_verdicts", "cached_verdicts", "topic_modules", "derivations_markdown",
           "errata_markdown", "errata_counts", "summary_markdown"]
