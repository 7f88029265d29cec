"""The report's pages and index as a teacher prints them (issue #26 item 13), without a browser.

tests/test_browser.py holds the same in Chromium on the built report (no word broken across
lines at 1366 and 1024 px and printed; printed output in the page's type).
"""

from dlfkit.app.report import page
from dlfkit.app.report.index import _index_page

META = {"dlfkit_version": "0", "generated": "now", "seconds": 1.0, "mode": "quick",
        "python": "3"}


def _row(name):
    return {"name": name, "title": "The dynamic load factor", "ok": True, "error": None,
            "seconds": 1.0, "parameters": {}, "html": f"{name}.html", "ipynb": f"{name}.ipynb",
            "csv": None, "headline": "<pre>one sentence.</pre>"}


def test_index_names_break_at_underscores_not_mid_word():
    # "04_dynamic_load_factor" is one word to a browser: it broke as "04_dynamic_load_fac/tor"
    html = _index_page([_row("04_dynamic_load_factor")], META)
    assert "04_<wbr>dynamic_<wbr>load_<wbr>factor</a>" in html
    # below the fixed columns' width the layout follows the content (no letter-by-letter text)
    assert "max-width: 1250px" in html and "table-layout: auto" in html


def test_page_css_sets_printed_output_as_prose_broken_between_words():
    css = page._PAGE_CSS
    # JupyterLab's `.jp-OutputArea-output pre { word-break: break-all }` cut "dynami / c"
    assert ".jp-OutputArea-output pre { word-break: normal; overflow-wrap: break-word; }" in css
    assert 'data-mime-type="text/plain"] pre' in css and "var(--jp-content-font-family)" in css
    assert "p.dlf-result" in css
