"""The uavtraj command: happy paths, and bad input -> one line on stderr, exit 2."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

from uavtraj.cli import main
from uavtraj.scenario import load_scenario, random_scenario, save_scenario


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_random_validate_and_risk_map(tmp_path, capsys):
    f = tmp_path / "s.toml"
    code, out, _ = run(capsys, "scenario", "random", "--kind", "dynamic", "--seed", "5", "-o", str(f))
    assert code == 0 and "wrote" in out
    assert load_scenario(f) == random_scenario("dynamic", 5)
    code, out, _ = run(capsys, "scenario", "validate", str(f))
    assert code == 0 and "valid" in out
    png = tmp_path / "r.png"
    code, _, _ = run(capsys, "risk-map", str(f), "-o", str(png), "--resolution", "40")
    assert code == 0 and png.read_bytes()[:4] == b"\x89PNG"


def test_reproduce_list_and_json(tmp_path, capsys):
    code, out, _ = run(capsys, "reproduce", "--list")
    assert code == 0 and "fig-5.1" in out and "fig-5.3" in out
    code, out, _ = run(capsys, "reproduce", "fig-5.3", "--json", "--profile", "quick", "--out", str(tmp_path))
    js = json.loads(out)
    assert set(js) == {"target", "title", "rows", "notes", "status", "cause"}
    assert js["target"] == "fig-5.3" and js["status"] == "illustrative"
    assert (tmp_path / "fig-5.3.json").exists() and (tmp_path / "fig-5.3.png").exists()
    code, out, _ = run(capsys, "reproduce", "fig-5.1", "--profile", "quick")
    assert code == 0 and "status: illustrative" in out


def bad_file(tmp_path, mutate, suffix=".json"):
    d = random_scenario("comparison", 2).to_dict()
    mutate(d)
    p = tmp_path / f"bad{suffix}"
    p.write_text(json.dumps(d))
    return str(p)


@pytest.mark.parametrize("argv_factory,needle", [
    (lambda t: ["scenario", "validate", str(t / "missing.toml")], "cannot read"),
    (lambda t: ["scenario", "validate", bad_file(t, lambda d: d["threats"][0].update(range=-3.0))], "threats[0].range"),
    (lambda t: ["scenario", "validate", bad_file(t, lambda d: d["threats"][1].update(strength=-1.0))], "strength"),
    (lambda t: ["scenario", "validate", bad_file(t, lambda d: d["vehicles"][0].update(start=[-5, 0, 2]))], "start"),
    (lambda t: ["scenario", "validate", bad_file(t, lambda d: d["area"].update(xmax=-1))], "area.xmax"),
    (lambda t: ["scenario", "validate", bad_file(t, lambda d: d["threats"][1].update(position=d["threats"][0]["position"]))],
     "duplicate"),
    (lambda t: ["scenario", "random", "--seed", "-1", "-o", str(t / "x.toml")], "--seed"),
    (lambda t: ["scenario", "random", "--seed", "1", "-o", str(t / "x.yaml")], "unsupported file type"),
    (lambda t: ["scenario", "random", "--seed", "1", "-o", str(t / "no" / "dir" / "x.toml")], "does not exist"),
    (lambda t: ["scenario", "random", "--kind", "wrong", "--seed", "1", "-o", "x.toml"], "invalid choice"),
    (lambda t: ["reproduce", "fig-9.99"], "unknown target"),
    (lambda t: ["reproduce"], "TARGET"),
    (lambda t: ["reproduce", "fig-5.1", "--jobs", "2"], "--jobs goes with --all"),
    (lambda t: ["reproduce", "--all", "fig-5.1"], "--all takes no TARGET"),
    (lambda t: ["reproduce", "--all", "--jobs", "0"], "--jobs"),
    (lambda t: ["reproduce", "--all", "--force"], "--force"),
    (lambda t: ["risk-map", str(t / "missing.toml"), "-o", str(t / "r.png")], "cannot read"),
    (lambda t: ["frobnicate"], "invalid choice"),
    (lambda t: [], "usage"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv_factory, needle):
    code, out, err = run(capsys, *argv_factory(tmp_path))
    assert code == 2
    if needle != "usage":
        assert len(err.strip().splitlines()) == 1, err
    assert needle in err
    assert "Traceback" not in err


def test_reproduce_all_prints_one_line_per_target(tmp_path, capsys, monkeypatch):
    from uavtraj import reproduce

    monkeypatch.setenv("UAVTRAJ_CACHE", str(tmp_path))
    real = reproduce.compute_all
    monkeypatch.setattr(reproduce, "compute_all", lambda prof, **kw: real(prof, ids=["fig-5.1", "fig-5.2"], **kw))
    code, out, _ = run(capsys, "reproduce", "--all", "--jobs", "2", "--profile", "quick")
    assert code == 0
    lines = out.strip().splitlines()
    assert sorted(ln.split()[0] for ln in lines[:2]) == ["fig-5.1", "fig-5.2"] and "illustrative" in lines[0]
    assert lines[-1].startswith("2 computed") and "0 failed" in lines[-1]
    code, out, _ = run(capsys, "reproduce", "--all", "--profile", "quick")
    assert code == 0 and out.count("cached") == 3          # two lines and the summary


def test_console_script_exit_status(tmp_path):
    """The installed `uavtraj` entry point itself returns 2 without a traceback."""
    p = subprocess.run([sys.executable, "-m", "uavtraj.cli", "scenario", "validate", str(tmp_path / "nope.toml")],
                       capture_output=True, text=True)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "Traceback" not in p.stderr
    f = tmp_path / "ok.json"
    save_scenario(random_scenario("comparison", 3), f)
    p = subprocess.run([sys.executable, "-m", "uavtraj.cli", "scenario", "validate", str(f)], capture_output=True, text=True)
    assert p.returncode == 0


# -- plan JSON (CONTRIBUTING.md, "Plan JSON"): waypoints [km], threats and the origin -----------------------
def _check_context(js, expected):
    """``threats`` in km as the Geod oracle puts them, and the scenario's ``origin``."""
    assert js["origin"] == expected["origin"]
    assert [t["name"] for t in js["threats"]] == ["SAM-A", "threats[1]"]
    assert [t["range"] for t in js["threats"]] == [5.0, 3.0]
    for t, want in zip(js["threats"], expected["threats"]):
        assert t["position"] == pytest.approx(want, abs=1e-6)


def test_voronoi_json_has_the_plan_keys(geo_scenario, capsys):
    path, expected = geo_scenario
    code, out, _ = run(capsys, "voronoi", str(path), "--json")
    js = json.loads(out)
    assert code == 0 and {"method", "status", "risk", "length"} <= set(js)  # the keys it had stay
    _check_context(js, expected)
    W = js["waypoints"]
    assert len(W) >= 2 and all(len(p) == 3 for p in W)
    assert W[0] == pytest.approx(expected["start"], abs=1e-6) and W[-1] == pytest.approx(expected["goal"], abs=1e-6)


def test_milp_rhc_json_has_per_vehicle_waypoints(geo_scenario, tmp_path, capsys):
    path, expected = geo_scenario
    out = tmp_path / "r.json"
    code, _, _ = run(capsys, "milp", "rhc", str(path), "-o", str(out), "--max-time", "6", "--horizon", "3",
                     "--preset", "table-4.1", "--boundaries", "none", "--quiet")
    js = json.loads(out.read_text())
    assert code == 1 and js["status"] == "not_reached" and "waypoints" not in js
    _check_context(js, expected)
    (v,) = js["vehicles"]
    assert v["name"] == "UAV1" and v["keep"] == [] and {"x", "y", "t", "index"} <= set(v)
    assert len(v["waypoints"]) == len(v["t"]) >= 2 and all(len(p) == 2 for p in v["waypoints"])
    assert v["waypoints"] == [[x, y] for x, y in zip(v["x"], v["y"])]
    assert v["waypoints"][0] == pytest.approx(expected["start"][:2], abs=1e-6)


def test_milp_fixed_json_has_per_vehicle_waypoints(geo_scenario, tmp_path, capsys):
    path, expected = geo_scenario
    out = tmp_path / "f.json"
    run(capsys, "milp", "fixed", str(path), "-o", str(out), "-N", "6", "--dt", "10")
    js = json.loads(out.read_text())
    assert js["format"] == "uavtraj-milp-fixed/1" and js["status"] == "optimal"
    _check_context(js, expected)
    (v,) = js["vehicles"]
    assert v["name"] == "UAV1" and v["keep"] == [] and len(v["waypoints"]) == 7
    assert v["waypoints"] == [[x, y] for x, y in zip(v["x"], v["y"])]
    assert v["waypoints"][0] == pytest.approx(expected["start"][:2], abs=1e-6)


def test_plan_json_without_origin_has_no_origin_key(tmp_path, capsys):
    f = tmp_path / "s.toml"
    sc = random_scenario("comparison", 23)
    save_scenario(sc, f)
    code, out, _ = run(capsys, "voronoi", str(f), "--json")
    js = json.loads(out)
    assert code == 0 and "origin" not in js
    assert [t["position"] for t in js["threats"]] == [list(t.position) for t in sc.threats]
    assert [t["range"] for t in js["threats"]] == [t.range for t in sc.threats]


def test_coop_json_has_per_vehicle_waypoints(tmp_path, capsys):
    from uavtraj.geodesy import Origin
    from uavtraj.scenario import Area, Scenario, Threat, Vehicle

    vs = (Vehicle((10, 5, 2), (10, 5, 2), speed=200, heading=1.5707963267948966, name="R1", role="recognition"),
          Vehicle((35, 5, 2), (35, 5, 2), speed=200, heading=1.5707963267948966, name="A1", role="attack"))
    m = {"targets": [{"position": [20, 50], "present": True}], "trajectory": {"dt": 10.0, "horizon": 3},
         "path": {"n_fictitious": 8}, "t_max": 60.0, "seed": 3}
    sc = Scenario(Area(0, 70, 0, 70, 0, 10), (Threat((35, 35, 0), 7.0, name="S1"),), vs, meta={"coop": m},
                  origin=Origin(-12.5, -77.0, 3000.0))
    path = save_scenario(sc, tmp_path / "coop.toml")
    code, out, _ = run(capsys, "coop", str(path), "--json")
    js = json.loads(out)
    assert code == 1 and {"rows", "targets", "events", "completed"} <= set(js)
    assert js["origin"] == {"lat": -12.5, "lon": -77.0, "alt": 3000.0}
    assert js["threats"] == [{"name": "S1", "position": [35.0, 35.0, 0.0], "range": 7.0}]
    assert [v["name"] for v in js["vehicles"]] == ["R1", "A1"]
    for v, start in zip(js["vehicles"], ([10.0, 5.0], [35.0, 5.0])):
        assert v["keep"] == [] and len(v["waypoints"]) == 7  # 60 s in 10 s steps
        assert v["waypoints"][0] == start
        steps = [((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2) ** 0.5 for a, b in zip(v["waypoints"], v["waypoints"][1:])]
        # in km and in order: each 10 s step flies between v_min = 100 m/s and v_max = 300 m/s, the latter
        # up to the circumradius of the 16-sided speed polygon of the MILP, v_max / cos(pi / 16)
        assert all(1.0 - 1e-6 <= s <= 3.0 / math.cos(math.pi / 16) + 1e-6 for s in steps), steps


def test_every_planner_json_reads_as_a_plan_and_exports(geo_scenario, tmp_path, capsys):
    """The export's reader takes each planner command's output as it is, with the scenario's origin and threats;
    the GeoJSON map puts the first waypoint where ``Geod.fwd`` from the origin puts the scenario's start."""
    from pyproj import Geod

    from uavtraj.export.plan import load_plan
    from uavtraj.geodesy import Origin

    path, expected = geo_scenario
    outs = {}
    code, so, _ = run(capsys, "voronoi", str(path), "--json")
    outs["voronoi"] = so
    run(capsys, "probabilistic", str(path), "--step", "2", "-o", str(tmp_path / "p.json"))
    outs["probabilistic"] = (tmp_path / "p.json").read_text()
    run(capsys, "milp", "fixed", str(path), "-o", str(tmp_path / "f.json"), "-N", "6", "--dt", "10")
    outs["milp fixed"] = (tmp_path / "f.json").read_text()
    run(capsys, "milp", "rhc", str(path), "-o", str(tmp_path / "r.json"), "--max-time", "6", "--horizon", "3",
        "--preset", "table-4.1", "--boundaries", "none", "--quiet")
    outs["milp rhc"] = (tmp_path / "r.json").read_text()
    sx, sy = expected["start"][:2]
    az, d = math.degrees(math.atan2(sx, sy)), 1000.0 * math.hypot(sx, sy)
    lon0, lat0, _ = Geod(ellps="WGS84").fwd(-1.12, 52.62, az, d)
    for name, text in outs.items():
        f = tmp_path / f"{name.replace(' ', '-')}.json"
        f.write_text(text)
        plan = load_plan(f)
        assert plan.origin == Origin(52.62, -1.12, 120.0), name
        assert [(t.name, t.range) for t in plan.threats] == [("SAM-A", 5.0), ("threats[1]", 3.0)], name
        (p,) = plan.paths
        assert p.waypoints[0, :2] == pytest.approx([sx, sy], abs=1e-6), name
        code, _, err = run(capsys, "export", str(f), "--format", "geojson", "-o", str(tmp_path / f"{f.stem}.geojson"))
        assert code == 0, (name, err)
        feats = json.loads((tmp_path / f"{f.stem}.geojson").read_text())["features"]
        line = next(ft for ft in feats if ft["geometry"]["type"] == "LineString")
        lon, lat = line["geometry"]["coordinates"][0][:2]
        assert Geod(ellps="WGS84").inv(lon, lat, lon0, lat0)[2] < 1e-3, name  # [m]
    code, so, _ = run(capsys, "ocp", "two-radar", "--start", "0,0", "--goal", "20,0", "--radar", "5,5",
                      "--radar", "15,-5", "-n", "40", "--json", "--origin", "52.62,-1.12,120")
    f = tmp_path / "ocp.json"
    f.write_text(so)
    plan = load_plan(f)
    assert plan.origin == Origin(52.62, -1.12, 120.0) and plan.threats == () and len(plan.paths[0].waypoints) == 41
