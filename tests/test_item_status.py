"""Every numbered item's status is earned by the rule, from its own facts and rows (quick profile).

The rule (``uavtraj.reproduce.decide``) is tested on synthetic facts and rows whose expected
statuses follow from the rule's text (``STATUS_RULES``); the counts and p-values it rests on
against independent computations (the Mahonian numbers of Kendall's tau, SciPy's Fisher test).
Then every item of the catalogue: its status recomputed from its facts and the cached rows of
the target that shows it must equal the pinned one below and the one the status page shows,
and a target registered under an item's id must carry the item's status.
"""

from __future__ import annotations

import itertools
import re

import pytest

from uavtraj import reproduce
from uavtraj.errors import TargetError
from uavtraj.reproduce import Evidence, Facts, Result, decide
from uavtraj.reproduce._catalogue import catalogue, item_verdict
from uavtraj.reproduce._display import _status_html, status_counts
from uavtraj.reproduce._result import check_status
from uavtraj.reproduce._rules import (KENDALL_MIN, NOT_YET, Claim, Columns, Drawn, Ranking, SuccessCounts, Tol,
                                      fisher_exact_p, kendall_tau)

#: The status of every numbered item in the quick profile, by the rule.
QUICK_ITEM_STATUS = {
    **{f"fig-3.{i}": "illustrative" for i in (1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 15, 17, 19, 21)},
    **{f"fig-3.{i}": "improved" for i in (10, 12, 13, 14, 16, 18, 20)},
    "table-3.1": "input", "table-3.2": "improved", "table-3.3": "improved", "table-3.4": "improved",
    # Example 1 in the quick profile: 2 s steps, one box only
    **{f"fig-4.{i}": "illustrative" for i in (1, 2, 3, 4)}, **{f"fig-4.{i}": NOT_YET for i in (5, 6, 7)},
    "fig-4.8": "illustrative", "fig-4.9": "erratum",
    **{f"fig-4.{i}": "illustrative" for i in range(10, 22) if i != 9},
    "table-4.1": "input", "table-4.2": "input",
    **{f"fig-5.{i}": "illustrative" for i in (1, 2, 3, 4, 5, 15, 16, 17, 18, 19)},
    **{f"fig-5.{i}": "approximate" for i in (6, 7, 8, 13, 20)},
    **{f"fig-5.{i}": "differs" for i in (9, 10, 11, 12, 14)},
    **{f"fig-5.{i}": "illustrative" for i in range(21, 31)},
    "table-5.1": "input", "table-5.2": "differs",
    **{f"fig-6.{i}": "illustrative" for i in (*range(1, 19), 21)},
    # fig. 6.20: scored with the plain risk, M5 is not the safest (its floored risk is 0 by construction)
    "fig-6.19": "differs", "fig-6.20": "differs", "fig-6.22": "approximate",
    "table-6.1": "differs", "table-6.2": "differs",
    "fig-7.1": "illustrative", "fig-7.2": "illustrative",
}


# -- the rule on synthetic facts and rows -------------------------------------------------------------------
def test_the_rules_cover_every_status_and_the_table_covers_every_item():
    assert list(reproduce.STATUS_RULES)[: len(reproduce.STATUSES)] == list(reproduce.STATUSES)
    assert set(QUICK_ITEM_STATUS) == {i.id for i in catalogue()}
    assert {i.id for i in catalogue() if i.kind == "results"} == set(reproduce.FACTS)


def test_a_timing_figure_is_never_an_erratum():
    # fig. 4.14 belongs to Example 2, whose printed cost is shown wrong by a certificate
    ev = Evidence("wrong", cause="the printed cost holds the UAVs in a basin (certificate: one_norm_basin)")
    assert decide(Facts("numbers", "assumed", "a node budget"), ev).status == "erratum"
    v = decide(Facts("picture", "assumed", "a node budget", timing=True), ev)
    assert v.status == "illustrative" and "machine" in v.cause and v.clause == "timing"


@pytest.mark.parametrize("facts,evidence,status", [
    (Facts("picture"), Evidence("drawn"), "illustrative"),                                   # same inputs, no numbers
    (Facts("picture", "other", "random threats"), Evidence("drawn"), "illustrative"),
    (Facts("picture", "assumed", "gamma"), Evidence("failed", "radius_error 1e-3"), "differs"),
    (Facts("picture", "assumed", "gamma"), Evidence("wrong", "a certificate"), "illustrative"),
    (Facts("numbers"), Evidence("agrees"), "reproduced"),
    (Facts("numbers"), Evidence("within", "cost -0.1 %"), "differs"),                        # printed inputs: exact
    (Facts("numbers", "inferred", "weights"), Evidence("agrees"), "approximate"),
    (Facts("numbers", "inferred", "weights"), Evidence("within", "cost -0.1 %"), "approximate"),
    (Facts("numbers", "other", "another draw"), Evidence("outside", "M5 6/10 vs 98/100"), "differs"),
    (Facts("numbers", "inferred", "geometry"), Evidence("better", cause="certificate: PMP"), "improved"),
    (Facts("claim", "assumed", "power ratio"), Evidence("better", cause="lower, certificate"), "differs"),
    (Facts("claim", "assumed", "power ratio", independent="any ratio"), Evidence("better", cause="lower"), "improved"),
    (Facts("numbers", "inferred", "weights"), Evidence("other", "quick profile: dt = 2 (printed 1)"), "illustrative"),
    (Facts("numbers", "inferred", "weights"), Evidence("absent", "no row"), NOT_YET),
    (Facts("nothing", on="a simulated mission"), Evidence("built"), "new"),
    (Facts("input", on="ex-4.11"), Evidence("drawn"), "input"),
    (Facts("diagram"), Evidence("drawn"), "illustrative"),
])
def test_decide(facts, evidence, status):
    v = decide(facts, evidence)
    assert v.status == status, v
    if status != NOT_YET:
        check_status(v.status, v.cause, ["a note"])


def test_decide_refuses_evidence_that_cannot_go_with_the_facts():
    with pytest.raises(TargetError, match="verdict or the certificate"):
        decide(Facts("numbers"), Evidence("wrong", "the thesis is wrong"))
    with pytest.raises(TargetError, match="compare its rows"):
        decide(Facts("numbers"), Evidence("drawn"))
    with pytest.raises(ValueError, match="need 'on'"):
        Facts("picture", "assumed")
    with pytest.raises(ValueError, match="printed must be"):
        Facts("table")


@pytest.mark.parametrize("status,cause,ok", [
    ("illustrative", "the thesis prints a picture only", True),
    ("illustrative", "drawn on other seeds", False),
    ("new", "the thesis proposes it and prints no result", True),
    ("new", "built here", False),
    ("input", "data used by ex-4.11", True),
    ("input", "parameters", False),
])
def test_causes_of_the_new_statuses(status, cause, ok):
    if ok:
        check_status(status, cause, ["n"])
    else:
        with pytest.raises(ValueError, match="names"):
            check_status(status, cause, ["n"])


def _mahonian(n: int) -> list[int]:
    """Number of permutations of n with k inversions, k = 0 .. n(n-1)/2 (independent of kendall_tau)."""
    counts = [0] * (n * (n - 1) // 2 + 1)
    for p in itertools.permutations(range(n)):
        counts[sum(p[i] > p[j] for i in range(n) for j in range(i + 1, n))] += 1
    return counts


def test_kendall_threshold_means_agreement():
    m = _mahonian(5)
    assert m == [1, 4, 9, 15, 20, 22, 20, 15, 9, 4, 1]
    base = ["M1", "M2", "M3", "M4", "M5"]
    taus = [kendall_tau(list(p), base) for p in itertools.permutations(base)]
    assert sum(t >= KENDALL_MIN for t in taus) == sum(m[:3]) == 14        # at most two pairs swapped
    assert sum(t >= 0 for t in taus) == sum(m[:6]) == 71                  # the old threshold: 59 % of chance orders
    assert kendall_tau(["M2", "M1", "M3", "M4", "M5"], base) == pytest.approx(0.8)


def _t61(taus_rankings: list[str]) -> Result:
    printed = "M1 M2 M3 M4 M5"
    rows = [{"parameter": f"p{i}", "ranking": r, "kendall_tau": kendall_tau(r.split(), printed.split()),
             "ranking_thesis": printed} for i, r in enumerate(taus_rankings)]
    rows.append({"parameter": "qualitative", "ranking": None, "kendall_tau": None, "ranking_thesis": printed})
    return Result("table-6.1", "t", rows, notes=["n"], status="differs", cause="x")


def test_ranking_needs_agreement_on_every_measured_row():
    facts = Facts("claim", "other", "another draw", Ranking())
    tau = {r: kendall_tau(r.split(), "M1 M2 M3 M4 M5".split()) for r in
           ("M2 M4 M3 M1 M5", "M3 M4 M2 M1 M5", "M2 M1 M3 M4 M5", "M1 M3 M2 M4 M5", "M2 M1 M3 M5 M4", "M3 M1 M2 M5 M4")}
    # discordant pairs counted by hand: 4, 5, 1, 1, 2, 3 of 10
    assert list(tau.values()) == pytest.approx([0.2, 0.0, 0.8, 0.8, 0.6, 0.4])
    weak = _t61(["M2 M4 M3 M1 M5", "M2 M4 M3 M1 M5", "M3 M4 M2 M1 M5"])   # +0.2, +0.2, 0.0: the quick study's
    assert decide(facts, facts.compare.measure(weak)).status == "differs"
    good = _t61(["M2 M1 M3 M4 M5", "M1 M3 M2 M4 M5", "M1 M2 M3 M4 M5"])   # 0.8, 0.8, 1
    assert decide(facts, facts.compare.measure(good)).status == "approximate"
    assert decide(facts, facts.compare.measure(_t61(["M2 M1 M3 M5 M4"]))).status == "approximate"   # 0.6
    assert decide(facts, facts.compare.measure(_t61(["M1 M2 M3 M4 M5", "M3 M1 M2 M5 M4"]))).status == "differs"


def _hypergeom_p(k1: int, n1: int, k2: int, n2: int) -> float:
    from scipy.stats import fisher_exact

    return float(fisher_exact([[k1, n1 - k1], [k2, n2 - k2]])[1])


@pytest.mark.parametrize("k1,n1,k2,n2", [(6, 10, 98, 100), (88, 100, 98, 100), (86, 100, 99, 100), (97, 100, 100, 100),
                                         (10, 10, 99, 100), (0, 5, 5, 5), (50, 100, 50, 100)])
def test_fisher_exact_p_is_scipys(k1, n1, k2, n2):
    assert fisher_exact_p(k1, n1, k2, n2) == pytest.approx(_hypergeom_p(k1, n1, k2, n2), rel=1e-9)


def _t62(success: dict[str, int], n: int) -> Result:
    rows = [{"method": m, "scenarios": n, "success": k} for m, k in success.items()]
    return Result("table-6.2", "t", rows, notes=["n"], status="differs", cause="x",
                  data={"printed_success": {"M1": 100, "M2": 100, "M3": 100, "M4": 99, "M5": 98}})


@pytest.mark.parametrize("success,n,status", [
    ({"M1": 10, "M2": 10, "M3": 10, "M4": 10, "M5": 6}, 10, "differs"),       # the quick study: M5 6 of 10
    ({"M1": 100, "M2": 100, "M3": 100, "M4": 86, "M5": 88}, 100, "differs"),  # the full study
    ({"M1": 100, "M2": 100, "M3": 97, "M4": 99, "M5": 96}, 100, "approximate"),
    ({"M1": 100, "M2": 100, "M3": 100, "M4": 99, "M5": 98}, 100, "approximate"),  # as printed, on another draw
    ({"M1": 10, "M2": 10, "M3": 10, "M4": 10}, 10, "differs"),                # a method missing
])
def test_success_counts_against_the_printed_ones(success, n, status):
    facts = Facts("numbers", "other", "another draw", SuccessCounts("printed_success"))
    v = decide(facts, facts.compare.measure(_t62(success, n)))
    assert v.status == status, v
    if status == "differs" and len(success) == 5:
        assert "Fisher" in v.cause and "M5" in v.cause


def _ex1(dt: float, cost: float, reached: bool = True) -> Result:
    rows = [{"case": "one box", "N": 130 / dt, "dt": dt, "reached": reached, "reached_thesis": True, "cost": cost,
             "cost_thesis": 2691453.035},
            {"case": "one box", "N": 120 / dt, "dt": dt, "reached": False, "reached_thesis": False, "cost": 1.0,
             "cost_thesis": 3013492.086}]
    return Result("ex-4.9", "t", rows, notes=["n"], status="approximate", cause="x", profile="full")


def test_columns_compare_the_items_own_rows():
    spec = Columns({"cost": Tol(rel=1e-6), "reached": Tol()}, {"case": "one box", "cost_thesis": 2691453.035},
                   {"dt": 1.0})
    facts = Facts("numbers", "inferred", "the weights", spec)
    assert spec.measure(_ex1(1.0, 2691453.035)).kind == "agrees"       # the other row (cost 1.0) is not its own
    assert decide(facts, spec.measure(_ex1(1.0, 2691453.1))).status == "approximate"     # 2.4e-8 relative
    assert decide(facts, spec.measure(_ex1(1.0, 2691460.0))).status == "differs"         # 2.6e-6 relative
    assert decide(facts, spec.measure(_ex1(1.0, 2691453.035, reached=False))).status == "differs"
    v = decide(facts, spec.measure(_ex1(2.0, 1321629.9)))
    assert v.status == "illustrative" and "dt = 2 (printed 1)" in v.cause
    assert decide(Facts("numbers", compare=spec), spec.measure(_ex1(1.0, 2691453.035))).status == "reproduced"


def test_claim_and_drawn_read_their_columns():
    claim = Result("fig-6.19", "t", [{"method": "M1"}, {"claim": "M1 is risky", "holds": False, "holds_thesis": True,
                                                         "evidence": "largest 0.41"}],
                   notes=["n"], status="differs", cause="x", data={"n": 10})
    ev = Claim().measure(claim)
    assert ev.kind == "outside" and "10 runs" in ev.detail and "0.41" in ev.detail
    pic = Result("fig-3.3", "t", [{"radius_error": 2e-6, "cost_error": 0.0}], notes=["n"], status="differs", cause="x")
    assert Drawn(checks={"radius_error": 1e-6}).measure(pic).kind == "failed"
    assert Drawn(checks={"radius_error": 1e-5}).measure(pic).kind == "drawn"


# -- every item of the catalogue, quick profile -------------------------------------------------------------
@pytest.fixture(scope="module")
def items():
    return {r["id"]: r for r in reproduce.catalogue_rows("quick")}


@pytest.mark.slow
def test_every_item_has_the_status_its_rule_gives(items):
    from uavtraj.reproduce._registry import _REGISTRY

    wrong = {}
    for item in catalogue():
        row = items[item.id]
        tid = row["target"]
        again = item_verdict(item, reproduce.run(tid, "quick") if tid and item.kind == "results" else None)
        assert (again.status, again.cause) == (row["status"], row["cause"]), item.id   # the page shows the rule's
        if again.status != QUICK_ITEM_STATUS[item.id]:
            wrong[item.id] = (again.status, again.cause)
        if again.status != NOT_YET:
            check_status(again.status, again.cause, ["n"])
        if item.id in _REGISTRY:   # a target named after the item carries the item's status
            assert reproduce.run(item.id, "quick").status == again.status, item.id
    assert not wrong, wrong


@pytest.mark.slow
def test_the_issues_of_the_old_statuses_are_gone(items):
    assert {items[f"fig-4.{i}"]["status"] for i in (13, 14, 15, 18)} == {"illustrative"}
    assert {items[f"fig-6.{i}"]["status"] for i in (*range(1, 8), *range(11, 18))} == {"illustrative"}
    assert {items[f"fig-3.{i}"]["status"] for i in (11, 15, 17, 19, 21)} == {"illustrative"}
    assert all("power ratio" in items[f"fig-3.{i}"]["cause"] for i in (11, 15, 17, 19, 21))
    assert items["table-6.1"]["status"] == "differs" and "Kendall" in items["table-6.1"]["cause"]
    assert items["table-6.2"]["status"] == "differs" and "M5 6/10 vs 98/100" in items["table-6.2"]["cause"]
    assert reproduce.run("ch7-mission", "quick").status == "new"
    assert reproduce.run("ch7-robustness", "quick").status == "new"
    # the timing figures share one cause: written once on the status page
    assert len({items[f"fig-4.{i}"]["cause"] for i in (13, 14, 15, 18)} | {items["fig-6.18"]["cause"]}) == 1


# -- the status page's view ---------------------------------------------------------------------------------
def _rows() -> list[dict]:
    base = {"caption": "c", "kind": "results", "target": "t", "page": "p", "anchor": "a", "used_by": ""}
    same = "the thesis prints a picture only; ours is drawn on other inputs"
    return ([{**base, "id": f"fig-6.{i}", "chapter": 6, "status": "illustrative", "cause": same} for i in range(1, 12)]
            + [{**base, "id": "fig-4.9", "chapter": 4, "status": "erratum", "cause": "certificate <b>"},
               {**base, "id": "table-3.2", "chapter": 3, "status": "reproduced", "cause": ""}])


def test_status_report_counts_and_writes_each_cause_once():
    rows = _rows()
    counts = status_counts(rows)
    assert list(counts) == ["reproduced", "erratum", "illustrative"]          # the order of the statuses
    assert counts["illustrative"] == {3: 0, 4: 0, 6: 11, "all": 11} and counts["erratum"][4] == 1
    page = _status_html(rows, "items", "k")
    assert page.count("the thesis prints a picture only; ours is drawn on other inputs") == 1   # not eleven times
    assert page.count("<li data-chapter='6'>") == 11
    assert "certificate &lt;b&gt;" in page and "errata.html" in page                              # escaped, linked
    summary = re.search(r"<table class=\"uavtraj-rows uavtraj-status-summary\">.*?</table>", page).group(0)
    assert re.findall(r'<td class="num">(\d*)</td>', summary) == ["1", "", "", "1", "", "1", "", "1", "", "", "11",
                                                                  "11", "1", "1", "11", "13"]
    assert "<select data-filter='status'" in page and "<select data-filter='chapter'" in page
    assert "getElementById('k')" in page and page.count("<details open") == 3


# -- units of the displayed columns ----------------------------------------------------------------------------
def test_every_numeric_column_has_a_declared_unit():
    """Every numeric column of every target's rows has its unit declared (``""`` for counts and pure numbers),
    and a column and its ``_thesis`` twin are shown in the same unit."""
    from uavtraj.reproduce._units import header, unit_of

    missing = set()
    for t in reproduce.targets():
        for row in reproduce.run(t.id, "quick").rows:
            for k, v in row.items():
                if isinstance(v, (int, float)) and not isinstance(v, bool) and unit_of(t.id, k) is None:
                    missing.add(f"{t.id}:{k}")
    assert not missing, sorted(missing)
    assert header("table-5.2", "average_risk_thesis") == header("table-5.2", "average_risk")[:12] + "_thesis [%]"
    assert header("fig-6.20", "average_risk") == "average_risk [fraction]" and header("fig-6.20", "scenario") == "scenario"
