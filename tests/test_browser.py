"""Open every page of the built (quick) book in headless Chromium.

Debian's chromium (``/usr/bin/chromium``) driven by Playwright for Python with
``executable_path`` — no browser download.  Runs after the smoke build (``make test``
calls it with ``-m book``).  Checks: no console errors or page errors, every image
loads, MathJax renders the equations; wide tables scroll inside their own box; the errata
page fits its text column at 1280 px and 390 px; saves screenshots of three key pages under
``build/quick/_build/screenshots``.
"""

from __future__ import annotations

import functools
import http.server
import os
import shutil
import threading
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HTML = ROOT / "build" / "quick" / "_build" / "html"
SHOTS = ROOT / "build" / "quick" / "_build" / "screenshots"
KEY_PAGES = ("intro", "risk", "status")
CHROMIUM = os.environ.get("UAVTRAJ_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--disable-default-apps", "--disable-dev-shm-usage"]

pytestmark = pytest.mark.book


def pages() -> list[str]:
    from tests.test_book import toc_files

    return sorted(toc_files())


@pytest.fixture(scope="module")
def server():
    if not (HTML / "index.html").exists():
        pytest.fail("the quick book is not built: run `make book-quick` first")
    handler = functools.partial(_QuietHandler, directory=str(HTML))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    t = threading.Thread(target=httpd.serve_forever, daemon=True)
    t.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):  # keep pytest output clean
        pass


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    if not Path(CHROMIUM).exists():
        pytest.fail(f"chromium not found at {CHROMIUM}: `make test` installs Debian's chromium")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS, headless=True)
        yield b
        b.close()


@pytest.mark.parametrize("page_name", pages())
def test_page_renders_cleanly(server, browser, page_name):
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    errors: list[str] = []
    page.on("console", lambda m: errors.append(f"console {m.type}: {m.text}") if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(f"page error: {e}"))
    failed: list[str] = []
    page.on("requestfailed", lambda r: failed.append(f"{r.url}: {r.failure}"))
    page.on("response", lambda r: failed.append(f"{r.url}: HTTP {r.status}") if r.status >= 400 else None)
    page.goto(f"{server}/{page_name}.html", wait_until="networkidle")
    has_math = page.evaluate("document.querySelectorAll('.math').length") > 0
    if has_math:
        page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=30_000)
        page.evaluate("MathJax.startup.promise")
        rendered = page.evaluate("document.querySelectorAll('mjx-container').length")
        assert rendered > 0, f"{page_name}: MathJax rendered no equation"
        assert page.evaluate("document.querySelectorAll('mjx-merror').length") == 0, f"{page_name}: MathJax errors"
    broken = page.evaluate(
        "Array.from(document.images).filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src)")
    assert not broken, f"{page_name}: images that did not load: {broken}"
    local_failed = [f for f in failed if f.startswith(server)]
    assert not local_failed, f"{page_name}: failed requests: {local_failed}"
    assert not errors, f"{page_name}: {errors}"
    if page_name in KEY_PAGES:
        SHOTS.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(SHOTS / f"{page_name}.png"), full_page=False)
    page.close()


def test_sidebar_toggle_opens_the_navigation_on_a_narrow_screen(server, browser):
    """On a phone-sized viewport the table of contents is hidden and the article header's
    toggle must open it (two ``.primary-toggle`` buttons on a page break this: the theme
    binds the first one only)."""
    page = browser.new_page(viewport={"width": 700, "height": 900})
    page.goto(f"{server}/status.html", wait_until="networkidle")
    assert page.evaluate("document.querySelectorAll('.primary-toggle').length") == 1
    modal = "document.querySelector('#pst-primary-sidebar-modal')"
    assert not page.evaluate(f"{modal}.open"), "navigation should start hidden"
    page.locator(".primary-toggle").click()
    page.wait_for_function(f"{modal}.open", timeout=5_000)
    width, links = page.evaluate(f"[{modal}.getBoundingClientRect().width, {modal}.querySelectorAll('a').length]")
    assert width > 100 and links >= 10, f"navigation opened empty: width {width}, {links} links"
    page.close()


#: For every table: its right edge, the right edge of the article's text column, and the right edge of the
#: nearest ancestor that scrolls horizontally (``overflow-x`` auto or scroll), or null when none does.
_TABLE_BOXES = """() => {
  const article = document.querySelector('article.bd-article') || document.querySelector('main');
  const col = article.getBoundingClientRect().right;
  return Array.from(article.querySelectorAll('table')).map(t => {
    let box = null;
    for (let e = t.parentElement; e && e !== article; e = e.parentElement) {
      const o = getComputedStyle(e).overflowX;
      if (o === 'auto' || o === 'scroll') { box = e.getBoundingClientRect().right; break; }
    }
    return [t.getBoundingClientRect().right, col, box, t.className];
  });
}"""


@pytest.mark.parametrize("width", [1280, 390])
def test_wide_tables_scroll_inside_their_own_box(server, browser, width):
    """A table wider than the text column scrolls inside a box that ends within the column (desktop
    1280 px and phone 390 px)."""
    page = browser.new_page(viewport={"width": width, "height": 900})
    wide = 0
    problems = []
    for name in pages():
        page.goto(f"{server}/{name}.html", wait_until="networkidle")
        for right, col, box, cls in page.evaluate(_TABLE_BOXES):
            if right <= col + 1:
                continue
            wide += 1
            if box is None or box > col + 1:
                problems.append(f"{name}: table.{cls or '-'} ends at {right:.0f} px, column at {col:.0f} px, "
                                f"scroll box {'none' if box is None else f'ends at {box:.0f} px'}")
    page.close()
    assert not problems, "\n".join(problems)
    if width == 390:
        assert wide > 0, "no table is wider than a phone's column: the check above tested nothing"


#: The errata page (``derivations._book.errata_markdown``): the page's and the viewport's width, the article's
#: text column, and for every block its name (the bold equation), classes and box, the boxes of its paragraphs and
#: of its display equations (MathJax containers).  A box: left, right, width, scrollWidth, clientWidth, overflow-x.
_ERRATA_BOXES = """() => {
  const article = document.querySelector('article.bd-article');
  const col = article.getBoundingClientRect();
  const box = e => { const r = e.getBoundingClientRect();
    return [r.left, r.right, r.width, e.scrollWidth, e.clientWidth, getComputedStyle(e).overflowX]; };
  return {page: document.documentElement.scrollWidth, viewport: window.innerWidth,
          column: [col.left, col.right, col.width],
          blocks: Array.from(article.querySelectorAll('div.uavtraj-erratum')).map(b => ({
            name: b.querySelector(':scope > p strong').textContent.trim(), cls: b.className, box: box(b),
            text: Array.from(b.querySelectorAll(':scope > p')).map(box),
            eqs: Array.from(b.querySelectorAll('div.math mjx-container')).map(box)}))};
}"""


@pytest.fixture(scope="module")
def errata_verdicts():
    import derivations
    from derivations._book import ERRATA_KINDS

    return [v for v in derivations.cached_verdicts() if v.status in ERRATA_KINDS]


@pytest.mark.parametrize("width", [1280, 390])
def test_errata_page_fits_the_text_column(server, browser, errata_verdicts, width):
    """One block per erratum, transcription and convention, as wide as the text column and never wider: the prose
    wraps, no equation is cut off; at 1280 px every equation fits, at 390 px one wider than the column scrolls
    inside its own box."""
    page = browser.new_page(viewport={"width": width, "height": 900})
    page.goto(f"{server}/errata.html", wait_until="networkidle")
    page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=30_000)
    page.evaluate("MathJax.startup.promise")
    m = page.evaluate(_ERRATA_BOXES)
    page.close()
    assert m["page"] <= m["viewport"], f"the page scrolls sideways: {m['page']} px wide in a {m['viewport']} px window"
    col_left, col_right, col_width = m["column"]
    assert col_right <= m["viewport"] + 1
    blocks = m["blocks"]
    assert sorted(b["name"] for b in blocks) == sorted(v.equation for v in errata_verdicts)
    for v in errata_verdicts:  # the block of a verdict carries its kind
        assert v.status in next(b["cls"] for b in blocks if b["name"] == v.equation).split(), v.equation
    problems = []
    for b in blocks:
        left, right, w, scroll, client, _ = b["box"]
        if left < col_left - 1 or right > col_right + 1:
            problems.append(f"{b['name']}: block [{left:.0f}, {right:.0f}] px outside the column [{col_left:.0f}, "
                            f"{col_right:.0f}]")
        if w < 0.85 * col_width:
            problems.append(f"{b['name']}: block {w:.0f} px wide in a {col_width:.0f} px column")
        if scroll > client + 1:
            problems.append(f"{b['name']}: content {scroll} px wide spills out of its {client} px block")
        for _, p_right, _, p_scroll, p_client, _ in b["text"]:
            if p_right > right + 1 or p_scroll > p_client + 1:
                problems.append(f"{b['name']}: a paragraph does not wrap ({p_scroll} px in {p_client} px)")
        assert b["eqs"], f"{b['name']}: no equation rendered"
        for _, e_right, _, e_scroll, e_client, overflow in b["eqs"]:
            if e_right > right + 1:
                problems.append(f"{b['name']}: an equation box ends at {e_right:.0f} px, its block at {right:.0f}")
            if e_scroll > e_client + 1:
                if width >= 1280:
                    problems.append(f"{b['name']}: an equation needs {e_scroll} px, has {e_client} px at {width} px")
                elif overflow not in ("auto", "scroll"):
                    problems.append(f"{b['name']}: an equation {e_scroll} px wide is cut off at {e_client} px "
                                    f"(overflow-x {overflow})")
    assert not problems, "\n".join(problems)
