"""The receding-horizon step solver before the node-answer memo: the baseline of ``bench_milp.py``.

Inside :func:`baseline`, :mod:`uavtraj.milp.disjunctive` searches as it did before the
speed-up: :meth:`Propagator.possible` recomputes every answer from :meth:`row_range`
(both interval ends) and a violation goes through :meth:`Disjunction.violation`. The search
explores the same nodes with the same LPs, so a plan made inside it must equal the plan
made outside it (``bench_milp.py`` checks that).
"""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np

from uavtraj.milp import disjunctive
from uavtraj.milp._propagation import Propagator


class BaselinePropagator(Propagator):
    """:class:`Propagator` without the memo, computing ``possible`` from the full row range."""

    def possible(self, plo: np.ndarray, phi: np.ndarray) -> list[np.ndarray]:
        lb, ub = self.lb.copy(), self.ub.copy()
        lb[self.pcols], ub[self.pcols] = plo, phi
        out = []
        for d in self.fams:
            lo, _ = d.row_range(lb, ub)
            lo = lo + (np.minimum(d.m_coef, 0.0) if d.m_slot is not None else 0.0)
            out.append(lo - d.rhs <= 1e-9)
        return out


@contextmanager
def baseline():
    """Run the disjunctive search (and so every receding-horizon step) as the baseline does."""
    saved = disjunctive.Propagator, disjunctive._Search._violation
    disjunctive.Propagator = BaselinePropagator
    disjunctive._Search._violation = lambda self, f, x: self.fams[f].violation(x)
    try:
        yield
    finally:
        disjunctive.Propagator, disjunctive._Search._violation = saved
