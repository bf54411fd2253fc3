"""Scenario model: threats, operational area, vehicles; TOML/JSON I/O; seeded generators.

Units (the whole library): positions and ranges in kilometres [km], time in seconds
[s], vehicle speeds in metres per second [m/s] and accelerations in [m/s^2] (SI, as
the thesis prints them), angles in radians [rad].  Planners convert at their edges.

Examples
--------
>>> sc = random_scenario("comparison", seed=3)
>>> 5 <= len(sc.threats) <= 10 and {t.range for t in sc.threats} <= {7.0, 27.0}
True
>>> Scenario.from_dict(sc.to_dict()) == sc
True
"""

from __future__ import annotations

import json
import math
import tomllib
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from .errors import ScenarioError

__all__ = [
    "Threat",
    "Area",
    "Vehicle",
    "Scenario",
    "ThreatArrays",
    "threat_kind",
    "load_scenario",
    "save_scenario",
    "random_scenario",
    "random_scenarios",
    "COMPARISON_AREA",
]

KINDS = ("short", "medium", "long")


def threat_kind(range_km: float) -> str:
    """Range class of a SAM from its nominal range.

    The thesis uses short-range SAMs of 7 km (4.11, 6.6.1), medium of 15-35 km (Table 5.1,
    25 and 27 km in 4.11 and 6.6.1) and long of 65 km (fig. 5.2).

    Parameters
    ----------
    range_km : float
        Nominal range [km].

    Returns
    -------
    str
        ``"short"`` below 12 km, ``"long"`` above 45 km, ``"medium"`` otherwise.

    >>> [threat_kind(r) for r in (7, 25, 65)]
    ['short', 'medium', 'long']
    """
    if range_km < 12.0:
        return "short"
    if range_km > 45.0:
        return "long"
    return "medium"


def _finite(value: Any, name: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ScenarioError(f"must be a number, got {value!r}", name) from None
    if not math.isfinite(v):
        raise ScenarioError(f"must be finite, got {v}", name)
    return v


def _point(value: Any, name: str, dim: int = 3) -> tuple[float, ...]:
    try:
        seq = list(value)
    except TypeError:
        raise ScenarioError(f"must be a point (x, y[, z]) [km], got {value!r}", name) from None
    if len(seq) == 2 and dim == 3:
        seq = seq + [0.0]
    if len(seq) != dim:
        raise ScenarioError(f"must have {dim} coordinates [km], got {len(seq)}", name)
    return tuple(_finite(v, f"{name}[{i}]") for i, v in enumerate(seq))


@dataclass(frozen=True)
class Threat:
    """A SAM site (radar + launchers), possibly moving, changing range or popping up.

    Parameters
    ----------
    position : tuple of float
        ``(x, y, z)`` of the radar at ``t = 0`` [km].
    range : float
        Nominal range of the missile ``R_{s,m,l}`` (eq. 5.2.2) [km]; >= 0.
    strength : float
        Radar strength ``s_i`` of the exposure cost ``s_i / d^4`` (eq. 3.3.21); >= 0.
    kind : str
        ``"short"``, ``"medium"`` or ``"long"``; derived from the range when omitted.
    velocity : tuple of float
        Constant velocity of the site ``(vx, vy, vz)`` [km/s] (the moving threat of 5.7).
    range_schedule : tuple of (float, float)
        Piecewise-linear range ``((t0, R0), (t1, R1), ...)`` [s, km], sorted by time;
        held constant outside the first/last knot.  Empty: the range is constant.
    active_from : float
        Time the site switches on [s] (pop-up threats, ch. 7); 0 means from the start.
    name : str
        Optional label.
    """

    position: tuple[float, float, float]
    range: float
    strength: float = 1.0
    kind: str = ""
    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    range_schedule: tuple[tuple[float, float], ...] = ()
    active_from: float = 0.0
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", _point(self.position, "position"))
        object.__setattr__(self, "range", _finite(self.range, "range"))
        object.__setattr__(self, "strength", _finite(self.strength, "strength"))
        object.__setattr__(self, "velocity", _point(self.velocity, "velocity"))
        object.__setattr__(self, "active_from", _finite(self.active_from, "active_from"))
        sched = tuple(
            (_finite(k[0], f"range_schedule[{i}][0]"), _finite(k[1], f"range_schedule[{i}][1]"))
            for i, k in enumerate(self.range_schedule)
        )
        object.__setattr__(self, "range_schedule", sched)
        if self.range < 0:
            raise ScenarioError(f"must be >= 0 [km], got {self.range}", "range")
        if self.strength < 0:
            raise ScenarioError(f"must be >= 0, got {self.strength}", "strength")
        for i, (t, r) in enumerate(sched):
            if r < 0:
                raise ScenarioError(f"range must be >= 0 [km], got {r}", f"range_schedule[{i}]")
            if i and t <= sched[i - 1][0]:
                raise ScenarioError("knot times must increase strictly [s]", f"range_schedule[{i}]")
        kind = self.kind or threat_kind(self.range)
        if kind not in KINDS:
            raise ScenarioError(f"must be one of {KINDS}, got {kind!r}", "kind")
        object.__setattr__(self, "kind", kind)

    @property
    def xy(self) -> tuple[float, float]:
        """Horizontal position at ``t = 0`` [km]."""
        return self.position[:2]

    @property
    def is_time_varying(self) -> bool:
        """True when the site moves, changes range or pops up."""
        return any(self.velocity) or bool(self.range_schedule) or self.active_from > 0

    def position_at(self, t: float = 0.0) -> np.ndarray:
        """Position at time ``t`` [s] -> ``(3,)`` [km]."""
        return np.asarray(self.position) + t * np.asarray(self.velocity)

    def range_at(self, t: float = 0.0) -> float:
        """Nominal range at time ``t`` [s] -> [km] (interpolated in ``range_schedule``)."""
        if not self.range_schedule:
            return self.range
        ts, rs = zip(*self.range_schedule)
        return float(np.interp(t, ts, rs))

    def is_active(self, t: float = 0.0) -> bool:
        """Whether the site is switched on at time ``t`` [s]."""
        return t >= self.active_from

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"position": list(self.position), "range": self.range}
        if self.strength != 1.0:
            d["strength"] = self.strength
        d["kind"] = self.kind
        if any(self.velocity):
            d["velocity"] = list(self.velocity)
        if self.range_schedule:
            d["range_schedule"] = [list(k) for k in self.range_schedule]
        if self.active_from:
            d["active_from"] = self.active_from
        if self.name:
            d["name"] = self.name
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "Threat":
        return cls(**_known(cls, d))


@dataclass(frozen=True)
class Area:
    """Rectangular operational area with an altitude band.

    Parameters
    ----------
    xmin, xmax, ymin, ymax : float
        Horizontal extent [km]; ``xmax > xmin`` and ``ymax > ymin``.
    zmin, zmax : float
        Altitude band [km]; ``zmax >= zmin``.

    >>> Area(0, 200, 0, 200).contains((20, 20, 2))
    True
    """

    xmin: float = 0.0
    xmax: float = 200.0
    ymin: float = 0.0
    ymax: float = 200.0
    zmin: float = 0.0
    zmax: float = 20.0

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, _finite(getattr(self, f.name), f.name))
        if not self.xmax > self.xmin:
            raise ScenarioError(f"empty area: xmax ({self.xmax}) must exceed xmin ({self.xmin}) [km]", "xmax")
        if not self.ymax > self.ymin:
            raise ScenarioError(f"empty area: ymax ({self.ymax}) must exceed ymin ({self.ymin}) [km]", "ymax")
        if not self.zmax >= self.zmin:
            raise ScenarioError(f"empty altitude band: zmax ({self.zmax}) < zmin ({self.zmin}) [km]", "zmax")

    @property
    def width(self) -> float:
        """Extent along x [km]."""
        return self.xmax - self.xmin

    @property
    def height(self) -> float:
        """Extent along y [km]."""
        return self.ymax - self.ymin

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` [km] (shapely order)."""
        return (self.xmin, self.ymin, self.xmax, self.ymax)

    def contains(self, p: Sequence[float], *, check_altitude: bool = True) -> bool:
        """Whether point ``p`` = ``(x, y[, z])`` [km] lies in the area (borders included)."""
        ok = self.xmin <= p[0] <= self.xmax and self.ymin <= p[1] <= self.ymax
        if check_altitude and len(p) > 2:
            ok = ok and self.zmin <= p[2] <= self.zmax
        return bool(ok)

    def to_dict(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "Area":
        return cls(**_known(cls, d))


@dataclass(frozen=True)
class Vehicle:
    """A UAV: mission (start, goal, targets) and point-mass limits.

    Parameters
    ----------
    start, goal : tuple of float
        ``(x, y, z)`` [km].
    targets : tuple of points
        Intermediate points to visit in order [km] (5.4, ch. 7).
    v_min, v_max : float
        Speed limits [m/s] (thesis 100-300 m/s, 6.6.1 and Table 4.1).
    a_max : float
        Acceleration limit [m/s^2] (thesis 10 m/s^2).
    turn_rate_max : float or None
        Heading-rate limit [rad/s]; ``None`` means limited by ``a_max / v`` only.
    speed : float
        Initial speed [m/s].
    heading : float
        Initial heading from the +x axis [rad].
    name : str
        Label, e.g. ``"UAV1"``.
    role : str
        Free label for the vehicle class (``"recognition"``, ``"attack"`` in ch. 7).
    """

    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    targets: tuple[tuple[float, float, float], ...] = ()
    v_min: float = 100.0
    v_max: float = 300.0
    a_max: float = 10.0
    turn_rate_max: float | None = None
    speed: float = 200.0
    heading: float = 0.0
    name: str = ""
    role: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", _point(self.start, "start"))
        object.__setattr__(self, "goal", _point(self.goal, "goal"))
        object.__setattr__(
            self, "targets", tuple(_point(p, f"targets[{i}]") for i, p in enumerate(self.targets))
        )
        for name in ("v_min", "v_max", "a_max", "speed", "heading"):
            object.__setattr__(self, name, _finite(getattr(self, name), name))
        if self.turn_rate_max is not None:
            object.__setattr__(self, "turn_rate_max", _finite(self.turn_rate_max, "turn_rate_max"))
            if self.turn_rate_max <= 0:
                raise ScenarioError(f"must be > 0 [rad/s], got {self.turn_rate_max}", "turn_rate_max")
        if self.v_min < 0:
            raise ScenarioError(f"must be >= 0 [m/s], got {self.v_min}", "v_min")
        if self.v_max < self.v_min:
            raise ScenarioError(f"v_max ({self.v_max}) must be >= v_min ({self.v_min}) [m/s]", "v_max")
        if self.a_max <= 0:
            raise ScenarioError(f"must be > 0 [m/s^2], got {self.a_max}", "a_max")
        if not self.v_min <= self.speed <= self.v_max:
            raise ScenarioError(
                f"initial speed {self.speed} outside [v_min, v_max] = [{self.v_min}, {self.v_max}] [m/s]",
                "speed",
            )

    @property
    def waypoints(self) -> tuple[tuple[float, float, float], ...]:
        """start, targets..., goal [km]."""
        return (self.start, *self.targets, self.goal)

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"start": list(self.start), "goal": list(self.goal)}
        if self.targets:
            d["targets"] = [list(p) for p in self.targets]
        for f in fields(self):
            if f.name in ("start", "goal", "targets"):
                continue
            v = getattr(self, f.name)
            if v != f.default and v is not None:
                d[f.name] = v
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "Vehicle":
        return cls(**_known(cls, d))


@dataclass(frozen=True)
class ThreatArrays:
    """The active threats of a scenario at one instant, as arrays (for vectorised models).

    Attributes
    ----------
    positions : ndarray, shape (M, 3)
        [km].
    ranges : ndarray, shape (M,)
        [km].
    strengths : ndarray, shape (M,)
    index : ndarray of int, shape (M,)
        Index of each row in ``Scenario.threats``.
    """

    positions: np.ndarray
    ranges: np.ndarray
    strengths: np.ndarray
    index: np.ndarray

    def __len__(self) -> int:
        return len(self.ranges)

    @classmethod
    def from_threats(cls, threats: Iterable[Threat], t: float = 0.0) -> "ThreatArrays":
        """Arrays of the threats active at time ``t`` [s]."""
        rows = [(i, th) for i, th in enumerate(threats) if th.is_active(t)]
        if not rows:
            z = np.zeros(0)
            return cls(np.zeros((0, 3)), z, z.copy(), np.zeros(0, dtype=int))
        return cls(
            positions=np.array([th.position_at(t) for _, th in rows], dtype=float),
            ranges=np.array([th.range_at(t) for _, th in rows], dtype=float),
            strengths=np.array([th.strength for _, th in rows], dtype=float),
            index=np.array([i for i, _ in rows], dtype=int),
        )


@dataclass(frozen=True)
class Scenario:
    """Operational area, threats and vehicles.

    Parameters
    ----------
    area : Area
    threats : tuple of Threat
    vehicles : tuple of Vehicle
    name : str
    seed : int or None
        The seed a generated scenario came from (provenance).
    meta : dict
        Free, JSON-serialisable metadata (e.g. the generator's kind).
    """

    area: Area = field(default_factory=Area)
    threats: tuple[Threat, ...] = ()
    vehicles: tuple[Vehicle, ...] = ()
    name: str = ""
    seed: int | None = None
    meta: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "threats", tuple(self.threats))
        object.__setattr__(self, "vehicles", tuple(self.vehicles))
        object.__setattr__(self, "meta", dict(self.meta))
        self.validate()

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Scenario):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    def __hash__(self) -> int:
        return hash(json.dumps(self.to_dict(), sort_keys=True))

    # -- validation -------------------------------------------------------------------
    def validate(self) -> None:
        """Raise :class:`ScenarioError` naming the first offending field."""
        seen: dict[tuple[float, float, float], int] = {}
        for i, th in enumerate(self.threats):
            if not isinstance(th, Threat):
                raise ScenarioError(f"must be a Threat, got {type(th).__name__}", f"threats[{i}]")
            if th.position in seen:
                raise ScenarioError(
                    f"duplicate position {th.position} [km], also used by threats[{seen[th.position]}]",
                    f"threats[{i}].position",
                )
            seen[th.position] = i
        for i, v in enumerate(self.vehicles):
            if not isinstance(v, Vehicle):
                raise ScenarioError(f"must be a Vehicle, got {type(v).__name__}", f"vehicles[{i}]")
            for label, p in (("start", v.start), ("goal", v.goal)) + tuple(
                (f"targets[{k}]", q) for k, q in enumerate(v.targets)
            ):
                if not self.area.contains(p):
                    a = self.area
                    raise ScenarioError(
                        f"{p} lies outside the area x in [{a.xmin}, {a.xmax}], y in [{a.ymin}, {a.ymax}], "
                        f"z in [{a.zmin}, {a.zmax}] [km]",
                        f"vehicles[{i}].{label}",
                    )

    # -- views ------------------------------------------------------------------------
    def threat_arrays(self, t: float = 0.0) -> ThreatArrays:
        """Arrays of the threats active at time ``t`` [s]."""
        return ThreatArrays.from_threats(self.threats, t)

    @property
    def is_time_varying(self) -> bool:
        """True when any threat moves, changes range or pops up."""
        return any(th.is_time_varying for th in self.threats)

    def with_threats(self, threats: Iterable[Threat]) -> "Scenario":
        """A copy with other threats."""
        return replace(self, threats=tuple(threats))

    # -- (de)serialisation ------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """Plain dict (JSON and TOML serialisable)."""
        d: dict[str, Any] = {"format": "uavtraj-scenario/1"}
        if self.name:
            d["name"] = self.name
        if self.seed is not None:
            d["seed"] = self.seed
        d["area"] = self.area.to_dict()
        d["threats"] = [t.to_dict() for t in self.threats]
        d["vehicles"] = [v.to_dict() for v in self.vehicles]
        if self.meta:
            d["meta"] = dict(self.meta)
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "Scenario":
        """Inverse of :meth:`to_dict`; field errors name their place (``threats[2].range``)."""
        if not isinstance(d, Mapping):
            raise ScenarioError("a scenario must be a table/object at the top level")
        fmt = d.get("format", "uavtraj-scenario/1")
        if fmt != "uavtraj-scenario/1":
            raise ScenarioError(f"unknown format {fmt!r}; expected 'uavtraj-scenario/1'", "format")
        unknown = set(d) - {"format", "name", "seed", "area", "threats", "vehicles", "meta"}
        if unknown:
            raise ScenarioError(f"unknown keys {sorted(unknown)}")
        area = _nested(Area.from_dict, d.get("area", {}), "area")
        threats = [_nested(Threat.from_dict, t, f"threats[{i}]") for i, t in enumerate(d.get("threats", []))]
        vehicles = [_nested(Vehicle.from_dict, v, f"vehicles[{i}]") for i, v in enumerate(d.get("vehicles", []))]
        seed = d.get("seed")
        if seed is not None and not isinstance(seed, int):
            raise ScenarioError(f"must be an integer, got {seed!r}", "seed")
        return cls(area=area, threats=tuple(threats), vehicles=tuple(vehicles), name=str(d.get("name", "")),
                   seed=seed, meta=dict(d.get("meta", {})))


def _known(cls: type, d: Mapping[str, Any]) -> dict[str, Any]:
    if not isinstance(d, Mapping):
        raise ScenarioError(f"must be a table/object, got {type(d).__name__}")
    names = {f.name for f in fields(cls)}
    unknown = set(d) - names
    if unknown:
        raise ScenarioError(f"unknown keys {sorted(unknown)}; allowed: {sorted(names)}")
    return dict(d)


def _nested(builder, d: Any, where: str):
    try:
        return builder(d)
    except ScenarioError as e:
        inner = f"{where}.{e.field}" if e.field else where
        msg = str(e)[len(e.field) + 2:] if e.field else str(e)
        raise ScenarioError(msg, inner) from None
    except TypeError as e:  # missing required argument
        raise ScenarioError(str(e).split(".__init__() ")[-1], where) from None


# -- files ------------------------------------------------------------------------------
def load_scenario(path: str | Path) -> Scenario:
    """Read a scenario from a ``.toml`` or ``.json`` file.

    Raises
    ------
    ScenarioError
        Unreadable file, bad syntax or invalid content (the message names the field).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise ScenarioError(f"cannot read scenario file: {e.strerror}", str(path)) from None
    suffix = path.suffix.lower()
    try:
        if suffix == ".toml":
            data = tomllib.loads(text)
        elif suffix == ".json":
            data = json.loads(text)
        else:
            raise ScenarioError("unknown scenario format: use .toml or .json", str(path))
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as e:
        raise ScenarioError(f"syntax error: {e}", str(path)) from None
    return Scenario.from_dict(data)


def save_scenario(scenario: Scenario, path: str | Path) -> Path:
    """Write a scenario as ``.toml`` or ``.json`` (by suffix); the round trip is exact."""
    import tomli_w

    path = Path(path)
    d = scenario.to_dict()
    suffix = path.suffix.lower()
    if suffix == ".toml":
        text = tomli_w.dumps(d)
    elif suffix == ".json":
        text = json.dumps(d, indent=2) + "\n"
    else:
        raise ScenarioError("unknown scenario format: use .toml or .json", str(path))
    path.parent.mkdir(parents=True, exist_ok=True)
    from ._atomic import atomic_write

    atomic_write(path, text)  # a failed write leaves an existing file as it was
    return path


# -- seeded generators ------------------------------------------------------------------
COMPARISON_AREA = Area(0.0, 200.0, 0.0, 200.0, 0.0, 20.0)

_GENERATORS = {
    # kind: (ranges [km], thesis section)
    "comparison": ((7.0, 27.0), "6.6.1"),
    "dynamic": ((7.0, 25.0), "4.12"),
}


def random_scenario(kind: str = "comparison", seed: int = 0, *, keep_clear: bool = True) -> Scenario:
    """One random environment of thesis 6.6.1 (``"comparison"``) or 4.12 (``"dynamic"``).

    200 x 200 km area, 5-10 SAM sites uniformly placed, each of range 7 or 27 km (6.6.1)
    or 7 or 25 km (4.12) with equal probability, on the ground (z = 0); one UAV from
    (20, 20, 2) to (180, 180, 2) km with the limits 100-300 m/s and 10 m/s^2, initial
    speed 200 m/s heading at the goal.

    Parameters
    ----------
    kind : {"comparison", "dynamic"}
    seed : int
        Seed of ``numpy.random.default_rng``; the same seed gives the same scenario.
    keep_clear : bool
        Redraw a site whose nominal range would cover the start or the goal (the thesis
        does not say how it handled that case; a UAV born inside a SAM's range makes the
        comparison meaningless).

    Returns
    -------
    Scenario
    """
    if kind not in _GENERATORS:
        raise ScenarioError(f"unknown kind {kind!r}; use one of {sorted(_GENERATORS)}", "kind")
    if not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ScenarioError(f"must be a non-negative integer, got {seed!r}", "seed")
    ranges, section = _GENERATORS[kind]
    rng = np.random.default_rng(int(seed))
    area = COMPARISON_AREA
    start, goal = (20.0, 20.0, 2.0), (180.0, 180.0, 2.0)
    n = int(rng.integers(5, 11))
    threats: list[Threat] = []
    while len(threats) < n:
        r = float(rng.choice(ranges))
        x, y = (float(v) for v in rng.uniform([area.xmin, area.ymin], [area.xmax, area.ymax]))
        if keep_clear and min(math.dist((x, y), start[:2]), math.dist((x, y), goal[:2])) <= r:
            continue
        threats.append(Threat(position=(round(x, 6), round(y, 6), 0.0), range=r))
    heading = math.atan2(goal[1] - start[1], goal[0] - start[0])
    uav = Vehicle(start=start, goal=goal, v_min=100.0, v_max=300.0, a_max=10.0, speed=200.0,
                  heading=heading, name="UAV1")
    return Scenario(area=area, threats=tuple(threats), vehicles=(uav,), name=f"{kind}-{seed}", seed=int(seed),
                    meta={"generator": kind, "thesis_section": section})


def random_scenarios(kind: str = "comparison", n: int = 100, seed: int = 0) -> list[Scenario]:
    """``n`` independent scenarios; scenario ``i`` uses seed ``seed * 100_000 + i``.

    Scenario ``i`` does not depend on ``n``, so a study can be extended or split across
    workers and stay reproducible.
    """
    if n < 0:
        raise ScenarioError(f"must be >= 0, got {n}", "n")
    return [random_scenario(kind, seed * 100_000 + i) for i in range(n)]
