"""The panel's export: :class:`PanelExport`, the part of :class:`~dlfkit.ui.panels.base.Panel`
that gives the plotted series as CSV ("download data") and the crossing as code ("copy as
code")."""

from __future__ import annotations

import html

import numpy as np

__all__ = ["PanelExport"]


class PanelExport:
    """Export of a :class:`~dlfkit.ui.panels.base.Panel` (a base class of it): the plotted
    series as CSV, and a Python snippet that reproduces the crossing."""

    # ------------------------------------------------------------------ export
    def data_csv(self) -> str:
        """The plotted series as CSV (display units): figure, series, x, y, x_unit, y_unit.

        Multi-line sources give one series per curve (its label), the others one series per
        column against ``x``; the numbers are those the figures plot, written exactly.
        """
        import csv
        import io
        self._ensure_ready()
        if self._error:
            # the figures still hold the last crossing that computed: never export it as this one
            raise ValueError(f"the last update failed ({self._error}); nothing current to "
                             "export: change the settings back into range first")
        buf = io.StringIO()
        out = csv.writer(buf, lineterminator="\n")
        out.writerow(["figure", "series", "x", "y", "x_unit", "y_unit"])
        for name, fig in self.figures.items():
            spec = fig.tags[0] if fig.tags and isinstance(fig.tags[0], dict) else {}
            xu, yu = spec.get("x_unit", ""), spec.get("y_unit", "")
            done = set()
            for r in fig.renderers:
                src = getattr(r, "data_source", None)
                if src is None or src.name is None or src.id in done:
                    continue
                done.add(src.id)
                d = src.data
                if "xs" in d and "ys" in d:
                    for lab, xs, ys in zip(d.get("label", []), d["xs"], d["ys"]):
                        for x, y in zip(np.asarray(xs, float), np.asarray(ys, float)):
                            out.writerow([name, lab, repr(float(x)), repr(float(y)), xu, yu])
                elif "x" in d:
                    for col, vals in d.items():
                        arr = np.asarray(vals)
                        if col == "x" or arr.dtype.kind not in "fiu":
                            continue
                        series = col if src.name in (name, None) else f"{src.name}: {col}"
                        for x, y in zip(np.asarray(d["x"], float), arr.astype(float)):
                            out.writerow([name, series, repr(float(x)), repr(float(y)), xu, yu])
        return buf.getvalue()

    def to_code(self) -> str:
        """A Python snippet reproducing the panel's crossing with ``dlfkit.simulate``.

        See :meth:`dlfkit.scenario.CrossingSettings.to_code`; exec'd, it gives the crossing
        panel's DLF.
        """
        return self.settings.to_code()

    def _stem(self) -> str:
        return type(self).__name__.strip("_").lower().replace("panel", "") or "panel"

    def download_html(self) -> str:
        """HTML of a link to :meth:`data_csv` as a file (a data URL), clicked once on arrival."""
        import base64
        csv_b64 = base64.b64encode(self.data_csv().encode()).decode()
        return (f"<a class='dlf-download' download='dlfkit-{self._stem()}.csv' "
                f"href='data:text/csv;base64,{csv_b64}'>&#11015; dlfkit-{self._stem()}.csv</a>"
                "<img alt='' style='display:none' src='data:,' "
                "onerror=\"this.previousElementSibling.click(); this.remove();\">")

    def offer_download(self) -> None:
        """Make the CSV of the plotted series and hand it to the browser as a download."""
        if self._download is not None:
            self._download.value = ""
            self._download.value = self.download_html()

    def _export_html(self) -> str:
        import base64
        if self._error:
            return ("<div class='dlf-export-bar' style='color:#b00'>nothing to export: the last "
                    f"update failed ({html.escape(self._error)})</div>")
        stem = self._stem()
        code = self.to_code()
        code_b64 = base64.b64encode(code.encode()).decode()
        copy_js = ("(function(b){const e=b.closest('.dlf-export');"
                   "const t=e.querySelector('pre.dlf-code').textContent;"
                   "e.querySelector('details').open=true;"
                   "if(navigator.clipboard){navigator.clipboard.writeText(t).then("
                   "()=>{b.textContent='copied';},()=>{b.textContent='select the code below';});}"
                   "})(this)")
        return (
            "<div class='dlf-export-bar' style='display:flex;gap:1em;align-items:center;"
            "flex-wrap:wrap'>"
            f"<a class='dlf-download-code' download='dlfkit-{stem}.py' "
            f"href='data:text/x-python;base64,{code_b64}'>&#11015; code (.py)</a>"
            "<button class='dlf-copy' type='button' title='copy a Python snippet that "
            f"reproduces this crossing with dlfkit.simulate' onclick=\"{copy_js}\">"
            "copy as code</button></div>"
            "<details><summary>code that reproduces this crossing</summary>"
            f"<pre class='dlf-code' style='font-size:85%;white-space:pre-wrap'>"
            f"{html.escape(code)}</pre></details>")

    def _show_export(self) -> None:
        if self._export is not None:
            self._export.value = self._export_html()
            self._download.value = ""            # a CSV made before this update is stale
