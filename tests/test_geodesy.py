"""The local frame of ``uavtraj.geodesy`` against geodesics computed independently by ``pyproj.Geod``.

The azimuthal equidistant projection keeps the geodesic distance ``d`` and azimuth ``az``
from its centre: a point must land at ``(d sin az, d cos az)``.  ``Geod.inv`` / ``Geod.fwd``
(Karney's geodesic algorithms, no projection) give ``d`` and ``az``.
"""

from __future__ import annotations

import numpy as np
import pytest
from pyproj import Geod

from uavtraj.errors import ScenarioError
from uavtraj.geodesy import LocalFrame, Origin, parse_origin

GEOD = Geod(ellps="WGS84")
#: Northern and southern hemispheres, both sides of the antimeridian, the equator, the far north.
ORIGINS = [(52.62, -1.12, 120.0), (-33.9, 151.2, 50.0), (0.0, 179.6, 0.0), (-45.0, -179.8, 10.0),
           (70.0, 20.0, -5.0), (-12.5, -77.0, 3000.0)]
MM = 1e-6  # 1 mm [km]


def _ring(lat0: float, lon0: float):
    """Points 0.5 to 300 km from the origin on 16 azimuths, by ``Geod.fwd``: lon, lat [deg], az [deg], d [m]."""
    az, d = np.meshgrid(np.arange(0.0, 360.0, 22.5) - 180.0 + 7.3, [500.0, 25e3, 120e3, 300e3])
    az, d = az.ravel(), d.ravel()
    lon, lat, _ = GEOD.fwd(np.full(az.shape, lon0), np.full(az.shape, lat0), az, d)
    return np.asarray(lon), np.asarray(lat), az, d


@pytest.mark.parametrize("origin", ORIGINS)
def test_to_local_keeps_geodesic_distance_and_azimuth(origin, geod_local):
    lat0, lon0, alt0 = origin
    lon, lat, az, d = _ring(lat0, lon0)
    x, y, z = LocalFrame(Origin(*origin)).to_local(lat, lon)
    a = np.radians(az)
    np.testing.assert_allclose(x, d * np.sin(a) / 1000.0, rtol=0, atol=MM)
    np.testing.assert_allclose(y, d * np.cos(a) / 1000.0, rtol=0, atol=MM)
    np.testing.assert_array_equal(z, 0.0)
    # the same through Geod.inv from the origin (the oracle of the scenario tests)
    xo, yo = geod_local(lat0, lon0, lat, lon)
    np.testing.assert_allclose(x, xo, rtol=0, atol=MM)
    np.testing.assert_allclose(y, yo, rtol=0, atol=MM)
    assert np.max(np.hypot(x, y)) == pytest.approx(300.0, abs=MM)


@pytest.mark.parametrize("origin", ORIGINS)
def test_to_geodetic_agrees_with_geod_fwd(origin):
    lat0, lon0, alt0 = origin
    _, _, az, d = _ring(lat0, lon0)
    a = np.radians(az)
    x, y, zk = d * np.sin(a) / 1000.0, d * np.cos(a) / 1000.0, np.linspace(-0.5, 8.0, az.size)
    lat, lon, alt = LocalFrame(Origin(*origin)).to_geodetic(x, y, zk)
    flon, flat, _ = GEOD.fwd(np.full(az.shape, lon0), np.full(az.shape, lat0), az, d)
    _, _, gap = GEOD.inv(lon, lat, flon, flat)  # [m] between our point and Geod's
    assert np.max(gap) < 1e-3
    np.testing.assert_allclose(alt, alt0 + 1000.0 * zk, rtol=0, atol=1e-9)


@pytest.mark.parametrize("origin", ORIGINS)
def test_round_trip_lat_lon_km_lat_lon(origin):
    lat0, lon0, alt0 = origin
    lon, lat, _, _ = _ring(lat0, lon0)
    alt = alt0 + np.linspace(0.0, 4000.0, lat.size)
    fr = LocalFrame(Origin(*origin))
    x, y, z = fr.to_local(lat, lon, alt)
    np.testing.assert_allclose(z, (alt - alt0) / 1000.0, rtol=0, atol=1e-12)
    la, lo, al = fr.to_geodetic(x, y, z)
    np.testing.assert_allclose(la, lat, rtol=0, atol=1e-9)
    dlon = (lo - lon + 180.0) % 360.0 - 180.0  # the same meridian on either side of +-180
    np.testing.assert_allclose(dlon, 0.0, rtol=0, atol=1e-9)
    np.testing.assert_allclose(al, alt, rtol=0, atol=1e-6)


def test_origin_is_local_zero_and_checks_its_fields():
    fr = Origin(-33.9, 151.2, 50.0).frame
    x, y, z = fr.to_local(-33.9, 151.2, 50.0)
    assert (float(x), float(y), float(z)) == (0.0, 0.0, 0.0)
    assert Origin.from_dict(Origin(1.0, 2.0, 3.0).to_dict()) == Origin(1.0, 2.0, 3.0)
    assert parse_origin("52.62, -1.12, 120") == Origin(52.62, -1.12, 120.0)
    for bad in ({"lat": 91.0, "lon": 0.0}, {"lat": 0.0, "lon": 181.0}, {"lat": 0.0}, {"lat": 0, "lon": 0, "h": 1}):
        with pytest.raises(ScenarioError):
            Origin.from_dict(bad)
    with pytest.raises(ScenarioError):
        fr.to_local(95.0, 0.0)
