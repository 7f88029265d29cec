"""The workbench in a real browser: what tests without one cannot see (issue #5).

Debian's Chromium, headless, driven by Playwright for Python, with no network but loopback
(see tests/browser_support.py). Three groups:

* the offline check itself: a page asking for outside resources still renders, and every such
  request is blocked and counted;
* the report, offline: ``dlfkit report --quick`` is generated once, each HTML page is opened from
  disk; every bokeh figure must have a view with a non-zero, painted canvas and data, chosen
  tables must show the values dlfkit's data and formulas give, the console must show no errors
  and the page must need nothing from outside (beyond :data:`REPORT_OUTSIDE_ALLOWED`);
* live widgets: Voilà serves notebooks/04_dynamic_load_factor.ipynb on 127.0.0.1 (random port,
  token); the speed slider is moved with the keyboard and the truck dropdown changed, and the
  plotted data read back from BokehJS must change accordingly, with no widget in error.

Screenshots: test-artifacts/browser/report-<page>.png and live-04-{initial,speed,truck}.png.
The group skips, saying why, without Chromium/Playwright/Voilà; with DLFKIT_REQUIRE_BROWSER=1
(.ci/run) it fails instead.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import re
from pathlib import Path

import pytest

import browser_support as bs

pytestmark = pytest.mark.browser

NOTEBOOKS = bs.REPO / "notebooks"
PAGES = sorted(p.stem for p in NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))
DLF_NOTEBOOK = NOTEBOOKS / "04_dynamic_load_factor.ipynb"

#: Outside requests a report page may make and still pass, each with why it is tolerated.
#: None: the report's template loads neither MathJax nor require.js, and its math is MathML.
REPORT_OUTSIDE_ALLOWED = {}
#: Outside requests Voilà's own page template makes (Font Awesome CSS from a CDN): not ours.
VOILA_OUTSIDE_ALLOWED = ("/npm/@fortawesome/fontawesome-free",)


# ================================================================================ fixtures
@pytest.fixture(scope="module")
def browser():
    """One headless Chromium for the module (skips, or fails under DLFKIT_REQUIRE_BROWSER)."""
    exe = bs.require_chromium()
    b = bs.Browser(exe)
    try:
        yield b
    finally:
        b.close()


@pytest.fixture(scope="module")
def report_dir(tmp_path_factory, browser):
    """``dlfkit report --quick --out DIR`` (once per module); DLFKIT_BROWSER_REPORT reuses one.

    Built after the browser fixture so a machine without Chromium does not pay for it.
    """
    reuse = os.environ.get("DLFKIT_BROWSER_REPORT")
    if reuse:
        return Path(reuse)
    bs.require_module("papermill", "pip install -e '.[notebooks]'")
    from dlfkit.app.report import add_report_parser
    out = tmp_path_factory.mktemp("report")
    parser = argparse.ArgumentParser(prog="dlfkit")
    add_report_parser(parser.add_subparsers())
    args = parser.parse_args(["report", "--out", str(out), "--quick"])
    log = io.StringIO()
    with contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        status = args.func(args)
    assert status == 0, f"dlfkit report failed:\n{log.getvalue()}"
    return out


@pytest.fixture(scope="module")
def dlf_app(tmp_path_factory, browser):
    """Voilà serving notebook 04 on 127.0.0.1:<random> with a token; stopped at module end,
    whatever the tests did (the finalizer kills its process group, kernels included)."""
    bs.require_module("voila", "pip install -e '.[test]'")
    assert DLF_NOTEBOOK.exists(), DLF_NOTEBOOK
    log = tmp_path_factory.mktemp("voila") / "voila.log"
    server = bs.VoilaServer(DLF_NOTEBOOK, log)
    server.start()
    try:
        yield server
    finally:
        server.stop()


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
    t = _find(tables, "frequency_percent")                     # Table 1
    for truck, pct in load_table("occurrence")["frequency_percent"].items():
        _check(t, truck, "frequency_percent", pct, checked)
    nb = _find(tables, "paper", "what it covers")              # the notebooks it lists
    assert [p for p in PAGES if p != "00_index"] == nb.index, nb.index
    checked.append(("notebooks", nb.index))


def _tables_01(tables, checked):
    from dlfkit.data import load_table
    t = _find(tables, "mean_kips", "distance1_ft")             # Tables 1-3 side by side
    for truck, row in load_table("gross_weight").iterrows():
        _check(t, truck, "mean_kips", row["mean_kips"], checked)
        _check(t, truck, "sd_kips", row["sd_kips"], checked)
    for truck, row in load_table("axles").iterrows():
        _check(t, truck, "distance1_ft", row["distance1_ft"], checked)


def _tables_02(tables, checked):
    from dlfkit.data import load_table
    from dlfkit.road import ISO8608_CLASSES
    t = _find(tables, "mean", "distribution", "unit")         # Table 4
    for name, row in load_table("roughness").iterrows():
        _check(t, name, "mean", row["mean"], checked)
    iso = _find(tables, "Gd(n0) [1e-6 m^3]", "IRI [m/km]")
    classes = [c for c in iso.index if c in ISO8608_CLASSES]
    assert classes[:3] == ["A", "B", "C"], iso.index
    for cls in classes:
        _check(iso, cls, "Gd(n0) [1e-6 m^3]", ISO8608_CLASSES[cls][1] * 1e6, checked)


def _tables_03(tables, checked):
    import dlfkit
    from dlfkit.units import FT
    t = _find(tables, "f1 Cantieni [Hz]")
    for span_ft in t.index:
        _check(t, span_ft, "f1 Cantieni [Hz]",
               float(dlfkit.cantieni_frequency(float(span_ft) * FT)), checked)
    assert "100" in t.index
    modes = _find(tables, "frequency_hz", "modal_mass_kg")    # the default 100-ft bridge
    paper = dlfkit.Bridge.paper_example()
    f = dlfkit.Bridge.from_span(100 * FT, paper.mass_per_length).natural_frequencies
    _check(modes, "0", "frequency_hz", f[0], checked)
    assert abs(float(modes.cell("0", "frequency_hz")) - 3.935) < 1e-3   # the paper's f1 [P]


def _tables_04(tables, checked):
    import dlfkit
    from dlfkit.data import load_table
    t5 = _find(tables, "paper_mean", "paper_sd")               # Table 5 beside the paper's
    for truck, row in load_table("dlf").iterrows():
        _check(t5, truck, "paper_mean", row["mean"], checked)
        _check(t5, truck, "paper_sd", row["sd"], checked)
    codes = _find(tables, "allowance", "factor")
    bridge = dlfkit.Bridge.paper_example()
    _check(codes, "aashto_standard", "factor",
           1 + float(dlfkit.codes.aashto_standard_impact(bridge.span)), checked)
    _check(codes, "aashto_lrfd", "factor", 1 + dlfkit.codes.aashto_lrfd_im(), checked)
    _check(codes, "ohbdc_1983", "factor",
           1 + float(dlfkit.codes.ohbdc_1983_dla(bridge.natural_frequencies[0])), checked)


def _tables_05(tables, checked):
    import dlfkit
    from dlfkit.units import FT
    t = _find(tables, "value", "f1 [Hz]", "AASHTO 1 + I")     # the span study
    for i, label in enumerate(t.index):
        span = float(t.body[i][t.columns.index("value")]) * FT
        _check(t, label, "f1 [Hz]", float(dlfkit.cantieni_frequency(span)), checked)
        _check(t, label, "AASHTO 1 + I",
               1 + float(dlfkit.codes.aashto_standard_impact(span)), checked)


#: Per page: a check of tables whose values dlfkit's data or formulas give independently.
TABLE_CHECKS = {"00_index": _tables_00, "01_truck_models": _tables_01,
                "02_road_roughness": _tables_02, "03_bridge_dynamics": _tables_03,
                "04_dynamic_load_factor": _tables_04, "05_parameter_studies": _tables_05}


def _outside(watch, allowed):
    return sorted(set(watch.unexpected_blocked(tuple(allowed))))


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
    assert not _outside(watch, REPORT_OUTSIDE_ALLOWED), \
        f"{name}: the page needs outside resources {_outside(watch, REPORT_OUTSIDE_ALLOWED)}"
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


# ================================================================================ live
def _slider(page, label):
    return page.locator(".widget-slider").filter(
        has=page.locator(".widget-label", has_text=label))


def _dropdown(page, label):
    return page.locator(".widget-dropdown").filter(
        has=page.locator(".widget-label", has_text=label))


def _wait_until(page, predicate, timeout=30.0) -> bool:
    """Poll ``predicate()`` (letting the page run) until true or ``timeout`` [s]."""
    for _ in range(int(timeout / 0.1)):
        if predicate():
            return True
        page.wait_for_timeout(100)
    return predicate()


def _wait_for_source_change(page, name, before, timeout=60.0):
    """Poll BokehJS until source ``name`` differs from ``before``; return the new digest."""
    now = {}

    def changed():
        now.update(bs.bokeh_sources(page) or {})
        return name in now and now[name] != before
    if not _wait_until(page, changed, timeout):
        raise AssertionError(f"the {name!r} data did not change within {timeout} s")
    return now[name]


def _no_widget_errors(page, watch):
    errs = page.locator(".jupyter-widgets-error-widget")
    assert errs.count() == 0, errs.first.inner_text()
    divs = bs.bokeh_divs(page)
    assert not [d for d in divs if "cannot compute" in d], divs
    text = page.inner_text("body")
    assert "Traceback (most recent call last)" not in text, text[:3000]
    assert not watch.errors(allow=VOILA_OUTSIDE_ALLOWED), watch.errors(allow=VOILA_OUTSIDE_ALLOWED)
    assert not _outside(watch, VOILA_OUTSIDE_ALLOWED), _outside(watch, VOILA_OUTSIDE_ALLOWED)


def _crossing_summary(page) -> str:
    divs = [d for d in bs.bokeh_divs(page) if "Truck crossing" in d]
    assert len(divs) == 1, divs
    return divs[0]


def test_live_dlf_widgets(browser, dlf_app):
    """Notebook 04 in Voilà: the speed slider and the truck dropdown change the plotted data."""
    page, watch = browser.page()
    page.goto(dlf_app.url, wait_until="load", timeout=120_000)
    speed = _slider(page, "speed")
    speed.first.wait_for(state="visible", timeout=120_000)
    info = bs.wait_for_bokeh(page, timeout=60)
    bs.screenshot(page, "live-04-initial")
    assert speed.count() == 1, f"{speed.count()} speed sliders"
    plots = info["plots"]
    assert len(plots) >= 3 and all(p["has_view"] and p["canvas_width"] > 0 and p["rows"] > 0
                                   for p in plots), plots
    _no_widget_errors(page, watch)
    sources = bs.bokeh_sources(page)
    assert {"deflection", "contact", "profile"} <= set(sources), sorted(sources)
    before = sources["deflection"]
    assert "55.0 mph" in _crossing_summary(page)

    # 1. the speed slider, from the keyboard: 10 steps of 0.5 mph, 55 -> 60 mph
    readout = speed.locator(".widget-readout")
    assert float(readout.inner_text()) == pytest.approx(55.0)
    handle = speed.locator(".noUi-handle")
    handle.focus()
    for _ in range(10):
        handle.press("ArrowRight")
    assert float(readout.inner_text()) == pytest.approx(60.0)
    after = _wait_for_source_change(page, "deflection", before)
    _wait_until(page, lambda: "60.0 mph" in _crossing_summary(page))  # same update
    summary = _crossing_summary(page)
    bs.screenshot(page, "live-04-speed")
    assert "60.0 mph" in summary, summary
    # faster: the front axle covers the same road in fewer time steps; the peaks differ
    assert after["dynamic"][0] < before["dynamic"][0], (before, after)   # fewer points
    assert after["dynamic"][4] != pytest.approx(before["dynamic"][4])    # other max deflection
    assert after["static"][4] == pytest.approx(before["static"][4], rel=1e-3)  # same peak static
    _no_widget_errors(page, watch)

    # 2. the truck dropdown: S2 has two axle groups instead of three, a lighter Table 2 mean
    contact = bs.bokeh_sources(page)["contact"]
    assert contact["xs"][0] == 3, contact
    _dropdown(page, "truck").locator("select").select_option("S2")
    _wait_for_source_change(page, "contact", contact)
    _wait_until(page, lambda: bs.bokeh_sources(page)["contact"]["xs"][0] == 2)
    contact_after = bs.bokeh_sources(page)["contact"]
    weight = _slider(page, "gross weight").locator(".widget-readout")
    _wait_until(page, lambda: "S2," in _crossing_summary(page))
    bs.screenshot(page, "live-04-truck")
    assert contact_after["xs"][0] == 2, contact_after
    assert float(weight.inner_text()) == pytest.approx(15.26)          # Table 2, S2 mean
    summary = _crossing_summary(page)
    assert "S2, 15.3 kips at 60.0 mph" in summary, summary
    assert bs.bokeh_sources(page)["deflection"] != after
    _no_widget_errors(page, watch)
    # the kernel logged no exception from a widget callback (its stderr is the server's log)
    log = dlf_app.log_path.read_text(errors="replace")
    assert "Traceback (most recent call last)" not in log, dlf_app.log_tail(60)
