"""The mission simulated to the end: invariants, robustness (a UAV lost, links down), the CLI and ch7-mission."""

from __future__ import annotations

import json

import numpy as np
import pytest

from uavtraj import reproduce
from uavtraj.cli import main
from uavtraj.coop.mission import mission_from_scenario
from uavtraj.coop.simulation import simulate
from uavtraj.scenario import Area, Scenario, Threat, Vehicle, save_scenario

UAV_KEYS = ["uav", "class", "exposure", "tasks_done", "rescue_plans"]
SUMMARY_KEYS = ["targets_neutralised", "targets_total", "mission_time", "min_separation", "safety_distance"]


def tiny(**meta) -> Scenario:
    """Three UAVs, two suspected targets (one real), a known SAM and a pop-up; 10 s steps."""
    vs = (Vehicle((10, 5, 2), (10, 5, 2), speed=200, heading=np.pi / 2, name="R1", role="recognition"),
          Vehicle((35, 5, 2), (35, 5, 2), speed=200, heading=np.pi / 2, name="A1", role="attack"),
          Vehicle((60, 5, 2), (60, 5, 2), speed=200, heading=np.pi / 2, name="R2", role="recognition"))
    th = (Threat((35, 35, 0), 7.0), Threat((50, 55, 0), 7.0, active_from=100.0))
    m = {"targets": [{"position": [20, 50], "present": True}, {"position": [55, 40], "present": False}],
         "trajectory": {"dt": 10.0, "horizon": 3}, "path": {"n_fictitious": 8}, "t_max": 2500.0, "seed": 3}
    m.update(meta)
    return Scenario(Area(0, 70, 0, 70, 0, 10), th, vs, name="tiny", meta={"coop": m})


def _invariants(res) -> None:
    d = res.summary["safety_distance"]
    assert res.summary["min_separation"] >= d
    # recomputed from the continuous flight, independently of the per-step minimum
    P = res.dense_positions
    for i in range(P.shape[1]):
        for j in range(i + 1, P.shape[1]):
            dist = np.linalg.norm(P[:, i] - P[:, j], axis=1)
            assert np.all(dist[np.isfinite(dist)] >= d)
    assert res.maps_in_range
    for sn in res.snapshots:
        for key in ("target_map", "threat_map"):
            assert np.all((sn[key] >= 0) & (sn[key] <= 1))
    for t in res.targets:  # ignore (neutralised or absent) or reported not reached
        assert t["status"] == "ignore" or t["not_reached"]
    assert 0 <= res.summary["targets_neutralised"] <= res.summary["targets_total"]
    assert all(u["exposure"] >= 0 for u in res.uavs)


@pytest.fixture(scope="module")
def tiny_run():
    return simulate(mission_from_scenario(tiny()), progress=False)


def test_tiny_mission_runs_to_the_end(tiny_run):
    res = tiny_run
    _invariants(res)
    assert res.completed and all(u["status"] == "landed" for u in res.uavs)
    assert [list(r) for r in res.rows()] == [UAV_KEYS] * 3 + [SUMMARY_KEYS]
    assert res.summary["targets_total"] == 1 and res.summary["targets_neutralised"] == 1
    kinds = " ".join(text for _, text in res.events)
    assert "pops up" in kinds and "declared" in kinds and "attacks" in kinds and "loss assessment" in kinds
    # the team did confirm, attack and assessment work; the empty location was found empty
    assert sum(u["tasks_done"] for u in res.uavs) >= 3
    absent = [t for t in res.targets if not t["present"]]
    assert absent and all(t["status"] == "ignore" and not t["neutralised"] for t in absent)


def test_a_lost_uav_and_silent_links_do_not_break_the_mission():
    sc = tiny(losses=[{"uav": "A1", "time": 150.0}],
              comm_skips=[{"uav": "*", "from": 60.0, "to": 90.0}, {"uav": "R2", "from": 300.0, "to": 340.0}])
    res = simulate(mission_from_scenario(sc), progress=False)
    _invariants(res)
    a1 = next(u for u in res.uavs if u["uav"] == "A1")
    assert a1["status"] == "lost" and a1["lost_at"] == 150.0
    assert np.all(np.isnan(res.positions[res.times > 150.0 + 1e-9][:, 1]))
    # its task went back to the pool and was taken up by another UAV
    lost_msg = [text for t, text in res.events if text.startswith("A1 lost")]
    assert lost_msg and "returns to the pool" in lost_msg[0]
    served_after = [text for t, text in res.events if t > 150.0 and ("confirmed" in text or "attacks" in text)]
    assert served_after
    # without a link a UAV flies its broadcast plan (the rescue plan): three team-wide steps, four more for R2
    comm = {u["uav"]: u["rescue_comm"] for u in res.uavs}
    assert comm["R1"] == 3 and comm["R2"] == 3 + 4
    rescue_steps = np.flatnonzero(res.rescue[:, 0])
    assert {6, 7, 8} <= set(rescue_steps.tolist())


def test_the_same_seed_gives_the_same_mission():
    a = simulate(mission_from_scenario(tiny(t_max=300.0)), progress=False)
    b = simulate(mission_from_scenario(tiny(t_max=300.0)), progress=False)
    assert a.rows() == b.rows() and np.array_equal(a.positions, b.positions, equal_nan=True)
    assert a.events == b.events
    # a time limit leaves targets reported as not reached, never silently open
    _invariants(a)
    assert not a.completed and any(t["not_reached"] == "time limit" for t in a.targets)


def test_cli_runs_a_mission_file(tmp_path, capsys):
    path = save_scenario(tiny(t_max=200.0), tmp_path / "tiny.toml")
    rc = main(["coop", str(path), "--json", "--out", str(tmp_path / "figs")])
    js = json.loads(capsys.readouterr().out)
    assert rc == 1  # time limit: not completed
    assert [list(r) for r in js["rows"]] == [UAV_KEYS] * 3 + [SUMMARY_KEYS]
    assert {t["not_reached"] for t in js["targets"]} <= {"time limit", None}
    assert (tmp_path / "figs" / "mission.png").exists() and (tmp_path / "figs" / "separation.png").exists()
    assert main(["coop", "--example", str(tmp_path / "ex.toml"), "--profile", "quick"]) == 0
    assert mission_from_scenario(Scenario.from_dict(
        __import__("uavtraj").load_scenario(tmp_path / "ex.toml").to_dict())).targets


@pytest.mark.parametrize("argv", [["coop"], ["coop", "missing.toml"], ["coop", "x.toml", "--example", "y.toml"],
                                  ["coop", "--example", "y.png"]])
def test_cli_bad_input_exits_2(argv, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0]


def test_cli_scenario_without_a_mission_exits_2(tmp_path, capsys):
    path = save_scenario(Scenario(vehicles=(Vehicle((1, 1, 1), (2, 2, 1), name="U"),)), tmp_path / "plain.json")
    assert main(["coop", str(path)]) == 2
    assert "meta.coop" in capsys.readouterr().err


def test_ch7_mission_target_rows(tmp_path):
    res = reproduce.run("ch7-mission", "quick")
    js = res.to_json()
    assert js["status"] == "new" and any("New result" in n for n in js["notes"])
    rows = js["rows"]
    assert [list(r) for r in rows] == [UAV_KEYS] * 4 + [SUMMARY_KEYS]
    assert sorted(r["class"] for r in rows[:4]) == ["attack", "attack", "recognition", "recognition"]
    s = rows[-1]
    assert s["min_separation"] >= s["safety_distance"] > 0 and s["mission_time"] > 0
    assert s["targets_neutralised"] <= s["targets_total"]
    figs = res.figures()
    assert [n for n, _ in figs] == [f"ch7-mission-{i}" for i in range(1, 7)]
    ax = figs[0][1].axes[0]                       # the mission map: every UAV's flight, every threat
    P = res.data["dense_positions"]
    for i in range(P.shape[1]):
        assert any(np.array_equal(ln.get_xydata(), P[:, i], equal_nan=True) for ln in ax.lines)
    assert len(ax.patches) == len(res.data["threat_range"])
    sep = figs[3][1].axes[0]                      # separation against the safety distance
    assert sep.lines[1].get_ydata()[0] == s["safety_distance"]
    assert np.nanmin(sep.lines[0].get_ydata()) == np.nanmin(res.data["separation"])
    t = reproduce.get("ch7-mission")
    assert t.page == "coop" and t.heavy
