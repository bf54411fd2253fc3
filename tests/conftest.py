"""Shared fixtures: an isolated result cache, a headless backend, deterministic hypothesis."""

from __future__ import annotations

import os

import matplotlib
import pytest
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")

# Deterministic property tests (CI reruns see the same examples); no deadline on a shared machine.
settings.register_profile("uavtraj", derandomize=True, deadline=None, max_examples=150,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "uavtraj"))


@pytest.fixture(autouse=True, scope="session")
def _isolated_cache(tmp_path_factory):
    """Keep the reproduction cache of the test run out of the user's cache.

    ``UAVTRAJ_TEST_CACHE`` names the directory to use instead of a fresh temporary one:
    ``make test`` shares it with its quick book build, so a target the tests computed is not
    computed again for the book (entries are keyed by the code they depend on).
    """
    old = os.environ.get("UAVTRAJ_CACHE")
    os.environ["UAVTRAJ_CACHE"] = os.environ.get("UAVTRAJ_TEST_CACHE") or str(tmp_path_factory.mktemp("uavtraj-cache"))
    yield
    if old is None:
        os.environ.pop("UAVTRAJ_CACHE", None)
    else:
        os.environ["UAVTRAJ_CACHE"] = old


@pytest.fixture
def rng():
    """A seeded generator for tests that need random data."""
    import numpy as np

    return np.random.default_rng(20261213)


def _geod_local(lat0: float, lon0: float, lat, lon):
    """Oracle of the local frame: ``(d sin az, d cos az)`` [km] from ``pyproj.Geod(ellps="WGS84").inv``.

    The azimuthal equidistant frame keeps the geodesic distance ``d`` and azimuth ``az`` from
    its centre, so this is where a point must land, computed without any projection.
    """
    import numpy as np
    from pyproj import Geod

    lat, lon = np.broadcast_arrays(np.asarray(lat, dtype=float), np.asarray(lon, dtype=float))
    az, _, d = Geod(ellps="WGS84").inv(np.full(lat.shape, lon0), np.full(lat.shape, lat0), lon, lat)
    a = np.radians(az)
    return np.asarray(d) * np.sin(a) / 1000.0, np.asarray(d) * np.cos(a) / 1000.0


@pytest.fixture
def geod_local():
    """The local-frame oracle ``f(lat0, lon0, lat, lon) -> (x, y)`` [km] (see :func:`_geod_local`)."""
    return _geod_local


#: A small geodetic scenario (60 x 60 km around a point in England): one threat and one UAV
#: given by latitude/longitude, one threat in km.  Small enough for every planner command.
GEO_TOML = """\
name = "geo-small"

[origin]
lat = 52.62
lon = -1.12
alt = 120.0

[area]
xmin = -30.0
xmax = 30.0
ymin = -30.0
ymax = 30.0
zmin = 0.0
zmax = 10.0

[[threats]]
lat = 52.66
lon = -1.10
range = 5.0
name = "SAM-A"

[[threats]]
position = [0.0, -20.0, 0.0]
range = 3.0

[[vehicles]]
start = {lat = 52.62, lon = -1.40, alt = 2120.0}
goal = {lat = 52.62, lon = -0.84, alt = 2120.0}
name = "UAV1"
"""


@pytest.fixture
def geo_scenario(tmp_path):
    """``(path, expected)``: :data:`GEO_TOML` written to a file, and its points in km by the Geod oracle.

    ``expected`` holds ``origin`` (the table), ``threats`` (positions [km]) and ``start``,
    ``goal`` ([km], z = (2120 - 120) m = 2 km).
    """
    path = tmp_path / "geo.toml"
    path.write_text(GEO_TOML, encoding="utf-8")
    o = (52.62, -1.12)

    def km(lat, lon, z=0.0):
        x, y = _geod_local(*o, lat, lon)
        return [float(x), float(y), z]

    expected = {"origin": {"lat": 52.62, "lon": -1.12, "alt": 120.0},
                "threats": [km(52.66, -1.10), [0.0, -20.0, 0.0]],
                "start": km(52.62, -1.40, 2.0), "goal": km(52.62, -0.84, 2.0)}
    return path, expected
