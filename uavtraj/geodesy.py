"""Geodetic origin and the local planning frame: WGS-84 latitude/longitude <-> local km.

The planners work in a flat local frame in kilometres.  A scenario (or a plan) anchored at
an :class:`Origin` maps to the Earth through the azimuthal equidistant projection centred on
the origin (``+proj=aeqd +lat_0=LAT +lon_0=LON +datum=WGS84``): the origin is local
``(0, 0)``, ``x`` points east and ``y`` north [km], and ``z`` is the height above the
origin's altitude [km].  Distances and bearings from the origin are exact geodesics on the
WGS-84 ellipsoid; away from the origin the frame's scale error grows with the square of the
distance (about 0.04 % at 300 km).

Examples
--------
>>> frame = LocalFrame(Origin(lat=52.62, lon=-1.12, alt=120.0))
>>> x, y, z = frame.to_local(52.62, -1.12, 120.0)
>>> float(x), float(y), float(z)
(0.0, 0.0, 0.0)
>>> lat, lon, alt = frame.to_geodetic(10.0, 0.0, 0.5)
>>> round(float(lat), 6), round(float(alt), 3)
(52.619908, 620.0)
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Mapping

import numpy as np

from .errors import ScenarioError

__all__ = ["Origin", "LocalFrame", "parse_origin"]


def _finite(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(float(value)):
        raise ScenarioError(f"{name} must be a finite number, got {value!r}")
    return float(value)


def check_lat_lon(lat: Any, lon: Any, where: str) -> tuple[float, float]:
    """Validate one latitude/longitude pair [deg]; errors name the field ``where``."""
    la = _finite(lat, f"{where}.lat")
    lo = _finite(lon, f"{where}.lon")
    if not -90.0 <= la <= 90.0:
        raise ScenarioError(f"{where}.lat = {la:g} is outside [-90, 90] degrees")
    if not -180.0 <= lo <= 180.0:
        raise ScenarioError(f"{where}.lon = {lo:g} is outside [-180, 180] degrees")
    return la, lo


@dataclass(frozen=True)
class Origin:
    """Geodetic anchor of a local frame.

    Parameters
    ----------
    lat, lon : float
        WGS-84 latitude in [-90, 90] and longitude in [-180, 180] [deg].
    alt : float
        Altitude of the origin [m above mean sea level]; local ``z = 0`` [km] is this height.
    """

    lat: float
    lon: float
    alt: float = 0.0

    def __post_init__(self) -> None:
        la, lo = check_lat_lon(self.lat, self.lon, "origin")
        object.__setattr__(self, "lat", la)
        object.__setattr__(self, "lon", lo)
        object.__setattr__(self, "alt", _finite(self.alt, "origin.alt"))
        if abs(la) > 89.9:
            raise ScenarioError(f"origin.lat = {la:g}: a local frame at a pole is not supported (|lat| <= 89.9)")

    def to_dict(self) -> dict[str, float]:
        """``{"lat", "lon", "alt"}`` [deg, deg, m]: the form of a scenario's ``[origin]`` table."""
        return {"lat": self.lat, "lon": self.lon, "alt": self.alt}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "Origin":
        """Build from ``{"lat", "lon"[, "alt"]}``; unknown keys are an error naming them."""
        if not isinstance(d, Mapping):
            raise ScenarioError(f"origin must be a table with lat, lon and alt, got {type(d).__name__}")
        unknown = sorted(set(d) - {"lat", "lon", "alt"})
        if unknown:
            raise ScenarioError(f"origin: unknown key(s) {', '.join(unknown)} (expected lat, lon, alt)")
        missing = [k for k in ("lat", "lon") if k not in d]
        if missing:
            raise ScenarioError(f"origin: missing {' and '.join(missing)}")
        return cls(d["lat"], d["lon"], d.get("alt", 0.0))

    @property
    def frame(self) -> "LocalFrame":
        """The local frame anchored here."""
        return LocalFrame(self)


def parse_origin(text: str) -> Origin:
    """Parse ``"LAT,LON[,ALT_M]"`` (the CLI's ``--origin``) into an :class:`Origin`."""
    parts = [p.strip() for p in str(text).split(",")]
    if len(parts) not in (2, 3):
        raise ScenarioError(f"--origin must be LAT,LON[,ALT_M], got {text!r}")
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise ScenarioError(f"--origin must be LAT,LON[,ALT_M] numbers, got {text!r}") from None
    return Origin(*vals)


@lru_cache(maxsize=32)
def _transformers(lat: float, lon: float) -> tuple[Any, Any]:
    from pyproj import Transformer

    aeqd = f"+proj=aeqd +lat_0={lat!r} +lon_0={lon!r} +datum=WGS84 +units=m +no_defs"
    fwd = Transformer.from_crs("EPSG:4326", aeqd, always_xy=True)
    inv = Transformer.from_crs(aeqd, "EPSG:4326", always_xy=True)
    return fwd, inv


class LocalFrame:
    """Azimuthal equidistant frame centred on an :class:`Origin` (x east, y north, z up [km])."""

    def __init__(self, origin: Origin) -> None:
        if not isinstance(origin, Origin):
            raise TypeError(f"LocalFrame needs an Origin, got {type(origin).__name__}")
        self.origin = origin

    def __repr__(self) -> str:
        return f"LocalFrame({self.origin!r})"

    def to_local(self, lat: Any, lon: Any, alt: Any = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Latitude, longitude [deg] and altitude [m AMSL] -> local x, y, z [km].

        ``alt=None`` puts the points at the origin's altitude (``z = 0``).  Scalars give
        0-d arrays.  Raises :class:`~uavtraj.errors.ScenarioError` for a latitude outside
        [-90, 90] or a longitude outside [-180, 180].
        """
        la = np.asarray(lat, dtype=float)
        lo = np.asarray(lon, dtype=float)
        if not (np.all(np.isfinite(la)) and np.all(np.isfinite(lo))):
            raise ScenarioError("latitude/longitude must be finite")
        if np.any(np.abs(la) > 90.0) or np.any(np.abs(lo) > 180.0):
            raise ScenarioError("latitude outside [-90, 90] or longitude outside [-180, 180] degrees")
        fwd, _ = _transformers(self.origin.lat, self.origin.lon)
        x, y = fwd.transform(lo, la)
        h = np.zeros_like(la) if alt is None else np.asarray(alt, dtype=float) - self.origin.alt
        return np.asarray(x) / 1000.0, np.asarray(y) / 1000.0, np.broadcast_to(h / 1000.0, np.shape(x)).copy()

    def to_geodetic(self, x: Any, y: Any, z: Any = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Local x, y, z [km] -> latitude, longitude [deg] and altitude [m AMSL].

        ``z=None`` gives the origin's altitude.
        """
        xm = np.asarray(x, dtype=float) * 1000.0
        ym = np.asarray(y, dtype=float) * 1000.0
        if not (np.all(np.isfinite(xm)) and np.all(np.isfinite(ym))):
            raise ScenarioError("local coordinates must be finite")
        _, inv = _transformers(self.origin.lat, self.origin.lon)
        lo, la = inv.transform(xm, ym)
        zz = np.zeros_like(xm) if z is None else np.asarray(z, dtype=float)
        alt = self.origin.alt + 1000.0 * np.broadcast_to(zz, np.shape(xm))
        return np.asarray(la), np.asarray(lo), np.asarray(alt, dtype=float).copy()
