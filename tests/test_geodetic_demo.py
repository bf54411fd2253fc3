"""The shipped geodetic demonstration scenario (``uavtraj/data/geodetic_demo.toml``, the book page
"From a plan to the autopilot"): it loads, its points sit where ``pyproj.Geod`` puts them, the
library's plan documents are the CLI's ``--json`` output, and its WPL missions read back with pymavlink."""

from __future__ import annotations

import json
from importlib.resources import as_file, files
from pathlib import Path

import numpy as np
import pytest
from pyproj import Geod

from uavtraj import load_scenario
from uavtraj.cli import main
from uavtraj.cli._plan import with_context
from uavtraj.cli.probabilistic import plan_item
from uavtraj.export import export_plan
from uavtraj.graph import voronoi_plan
from uavtraj.probabilistic.disc import plan as disc_plan

GEOD = Geod(ellps="WGS84")


@pytest.fixture(scope="module")
def demo_path():
    with as_file(files("uavtraj") / "data" / "geodetic_demo.toml") as p:
        yield str(p)


@pytest.fixture(scope="module")
def sc(demo_path):
    return load_scenario(demo_path)


def geod_local(origin, lat, lon):
    """(x, y) [km] of a point from the geodesic distance and azimuth from the origin (the aeqd definition)."""
    az, _, d = GEOD.inv(origin.lon, origin.lat, lon, lat)
    a = np.radians(az)
    return d * np.sin(a) / 1000.0, d * np.cos(a) / 1000.0


def geod_lat_lon(origin, x, y):
    """The inverse: latitude, longitude [deg] at distance hypot(x, y) [km] and azimuth atan2(x, y)."""
    lon, lat, _ = GEOD.fwd(origin.lon, origin.lat, np.degrees(np.arctan2(x, y)), 1000.0 * np.hypot(x, y))
    return lat, lon


def test_the_demo_is_geodetic_and_every_point_is_given_by_latitude_longitude(sc):
    assert sc.origin is not None and len(sc.threats) >= 5 and len(sc.vehicles) == 1
    assert all(t.geo is not None and t.name and t.range > 0 for t in sc.threats)
    v = sc.vehicles[0]
    assert v.start_geo is not None and v.goal_geo is not None
    for p in (v.start, v.goal):     # inside the area and its altitude band
        assert sc.area.contains(p)
    assert sc.area.width >= 100.0 and sc.area.height >= 80.0


def test_local_km_agree_with_pyproj_geod_to_a_millimetre(sc):
    o = sc.origin
    for t in sc.threats:
        x, y = geod_local(o, t.geo.lat, t.geo.lon)
        assert abs(t.position[0] - x) < 1e-6 and abs(t.position[1] - y) < 1e-6, t.name
        assert t.position[2] == 0.0
    v = sc.vehicles[0]
    for p, g in ((v.start, v.start_geo), (v.goal, v.goal_geo)):
        x, y = geod_local(o, g.lat, g.lon)
        assert abs(p[0] - x) < 1e-6 and abs(p[1] - y) < 1e-6
        assert p[2] == pytest.approx((g.alt - o.alt) / 1000.0, abs=1e-12)


def _cli_json(capsys, argv):
    capsys.readouterr()
    main(argv)
    return json.loads(capsys.readouterr().out)


def test_the_library_plans_are_the_cli_json(sc, demo_path, capsys):
    vor = with_context(voronoi_plan(sc, 0).to_json(), sc)
    cli = _cli_json(capsys, ["voronoi", demo_path, "--json"])
    assert np.allclose(vor["waypoints"], cli["waypoints"], rtol=0, atol=1e-12)
    assert vor["threats"] == cli["threats"] and vor["origin"] == cli["origin"] == sc.origin.to_dict()
    r = disc_plan(sc, 0)
    prob = plan_item(r.summary(), r, sc, 0, "2d")
    (cli,) = _cli_json(capsys, ["probabilistic", demo_path, "--json"])
    assert np.allclose(prob["waypoints"], cli["waypoints"], rtol=0, atol=1e-12)
    assert (prob["name"], prob["keep"], prob["threats"], prob["origin"]) == (
        cli["name"], cli["keep"], cli["threats"], cli["origin"])


def test_planned_and_exported_missions_read_back_with_pymavlink(sc, tmp_path):
    mavwp = pytest.importorskip("pymavlink.mavwp")
    o = sc.origin
    alt = 1000.0 * sc.vehicles[0].start[2]          # [m above home]
    r = disc_plan(sc, 0)
    docs = {"voronoi": with_context(voronoi_plan(sc, 0).to_json(), sc),
            "probabilistic": plan_item(r.summary(), r, sc, 0, "2d")}
    for name, doc in docs.items():
        kw = {} if name == "voronoi" else {"altitude_m": alt}     # the Voronoi path is 3-D, the disc search 2-D
        text, report = export_plan(doc, "mavlink-wpl", max_waypoints=30, **kw)
        f = tmp_path / f"{name}.waypoints"
        f.write_text(text)
        loader = mavwp.MAVWPLoader()
        n = loader.load(str(f))
        rep = report.paths[0]
        W = np.asarray(doc["waypoints"], dtype=float)
        assert n == rep.after + 1 <= 31 and rep.indices[0] == 0 and rep.indices[-1] == len(W) - 1
        home = loader.wp(0)
        assert (home.x, home.y, home.z) == pytest.approx((o.lat, o.lon, o.alt), abs=1e-9)
        for k in range(1, n):
            w = loader.wp(k)
            assert (w.frame, w.command) == (3, 16)
            lat, lon = geod_lat_lon(o, *W[rep.indices[k - 1], :2])
            assert w.x == pytest.approx(lat, abs=1e-8) and w.y == pytest.approx(lon, abs=1e-8)
            assert w.z == pytest.approx(alt, abs=1e-3)
        last, g = loader.wp(n - 1), sc.vehicles[0].goal_geo
        miss_m = GEOD.inv(last.y, last.x, g.lon, g.lat)[2]
        if name == "voronoi":                            # the graph path ends at the goal
            assert miss_m < 1e-3
        else:                                            # the disc search stops within its tolerance (2 km)
            assert miss_m <= 2000.0 + 1e-3


def test_the_readme_snippet_loads_and_is_part_of_the_shipped_scenario(sc, tmp_path):
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
    section = readme[readme.index("## Geodetic scenarios and export"):]
    snippet = section[section.index("```toml\n") + 8:section.index("```", section.index("```toml\n") + 8)]
    f = tmp_path / "snippet.toml"
    f.write_text(snippet, encoding="utf-8")
    small = load_scenario(f)
    assert small.origin == sc.origin and small.threats[0] == sc.threats[0]
    assert (small.vehicles[0].start, small.vehicles[0].goal) == (sc.vehicles[0].start, sc.vehicles[0].goal)
