"""The report's index page: one row per notebook with its headline result, status, time and files."""

from __future__ import annotations

import html

from .parameters import format_value

__all__ = []


def _index_page(rows, meta) -> str:
    def esc(s):
        return html.escape(str(s))
    trs = []
    for r in rows:
        status = ("<span class='ok'>ok</span>" if r["ok"]
                  else f"<span class='bad'>failed</span><br><small>{esc(r['error'])}</small>")
        params = ", ".join(f"{esc(k)} = {esc(format_value(v))}" for k, v in r["parameters"].items()
                           if k != "report_mode") or "defaults"
        data = f"<a href='{esc(r['csv'])}'>csv</a>" if r.get("csv") else ""
        # a file name is one long word: with a break opportunity after each underscore it
        # wraps as "04_dynamic_ / load_factor", not mid-word ("04_dynamic_load_fac / tor",
        # "dynami / c" at other widths: issue #26)
        name = esc(r["name"]).replace("_", "_<wbr>")
        trs.append(f"<tr><td><a href='{esc(r['html'])}'>{name}</a></td>"
                   f"<td>{esc(r['title'])}</td>"
                   f"<td class='headline'><div class='dlf-hl'>{r.get('headline', '')}</div></td>"
                   f"<td>{status}</td>"
                   f"<td class='num'>{r['seconds']:.1f}</td><td><small>{params}</small></td>"
                   f"<td><a href='{esc(r['ipynb'])}'>ipynb</a> {data}</td></tr>")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>dlfkit report</title>
<style>
body {{ font-family: system-ui, sans-serif; max-width: 84rem; margin: 2rem auto; color: #222;
        padding: 0 1rem; box-sizing: border-box; }}
table.dlf-index {{ table-layout: fixed; }} table.dlf-index td {{ overflow-wrap: anywhere; }}
td.headline div.dlf-hl {{ overflow-x: auto; max-width: 100%; }}
td.headline table.dlf-table td, td.headline table.dlf-table th {{ overflow-wrap: normal;
  white-space: nowrap; }}
td.headline table.dlf-table {{ width: auto; }} td.headline caption {{ white-space: normal; }}
table.dlf-index th:nth-child(1) {{ width: 11rem; }} table.dlf-index th:nth-child(2) {{ width: 14rem; }}
table.dlf-index th:nth-child(4), table.dlf-index th:nth-child(5) {{ width: 4.5rem; }}
table.dlf-index th:nth-child(6) {{ width: 12rem; }} table.dlf-index th:nth-child(7) {{ width: 6rem; }}
table {{ border-collapse: collapse; width: 100%; }}
td, th {{ border-bottom: 1px solid #ddd; padding: .4rem .6rem; text-align: left;
          vertical-align: top; }}
td.num {{ text-align: right; }} .ok {{ color: #080; }} .bad {{ color: #b00; }}
small {{ color: #555; }}
td.headline {{ font-size: 85%; overflow-x: auto; }}
td.headline table {{ border-collapse: collapse; }}
td.headline td, td.headline th {{ padding: .1rem .4rem; border-bottom: 1px solid #eee; }}
td.headline pre {{ white-space: pre-wrap; margin: 0; font: inherit; }}
/* narrower than the fixed columns need: the columns share the width by their content, so
   the headline keeps room and no word is broken letter by letter (issue #26) */
@media screen and (max-width: 1250px) {{
  table.dlf-index {{ table-layout: auto; }} table.dlf-index th:nth-child(n) {{ width: auto; }}
  table.dlf-index td {{ overflow-wrap: break-word; }}
}}
@media print {{
  body {{ max-width: none; margin: 0; padding: 0; }}
  table.dlf-index {{ table-layout: auto; }}
  table.dlf-index th:nth-child(n) {{ width: auto; }}
  table.dlf-index td {{ overflow-wrap: break-word; }}
  table.dlf-index th:nth-child(3) {{ width: 40%; }}
  tr {{ break-inside: avoid; page-break-inside: avoid; }}
}}
</style></head><body>
<h1>dlfkit report</h1>
<p>Hwang &amp; Nowak (1989), <i>Dynamic Analysis of Girder Bridges</i>, reproduced with dlfkit
{esc(meta['dlfkit_version'])}. Generated {esc(meta['generated'])} in {meta['seconds']:.1f} s
with {esc(meta['mode'])}.</p>
<table class="dlf-index"><tr><th>notebook</th><th>title</th><th>headline result</th>
<th>status</th><th>time [s]</th><th>parameters</th><th>files</th></tr>
{''.join(trs)}
</table>
<p><small>Python {esc(meta['python'])}. Every page opens offline from disk: the figures use
the one local copy of BokehJS beside the pages ({esc(meta.get('bokeh_js', 'inline'))}), the
equations are typeset by the copy of KaTeX beside them (katex/, with its fonts) — the paper's
with the paper's numbers (Eq 17), the others numbered per page (1.1, 1.2, … on notebook 01) — and the plotted data of each page are in its CSV files. Code is hidden on the pages; each has a "show code" button.</small></p>
</body></html>
"""
