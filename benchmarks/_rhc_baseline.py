"""The receding-horizon step solver before the speed-up: the baseline of ``bench_milp.py``.

Inside :func:`baseline`, :mod:`uavtraj.milp.disjunctive` searches as it did before:
:meth:`Propagator.possible` recomputes every answer from :meth:`row_range` (both interval
ends), :meth:`Disjunction.violation` recomputes the soft term at every call and is called
family by family (no flat array of all groups); and every
:class:`~uavtraj.milp.problem.TrajectoryProblem` builds its base model anew (no template
kept: point mass, polygons and 1-norm rows assembled, and split by the node LP, at every
step). The search explores the same nodes with the same LPs, so a plan made inside it must
equal the plan made outside it (``bench_milp.py`` checks that).
"""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np

from uavtraj.milp import disjunctive, problem
from uavtraj.milp._propagation import Propagator
from uavtraj.milp.model import Disjunction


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


def _violation(self: Disjunction, x: np.ndarray, m: np.ndarray | None = None) -> np.ndarray:
    """:meth:`Disjunction.violation` computing the best soft values and their term at each call."""
    if m is None and self.m_slot is not None:
        m = self.m_best()
    lin = np.sum(self.vals * x[self.cols], axis=-1)
    return lin + (self._m_term(m) if m is not None else 0.0) - self.rhs


@contextmanager
def baseline():
    """Run the disjunctive search (and so every receding-horizon step) as the baseline does."""
    saved = disjunctive.Propagator, Disjunction.violation, problem._TEMPLATE_SLOTS, disjunctive._FlatGroups.fits
    disjunctive.Propagator, Disjunction.violation, problem._TEMPLATE_SLOTS = BaselinePropagator, _violation, 0
    disjunctive._FlatGroups.fits = staticmethod(lambda fams: False)
    problem._TEMPLATES.clear()
    try:
        yield
    finally:
        (disjunctive.Propagator, Disjunction.violation, problem._TEMPLATE_SLOTS,
         disjunctive._FlatGroups.fits) = saved
