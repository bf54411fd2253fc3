"""The book and the registry agree: every target has a page, every cited target exists."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

from uavtraj import reproduce

BOOK = Path(__file__).resolve().parents[1] / "book"
CITED = re.compile(r"""reproduce\.(?:show|run)\(\s*["']([^"']+)["']""")


def toc_files() -> set[str]:
    toc = yaml.safe_load((BOOK / "_toc.yml").read_text())
    files = {toc["root"]}
    for part in toc.get("parts", []):
        for ch in part.get("chapters", []):
            files.add(ch["file"])
            files.update(s["file"] for s in ch.get("sections", []))
    return files


def test_every_target_has_a_page_in_the_toc_that_shows_it():
    pages = toc_files()
    for t in reproduce.targets():
        assert t.page in pages, f"{t.id}: page {t.page!r} is not in book/_toc.yml"
        text = (BOOK / f"{t.page}.md").read_text()
        assert t.id in CITED.findall(text), f"{t.id}: book/{t.page}.md never shows it"
        anchor = f"(target-{t.id.replace('.', '-')})="
        assert anchor in text, f"{t.id}: book/{t.page}.md lacks the label {anchor} the status page links to"


def test_pages_cite_only_registered_targets():
    ids = {t.id for t in reproduce.targets()}
    for md in BOOK.glob("*.md"):
        for tid in CITED.findall(md.read_text()):
            assert tid in ids, f"book/{md.name} shows unknown target {tid!r}"


def test_toc_files_exist():
    for f in toc_files():
        assert (BOOK / f"{f}.md").exists(), f


@pytest.mark.book
def test_quick_build_has_every_page_and_figure():
    html = Path(__file__).resolve().parents[1] / "build" / "quick" / "_build" / "html"
    assert (html / "index.html").exists(), "run `make book-quick` first"
    for f in toc_files():
        page = html / f"{f}.html"
        assert page.exists(), page
        text = page.read_text()
        assert "Traceback" not in text, f"{page} shows a traceback"
        # warnings and progress bars a cell printed to stderr would show up as a grey box
        assert 'class="output stderr' not in text, f"{page} shows a cell's stderr output"
    risk = (html / "risk.html").read_text()
    assert risk.count("<img") >= 4
    status = (html / "status.html").read_text()
    for t in reproduce.targets():
        assert t.id in status


def test_registered_thesis_ids_are_catalogued():
    """A target named like a thesis item (fig-N.M, table-N.M) must be a real item of ch. 3-7."""
    from uavtraj.reproduce._catalogue import catalogue

    items = {i.id: i for i in catalogue()}
    for t in reproduce.targets():
        if re.fullmatch(r"(fig|table)-\d+\.\d+", t.id):
            assert t.id in items, f"{t.id} is not a numbered item of thesis chapters 3-7"
            assert items[t.id].kind == "results", f"{t.id} is catalogued as {items[t.id].kind}"
    for i in items.values():  # shown_by names targets of the right chapter
        for tid in i.shown_by:
            assert tid.split("-")[1].split(".")[0] == i.id.split("-")[1].split(".")[0]


def test_catalogue_rows_account_for_every_item():
    from uavtraj.reproduce._catalogue import catalogue

    rows = reproduce.catalogue_rows("quick", compute=False)  # the smoke build computes them all
    assert [r["id"] for r in rows] == [i.id for i in catalogue()]
    by_id = {r["id"]: r for r in rows}
    assert by_id["fig-5.1"]["target"] == "fig-5.1" and by_id["fig-5.1"]["page"] == "risk"
    assert by_id["fig-3.1"]["status"] == "illustrative"
    assert by_id["table-5.1"]["status"] == "input"
    for r in rows:
        assert r["status"] in ("", "not yet", "illustrative", "input")
        assert (r["status"] == "") == (r["kind"] == "results" and r["target"] is not None)
        if r["target"]:
            assert r["page"] in toc_files()


def test_every_results_bearing_thesis_item_is_computed_by_a_target():
    rows = reproduce.catalogue_rows(compute=False)
    missing = [r["id"] for r in rows if r["kind"] == "results" and r["target"] is None]
    assert not missing, f"thesis items with results but no target: {missing}"


BIB = BOOK.parent / "references.bib"
CITE = re.compile(r"\{cite(?::[pt])?\}`([^`]+)`")


def _bibliography():
    from pybtex.database import parse_file

    return parse_file(str(BIB)).entries


def test_every_citation_is_in_the_bibliography():
    keys = set(_bibliography())
    cited = set()
    for md in BOOK.glob("*.md"):
        for group in CITE.findall(md.read_text(encoding="utf-8")):
            for key in (k.strip() for k in group.split(",")):
                assert key in keys, f"book/{md.name} cites {key!r}, which references.bib lacks"
                cited.add(key)
    # the methods of others the library uses are cited somewhere
    assert {"thesis", "bellingham2002", "sundials", "ipopt", "highs", "casadi", "qhull", "shapely",
            "lozano1979", "bellman1958"} <= cited


def test_the_thesis_is_cited_with_its_author():
    entry = _bibliography()["thesis"]
    assert [str(p) for p in entry.persons["author"]] == ["Kamal, Waseem"]
    assert "Leicester" in entry.fields["howpublished"]


@pytest.mark.parametrize("name", sorted(p.name for p in BOOK.glob("*.md")))
def test_pages_speak_to_readers(name):
    """No words about how the work was organised (issues, sessions, tickets, briefs) on a page."""
    text = (BOOK / name).read_text(encoding="utf-8")
    hits = re.findall(r"(?i)\b(?:issues?|sessions?|tickets?|briefs?|todo|fixme)\b", text)
    assert not hits, f"book/{name}: {sorted(set(hits))}"


@pytest.mark.book
def test_displayed_values_carry_no_float_noise():
    """What a reader sees has no binary-float tails (``-5.050000000000004``) and no ``nan``: tables round to
    their precision and show missing values as a dash."""
    html = Path(__file__).resolve().parents[1] / "build" / "quick" / "_build" / "html"
    noise = re.compile(r"(?<![\w.])-?\d+\.\d*?(?:0{6,}|9{6,})\d(?![\w.])")
    for f in toc_files():
        text = (html / f"{f}.html").read_text()
        body = re.sub(r"<script.*?</script>|<style.*?</style>|<pre.*?</pre>|<code.*?</code>|<img[^>]*>|"
                      r'<div class="cell_input.*?</div>|\\\(.*?\\\)|\\\[.*?\\\]', "", text, flags=re.S)
        visible = re.sub(r"<[^>]+>", " ", body)
        found = noise.findall(visible)
        assert not found, f"{f}.html shows float noise: {found[:5]}"
        assert not re.search(r"(?<![\w-])nan(?![\w-])", visible), f"{f}.html shows nan"
