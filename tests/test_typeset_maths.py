"""Maths on the pages is typeset, not program text (issue #26 item 13).

"K + F_c/β", "d_i/s_i", "γ^-n" and "(23PL^3/1536EI) - 1" were seen in prose and captions.
Markdown writes maths between dollars (KaTeX on the report pages); text that code puts into an
output (a computed caption, a table's header or caption) writes it between dollars too and
:func:`dlfkit.ui.maths.math_html` turns it into MathML; widget labels and plot legends, which
are plain text, use Unicode or words. tests/test_browser.py scans the built report pages.
"""

import ast
import re
from pathlib import Path

import nbformat
import pytest

from dlfkit.ui import captions as C
from dlfkit.ui import tables as T
from dlfkit.ui.maths import math_html, math_text, raw_math

ROOT = Path(__file__).resolve().parents[1]
BOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))


@pytest.mark.parametrize("raw", ["K + F_c/β", "d_i/s_i", "the PSD falls as γ^-n",
                                 "(23PL^3/1536EI) - 1", "SD/sqrt(n)"])
def test_raw_math_is_found(raw):
    assert raw_math(f"the text says {raw} here")


@pytest.mark.parametrize("fine", [
    "locks at $K + F_c/\\beta$", "$$\\mathrm{DLF}_i = \\frac{d_i}{s_i}$$", "`n_samples` crossings",
    "lift_off_fraction and n_samples are names", "S = a·γ⁻ⁿ", "```\nx_i = y^2\n```",
    "cm²/(c/m)", "10⁻⁶ m³"])
def test_typeset_math_code_and_names_are_not(fine):
    assert raw_math(fine) == []


@pytest.mark.parametrize("book", BOOKS, ids=lambda p: p.stem)
def test_markdown_has_no_untypeset_maths(book):
    nb = nbformat.read(book, as_version=4)
    hits = [h for c in nb.cells if c.cell_type == "markdown" for h in raw_math(c.source)]
    assert not hits, "\n".join(hits)


def _shown_strings(source: str):
    """String constants of a code cell that reach the page: not dict keys, subscripts or
    comparisons (names of columns), not comments (ast drops them)."""
    tree = ast.parse(source)
    hidden = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Dict):
            hidden.update(id(k) for k in node.keys if k is not None)
        elif isinstance(node, ast.Subscript):
            hidden.update(id(n) for n in ast.walk(node.slice))
        elif isinstance(node, ast.Compare):
            hidden.update(id(n) for n in ast.walk(node))
        elif isinstance(node, ast.Call) and getattr(node.func, "attr", "") in {
                "assign", "pivot", "drop", "set_index", "rename", "loc", "str", "endswith",
                "contains", "replace"}:
            hidden.update(id(n) for a in node.args for n in ast.walk(a))
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) \
                and id(node) not in hidden:
            yield node.value


@pytest.mark.parametrize("book", BOOKS, ids=lambda p: p.stem)
def test_computed_captions_and_headers_have_no_untypeset_maths(book):
    nb = nbformat.read(book, as_version=4)
    hits = [f"{book.stem}: {h}" for c in nb.cells if c.cell_type == "code"
            for s in _shown_strings(c.source) for h in raw_math(s)]
    assert not hits, "\n".join(hits)


def test_panels_and_ui_text_have_no_untypeset_maths():
    hits = []
    for path in sorted((ROOT / "dlfkit" / "ui").rglob("*.py")):
        if path.name in {"plotting.py", "base.py", "maths.py"}:  # plotting, base: see report
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        docs = {id(n.body[0].value) for n in ast.walk(tree)
                if isinstance(n, (ast.Module, ast.FunctionDef, ast.ClassDef))
                and n.body and isinstance(n.body[0], ast.Expr)
                and isinstance(n.body[0].value, ast.Constant)}
        # dict keys are data's names (tables._UNIT_TEXT maps "cm^2/(c/m)" to "cm²/(c/m)")
        docs |= {id(k) for n in ast.walk(tree) if isinstance(n, ast.Dict) for k in n.keys}
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) \
                    and id(node) not in docs:
                hits += [f"{path.name}:{node.lineno}: {h}" for h in raw_math(node.value)]
    assert not hits, "\n".join(hits)


def test_math_html_typesets_captions_headers_and_labels():
    html = math_html("strokes lock at $K + F_c/\\beta$ <here>")
    assert "<math" in html and "<msub><mi>F</mi><mi>c</mi></msub>" in html
    assert "&lt;here&gt;" in html and "$" not in html
    assert math_text("at $K + F_c/\\beta$") == "at K + F_c/\\beta"
    note = C.notice("the slope is $K + F_c/\\beta$")
    assert "<math" in note.data and "$" not in note.data
    import pandas as pd
    sty = T.table(pd.DataFrame({"x": [1.0]}), {"x": "Coulomb $4F_cX$ [in·lb]"},
                  caption="against $4F_cX$")
    out = sty.to_html()
    assert out.count("<math") == 2 and "$" not in out
    q = T.quantities({"deflection $/\\, (23PL^3/1536EI) - 1$": True}).to_html()
    assert "<msup><mi>L</mi><mn>3</mn></msup>" in q and "^" not in re.sub(r"<[^>]+>", "", q)
