r"""The cooperative mission, simulated to the end (thesis 7.2-7.8; the thesis only proposed it).

One step of :math:`\Delta t` seconds (7.4, 7.8):

1. **events** — pop-up threats switch on, scheduled UAV losses happen (their tasks
   return to the pool), communication outages start or end;
2. **sensing** — every UAV that can communicate reads the cells under its search sensor
   (target map) and its radar warning receiver (threat map); the IB applies the Bayesian
   updates one UAV after the other (7.5) and the detection transitions of the automaton;
   a cell that becomes *confirm* where no target was expected is a new target location;
   a threat-map cell above :math:`p_{thr}` is a declared threat (identified with its range);
3. **tasks** — a committed UAV within the task radius of its target confirms or assesses
   (task sensor, 7.6.2) or attacks (7.6.23); it returns to *open* when the target's
   status changes or it has done its part and leaves;
4. **target assignment** (7.7-7.8) — open UAVs (all of them when a threat or a target
   appeared, or a UAV was lost) are assigned by the sequential semi-greedy rule; a UAV
   with no eligible task joins a committed one, and when nothing is left to do the team
   returns to base;
5. **path planning** (7.2) — a new Voronoi path when the task changes, a threat is declared
   (pop-up: replanning) or the UAV strays from its path;
6. **trajectory generation** (7.4) — sequential receding-horizon MILPs in the planning
   order, the rescue plan on a missed deadline or a lost link;
7. **motion** — every UAV flies its plan to the next step; separations and exposures are
   measured on the continuous flight (20 sub-steps).

The mission ends when every target location is resolved (ignore, after loss assessment
or a failed confirmation) or can no longer be served, and every UAV has landed or been
lost — or at ``t_max``.

Examples
--------
>>> from uavtraj.coop.mission import default_mission, mission_from_scenario
>>> spec = mission_from_scenario(default_mission("quick"))
>>> res = simulate(spec)                                  # doctest: +SKIP
>>> res.summary["min_separation"] >= res.summary["safety_distance"]   # doctest: +SKIP
True
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ScenarioError
from ..exposure import segment_exposure

from .assignment import j3, j4, sequential_assignment
from .information import (
    ASSESS,
    ATTACK,
    CONFIRM,
    IGNORE,
    SEARCH,
    STATUS_NAMES,
    Grid,
    InformationBase,
    UAVState,
)
from .maps import apply_attack, apply_readings, read, task_sensor
from .mission import MissionSpec
from .paths import PathPlanner
from .tasks import after_attack, after_detection, after_task_reading, initial_status
from .trajectory import (
    Limits,
    initial_plan,
    planning_order,
    sequential_planning,
)

__all__ = ["MissionResult", "simulate", "check_initial_separation"]

_N_SUB = 20
#: Kinds of task a target location can ask for (search: a detection pass at a target that failed its confirmation).
_ASSIGNABLE = (SEARCH, CONFIRM, ATTACK, ASSESS)


@dataclass
class _Runtime:
    """Per-UAV bookkeeping the IB does not need."""

    limits: Limits
    path: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    wp: int = 0
    path_version: int = -1
    did_task: bool = False
    tasks_done: int = 0
    rescues: int = 0
    rescues_comm: int = 0
    exposure: float = 0.0
    distance: float = 0.0
    solve_times: list = field(default_factory=list)
    outcomes: dict = field(default_factory=dict)
    joined: int | None = None
    lost_at: float = float("nan")
    landed_at: float = float("nan")


@dataclass
class MissionResult:
    """Outcome of :func:`simulate`.

    Attributes
    ----------
    uavs : list of dict
        Per UAV: ``uav``, ``class``, ``exposure``, ``tasks_done``, ``rescue_plans``, and
        ``rescue_comm`` (rescues due to a lost link), ``distance`` [km], ``status``,
        ``munitions_left``, ``lost_at`` / ``landed_at`` [s], ``outcomes`` (count of each
        :class:`~uavtraj.coop.trajectory.PlanOutcome` status), ``milp_mean`` / ``milp_max`` [s].
    targets : list of dict
        Per target location: ``name``, ``position``, ``suspected``, ``present`` (truth),
        ``destroyed`` (truth), ``status`` (final, by name), ``neutralised`` (IB),
        ``resolved_at`` [s], ``not_reached`` (reason or None).
    summary : dict
        ``targets_neutralised`` (real targets destroyed), ``targets_total`` (real
        targets), ``mission_time`` [s], ``min_separation`` [km], ``safety_distance`` [km].
    times : ndarray (S+1,)
        Step times [s].
    positions : ndarray (S+1, N, 2)
        Positions at the steps [km] (nan once landed or lost).
    dense_times : ndarray, dense_positions : ndarray (D, N, 2)
        The continuous flight sampled 20 times per step.
    separation : ndarray (S,)
        Smallest distance between two airborne UAVs in each step [km].
    step_time : ndarray (S,)
        Wall-clock time of each step [s].
    milp_time : ndarray (S, N)
        Wall-clock time of each UAV's trajectory solve [s] (nan when none).
    rescue : ndarray of bool (S, N)
        Whether the UAV flew its rescue plan in that step.
    snapshots : list of dict
        ``t``, ``target_map``, ``threat_map``, ``status``, ``threats`` (declared) at chosen times.
    events : list of (float, str)
    maps_in_range : bool
        Every map value stayed in [0, 1] at every step.
    """

    uavs: list
    targets: list
    summary: dict
    times: np.ndarray
    positions: np.ndarray
    dense_times: np.ndarray
    dense_positions: np.ndarray
    separation: np.ndarray
    step_time: np.ndarray
    milp_time: np.ndarray
    rescue: np.ndarray
    snapshots: list
    events: list
    maps_in_range: bool
    grid_shape: tuple = ()
    area: tuple = ()
    threats: list = field(default_factory=list)
    names: list = field(default_factory=list)
    classes: list = field(default_factory=list)
    completed: bool = False

    def rows(self) -> list[dict[str, Any]]:
        """The rows of target ``ch7-mission``: one per UAV (``uav``, ``class``, ``exposure``,
        ``tasks_done``, ``rescue_plans``) and the summary row."""
        out = [{k: u[k] for k in ("uav", "class", "exposure", "tasks_done", "rescue_plans")} for u in self.uavs]
        out.append(dict(self.summary))
        return out

    def to_data(self) -> dict[str, Any]:
        """Arrays and JSON values the figures need (the ``data`` of target ``ch7-mission``)."""
        snaps = self.snapshots
        ny, nx = self.grid_shape
        N = len(self.names)

        def snap_pos(sn: dict) -> np.ndarray:
            out = np.full((N, 2), np.nan)
            for n, p in sn["positions"].items():
                out[self.names.index(n)] = p
            return out

        return {
            "names": list(self.names), "classes": list(self.classes), "area": np.asarray(self.area, dtype=float),
            "times": self.times, "positions": self.positions, "dense_times": self.dense_times,
            "dense_positions": self.dense_positions, "separation": self.separation, "step_time": self.step_time,
            "milp_time": self.milp_time, "rescue": self.rescue.astype(np.int8),
            "snap_t": np.array([sn["t"] for sn in snaps]),
            "snap_target": np.stack([sn["target_map"].reshape(ny, nx) for sn in snaps]),
            "snap_threat": np.stack([sn["threat_map"].reshape(ny, nx) for sn in snaps]),
            "snap_status": np.stack([sn["status"].reshape(ny, nx) for sn in snaps]),
            "snap_pos": np.stack([snap_pos(sn) for sn in snaps]),
            "snap_threats": [sn["threats"] for sn in snaps],
            "threat_xy": np.array([t[0] for t in self.threats], dtype=float).reshape(-1, 2),
            "threat_range": np.array([t[1] for t in self.threats], dtype=float),
            "threat_from": np.array([t[2] for t in self.threats], dtype=float),
            "target_xy": np.array([t["position"] for t in self.targets], dtype=float).reshape(-1, 2),
            "target_names": [t["name"] for t in self.targets],
            "target_status": [t["status"] for t in self.targets],
            "target_present": np.array([t["present"] for t in self.targets], dtype=bool),
            "target_destroyed": np.array([t["destroyed"] for t in self.targets], dtype=bool),
            "target_suspected": np.array([t["suspected"] for t in self.targets], dtype=bool),
            "target_history": [t["history"] for t in self.targets],
            "events": [[float(a), b] for a, b in self.events],
            "safety_distance": float(self.summary["safety_distance"]),
        }


def check_initial_separation(spec: MissionSpec) -> None:
    """Raise :class:`ScenarioError` unless the UAVs start in a safe state (7.4): each outside
    the others' initial loiter squares grown by the type-1 half side, and the squares
    ``d_safe`` apart."""
    cfg = spec.trajectory
    vs = spec.scenario.vehicles
    plans = []
    for v in vs:
        lim = Limits(v.v_min, v.v_max, v.a_max)
        vel = v.speed * np.array([np.cos(v.heading), np.sin(v.heading)])
        plans.append((initial_plan(v.name, v.start[:2], vel, 0.0, lim, cfg), cfg.half_side(lim)))
    for i in range(len(vs)):
        for j in range(i + 1, len(vs)):
            (pi, hi), (pj, hj) = plans[i], plans[j]
            bi, bj = pi.box, pj.box
            gap = max(bi[0] - bj[1], bj[0] - bi[1], bi[2] - bj[3], bj[2] - bi[3])
            need = max(cfg.d_safe, hi, hj)
            if gap < need:
                raise ScenarioError(
                    f"{vs[i].name} and {vs[j].name} start too close: their initial loiter circles need squares "
                    f"{need:g} km apart (gap {gap:.3g} km); move the starts apart", f"vehicles[{j}].start")


def simulate(spec: MissionSpec, *, snapshot_times: Any = None, progress: bool | None = None) -> MissionResult:
    """Simulate a cooperative mission to the end.

    Parameters
    ----------
    spec : MissionSpec
    snapshot_times : sequence of float, optional
        Times [s] at which the maps are kept, as they are reached (default: start, 1/3
        and 2/3 of ``t_max``); the end is always kept.
    progress : bool, optional
        Show a tqdm bar (default: when on a terminal and ``UAVTRAJ_QUIET`` is not ``1``).

    Returns
    -------
    MissionResult
    """
    from .._progress import show_progress

    check_initial_separation(spec)
    sim = _Simulation(spec, snapshot_times)
    return sim.run(progress=show_progress() if progress is None else progress)


class _Simulation:
    def __init__(self, spec: MissionSpec, snapshot_times: Any) -> None:
        self.spec = spec
        sc = spec.scenario
        self.cfg = spec.trajectory
        self.th = spec.thresholds
        ss = np.random.SeedSequence(spec.seed)
        s_read, s_attack = ss.spawn(2)
        self.rng_read = np.random.default_rng(s_read)
        self.rng_attack = np.random.default_rng(s_attack)
        self.grid = Grid(sc.area, spec.cell)
        n = self.grid.n_cells
        # ground truth
        self.tar_cells = self.grid.cell_of(np.array([t.position for t in spec.targets]))
        if len(set(self.tar_cells.tolist())) < len(spec.targets):
            raise ScenarioError("two suspected targets share a grid cell; move them apart or use a smaller cell",
                                "meta.coop.targets")
        self.alive = np.array([t.present for t in spec.targets], dtype=bool)
        self.thr_cells = self.grid.cell_of(np.array([th.position[:2] for th in sc.threats]).reshape(-1, 2))
        # maps
        tmap = np.full(n, spec.prior_target)
        prior = np.array([t.prior if t.prior is not None else self.th.p_s for t in spec.targets])
        tmap[self.tar_cells] = prior
        suspected = np.zeros(n, dtype=bool)
        suspected[self.tar_cells] = True
        status = initial_status(tmap, suspected, self.th)
        hmap = np.full(n, spec.prior_threat)
        ib = InformationBase(self.grid, tmap, hmap, status)
        for k, th in enumerate(sc.threats):
            if th.active_from <= 0.0 and k not in spec.unknown_threats:
                c = int(self.thr_cells[k])
                hmap[c] = spec.prior_known_threat
                ib.threat_positions[c] = np.asarray(th.position[:2], dtype=float)
                ib.threat_ranges[c] = th.range
        ib.declared = frozenset(c for c in ib.threat_positions)
        for i, t in enumerate(spec.targets):
            ib.add_target(self.tar_cells[i], t.position, suspected=True, t=0.0, name=t.name)
        self.target_truth_index = {int(c): i for i, c in enumerate(self.tar_cells)}
        self.ib = ib
        # UAVs
        self.names = [v.name for v in sc.vehicles]
        self.rt: dict[str, _Runtime] = {}
        for v in sc.vehicles:
            cls = spec.classes[v.role]
            vel = v.speed * np.array([np.cos(v.heading), np.sin(v.heading)])
            ib.uavs[v.name] = UAVState(v.name, v.role, np.asarray(v.start[:2], dtype=float), vel,
                                       munitions=int(cls.munitions), base=np.asarray(v.goal[:2], dtype=float))
            lim = Limits(v.v_min, v.v_max, v.a_max)
            self.rt[v.name] = _Runtime(lim)
            ib.plans[v.name] = initial_plan(v.name, v.start[:2], vel, 0.0, lim, self.cfg)
        self.altitude = {v.name: float(v.start[2]) for v in sc.vehicles}
        self.pp = PathPlanner(sc.area, k=spec.path_k, n_fictitious=spec.n_fictitious, seed=spec.seed,
                              altitude=float(np.mean(list(self.altitude.values()))))
        self.diag = float(np.hypot(sc.area.width, sc.area.height))
        self.events: list[tuple[float, str]] = []
        self.maps_ok = True
        self.snap_times = (sorted(float(s) for s in snapshot_times) if snapshot_times is not None else None)
        self.snapshots: list[dict] = []
        self.last_versions = (-1, -1)
        self.need_full = True
        self.need_round = True

    # -- helpers -------------------------------------------------------------------------
    def log(self, t: float, text: str) -> None:
        self.events.append((float(t), text))

    def active(self) -> list[str]:
        return [n for n in self.names if self.ib.uavs[n].active]

    def no_comm(self, t: float) -> set[str]:
        out: set[str] = set()
        for u, a, b in self.spec.comm_skips:
            if a <= t < b:
                out |= set(self.names) if u == "*" else {u}
        return out

    def snapshot(self, t: float) -> None:
        ib = self.ib
        self.snapshots.append({"t": float(t), "target_map": ib.target_map.astype(np.float32).copy(),
                               "threat_map": ib.threat_map.astype(np.float32).copy(), "status": ib.status.copy(),
                               "threats": [(p.tolist(), r) for p, r in ib.known_threats()],
                               "positions": {n: ib.uavs[n].position.tolist() for n in self.active()}})

    def threat_truth(self, t: float) -> np.ndarray:
        truth = np.zeros(self.grid.n_cells, dtype=bool)
        for k, th in enumerate(self.spec.scenario.threats):
            if th.is_active(t):
                truth[self.thr_cells[k]] = True
        return truth

    def target_truth(self) -> np.ndarray:
        truth = np.zeros(self.grid.n_cells, dtype=bool)
        truth[self.tar_cells[self.alive]] = True
        return truth

    # -- 1. events -------------------------------------------------------------------------
    def events_step(self, t: float) -> None:
        for k, th in enumerate(self.spec.scenario.threats):
            if 0.0 < th.active_from <= t < th.active_from + self.cfg.dt:
                self.log(t, f"threat {k + 1} ({th.range:g} km) pops up at {th.position[0]:.0f}, {th.position[1]:.0f}")
        for u, tl in self.spec.losses:
            st = self.ib.uavs[u]
            if st.active and tl <= t:
                if st.task_id is not None:
                    self.log(t, f"{u} lost; its task at {self.ib.targets[st.task_id].name} returns to the pool")
                else:
                    self.log(t, f"{u} lost")
                st.release()
                st.status = "lost"
                self.rt[u].lost_at = t
                self.ib.plans.pop(u, None)
                self.need_full = True

    # -- 2. sensing ------------------------------------------------------------------------
    def sensing(self, t: float, comm: set[str]) -> None:
        ib, spec = self.ib, self.spec
        ttruth, htruth = self.target_truth(), self.threat_truth(t)
        for n in self.active():
            if n not in comm:
                continue
            p = ib.uavs[n].position
            cells = self.grid.cells_within(p, spec.search.radius)
            if cells.size:
                b = read(ttruth[cells], spec.search, self.rng_read)
                ib.target_map[cells] = apply_readings(ib.target_map[cells], b, spec.search)
                new = after_detection(ib.status[cells], ib.target_map[cells], self.th)
                for c in cells[(new == CONFIRM) & (ib.status[cells] != CONFIRM)]:
                    if ib.target_at(int(c)) is None:
                        rec = ib.add_target(int(c), self.grid.centre(int(c)), suspected=False, t=t,
                                            name=f"D{sum(not r.suspected for r in ib.targets) + 1}")
                        self.log(t, f"{n} discovers a possible target at {rec.position[0]:.0f}, {rec.position[1]:.0f}")
                ib.status[cells] = new
                st = ib.uavs[n]
                if st.task_kind == SEARCH and st.task_id is not None and ib.targets[st.task_id].cell in cells:
                    self.rt[n].did_task = True
            cells = self.grid.cells_within(p, spec.rwr.radius)
            if cells.size:
                b = read(htruth[cells], spec.rwr, self.rng_read)
                ib.threat_map[cells] = apply_readings(ib.threat_map[cells], b, spec.rwr)
        self.maps_ok &= bool(np.all((ib.target_map >= 0) & (ib.target_map <= 1)
                                    & (ib.threat_map >= 0) & (ib.threat_map <= 1)))
        # declared threats (identification gives the true site and range when one is there)
        above = set(np.flatnonzero(ib.threat_map > self.th.p_thr).tolist())
        keep = {c for c in ib.declared if ib.threat_map[c] >= 0.5}
        declared = frozenset(keep | above)
        if declared != ib.declared:
            for c in sorted(declared - ib.declared):
                ks = np.flatnonzero(self.thr_cells == c)
                if ks.size:
                    th = spec.scenario.threats[int(ks[0])]
                    ib.threat_positions[c], ib.threat_ranges[c] = np.asarray(th.position[:2], dtype=float), th.range
                    self.log(t, f"threat {int(ks[0]) + 1} declared ({th.range:g} km): replanning")
                else:
                    ib.threat_positions[c], ib.threat_ranges[c] = self.grid.centre(c), spec.false_threat_range
                    self.log(t, f"false threat declared at {ib.threat_positions[c][0]:.0f}, "
                                f"{ib.threat_positions[c][1]:.0f}: replanning")
            for c in sorted(ib.declared - declared):
                self.log(t, f"threat at cell {c} withdrawn")
            ib.declared = declared
            ib.threat_version += 1

    # -- 3. tasks --------------------------------------------------------------------------
    def tasks(self, t: float, comm: set[str]) -> None:
        ib, spec = self.ib, self.spec
        for n in self.active():
            st, rt = ib.uavs[n], self.rt[n]
            if st.task_id is None or n not in comm:
                continue
            rec = ib.targets[st.task_id]
            c = rec.cell
            d = float(np.hypot(*(st.position - rec.position)))
            before = int(ib.status[c])
            if before != st.task_kind:
                self._release(n, t, "status changed")
                continue
            cls = spec.classes[st.uav_class]
            if st.task_kind in (CONFIRM, ASSESS) and d <= spec.task_radius and not (
                    st.task_kind == ASSESS and _last_attacker(rec) == n):
                self._task_reading(n, t, rec, cls, before)
            elif st.task_kind == ATTACK and d <= spec.task_radius and st.munitions > 0:
                self._attack(n, t, rec, cls)
            after = int(ib.status[c])
            if after != st.task_kind:
                self._release(n, t, "task done")
            elif rt.did_task and d > spec.task_radius and st.task_kind != SEARCH:
                self._release(n, t, "pass over")
            elif rt.did_task and st.task_kind == SEARCH and d > spec.search.radius:
                self._release(n, t, "pass over")
        self._bookkeeping(t)

    def _task_reading(self, n: str, t: float, rec: Any, cls: Any, before: int) -> None:
        """A confirmation or loss-assessment reading of ``n`` at its target (7.3), and what it decides."""
        ib, spec = self.ib, self.spec
        st, c = ib.uavs[n], rec.cell
        sensor = task_sensor(cls.expertise[st.task_kind - 1], spec.task_radius)
        b = read(np.array([self._alive(c)]), sensor, self.rng_read)
        ib.target_map[c] = apply_readings(ib.target_map[c:c + 1], b, sensor)[0]
        ib.status[c] = after_task_reading(ib.status[c:c + 1], ib.target_map[c:c + 1], self.th)[0]
        self.rt[n].did_task = True
        if before == ASSESS and ib.status[c] == IGNORE:
            rec.neutralised = True
            self.log(t, f"{n}: loss assessment at {rec.name} passed (p = {ib.target_map[c]:.3f})")
        elif before == ASSESS and ib.status[c] == ATTACK:
            self.log(t, f"{n}: loss assessment at {rec.name} failed: attack again")
        elif before == CONFIRM and ib.status[c] == ATTACK:
            self.log(t, f"{n}: target {rec.name} confirmed (p = {ib.target_map[c]:.3f})")
        elif before == CONFIRM and ib.status[c] == SEARCH:
            self.log(t, f"{n}: {rec.name} not confirmed (p = {ib.target_map[c]:.3f})")

    def _attack(self, n: str, t: float, rec: Any, cls: Any) -> None:
        """``n`` releases one munition at its target: a kill with probability ``p_D``, and the Bayes update."""
        ib = self.ib
        st, c = ib.uavs[n], rec.cell
        st.munitions -= 1
        pD = cls.kill_probability
        kill = bool(self.rng_attack.random() < pD)
        k = self.target_truth_index.get(c)
        if kill and k is not None and self.alive[k]:
            self.alive[k] = False
        ib.target_map[c] = apply_attack(ib.target_map[c], pD)
        ib.status[c] = after_attack(ib.status[c:c + 1], ib.target_map[c:c + 1], self.th)[0]
        rec.attacked_by.append(n)
        self.rt[n].did_task = True
        self.log(t, f"{n} attacks {rec.name} (p_D = {pD:g}; p -> {ib.target_map[c]:.3f})")

    def _alive(self, cell: int) -> bool:
        k = self.target_truth_index.get(int(cell))
        return bool(k is not None and self.alive[k])

    def _release(self, n: str, t: float, why: str) -> None:
        st, rt = self.ib.uavs[n], self.rt[n]
        if rt.did_task:
            rt.tasks_done += 1
        rt.did_task = False
        st.release()
        self.need_round = True

    def _bookkeeping(self, t: float) -> None:
        for rec in self.ib.targets:
            s = int(self.ib.status[rec.cell])
            if not rec.history or rec.history[-1][1] != s:
                rec.history.append((float(t), s))
                self.need_round = True
            if s == IGNORE and not np.isfinite(rec.resolved_at):
                rec.resolved_at = float(t)
            elif s != IGNORE:
                rec.resolved_at = float("nan")

    # -- 4./5. assignment and paths -----------------------------------------------------------
    def open_tasks(self) -> list[int]:
        st = self.ib.target_status()
        return [k for k in range(len(self.ib.targets)) if st[k] in _ASSIGNABLE]

    def eligible(self, n: str, k: int) -> bool:
        ib = self.ib
        st = ib.uavs[n]
        rec = ib.targets[k]
        kind = int(ib.status[rec.cell])
        if kind == ATTACK and st.munitions <= 0:
            return False
        if kind == ASSESS and _last_attacker(rec) == n:
            return False
        return True

    def assign(self, t: float) -> None:
        ib, spec = self.ib, self.spec
        versions = (ib.threat_version, ib.target_version)
        full = self.need_full or versions != self.last_versions
        self.last_versions = versions
        self.need_full = False
        act = [n for n in self.active()]
        if full:
            pool = [n for n in act if not (ib.uavs[n].task_id is not None and self.rt[n].did_task)]
        else:
            pool = [n for n in act if ib.uavs[n].task_id is None]
        if not pool:
            return
        for n in pool:
            if ib.uavs[n].task_id is not None:
                ib.uavs[n].release()
        tasks = self.open_tasks()
        threats = ib.known_threats()
        g = np.full((len(pool), len(tasks)), np.inf)
        dist = np.full((len(pool), len(tasks)), np.inf)
        ok = np.zeros((len(pool), len(tasks)), dtype=bool)
        paths: dict[tuple[int, int], Any] = {}
        for a, n in enumerate(pool):
            st = ib.uavs[n]
            cls = spec.classes[st.uav_class]
            for b, k in enumerate(tasks):
                if not self.eligible(n, k):
                    continue
                rec = ib.targets[k]
                r = self.pp.plan(st.position, rec.position, threats)
                if r.status != "optimal":
                    continue
                kind = int(ib.status[rec.cell])
                paths[(a, b)] = r
                ok[a, b] = True
                dist[a, b] = r.length
                g[a, b] = (max(float(j3(ib.target_map[rec.cell], cls.expertise[kind - 1])), 0.01)
                           * max(float(j4(r.length, self.diag)), 0.01) * max(r.p_hit, 0.01))
        m0 = ib.committed_counts()
        res = sequential_assignment(g, dist, ok, np.arange(len(tasks)), m0[tasks] if tasks else np.zeros(0, int))
        for a, n in enumerate(pool):
            st, rt = ib.uavs[n], self.rt[n]
            rt.joined = None
            b = int(res.task[a])
            if b >= 0:
                k = tasks[b]
                rec = ib.targets[k]
                st.task_id, st.task_location = k, rec.position.copy()
                st.task_kind, st.commitment, st.expected_cost = int(ib.status[rec.cell]), "committed", float(res.cost[a])
                st.status = "flying"
                self._set_path(n, paths[(a, b)].waypoints)
                continue
            # nothing eligible: join a committed UAV (7.8), or go home when nothing is left
            leaders = [m for m in act if ib.uavs[m].task_id is not None and ib.uavs[m].commitment == "committed"]
            if leaders:
                near = min(leaders, key=lambda m: float(np.hypot(*(ib.uavs[m].position - st.position))))
                k = ib.uavs[near].task_id
                st.commitment = "competing"
                rt.joined = k
                st.status = "flying"
                r = self.pp.plan(st.position, ib.targets[k].position, threats)
                self._set_path(n, r.waypoints if r.status == "optimal" else np.array([st.position,
                                                                                       ib.targets[k].position]))
            elif st.status != "returning":
                st.status = "returning"
                self.log(t, f"{n} returns to base")
                r = self.pp.plan(st.position, st.base, threats)
                self._set_path(n, r.waypoints if r.status == "optimal" else np.array([st.position, st.base]))

    def _set_path(self, n: str, W: np.ndarray) -> None:
        rt = self.rt[n]
        rt.path = np.asarray(W, dtype=float).reshape(-1, 2)
        rt.wp = min(1, len(rt.path) - 1)
        rt.path_version = self.ib.threat_version

    def replan_paths(self, t: float) -> None:
        ib = self.ib
        threats = ib.known_threats()
        for n in self.active():
            st, rt = ib.uavs[n], self.rt[n]
            if len(rt.path) == 0:
                continue
            stray = _distance_to_polyline(st.position, rt.path[max(rt.wp - 1, 0):]) > 20.0
            if rt.path_version != ib.threat_version or stray:
                r = self.pp.plan(st.position, rt.path[-1], threats)
                if r.status == "optimal":
                    rt.path = r.waypoints
                    rt.wp = min(1, len(rt.path) - 1)
                rt.path_version = ib.threat_version

    def waypoint(self, n: str) -> np.ndarray:
        st, rt = self.ib.uavs[n], self.rt[n]
        if len(rt.path) == 0:
            return st.position + st.velocity * 1e-3 * self.cfg.dt * self.cfg.horizon
        capture = max(2.0 * self.spec.task_radius, 0.5 * self.cfg.horizon * self.cfg.dt * rt.limits.v_max * 1e-3)
        while rt.wp < len(rt.path) - 1 and np.hypot(*(rt.path[rt.wp] - st.position)) < capture:
            rt.wp += 1
        return rt.path[rt.wp]

    # -- the loop ------------------------------------------------------------------------------
    def run(self, progress: bool) -> MissionResult:
        spec, cfg, ib = self.spec, self.cfg, self.ib
        dt = cfg.dt
        n_max = int(np.ceil(spec.t_max / dt))
        N = len(self.names)
        times = [0.0]
        pos_hist = [np.array([ib.uavs[n].position for n in self.names])]
        dense_t, dense_p, sep, step_time, milp_t, rescue = [], [], [], [], [], []
        snaps = self.snap_times if self.snap_times is not None else [0.0, spec.t_max / 3, 2 * spec.t_max / 3]
        next_snap = 0
        self.need_round = True
        bar = None
        if progress:
            from .._progress import progress as progress_bar

            bar = progress_bar(n_max, "coop mission", True, unit="step")
        t = 0.0
        step = 0
        while step < n_max:
            t = step * dt
            w0 = time.perf_counter()
            while next_snap < len(snaps) and snaps[next_snap] <= t + 1e-9:
                self.snapshot(t)
                next_snap += 1
            self.events_step(t)
            comm = set(self.active()) - self.no_comm(t)
            self.sensing(t, comm)
            self.tasks(t, comm)
            if self.need_round or self.need_full or (ib.threat_version, ib.target_version) != self.last_versions:
                self.need_round = False
                if comm:
                    self.assign(t)
            self.replan_paths(t)
            act = self.active()
            if not act:
                break
            states = {n: ib.plans[n].state_at(t) for n in act}
            wps = {n: self.waypoint(n) for n in act}
            order = planning_order(act, {n: float(np.hypot(*(states[n][:2] - wps[n]))) for n in act})
            limits = {n: self.rt[n].limits for n in act}
            outc = sequential_planning(t, order, states, wps, ib.plans, limits, cfg, threats=ib.known_threats(),
                                       no_comm=frozenset(set(act) - comm))
            mt = np.full(N, np.nan)
            rs = np.zeros(N, dtype=bool)
            for n, o in outc.items():
                i = self.names.index(n)
                self.rt[n].outcomes[o.status] = self.rt[n].outcomes.get(o.status, 0) + 1
                if o.status != "forced":
                    mt[i] = o.solve_time
                    self.rt[n].solve_times.append(o.solve_time)
                if not o.acceptable:
                    rs[i] = True
                    self.rt[n].rescues += 1
                    if n not in comm:
                        self.rt[n].rescues_comm += 1
            milp_t.append(mt)
            rescue.append(rs)
            # motion over [t, t + dt]
            ts = t + np.linspace(0.0, dt, _N_SUB + 1)
            P = np.full((_N_SUB + 1, N, 2), np.nan)
            for n in act:
                P[:, self.names.index(n)] = ib.plans[n].positions_at(ts)
            self._exposure(P, t, act)
            sep.append(_min_separation(P))
            dense_t.append(ts[:-1])
            dense_p.append(P[:-1])
            for n in act:
                s = ib.plans[n].state_at(t + dt)
                ib.uavs[n].position, ib.uavs[n].velocity = s[:2].copy(), s[2:].copy()
            self._landing(t + dt)
            step_time.append(time.perf_counter() - w0)
            times.append(t + dt)
            pos_hist.append(np.array([ib.uavs[n].position if ib.uavs[n].active else [np.nan, np.nan]
                                      for n in self.names]))
            step += 1
            if bar is not None:
                bar.update(1)
            if not self.active():
                break
        if bar is not None:
            bar.close()
        t_end = times[-1]
        self.snapshot(t_end)
        return self._result(t_end, times, pos_hist, dense_t, dense_p, sep, step_time, milp_t, rescue)

    def _exposure(self, P: np.ndarray, t: float, act: list[str]) -> None:
        sc = self.spec.scenario
        ta = sc.threat_arrays(t)
        for n in act:
            i = self.names.index(n)
            pts = np.column_stack([P[:, i], np.full(len(P), self.altitude[n])])
            self.rt[n].distance += float(np.sum(np.linalg.norm(np.diff(pts[:, :2], axis=0), axis=1)))
            if len(ta):
                self.rt[n].exposure += float(np.sum(segment_exposure(pts[:-1], pts[1:], ta.positions,
                                                                     ta.strengths)))

    def _landing(self, t: float) -> None:
        for n in self.active():
            st = self.ib.uavs[n]
            if st.status == "returning" and np.hypot(*(st.position - st.base)) <= self.spec.home_radius:
                st.status = "landed"
                self.rt[n].landed_at = t
                self.ib.plans.pop(n, None)
                self.log(t, f"{n} lands")

    def _result(self, t_end, times, pos_hist, dense_t, dense_p, sep, step_time, milp_t, rescue) -> MissionResult:
        ib, spec = self.ib, self.spec
        N = len(self.names)
        uavs = []
        for n in self.names:
            st, rt = ib.uavs[n], self.rt[n]
            uavs.append({"uav": n, "class": st.uav_class, "exposure": rt.exposure, "tasks_done": rt.tasks_done,
                         "rescue_plans": rt.rescues, "rescue_comm": rt.rescues_comm, "distance": rt.distance,
                         "status": st.status, "munitions_left": st.munitions,
                         "lost_at": rt.lost_at, "landed_at": rt.landed_at,
                         "outcomes": dict(sorted(rt.outcomes.items())),
                         "milp_mean": float(np.mean(rt.solve_times)) if rt.solve_times else float("nan"),
                         "milp_max": float(np.max(rt.solve_times)) if rt.solve_times else float("nan")})
        fleet_left = any(ib.uavs[n].munitions > 0 for n in self.names if ib.uavs[n].status != "lost")
        targets = []
        for rec in ib.targets:
            s = int(ib.status[rec.cell])
            k = self.target_truth_index.get(rec.cell)
            present = bool(k is not None and spec.targets[k].present)
            reason = None
            if s != IGNORE:
                if t_end >= spec.t_max - 1e-9:
                    reason = "time limit"
                elif s == ATTACK and not fleet_left:
                    reason = "no munitions left"
                elif s == ASSESS and all(n == _last_attacker(rec) or ib.uavs[n].status == "lost" for n in self.names):
                    reason = "no UAV left to assess it"
                else:
                    reason = "no UAV could serve it"
            targets.append({"name": rec.name, "position": rec.position.tolist(), "suspected": rec.suspected,
                            "present": present, "destroyed": bool(present and not self.alive[k]) if k is not None
                            else False, "status": STATUS_NAMES[s], "neutralised": rec.neutralised,
                            "resolved_at": rec.resolved_at, "not_reached": reason,
                            "history": [(float(a), STATUS_NAMES[b]) for a, b in rec.history]})
        sep_arr = np.asarray(sep, dtype=float)
        finite = sep_arr[np.isfinite(sep_arr)]
        completed = all(tg["not_reached"] is None for tg in targets) and not self.active()
        summary = {"targets_neutralised": int(sum(tg["destroyed"] for tg in targets)),
                   "targets_total": int(sum(t.present for t in spec.targets)),
                   "mission_time": float(t_end),
                   "min_separation": float(finite.min()) if finite.size else float("inf"),
                   "safety_distance": float(spec.trajectory.d_safe)}
        a = spec.scenario.area
        return MissionResult(
            uavs=uavs, targets=targets, summary=summary, times=np.asarray(times),
            positions=np.asarray(pos_hist), dense_times=np.concatenate(dense_t) if dense_t else np.zeros(0),
            dense_positions=np.concatenate(dense_p) if dense_p else np.zeros((0, N, 2)), separation=sep_arr,
            step_time=np.asarray(step_time), milp_time=np.asarray(milp_t).reshape(-1, N),
            rescue=np.asarray(rescue, dtype=bool).reshape(-1, N), snapshots=self.snapshots, events=self.events,
            maps_in_range=self.maps_ok, grid_shape=self.grid.shape, area=(a.xmin, a.xmax, a.ymin, a.ymax),
            threats=[(list(th.position[:2]), th.range, th.active_from) for th in spec.scenario.threats],
            names=list(self.names), classes=[ib.uavs[n].uav_class for n in self.names], completed=completed)


def _last_attacker(rec: Any) -> str | None:
    """The UAV that made the latest attack on a target location (it does not assess its own attack)."""
    return rec.attacked_by[-1] if rec.attacked_by else None


def _min_separation(P: np.ndarray) -> float:
    """Smallest pairwise distance over sub-steps ``P`` (S, N, 2), ignoring nan (grounded) UAVs."""
    ok = np.all(np.isfinite(P[0]), axis=1)
    Q = P[:, ok]
    if Q.shape[1] < 2:
        return float("inf")
    D = np.linalg.norm(Q[:, :, None] - Q[:, None, :], axis=-1)
    iu = np.triu_indices(Q.shape[1], 1)
    return float(np.min(D[:, iu[0], iu[1]]))


def _distance_to_polyline(p: np.ndarray, W: np.ndarray) -> float:
    if len(W) == 0:
        return 0.0
    if len(W) == 1:
        return float(np.hypot(*(p - W[0])))
    A, B = W[:-1], W[1:]
    AB = B - A
    L2 = np.maximum(np.einsum("ij,ij->i", AB, AB), 1e-12)
    s = np.clip(np.einsum("ij,ij->i", p - A, AB) / L2, 0.0, 1.0)
    return float(np.min(np.linalg.norm(A + s[:, None] * AB - p, axis=1)))
