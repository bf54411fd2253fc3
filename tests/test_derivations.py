"""derivations/: the verdicts, their JSON, the book pages' Markdown, and that every check can fail."""

from __future__ import annotations

import json
import re
import sys
import types

import pytest
import sympy as sp

import derivations
from derivations import Verdict, _book
from derivations.__main__ import main
from derivations._claims import Claim, equal_to, perturb, zero_modulo_relations


#: One xdist worker runs this module (``--dist loadgroup``), so the verdicts are computed once.
pytestmark = pytest.mark.xdist_group("derivations")


@pytest.fixture(scope="module")
def verdicts():
    return derivations.all_verdicts()


def test_cached_verdicts_equal_a_fresh_computation(verdicts):
    """The book's pages read the verdicts from the cache: they must be those of the code as it is."""
    assert derivations.cached_verdicts() == verdicts
    assert derivations.cached_verdicts() == verdicts          # the second read comes from the entry


def _claims():
    out = []
    for mod in derivations.topic_modules():
        if hasattr(mod, "claims"):
            out += [(mod.__name__.split(".")[-1], c) for c in mod.claims()]
    return out


CLAIMS = _claims()


def test_at_least_30_checked_and_none_fails(verdicts):
    assert len(verdicts) >= 30
    bad = [(v.equation, v.detail) for v in verdicts if v.status == "mismatch"]
    assert not bad
    assert {"confirmed", "erratum", "convention"} <= {v.status for v in verdicts}


def test_each_erratum_has_a_derived_correction(verdicts):
    for v in verdicts:
        if v.status in ("erratum", "transcription") or (v.status == "convention" and v.topic.startswith("ch")):
            assert v.derived and v.derived != v.printed, v.equation
        if v.topic.startswith("ch") and v.status in ("erratum", "transcription", "convention"):
            assert "Corrected form:" in v.detail, v.equation  # the claim machinery checked the correction


def test_known_errata_are_found(verdicts):
    status = {v.equation: v.status for v in verdicts}
    assert status["3.3.24"] == "confirmed"  # the proof's last line is right ...
    assert status["3.3.24 (orientation, vertical segments)"] == "erratum"  # ... for x1 < x2 only
    assert status["7.5.21"] == "erratum" and status["7.5.20"] == "confirmed"
    assert status["6.3.1"] == "convention"
    assert status["3.6.81"] == "confirmed" and status["3.6.83"] == "confirmed"


#: Decided by reading the thesis' text around each equation: a transcription is an equation whose correct form
#: the surrounding text has (a lost or misread exponent, a fraction read as a product); an erratum is one whose
#: failure the text does not contradict.
ERRATA = {"3.3.24 (orientation, vertical segments)", "4.3.6", "4.4.10", "4.7.20", "4.12.37",
          "4.11 (Example 2, fig. 4.9)", "5.3.2 step 8", "6.3.2 (backward DP)", "7.3 (conflict-area radius)",
          "7.5.21", "7.6.22", "7.7.25"}
TRANSCRIPTIONS = {"Theorem 1 (cost rate)", "Theorem 1 (statement, theta_2)", "3.3.23 (b)",
                  "3.3.23 (prefactor after X = tan theta)", "3.6.79", "3.7.86", "3.8.109-3.8.110"}


def test_errata_and_transcriptions_are_the_decided_ones(verdicts):
    assert {v.equation for v in verdicts if v.status == "erratum"} == ERRATA
    assert {v.equation for v in verdicts if v.status == "transcription"} == TRANSCRIPTIONS


def test_a_transcription_says_where_the_text_has_the_correct_form(verdicts):
    for v in verdicts:
        why = _book._part(v.detail, "Transcription:")
        if v.status == "transcription":
            assert len(why) > 60 and "Consequence" not in why, v.equation
            assert re.search(r"\d\.\d|proof|line|text", why), v.equation      # points at the thesis' own text
        else:
            assert not why, v.equation


def test_a_transcription_claim_needs_its_evidence():
    x = sp.Symbol("x")
    with pytest.raises(ValueError, match="evidence"):
        Claim("t", lambda: x**3, equal_to(x**2), "how", corrected=lambda: x**2, kind="transcription")
    with pytest.raises(ValueError, match="evidence"):
        Claim("t", lambda: x**3, equal_to(x**2), "how", corrected=lambda: x**2, why="the next line has x^2")
    with pytest.raises(ValueError, match="kind"):
        Claim("t", lambda: x**3, equal_to(x**2), "how", corrected=lambda: x**2, kind="typo")
    v = Claim("t", lambda: x**3, equal_to(x**2), "how", corrected=lambda: x**2, kind="transcription",
              why="the next line has x^2.", consequence="none.").verdict()
    assert v.status == "transcription"
    assert _book._part(v.detail, "Transcription:") == "the next line has x^2."
    assert _book._part(v.detail, "Consequence:") == "none."


def test_latex_has_no_control_characters(verdicts):
    """A TeX command in a non-raw string ("\\text" written "\text") becomes a tab and the letters 'ext'."""
    for v in verdicts:
        for tex in (v.printed, v.derived):
            assert not re.search(r"[\x00-\x1f]", tex.replace("\n", " ")), (v.equation, tex)


def test_every_verdict_says_how_it_was_checked(verdicts):
    for v in verdicts:
        assert len(v.detail) > 40, v.equation
        assert v.topic, v.equation


@pytest.mark.parametrize("topic,claim", CLAIMS, ids=[f"{t}:{c.equation}" for t, c in CLAIMS])
def test_every_check_can_fail(topic, claim):
    """A deliberately wrong printed form (and correction) must turn the verdict into a mismatch."""
    wrong = perturb(claim.printed())
    wrong_c = perturb(claim.corrected()) if claim.corrected is not None else None
    v = claim.verdict(printed=wrong, corrected=wrong_c)
    assert v.status == "mismatch", (topic, claim.equation, v.detail)


def test_a_wrong_correction_is_a_mismatch_not_an_erratum():
    c = next(c for t, c in CLAIMS if c.equation == "7.5.21")
    assert c.verdict().status == "erratum"
    assert c.verdict(corrected=perturb(c.corrected())).status == "mismatch"
    # and the printed form substituted by the correct one is confirmed
    assert c.verdict(printed=c.corrected()).status == "confirmed"


def test_equal_to_refutes_and_proves():
    x, y = sp.symbols("x y", positive=True)
    ok, note = equal_to(sp.sin(x) ** 2 + sp.cos(x) ** 2)(sp.Integer(1))
    assert ok and "symbolically" in note
    ok, note = equal_to(x + y)(x + y + sp.Rational(1, 10**15))
    assert not ok and "differ" in note


def test_zero_modulo_relations():
    g, p = sp.symbols("g psi", real=True)
    c1 = sp.sqrt(1 + g**2)
    assert zero_modulo_relations(c1**3 / c1 - 1 - g**2, radicals=[1 + g**2])
    assert zero_modulo_relations(sp.sin(p) ** 2 + sp.cos(p) ** 2 - 1, angles=[p])
    assert not zero_modulo_relations(sp.sin(p) ** 2 - 1, angles=[p])


def test_claim_statuses_follow_the_tests():
    x = sp.Symbol("x")
    right = equal_to(x**2)
    assert Claim("t", lambda: x**2, right, "how").verdict().status == "confirmed"
    assert Claim("t", lambda: x**3, right, "how", corrected=lambda: x**2).verdict().status == "erratum"
    assert Claim("t", lambda: x**3, right, "how", corrected=lambda: x**2, kind="convention").verdict().status == "convention"
    assert Claim("t", lambda: x**3, right, "how", corrected=lambda: x**2, kind="transcription",
                 why="w").verdict().status == "transcription"
    assert Claim("t", lambda: x**3, right, "how").verdict().status == "mismatch"
    # a transcription whose correction fails is still our defect
    assert Claim("t", lambda: x**3, right, "how", corrected=lambda: x**4, kind="transcription",
                 why="w").verdict().status == "mismatch"


def test_json_output(capsys, verdicts):
    assert main(["--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == [v.to_json() for v in verdicts]      # the cached verdicts, equal to a fresh computation
    assert len(data) >= 30
    assert set(data[0]) == {"equation", "status", "detail", "printed", "derived", "topic"}
    assert all(d["status"] in derivations.STATUSES for d in data)


def test_table_output(capsys, monkeypatch, verdicts):
    monkeypatch.setattr("derivations.__main__.all_verdicts", lambda: verdicts)   # --fresh without recomputing
    assert main(["--fresh"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"\d+ equations checked: \d+ confirmed", out)


def _balanced(tex: str) -> bool:
    depth = 0
    i = 0
    while i < len(tex):
        ch = tex[i]
        if ch == "\\":
            i += 2
            continue
        depth += {"{": 1, "}": -1}.get(ch, 0)
        if depth < 0:
            return False
        i += 1
    return depth == 0 and tex.count("\\left") == tex.count("\\right")


def test_latex_is_balanced_and_table_safe(verdicts):
    for v in verdicts:
        if not v.topic.startswith("ch"):  # other modules' LaTeX is sanitised by derivations._book
            continue
        for tex in (v.printed, v.derived):
            assert _balanced(tex), (v.equation, tex)
            assert "|" not in tex, (v.equation, tex)
            assert "$" not in tex, (v.equation, tex)


def test_errata_page_picks_up_conventions_of_other_modules(monkeypatch, verdicts):
    """A convention verdict from a new topic module (as other chapters will add) reaches the errata table."""
    fake = types.ModuleType("derivations.conventions_ch3_fake")
    fake.check = lambda: [Verdict("table 3.2 (normalisation)", "convention",
                                  "J_dis is twice J_grad. Corrected form: ok. Consequence: the printed costs are halved.",
                                  r"J^*_{grad}", r"J^*_{dis}/2")]
    mods = derivations.topic_modules() + [fake]
    monkeypatch.setattr(derivations._core, "topic_modules", lambda: mods)
    vs = derivations.all_verdicts()
    assert any(v.topic == "conventions_ch3_fake" for v in vs)
    md = derivations.errata_markdown(vs)
    assert "table 3.2 (normalisation)" in md and "the printed costs are halved" in md
    assert _book.chapter_of(vs[-1]) == 3
    assert "table 3.2" in derivations.derivations_markdown(vs, 3)


def _blocks(md: str) -> list[str]:
    return re.findall(r"^```\{container\} uavtraj-erratum .*?^```$", md, flags=re.S | re.M)


def test_errata_page_has_one_block_per_verdict(verdicts):
    md = derivations.errata_markdown(verdicts)
    blocks = _blocks(md)
    kinds = ("erratum", "transcription", "convention")
    shown = [v for v in verdicts if v.status in kinds]
    assert len(blocks) == len(shown) == md.count("```{container}")
    rows = _book.errata_rows(verdicts)                                      # the page's order (tested below)
    assert sorted(v.equation for v in rows) == sorted(v.equation for v in shown)
    for b, v in zip(blocks, rows):
        assert b.splitlines()[1].startswith(f"**{_book._text(v.equation, table=False)}**"), v.equation
        assert b.splitlines()[0] == f"```{{container}} uavtraj-erratum {v.status}"
        assert b.count("$$") == 4, v.equation                               # printed and corrected, displayed
        assert ("*Why a transcription:*" in b) == (v.status == "transcription"), v.equation
        assert "*Consequence:*" in b and f"*{v.status}*" in b
    for kind in kinds:                                                      # the page's three sections
        part = _blocks(derivations.errata_markdown(verdicts, kind))
        assert len(part) == sum(v.status == kind for v in verdicts) > 0
        assert all(f"uavtraj-erratum {kind}" in b.splitlines()[0] for b in part)
    assert derivations.errata_markdown([v for v in verdicts if v.status == "confirmed"]) == "*None recorded.*"


def test_errata_blocks_are_ordered_by_chapter(verdicts):
    chapters = [_book.chapter_of(v) or 99 for v in _book.errata_rows(verdicts, ["erratum"])]
    assert chapters == sorted(chapters) and chapters[0] == 3 and 6 in chapters


def test_errata_counts():
    def v(status):
        return Verdict("1.1", status, "x" * 50, "a", "b")

    vs = [v("erratum"), v("transcription"), v("transcription"), v("confirmed")]
    assert derivations.errata_counts(vs) == ("1 erratum of the thesis, 2 transcription artefacts of the text we work "
                                             "from and 0 unstated conventions, among 4 checked equations.")


def test_summary_counts_every_status(verdicts):
    md = derivations.summary_markdown(verdicts)
    n = sum(v.status == "transcription" for v in verdicts)
    assert f"{n} transcription" in md and f"{len(verdicts)} checked equations" in md


def test_display_lines_cuts_at_top_level_separators_only():
    tex = r"a_{1} + b_{1} = c_{1},\quad \left( d,\quad e \right) = f_{2},\ \text{g, h}:\ k = l"
    assert _book.display_lines(tex, width=10) == [r"a_{1} + b_{1} = c_{1},", r"\left( d,\quad e \right) = f_{2},",
                                                 r"\text{g, h}:", r"k = l"]
    assert _book.display_lines(tex, width=200) == [tex]                    # short enough: one line
    assert _book.display_lines(r"x \iff y", width=1) == ["x", r"\iff y"]
    assert _book.display_lines(r"\{p,\ q\},\ r", width=1) == [r"\{p,\ q\},", "r"]   # set braces are not cut
    assert _book.display_lines(r"\frac{a,\ b}{c}", width=1) == [r"\frac{a,\ b}{c}"]  # nor a brace group
    assert _book.display_lines("") == []
    # pieces are joined again while they fit
    assert _book.display_lines(r"a,\ b,\ c,\ dddddddddd", width=10) == [r"a,\quad b,\quad c,", "dddddddddd"]


def test_visible_length():
    assert _book.visible_length(r"x_{1}^{2}") == 3
    assert _book.visible_length(r"\left( a \right)") == 5                   # "( a )": the spaces count
    assert _book.visible_length(r"\frac{abc}{d} + e") == len("{abc} + e") - 2
    assert _book.visible_length(r"\text{abc}\,\alpha") == 4


def test_every_chapter_section_renders(verdicts):
    for ch in [3, 5, 6, 7]:
        md = derivations.derivations_markdown(verdicts, ch)
        assert "$$" in md and "No verdicts" not in md
    assert "No verdicts" in derivations.derivations_markdown([], 4)
