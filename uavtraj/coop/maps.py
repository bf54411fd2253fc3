r"""Map dynamics (thesis 7.5-7.6): sensors, readings and the Bayesian updates of the maps.

A UAV's sensor reads every cell within its radius and returns :math:`b = 1` (detection)
or :math:`b = 0`; readings are conditionally independent given the cell's state
(7.5.13).  A binary sensor is fixed by its detection probability
:math:`p_d = P(b{=}1\mid A)` and false-alarm probability :math:`p_f = P(b{=}1\mid\bar A)`;
its likelihood ratios are :math:`\alpha = p_d/p_f` (the thesis' accuracy, 7.6.1) and
:math:`\beta = (1-p_d)/(1-p_f)`.  A detection multiplies the odds of the cell by
:math:`\alpha` (eq. 7.5.20), a non-detection by :math:`\beta` — the *corrected* 7.5.21:
the printed :math:`(1-p)/(1+(\alpha-1)p)` is one minus 7.5.20
(``derivations/ch7_bayes.py``); the updates are those of :mod:`uavtraj.coop.bayes`.
An attack multiplies the target probability by
:math:`1-p_D` (eq. 7.6.23).

Three sensors per UAV (7.6): the *search* sensor of the primary detection task (the same
for every class, 7.7: "all UAVs have equal capability to detect a target or a SAM
site"), the *task* sensor used at a target for confirm and loss assessment, whose
quality grows with the class expertise :math:`\xi` (:func:`task_sensor`), and the radar
warning receiver for the threat map.

Examples
--------
>>> s = SensorModel(p_detect=0.8, p_false_alarm=0.2, radius=3.0)
>>> round(s.alpha, 6), round(s.beta, 6)
(4.0, 0.25)
>>> apply_readings([0.5, 0.5], [1, 0], s).round(6).tolist()   # 7.5.20 and the corrected 7.5.21
[0.8, 0.2]
>>> apply_attack(0.9, 0.7).round(6).tolist()                   # 7.6.23
0.27
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ScenarioError
from .bayes import update, update_attack

__all__ = ["SensorModel", "task_sensor", "read", "apply_readings", "apply_attack"]


@dataclass(frozen=True)
class SensorModel:
    """A binary sensor over a disc.

    Parameters
    ----------
    p_detect : float
        :math:`P(b{=}1\\mid A)`, in (0, 1).
    p_false_alarm : float
        :math:`P(b{=}1\\mid\\bar A)`, in (0, p_detect).
    radius : float
        Cells whose centre lies within this distance are read [km].
    """

    p_detect: float
    p_false_alarm: float
    radius: float

    def __post_init__(self) -> None:
        if not 0.0 < self.p_false_alarm < self.p_detect < 1.0:
            raise ScenarioError(f"needs 0 < p_false_alarm < p_detect < 1, got {self.p_false_alarm}, {self.p_detect}",
                                "p_detect")
        if not self.radius > 0:
            raise ScenarioError(f"must be > 0 [km], got {self.radius}", "radius")

    @property
    def alpha(self) -> float:
        r""":math:`\alpha = P(b{=}1\mid A)/P(b{=}1\mid\bar A)` (7.6.1)."""
        return self.p_detect / self.p_false_alarm

    @property
    def beta(self) -> float:
        r""":math:`\beta = P(b{=}0\mid A)/P(b{=}0\mid\bar A)`."""
        return (1.0 - self.p_detect) / (1.0 - self.p_false_alarm)


def task_sensor(expertise: float, radius: float, *, floor: float = 0.5, span: float = 0.45) -> SensorModel:
    r"""Task sensor of a UAV with expertise :math:`\xi` for the task: :math:`p_d = 0.5 + 0.45\xi`,
    :math:`p_f = 0.5 - 0.45\xi` (``floor``, ``span``).

    :math:`\xi = 0` is an uninformative sensor (:math:`\alpha = \beta = 1`), :math:`\xi = 1`
    reads right 95 % of the time.  The thesis gives expertise only as a number in [0, 1]
    that ranks the classes (7.7); this is how it acts on the confirm and assessment
    readings here.
    """
    if not 0.0 < expertise <= 1.0:
        raise ScenarioError(f"expertise must lie in (0, 1], got {expertise}", "expertise")
    return SensorModel(floor + span * expertise, floor - span * expertise, radius)


def read(truth: Any, sensor: SensorModel, rng: np.random.Generator) -> np.ndarray:
    """Binary readings of cells whose true state is ``truth`` (bool array) -> bool array.

    A present object is detected with probability ``p_detect``, an absent one gives a
    false alarm with probability ``p_false_alarm``; one uniform draw per cell.
    """
    truth = np.asarray(truth, dtype=bool)
    u = rng.random(truth.shape)
    return np.where(truth, u < sensor.p_detect, u < sensor.p_false_alarm)


def apply_readings(p: Any, readings: Any, sensor: SensorModel) -> np.ndarray:
    """Posterior probabilities after one reading per cell: :func:`uavtraj.coop.bayes.update`
    (eq. 7.6.22, corrected) with the sensor's :math:`\alpha` and :math:`\beta` -> ndarray in [0, 1]."""
    return update(p, readings, sensor.alpha, beta=sensor.beta)


def apply_attack(p: Any, p_destroy: float) -> np.ndarray:
    r"""Target probability after an attack, :math:`p(1-p_D)` (eq. 7.6.23, :func:`uavtraj.coop.bayes.update_attack`)."""
    return update_attack(p, p_destroy)
