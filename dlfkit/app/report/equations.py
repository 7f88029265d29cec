"""The pages' equations: TeX to MathML, or numbered display equations typeset by the local KaTeX.

With a KaTeX copy beside the pages (:func:`katex_folder`) the browser typesets the TeX with
KaTeX's own fonts and the page's display equations are numbered per notebook (1.1, 1.2, ... on
notebook 01; the paper's keep the paper's numbers); without it the TeX becomes MathML, which
browsers draw natively. Either way no MathJax is fetched from a CDN, so the pages open offline.
"""

from __future__ import annotations

import html
import re
from pathlib import Path

__all__ = ["math_to_mathml", "number_equations", "equation_prefix", "katex_folder"]


# inline math may wrap onto the next line (not across a paragraph break)
_MATH = re.compile(r"(`+)(?:.|\n)*?\1|\$\$(.+?)\$\$|\$((?:[^$\n]|\n(?!\s*\n))+?)\$", re.S)


def math_to_mathml(markdown: str) -> str:
    """Replace ``$...$`` and ``$$...$$`` TeX in Markdown by MathML (latex2mathml).

    Code spans are left alone. Browsers draw MathML natively, so the report needs no MathJax
    from a CDN to show its equations offline.

    Parameters
    ----------
    markdown : str
        A Markdown cell's source.
    """
    from latex2mathml.converter import convert

    def sub(m):
        if m.group(1):                       # a code span: keep as written
            return m.group(0)
        tex, display = (m.group(2), "block") if m.group(2) is not None else (m.group(3), "inline")
        try:
            return convert(" ".join(tex.split()), display=display)
        except Exception:                    # latex2mathml lacks a macro: keep the TeX
            return m.group(0)
    return _MATH.sub(sub, markdown)


_DISPLAY = re.compile(r"(`+)(?:.|\n)*?\1|\$\$(.+?)\$\$", re.S)


def number_equations(markdown: str, start: int = 1, prefix: str = "") -> tuple[str, int]:
    """Number the display equations (``$$...$$``) of a Markdown cell: ``\\tag{n}`` added.

    An equation with its own ``\\tag`` keeps it: the paper's equations carry the paper's
    number (``\\tag{Eq 17}``), so the page's own numbering, for the equations derived here, is
    told apart by its ``prefix`` (the notebook's number: ``(1.1)`` on notebook 01). Code spans
    are left alone.

    Parameters
    ----------
    markdown : str
        A Markdown cell's source.
    start : int
        Number of the first equation.
    prefix : str
        Text before each number (e.g. ``"1."``).

    Returns
    -------
    (str, int)
        The source and the number the next equation gets.
    """
    n = start

    def sub(m):
        nonlocal n
        if m.group(1) or "\\tag" in m.group(2):
            return m.group(0)
        out = f"$${m.group(2).rstrip()} \\tag{{{prefix}{n}}}$$"
        n += 1
        return out
    return _DISPLAY.sub(sub, markdown), n


def equation_prefix(stem: str) -> str:
    """The prefix of a page's own equation numbers: ``"1."`` for ``01_truck_models``.

    Parameters
    ----------
    stem : str
        The notebook's file name without extension.
    """
    m = re.match(r"(\d+)_", stem)
    return f"{int(m.group(1))}." if m else ""


def katex_folder(folder: Path) -> str:
    """Copy the KaTeX shipped with dlfkit (``dlfkit/app/static/katex``) into ``folder``.

    Parameters
    ----------
    folder : pathlib.Path
        The report folder.

    Returns
    -------
    str
        The copy's folder name, relative to the pages.
    """
    import shutil
    source = Path(__file__).parent.parent / "static" / "katex"      # dlfkit/app/static
    target = Path(folder) / "katex"
    shutil.copytree(source, target, dirs_exist_ok=True)
    return "katex"


def _katex_head(folder: str) -> str:
    f = html.escape(folder)
    return (f"<link rel='stylesheet' href='{f}/katex.min.css'>"
            f"<script defer src='{f}/katex.min.js'></script>"
            f"<script defer src='{f}/contrib/auto-render.min.js'></script>"
            "<script>document.addEventListener('DOMContentLoaded', function () {"
            "renderMathInElement(document.body, {delimiters: ["
            "{left: '$$', right: '$$', display: true}, {left: '$', right: '$', display: false}],"
            " ignoredClasses: ['dlf-nav', 'jp-OutputArea'], throwOnError: false});"
            "});</script>"
            "<style>.katex-display { margin: .6em 0; } .katex { font-size: 1.08em; }"
            " .katex-display > .katex { text-align: center; }</style>")
