"""BokehJS for the report: one local copy beside the pages, one copy in each executed notebook.

A notebook's ``output_notebook`` output holds megabytes of BokehJS (twice, for classic Jupyter
and JupyterLab); the pages load one shared file instead (:func:`bokehjs_file`), and the executed
notebook offered beside each page keeps a single copy (:func:`dedupe_bokehjs`).
"""

from __future__ import annotations

import html
from pathlib import Path

__all__ = ["dedupe_bokehjs", "nbformat_output", "bokehjs_file"]


def _share_bokehjs(nb, src: str) -> None:
    """Replace the inline BokehJS of ``output_notebook`` by one ``<script src>`` to ``src``."""
    first = True
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        keep = []
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "application/vnd.bokehjs_load.v0+json" in data:
                if first:
                    keep.append(nbformat_output(f"<script src='{html.escape(src)}'></script>"))
                    first = False
                continue
            keep.append(out)
        cell.outputs = keep


def dedupe_bokehjs(nb) -> int:
    """Keep one copy of BokehJS in an executed notebook: the first load output, for JupyterLab.

    A load output holds BokehJS twice (``application/javascript`` for classic Jupyter and
    ``application/vnd.bokehjs_load.v0+json`` for JupyterLab, megabytes each), and a later
    ``output_notebook`` adds another; the executed notebook offered beside a page needs one.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        Changed in place.

    Returns
    -------
    int
        Outputs dropped.
    """
    seen, dropped = False, 0
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        keep = []
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "application/vnd.bokehjs_load.v0+json" in data:
                if seen:
                    dropped += 1
                    continue
                seen = True
                if data.pop("application/javascript", None) is not None:
                    dropped += 1       # the same BokehJS a second time, for classic Jupyter
            keep.append(out)
        cell.outputs = keep
    return dropped


def nbformat_output(html_text: str):
    """A ``display_data`` output holding only ``text/html``.

    Parameters
    ----------
    html_text : str
        The HTML.
    """
    import nbformat
    return nbformat.v4.new_output("display_data", data={"text/html": html_text})


def bokehjs_file(folder: Path) -> str:
    """Write the BokehJS the pages need (core and widgets) once into ``folder``; its file name.

    Parameters
    ----------
    folder : pathlib.Path
        The report folder.
    """
    import bokeh
    from ...ui.plotting import inline_resources
    name = f"bokeh-{bokeh.__version__}.min.js"
    target = Path(folder) / name
    if not target.exists():
        target.write_text("\n;\n".join(inline_resources().js_raw), encoding="utf-8")
    return name
