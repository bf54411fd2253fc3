"""M5, the bouncing approach of thesis 6.6 (fig. 6.10).

The area is divided into square cells; the risk of a cell is the average of the
chapter-5 risk (eq. 5.2.7) at several representative points inside it, and a cell whose
risk exceeds the threshold (0.08 in 6.6.1) is *forbidden*.  Two phases alternate:

* **Phase I** (distance minimisation): step to the neighbouring cell closest to the
  target.  When that cell is forbidden the UAV has met a risk boundary: phase II starts,
  with a turning direction fixed at this transition.
* **Phase II** (bouncing along the boundary): ignore the distance to the target and
  follow the surface of the forbidden region, keeping it on the same side (the
  direction set at the most recent I -> II transition).  Return to phase I when
  minimising the distance becomes possible again — read, as in the Bug2 family, as: the
  step towards the target is free and ends nearer to it than the cell where this bounce
  began — and the current cell has not served as such a leave point before (the rule of
  6.6 that stops endless bouncing).

The thesis gives no more detail; the choices made here (8-connected cells of
``cell_size`` km, 3 x 3 representative points, turning direction towards the side whose
first free cell is nearer the target) are stated in the docstrings.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..errors import ScenarioError
from ..risk import DEFAULT_MODEL, RiskModel, overall_risk
from ..scenario import Scenario
from .metrics import Plan

__all__ = ["BouncingConfig", "bouncing_plan", "cell_risk_grid"]

# 8 neighbour offsets, counter-clockwise from +x
_DIRS = np.array([(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)])


@dataclass(frozen=True)
class BouncingConfig:
    """Parameters of M5.

    Attributes
    ----------
    cell_size : float
        Side of a cell [km].
    threshold : float
        Risk above which a cell is forbidden (6.6.1: 0.08; fig. 6.17 uses 0.1).
    samples : int
        Representative points per cell side (``samples**2`` points per cell).
    max_steps : int
        Give up after this many cell moves (status ``"max_steps"``).
    goal_tolerance : float
        Distance to the goal that ends the flight [km].
    """

    cell_size: float = 2.0
    threshold: float = 0.08
    samples: int = 3
    max_steps: int = 5000
    goal_tolerance: float = 2.0

    def __post_init__(self) -> None:
        if not self.cell_size > 0:
            raise ScenarioError(f"must be > 0 [km], got {self.cell_size}", "cell_size")
        if not 0 < self.threshold < 1:
            raise ScenarioError(f"must lie in (0, 1), got {self.threshold}", "threshold")
        if self.samples < 1 or self.max_steps < 1:
            raise ScenarioError("samples and max_steps must be >= 1", "samples")


class _CellRisk:
    """Cell risks of the grid, computed on demand (a UAV senses only its neighbourhood)."""

    def __init__(self, scenario: Scenario, altitude: float, cfg: BouncingConfig, model: RiskModel):
        a = scenario.area
        self.nx = max(1, int(np.ceil(a.width / cfg.cell_size)))
        self.ny = max(1, int(np.ceil(a.height / cfg.cell_size)))
        self.xc = a.xmin + (np.arange(self.nx) + 0.5) * a.width / self.nx
        self.yc = a.ymin + (np.arange(self.ny) + 0.5) * a.height / self.ny
        off = (np.arange(cfg.samples) + 0.5) / cfg.samples - 0.5
        ox, oy = np.meshgrid(off * a.width / self.nx, off * a.height / self.ny, indexing="ij")
        self.offsets = np.stack([ox.ravel(), oy.ravel()], axis=1)  # (samples^2, 2)
        self.values = np.full((self.nx, self.ny), np.nan)
        self.scenario, self.altitude, self.model = scenario, altitude, model

    def ensure(self, cells: list[tuple[int, int]]) -> None:
        """Compute the risk of the given cells (one vectorised call for all that are missing)."""
        todo = [c for c in cells if 0 <= c[0] < self.nx and 0 <= c[1] < self.ny and np.isnan(self.values[c])]
        if not todo:
            return
        idx = np.array(todo)
        centres = np.stack([self.xc[idx[:, 0]], self.yc[idx[:, 1]]], axis=1)
        pts = centres[:, None, :] + self.offsets[None]
        pts = np.concatenate([pts, np.full(pts.shape[:2] + (1,), self.altitude)], axis=-1)
        self.values[idx[:, 0], idx[:, 1]] = overall_risk(pts, self.scenario, model=self.model).mean(axis=1)

    def cell_of(self, p) -> tuple[int, int]:
        """The cell holding the point ``p`` [km] (points outside the area: the nearest cell)."""
        a = self.scenario.area
        i = int(np.clip(np.floor((p[0] - a.xmin) / a.width * self.nx), 0, self.nx - 1))
        j = int(np.clip(np.floor((p[1] - a.ymin) / a.height * self.ny), 0, self.ny - 1))
        return i, j

    def all(self) -> np.ndarray:
        self.ensure([(i, j) for i in range(self.nx) for j in range(self.ny)])
        return self.values


def cell_risk_grid(scenario: Scenario, altitude: float, cfg: BouncingConfig,
                   model: RiskModel = DEFAULT_MODEL) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Average risk of every cell: ``(risk (nx, ny), x centres, y centres)``.

    The risk of a cell is the mean of eq. 5.2.7 at ``samples x samples`` points spread
    evenly inside it (6.6: "the average of the probabilities of several representative
    points within that cell").
    """
    cr = _CellRisk(scenario, altitude, cfg, model)
    return cr.all(), cr.xc, cr.yc


class _Flight:
    """One M5 flight over the cell grid: the phase, the turning side and the memory of the bounces.

    Parameters
    ----------
    cr : _CellRisk
    cfg : BouncingConfig
    start, goal : (int, int)
        Cells of the start and the goal (never blocked: the mission is there).
    """

    def __init__(self, cr: _CellRisk, cfg: BouncingConfig, start: tuple[int, int], goal: tuple[int, int]) -> None:
        self.cr, self.threshold = cr, cfg.threshold
        self.start, self.goal = start, goal
        self.gxy = np.array([cr.xc[goal[0]], cr.yc[goal[1]]])  # distances are measured to the goal cell
        self.cur = start
        self.phase, self.heading, self.side = 1, 0, 1
        self.leave_points: set[tuple[int, int]] = set()
        self.visits: dict[tuple[int, int, int, int], int] = {}
        self.bounces = 0
        self.d_hit = np.inf
        self.status = ""

    def blocked(self, c) -> bool:
        # the start and goal cells are where the mission is: never blocked
        return c != self.start and c != self.goal and self.cr.values[c] > self.threshold

    def dist(self, c) -> float:
        """Distance from the centre of cell ``c`` to the goal cell's [km]."""
        return float(np.hypot(self.cr.xc[c[0]] - self.gxy[0], self.cr.yc[c[1]] - self.gxy[1]))

    def inside(self, c) -> bool:
        return 0 <= c[0] < self.cr.nx and 0 <= c[1] < self.cr.ny

    def free(self, c) -> bool:
        # a UAV inside a risky region may always move to a cell that is no riskier (escape)
        risk = self.cr.values
        return self.inside(c) and (not self.blocked(c)
                                   or (risk[self.cur] > self.threshold and risk[c] <= risk[self.cur]))

    def step(self) -> tuple[int, int] | None:
        """The next cell (the phase updated), or None when the flight ends here (``status`` says why)."""
        cur = self.cur
        nbrs = [(cur[0] + d[0], cur[1] + d[1]) for d in _DIRS]
        self.cr.ensure(nbrs)  # sense the neighbourhood
        # the neighbour that minimises the distance to the target, free or not
        dists = [self.dist(c) if self.inside(c) else np.inf for c in nbrs]
        best = int(np.argmin(dists))
        greedy_ok = self.free(nbrs[best]) and dists[best] < self.dist(cur)
        if self.phase == 2 and greedy_ok and dists[best] < self.d_hit and cur not in self.leave_points:
            self.leave_points.add(cur)
            self.phase = 1
        if self.phase == 2:
            return self._follow(nbrs)
        if greedy_ok:
            self.heading = best
            return nbrs[best]
        return self._bounce(nbrs, dists, best)

    def _bounce(self, nbrs: list, dists: list, best: int) -> tuple[int, int] | None:
        """Phase I -> II at a boundary: turn to the side whose first free cell is nearer the target."""
        self.phase, self.bounces, self.d_hit = 2, self.bounces + 1, self.dist(self.cur)
        cands = {}
        for s in (1, -1):
            hit = self._first_free(nbrs, best, s, range(1, 8))
            if hit is not None:
                k, h = hit
                cands[s] = (dists[h], k, h)
        if not cands:
            self.status = "no_path"
            return None
        self.side = min(cands, key=lambda s: (cands[s][1], cands[s][0]))
        self.heading = cands[self.side][2]
        return nbrs[self.heading]

    def _first_free(self, nbrs: list, heading: int, side: int, turns) -> tuple[int, int] | None:
        """``(k, direction)`` of the first ``k`` of ``turns`` whose neighbour ``heading + side k`` is free."""
        for k in turns:
            h = (heading + side * k) % 8
            if self.free(nbrs[h]):
                return k, h
        return None

    def _follow(self, nbrs: list) -> tuple[int, int] | None:
        """Phase II: the wall lies opposite to the turn; scan from the wall side (hug it), then away."""
        hit = self._first_free(nbrs, self.heading, self.side, range(-2, 6))
        if hit is None:
            self.status = "no_path"
            return None
        self.heading = h = hit[1]
        # the same boundary cell, heading and side again and again: the boundary has no gap
        state = (self.cur[0], self.cur[1], self.heading, self.side)
        self.visits[state] = self.visits.get(state, 0) + 1
        if self.visits[state] > 6:
            self.status = "loop"
            return None
        return nbrs[h]


def bouncing_plan(scenario: Scenario, vehicle: int = 0, cfg: BouncingConfig = BouncingConfig(),
                  model: RiskModel = DEFAULT_MODEL) -> Plan:
    """Fly M5 from the vehicle's start to its goal.

    Returns
    -------
    Plan
        Waypoints at cell centres (with the exact start and goal), per-waypoint compute
        times, status ``"reached"``, ``"max_steps"``, ``"no_path"`` (walled in) or ``"loop"``
        (the same boundary cell and heading met a seventh time in phase II: the boundary has
        no gap), and in ``extra`` the phase of every step and
        the number of I -> II transitions ("bounces").
    """
    v = scenario.vehicles[vehicle]
    t0 = time.perf_counter()
    cr = _CellRisk(scenario, v.start[2], cfg, model)
    fl = _Flight(cr, cfg, cr.cell_of(v.start), cr.cell_of(v.goal))
    cr.ensure([fl.start, fl.goal])
    setup = time.perf_counter() - t0

    path = [fl.start]
    phases = [1]
    compute = []
    status = "max_steps"
    for _ in range(cfg.max_steps):  # noqa: B007
        ts = time.perf_counter()
        if fl.cur == fl.goal:
            status = "reached"
            break
        nxt = fl.step()
        if nxt is None:
            status = fl.status
            break
        fl.cur = nxt
        path.append(nxt)
        phases.append(fl.phase)
        compute.append(time.perf_counter() - ts)
    pts = np.array([[cr.xc[i], cr.yc[j], v.start[2]] for i, j in path])
    pts[0] = v.start
    if status == "reached":
        pts = np.vstack([pts, np.asarray(v.goal)[None]])
        compute.append(0.0)
    if compute:
        compute[0] += setup  # the risk grid is part of the first waypoint's computation
    return Plan(waypoints=pts, times=None, compute_times=np.array(compute), status=status,
                extra={"bounces": fl.bounces, "phases": phases, "cells": [cr.nx, cr.ny], "threshold": cfg.threshold})
