"""The report in a real browser: what tests without one cannot see (issues #5, #12, #20).

Debian's Chromium, headless, driven by Playwright for Python, with no network but loopback
(see tests/browser_support.py). Two groups:

* the offline check itself: a page asking for outside resources still renders, and every such
  request is blocked and counted;
* the report, offline: ``dlfkit report --quick`` is generated once a session (the
  ``quick_report`` fixture of tests/conftest.py), each HTML page is opened from
  disk; every bokeh figure must have a view with a non-zero, painted canvas and data, chosen
  tables must show the values dlfkit's data and formulas give, the console must show no errors
  and the page must need nothing from outside (beyond :data:`REPORT_OUTSIDE_ALLOWED`); pages
  read like documents (sizes, legends outside the frames, no repr text, print layout).

The live widgets in Voilà are in tests/test_browser_live.py. Screenshots:
test-artifacts/browser/report-<page>.png. The group skips, saying why, without
Chromium/Playwright; with DLFKIT_REQUIRE_BROWSER=1 (.ci/run) it fails instead.
"""

from __future__ import annotations

import re

import pytest

import browser_support as bs

pytestmark = pytest.mark.browser

NOTEBOOKS = bs.REPO / "notebooks"
PAGES = sorted(p.stem for p in NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))

#: Outside requests a report page may make and still pass, each with why it is tolerated.
#: None: the report's template loads neither MathJax nor require.js; its math is typeset by
#: the KaTeX copy beside the pages.
REPORT_OUTSIDE_ALLOWED = {}


# ================================================================================ fixtures
@pytest.fixture(scope="module")
def report_dir(browser, quick_report):
    """The session's ``dlfkit report --quick`` folder (tests/conftest.py ``quick_report``).

    Asked for after the browser fixture so a machine without Chromium does not pay for it
    here (tests/test_notebooks.py builds it anyway).
    """
    return quick_report[0]


# ================================================================================ offline
def test_is_local_url():
    """The offline route lets exactly loopback and non-network URLs through."""
    local = ["file:///tmp/x.html", "data:text/plain,hi", "blob:null/1", "about:blank",
             "http://127.0.0.1:8866/?token=x", "ws://127.0.0.1:1/api", "http://localhost/x",
             "http://[::1]:80/", "http://127.3.4.5/"]
    outside = ["https://cdn.jsdelivr.net/npm/x.css", "http://10.0.0.1/", "https://1.1.1.1/",
               "http://localhost.example.invalid/", "wss://example.invalid/ws",
               "ftp://127.0.0.1/"]
    assert all(bs.is_local_url(u) for u in local), [u for u in local if not bs.is_local_url(u)]
    assert not any(bs.is_local_url(u) for u in outside), [u for u in outside
                                                          if bs.is_local_url(u)]


def test_offline_page_blocks_and_counts_outside_requests(browser, tmp_path):
    """A page that asks for outside resources renders; each request is blocked and counted.

    Only names under ``.invalid`` (RFC 2606: never resolvable) are asked for, so nothing could
    leave the machine even if the blocking failed.
    """
    page_file = tmp_path / "canary.html"
    page_file.write_text(
        "<!DOCTYPE html><html><head>"
        "<link rel='stylesheet' href='https://cdn.dlfkit-offline-check.invalid/x.css'>"
        "</head><body><p id='ok'>rendered offline</p>"
        "<img src='http://img.dlfkit-offline-check.invalid/x.png'>"
        "<script>fetch('https://api.dlfkit-offline-check.invalid/data.json')"
        ".then(() => document.body.dataset.fetch = 'loaded')"
        ".catch(() => document.body.dataset.fetch = 'refused');</script>"
        "</body></html>", encoding="utf-8")
    page, watch = browser.page()
    page.goto(page_file.as_uri(), wait_until="load")
    page.wait_for_function("() => document.body.dataset.fetch !== undefined")
    assert page.inner_text("#ok") == "rendered offline"
    assert page.evaluate("() => document.body.dataset.fetch") == "refused"
    hosts = sorted({u.split("/")[2] for u in watch.blocked})
    assert hosts == ["api.dlfkit-offline-check.invalid", "cdn.dlfkit-offline-check.invalid",
                     "img.dlfkit-offline-check.invalid"], watch.blocked


# ================================================================================ report
def _expected_figures(html_text: str) -> int:
    """Bokeh plots serialized in a page (``{"type":"object","name":"Figure",...}``)."""
    return len(re.findall(r'\\?"name\\?"\s*:\s*\\?"(?:Figure|Plot|GMap|GMapPlot)\\?"',
                          html_text))


def _find(tables, *columns):
    for t in tables:
        if t.has_columns(*columns):
            return t
    raise AssertionError(f"no table with columns {columns}; tables have "
                         f"{[t.columns for t in tables]}")


def _check(table, row, column, expected, checked):
    text = table.cell(str(row), column)
    assert bs.shows_number(text, float(expected)), \
        f"table cell [{row}, {column}] shows {text!r}, expected {expected:.6g}"
    checked.append((row, column))


def _tables_00(tables, checked):
    from dlfkit.data import load_table
    t = _find(tables, "share of trucks [%]")                   # Table 1
    for truck, pct in load_table("occurrence")["frequency_percent"].items():
        _check(t, truck, "share of trucks [%]", pct, checked)
    nb = _find(tables, "paper", "what it covers")              # the notebooks it lists
    assert [p for p in PAGES if p != "00_index"] == nb.index, nb.index
    checked.append(("notebooks", nb.index))


def _tables_01(tables, checked):
    from dlfkit.data import load_table
    t = _find(tables, "mean weight [kips]", "axle distance 1 [ft]")   # Tables 1-3 side by side
    for truck, row in load_table("gross_weight").iterrows():
        _check(t, truck, "mean weight [kips]", row["mean_kips"], checked)
        _check(t, truck, "SD of weight [kips]", row["sd_kips"], checked)
    for truck, row in load_table("axles").iterrows():
        _check(t, truck, "axle distance 1 [ft]", row["distance1_ft"], checked)


def _tables_02(tables, checked):
    from dlfkit.data import load_table
    from dlfkit.road import ISO8608_CLASSES
    t = _find(tables, "mean", "distribution", "unit")         # Table 4
    for name, row in load_table("roughness").iterrows():
        _check(t, name, "mean", row["mean"], checked)
    iso = _find(tables, "Gd(n₀) [10⁻⁶ m³]", "IRI [m/km]")
    classes = [c for c in iso.index if c in ISO8608_CLASSES]
    assert classes[:3] == ["A", "B", "C"], iso.index
    for cls in classes:
        _check(iso, cls, "Gd(n₀) [10⁻⁶ m³]", ISO8608_CLASSES[cls][1] * 1e6, checked)


def _tables_03(tables, checked):
    import dlfkit
    from dlfkit.units import FT
    t = _find(tables, "f₁, Cantieni (Eq 22) [Hz]")
    for span_ft in t.index:
        _check(t, span_ft, "f₁, Cantieni (Eq 22) [Hz]",
               float(dlfkit.cantieni_frequency(float(span_ft) * FT)), checked)
    assert "100" in t.index
    modes = _find(tables, "frequency [Hz]", "modal mass [kip·s²/ft]")  # the default 100-ft bridge
    paper = dlfkit.Bridge.paper_example()
    f = dlfkit.Bridge.from_span(100 * FT, paper.mass_per_length).natural_frequencies
    _check(modes, "1", "frequency [Hz]", f[0], checked)                 # mode 1
    assert abs(float(modes.cell("1", "frequency [Hz]")) - 3.935) < 1e-3   # the paper's f1 [P]


def _tables_04(tables, checked):
    import dlfkit
    from dlfkit.data import load_table
    t5 = _find(tables, "paper mean", "paper SD")               # Table 5 beside the paper's
    for truck, row in load_table("dlf").iterrows():
        _check(t5, truck, "paper mean", row["mean"], checked)
        _check(t5, truck, "paper SD", row["sd"], checked)
    factor = "factor 1 + allowance"
    codes = _find(tables, "dynamic allowance", factor)
    bridge = dlfkit.Bridge.paper_example()
    _check(codes, "AASHTO Standard (Eq 1)", factor,
           1 + float(dlfkit.codes.aashto_standard_impact(bridge.span)), checked)
    _check(codes, "AASHTO LRFD", factor, 1 + dlfkit.codes.aashto_lrfd_im(), checked)
    _check(codes, "OHBDC 1983", factor,
           1 + float(dlfkit.codes.ohbdc_1983_dla(bridge.natural_frequencies[0])), checked)


def _tables_05(tables, checked):
    import dlfkit
    from dlfkit.units import FT
    f1, aashto = "f₁, Cantieni (Eq 22) [Hz]", "AASHTO Eq 1: 1 + I"
    t = _find(tables, f1, aashto)                             # the span study, a row per span
    assert len(t.index) >= 2, t.index
    for label in t.index:
        span = float(label) * FT                              # first column: span [ft]
        _check(t, label, f1, float(dlfkit.cantieni_frequency(span)), checked)
        _check(t, label, aashto,
               1 + float(dlfkit.codes.aashto_standard_impact(span)), checked)


#: Per page: a check of tables whose values dlfkit's data or formulas give independently.
TABLE_CHECKS = {"00_index": _tables_00, "01_truck_models": _tables_01,
                "02_road_roughness": _tables_02, "03_bridge_dynamics": _tables_03,
                "04_dynamic_load_factor": _tables_04, "05_parameter_studies": _tables_05}


@pytest.mark.parametrize("name", PAGES)
def test_report_page_offline(browser, report_dir, name):
    """A report page opened from disk: all figures drawn, tables right, no errors, offline."""
    html_file = report_dir / f"{name}.html"
    assert html_file.exists(), sorted(p.name for p in report_dir.iterdir())
    expected = _expected_figures(html_file.read_text(encoding="utf-8"))
    page, watch = browser.page()
    page.goto(html_file.as_uri(), wait_until="load", timeout=60_000)
    info = bs.wait_for_bokeh(page, expected, timeout=30)
    shot = bs.screenshot(page, f"report-{name}")

    # every figure rendered: a view with a non-zero canvas that has been painted, and data
    assert expected > 0, f"{name}: no bokeh figure in the page"
    assert info["loaded"], f"{name}: BokehJS never loaded (screenshot {shot})"
    plots = info["plots"]
    assert len(plots) == expected, f"{name}: {len(plots)} plots in BokehJS, {expected} in page"
    blank = [p for p in plots if not (p["has_view"] and min(
        p["width"], p["height"], p["canvas_width"], p["canvas_height"]) > 0
        and p["painted"] > 0.01 and p["rows"] > 0)]
    assert not blank, f"{name}: blank figures {blank} (screenshot {shot})"

    # the tables show what dlfkit's data and formulas give
    tabs = bs.tables(page)
    assert tabs and all(t.visible for t in tabs), f"{name}: tables missing or hidden"
    checked = []
    TABLE_CHECKS.get(name, lambda t, c: None)(tabs, checked)
    assert checked or name not in TABLE_CHECKS

    # the equations are drawn (MathML, no MathJax): each has a size, no TeX source is left
    math = page.evaluate("""() => [...document.querySelectorAll('math')].map(
        m => { const r = m.getBoundingClientRect(); return [r.width, r.height]; })""")
    assert math, f"{name}: no equation rendered"
    assert all(w > 0 and h > 0 for w, h in math), f"{name}: an equation has no size"
    assert "$$" not in page.inner_text(".jp-Notebook"), f"{name}: TeX left unrendered"

    # no error in the console, no Python traceback in the page, nothing needed from outside
    text = page.inner_text("body")
    assert "Traceback (most recent call last)" not in text, f"{name}: a cell raised"
    assert not watch.errors(allow=tuple(REPORT_OUTSIDE_ALLOWED)), watch.errors(
        allow=tuple(REPORT_OUTSIDE_ALLOWED))
    assert not bs.outside(watch, REPORT_OUTSIDE_ALLOWED), \
        f"{name}: the page needs outside resources {bs.outside(watch, REPORT_OUTSIDE_ALLOWED)}"
    assert not [f for f in watch.failed if bs.is_local_url(f[0])], watch.failed


def test_report_index_offline(browser, report_dir):
    """index.html lists every notebook as ok, its links resolve, and it needs nothing outside."""
    index = report_dir / "index.html"
    page, watch = browser.page()
    page.goto(index.as_uri(), wait_until="load")
    bs.screenshot(page, "report-index")
    t = bs.tables(page)[0]
    assert t.index == PAGES, t.index
    assert all(t.cell(n, "status") == "ok" for n in PAGES), [t.cell(n, "status") for n in PAGES]
    hrefs = page.eval_on_selector_all("a[href]", "els => els.map(e => e.getAttribute('href'))")
    assert {f"{n}.html" for n in PAGES} <= set(hrefs), hrefs
    assert all((report_dir / h).exists() for h in hrefs if "://" not in h), hrefs
    assert not watch.errors() and not watch.blocked, (watch.errors(), watch.blocked)


# ================================================================================ issue #12
#: Largest report page [bytes]: BokehJS lives in one shared file beside the pages.
PAGE_LIMIT = 1_500_000
def _source_title(name):
    import nbformat
    from dlfkit.app.report import _title
    return _title(nbformat.read(NOTEBOOKS / f"{name}.ipynb", as_version=4))


@pytest.mark.parametrize("name", PAGES)
def test_report_page_reads_like_a_document(browser, report_dir, name):
    """Own title, navigation, hidden code with a toggle, legends outside, small, offline."""
    html_file = report_dir / f"{name}.html"
    size = html_file.stat().st_size
    assert size <= PAGE_LIMIT, f"{name}: {size} bytes > {PAGE_LIMIT}"
    page, watch = browser.page()
    page.set_viewport_size({"width": 1400, "height": 900})
    page.goto(html_file.as_uri(), wait_until="load", timeout=60_000)
    expected = _expected_figures(html_file.read_text(encoding="utf-8"))
    info = bs.wait_for_bokeh(page, expected, timeout=30)
    assert info["loaded"] and len(info["plots"]) == expected, info

    # title and heading: the notebook's, not "Notebook"
    title = _source_title(name)
    assert title and page.title() == title, (page.title(), title)
    assert page.locator("h1").first.inner_text().strip().rstrip("¶").strip() == title

    # navigation: index, previous, next (none before the first, none after the last)
    i = PAGES.index(name)
    nav = page.locator("nav.dlf-nav")
    assert nav.count() == 1
    assert nav.locator("a.dlf-index").get_attribute("href") == "index.html"
    prev, nxt = nav.locator("a.dlf-prev"), nav.locator("a.dlf-next")
    assert prev.count() == (1 if i > 0 else 0) and nxt.count() == (1 if i + 1 < len(PAGES)
                                                                   else 0)
    if i > 0:
        assert prev.get_attribute("href") == f"{PAGES[i - 1]}.html"
    if i + 1 < len(PAGES):
        assert nxt.get_attribute("href") == f"{PAGES[i + 1]}.html"
    assert (report_dir / nav.locator("a.dlf-csv").get_attribute("href")).exists()

    # code hidden by default, the toggle shows it and hides it again
    code = page.locator(".jp-CodeCell .jp-InputArea")
    assert code.count() > 0
    assert not any(code.nth(k).is_visible() for k in range(code.count()))
    toggle = page.locator("#dlf-toggle-code")
    assert toggle.inner_text() == "show code"
    toggle.click()
    assert code.first.is_visible() and toggle.inner_text() == "hide code"
    bs.screenshot(page, f"report12-{name}-code")
    toggle.click()
    assert not code.first.is_visible()

    # papermill's injected cell is gone; the parameters show as a small table
    text = page.inner_text("body")
    assert "# Parameters" not in page.content(), f"{name}: injected-parameters cell shown"
    import papermill
    declared = set(papermill.inspect_notebook(str(NOTEBOOKS / f"{name}.ipynb"))) - {"report_mode"}
    assert page.locator("table.dlf-params").count() == (1 if declared else 0)
    assert "report_mode" not in text
    assert "np.float64(" not in text and "CrossingSettings(" not in text  # no raw reprs
    # issue #20, report-wide: nothing on the page reads like a Python repr
    from dlfkit.ui.tables import repr_artefacts
    assert not repr_artefacts(text), f"{name}: {repr_artefacts(text)[:5]}"
    width = page.evaluate("() => [document.documentElement.scrollWidth, window.innerWidth]")
    assert width[0] <= width[1], f"{name}: the page scrolls sideways {width}"
    assert "$" not in page.inner_text(".jp-Notebook").replace("US$", ""), \
        f"{name}: TeX left unrendered"
    if name != "00_index":                       # issue #20: typeset offline by KaTeX
        assert page.locator(".katex").count() > 0, f"{name}: no KaTeX math"

    # no legend inside a plot frame
    legends = bs.legends(page)
    assert not [p for p in legends if p["inside"] or p["overlap"]], legends
    if name not in ("05_parameter_studies",):
        assert sum(p["legends"] for p in legends) > 0

    # (the page itself is shot by test_report_page_offline: report-<page>.png)
    # printed: no navigation bar, no code toggle (issue #20)
    page.emulate_media(media="print")
    assert not nav.is_visible() and not toggle.is_visible(), f"{name}: the navigation prints"
    page.emulate_media(media="screen")
    assert not bs.outside(watch, REPORT_OUTSIDE_ALLOWED) and not watch.blocked, watch.blocked
    assert not watch.errors(), watch.errors()


def test_report_shares_one_bokehjs_and_csv_holds_the_plotted_data(report_dir):
    """One local BokehJS file for all pages; each page's CSV has the numbers its figures plot."""
    import csv
    js = sorted(report_dir.glob("bokeh-*.min.js"))
    assert len(js) == 1, js
    for name in PAGES:
        text = (report_dir / f"{name}.html").read_text(encoding="utf-8")
        assert re.search(rf"""<script src=["']{re.escape(js[0].name)}["']>""", text), name
        assert "const JS_MIME_TYPE" not in text and "cdn.bokeh.org" not in text
        rows = list(csv.DictReader((report_dir / f"{name}.csv").open(encoding="utf-8")))
        assert rows and set(rows[0]) == {"figure", "source", "series", "x", "y"}, name
    rows = list(csv.DictReader((report_dir / "04_dynamic_load_factor.csv").open()))
    fig1 = [r for r in rows if r["figure"].startswith("Fig 1") and r["series"] == "lrfd"]
    assert fig1 and all(float(r["y"]) == pytest.approx(0.33) for r in fig1)


def test_report_index_lists_headlines_and_times(browser, report_dir):
    page, watch = browser.page()
    page.set_viewport_size({"width": 1400, "height": 900})
    page.goto((report_dir / "index.html").as_uri(), wait_until="load")
    bs.screenshot(page, "report12-index")
    from dlfkit.ui.tables import repr_artefacts
    text = page.inner_text("body")
    assert not repr_artefacts(text), repr_artefacts(text)[:5]
    t = bs.tables(page)[0]
    assert t.index == PAGES
    for n in PAGES:
        assert t.cell(n, "headline result").strip(), n
        assert float(t.cell(n, "time [s]")) > 0
    # issue #20: each headline is one sentence (no table); 04's gives Table 5 with the paper's
    for n in PAGES:
        assert page.locator(f"tr:has(a[href='{n}.html']) td.headline table").count() == 0, n
        assert t.cell(n, "headline result").strip().endswith("."), (n, t.cell(n, "headline result"))
    assert "(paper 1.271)" in t.cell("04_dynamic_load_factor", "headline result")  # T5, Table 5
    assert "MathJax" not in page.inner_text("body")
    assert not watch.blocked and not watch.errors()


#: JS: scroll the plot titled ``title`` into view; its first legend entry's page position, and
#: the visibility of every entry's renderers.
LEGEND_ITEM_JS = r"""
(title) => {
  const B = window.Bokeh, Legend = B.require('models/annotations/legend').Legend;
  const Plot = B.require('models/plots/plot').Plot;
  for (const d of B.documents) for (const m of d.all_models) {
    if (!(m instanceof Plot) || String(m.title.text) !== title) continue;
    const v = B.index.find_one(m);
    const lg = [...m.right, ...m.below].find(r => r instanceof Legend);
    const lv = v.views.find_one(lg);
    v.canvas_view.el.scrollIntoView({block: 'center'});
    const c = v.canvas_view.el.getBoundingClientRect();
    return {x: c.left + lv.bbox.left + 12, y: c.top + lv.bbox.top + 10,
            visible: lg.items.map(it => it.renderers.every(r => r.visible))};
  }
  return null;
}
"""


@pytest.mark.parametrize("title", ["Fig 1: dynamic allowance against the first frequency",
                                   "Axle-group loads on road and deck"])
def test_report_legend_click_hides_its_own_line(browser, report_dir, title):
    """Legends outside the frame still work: a click on the first entry hides that line only
    (a line figure and a multi-line one, on page 04)."""
    page, watch = browser.page()
    page.set_viewport_size({"width": 1400, "height": 900})
    page.goto((report_dir / "04_dynamic_load_factor.html").as_uri(), wait_until="load")
    bs.wait_for_bokeh(page, timeout=30)
    before = page.evaluate(LEGEND_ITEM_JS, title)
    assert before and len(before["visible"]) >= 3 and all(before["visible"]), before
    page.wait_for_timeout(200)
    at = page.evaluate(LEGEND_ITEM_JS, title)
    page.mouse.click(at["x"], at["y"])
    bs.wait_until(page, lambda: not page.evaluate(LEGEND_ITEM_JS, title)["visible"][0], 5)
    after = page.evaluate(LEGEND_ITEM_JS, title)["visible"]
    assert after[0] is False and all(after[1:]), after


# ================================================================================ issue #26
#: JS: the girder figures of page 06 as drawn: each plot's title, its y range, the finite
#: values of its solid series (the "lines" source, the x column excluded), whether it has
#: a "small_static" source, its legend labels, and its frame's size [px].
GIRDER_FIGURES_JS = r"""
() => {
  const B = window.Bokeh;
  const Plot = B.require('models/plots/plot').Plot;
  const out = [];
  for (const d of B.documents) for (const m of d.all_models) {
    if (!(m instanceof Plot)) continue;
    const v = B.index.find_one(m);
    const solid = [];
    let faded = false;
    for (const r of m.renderers) {
      const s = r.data_source;
      if (!s || !s.data) continue;
      if (s.name === 'small_static') faded = true;
      if (s.name === 'lines') for (const [k, col] of Object.entries(s.data))
        if (k !== 'x') for (const y of col) if (Number.isFinite(y)) solid.push(y);
    }
    const labels = [];
    for (const side of ['center', 'left', 'right', 'above', 'below']) for (const lg of m[side])
      if (lg.type === 'Legend') for (const it of lg.items)
        labels.push(it.label && it.label.value !== undefined ? String(it.label.value) : '');
    out.push({title: m.title ? String(m.title.text) : '',
              y: [m.y_range.start, m.y_range.end], solid, faded, labels,
              frame: v && v.frame ? [v.frame.bbox.width, v.frame.bbox.height] : null});
  }
  return out;
}
"""


def test_girder_page_shows_the_loaded_girders(browser, report_dir):
    """Page 06 at 1366x768 (issue #26 items 7-11): the girder DLF figures draw small-share
    girders faded under the flag's legend entry, their DLF axis fitted to the loaded girders;
    the deck's mode maps are 200 px high or more on one frame size; girders read G1...,
    lanes 1...; the captions come from the run."""
    from dlfkit.ui.girder_plots import SMALL_LABEL
    page, watch = browser.page()
    page.set_viewport_size({"width": 1366, "height": 768})
    page.goto((report_dir / "06_girder_bridges.html").as_uri(), wait_until="load")
    bs.wait_for_bokeh(page, timeout=60)
    figs = page.evaluate(GIRDER_FIGURES_JS)
    bs.screenshot(page, "report26-06")
    across = [f for f in figs if f["title"].startswith("DLF of each girder")]
    assert len(across) == 1, [f["title"] for f in figs]
    flagged = across + [f for f in figs if f["title"].startswith("Mean DLF of each girder")]
    assert len(flagged) == 3, [f["title"] for f in figs]
    for f in flagged:
        lo, hi = f["y"]
        assert f["solid"] and lo <= min(f["solid"]) and max(f["solid"]) <= hi, f
        spread = max(f["solid"]) - min(f["solid"])
        assert hi - lo <= 1.25 * spread + 0.05, f       # the axis is the loaded girders'
        if f["faded"]:
            assert SMALL_LABEL in f["labels"], f["labels"]
    assert any(f["faded"] for f in flagged)           # the run has small-share girders
    assert any(lab.startswith("G1 (") for lab in across[0]["labels"]), across[0]["labels"]
    maps = [f for f in figs if re.match(r"mode \d+: ", f["title"])]
    assert len(maps) >= 4, [f["title"] for f in figs]
    assert all(f["frame"][1] >= 200 - 1 for f in maps), [f["frame"] for f in maps]
    assert max(f["frame"][0] for f in maps) - min(f["frame"][0] for f in maps) <= 1, \
        [f["frame"] for f in maps]                    # one scale along the span
    text = page.inner_text("body")
    for wrong in ("girder 0", "lane 0", "the exterior girder under the lane has the widest"):
        assert wrong not in text, wrong
    assert "G1 on the left" in text and "lane 1" in text
    captions = page.locator(".dlf-caption").all_inner_texts()
    assert any("spreads widest (DLF SD" in c for c in captions), captions
    assert any("beside the whole section's" in c for c in captions), captions
    assert "not the draws of the spectra above" in text       # item 8: said beside them
    # item 16: captions numbered in page order, under their figures
    numbers = [int(n) for n in re.findall(r"Figure 6\.(\d+)\. What to notice:", text)]
    assert numbers and numbers == list(range(1, len(numbers) + 1)), numbers
    assert text.count("What to notice:") == len(numbers)
    assert not watch.errors(), watch.errors()


#: JS: the navigation bar's items' tops and the bar's height [px], and the page's sideways
#: overflow.
NAV_JS = r"""
() => { const nav = document.querySelector('nav.dlf-nav');
  const items = Array.from(nav.children).filter(e => e.getBoundingClientRect().width > 0 &&
                                                     e.getBoundingClientRect().height > 0);
  return {tops: items.map(e => Math.round(e.getBoundingClientRect().top)),
          bottoms: items.map(e => Math.round(e.getBoundingClientRect().bottom)),
          height: nav.getBoundingClientRect().height,
          overflow: document.documentElement.scrollWidth - document.documentElement.clientWidth}; }
"""


@pytest.mark.parametrize("name", PAGES)
def test_report_navigation_is_one_line_at_1366(browser, report_dir, name):
    """Issue #26 item 16: the navigation bar holds one line at 1366x768 (long neighbour titles
    cut with an ellipsis, whole in the tooltip), the page does not scroll sideways."""
    page, watch = browser.page()
    page.set_viewport_size({"width": 1366, "height": 768})
    page.goto((report_dir / f"{name}.html").as_uri(), wait_until="load")
    nav = page.evaluate(NAV_JS)
    # one line: every item overlaps every other vertically, and the bar is one line high
    assert max(nav["tops"]) < min(nav["bottoms"]) and nav["height"] < 48, nav
    assert nav["overflow"] <= 1, nav
    for link in page.locator("nav.dlf-nav a.dlf-prev, nav.dlf-nav a.dlf-next").all():
        assert link.get_attribute("title"), link.inner_text()
    # item 12: no narrow figure (05's tandem and gap figures were 201 and 175 px side by side)
    plots = bs.wait_for_bokeh(page, timeout=60)["plots"]
    narrow = [(p["title"], round(p["width"])) for p in plots if p["width"] < 300]
    assert not narrow, narrow
    # item 13: parameter values as text, not Python ('T5', ['A', 'B'])
    for cell in page.locator("table.dlf-params td:nth-child(2)").all_inner_texts():
        assert not re.search(r"^['\[]|'$|\]$", cell.strip()), cell


def test_continuous_modes_are_not_titled_as_sines(browser, report_dir):
    """Issue #26 item 12: page 03's two-span mode shapes are not Eq 20's sin(nπx/L)."""
    page, watch = browser.page()
    page.goto((report_dir / "03_bridge_dynamics.html").as_uri(), wait_until="load")
    titles = [p["title"] for p in bs.wait_for_bokeh(page, timeout=60)["plots"]]
    two = [t for t in titles if t.startswith("Mode shapes of two continuous spans")]
    assert len(two) == 1 and "Eq 20" not in two[0].replace("not Eq 20's sines", ""), titles
    # the sines' title stays on the simple span's figures only (the cell and the panel's)
    assert sum("sin(nπx/L)" in t for t in titles) == 2, titles


def test_table5_chart_says_which_diamonds_lie_outside(browser, report_dir):
    """Issue #26 item 15: page 04's Table 5 dot chart says, from the run, which paper means
    lie outside the ±2 SE bars, and no longer speaks of the quick defaults' bars as fact."""
    page, watch = browser.page()
    page.goto((report_dir / "04_dynamic_load_factor.html").as_uri(), wait_until="load")
    text = page.inner_text("body")
    assert "with the quick defaults the bars are wide" not in text
    caps = [c for c in page.locator(".dlf-caption").all_inner_texts() if "diamond" in c]
    assert len(caps) == 1 and re.search(r"(all \d+ diamonds are inside|\d+ of the \d+ "
                                        r"diamonds lie outside)", caps[0]), caps


# ================================================================================ issue #26
@pytest.mark.parametrize("width", [1366, 1024, "print"])
def test_no_word_is_broken_mid_word(browser, report_dir, width):
    """Issue #26 item 13: no word drawn across two lines ("dynami / c"): JupyterLab's output
    CSS broke printed lines anywhere (word-break: break-all) and the index's fixed columns
    broke the file names (04_dynamic_load_fac / tor); on every page and the index at 1366 and
    1024 px and printed (A4's width)."""
    page, watch = browser.page()
    if width == "print":
        page.emulate_media(media="print")
        page.set_viewport_size({"width": 794, "height": 1123})
    else:
        page.set_viewport_size({"width": width, "height": 768})
    broken = {}
    for name in [*PAGES, "index"]:
        page.goto((report_dir / f"{name}.html").as_uri(), wait_until="load")
        if name != "index":
            bs.wait_for_bokeh(page, timeout=60)
        hits = page.evaluate(bs.BROKEN_WORDS_JS)
        if hits:
            broken[name] = hits[:5]
    assert not broken, broken


@pytest.mark.parametrize("name", PAGES)
def test_maths_typeset_and_output_reads_as_prose(browser, report_dir, name):
    """Issue #26 item 13: what a reader sees has no maths written as program text ("K +
    F_c/β", "γ^-n", "(23PL^3/1536EI) - 1"; Markdown and computed captions alike), and printed
    program output is set in the page's type, not a monospace dump (a handout reads as prose:
    results are sentences, only the headline's sentence is printed)."""
    from dlfkit.ui.maths import raw_math
    page, watch = browser.page()
    page.set_viewport_size({"width": 1366, "height": 768})
    page.goto((report_dir / f"{name}.html").as_uri(), wait_until="load")
    bs.wait_for_bokeh(page, timeout=60)
    text = page.evaluate(bs.PROSE_TEXT_JS)
    assert not raw_math(text), f"{name}: {raw_math(text)[:5]}"
    printed = page.evaluate(bs.PRINTED_JS)
    assert all(p["font"] == p["prose"] for p in printed), printed
    assert all("mono" not in p["font"].lower() for p in printed), printed
    # stdout comes from the headline cell only; other results are sentences (captions.result)
    import nbformat
    nb = nbformat.read(report_dir / f"{name}.ipynb", as_version=4)
    streams = [c.metadata.get("tags", []) for c in nb.cells if c.cell_type == "code"
               for o in c.get("outputs", []) if o.get("output_type") == "stream"
               and o.get("name") == "stdout"]
    assert all("headline" in tags for tags in streams), f"{name}: printed outside the headline"
    assert len(printed) <= 1, printed
