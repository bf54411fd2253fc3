"""A registry result is a fact of the computation, not of the machine it ran on.

A receding-horizon target is computed twice: once in this process (default workers; the
result the book uses) and once in a subprocess with one worker beside busy processes
that keep both cores loaded.  Every row value except the computation times
(:func:`uavtraj.reproduce.is_timing`), every note, the status and the cause must be
identical.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import pytest

from uavtraj import reproduce
from uavtraj.reproduce import is_timing

TARGET = "ex-4.11"


def _facts(js: dict) -> dict:
    """The parts of a target's JSON that must not depend on the machine."""
    rows = [{k: v for k, v in r.items() if not is_timing(k)} for r in js["rows"]]
    return {"rows": rows, "notes": js["notes"], "status": js["status"], "cause": js["cause"]}


def _differences(a: dict, b: dict) -> list[str]:
    out = []
    if len(a["rows"]) != len(b["rows"]):
        return [f"{len(a['rows'])} rows against {len(b['rows'])}"]
    for i, (ra, rb) in enumerate(zip(a["rows"], b["rows"])):
        for k in sorted(set(ra) | set(rb)):
            va, vb = ra.get(k, "<missing>"), rb.get(k, "<missing>")
            same = va == vb or (isinstance(va, float) and isinstance(vb, float) and math.isnan(va) and math.isnan(vb))
            if not same:
                out.append(f"row {i} {k}: {va!r} != {vb!r}")
    for key in ("notes", "status", "cause"):
        if a[key] != b[key]:
            out.append(f"{key} differ")
    return out


def test_timing_columns_are_the_computation_times_only():
    assert is_timing("solve_time") and is_timing("compute_time_thesis") and is_timing("step_time_max")
    assert is_timing("wall_time") and is_timing("compute_per_flight_second")
    assert is_timing("peak_waypoint_time_max") and is_timing("total_compute_time_median")
    assert not is_timing("flight_time") and not is_timing("flight_time_thesis") and not is_timing("reached")
    assert not is_timing("time_limit_steps") and not is_timing("node_limit_steps")


def test_differences_sees_a_changed_value():
    a = {"rows": [{"x": 1.0, "solve_time": 1.0}], "notes": ["n"], "status": "differs", "cause": "c"}
    b = {"rows": [{"x": 1.5, "solve_time": 9.0}], "notes": ["n"], "status": "differs", "cause": "c"}
    assert _differences(_facts(a), _facts(b)) == ["row 0 x: 1.0 != 1.5"]
    b["rows"][0]["x"] = 1.0
    assert _differences(_facts(a), _facts(b)) == []


@pytest.mark.slow
def test_receding_horizon_target_does_not_depend_on_workers_or_load(tmp_path):
    here = reproduce.run(TARGET, "quick").to_json()
    env = dict(os.environ, UAVTRAJ_WORKERS="1", UAVTRAJ_CACHE=str(tmp_path / "cache"), UAVTRAJ_QUIET="1")
    busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(3)]
    try:
        p = subprocess.run([sys.executable, "-m", "uavtraj", "reproduce", TARGET, "--profile", "quick", "--json",
                            "--force"], env=env, capture_output=True, text=True, check=False)
    finally:
        for b in busy:
            b.kill()
            b.wait()
    assert p.returncode in (0, 1), p.stderr
    there = json.loads(p.stdout)
    assert _differences(_facts(here), _facts(there)) == []
