"""Reproduction registry: the JSON contract, the cache, and the chapter-5 risk targets."""

from __future__ import annotations

import json

import numpy as np
import pytest

from uavtraj import reproduce
from uavtraj.errors import TargetError
from uavtraj.reproduce import Result, decimals_of, same_to_printed


def test_registry_lists_the_risk_figures_in_order():
    ids = [t.id for t in reproduce.targets()]
    assert {"fig-5.1", "fig-5.2", "fig-5.3"} <= set(ids)
    assert ids.index("fig-5.1") < ids.index("fig-5.2") < ids.index("fig-5.3")
    assert reproduce.get("fig-5.2").chapter == 5


def test_unknown_target():
    with pytest.raises(TargetError, match="unknown target"):
        reproduce.get("fig-5.99")


@pytest.mark.parametrize("tid", ["fig-5.1", "fig-5.2", "fig-5.3"])
def test_json_contract(tid):
    js = reproduce.run(tid, "quick").to_json()
    assert list(js) == ["target", "title", "rows", "notes", "status", "cause"]
    assert js["target"] == tid and js["status"] in reproduce.STATUSES and js["rows"]
    # the thesis prints these figures without numbers: a drawing of its equations is illustrative by the rule
    assert js["status"] == "illustrative" and js["cause"].startswith("the thesis prints a picture only")
    json.dumps(js, allow_nan=False)  # strictly valid JSON
    for row in js["rows"]:  # every _thesis column has its twin
        for k in row:
            if k.endswith("_thesis"):
                assert k[: -len("_thesis")] in row


def test_fig_5_1_rows_follow_eq_5_2_3():
    from uavtraj.risk import soft_step

    for row in reproduce.run("fig-5.1", "quick").rows:
        s = row["s"]
        assert row["softStep_x0"] == 0.5
        assert float(soft_step(row["x_10"], 5.0, s)) == pytest.approx(0.1, abs=1e-14)
        assert float(soft_step(row["x_90"], 5.0, s)) == pytest.approx(0.9, abs=1e-14)


def test_fig_5_2_peak_lies_inside_the_range():
    row = reproduce.run("fig-5.2", "quick").rows[0]
    assert 0.9 < row["p_max"] < 1.0
    assert 6.5 < np.hypot(row["p_max_ground_range"], row["p_max_height"]) < 65.0
    assert 50.0 < row["half_max_outer_ground_range_h10"] < 70.0


def test_cache_round_trip_and_force():
    r1 = reproduce.run("fig-5.3", "quick", force=True)
    r2 = reproduce.run("fig-5.3", "quick")
    assert r2.to_json() == r1.to_json()
    np.testing.assert_array_equal(r2.data["p"], r1.data["p"])
    assert r2.elapsed == pytest.approx(r1.elapsed)


def test_cache_key_depends_on_profile_and_code(monkeypatch):
    from uavtraj.reproduce import _cache

    a = _cache._key("fig-5.1", "quick")
    assert a != _cache._key("fig-5.1", "full")
    monkeypatch.setattr(_cache, "target_fingerprint", lambda t: "changed")
    assert _cache._key("fig-5.1", "quick") != a


def test_fingerprint_follows_the_imports_of_the_target():
    from uavtraj.reproduce import _cache

    deps = _cache._dependencies(reproduce.get("fig-5.1").func.__module__)
    # the risk model and what it imports count; plotting (drawn from cached data) does not
    assert {"uavtraj", "uavtraj.risk", "uavtraj.scenario", "uavtraj.errors", "uavtraj.reproduce.ch5_risk"} <= set(deps)
    assert not any(d.startswith("uavtraj.plotting") for d in deps)
    assert "uavtraj.exposure" not in deps  # re-exported by uavtraj/__init__, but not used here
    # the registry's infrastructure counts (a changed Result changes every key); display does not
    assert {"uavtraj.reproduce._registry", "uavtraj.reproduce._result", "uavtraj.reproduce._cache"} <= set(deps)
    assert "uavtraj.reproduce._display" not in deps and "uavtraj.reproduce.ch3_ocp" not in deps


def test_each_target_has_its_own_cache_entry():
    from uavtraj.reproduce import _cache

    paths = {_cache._cache_paths(t, "quick")[0] for t in ("fig-5.1", "fig-5.2", "fig-5.3")}
    assert len(paths) == 3
    for t in ("fig-5.1", "fig-5.2", "fig-5.3"):
        assert reproduce.run(t, "quick").target == t


def test_damaged_cache_entry_is_recomputed():
    from uavtraj.reproduce import _cache

    first = reproduce.run("fig-5.1", "quick", force=True).to_json()
    js, _ = _cache._cache_paths("fig-5.1", "quick")
    js.write_text("{not json")
    assert reproduce.run("fig-5.1", "quick").to_json() == first


def test_result_requires_a_cause_and_a_note_unless_reproduced():
    with pytest.raises(ValueError, match="cause"):
        Result("x", "t", [], notes=["why"], status="differs")
    with pytest.raises(ValueError, match="note"):
        Result("x", "t", [], status="differs", cause="we do not know yet")
    with pytest.raises(ValueError, match="status"):
        Result("x", "t", [], status="fine")


@pytest.mark.parametrize("ours,printed,ok", [
    (0.27314, "0.2731", True), (0.27316, "0.2731", False), (131.4, "131", True), (131.6, "131", False),
    (1.19e13, "1.1899e+013", False), (1.18994e13, "1.1899e+013", True),
])
def test_same_to_printed(ours, printed, ok):
    assert same_to_printed(ours, printed) is ok


def test_decimals_of():
    assert [decimals_of(s) for s in ("12", "0.5", "3.250", "1.2e-3", "5e2")] == [0, 1, 3, 4, 0]


def test_figures_draw_the_curves():
    res = reproduce.run("fig-5.1", "quick")
    fig, ax = res.figure("fig_5_1")
    assert len(ax.get_lines()) == 4  # three curves and the x0 marker
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["s = 0.5", "s = 1", "s = 2"]
    for line, y in zip(ax.get_lines(), res.data["y"]):
        np.testing.assert_array_equal(line.get_xydata(), np.column_stack([res.data["x"], y]))
    fig, ax = reproduce.run("fig-5.3", "quick").figure("fig_5_3")
    assert ax.get_ylabel() == "$p_{cr}(h)$"
    fig, ax = reproduce.run("fig-5.2", "quick").figure("fig_5_2")
    assert ax.get_xlabel().startswith("ground range")
    names = [n for n, _ in reproduce.run("fig-5.2", "quick").figures()]
    assert names == ["fig-5.2"]


def test_table_right_aligns_numbers_dashes_missing_values_and_formats_both_ways():
    from uavtraj import reproduce

    rows = [{"case": "a", "cost": 2691453.040345, "cost_thesis": 2691453.035, "n": 3, "gap": None},
            {"case": "b<", "cost": float("nan"), "n": True, "extra": 1.0}]
    html = reproduce.table(rows, fmt={"cost": ".1f", "cost_thesis": "{:,.3f}"}).data
    assert '<td class="num">2691453.0</td>' in html and '<td class="num">2,691,453.035</td>' in html
    assert '<td class="num">3</td>' in html and "<td>True</td>" in html       # a bool is not a number
    assert html.count("&mdash;") == 5                                        # None, nan and three missing keys
    assert "b&lt;" in html
    heads = [h.split("</th>")[0] for h in html.split("<th>")[1:]]
    assert heads == ["case", "cost", "cost_thesis", "n", "gap", "extra"]     # every key, NAME_thesis after NAME
    assert [h.split("</th>")[0] for h in reproduce.table(rows, ["n", "case"]).data.split("<th>")[1:]] == ["n", "case"]


def test_compute_all_fills_the_cache_with_the_results_of_run(tmp_path, monkeypatch):
    monkeypatch.setenv("UAVTRAJ_CACHE", str(tmp_path))
    ids = ["fig-5.1", "fig-5.2", "fig-5.3"]
    seen = []
    done = reproduce.compute_all("quick", jobs=2, ids=ids, echo=seen.append)
    assert sorted(c.target for c in done) == ids and seen == done
    for c in done:
        fresh = reproduce.run(c.target, "quick", cache=False)
        assert c.status == fresh.status and c.error == ""
        assert reproduce.run(c.target, "quick").to_json() == fresh.to_json()     # read from the cache
    again = reproduce.compute_all("quick", jobs=2, ids=ids)
    assert [c.status for c in again] == ["cached"] * 3


def test_schedule_keeps_a_group_together_and_puts_the_longest_first(tmp_path, monkeypatch):
    from uavtraj.reproduce import _prefetch

    monkeypatch.setenv("UAVTRAJ_CACHE", str(tmp_path))
    study = [t.id for t in reproduce.targets() if t.group == "study"]
    assert {"table-6.1", "table-6.2", "fig-6.11"} <= set(study)
    times = {"fig-5.1": 1.0, "fig-5.2": 5.0, "table-6.1": 2.0}
    monkeypatch.setattr(_prefetch, "expected_time", lambda t, p: times.get(t, 0.0))
    batches = _prefetch.schedule(["fig-5.1", *study, "fig-5.2"], "quick")
    assert batches == [("fig-5.2",), tuple(study), ("fig-5.1",)]
    monkeypatch.setattr(_prefetch, "expected_time", lambda t, p: float("inf") if t == "fig-5.1" else 1.0)
    assert _prefetch.schedule(["fig-5.2", "fig-5.1"], "quick")[0] == ("fig-5.1",)   # never computed: first
    monkeypatch.setattr(_prefetch, "expected_time", lambda t, p: float("inf"))
    assert reproduce.get("ex-4.11").heavy and not reproduce.get("fig-5.1").heavy
    assert _prefetch.schedule(["fig-5.1", "ex-4.11"], "quick") == [("ex-4.11",), ("fig-5.1",)]   # heavy first


def test_expected_time_reads_the_newest_entry_of_that_target_only(tmp_path, monkeypatch):
    import os

    from uavtraj.reproduce._prefetch import expected_time

    monkeypatch.setenv("UAVTRAJ_CACHE", str(tmp_path))
    base = tmp_path / "reproduce" / "quick"
    base.mkdir(parents=True)
    for name, t, mtime in (("fig-6.1-aaaa", 3.0, 100), ("fig-6.1-bbbb", 7.0, 200), ("fig-6.11-cccc", 99.0, 300)):
        p = base / f"{name}.json"
        p.write_text(json.dumps({"provenance": {"elapsed": t}}))
        os.utime(p, (mtime, mtime))
    assert expected_time("fig-6.1", "quick") == 7.0
    assert expected_time("fig-6.11", "quick") == 99.0
    assert expected_time("fig-6.2", "quick") == float("inf")


def test_compute_all_rejects_bad_arguments():
    from uavtraj.errors import ScenarioError

    with pytest.raises(ScenarioError, match="jobs"):
        reproduce.compute_all("quick", jobs=0, ids=["fig-5.1"])
    with pytest.raises(ScenarioError, match="profile"):
        reproduce.compute_all("slow", ids=["fig-5.1"])
    with pytest.raises(TargetError):
        reproduce.compute_all("quick", ids=["fig-99.9"])


def test_a_failing_target_is_reported_and_the_others_still_computed(tmp_path, monkeypatch, capsys):
    from uavtraj.cli import main
    from uavtraj.reproduce import _prefetch

    monkeypatch.setenv("UAVTRAJ_CACHE", str(tmp_path))
    real = _prefetch.run

    def run(tid, prof):
        if tid == "fig-5.2":
            raise RuntimeError("boom")
        return real(tid, prof)

    monkeypatch.setattr(_prefetch, "run", run)
    done = reproduce.compute_all("quick", jobs=1, ids=["fig-5.1", "fig-5.2", "fig-5.3"])
    by = {c.target: c for c in done}
    assert by["fig-5.2"].status == "failed" and by["fig-5.2"].error == "RuntimeError: boom"
    assert by["fig-5.1"].status == by["fig-5.3"].status == "illustrative"
    real_all = reproduce.compute_all
    monkeypatch.setattr(reproduce, "compute_all", lambda prof, **kw: real_all(prof, ids=["fig-5.2"], **kw))
    assert main(["reproduce", "--all", "--profile", "quick"]) == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert err.startswith("fig-5.2: failed after ") and err.strip().endswith(" s: RuntimeError: boom")
