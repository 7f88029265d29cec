"""Maths in program output: inline TeX in a caption or a table header typeset as MathML.

The Markdown cells of the notebooks typeset their ``$...$`` (KaTeX on the report pages,
JupyterLab's own renderer, Voilà's); text that code writes into an output does not pass through
those renderers (the report's KaTeX leaves program output alone), so :func:`math_html` turns
its ``$...$`` into MathML, which browsers draw natively. :func:`raw_math` finds maths written
as program text instead (``F_c/β``, ``γ^-n``: issue #26), for the tests and the report.
"""

from __future__ import annotations

import html
import re

__all__ = ["RAW_MATH", "raw_math", "math_html", "math_text"]

#: TeX between single dollars (a caption's inline maths, as in a Markdown cell).
_INLINE_TEX = re.compile(r"\$([^$]+?)\$")

#: Maths written as program text instead of typeset (issue #26: "K + F_c/β", "d_i/s_i",
#: "γ^-n", "(23PL^3/1536EI) - 1" on the pages): a caret power, a one-letter subscript after
#: an underscore, a sqrt( call. Text outside ``$...$`` and code spans must match none of them
#: (tests/test_typeset_maths.py scans the notebooks' Markdown, captions and report pages).
RAW_MATH = {
    "caret power": r"[\w)\]\u0370-\u03ff]\^[-+]?[\w({\u0370-\u03ff]",
    "underscore subscript": r"(?<![\w\\])[A-Za-z\u0370-\u03ff]_[A-Za-z0-9]\b",
    "sqrt call": r"\bsqrt\(",
}


_RAW = {k: re.compile(v) for k, v in RAW_MATH.items()}
#: What is not prose to scan: fenced code, code spans, display and inline TeX.
_NOT_PROSE = re.compile(r"```.*?```|(`+).*?\1|\$\$.+?\$\$|\$[^$]+?\$", re.S)


def raw_math(text: str) -> list[str]:
    """The pieces of maths in ``text`` written as program text (:data:`RAW_MATH`) outside
    ``$...$``, ``$$...$$`` and code.

    Parameters
    ----------
    text : str
        Markdown, a caption's sentences or a page's visible text.

    Returns
    -------
    list of str
        ``"kind: ...context..."`` per hit (empty when every formula is typeset).
    """
    prose = _NOT_PROSE.sub(" ", text)
    hits = []
    for kind, pat in _RAW.items():
        for m in pat.finditer(prose):
            hits.append(f"{kind}: {prose[max(0, m.start() - 30):m.end() + 30]!r}")
    return hits


def math_html(text: str) -> str:
    """Plain text with inline TeX (``$K + F_c/\\beta$``) as HTML: the text escaped, the TeX as
    MathML, which browsers typeset natively (the report pages, Voilà and JupyterLab alike;
    KaTeX on the report pages leaves program output alone).

    Parameters
    ----------
    text : str
        Sentences; maths between single dollars.

    Returns
    -------
    str
        HTML (the TeX kept, dollars dropped, where latex2mathml cannot read it).
    """
    try:
        from latex2mathml.converter import convert
    except ImportError:  # pragma: no cover - the notebooks extra brings it
        convert = None
    parts, end = [], 0
    for m in _INLINE_TEX.finditer(text):
        parts.append(html.escape(text[end:m.start()]))
        tex = " ".join(m.group(1).split())
        try:
            parts.append(convert(tex) if convert else html.escape(tex))
        except Exception:                    # noqa: BLE001 - a macro it lacks: the TeX itself
            parts.append(html.escape(tex))
        end = m.end()
    parts.append(html.escape(text[end:]))
    return "".join(parts)


def math_text(text: str) -> str:
    """Plain text of :func:`math_html`'s input: the dollars dropped (a caption's text repr).

    Parameters
    ----------
    text : str
        Sentences; maths between single dollars.
    """
    return _INLINE_TEX.sub(lambda m: m.group(1), text)
