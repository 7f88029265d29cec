"""One report page: an executed notebook as a standalone HTML page that opens offline.

nbconvert's lab template, through dlfkit's own (``dlfkit/app/templates/dlfkit_offline``, which
loads neither MathJax nor require.js from a CDN), plus the page furniture: a navigation bar
(index, previous, next, the data files), the parameters as a table, and code hidden behind a
"show code" button so that a page reads as results first.
"""

from __future__ import annotations

import html
import json
import re
from pathlib import Path

from .bokehjs import _share_bokehjs
from .contents import _title
from .equations import _katex_head, equation_prefix, math_to_mathml, number_equations
from .parameters import parameters_table, show_parameters_used

__all__ = ["to_html", "number_figures"]


#: Page furniture: the navigation bar, the parameters table and the code toggle.
_PAGE_CSS = """
<style>
nav.dlf-nav { position: sticky; top: 0; z-index: 10; background: #f6f8fa;
  border-bottom: 1px solid #d0d7de; padding: .45rem 1rem; font: 14px system-ui, sans-serif;
  display: flex; gap: 1.2rem; align-items: center; flex-wrap: nowrap; }
nav.dlf-nav a { color: #0550ae; text-decoration: none; white-space: nowrap; flex: none; }
/* one line at 1366 px (issue #26): the neighbours' long titles give way, cut with an ellipsis
   (the full title in the link's tooltip) */
nav.dlf-nav a.dlf-prev, nav.dlf-nav a.dlf-next { flex: 0 1 auto; min-width: 6em;
  overflow: hidden; text-overflow: ellipsis; }
nav.dlf-nav button { flex: none; }
nav.dlf-nav a:hover { text-decoration: underline; }
nav.dlf-nav .dlf-spacer { flex: 1; }
nav.dlf-nav button { font: inherit; padding: .15rem .6rem; cursor: pointer; }
table.dlf-params { border-collapse: collapse; font-size: 90%; margin: .3rem 0 1rem; }
table.dlf-params td, table.dlf-params th { border-bottom: 1px solid #ddd; padding: .2rem .6rem;
  text-align: left; vertical-align: top; }
table.dlf-params tr.dlf-set td { font-weight: 600; }
body:not(.dlf-show-code) .jp-CodeCell .jp-Cell-inputWrapper,
body:not(.dlf-show-code) .jp-CodeCell .jp-InputArea,
body:not(.dlf-show-code) .jp-CodeCell.celltag_parameters,
body:not(.dlf-show-code) .jp-OutputPrompt,
body:not(.dlf-show-code) .jp-InputPrompt { display: none; }
body:not(.dlf-show-code) .jp-CodeCell.dlf-no-output { display: none; }
table.dlf-table { border-collapse: collapse; margin: .4rem 0 1rem; font-size: 92%; }
span.dlf-figno { font-style: normal; font-weight: 600; }
/* a handout reads as prose: a result sentence (dlfkit.ui.captions.result) in the page's type,
   and printed output (a headline's sentence; nbconvert marks a stream text/plain) in it too,
   not a monospace dump (issue #26) */
p.dlf-result { margin: .4rem 0 .8rem; }
.jp-RenderedText[data-mime-type="text/plain"] pre {
  font-family: var(--jp-content-font-family); font-size: var(--jp-content-font-size1);
  line-height: var(--jp-content-line-height); white-space: pre-wrap; margin: .4rem 0 .8rem; }
/* JupyterLab's output CSS breaks a line anywhere (word-break: break-all), so printed words
   were cut at the right edge ("dynami / c", issue #26): lines break between words, and inside
   one only when it is longer than the line */
.jp-OutputArea-output pre { word-break: normal; overflow-wrap: break-word; }
@media print {
  nav.dlf-nav, #dlf-toggle-code, details.dlf-parameters summary::marker { display: none; }
  body { background: #fff; }
  .jp-OutputArea-output, .bk-Figure, .bk-Column, .bk-Row, table, figure, pre {
    break-inside: avoid; page-break-inside: avoid; }
  h1, h2, h3 { break-after: avoid; page-break-after: avoid; }
  .jp-OutputArea-output { max-width: 100%; overflow: visible; }
  /* a wide table prints in smaller type rather than scaling the whole page down (issue #26);
     the figures are narrowed to the page by dlfkit.app.pdf.FIT_FIGURES_JS */
  table.dlf-table { font-size: 8pt; max-width: 100%; }
  table.dlf-table th, table.dlf-table td { padding: 2px 4px; }
}
</style>
"""


_TOGGLE_JS = """
<script>
function dlfToggleCode(button) {
  const shown = document.body.classList.toggle('dlf-show-code');
  button.textContent = shown ? 'hide code' : 'show code';
  button.setAttribute('aria-pressed', shown ? 'true' : 'false');
}
</script>
"""


def _nav_bar(nav: dict) -> str:
    esc = html.escape
    parts = ["<nav class='dlf-nav' aria-label='report'>",
             "<a class='dlf-index' href='index.html'>&#8962; index</a>"]
    for key, arrow in (("prev", "&larr; "), ("next", "")):
        item = nav.get(key)
        if item:
            text = f"{arrow}{esc(item['title'])}" + (" &rarr;" if key == "next" else "")
            parts.append(f"<a class='dlf-{key}' rel='{key}' href='{esc(item['href'])}' "
                         f"title='{esc(item['title'])}'>{text}</a>")
    parts.append("<span class='dlf-spacer'></span>")
    if nav.get("figures"):
        parts.append(f"<a class='dlf-figures' href='{esc(nav['figures'])}'>one CSV per "
                     "figure</a>")
    for key, label in (("csv", "data (CSV)"), ("ipynb", "executed notebook")):
        if nav.get(key):
            parts.append(f"<a class='dlf-{key}' href='{esc(nav[key])}' "
                         f"download='{esc(nav[key])}'>{label}</a>")
    parts.append("<button type='button' id='dlf-toggle-code' aria-pressed='false' "
                 "onclick='dlfToggleCode(this)'>show code</button></nav>")
    return "".join(parts)


def number_figures(body: str, prefix: str) -> str:
    """Number a page's figure captions: each "*What to notice:*" (a Markdown caption under its
    figure, or :func:`dlfkit.ui.captions.notice` from the figure's cell) becomes
    "Figure 6.3. What to notice:", in page order.

    Parameters
    ----------
    body : str
        The page's HTML.
    prefix : str
        The page's number prefix (:func:`equation_prefix`: ``"6."`` for notebook 06).

    Returns
    -------
    str
    """
    count = iter(range(1, 10_000))
    return re.sub(r"<em>What to notice:</em>",
                  lambda m: f"<em><span class='dlf-figno'>Figure {prefix}{next(count)}.</span> "
                            "What to notice:</em>", body)


def _visible_outputs(cell) -> bool:
    for out in cell.get("outputs", []):
        data = out.get("data", {})
        if out.get("output_type") == "stream" or out.get("output_type") == "error":
            return True
        if set(data) - {"application/vnd.bokehjs_load.v0+json"}:
            text = "".join(data.get("text/html", ""))
            if text.strip().startswith("<script src=") and len(data) == 1:
                continue
            return True
    return False


def to_html(notebook, path: Path, *, nav: dict | None = None, parameters: dict | None = None,
            declared: dict | None = None, bokeh_js: str | None = None,
            katex: str | None = None) -> Path:
    """Write an executed notebook as a standalone HTML page that opens offline.

    Widget state is dropped so the page does not try to fetch the widget manager from unpkg;
    the math is turned into MathML (:func:`math_to_mathml`) and the page template
    (``dlfkit/app/templates/dlfkit_offline``, nbconvert's lab template) loads neither MathJax
    nor require.js from a CDN. The page is titled with the notebook's ``# heading``; papermill's
    injected-parameters cell is left out (the parameters show as a table instead); code is
    hidden until the page's "show code" button is pressed.

    Parameters
    ----------
    notebook : nbformat.NotebookNode
        The executed notebook.
    path : pathlib.Path
        Where to write the page.
    nav : dict, optional
        Navigation: ``prev`` and ``next`` (each ``{"href", "title"}`` or None), ``csv`` and
        ``ipynb`` (file names beside the page).
    parameters : dict, optional
        The values injected for this run.
    declared : dict, optional
        The notebook's declared parameters (``papermill.inspect_notebook``); with it the page
        shows a parameters table.
    bokeh_js : str, optional
        File name (beside the page) of a shared BokehJS (:func:`bokehjs_file`); without it
        BokehJS stays inline in the page.
    katex : str, optional
        Folder (beside the page) of the KaTeX copy (:func:`katex_folder`): the TeX is then
        typeset by KaTeX in the browser, with its own fonts, display equations numbered
        (:func:`number_equations`); without it the math is MathML.
    """
    import nbformat
    from nbconvert import HTMLExporter
    nb = nbformat.from_dict(json.loads(json.dumps(notebook)))
    nb.metadata.pop("widgets", None)
    title = _title(nb) or Path(path).stem
    nb.metadata["title"] = title
    nb.cells = [c for c in nb.cells
                if "injected-parameters" not in c.get("metadata", {}).get("tags", [])]
    if parameters:
        for c in nb.cells:
            if "parameters" in c.get("metadata", {}).get("tags", []):
                c.source = show_parameters_used(c.source, parameters)
    if bokeh_js:
        _share_bokehjs(nb, bokeh_js)
    equation = 1
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            if katex:
                cell.source, equation = number_equations(cell.source, equation,
                                                         equation_prefix(Path(path).stem))
            else:
                cell.source = math_to_mathml(cell.source)
        elif cell.cell_type == "code" and not _visible_outputs(cell):
            tags = cell.metadata.setdefault("tags", [])
            if "dlf-no-output" not in tags:
                tags.append("dlf-no-output")
    if declared:
        table = parameters_table(parameters or {}, declared)
        if table:
            at = 1 if nb.cells and nb.cells[0].cell_type == "markdown" else 0
            nb.cells.insert(at, nbformat.v4.new_markdown_cell(table))
    templates = Path(__file__).parent.parent / "templates"            # dlfkit/app/templates
    exporter = HTMLExporter(template_name="dlfkit_offline",
                            extra_template_basedirs=[str(templates)])
    body, _ = exporter.from_notebook_node(nb)
    body = body.replace("celltag_dlf-no-output", "dlf-no-output")
    body = re.sub(r"<td>NaN</td>", "<td>–</td>", body)
    body = number_figures(body, equation_prefix(Path(path).stem))
    head = _PAGE_CSS + _TOGGLE_JS + (_katex_head(katex) if katex else "")
    body = body.replace("</head>", head + "</head>", 1)
    nav = dict(nav or {})
    body = re.sub(r"(<body[^>]*>)", lambda m: m.group(1) + _nav_bar(nav), body, count=1)
    Path(path).write_text(body, encoding="utf-8")
    return Path(path)
