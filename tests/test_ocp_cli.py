"""``uavtraj ocp``: answers and exit status 2 for bad input."""

from __future__ import annotations

import json

import pytest

from uavtraj.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_single_radar(capsys):
    code, out, _ = run(capsys, "ocp", "single-radar", "--r0", "1", "--rf", "1", "--theta-f", "45", "--json")
    js = json.loads(out)
    assert code == 0 and js["cost"] == pytest.approx(0.6159196883408579, rel=1e-12)


def test_two_radar(capsys):
    code, out, _ = run(capsys, "ocp", "two-radar", "--start", "0,0", "--goal", "20,0", "--radar", "5,5",
                       "--radar", "15,-5", "-n", "60", "--json")
    js = json.loads(out)
    assert code == 0 and js["minimiser"] and js["class"] == "between" and 2 * js["exposure"] < 0.0217


def test_two_radar_plan_json(capsys):
    argv = ["ocp", "two-radar", "--start", "0,0", "--goal", "20,0", "--radar", "5,5", "--radar", "15,-5",
            "--strength", "2", "--strength", "1", "-n", "60", "--json", "--points"]
    code, out, _ = run(capsys, *argv, "--origin=-45.0,-179.8,10")
    js = json.loads(out)
    assert code == 0 and js["origin"] == {"lat": -45.0, "lon": -179.8, "alt": 10.0}
    assert js["waypoints"] == js["points"] and len(js["waypoints"]) == 61
    assert js["waypoints"][0] == [0.0, 0.0] and js["waypoints"][-1] == pytest.approx([20.0, 0.0], abs=1e-9)
    assert js["threats"] == []  # a point radar has no range: no threat circle
    assert js["radars"] == [{"name": "radar1", "position": [5.0, 5.0], "strength": 2.0},
                            {"name": "radar2", "position": [15.0, -5.0], "strength": 1.0}]
    code, out, _ = run(capsys, *argv)
    assert code == 0 and "origin" not in json.loads(out)
    code, _, err = run(capsys, *argv, "--origin", "95,0")
    assert code == 2 and "--origin" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("argv", [
    ("ocp", "single-radar", "--r0", "1", "--rf", "1", "--theta-f", "70"),
    ("ocp", "single-radar", "--r0", "0", "--rf", "1", "--theta-f", "30"),
    ("ocp", "two-radar", "--start", "0,0", "--goal", "20,x", "--radar", "5,5"),
    ("ocp", "two-radar", "--start", "0,0", "--goal", "20,0", "--radar", "10,0"),
    ("ocp", "two-radar", "--start", "0,0", "--goal", "20,0", "--radar", "0,0", "--radar", "5,5"),
    ("ocp", "two-radar", "--start", "0,0", "--goal", "20,0", "--radar", "5,5", "--strength", "1", "--strength", "2"),
    ("ocp", "two-radar", "--start", "0,0", "--goal", "20,0"),
])
def test_bad_input_exits_2(capsys, argv):
    code, out, err = run(capsys, *argv)
    assert code == 2 and err.count("\n") == 1 and not out
