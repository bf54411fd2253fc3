r"""A cooperative mission stored in a :class:`~uavtraj.scenario.Scenario` (thesis ch. 7).

The scenario carries the physical world and the team:

* ``area`` and ``threats`` — SAM sites; a threat with ``active_from > 0`` is a *pop-up*:
  unknown to the team and silent until that time.  The others are known a priori
  (listed in ``meta.coop.unknown_threats`` to make one unknown from the start);
* ``vehicles`` — the UAVs: ``role`` is the class (``"recognition"`` or ``"attack"``,
  or any class defined in ``meta.coop.classes``), ``start`` the launch point (its
  ``z`` the flight altitude), ``goal`` the base it returns to, ``speed``/``heading``
  the initial velocity, ``v_min``/``v_max``/``a_max`` its limits;

and ``meta["coop"]`` everything else, as plain TOML/JSON values::

    [meta.coop]
    format = "uavtraj-coop/1"
    t_max = 5000.0                 # [s]
    seed = 7                       # sensor noise and attack outcomes
    [[meta.coop.targets]]          # the suspected targets (7.1.2)
    position = [120.0, 150.0]      # [km]
    present = true                 # ground truth
    prior = 0.5                    # optional, default thresholds.p_s
    [meta.coop.classes.recognition]
    expertise = [0.6, 0.9, 0.35, 0.9]   # detection, confirm, attack, assessment (7.7)
    munitions = 1
    [meta.coop.trajectory]         # TrajectoryConfig fields; safety_distance [km]
    dt = 5.0
    [[meta.coop.losses]]           # robustness: a UAV removed at a time [s]
    uav = "UAV3"
    time = 900.0
    [[meta.coop.comm_skips]]       # robustness: no communication in [from, to) [s]
    uav = "*"                      # "*" = the whole team
    from = 300.0
    to = 320.0

plus ``thresholds``, ``sensors.search`` / ``sensors.task_radius`` / ``sensors.rwr``,
``cell`` [km], ``prior_target``, ``prior_threat``, ``prior_known_threat``,
``false_threat_range`` [km], ``path.k``, ``path.n_fictitious``.  Every key is optional
except ``targets``; errors name the field (``meta.coop.targets[2].position``).

Examples
--------
>>> sc = default_mission("quick")
>>> spec = mission_from_scenario(sc)
>>> len(spec.targets) >= 3, sorted({v.role for v in sc.vehicles})
(True, ['attack', 'recognition'])
>>> mission_from_scenario(Scenario.from_dict(sc.to_dict())) == spec
True
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields, replace
from typing import Any, Mapping

import numpy as np

from ..errors import ScenarioError
from ..scenario import Area, Scenario, Threat, Vehicle

from .assignment import DEFAULT_CLASSES, UAVClass, check_expertise
from .maps import SensorModel
from .tasks import Thresholds
from .trajectory import TrajectoryConfig

__all__ = ["SuspectedTarget", "MissionSpec", "mission_from_scenario", "mission_to_scenario", "default_mission",
           "FORMAT"]

FORMAT = "uavtraj-coop/1"


@dataclass(frozen=True)
class SuspectedTarget:
    """A target location suspected a priori (7.1.2).

    Parameters
    ----------
    position : tuple (x, y)
        [km].
    present : bool
        Ground truth: a target is there.
    prior : float or None
        Initial probability; None means the threshold ``p_s``.
    name : str
    """

    position: tuple[float, float]
    present: bool = True
    prior: float | None = None
    name: str = ""


@dataclass(frozen=True)
class MissionSpec:
    """Everything the simulation needs, parsed and validated.

    Attributes
    ----------
    scenario : Scenario
    targets : tuple of SuspectedTarget
    classes : dict of str -> UAVClass
    thresholds : Thresholds
    trajectory : TrajectoryConfig
    search : SensorModel
        Sensor of the primary detection task (all classes alike).
    rwr : SensorModel
        Radar warning receiver (threat map).
    task_radius : float
        A task at a target is performed within this distance [km].
    cell : float
        Grid cell [km].
    prior_target, prior_threat, prior_known_threat : float
        Initial map probabilities of an unsuspected cell and of a known threat's cell.
    false_threat_range : float
        Range assumed for a declared threat the identification cannot match [km].
    path_k : float
        Weight ``k`` of eq. 6.3.3 in the path planner.
    n_fictitious : int
        Fictitious threats of the path planner (6.5.2).
    t_max : float
        Time limit [s].
    seed : int
    unknown_threats : tuple of int
        Threats (indices) unknown at the start although active.
    losses : tuple of (str, float)
        ``(uav, time [s])``: the UAV disappears at that time.
    comm_skips : tuple of (str, float, float)
        ``(uav or "*", from [s], to [s])``: no communication in that interval.
    home_radius : float
        A returning UAV within this distance of its base lands [km].
    """

    scenario: Scenario
    targets: tuple[SuspectedTarget, ...]
    classes: Mapping[str, UAVClass] = field(default_factory=lambda: dict(DEFAULT_CLASSES))
    thresholds: Thresholds = Thresholds()
    trajectory: TrajectoryConfig = TrajectoryConfig()
    search: SensorModel = SensorModel(0.8, 0.01, 3.0)
    rwr: SensorModel = SensorModel(0.95, 1e-4, 35.0)
    task_radius: float = 2.0
    cell: float = 2.0
    prior_target: float = 0.01
    prior_threat: float = 0.01
    prior_known_threat: float = 0.999
    false_threat_range: float = 7.0
    path_k: float = 0.5
    n_fictitious: int = 20
    t_max: float = 6000.0
    seed: int = 0
    unknown_threats: tuple[int, ...] = ()
    losses: tuple[tuple[str, float], ...] = ()
    comm_skips: tuple[tuple[str, float, float], ...] = ()
    home_radius: float = 4.0

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, MissionSpec):
            return NotImplemented
        return mission_to_scenario(self).to_dict() == mission_to_scenario(other).to_dict()

    __hash__ = None  # type: ignore[assignment]

    @property
    def uav_names(self) -> list[str]:
        return [v.name for v in self.scenario.vehicles]

    def with_events(self, *, losses: Any = None, comm_skips: Any = None) -> "MissionSpec":
        """A copy with other robustness events."""
        return replace(self, losses=tuple(losses) if losses is not None else self.losses,
                       comm_skips=tuple(comm_skips) if comm_skips is not None else self.comm_skips)


# -- parsing ----------------------------------------------------------------------------------
_TRAJ_KEYS = {f.name for f in fields(TrajectoryConfig)} - {"d_safe"} | {"safety_distance"}


#: The table of the mission in a scenario's meta data, as error messages name it.
_W = "meta.coop"
_META_KEYS = {"format", "targets", "classes", "thresholds", "sensors", "trajectory", "path", "cell", "prior_target",
              "prior_threat", "prior_known_threat", "false_threat_range", "t_max", "seed", "unknown_threats",
              "losses", "comm_skips", "home_radius"}


def _default(name: str):
    """Default of the :class:`MissionSpec` field ``name``."""
    return MissionSpec.__dataclass_fields__[name].default


def _renamed(e: ScenarioError, where: str) -> ScenarioError:
    """``e`` with its field under ``where``: an error of a constructor given a table's values names
    the constructor's argument; an error of :func:`_num` names the full field already."""
    field = e.field if e.field and e.field.startswith(f"{where}.") else f"{where}.{e.field}"
    return ScenarioError(str(e).split(": ", 1)[-1], field)


def _num(d: Mapping, key: str, where: str, default: float, *, lo: float | None = None, hi: float | None = None,
         strict_lo: bool = False) -> float:
    v = d.get(key, default)
    try:
        v = float(v)
    except (TypeError, ValueError):
        raise ScenarioError(f"must be a number, got {v!r}", f"{where}.{key}") from None
    if not math.isfinite(v):
        raise ScenarioError(f"must be finite, got {v}", f"{where}.{key}")
    if lo is not None and (v <= lo if strict_lo else v < lo):
        raise ScenarioError(f"must be {'>' if strict_lo else '>='} {lo}, got {v}", f"{where}.{key}")
    if hi is not None and v > hi:
        raise ScenarioError(f"must be <= {hi}, got {v}", f"{where}.{key}")
    return v


def _table(d: Mapping, key: str, where: str) -> Mapping:
    v = d.get(key, {})
    if not isinstance(v, Mapping):
        raise ScenarioError(f"must be a table/object, got {type(v).__name__}", f"{where}.{key}")
    return v


def _unknown(d: Mapping, allowed: set[str], where: str) -> None:
    bad = set(d) - allowed
    if bad:
        raise ScenarioError(f"unknown keys {sorted(bad)}; allowed: {sorted(allowed)}", where)


def _sensor(d: Mapping, where: str, default: SensorModel) -> SensorModel:
    _unknown(d, {"p_detect", "p_false_alarm", "radius"}, where)
    try:
        return SensorModel(_num(d, "p_detect", where, default.p_detect),
                           _num(d, "p_false_alarm", where, default.p_false_alarm),
                           _num(d, "radius", where, default.radius))
    except ScenarioError as e:
        raise _renamed(e, where) from None


def _meta(scenario: Scenario) -> Mapping:
    """The ``meta.coop`` table of ``scenario``, its keys and format checked."""
    if not isinstance(scenario, Scenario):
        raise ScenarioError(f"expected a Scenario, got {type(scenario).__name__}")
    meta = scenario.meta.get("coop")
    if meta is None:
        raise ScenarioError("the scenario has no cooperative mission: add a [meta.coop] table with targets", _W)
    if not isinstance(meta, Mapping):
        raise ScenarioError("must be a table/object", _W)
    _unknown(meta, _META_KEYS, _W)
    if meta.get("format", FORMAT) != FORMAT:
        raise ScenarioError(f"unknown format {meta.get('format')!r}; expected {FORMAT!r}", f"{_W}.format")
    return meta


def _classes(meta: Mapping) -> dict[str, UAVClass]:
    """The UAV classes: the defaults, changed or extended by ``meta.coop.classes``."""
    classes = dict(DEFAULT_CLASSES)
    for name, c in _table(meta, "classes", _W).items():
        where = f"{_W}.classes.{name}"
        if not isinstance(c, Mapping):
            raise ScenarioError("must be a table/object", where)
        _unknown(c, {"expertise", "munitions", "p_destroy"}, where)
        base = classes.get(name)
        xi = c.get("expertise", base.expertise if base else None)
        if xi is None:
            raise ScenarioError("a new class needs an expertise vector", f"{where}.expertise")
        mun = c.get("munitions", base.munitions if base else 0)
        if not isinstance(mun, int) or isinstance(mun, bool):
            raise ScenarioError(f"must be an integer, got {mun!r}", f"{where}.munitions")
        try:
            classes[name] = UAVClass(str(name), tuple(xi), int(mun), c.get("p_destroy"))
        except (TypeError, ValueError):
            raise ScenarioError(f"must be 4 numbers, got {xi!r}", f"{where}.expertise") from None
    if "recognition" in classes and "attack" in classes:
        check_expertise(classes["recognition"], classes["attack"])
    return classes


def _thresholds(meta: Mapping) -> Thresholds:
    where = f"{_W}.thresholds"
    th_d = _table(meta, "thresholds", _W)
    _unknown(th_d, {f.name for f in fields(Thresholds)}, where)
    try:
        return Thresholds(**{k: _num(th_d, k, where, getattr(Thresholds(), k)) for k in th_d})
    except ScenarioError as e:
        raise _renamed(e, where) from None


def _sensors(meta: Mapping) -> tuple[SensorModel, SensorModel, float]:
    """The search sensor, the radar warning receiver and the task radius [km]."""
    where = f"{_W}.sensors"
    sd = _table(meta, "sensors", _W)
    _unknown(sd, {"search", "rwr", "task_radius"}, where)
    search = _sensor(_table(sd, "search", where), f"{where}.search", _default("search"))
    rwr = _sensor(_table(sd, "rwr", where), f"{where}.rwr", _default("rwr"))
    task_radius = _num(sd, "task_radius", where, _default("task_radius"), lo=0.0, strict_lo=True)
    return search, rwr, task_radius


def _trajectory(meta: Mapping) -> TrajectoryConfig:
    """The trajectory planner's settings, each of the type of its default."""
    where = f"{_W}.trajectory"
    td = _table(meta, "trajectory", _W)
    _unknown(td, _TRAJ_KEYS, where)
    kw: dict[str, Any] = {}
    for k, v in td.items():
        name = "d_safe" if k == "safety_distance" else k
        cur = getattr(TrajectoryConfig(), name)
        if isinstance(cur, str):
            if not isinstance(v, str):
                raise ScenarioError(f"must be a string, got {v!r}", f"{where}.{k}")
            kw[name] = v
        elif isinstance(cur, int) and not isinstance(cur, bool):
            if not isinstance(v, int) or isinstance(v, bool):
                raise ScenarioError(f"must be an integer, got {v!r}", f"{where}.{k}")
            kw[name] = v
        else:
            kw[name] = _num(td, k, where, cur)
    try:
        return TrajectoryConfig(**kw)
    except ScenarioError as e:
        raise _renamed(e, where) from None


def _path(meta: Mapping) -> tuple[float, int]:
    """The path-planning weight ``k`` in [0, 1] and the number of fictitious targets."""
    where = f"{_W}.path"
    pd = _table(meta, "path", _W)
    _unknown(pd, {"k", "n_fictitious"}, where)
    path_k = _num(pd, "k", where, _default("path_k"), lo=0.0, hi=1.0)
    nf = pd.get("n_fictitious", _default("n_fictitious"))
    if not isinstance(nf, int) or isinstance(nf, bool) or nf < 0:
        raise ScenarioError(f"must be a non-negative integer, got {nf!r}", f"{where}.n_fictitious")
    return path_k, nf


def _targets(meta: Mapping, a) -> list[SuspectedTarget]:
    """The suspected targets, each inside the area ``a`` [km]."""
    raw = meta.get("targets")
    if not isinstance(raw, list) or not raw:
        raise ScenarioError("needs a non-empty list of suspected targets", f"{_W}.targets")
    targets = []
    for i, t in enumerate(raw):
        where = f"{_W}.targets[{i}]"
        if not isinstance(t, Mapping):
            raise ScenarioError("must be a table/object", where)
        _unknown(t, {"position", "present", "prior", "name"}, where)
        pos = t.get("position")
        try:
            x, y = (float(v) for v in pos)
        except (TypeError, ValueError):
            raise ScenarioError(f"must be [x, y] [km], got {pos!r}", f"{where}.position") from None
        if not (a.xmin <= x <= a.xmax and a.ymin <= y <= a.ymax):
            raise ScenarioError(f"({x}, {y}) lies outside the area [km]", f"{where}.position")
        present = t.get("present", True)
        if not isinstance(present, bool):
            raise ScenarioError(f"must be true or false, got {present!r}", f"{where}.present")
        prior = t.get("prior")
        if prior is not None:
            prior = _num(t, "prior", where, 0.5, lo=0.0, hi=1.0)
            if not 0.0 < prior < 1.0:
                raise ScenarioError(f"must lie strictly between 0 and 1, got {prior}", f"{where}.prior")
        targets.append(SuspectedTarget((x, y), present, prior, str(t.get("name", f"T{i + 1}"))))
    return targets


def _vehicle_names(scenario: Scenario, classes: Mapping) -> list[str]:
    """The UAVs' names, each present, unique and of a known class."""
    if not scenario.vehicles:
        raise ScenarioError("the mission needs at least one UAV", "vehicles")
    names = [v.name for v in scenario.vehicles]
    for i, v in enumerate(scenario.vehicles):
        if not v.name:
            raise ScenarioError("every UAV needs a name", f"vehicles[{i}].name")
        if v.name in names[:i]:
            raise ScenarioError(f"duplicate name {v.name!r}", f"vehicles[{i}].name")
        if v.role not in classes:
            raise ScenarioError(f"unknown class {v.role!r}; use one of {sorted(classes)}", f"vehicles[{i}].role")
    return names


def _losses(meta: Mapping, names: list[str]) -> list[tuple[str, float]]:
    """``(uav, time [s])`` of each UAV lost."""
    losses = []
    for i, e in enumerate(meta.get("losses", [])):
        where = f"{_W}.losses[{i}]"
        if not isinstance(e, Mapping) or e.get("uav") not in names:
            raise ScenarioError(f"needs uav (one of {names}) and time [s]", where)
        _unknown(e, {"uav", "time"}, where)
        losses.append((str(e["uav"]), _num(e, "time", where, 0.0, lo=0.0)))
    return losses


def _comm_skips(meta: Mapping, names: list[str]) -> list[tuple[str, float, float]]:
    """``(uav or '*', from [s], to [s])`` of each communication outage."""
    skips = []
    for i, e in enumerate(meta.get("comm_skips", [])):
        where = f"{_W}.comm_skips[{i}]"
        if not isinstance(e, Mapping) or e.get("uav", "*") not in names + ["*"]:
            raise ScenarioError(f"needs uav (one of {names} or '*'), from and to [s]", where)
        _unknown(e, {"uav", "from", "to"}, where)
        t0, t1 = _num(e, "from", where, 0.0, lo=0.0), _num(e, "to", where, 0.0, lo=0.0)
        if t1 <= t0:
            raise ScenarioError(f"'to' ({t1}) must exceed 'from' ({t0}) [s]", f"{where}.to")
        skips.append((str(e.get("uav", "*")), t0, t1))
    return skips


def _unknown_threats(meta: Mapping, n_threats: int) -> list[int]:
    """Indices of the threats the UAVs do not know at the start."""
    unknown = meta.get("unknown_threats", [])
    if not isinstance(unknown, list) or not all(isinstance(k, int) and 0 <= k < n_threats for k in unknown):
        raise ScenarioError(f"must be a list of threat indices in [0, {n_threats})", f"{_W}.unknown_threats")
    return unknown


def _seed(meta: Mapping) -> int:
    seed = meta.get("seed", 0)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise ScenarioError(f"must be a non-negative integer, got {seed!r}", f"{_W}.seed")
    return seed


def _priors(meta: Mapping) -> dict[str, float]:
    """The prior probabilities of a target, a threat and a known threat, each strictly inside (0, 1)."""
    probs = {k: _num(meta, k, _W, _default(k), lo=0.0, hi=1.0) for k in
             ("prior_target", "prior_threat", "prior_known_threat")}
    for k, v in probs.items():
        if not 0.0 < v < 1.0:
            raise ScenarioError(f"must lie strictly between 0 and 1, got {v}", f"{_W}.{k}")
    return probs


def mission_from_scenario(scenario: Scenario) -> MissionSpec:
    """Read and validate the mission of a scenario (see the module docstring for the schema).

    The tables are read in the order of the schema; the first bad field stops the reading.

    Raises
    ------
    ScenarioError
        Naming the offending field.
    """
    meta = _meta(scenario)
    classes = _classes(meta)
    th = _thresholds(meta)
    search, rwr, task_radius = _sensors(meta)
    traj = _trajectory(meta)
    path_k, nf = _path(meta)
    targets = _targets(meta, scenario.area)
    names = _vehicle_names(scenario, classes)
    losses = _losses(meta, names)
    skips = _comm_skips(meta, names)
    unknown = _unknown_threats(meta, len(scenario.threats))
    seed = _seed(meta)
    probs = _priors(meta)
    return MissionSpec(
        scenario=scenario, targets=tuple(targets), classes=classes, thresholds=th, trajectory=traj,
        search=search, rwr=rwr, task_radius=task_radius,
        cell=_num(meta, "cell", _W, _default("cell"), lo=0.0, strict_lo=True), **probs,
        false_threat_range=_num(meta, "false_threat_range", _W, _default("false_threat_range"), lo=0.0),
        path_k=path_k, n_fictitious=nf,
        t_max=_num(meta, "t_max", _W, _default("t_max"), lo=0.0, strict_lo=True), seed=seed,
        unknown_threats=tuple(unknown), losses=tuple(losses), comm_skips=tuple(skips),
        home_radius=_num(meta, "home_radius", _W, _default("home_radius"), lo=0.0, strict_lo=True))


def mission_to_scenario(spec: MissionSpec) -> Scenario:
    """The scenario with ``meta.coop`` written from ``spec`` (inverse of :func:`mission_from_scenario`)."""
    traj = {("safety_distance" if k == "d_safe" else k): v for k, v in asdict(spec.trajectory).items()
            if v is not None}                    # an unset optional field (time_limit) is its default
    meta = {
        "format": FORMAT,
        "targets": [{"position": list(t.position), "present": t.present, "name": t.name,
                     **({"prior": t.prior} if t.prior is not None else {})} for t in spec.targets],
        "classes": {k: c.to_dict() for k, c in spec.classes.items()},
        "thresholds": spec.thresholds.to_dict(),
        "sensors": {"search": asdict(spec.search), "rwr": asdict(spec.rwr), "task_radius": spec.task_radius},
        "trajectory": traj,
        "path": {"k": spec.path_k, "n_fictitious": spec.n_fictitious},
        "cell": spec.cell, "prior_target": spec.prior_target, "prior_threat": spec.prior_threat,
        "prior_known_threat": spec.prior_known_threat, "false_threat_range": spec.false_threat_range,
        "t_max": spec.t_max, "seed": spec.seed, "home_radius": spec.home_radius,
        "unknown_threats": list(spec.unknown_threats),
        "losses": [{"uav": u, "time": t} for u, t in spec.losses],
        "comm_skips": [{"uav": u, "from": a, "to": b} for u, a, b in spec.comm_skips],
    }
    meta2 = dict(spec.scenario.meta)
    meta2["coop"] = meta
    return replace(spec.scenario, meta=meta2)


# -- the mission of the book ------------------------------------------------------------------------
def default_mission(profile: str = "full", seed: int = 7) -> Scenario:
    """The seeded mission of the book and of target ``ch7-mission``.

    ``"full"``: 200 x 200 km, two recognition and two attack UAVs, six suspected targets
    (five real), eight SAM sites of which two pop up, 5 s steps.  ``"quick"``: the same
    team over 100 x 100 km with three suspected targets (two real) and four sites, one
    popping up, with 10 s steps and a 3-step horizon.

    Parameters
    ----------
    profile : {"full", "quick"}
    seed : int
        Seed of the layout (targets, threats) and of the mission's sensor noise.
    """
    if profile not in ("full", "quick"):
        raise ScenarioError(f"must be 'full' or 'quick', got {profile!r}", "profile")
    rng = np.random.default_rng(seed)
    full = profile == "full"
    side = 200.0 if full else 100.0
    area = Area(0.0, side, 0.0, side, 0.0, 20.0)
    n_t, n_real = (6, 5) if full else (3, 2)
    known_ranges = [7.0, 7.0, 7.0, 7.0, 20.0, 20.0] if full else [7.0, 7.0, 12.0]
    popup_ranges = [7.0, 10.0] if full else [7.0]
    alt = 2.0
    xs = np.linspace(0.2, 0.8, 4) * side
    starts = [(float(x), 10.0, alt) for x in xs]
    roles = ["recognition", "attack", "recognition", "attack"]
    vehicles = tuple(Vehicle(start=s, goal=s, speed=200.0, heading=math.pi / 2, name=f"UAV{i + 1}", role=r)
                     for i, (s, r) in enumerate(zip(starts, roles)))
    # targets in the upper part, at least 0.15 side apart
    tg: list[tuple[float, float]] = []
    while len(tg) < n_t:
        p = (float(rng.uniform(0.1, 0.9) * side), float(rng.uniform(0.35, 0.92) * side))
        if all(math.dist(p, q) >= 0.15 * side for q in tg):
            tg.append(p)
    present = np.ones(n_t, dtype=bool)
    present[rng.choice(n_t, n_t - n_real, replace=False)] = False
    # known threats: clear of bases and targets; pop-ups near the middle of a base-target line
    threats: list[Threat] = []
    def clear(p, r):
        return (all(math.dist(p, s[:2]) > r + 15.0 for s in starts) and all(math.dist(p, q) > r + 6.0 for q in tg)
                and all(math.dist(p, th.position[:2]) > r + th.range + 2.0 for th in threats))
    for r in known_ranges:
        while True:
            p = (float(rng.uniform(0.05, 0.95) * side), float(rng.uniform(0.2, 0.95) * side))
            if clear(p, r):
                threats.append(Threat((round(p[0], 3), round(p[1], 3), 0.0), r))
                break
    # pop-ups guard a target: just outside their range from it, so the target stays reachable
    order = rng.permutation(n_t)
    for i, r in enumerate(popup_ranges):
        q = tg[int(order[i % n_t])]
        for _ in range(1000):
            ang = rng.uniform(0.0, 2.0 * math.pi)
            dist = r + rng.uniform(7.0, 12.0)
            p = (q[0] + dist * math.cos(ang), q[1] + dist * math.sin(ang))
            if (0.0 < p[0] < side and 0.0 < p[1] < side and clear(p, r)):
                break
        t_pop = (300.0 + 350.0 * i) if full else 200.0
        threats.append(Threat((round(p[0], 3), round(p[1], 3), 0.0), r, active_from=t_pop, name=f"pop-up {i + 1}"))
    meta: dict[str, Any] = {
        "format": FORMAT, "seed": int(seed), "t_max": 6000.0 if full else 3000.0,
        "targets": [{"position": [round(p[0], 3), round(p[1], 3)], "present": bool(present[i]), "name": f"T{i + 1}"}
                    for i, p in enumerate(tg)],
    }
    if not full:
        meta["trajectory"] = {"dt": 10.0, "horizon": 3}
        meta["path"] = {"k": 0.5, "n_fictitious": 10}
    name = f"coop-{profile}-{seed}"
    return Scenario(area=area, threats=tuple(threats), vehicles=vehicles, name=name, seed=int(seed),
                    meta={"coop": meta, "generator": "uavtraj.coop.default_mission", "thesis_section": "7"})
