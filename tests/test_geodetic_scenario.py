"""Scenarios with an ``[origin]``: points given by latitude/longitude load to local km, save back as given.

The oracle of every km value is ``pyproj.Geod(ellps="WGS84").inv`` from the origin, through
``(d sin az, d cos az)`` (fixture ``geod_local``), never the module's own projection.
"""

from __future__ import annotations

import copy
import json
import tomllib
from dataclasses import replace

import numpy as np
import pytest

from uavtraj.cli import main
from uavtraj.errors import ScenarioError
from uavtraj.geodesy import Origin
from uavtraj.scenario import (Area, GeoPoint, Scenario, Threat, Vehicle, load_scenario, random_scenario,
                              save_scenario)

MM = 1e-6  # [km]

SOUTH = """\
[origin]
lat = -33.9
lon = 151.2
alt = 50.0

[area]
xmin = -100.0
xmax = 100.0
ymin = -100.0
ymax = 100.0

[[threats]]
lat = -33.7
lon = 151.4
alt = 550.0
range = 7.0

[[threats]]
position = [10.0, -20.0, 0.0]
range = 5.0

[[vehicles]]
start = {lat = -34.2, lon = 150.9, alt = 2050.0}
goal = [50.0, 50.0, 2.0]
targets = [{lat = -33.9, lon = 151.3}, [0.0, 10.0, 1.0], {lat = -33.6, lon = 151.0, alt = 1050.0}]
"""


@pytest.fixture
def south(tmp_path):
    p = tmp_path / "south.toml"
    p.write_text(SOUTH, encoding="utf-8")
    return p


def _km(geod_local, lat, lon, z):
    x, y = geod_local(-33.9, 151.2, lat, lon)
    return (float(x), float(y), z)


def test_geodetic_points_load_to_local_km(south, geod_local):
    sc = load_scenario(south)
    assert sc.origin == Origin(-33.9, 151.2, 50.0)
    np.testing.assert_allclose(sc.threats[0].position, _km(geod_local, -33.7, 151.4, 0.5), rtol=0, atol=MM)
    assert sc.threats[1].position == (10.0, -20.0, 0.0) and sc.threats[1].geo is None
    v = sc.vehicles[0]
    np.testing.assert_allclose(v.start, _km(geod_local, -34.2, 150.9, 2.0), rtol=0, atol=MM)
    assert v.goal == (50.0, 50.0, 2.0)
    np.testing.assert_allclose(v.targets[0], _km(geod_local, -33.9, 151.3, 0.0), rtol=0, atol=MM)
    assert v.targets[1] == (0.0, 10.0, 1.0)
    np.testing.assert_allclose(v.targets[2], _km(geod_local, -33.6, 151.0, 1.0), rtol=0, atol=MM)
    # 0.1 deg of longitude east at 33.9 deg S: about 9.25 km east, a few metres off the x axis
    assert 9.2 < v.targets[0][0] < 9.3 and abs(v.targets[0][1]) < 0.01
    # the planners' arrays are km
    assert sc.threat_arrays().positions.shape == (2, 3)


@pytest.mark.parametrize("suffix", [".toml", ".json"])
def test_saved_as_given_and_round_trips(south, tmp_path, suffix):
    sc = load_scenario(south)
    out = save_scenario(sc, tmp_path / f"out{suffix}")
    text = out.read_text(encoding="utf-8")
    d = tomllib.loads(text) if suffix == ".toml" else json.loads(text)
    assert d["origin"] == {"lat": -33.9, "lon": 151.2, "alt": 50.0}
    assert d["threats"][0] == {"lat": -33.7, "lon": 151.4, "alt": 550.0, "range": 7.0, "kind": "short"}
    assert d["threats"][1]["position"] == [10.0, -20.0, 0.0] and "lat" not in d["threats"][1]
    v = d["vehicles"][0]
    assert v["start"] == {"lat": -34.2, "lon": 150.9, "alt": 2050.0} and v["goal"] == [50.0, 50.0, 2.0]
    assert v["targets"] == [{"lat": -33.9, "lon": 151.3}, [0.0, 10.0, 1.0], {"lat": -33.6, "lon": 151.0, "alt": 1050.0}]
    again = load_scenario(out)
    assert again == sc and again.threats == sc.threats and again.vehicles == sc.vehicles
    assert Scenario.from_dict(sc.to_dict()) == sc
    assert save_scenario(again, tmp_path / f"out2{suffix}").read_bytes() == out.read_bytes()


def test_scenarios_without_origin_are_unchanged(tmp_path):
    sc = random_scenario("comparison", 5)
    assert sc.origin is None and "origin" not in sc.to_dict()
    a = save_scenario(sc, tmp_path / "a.toml")
    assert "origin" not in a.read_text() and "lat" not in a.read_text()
    b = save_scenario(load_scenario(a), tmp_path / "b.toml")
    assert a.read_bytes() == b.read_bytes() and load_scenario(b) == sc
    assert all(t.geo is None for t in sc.threats) and sc.vehicles[0].start_geo is None
    # the km form of the same place is a different scenario (it saves differently)
    g = Scenario(Area(-50, 50, -50, 50), (Threat((0.0, 0.0, 0.0), 5.0, geo=GeoPoint(10.0, 20.0)),),
                 origin=Origin(10.0, 20.0))
    assert g != replace(g, threats=(Threat((0.0, 0.0, 0.0), 5.0),))


def _bad(d, edit):
    d = copy.deepcopy(d)
    edit(d)
    with pytest.raises(ScenarioError) as e:
        Scenario.from_dict(d)
    return e.value


CASES = [
    (lambda d: d["threats"][0].update(lat=90.5), "threats[0].lat"),
    (lambda d: d["threats"][0].update(lat=-91.0), "threats[0].lat"),
    (lambda d: d["threats"][0].update(lon=180.01), "threats[0].lon"),
    (lambda d: d["threats"][0].update(lon=-200.0), "threats[0].lon"),
    (lambda d: d["threats"][0].update(lon="151.4"), "threats[0].lon"),
    (lambda d: d["threats"][0].update(position=[1.0, 2.0, 0.0]), "threats[0].position"),
    (lambda d: d["threats"][1].update(lat=-33.8, lon=151.1), "threats[1].position"),
    (lambda d: d["threats"][0].pop("lon"), "threats[0].lon"),
    (lambda d: d.pop("origin"), "threats[0].lat"),
    (lambda d: (d.pop("origin"), d["threats"].pop(0)), "vehicles[0].start.lat"),
    (lambda d: d["origin"].update(height=3.0), "origin"),
    (lambda d: d["origin"].update(lat=95.0), "origin.lat"),
    (lambda d: d["origin"].update(lon=-180.5), "origin.lon"),
    (lambda d: d["origin"].update(lat=89.95), "origin.lat"),
    (lambda d: d["origin"].pop("lat"), "origin.lat"),
    (lambda d: d.update(origin=[1.0, 2.0]), "origin"),
    (lambda d: d["vehicles"][0]["start"].update(lat=-90.5), "vehicles[0].start.lat"),
    (lambda d: d["vehicles"][0]["targets"][2].update(lon=181.0), "vehicles[0].targets[2].lon"),
    (lambda d: d["vehicles"][0]["targets"][0].update(x=1.0), "vehicles[0].targets[0]"),
    (lambda d: d["vehicles"][0]["start"].pop("lon"), "vehicles[0].start.lon"),
    (lambda d: d["vehicles"][0].update(start_geo={"lat": 1.0, "lon": 2.0}), "vehicles[0]"),
    (lambda d: d["threats"][0].update(geo={"lat": 1.0, "lon": 2.0}), "threats[0]"),
    (lambda d: d["vehicles"][0]["start"].update(lat=-36.0), "vehicles[0].start"),  # outside the area
]


@pytest.mark.parametrize("edit, field", CASES)
def test_errors_name_the_field(edit, field):
    e = _bad(tomllib.loads(SOUTH), edit)
    assert e.field == field and str(e).startswith(field + ": ") and "\n" not in str(e)


def test_unknown_origin_key_is_named_in_the_message():
    e = _bad(tomllib.loads(SOUTH), lambda d: d["origin"].update(height=3.0))
    assert "height" in str(e) and "unknown" in str(e)
    e = _bad(tomllib.loads(SOUTH), lambda d: d["threats"][0].update(lat=90.5))
    assert "90" in str(e) and "[deg]" in str(e)


def test_a_moved_point_must_drop_its_geodetic_form(south):
    sc = load_scenario(south)
    th = sc.threats[0]
    with pytest.raises(ScenarioError) as e:
        sc.with_threats([replace(th, position=(1.0, 1.0, 0.0)), sc.threats[1]])
    assert e.value.field == "threats[0].position"
    moved = sc.with_threats([replace(th, position=(1.0, 1.0, 0.0), geo=None), sc.threats[1]])
    assert moved.to_dict()["threats"][0]["position"] == [1.0, 1.0, 0.0]
    with pytest.raises(ScenarioError) as e:
        replace(sc, origin=None)
    assert e.value.field == "threats[0].lat"
    v = sc.vehicles[0]
    with pytest.raises(ScenarioError) as e:
        replace(sc, vehicles=(replace(v, start=(0.0, 0.0, 2.0)),))
    assert e.value.field == "vehicles[0].start"
    with pytest.raises(ScenarioError) as e:
        Vehicle((0, 0, 0), (1, 1, 0), targets=((0, 0, 0),), targets_geo=(None, None))
    assert e.value.field == "targets_geo"


def test_cli_validate_shows_the_origin(south, capsys):
    assert main(["scenario", "validate", str(south)]) == 0
    out = capsys.readouterr().out
    assert "valid (2 threats, 1 vehicle" in out and "origin -33.9, 151.2 deg, 50 m" in out
    d = tomllib.loads(SOUTH)
    d["threats"][0]["lat"] = 99.0
    bad = south.with_name("bad.json")
    bad.write_text(json.dumps(d))
    assert main(["scenario", "validate", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "threats[0].lat" in err and len(err.strip().splitlines()) == 1
