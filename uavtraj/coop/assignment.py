r"""Target assignment (thesis 7.7-7.8): the objectives 7.7.24-7.7.29 and the sequential semi-greedy rule.

For UAV :math:`i` and the task at target :math:`j` (with :math:`m_j` UAVs already committed):

.. math::
    J_1 &= \operatorname{softStep}(m_j, 2, s_{J_1})                 && \text{(7.7.24, team size)}\\
    J_2 &= \operatorname{softStep}(m_j, 1, s_{J_2})                 && \text{(7.7.25, corrected)}\\
    J_3 &= (1-p_j)\,e^{-\xi_{ij}^X}                                  && \text{(7.7.26, effectiveness)}\\
    J_4 &= d_{ij}                                                    && \text{(7.7.27, normalised path length)}\\
    J_5 &= P_{hit}                                                   && \text{(7.7.28, threat exposure)}\\
    J   &= (1-J_1)\,J_2\,J_3\,J_4\,J_5                               && \text{(7.7.29)}

and the target of smallest :math:`J` is preferred.

Two corrections, both said plainly:

* **7.7.25.** The printed :math:`J_2 = 1-\operatorname{softStep}(m_j, 1, s_{J_2})` *falls*
  with :math:`m_j`; under the minimisation of 7.7.29 it makes covered targets cheaper and
  piles the team onto one target, the opposite of "each target should be visited by at
  least one UAV".  ``derivations/ch7_assignment.py`` proves it; we use
  :math:`\operatorname{softStep}(m_j, 1, s_{J_2})` (``printed_J2=True`` restores the print).
* **A product of factors in [0, 1]** lets one vanishing factor decide alone: a path
  that keeps clear of every threat has :math:`P_{hit}\approx 0`, a certain target has
  :math:`1-p_j = 0`, and either makes :math:`J \approx 0` whatever the distance or the
  expertise.  Each factor is floored at ``floor`` (default 0.01); ``floor=0`` is the
  printed product.

The assignment (7.8) is sequential and semi-greedy: every unassigned UAV names its
preferred task; the UAV with the smallest :math:`J` overall wins its choice — unless
other UAVs prefer the same task, in which case the nearest of them gets it ("the
conflict is resolved in favour of the UAV with the smaller distance"); :math:`m_j` is
updated and the others choose again, until every UAV with an eligible task has one.

Examples
--------
>>> round(float(j1(0)), 4), round(float(j2(0)), 4), round(float(j2(0, printed=True)), 4)
(0.1464, 0.2764, 0.7236)
>>> g = np.array([[0.10, 0.12], [0.11, 0.30]])   # J3 J4 J5 of two UAVs for two targets
>>> d = np.array([[50.0, 80.0], [40.0, 90.0]])   # path lengths [km]
>>> a = sequential_assignment(g, d, np.ones((2, 2), bool), np.array([0, 1]), np.zeros(2, int))
>>> a.task.tolist()                               # both prefer target 0; UAV 1 is nearer
[1, 0]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ScenarioError
from ..risk import soft_step

__all__ = [
    "UAVClass",
    "DEFAULT_CLASSES",
    "check_expertise",
    "j1",
    "j2",
    "j3",
    "j4",
    "combined_cost",
    "team_factor",
    "Assignment",
    "sequential_assignment",
]

#: Task index of each expertise component: T1 detection, T2 confirm, T3 attack, T4 loss assessment.
TASKS = ("detection", "confirm", "attack", "loss assessment")


@dataclass(frozen=True)
class UAVClass:
    r"""A class of UAVs (7.7).

    Parameters
    ----------
    name : str
        ``"recognition"`` (TR) or ``"attack"`` (A).
    expertise : tuple of 4 floats
        :math:`[\xi_1^X, \xi_2^X, \xi_3^X, \xi_4^X]` for detection, confirm, attack and loss
        assessment, each in (0, 1].
    munitions : int
        Weapons carried.
    p_destroy : float, optional
        :math:`p_D` of its attacks (7.6.23); default the attack expertise :math:`\xi_3^X`.
    """

    name: str
    expertise: tuple[float, float, float, float]
    munitions: int = 0
    p_destroy: float | None = None

    def __post_init__(self) -> None:
        xi = tuple(float(v) for v in self.expertise)
        if len(xi) != 4:
            raise ScenarioError(f"needs 4 values (detection, confirm, attack, assessment), got {len(xi)}",
                                f"classes.{self.name}.expertise")
        if not all(0.0 < v <= 1.0 for v in xi):
            raise ScenarioError(f"values must lie in (0, 1], got {xi}", f"classes.{self.name}.expertise")
        object.__setattr__(self, "expertise", xi)
        if int(self.munitions) < 0:
            raise ScenarioError(f"must be >= 0, got {self.munitions}", f"classes.{self.name}.munitions")
        if self.p_destroy is not None and not 0.0 <= self.p_destroy <= 1.0:
            raise ScenarioError(f"must lie in [0, 1], got {self.p_destroy}", f"classes.{self.name}.p_destroy")

    @property
    def kill_probability(self) -> float:
        """:math:`p_D` [-]."""
        return float(self.expertise[2] if self.p_destroy is None else self.p_destroy)

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"expertise": list(self.expertise), "munitions": int(self.munitions)}
        if self.p_destroy is not None:
            d["p_destroy"] = self.p_destroy
        return d


#: The two classes of 7.7 with expertise obeying its inequalities (TR: recognition, A: attack).
DEFAULT_CLASSES = {
    "recognition": UAVClass("recognition", (0.6, 0.9, 0.35, 0.9), munitions=1),
    "attack": UAVClass("attack", (0.6, 0.4, 0.9, 0.5), munitions=3),
}


def check_expertise(tr: UAVClass, a: UAVClass) -> None:
    r"""Raise unless :math:`\xi_1^{TR} = \xi_1^A`, :math:`\xi_2^{TR} > \xi_2^A`,
    :math:`\xi_3^{TR} < \xi_3^A`, :math:`\xi_4^{TR} > \xi_4^A` (7.7).

    >>> check_expertise(DEFAULT_CLASSES["recognition"], DEFAULT_CLASSES["attack"])
    """
    x, y = tr.expertise, a.expertise
    checks = [(np.isclose(x[0], y[0]), "xi_1^TR = xi_1^A (equal detection)"),
              (x[1] > y[1], "xi_2^TR > xi_2^A (confirm)"),
              (x[2] < y[2], "xi_3^TR < xi_3^A (attack)"),
              (x[3] > y[3], "xi_4^TR > xi_4^A (loss assessment)")]
    for ok, what in checks:
        if not ok:
            raise ScenarioError(f"expertise vectors break 7.7: needs {what}; got TR {x}, A {y}", "classes")


def j1(m: Any, s: float = 2.0) -> np.ndarray:
    r""":math:`J_1(m_j) = \frac12\big(1 + \frac{m_j-2}{\sqrt{s^2+(m_j-2)^2}}\big)` (eq. 7.7.24)."""
    return soft_step(np.asarray(m, dtype=float), 2.0, s)


def j2(m: Any, s: float = 2.0, *, printed: bool = False) -> np.ndarray:
    r""":math:`J_2(m_j) = \operatorname{softStep}(m_j, 1, s)` (7.7.25 corrected); ``printed=True``:
    :math:`1-\operatorname{softStep}(m_j, 1, s)` as printed."""
    v = soft_step(np.asarray(m, dtype=float), 1.0, s)
    return 1.0 - v if printed else v


def j3(p: Any, xi: Any) -> np.ndarray:
    r""":math:`J_3 = (1-p_j)\,e^{-\xi_{ij}^X}` (eq. 7.7.26)."""
    return (1.0 - np.asarray(p, dtype=float)) * np.exp(-np.asarray(xi, dtype=float))


def j4(length: Any, scale: float) -> np.ndarray:
    r""":math:`J_4 = d_{ij}`: path length over ``scale`` (the area's diagonal), clipped to [0, 1] (7.7.27)."""
    if not scale > 0:
        raise ScenarioError(f"must be > 0 [km], got {scale}", "scale")
    return np.clip(np.asarray(length, dtype=float) / scale, 0.0, 1.0)


def team_factor(m: Any, *, s_J1: float = 2.0, s_J2: float = 2.0, printed_J2: bool = False,
                floor: float = 0.01) -> np.ndarray:
    r"""The team part :math:`(1-J_1)\,J_2` of 7.7.29 (each factor floored)."""
    return np.maximum(1.0 - j1(m, s_J1), floor) * np.maximum(j2(m, s_J2, printed=printed_J2), floor)


def combined_cost(J3: Any, J4: Any, J5: Any, m: Any, *, floor: float = 0.01, **kw: Any) -> np.ndarray:
    r""":math:`J = (1-J_1)\,J_2\,J_3\,J_4\,J_5` (eq. 7.7.29), every factor floored at ``floor``."""
    f = lambda v: np.maximum(np.asarray(v, dtype=float), floor)  # noqa: E731
    return team_factor(m, floor=floor, **kw) * f(J3) * f(J4) * f(J5)


@dataclass
class Assignment:
    """Result of :func:`sequential_assignment`.

    Attributes
    ----------
    task : ndarray of int (N,)
        Task chosen for each UAV (-1: none eligible).
    cost : ndarray (N,)
        Its :math:`J` when chosen (nan for -1).
    order : list of int
        UAVs in the order they were assigned.
    conflicts : int
        Times the UAV with the best ``J`` lost its choice to a nearer one.
    m : ndarray of int
        :math:`m_j` per target after the assignment.
    """

    task: np.ndarray
    cost: np.ndarray
    order: list = field(default_factory=list)
    conflicts: int = 0
    m: np.ndarray | None = None


def sequential_assignment(g: Any, distance: Any, eligible: Any, task_target: Any, m0: Any, *,
                          floor: float = 0.01, **kw: Any) -> Assignment:
    r"""Sequential semi-greedy assignment with conflicts resolved by distance (7.8).

    Parameters
    ----------
    g : array_like (N, K)
        :math:`J_3 J_4 J_5` of UAV ``i`` for task ``k`` (floored inside).
    distance : array_like (N, K)
        Path length of UAV ``i`` to task ``k`` [km] (the tie-break of 7.8).
    eligible : array_like of bool (N, K)
        Whether UAV ``i`` can perform task ``k`` (e.g. an attack needs munitions).
    task_target : array_like of int (K,)
        Target location of each task (several tasks may share one).
    m0 : array_like of int
        :math:`m_j` per target before this assignment (UAVs already committed).
    floor : float
        Floor of every factor of 7.7.29.
    **kw
        ``s_J1``, ``s_J2``, ``printed_J2`` for :func:`team_factor`.

    Returns
    -------
    Assignment
    """
    g = np.maximum(np.atleast_2d(np.asarray(g, dtype=float)), floor)
    dist = np.atleast_2d(np.asarray(distance, dtype=float))
    ok = np.atleast_2d(np.asarray(eligible, dtype=bool)) & np.isfinite(dist) & np.isfinite(g)
    tt = np.asarray(task_target, dtype=np.int64)
    m = np.asarray(m0, dtype=np.int64).copy()
    N, K = g.shape
    if dist.shape != (N, K) or ok.shape != (N, K) or tt.shape != (K,):
        raise ScenarioError(f"shapes disagree: g {g.shape}, distance {dist.shape}, eligible {ok.shape}, "
                            f"task_target {tt.shape}", "assignment")
    task = np.full(N, -1, dtype=np.int64)
    cost = np.full(N, np.nan)
    todo = [i for i in range(N) if ok[i].any()]
    order: list[int] = []
    conflicts = 0
    while todo:
        f = team_factor(m[tt], floor=floor, **kw) if K else np.zeros(0)
        J = np.where(ok, g * f[None, :], np.inf)
        idx = np.array(todo)
        best = np.argmin(J[idx], axis=1)  # ties: lowest task index
        val = J[idx, best]
        lead = int(np.lexsort((idx, dist[idx, best], val))[0])
        k = int(best[lead])
        rivals = idx[best == k]
        winner = int(rivals[np.lexsort((rivals, dist[rivals, k]))[0]])
        if winner != int(idx[lead]):
            conflicts += 1
        task[winner] = k
        cost[winner] = J[winner, k]
        m[tt[k]] += 1
        order.append(winner)
        todo.remove(winner)
    return Assignment(task, cost, order, conflicts, m)
