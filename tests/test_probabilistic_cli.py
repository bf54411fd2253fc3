"""``uavtraj probabilistic``: happy paths (2D, 3D, constrained, team) and bad input -> exit 2."""

from __future__ import annotations

import json

import pytest

from uavtraj.cli import main
from uavtraj.scenario import Area, Scenario, Threat, Vehicle, random_scenario, save_scenario


@pytest.fixture
def scen(tmp_path):
    f = tmp_path / "s.toml"
    save_scenario(random_scenario("comparison", 23), f)
    return f


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("extra", [[], ["--mode", "3d", "--lines", "4"],
                                   ["--mode", "constrained", "--strategy", "HCCM", "--dt", "10"]])
def test_modes_print_json(scen, capsys, extra):
    code, out, err = run(capsys, "probabilistic", scen, "--threshold", "0.08", "--json", *extra)
    assert code == 0 and not err
    (s,) = json.loads(out)
    assert s["status"] == "reached" and s["distance"] > 226.0 and 0.0 <= s["average_risk"] <= s["peak_risk"] <= 1.0


def test_output_file_and_team(tmp_path, capsys):
    a = Vehicle((10.0, 50.0, 2.0), (90.0, 50.0, 2.0))
    b = Vehicle((90.0, 50.5, 2.0), (10.0, 50.5, 2.0))
    f = tmp_path / "team.json"
    save_scenario(Scenario(Area(0, 100, 0, 100, 0, 20), (Threat((50.0, 80.0, 0.0), 10.0),), (a, b)), f)
    out_file = tmp_path / "out.json"
    code, out, _ = run(capsys, "probabilistic", f, "-o", out_file, "--max-steps", "500")
    assert code == 0 and out.count("vehicle") == 2 and "wrote" in out
    res = json.loads(out_file.read_text())
    assert len(res) == 2 and all(r["status"] == "reached" for r in res)
    assert len(res[0]["waypoints_km"]) == res[0]["n_waypoints"] + 1
    # the plan-JSON keys: each item its own path [x, y] [km] (2D mode), name, keep, threats; no origin here
    assert [r["name"] for r in res] == ["vehicles[0]", "vehicles[1]"]
    assert res[0]["waypoints"] == [p[:2] for p in res[0]["waypoints_km"]] and res[0]["keep"] == []
    assert res[1]["threats"] == [{"name": "threats[0]", "position": [50.0, 80.0, 0.0], "range": 10.0}]
    assert all("origin" not in r for r in res)


@pytest.mark.parametrize("mode, dim", [("2d", 2), ("3d", 3)])
def test_plan_json_of_a_geodetic_scenario(geo_scenario, tmp_path, capsys, mode, dim):
    path, expected = geo_scenario
    out_file = tmp_path / "p.json"
    code, out, _ = run(capsys, "probabilistic", path, "--mode", mode, "--lines", "4", "--step", "2",
                       "-o", out_file, "--json")
    assert code == 0
    (full,), (summary,) = json.loads(out_file.read_text()), json.loads(out)
    for item in (full, summary):
        assert item["origin"] == expected["origin"] and item["name"] == "UAV1"
        for t, want in zip(item["threats"], expected["threats"]):
            assert t["position"] == pytest.approx(want, abs=1e-6)
        W = item["waypoints"]
        assert len(W) == item["n_waypoints"] + 1 and all(len(p) == dim for p in W)
        assert W[0] == pytest.approx(expected["start"][:dim], abs=1e-6)
        goal = expected["goal"][:2]
        assert ((W[-1][0] - goal[0]) ** 2 + (W[-1][1] - goal[1]) ** 2) ** 0.5 <= 2.0  # --tolerance 2 km
    assert full["waypoints"] == [p[:dim] for p in full["waypoints_km"]]


def test_keep_marks_the_waypoints_at_targets(tmp_path, capsys):
    """Two targets on the way: ``keep`` lists the waypoint that reached each, within the tolerance of it."""
    targets = ((30.0, 50.0, 2.0), (60.0, 50.0, 2.0))
    v = Vehicle((10.0, 50.0, 2.0), (90.0, 50.0, 2.0), targets=targets)
    f = tmp_path / "t.json"
    save_scenario(Scenario(Area(0, 100, 0, 100, 0, 20), (Threat((50.0, 90.0, 0.0), 5.0),), (v,)), f)
    out_file = tmp_path / "out.json"
    code, _, _ = run(capsys, "probabilistic", f, "-o", out_file, "--tolerance", "1.5")
    (r,) = json.loads(out_file.read_text())
    assert code == 0 and len(r["keep"]) == 2 and all(0 < k < len(r["waypoints"]) - 1 for k in r["keep"])
    for k, t in zip(r["keep"], targets):
        p = r["waypoints"][k]
        assert ((p[0] - t[0]) ** 2 + (p[1] - t[1]) ** 2) ** 0.5 <= 1.5
        q = r["waypoints"][k - 1]  # the waypoint before had not reached it
        assert ((q[0] - t[0]) ** 2 + (q[1] - t[1]) ** 2) ** 0.5 > 1.5


def test_max_steps_is_a_result_not_an_error(scen, capsys):
    code, out, _ = run(capsys, "probabilistic", scen, "--max-steps", "5")
    assert code == 1 and "max_steps" in out  # ran, goal not met (README exit-code convention)


@pytest.mark.parametrize("argv, msg", [
    (["--tolerance", "-1"], "tolerance"),
    (["--search-angle", "95"], "max_search_angle"),
    (["--step", "0"], "step"),
    (["--vehicle", "4"], "no vehicle 4"),
    (["--max-steps", "0"], "max-steps"),
    (["--mode", "4d"], "invalid choice"),
    (["--threshold", "x"], "--threshold: expected a number in (0, 1]"),
    (["-o", "out.txt"], "use one of .json"),
])
def test_bad_input_exits_2_with_one_line(scen, capsys, argv, msg):
    code, out, err = run(capsys, "probabilistic", scen, *argv)
    assert code == 2 and msg in err and err.count("\n") == 1 and not out


def test_missing_file(tmp_path, capsys):
    code, _, err = run(capsys, "probabilistic", tmp_path / "nope.toml")
    assert code == 2 and "cannot read" in err
