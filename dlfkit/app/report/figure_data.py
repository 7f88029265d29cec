"""The data beside the pages: what each bokeh figure plotted, read back from the executed notebook.

A figure shown with ``bokeh.io.show`` carries its data sources in the output's JavaScript
(``docs_json``; arrays as base64, large ones gzipped); :func:`plotted_data` decodes them, and the
report writes them as one long CSV per page (:func:`data_csv`) and one wide CSV per figure
with the axes' names and units as column names (:func:`figure_tables`,
:func:`write_figure_csvs`).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

__all__ = ["plotted_data", "data_csv", "figure_tables", "write_figure_csvs"]


def _decode_column(v):
    import base64
    import numpy as np
    if isinstance(v, dict) and v.get("type") == "ndarray":
        arr = v["array"]
        if isinstance(arr, dict) and arr.get("type") == "bytes":
            raw = base64.b64decode(arr["data"])
            if raw[:2] == b"\x1f\x8b":            # bokeh gzips large arrays
                import gzip
                raw = gzip.decompress(raw)
            dtype = np.dtype(v.get("dtype", "float64")).newbyteorder(
                "<" if v.get("order", "little") == "little" else ">")
            return np.frombuffer(raw, dtype=dtype).reshape(v.get("shape", [-1])).tolist()
        return list(arr)
    if isinstance(v, list):
        return [_decode_column(x) for x in v]
    return v


def _walk(obj, found: dict):
    if isinstance(obj, dict):
        if obj.get("type") == "object" and "id" in obj:
            found.setdefault(obj["id"], obj)
        for v in obj.values():
            _walk(v, found)
    elif isinstance(obj, list):
        for v in obj:
            _walk(v, found)


def _attrs(obj, models):
    if isinstance(obj, dict) and set(obj) == {"id"}:
        obj = models.get(obj["id"], obj)
    return obj.get("attributes", {}) if isinstance(obj, dict) else {}


def plotted_data(notebook) -> list[dict]:
    """The data of every bokeh figure in an executed notebook's outputs.

    Parameters
    ----------
    notebook : nbformat.NotebookNode
        An executed notebook whose figures were shown with ``bokeh.io.show``.

    Returns
    -------
    list of dict
        One entry per named data source: ``figure`` (its title), ``source`` (name), ``columns``
        (name -> list of values, arrays decoded).
    """
    out = []
    decoder = json.JSONDecoder()
    for cell in notebook.cells:
        for o in cell.get("outputs", []):
            js = "".join(o.get("data", {}).get("application/javascript", ""))
            at = js.find("const docs_json = ")
            if at < 0:
                continue
            docs, _ = decoder.raw_decode(js[at + len("const docs_json = "):])
            models = {}
            _walk(docs, models)
            seen = set()
            for m in models.values():
                if m.get("name") not in ("Figure", "Plot"):
                    continue
                a = m.get("attributes", {})
                title = _attrs(a.get("title"), models).get("text", "") if a.get("title") else ""
                labels = {}
                for side, key in (("below", "x_label"), ("left", "y_label")):
                    for ax in a.get(side, []) or []:
                        text = _attrs(ax, models).get("axis_label")
                        if isinstance(text, str) and text:
                            labels[key] = text
                            break
                for r in a.get("renderers", []):
                    src_ref = _attrs(r, models).get("data_source")
                    if not src_ref:
                        continue
                    sid = src_ref.get("id")
                    src = models.get(sid, src_ref)
                    sa = src.get("attributes", {})
                    if sid in seen or not sa.get("name"):
                        continue
                    seen.add(sid)
                    data = sa.get("data", {})
                    entries = data.get("entries", []) if isinstance(data, dict) else []
                    out.append({"figure": str(title), "source": sa["name"],
                                "x_label": labels.get("x_label", "x"),
                                "y_label": labels.get("y_label", "y"),
                                "columns": {k: _decode_column(v) for k, v in entries}})
    return out


def data_csv(notebook) -> str:
    """The plotted data of a notebook as one long CSV: figure, source, series, x, y.

    Multi-line sources give one series per curve (its label); sources with an ``x`` column one
    series per other numeric column; probability paper uses the value as x and the standard
    normal quantile z as y.

    Parameters
    ----------
    notebook : nbformat.NotebookNode
        An executed notebook.
    """
    import csv
    import io
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["figure", "source", "series", "x", "y"])

    def num(v):
        return "" if v is None else repr(float(v)) if isinstance(v, (int, float)) else str(v)
    for d in plotted_data(notebook):
        c = d["columns"]
        if "xs" in c and "ys" in c:
            labels = c.get("label") or [str(i) for i in range(len(c["xs"]))]
            for lab, xs, ys in zip(labels, c["xs"], c["ys"]):
                for x, y in zip(xs, ys):
                    w.writerow([d["figure"], d["source"], lab, num(x), num(y)])
        elif "value" in c and "z" in c:
            series = c.get("series") or [""] * len(c["value"])
            for s_, x, y in zip(series, c["value"], c["z"]):
                w.writerow([d["figure"], d["source"], s_, num(x), num(y)])
        elif "x" in c:
            for k, col in c.items():
                if k in ("x", "color", "text") or not isinstance(col, list):
                    continue
                for x, y in zip(c["x"], col):
                    if isinstance(y, (int, float)) or y is None:
                        w.writerow([d["figure"], d["source"], k, num(x), num(y)])
    return buf.getvalue()


def figure_tables(notebook) -> list:
    """The plotted data of each figure as a wide table, columns named by the axes and units.

    Parameters
    ----------
    notebook : nbformat.NotebookNode
        An executed notebook.

    Returns
    -------
    list of (str, pandas.DataFrame)
        Per figure (its title) one table: the x axis's name [unit] then one column per series
        (``"<y axis [unit]>: <series>"``); curves on different x grids are stacked with a
        ``curve`` column instead; probability paper as DLF and z per series.
    """
    import pandas as pd
    by_figure: dict = {}
    for d in plotted_data(notebook):
        c, xl, yl = d["columns"], d["x_label"], d["y_label"]
        frame = None
        if "xs" in c and "ys" in c:
            labels = c.get("label") or [str(i) for i in range(len(c["xs"]))]
            xs = [list(map(float, x)) for x in c["xs"]]
            if xs and all(x == xs[0] for x in xs):
                frame = pd.DataFrame({xl: xs[0], **{f"{yl}: {lab}": list(map(float, y))
                                                    for lab, y in zip(labels, c["ys"])}})
            elif xs:
                frame = pd.concat([pd.DataFrame({"curve": lab, xl: x, yl: list(map(float, y))})
                                   for lab, x, y in zip(labels, xs, c["ys"])], ignore_index=True)
        elif "value" in c and "z" in c:
            frame = pd.DataFrame({"series": c.get("series") or [""] * len(c["value"]),
                                  xl: c["value"], "standard normal quantile z": c["z"]})
        elif "x" in c:
            cols = {k: v for k, v in c.items() if k not in ("x", "color", "text")
                    and isinstance(v, list) and all(isinstance(y, (int, float)) or y is None
                                                    for y in v)}
            names = {k: yl if len(cols) == 1 else f"{yl}: {k}" for k in cols}
            frame = pd.DataFrame({xl: c["x"], **{names[k]: v for k, v in cols.items()}})
        if frame is None or frame.empty:
            continue
        title = d["figure"] or d["source"]
        by_figure.setdefault(title, []).append(frame)
    out = []
    for title, frames in by_figure.items():
        if len(frames) > 1 and all(f.columns[0] == frames[0].columns[0] for f in frames) and \
                all(len(f) == len(frames[0]) and f.iloc[:, 0].equals(frames[0].iloc[:, 0])
                    for f in frames):
            merged = frames[0]
            for f in frames[1:]:
                merged = pd.concat([merged, f.iloc[:, 1:]], axis=1)
            frames = [merged]
        out.append((title, frames[0] if len(frames) == 1 else
                    pd.concat(frames, keys=range(len(frames)), names=["part", None])
                    .reset_index(level=0)))
    return out


def write_figure_csvs(notebook, folder: Path) -> list[str]:
    """One wide CSV per figure (:func:`figure_tables`) in ``folder``; the file names.

    Parameters
    ----------
    notebook : nbformat.NotebookNode
        An executed notebook.
    folder : pathlib.Path
        Created if needed.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    names = []
    for k, (title, frame) in enumerate(figure_tables(notebook), 1):
        slug = re.sub(r"[^a-z0-9]+", "-", title.lower()).strip("-")[:60] or "figure"
        name = f"{k:02d}_{slug}.csv"
        frame.to_csv(folder / name, index=False)
        names.append(name)
    return names
