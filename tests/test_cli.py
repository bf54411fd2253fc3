"""The uavtraj command: happy paths, and bad input -> one line on stderr, exit 2."""

from __future__ import annotations

import json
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
    assert js["target"] == "fig-5.3" and js["status"] == "reproduced"
    assert (tmp_path / "fig-5.3.json").exists() and (tmp_path / "fig-5.3.png").exists()
    code, out, _ = run(capsys, "reproduce", "fig-5.1", "--profile", "quick")
    assert code == 0 and "status: reproduced" in out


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


def test_console_script_exit_status(tmp_path):
    """The installed `uavtraj` entry point itself returns 2 without a traceback."""
    p = subprocess.run([sys.executable, "-m", "uavtraj.cli", "scenario", "validate", str(tmp_path / "nope.toml")],
                       capture_output=True, text=True)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "Traceback" not in p.stderr
    f = tmp_path / "ok.json"
    save_scenario(random_scenario("comparison", 3), f)
    p = subprocess.run([sys.executable, "-m", "uavtraj.cli", "scenario", "validate", str(f)], capture_output=True, text=True)
    assert p.returncode == 0
