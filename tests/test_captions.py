"""Every number in a figure caption of the book comes from the result the figure draws.

A caption writes a computed number with the glue role ``{glue:text}`TARGET/NAME:FORMAT```;
the page glues it with :func:`uavtraj.reproduce.caption_values` from the rows or data of
``TARGET``.  The source-level tests check that, once the glue roles and the references to
numbered thesis items are removed, no digit is left in a caption, and that every key a
caption pastes is glued on its page from a result of that target.  The book tests check
the quick build: every glued value is one of the values of the quick result of its
target, and every caption shows the values it pastes.
"""

from __future__ import annotations

import ast
import html
import json
import math
import re
from pathlib import Path
from typing import Any, Iterator

import numpy as np
import pytest
import yaml

from uavtraj import reproduce

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"
QUICK = ROOT / "build" / "quick" / "_build"
#: The result cache the quick book is built with (``make test``: ``UAVTRAJ_CACHE``).
TEST_CACHE = ROOT / "build" / "test-cache"

#: A code cell of a MyST notebook: its metadata block (optional) and its source.
CELL = re.compile(r"^```\{code-cell\}[^\n]*\n(.*?)^```[ \t]*$", re.S | re.M)
#: A glue role: ``{glue:text}`KEY:FORMAT``` (or ``{glue}`KEY```); group 1 is the key with its format.
GLUE_ROLE = re.compile(r"\{glue(?::[a-z]+)?\}`([^`]*)`")

#: A number of a thesis item: 4, 4.2, 5.2.7, 4.12.34.
_ITEM = r"\d+(?:\.\d+)*"
#: One item number or a list/range of them: "6.4 and 6.5", "4.12.34-4.12.36", "4.5 to 4.7".
_ITEMS = rf"{_ITEM}(?:\s*(?:-|–|\band\b|\bto\b)\s*{_ITEM})*"
#: A reference to a numbered item of the thesis: a figure, table, equation, section,
#: theorem, example or chapter named by its number ("thesis fig. 4.2", "figs. 6.4 and 6.5",
#: "table 3.2", "eq. 5.2.7", "eqs. 4.12.34-4.12.36", "section 6.6.1", "Theorem 2",
#: "Example 2", "chapter 5", "chapter-5").  Appendices are named by letters, so they carry
#: no digit.  Only these keywords make a number a reference: a bare "6.6.1" is not one.
THESIS_REF = re.compile(
    rf"\b(?:figs?\.|figures?|tables?|eqs?\.|equations?|sections?|theorems?|examples?|chapters?)[ \t-]*{_ITEMS}",
    re.I)
#: The index of a symbol in math, which names it and is no value: ``q_1``, ``R_0``, ``s_{k_1}``, ``\log_{10}``.
SUBSCRIPT = re.compile(r"_(?:\{(?:[^{}]|\{[^{}]*\})*\}|[0-9A-Za-z])")
MATH = re.compile(r"\$[^$]*\$")
#: "2D", "3D": words (two- and three-dimensional), not numbers.
DIMENSIONS = re.compile(r"\b[23]D\b")
#: The name of a function, module or variable in code font: `PathGen3D`, `uavtraj.coop.loiter`.
CODE_NAME = re.compile(r"`[A-Za-z_][\w.]*`")


def pages() -> list[Path]:
    return sorted(BOOK.glob("*.md"))


def cells(text: str) -> Iterator[tuple[dict[str, Any], str]]:
    """``(metadata, source)`` of every code cell of a MyST notebook, in page order."""
    for m in CELL.finditer(text):
        body = m.group(1)
        meta: dict[str, Any] = {}
        if body.startswith("---\n"):
            head, body = body[4:].split("\n---\n", 1)
            meta = yaml.safe_load(head) or {}
        else:
            lines = body.split("\n")
            while lines and lines[0].startswith(":"):   # short form ``:tags: [...]``
                key, _, value = lines.pop(0)[1:].partition(":")
                meta[key.strip()] = yaml.safe_load(value)
            body = "\n".join(lines)
        yield meta, body


def figure_caption(meta: dict[str, Any]) -> str | None:
    return ((meta.get("mystnb") or {}).get("figure") or {}).get("caption")


def captions(text: str) -> list[tuple[str, str]]:
    """``(figure name, caption)`` of every figure cell of a page."""
    out = []
    for meta, _ in cells(text):
        cap = figure_caption(meta)
        if cap is not None:
            out.append((meta["mystnb"]["figure"].get("name", ""), str(cap)))
    return out


def glue_keys(caption: str) -> list[str]:
    """The keys a caption pastes (``TARGET/NAME``, without the format)."""
    return [k.split("::")[-1].rsplit(":", 1)[0] if k.count(":") else k for k in GLUE_ROLE.findall(caption)]


def strip_references(caption: str) -> str:
    """``caption`` without glue roles, references to numbered thesis items, indices of math symbols, the
    words "2D" and "3D" and names in code font."""
    text = GLUE_ROLE.sub(" ", caption)
    text = THESIS_REF.sub(" ", text)
    text = DIMENSIONS.sub(" ", text)
    text = CODE_NAME.sub(" ", text)
    return MATH.sub(lambda m: SUBSCRIPT.sub("", m.group(0)), text)


def _code(source: str) -> str:
    """A cell's Python source without IPython magics and shell escapes."""
    return "\n".join("" if line.lstrip().startswith(("%", "!")) else line for line in source.split("\n"))


def glued_on_page(text: str) -> list[tuple[int, str]]:
    """``(cell index, "TARGET/NAME")`` of every value a page glues with ``caption_values(res, NAME=...)``.

    ``res`` must be a name bound, in an earlier or the same cell, to ``reproduce.show(TARGET)``
    or ``reproduce.run(TARGET)``; the target of that binding is the key's target.
    """
    bound: dict[str, str] = {}
    out = []
    for k, (_, source) in enumerate(cells(text)):
        try:
            tree = ast.parse(_code(source))
        except SyntaxError:
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.Assign) and isinstance(node.value, ast.Call):
                f = node.value.func
                args = node.value.args
                if (isinstance(f, ast.Attribute) and f.attr in ("show", "run") and isinstance(f.value, ast.Name)
                        and f.value.id == "reproduce" and args and isinstance(args[0], ast.Constant)):
                    for t in node.targets:
                        if isinstance(t, ast.Name):
                            bound[t.id] = args[0].value
        for node in ast.walk(tree):
            if isinstance(node, ast.Call):
                f = node.func
                name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", None)
                if name != "caption_values" or not node.args or not isinstance(node.args[0], ast.Name):
                    continue
                target = bound.get(node.args[0].id)
                assert target is not None, f"caption_values({node.args[0].id}, ...) of a name not bound to a result"
                out.extend((k, f"{target}/{kw.arg}") for kw in node.keywords if kw.arg is not None)
    return out


# -- source level ---------------------------------------------------------------------------------------------
def test_reference_pattern():
    """The pattern removes references to numbered thesis items, and nothing else."""
    assert re.search(r"\d", strip_references("One box, $N = 130$ (thesis fig. 4.2)"))
    assert re.search(r"\d", strip_references("the 10 % enlarged soft boxes"))
    assert re.search(r"\d", strip_references("scenario 23 of 6.6.1"))
    assert re.search(r"\d", strip_references("$q_1 = 10^{-4}$"))
    assert re.search(r"\d", strip_references("a bound of `320` km"))
    for ok in ("(thesis fig. 4.2)", "thesis figs. 6.4 and 6.5", "the printed table 3.2", "eq. 5.2.7",
               "eqs. 4.12.34-4.12.36", "section 6.6.1", "Theorem 2", "Example 2", "chapter-5 model",
               "thesis' table 6.2", "$q_1$, $\\alpha_1/\\alpha_2$, $s_{k_1}$, $\\log_{10}$",
               "{glue:text}`ex-4.9/N:d` steps", "3D path", "Appendix A `PathGen3D`"):
        assert not re.search(r"\d", strip_references(ok)), ok


def test_every_page_has_captions_to_check():
    assert sum(len(captions(md.read_text())) for md in pages()) >= 90


@pytest.mark.parametrize("md", pages(), ids=lambda p: p.stem)
def test_caption_numbers_are_glued(md):
    """No digit in a caption but in glue roles and references to numbered thesis items."""
    bad = [(name, cap) for name, cap in captions(md.read_text()) if re.search(r"\d", strip_references(cap))]
    assert not bad, "\n".join(f"book/{md.name} {name}: {strip_references(cap)!r}" for name, cap in bad)


@pytest.mark.parametrize("md", pages(), ids=lambda p: p.stem)
def test_caption_keys_are_glued_on_the_page_from_their_target(md):
    """Every key a caption pastes is a registered target's, glued by ``caption_values`` before the figure."""
    ids = {t.id for t in reproduce.targets()}
    text = md.read_text()
    glued = glued_on_page(text)
    for k, (meta, _) in enumerate(cells(text)):
        cap = figure_caption(meta)
        if cap is None:
            continue
        for key in glue_keys(str(cap)):
            target, _, name = key.rpartition("/")
            assert target in ids, f"book/{md.name}: caption key {key!r} names no registered target"
            assert name, f"book/{md.name}: caption key {key!r} has no name"
            before = {g for j, g in glued if j <= k}
            assert key in before, (f"book/{md.name}: caption key {key!r} is not glued by caption_values(...) of "
                                   f"a result of {target!r} before its figure")


# -- the quick build ------------------------------------------------------------------------------------------
def _values(obj: Any) -> Iterator[Any]:
    """Every scalar of a result's rows or data: dict values, list items and array elements, flattened."""
    if isinstance(obj, dict):
        for v in obj.values():
            yield from _values(v)
    elif isinstance(obj, (list, tuple)):
        for v in obj:
            yield from _values(v)
    elif isinstance(obj, np.ndarray):
        yield from _values(obj.tolist())
    elif isinstance(obj, np.generic):
        yield obj.item()
    else:
        yield obj


def _numbers_and_strings(res: Any) -> tuple[np.ndarray, set[str]]:
    vals = list(_values(res.rows)) + list(_values(res.data))
    nums = np.array([float(v) for v in vals if isinstance(v, (int, float)) and not isinstance(v, bool)
                     and math.isfinite(v)], dtype=float)
    return nums, {v for v in vals if isinstance(v, str)}


def _glued(page: Path) -> dict[str, Any]:
    """The values a built page glued: ``{key: value}``, a number or a string where the text is one."""
    out = {}
    for key, entry in json.loads(page.read_text()).items():
        text = entry["data"]["text/plain"]
        try:
            out[key] = ast.literal_eval(text)
        except (ValueError, SyntaxError):
            out[key] = text
    return out


@pytest.fixture
def quick_cache(monkeypatch):
    """The result cache of the quick build, so that the results compared are those the book drew."""
    if TEST_CACHE.is_dir():
        monkeypatch.setenv("UAVTRAJ_CACHE", str(TEST_CACHE))


@pytest.mark.book
def test_glued_values_are_values_of_their_quick_result(quick_cache):
    built = sorted((QUICK / "jupyter_execute").glob("*.glue.json"))
    assert built, "run `make book-quick` first"
    seen = 0
    for page in built:
        for key, value in _glued(page).items():
            target, _, name = key.rpartition("/")
            if not target:
                continue   # a glue of the page itself, not a caption value
            res = reproduce.run(target, "quick")
            nums, strings = _numbers_and_strings(res)
            where = f"{page.name}: {key} = {value!r}"
            assert not isinstance(value, bool), f"{where}: glue a number or a string, not a truth value"
            if isinstance(value, (int, float)):
                assert np.any(np.isclose(nums, float(value), rtol=1e-9, atol=0.0)), \
                    f"{where} is none of the values of the quick result of {target}"
            else:
                assert isinstance(value, str), where
                assert value in strings or value in res.title, \
                    f"{where} is none of the strings of the quick result of {target}"
            seen += 1
    assert seen >= 40


def _figure_html(text: str, name: str) -> str | None:
    """The ``<figure id="NAME">...</figure>`` of a built page."""
    m = re.search(rf'<figure[^>]*\bid="{re.escape(name)}"[^>]*>(.*?)</figure>', text, re.S)
    return m.group(1) if m else None


@pytest.mark.book
def test_captions_show_their_glued_values():
    assert (QUICK / "html" / "index.html").exists(), "run `make book-quick` first"
    checked = 0
    for md in pages():
        figs = [(name, cap) for name, cap in captions(md.read_text()) if glue_keys(cap)]
        if not figs:
            continue
        text = (QUICK / "html" / f"{md.stem}.html").read_text()
        for name, cap in figs:
            fig = _figure_html(text, name)
            assert fig is not None, f"{md.stem}.html has no figure {name!r}"
            m = re.search(r"<figcaption>(.*?)</figcaption>", fig, re.S)
            assert m, f"{md.stem}.html: figure {name!r} has no caption"
            spans = re.findall(r'<span class="pasted-text">([^<]*)</span>', m.group(1))
            assert len(spans) == len(glue_keys(cap)), (f"{md.stem}.html: figure {name!r} shows {len(spans)} of "
                                                       f"the {len(glue_keys(cap))} values its caption pastes")
            assert all(s.strip() for s in spans), f"{md.stem}.html: figure {name!r} pastes an empty value"
            assert "{glue" not in html.unescape(m.group(1)), f"{md.stem}.html: figure {name!r} shows a raw role"
            checked += 1
    assert checked >= 20
