"""What an executed notebook says to its reader: its title, headline result and output text.

They are read from the notebook, not from its HTML page, because the report needs them before
and beside the pages: the navigation bar's titles, the index's rows and the check for outputs
that read like a Python repr.
"""

from __future__ import annotations

import html
import re

__all__ = ["headline", "visible_output_text"]


def visible_output_text(nb) -> str:
    """The text a reader sees of a notebook's outputs (HTML without tags, else plain text).

    Parameters
    ----------
    nb : nbformat.NotebookNode
        An executed notebook.
    """
    parts = []
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if out.get("output_type") == "stream":
                parts.append("".join(out.get("text", "")))
            elif "text/html" in data:
                text = "".join(data["text/html"])
                text = re.sub(r"<(script|style)\b.*?</\1>", " ", text, flags=re.S | re.I)
                parts.append(html.unescape(re.sub(r"<[^>]+>", " ", text)))
            elif "application/javascript" in data or "application/vnd.bokehjs_exec.v0+json" \
                    in data or "application/vnd.bokehjs_load.v0+json" in data:
                continue
            elif "text/plain" in data:
                parts.append("".join(data["text/plain"]))
    return "\n".join(parts)


def headline(notebook) -> str:
    """HTML of the outputs of the cells tagged ``headline`` (the page's main result).

    Parameters
    ----------
    notebook : nbformat.NotebookNode
        An executed notebook.
    """
    parts = []
    for cell in notebook.cells:
        if "headline" not in cell.get("metadata", {}).get("tags", []):
            continue
        for o in cell.get("outputs", []):
            data = o.get("data", {})
            if "text/html" in data:
                parts.append("".join(data["text/html"]))
            elif o.get("output_type") == "stream":
                parts.append(f"<pre>{html.escape(''.join(o.get('text', '')))}</pre>")
            elif "text/plain" in data:
                parts.append(f"<pre>{html.escape(''.join(data['text/plain']))}</pre>")
    return "".join(parts)


def _title(nb) -> str:
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    return ""
