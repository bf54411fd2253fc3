"""Statuses that say what kind of result a target is, and the one-line cause that goes with them.

The rule (``check_status``) is tested on synthetic results; the contract on every cheap
registered target in the quick profile (the expensive ones - ex-4.11, ex-4.12, the study,
chapter 7 - go through the same ``Result`` construction, which applies the rule).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from uavtraj import reproduce
from uavtraj.cli import main
from uavtraj.reproduce import Result, _cache, _display, _registry, _result
from uavtraj.reproduce import ch3_ocp as ch3

BOOK = Path(__file__).resolve().parents[1] / "book"
KEYS = ["target", "title", "rows", "notes", "status", "cause"]

#: Registered targets that take seconds in the quick profile.
CHEAP = ("fig-3.3", "table-3.4", "fig-5.1", "fig-5.2", "fig-5.3", "fig-5.7", "fig-5.8", "table-5.2", "fig-5.9",
         "fig-5.10", "fig-5.11", "fig-5.12", "fig-5.13", "fig-5.14", "fig-5.15", "fig-6.1", "fig-6.2", "fig-6.3",
         "eq-6.3.1", "fig-6.4", "fig-6.5", "fig-6.6", "fig-6.7", "fig-6.9", "lclr-demo")


def test_statuses_are_the_eight_kinds():
    assert reproduce.STATUSES == ("reproduced", "improved", "erratum", "approximate", "differs", "illustrative", "new",
                                  "input")


@pytest.mark.parametrize("status,cause,notes", [
    ("reproduced", "", []),
    ("improved", "our certified cost is 3 % lower", ["n"]),
    ("erratum", "derivation verdict 4.11 shows the printed cost cannot reach the goal", ["n"]),
    ("erratum", "a computed certificate shows it", ["n"]),
    ("approximate", "inputs not printed: within 5 %", ["n"]),
    ("differs", "order 4 is 32 % shorter, not explained yet", ["n"]),
    ("illustrative", "the thesis prints a picture only; ours is drawn on other inputs", ["n"]),
    ("illustrative", "a diagram of the method", ["n"]),
    ("new", "the thesis proposes it and prints no result: we built it and measured it", ["n"]),
    ("input", "data the thesis gives, used by ex-4.11", ["n"]),
])
def test_valid_pairs(status, cause, notes):
    _result.check_status(status, cause, notes)
    r = Result("x", "t", [], notes=notes, status=status, cause=cause)
    assert r.to_json()["cause"] == cause


@pytest.mark.parametrize("status,cause,notes,match", [
    ("fine", "", ["n"], "status must be one of"),
    ("reproduced", "why", [], "takes no cause"),
    ("reproduced", " ", [], "takes no cause"),
    ("improved", "", ["n"], "needs a one-line cause"),
    ("differs", "   ", ["n"], "needs a one-line cause"),
    ("approximate", "first line\nsecond line", ["n"], "one line"),
    ("approximate", "first line\u2028second line", ["n"], "one line"),
    ("approximate", "x" * (_result.CAUSE_MAX + 1), ["n"], "at most"),
    ("erratum", "the thesis is wrong", ["n"], "verdict"),
    ("differs", "not known yet", [], "note"),
    ("approximate", 3, ["n"], "string"),
    ("illustrative", "", ["n"], "needs a one-line cause"),
    ("illustrative", "drawn on random threats", ["n"], "picture"),
    ("new", "built here", ["n"], "prints no"),
    ("new", "the thesis prints no result", [], "note"),
    ("input", "Table 4.1", ["n"], "used"),
])
def test_invalid_pairs(status, cause, notes, match):
    with pytest.raises(ValueError, match=match):
        _result.check_status(status, cause, notes)
    with pytest.raises(ValueError, match=match):
        Result("x", "t", [], notes=notes, status=status, cause=cause)


def test_set_status_checks_and_a_late_change_is_caught(monkeypatch):
    r = Result("x", "t", [], notes=["n"])
    assert r.cause == "" and r.set_status("differs", "not known yet") is r and r.cause == "not known yet"
    with pytest.raises(ValueError, match="x: .*needs a one-line cause"):
        r.set_status("approximate")
    assert (r.status, r.cause) == ("differs", "not known yet")  # unchanged by the refused call
    assert r.set_status("reproduced", None).cause == ""

    def late(profile):  # a target that changes its status after building the result, without a cause
        res = Result("fig-99.1", "late", [], notes=["n"])
        res.status = "differs"
        return res

    monkeypatch.setitem(_registry._REGISTRY, "fig-99.1", _registry.Target("fig-99.1", "late", late, page="status"))
    with pytest.raises(ValueError, match="fig-99.1: .*cause"):
        reproduce.run("fig-99.1", "quick", cache=False)
    with pytest.raises(ValueError, match="cause"):
        late("quick").to_json()


def test_cache_round_trips_the_cause_and_an_entry_without_one_is_a_miss():
    r1 = reproduce.run("fig-6.9", "quick", force=True)
    assert r1.status == "illustrative" and r1.cause
    r2 = reproduce.run("fig-6.9", "quick")
    assert r2.cause == r1.cause and r2.to_json() == r1.to_json()
    js, _ = _cache._cache_paths("fig-6.9", "quick")
    blob = json.loads(js.read_text())
    assert blob["result"]["cause"] == r1.cause
    del blob["result"]["cause"]  # an entry written before causes existed
    js.write_text(json.dumps(blob))
    assert _cache._load_cached("fig-6.9", "quick") is None
    assert reproduce.run("fig-6.9", "quick").cause == r1.cause


@pytest.fixture(scope="module")
def cheap():
    return {tid: reproduce.run(tid, "quick") for tid in CHEAP}


def test_contract_of_the_cheap_targets(cheap):
    assert set(CHEAP) <= {t.id for t in reproduce.targets()}
    for tid, res in cheap.items():
        js = res.to_json()
        assert list(js) == KEYS, tid
        json.dumps(js, allow_nan=False)
        assert js["status"] in reproduce.STATUSES, tid
        assert isinstance(js["cause"], str) and "\n" not in js["cause"], tid
        assert (js["cause"] != "") == (js["status"] != "reproduced"), (tid, js["status"], js["cause"])


def test_status_rows_carry_the_cause(cheap):
    rows = {r["target"]: r for r in _display.status_rows("quick", compute=False)}
    assert all(r["cause"] == "" and r["status"] == "" for r in rows.values())
    cat = [r for r in _display.catalogue_rows("quick", compute=False)]
    assert all("cause" in r for r in cat)


def test_every_differs_has_an_investigation_paragraph_on_its_page(cheap):
    labels = {}
    for page in {reproduce.get(t).page for t in cheap}:
        labels[page] = set(re.findall(r"^\(investigation-([\w-]+)\)=$", (BOOK / f"{page}.md").read_text(), re.M))
    differs = [t for t, r in cheap.items() if r.status == "differs"]
    assert "table-5.2" in differs  # the order-4 distance is not explained yet
    for t in differs:
        anchor = t.replace(".", "-")
        assert anchor in labels[reproduce.get(t).page], f"{t}: no (investigation-{anchor})= on its page"


def test_a_ch3_table_is_improved_with_its_certificate(cheap):
    res = cheap["table-3.4"]
    assert res.status == "improved"
    assert "gradient method stopped" in res.cause and "PMP" in res.cause
    assert all(r["J_dis"] < r["J_dis_thesis"] for r in res.rows)
    cert = res.data["certificate"]
    assert all(c["between"] and c["lower"] for c in cert)
    pmp = [c["pmp"] for c in cert if "pmp" in c]
    assert len(pmp) == 1 and pmp[0]["ok"] and pmp[0]["converged"] and pmp[0]["miss"] < 1e-8
    # the checked row is the one closest to its printed value
    assert pmp[0] is min(cert, key=lambda c: c["margin_pct"])["pmp"]


def _two_rows(monkeypatch, printed_J_dis: str) -> None:
    monkeypatch.setitem(ch3.VALUES, 3, ch3.VALUES[3][:2])
    rows = list(ch3.TABLE_3_4[:2])
    rows[1] = (rows[1][0], rows[1][1], printed_J_dis, *rows[1][3:])
    monkeypatch.setitem(ch3.PRINTED, 3, tuple(rows))


def test_a_printed_cost_below_ours_falls_back_to_differs(monkeypatch):
    _two_rows(monkeypatch, "0.0200")  # ours is 0.0210 at R = 19.5
    res = ch3.table_3_4("quick")
    assert res.status == "differs" and "R = [19.5]" in res.cause


def test_a_failed_pmp_check_falls_back_to_differs(monkeypatch):
    _two_rows(monkeypatch, "0.0220")  # as printed
    monkeypatch.setattr(ch3, "_pmp_check", lambda sol, printed, half: {
        "converged": False, "miss": 1.0, "J_bvp": float("inf"), "cost_difference": float("inf"),
        "law_residual": 1.0, "ok": False})
    res = ch3.table_3_4("quick")
    assert res.status == "differs" and "PMP check fails" in res.cause


def test_cli_prints_the_cause(cheap, capsys):
    assert main(["reproduce", "fig-6.9", "--profile", "quick"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1] == "status: illustrative" and out[2] == f"cause: {cheap['fig-6.9'].cause}"
    assert main(["reproduce", "fig-6.9", "--profile", "quick", "--json"]) == 0
    js = json.loads(capsys.readouterr().out)
    assert list(js) == KEYS and js["cause"] == cheap["fig-6.9"].cause
    assert main(["reproduce", "eq-6.3.1", "--profile", "quick"]) == 0   # reproduced: no cause line
    assert not any(line.startswith("cause:") for line in capsys.readouterr().out.splitlines())
