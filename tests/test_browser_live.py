"""The live widgets in a real browser: Voilà serving the notebooks' panels (issues #5, #12,
#20).

Debian's Chromium, headless, driven by Playwright for Python, with no network but loopback
(see tests/browser_support.py). Voilà serves notebooks/04_dynamic_load_factor.ipynb on
127.0.0.1 (random port, token); the speed slider is moved with the keyboard and the truck
dropdown changed, and the plotted data read back from BokehJS must change accordingly, with no
widget in error; the crossing panel fits 1366x768, gives feedback, exports its data and code,
lets the latest input win; a fresh install says it compiles before its first crossing.

Screenshots: test-artifacts/browser/live-*.png. The group skips, saying why, without
Chromium/Playwright/Voilà; with DLFKIT_REQUIRE_BROWSER=1 (.ci/run) it fails instead.
"""

from __future__ import annotations

import re

import pytest

import browser_support as bs

pytestmark = pytest.mark.browser

NOTEBOOKS = bs.REPO / "notebooks"
DLF_NOTEBOOK = NOTEBOOKS / "04_dynamic_load_factor.ipynb"

#: Outside requests a Voilà page may make: none with dlfkit's template (`dlfkit voila`, or plain
#: `voila notebooks/` in the repository's root, whose voila.json names it), which drops the
#: stock template's two Font Awesome style sheets from a CDN (issue #20).
VOILA_OUTSIDE_ALLOWED = ()


# ================================================================================ fixtures
@pytest.fixture(scope="module")
def dlf_app(tmp_path_factory, browser):
    """Voilà serving notebook 04 on 127.0.0.1:<random> with a token, started as a student
    would, ``voila notebooks/04_dynamic_load_factor.ipynb`` in the repository's root with no
    option (so every live test also checks that plain Voilà asks nothing of the outside world);
    stopped at module end, whatever the tests did (the finalizer kills its process group,
    kernels included). The first-run test below serves through ``dlfkit voila``'s way."""
    bs.require_module("voila", "pip install -e '.[test]'")
    assert DLF_NOTEBOOK.exists(), DLF_NOTEBOOK
    log = tmp_path_factory.mktemp("voila") / "voila.log"
    server = bs.VoilaServer(DLF_NOTEBOOK, log, plain=True)
    server.start()
    try:
        yield server
    finally:
        server.stop()


# ================================================================================ live
def _slider(page, label):
    return page.locator(".widget-slider").filter(
        has=page.locator(".widget-label", has_text=label))


def _dropdown(page, label):
    return page.locator(".widget-dropdown").filter(
        has=page.locator(".widget-label", has_text=label))


def _wait_for_source_change(page, name, before, timeout=60.0):
    """Poll BokehJS until source ``name`` differs from ``before``; return the new digest."""
    now = {}

    def changed():
        now.update(bs.bokeh_sources(page) or {})
        return name in now and now[name] != before
    if not bs.wait_until(page, changed, timeout):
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
    assert not bs.outside(watch, VOILA_OUTSIDE_ALLOWED), bs.outside(watch, VOILA_OUTSIDE_ALLOWED)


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
    info = bs.wait_for_bokeh(page, timeout=120, with_data=True)
    bs.screenshot(page, "live-04-initial")
    import nbformat
    title = nbformat.read(DLF_NOTEBOOK, as_version=4).metadata["title"]   # titled page
    assert page.title() == title and title.startswith("04 — "), page.title()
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
    # the slider has no editable readout (it would clamp typed values silently); the number
    # box beside it shows the value (issue #12)
    readout = _entry(page, "speed")
    assert float(readout.input_value()) == pytest.approx(55.0)
    handle = speed.locator(".noUi-handle")
    handle.focus()
    for _ in range(10):
        handle.press("ArrowRight")
    assert bs.wait_until(page, lambda: float(readout.input_value()) == pytest.approx(60.0))
    assert float(readout.input_value()) == pytest.approx(60.0)
    after = _wait_for_source_change(page, "deflection", before)
    assert bs.wait_until(page, lambda: "60.0 mph" in _crossing_summary(page))  # same update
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
    assert bs.wait_until(page, lambda: bs.bokeh_sources(page)["contact"]["xs"][0] == 2)
    contact_after = bs.bokeh_sources(page)["contact"]
    weight = _entry(page, "gross weight")
    assert bs.wait_until(page, lambda: "S2," in _crossing_summary(page))
    bs.screenshot(page, "live-04-truck")
    assert contact_after["xs"][0] == 2, contact_after
    assert bs.wait_until(page, lambda: float(weight.input_value()) == pytest.approx(15.3))
    assert float(weight.input_value()) == pytest.approx(15.3)   # Table 2's S2 mean, 0.1 steps
    summary = _crossing_summary(page)
    assert "S2, 15.3 kips at 60.0 mph" in summary, summary
    assert bs.bokeh_sources(page)["deflection"] != after
    _no_widget_errors(page, watch)
    # the kernel logged no exception from a widget callback (its stderr is the server's log)
    log = dlf_app.log_path.read_text(errors="replace")
    assert "Traceback (most recent call last)" not in log, dlf_app.log_tail(60)


# ------------------------------------------------------------------------------ live panel
#: Width [px] of JupyterLab 4's notebook output column at 1366 px with the file browser open:
#: 1366 - 33 (left activity bar) - 256 (file browser) - 33 (right activity bar)
#: - 2 x 12 (notebook padding) - 64 (prompt) - 15 (scroll bar) = 941, rounded down.
JUPYTERLAB_OUTPUT_WIDTH = 940

#: JS: narrow the crossing panel's output area to ``width`` (the emulated JupyterLab column)
#: and report each bokeh plot's box against it.
NARROW_JS = r"""
(width) => {
  const panel = document.querySelector('.dlf-panel');
  const area = panel.closest('.jp-OutputArea') || panel.parentElement;
  area.style.maxWidth = width + 'px';
  area.style.width = width + 'px';
  window.dispatchEvent(new Event('resize'));
  return true;
}
"""
BOXES_JS = r"""
() => {
  const panel = document.querySelector('.dlf-panel');
  const area = panel.closest('.jp-OutputArea') || panel.parentElement;
  const a = area.getBoundingClientRect();
  const B = window.Bokeh, Plot = B.require('models/plots/plot').Plot;
  const plots = [];
  for (const d of B.documents) for (const m of d.all_models) {
    if (!(m instanceof Plot)) continue;
    const v = B.index.find_one(m);
    if (!v) continue;
    const r = v.el.getBoundingClientRect();
    plots.push({title: String(m.title.text), left: r.left, right: r.right, top: r.top,
                width: r.width, height: r.height});
  }
  return {area: {left: a.left, right: a.right, width: a.width},
          overflow: area.scrollWidth - area.clientWidth, plots};
}
"""


def _crossing_page(browser, dlf_app, viewport=(1366, 768)):
    page, watch = browser.page()
    page.set_viewport_size({"width": viewport[0], "height": viewport[1]})
    page.goto(dlf_app.url, wait_until="load", timeout=120_000)
    _slider(page, "speed").first.wait_for(state="visible", timeout=120_000)
    bs.wait_for_bokeh(page, timeout=60)
    return page, watch


#: JS: count the changes of the named ColumnDataSource's data from now on (window.__dlfChanges).
COUNT_CHANGES_JS = r"""
(name) => {
  const B = window.Bokeh;
  window.__dlfChanges = 0;
  for (const d of B.documents) for (const m of d.all_models)
    if (m.name === name && m.properties && m.properties.data)
      m.properties.data.change.connect(() => { window.__dlfChanges += 1; });
  window.__dlfBusySeen = 0;
  window.__dlfBusyOpacity = 1;      // the figures' opacity while busy (dimmed: issue #26)
  new MutationObserver(() => { const b = document.querySelector('.dlf-busy');
      if (!b) return;
      window.__dlfBusySeen += 1;
      const f = b.querySelector('.dlf-figures');
      if (f) window.__dlfBusyOpacity = Math.min(window.__dlfBusyOpacity,
                                                parseFloat(getComputedStyle(f).opacity));
      }).observe(document.body, {subtree: true,
      attributes: true, attributeFilter: ['class'], childList: true});
  return true;
}
"""


def _latest_input_wins_beside_fig7(page, watch):
    """At 1366x768 the speed slider and the whole of Fig 7 are on the screen together; five
    quick key presses turn the panel busy at once and give one recompute, of the last value."""
    page.evaluate("() => document.querySelector('.dlf-panel').scrollIntoView({block: 'start'})")
    # scrolled and laid out: the panel's top holds still (a condition, not a pause)
    bs.settle(page, lambda: page.evaluate(
        "() => Math.round(document.querySelector('.dlf-panel').getBoundingClientRect().top)"),
        quiet=0.3)
    fig7 = [p for p in page.evaluate(BOXES_JS)["plots"]
            if p["title"] == "Midspan deflection (Fig 7)"]
    slider = _slider(page, "speed").first.bounding_box()
    assert fig7 and slider, (fig7, slider)
    f = fig7[0]
    assert 0 <= f["top"] and f["top"] + f["height"] <= 768 and f["right"] <= 1366, f
    assert 0 <= slider["y"] and slider["y"] + slider["height"] <= 768, slider
    assert f["left"] >= slider["x"] + slider["width"], (f, slider)       # beside the controls
    assert f["height"] >= 250 and f["width"] >= 600, f
    page.evaluate(COUNT_CHANGES_JS, "deflection")
    readout = _entry(page, "speed")
    handle = _slider(page, "speed").locator(".noUi-handle")
    handle.focus()
    for _ in range(5):                                   # 55 -> 57.5 mph
        handle.press("ArrowRight")
    assert bs.wait_until(page, lambda: "57.5 mph" in _crossing_summary(page), timeout=60)
    # idle again, then anything still queued would land: the count of recomputes holds still
    # for a second (under load the wait grows; idle it costs about that second)
    assert bs.wait_until(page, lambda: page.locator(".dlf-busy").count() == 0
                         and "up to date" in page.locator(".dlf-status").inner_text(), 60)
    bs.settle(page, lambda: page.evaluate("() => window.__dlfChanges"), quiet=1.0)
    bs.screenshot(page, "live20-latest-input")
    assert float(readout.input_value()) == pytest.approx(57.5)
    assert "57.5 mph" in _crossing_summary(page)
    assert page.evaluate("() => window.__dlfBusySeen") > 0, "no busy state"
    assert page.evaluate("() => window.__dlfBusyOpacity") < 0.8, "figures not dimmed when busy"
    assert page.evaluate("() => window.__dlfChanges") == 1, "one recompute, of the last value"
    assert "up to date" in page.locator(".dlf-status").inner_text()
    _no_widget_errors(page, watch)


def test_live_panel_fits_1366_with_the_side_bar_open(browser, dlf_app):
    """Voilà at 1366x768: the latest input wins beside the whole of Fig 7 (issue #20, see
    :func:`_latest_input_wins_beside_fig7`); then the panel's column narrowed to JupyterLab's
    with the file browser open (emulated: :data:`JUPYTERLAB_OUTPUT_WIDTH`): every figure is
    whole, beside the controls (one column of figures there)."""
    page, watch = _crossing_page(browser, dlf_app)
    _latest_input_wins_beside_fig7(page, watch)
    page.evaluate(NARROW_JS, JUPYTERLAB_OUTPUT_WIDTH)
    panel_titles = ("Midspan deflection (Fig 7)", "Axle-group loads on road and deck",
                    "Road profile under the truck")

    def fitted():
        b = page.evaluate(BOXES_JS)
        a = b["area"]
        mine = [p for p in b["plots"] if p["title"] in panel_titles]
        return len(mine) >= 3 and all(p["left"] >= a["left"] - 1 and p["right"] <= a["right"] + 1
                                      for p in mine)
    # bokeh re-lays out after the resize: wait for the figures to fit the narrowed column
    # (the condition asserted below; a fixed pause was too short on a loaded machine), then
    # for the boxes to hold still
    bs.wait_until(page, fitted, 30)
    boxes = bs.settle(page, lambda: page.evaluate(BOXES_JS), quiet=0.5)
    bs.screenshot(page, "live12-1366-sidebar")
    area = boxes["area"]
    plots = [p for p in boxes["plots"] if p["title"] in panel_titles]
    plots.sort(key=lambda p: panel_titles.index(p["title"]))
    assert area["width"] <= JUPYTERLAB_OUTPUT_WIDTH + 1, area
    assert len(plots) >= 3, plots
    for p in plots:
        assert p["left"] >= area["left"] - 1 and p["right"] <= area["right"] + 1, (p, area)
        assert p["width"] >= 300 and p["height"] > 100, p
    controls = page.locator(".dlf-controls").first.bounding_box()
    assert all(p["left"] >= controls["x"] + controls["width"] - 1 for p in plots), (plots,
                                                                                  controls)
    assert boxes["overflow"] <= 1, boxes
    legends = [p for p in bs.legends(page) if p["title"] in panel_titles]
    assert len(legends) == 3 and not [p for p in legends if p["inside"] or p["overlap"]], legends
    _no_widget_errors(page, watch)


def _entry(page, label):
    """The number box beside the slider labelled ``label`` (its own row, not the panel's)."""
    cls = "contains(concat(' ', @class, ' '), ' {} ')".format
    return page.locator(
        f"xpath=//div[{cls('widget-hbox')}][div[{cls('widget-slider')}]/*[{cls('widget-label')}"
        f" and contains(., '{label}')]]/div[{cls('dlf-entry')}]//input")


def test_live_panel_feedback_and_export(browser, dlf_app, tmp_path):
    """Busy state appears and clears; a typed value out of range is reported in mph; the CSV
    download gives the plotted numbers; the copied code, run, gives the panel's DLF."""
    import csv
    page, watch = _crossing_page(browser, dlf_app, (1366, 900))
    page.evaluate("""() => { window.__dlfBusy = 0;
        new MutationObserver(() => { if (document.querySelector('.dlf-busy'))
            window.__dlfBusy += 1; }).observe(document.body, {subtree: true,
            attributes: true, attributeFilter: ['class'], childList: true}); }""")
    before = bs.bokeh_sources(page)["deflection"]
    speed = _entry(page, "speed")
    assert speed.count() == 1
    speed.fill("50")
    speed.press("Enter")
    _wait_for_source_change(page, "deflection", before)
    assert bs.wait_until(page, lambda: page.locator(".dlf-busy").count() == 0)
    assert page.evaluate("() => window.__dlfBusy") > 0, "no busy state while computing"
    assert page.locator(".dlf-busy").count() == 0
    assert "up to date" in page.locator(".dlf-status").inner_text()
    assert "50.0 mph" in _crossing_summary(page)

    # out of range: reported in display units, nothing applied
    digest = bs.bokeh_sources(page)["deflection"]
    speed.fill("150")
    speed.press("Enter")
    status = page.locator(".dlf-status")
    assert bs.wait_until(page, lambda: "outside" in status.inner_text())
    assert "150 mph" in status.inner_text() and "80 mph" in status.inner_text(), \
        status.inner_text()
    bs.screenshot(page, "live12-out-of-range")
    # the kernel has answered (the box shows the value in force again): nothing was applied
    assert bs.wait_until(page, lambda: speed.input_value().strip() not in ("", "150"))
    assert bs.bokeh_sources(page)["deflection"] == digest
    assert "50.0 mph" in _crossing_summary(page)

    # download data: the CSV holds the plotted numbers
    with page.expect_download(timeout=60_000) as dl:
        page.locator(".dlf-download-button").click()
    path = tmp_path / "crossing.csv"
    dl.value.save_as(path)
    rows = list(csv.DictReader(path.open()))
    dyn = [float(r["y"]) for r in rows if r["figure"] == "deflection" and r["series"] == "dynamic"]
    n, _, total, lo, hi, first, last = digest["dynamic"]
    assert len(dyn) == n and sum(dyn) == pytest.approx(total, rel=1e-12)
    assert (min(dyn), max(dyn), dyn[0], dyn[-1]) == pytest.approx((lo, hi, first, last))

    # copy as code: the snippet, run here, gives the DLF the panel shows
    page.locator("button.dlf-copy").click()
    code = page.locator("pre.dlf-code").inner_text()
    ns = {}
    exec(compile(code, "<copied>", "exec"), ns)
    m = re.search(r"DLF = ([0-9.]+)", _crossing_summary(page))
    assert m and ns["result"].dlf == pytest.approx(float(m.group(1)), abs=5e-4), (m, code)
    bs.screenshot(page, "live12-export")
    _no_widget_errors(page, watch)


def test_live_emptied_box_clears_the_old_message(browser, dlf_app):
    """Issue #26 item 16 in the browser: a box emptied after an out-of-range value clears the
    old message and shows the value in force again; nothing is recomputed."""
    page, watch = _crossing_page(browser, dlf_app, (1366, 900))
    speed, status = _entry(page, "speed"), page.locator(".dlf-status")
    assert bs.wait_until(page, lambda: "up to date" in status.inner_text())
    in_force = float(speed.input_value())
    digest = bs.bokeh_sources(page)["deflection"]
    speed.fill("150")
    speed.press("Enter")
    assert bs.wait_until(page, lambda: "outside" in status.inner_text()), status.inner_text()
    speed.fill("")
    speed.press("Enter")
    # no recompute to wait for: the kernel answers at once (5 s, scaled by the load, is ample;
    # while the bug stands the test costs no more than that)
    assert bs.wait_until(page, lambda: "outside" not in status.inner_text(), 5), \
        f"an emptied box left the old message: {status.inner_text()!r}"
    assert bs.wait_until(page, lambda: speed.input_value().strip() != ""), \
        "the emptied box does not show the value in force"
    assert float(speed.input_value()) == pytest.approx(in_force)
    assert "up to date" in status.inner_text(), status.inner_text()
    bs.screenshot(page, "live26-emptied-box")
    assert bs.bokeh_sources(page)["deflection"] == digest
    _no_widget_errors(page, watch)


# ================================================================================ issue #20
FIRST_RUN_NOTEBOOK = {
    "cells": [{"cell_type": "code", "execution_count": None, "id": "first-run",
               "metadata": {}, "outputs": [],
               "source": "from dlfkit.ui import panels, plotting\nplotting.notebook_output()\n"
                         "panels.prepare_engine()\n"
                         "crossing = panels.crossing_panel()\ncrossing.show()\n"}],
    "metadata": {"kernelspec": {"display_name": "Python 3 (ipykernel)", "language": "python",
                                "name": "python3"}},
    "nbformat": 4, "nbformat_minor": 5}


def _fresh_install_server(tmp_path, notebook: dict) -> "bs.VoilaServer":
    """Voilà (``dlfkit voila``'s way) on ``notebook`` with an empty compile cache."""
    import json
    bs.require_module("voila", "pip install -e '.[test]'")
    nb = tmp_path / "fresh_install.ipynb"
    nb.write_text(json.dumps(notebook))
    cache = tmp_path / "numba-cache"
    cache.mkdir()
    return bs.VoilaServer(nb, tmp_path / "voila.log", env={"NUMBA_CACHE_DIR": str(cache)})


def test_first_run_on_a_fresh_install_says_it_compiles(browser, tmp_path):
    """An empty compile cache (a fresh install): the panel is on the page with "compiling the
    engine once" before the first crossing, then draws it and says "up to date"."""
    with _fresh_install_server(tmp_path, FIRST_RUN_NOTEBOOK) as server:
        page, watch = browser.page()
        page.set_viewport_size({"width": 1366, "height": 768})
        page.goto(server.url, wait_until="load", timeout=120_000)
        status = page.locator(".dlf-status")
        status.first.wait_for(state="visible", timeout=120_000)
        text = status.first.inner_text()
        bs.screenshot(page, "live20-first-run")
        assert "compiling the engine once" in text, text
        assert bs.wait_until(page, lambda: "up to date" in status.first.inner_text(), 180), \
            status.first.inner_text()
        assert "DLF = " in _crossing_summary(page)
        bs.screenshot(page, "live20-first-run-done")
        _no_widget_errors(page, watch)


def test_first_run_read_while_the_notebook_runs_reaches_the_page(browser, tmp_path):
    """An empty compile cache, and a later cell that reads the panel's results while the
    notebook still runs (as notebook 04's cells do): the first draw then happens before Voilà's
    page listens to the widgets, and must still reach it (the figures with their data)."""
    import copy
    notebook = copy.deepcopy(FIRST_RUN_NOTEBOOK)
    notebook["cells"].append({"cell_type": "code", "execution_count": None,
                              "id": "read-results", "metadata": {}, "outputs": [],
                              "source": "print(round(crossing.summary['dlf'], 3))\n"})
    with _fresh_install_server(tmp_path, notebook) as server:
        page, watch = browser.page()
        page.goto(server.url, wait_until="load", timeout=180_000)
        _slider(page, "speed").first.wait_for(state="visible", timeout=180_000)
        info = bs.wait_for_bokeh(page, timeout=60, with_data=True)
        assert info["plots"] and all(p["rows"] > 0 for p in info["plots"]), info["plots"]
        assert "DLF = " in _crossing_summary(page)
        _no_widget_errors(page, watch)


# ================================================================================ issue #26
#: Slack on the issue's page times (2 s to a page that says what is happening, 8 s to 04's
#: crossing panel on a warm cache) while the test suite loads the machine with its other
#: workers; measured alone, see the README's "For a class".
TIMING_SLACK = float(__import__("os").environ.get("DLFKIT_TIMING_SLACK", "4"))

#: Culling shortened for the test, 12 s (a page loaded on a busy machine can take several
#: seconds to connect to its new kernel, which is idle meanwhile): the README's command with
#: options after ``--``, which win over dlfkit's :data:`dlfkit.app.classroom.VOILA_OPTIONS`.
TEST_CULL = ("--MappingKernelManager.cull_idle_timeout=12",
             "--MappingKernelManager.cull_interval=1")

#: JS: the kernel id a Voilà page runs on (its page config).
KERNEL_ID_JS = r"""
() => { const c = document.getElementById('jupyter-config-data');
        return c ? JSON.parse(c.textContent).kernelId || null : null; }
"""


def _kernel_alive(server, kernel_id) -> bool:
    import urllib.error
    import urllib.request
    opener = urllib.request.build_opener(urllib.request.ProxyHandler({}))
    url = f"http://127.0.0.1:{server.port}/api/kernels/{kernel_id}?token={server.token}"
    try:
        with opener.open(url, timeout=5) as r:
            return r.status == 200
    except urllib.error.HTTPError as e:
        if e.code == 404:
            return False
        raise


def _kernel_memory_mb(server) -> list[float]:
    """Resident memory [MB] of each kernel process under the server."""
    import psutil
    procs = psutil.Process(server.proc.pid).children(recursive=True)
    return [p.memory_info().rss / 2**20 for p in procs
            if "ipykernel" in " ".join(p.cmdline())]


def _open_timed(browser, server, path):
    """Open ``path`` on ``server`` at 1366x768; the times [s] from navigation to a visible
    loading message and to the crossing panel drawn with data."""
    import time
    page, watch = browser.page()
    page.set_viewport_size({"width": 1366, "height": 768})
    t0 = time.monotonic()
    page.goto(f"http://127.0.0.1:{server.port}/{path}?token={server.token}",
              wait_until="commit", timeout=120_000)
    page.locator("#loading_text").wait_for(state="visible", timeout=60_000)
    text = page.evaluate("() => document.getElementById('loading').innerText")
    t_message = time.monotonic() - t0
    page.wait_for_function("() => { const c = document.getElementById('rendered_cells');"
                           " return c && c.style.display !== 'none'; }", timeout=120_000)
    # the page's text is up: the server is still running the notebook's cells
    running = page.evaluate("() => !document.body.classList.contains('dlf-run-done') && "
                            "!document.getElementById('dlf-run-banner').hidden")
    assert running, "the page waited for the last cell (no progressive rendering)"
    _slider(page, "speed").first.wait_for(state="visible", timeout=180_000)
    assert bs.wait_until(page, lambda: any("Truck crossing" in d and "DLF = " in d
                                           for d in bs.bokeh_divs(page)), 120)
    t_panel = time.monotonic() - t0
    return page, watch, text, t_message, t_panel


def test_dlfkit_voila_serves_a_class(browser, tmp_path):
    """The README's ``dlfkit voila -- --port=... --no-browser``, typed in a folder that is not
    the repository: the notebook list of dlfkit's notebooks/ (templated, nothing from outside);
    04 opened from it says what it is doing at once and shows its crossing panel while the
    later cells still run (progressive rendering, a banner counting them); the kernel of a page
    that was left is culled, the one of an open page kept."""
    import time
    import nbformat
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    server = bs.VoilaServer(DLF_NOTEBOOK, tmp_path / "voila.log", readme=True, cwd=elsewhere,
                            args=TEST_CULL)
    with server:
        # 1. the tree page: every notebook, no outside request (the stock one loads Font
        # Awesome from a CDN), dlfkit's own list
        page, watch = browser.page()
        page.set_viewport_size({"width": 1366, "height": 768})
        page.goto(server.url, wait_until="load", timeout=60_000)
        page.locator(".voila-notebooks a").first.wait_for(state="visible", timeout=60_000)
        names = page.locator(".voila-notebooks a").all_inner_texts()
        bs.screenshot(page, "live26-tree")
        expected = sorted(p.name for p in NOTEBOOKS.glob("*.ipynb"))
        assert [n.strip() for n in names] == expected, names
        assert "dlfkit workbench" in page.title(), page.title()
        assert not bs.outside(watch, ()), bs.outside(watch, ())
        assert not watch.errors(), watch.errors()
        href = page.locator(".voila-notebooks a", has_text=DLF_NOTEBOOK.name).get_attribute(
            "href")
        assert href.startswith("/voila/render/04_dynamic_load_factor.ipynb"), href
        page.context.close()

        # 2. a first visit (fills the compile cache if it was empty); its kernel's memory
        page, watch, _, _, _ = _open_timed(browser, server, href.split("?")[0].lstrip("/"))
        first_kernel = page.evaluate(KERNEL_ID_JS)
        assert first_kernel and _kernel_alive(server, first_kernel)
        memory = _kernel_memory_mb(server)
        print(f"kernel memory after a visit of 04: {[round(m) for m in memory]} MB")
        assert memory and max(memory) < 600, memory          # README: about 0.4 GB a page
        _no_widget_errors(page, watch)
        page.context.close()                                 # the student leaves

        # 3. the second visit, warm cache: a message at once, the panel soon, the rest after
        page, watch, text, t_message, t_panel = _open_timed(
            browser, server, href.split("?")[0].lstrip("/"))
        title = nbformat.read(DLF_NOTEBOOK, as_version=4).metadata["title"]
        print(f"warm visit of 04: message after {t_message:.2f} s, crossing panel after "
              f"{t_panel:.2f} s")
        assert text.startswith("Opening " + title), text
        assert "first visit after an installation" in text, text
        assert t_message <= 2.0 * TIMING_SLACK, t_message
        assert t_panel <= 8.0 * TIMING_SLACK, t_panel
        banner = page.locator("#dlf-run-banner")
        bs.screenshot(page, "live26-04-progressive")
        assert bs.wait_until(page, lambda: page.evaluate(
            "() => document.body.classList.contains('dlf-run-done')"), 120)
        assert banner.is_hidden()
        bs.wait_for_bokeh(page, timeout=60, with_data=True)
        _no_widget_errors(page, watch)

        # 4. culling: the left page's kernel is shut down (12 s idle, checked every second);
        # the open page's kernel stays
        second_kernel = page.evaluate(KERNEL_ID_JS)
        assert bs.wait_until(page, lambda: not _kernel_alive(server, first_kernel), 60), \
            "the kernel of the page that was left is still alive"
        page.wait_for_timeout(14_000)
        assert _kernel_alive(server, second_kernel), "the open page's kernel was culled"
        page.context.close()
        deadline = time.monotonic() + 60
        while _kernel_alive(server, second_kernel) and time.monotonic() < deadline:
            time.sleep(0.5)
        assert not _kernel_alive(server, second_kernel), "the left page's kernel lives on"
