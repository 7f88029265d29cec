"""Helpers of the browser tests (tests/test_browser.py): Debian's Chromium driven headless by
Playwright for Python, with every request to anything but loopback cut off, and a Voilà server
on 127.0.0.1 for the live widgets.

Offline is enforced three times over:

* ``--host-resolver-rules`` makes every host name but ``localhost`` fail to resolve;
* ``--proxy-server`` sends whatever is not loopback (an IP literal, say) to a closed port on
  127.0.0.1, so it is refused there (loopback bypasses the proxy, Chromium's default);
* a Playwright route on the browser context aborts every request whose URL is not ``file:``,
  ``data:``, ``blob:``, ``about:`` or loopback ``http(s)``, and records it in
  :attr:`PageWatch.blocked`, so a test can assert that a page needed nothing from outside.

No browser is ever downloaded: the executable is Debian's ``/usr/bin/chromium`` (or
``$DLFKIT_CHROMIUM``); without it the tests skip with a message saying how to install it, and
fail instead when ``DLFKIT_REQUIRE_BROWSER=1`` (set by ``.ci/run``, so CI cannot skip them).
Screenshots go to ``test-artifacts/browser/`` at the repository root (or
``$DLFKIT_TEST_ARTIFACTS``).
"""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import urlsplit

import pytest

REPO = Path(__file__).resolve().parents[1]
ARTIFACTS = Path(os.environ.get("DLFKIT_TEST_ARTIFACTS", REPO / "test-artifacts")) / "browser"

#: Loopback host names and addresses a page may talk to.
LOOPBACK = frozenset({"127.0.0.1", "localhost", "::1", "[::1]"})
#: URL schemes that never reach the network.
LOCAL_SCHEMES = frozenset({"file", "data", "blob", "about", "chrome-error", "devtools"})
#: A closed port on loopback: everything that is not loopback is proxied here and refused.
DEAD_PROXY = "127.0.0.1:9"

#: Chromium flags: headless-safe as root, no background traffic, no network but loopback.
LAUNCH_ARGS = [
    "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--disable-default-apps", "--disable-extensions", "--no-default-browser-check",
    "--metrics-recording-only", "--disable-domain-reliability", "--disable-breakpad",
    "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE localhost, EXCLUDE 127.0.0.1",
    f"--proxy-server=http://{DEAD_PROXY}",
    "--proxy-bypass-list=127.0.0.1;localhost;[::1]",
]


# the same lookup as ``dlfkit report --pdf`` ($DLFKIT_CHROMIUM, Debian's, or on PATH)
from dlfkit.app.pdf import chromium_executable  # noqa: E402


def _missing(reason: str):
    """Skip with ``reason``, or fail when the environment demands the browser tests run."""
    if os.environ.get("DLFKIT_REQUIRE_BROWSER", "").strip() not in ("", "0"):
        pytest.fail(f"DLFKIT_REQUIRE_BROWSER is set but {reason}", pytrace=False)
    pytest.skip(reason)


def require_chromium() -> str:
    """The Chromium executable, or skip (fail under ``DLFKIT_REQUIRE_BROWSER=1``)."""
    exe = chromium_executable()
    if exe is None:
        _missing("Chromium not found (looked for $DLFKIT_CHROMIUM, /usr/bin/chromium, chromium "
                 "on PATH): install Debian's with `apt-get install -y chromium` (.ci/run does)")
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        _missing("Playwright for Python is not installed: pip install -e '.[test]' "
                 "(never `playwright install`: the tests use the system Chromium)")
    return exe


def require_module(name: str, hint: str) -> None:
    """Skip (fail under ``DLFKIT_REQUIRE_BROWSER=1``) when a module cannot be imported."""
    try:
        __import__(name)
    except ImportError:
        _missing(f"{name} is not installed: {hint}")


def is_local_url(url: str) -> bool:
    """True for URLs that stay on this machine (file/data/blob, loopback http(s)/ws)."""
    parts = urlsplit(url)
    if parts.scheme in LOCAL_SCHEMES:
        return True
    host = (parts.hostname or "").lower()
    return parts.scheme in ("http", "https", "ws", "wss") and (
        host in LOOPBACK or host.startswith("127."))


# ------------------------------------------------------------------------------ pages
@dataclass
class PageWatch:
    """What one page did: console messages, uncaught exceptions, blocked and failed requests."""

    console: list = field(default_factory=list)     # (type, text, url)
    page_errors: list = field(default_factory=list)
    blocked: list = field(default_factory=list)     # URLs aborted by the offline route
    failed: list = field(default_factory=list)      # (url, failure text)

    def errors(self, allow: tuple[str, ...] = ()) -> list[str]:
        """Console errors and uncaught exceptions, except those containing an ``allow`` text.

        ``Failed to load resource`` errors of requests the offline route blocked on purpose are
        matched against ``allow`` by their URL.
        """
        out = []
        for kind, text, url in self.console:
            if kind != "error":
                continue
            if any(a in text or a in (url or "") for a in allow):
                continue
            out.append(f"console.error: {text} ({url})" if url else f"console.error: {text}")
        out += [f"uncaught: {e}" for e in self.page_errors if not any(a in e for a in allow)]
        return out

    def unexpected_blocked(self, allow: tuple[str, ...] = ()) -> list[str]:
        """Blocked (non-loopback) requests, except those whose URL contains an ``allow`` text."""
        return [u for u in self.blocked if not any(a in u for a in allow)]


class Browser:
    """One headless Chromium; :meth:`page` opens an offline page with a fresh :class:`PageWatch`."""

    def __init__(self, executable: str, viewport=(1300, 900)):
        from playwright.sync_api import sync_playwright
        self._pw_cm = sync_playwright()
        self._pw = self._pw_cm.__enter__()
        try:
            self.browser = self._pw.chromium.launch(executable_path=executable, headless=True,
                                                    args=LAUNCH_ARGS, timeout=60_000)
        except BaseException:
            self._pw_cm.__exit__(None, None, None)
            raise
        self.viewport = {"width": viewport[0], "height": viewport[1]}
        self._contexts = []

    @staticmethod
    def _offline_route(watch: PageWatch):
        def handle(route):
            url = route.request.url
            if is_local_url(url):
                route.continue_()
            else:
                watch.blocked.append(url)
                route.abort("blockedbyclient")
        return handle

    def page(self):
        """(page, watch): a new context and page, offline, recording its console and requests."""
        ctx = self.browser.new_context(viewport=self.viewport, service_workers="block")
        self._contexts.append(ctx)
        watch = PageWatch()
        ctx.route("**/*", self._offline_route(watch))
        page = ctx.new_page()
        page.on("console", lambda m: watch.console.append(
            (m.type, m.text, (m.location or {}).get("url", ""))))
        page.on("pageerror", lambda e: watch.page_errors.append(str(e)))
        page.on("requestfailed", lambda r: watch.failed.append((r.url, r.failure)))
        page.set_default_timeout(30_000 * patience())   # Playwright's own waits, as ours
        return page, watch

    def close(self) -> None:
        for ctx in self._contexts:
            with contextlib.suppress(Exception):
                ctx.close()
        with contextlib.suppress(Exception):
            self.browser.close()
        with contextlib.suppress(Exception):
            self._pw_cm.__exit__(None, None, None)


#: JS: the tallest scrolled content of the page (Voilà scrolls a panel, not the document).
_CONTENT_HEIGHT_JS = r"""
() => Math.max(document.documentElement.scrollHeight,
  ...Array.from(document.querySelectorAll('body *'))
     .filter(e => ['auto', 'scroll'].includes(getComputedStyle(e).overflowY))
     .map(e => e.scrollHeight + e.getBoundingClientRect().top))
"""


def screenshot(page, name: str, max_height: int = 12_000) -> Path:
    """Save a PNG of the whole page under :data:`ARTIFACTS` and return its path.

    Where the page scrolls an inner panel (Voilà), the viewport is stretched to its content
    for the shot (at most ``max_height`` px) and restored afterwards.
    """
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    path = ARTIFACTS / f"{name}.png"
    size = page.viewport_size
    height = int(min(max_height, page.evaluate(_CONTENT_HEIGHT_JS)))
    if size and height > size["height"]:
        page.set_viewport_size({"width": size["width"], "height": height})
        try:
            page.wait_for_timeout(300)   # let bokeh re-lay out
            page.screenshot(path=str(path), full_page=True)
        finally:
            page.set_viewport_size(size)
    else:
        page.screenshot(path=str(path), full_page=True)
    return path


# ------------------------------------------------------------------------------ bokeh
#: JS: every bokeh plot (``Plot``/``figure`` model) of every BokehJS document on the page, with
#: its view's canvas size (CSS box and the primary canvas' pixels), its glyph renderers and the
#: rows of their data. A plot without a view, or a canvas of 0 px, is a blank pane.
BOKEH_PLOTS_JS = r"""
() => {
  const B = window.Bokeh;
  if (!B || !B.documents || !B.index) return {loaded: false, plots: [], docs: 0};
  const Plot = B.require('models/plots/plot').Plot;
  const plots = [];
  for (const d of B.documents) {
    for (const m of d.all_models) {
      if (!(m instanceof Plot)) continue;
      const v = B.index.find_one(m);
      let w = 0, h = 0, cw = 0, ch = 0, glyphs = 0, rows = 0, painted = 0;
      if (v && v.canvas_view) {
        const canvas = v.canvas_view.primary.canvas;
        cw = canvas.width; ch = canvas.height;
        if (cw > 0 && ch > 0) {   // share of pixels painted (not transparent, not white)
          const px = canvas.getContext('2d').getImageData(0, 0, cw, ch).data;
          let n = 0;
          for (let i = 0; i < px.length; i += 4)
            if (px[i + 3] > 0 && (px[i] < 245 || px[i + 1] < 245 || px[i + 2] < 245)) n++;
          painted = n / (cw * ch);
        }
        const r = v.canvas_view.el.getBoundingClientRect();
        w = r.width; h = r.height;
      }
      for (const r of m.renderers) {
        if (r.data_source && r.data_source.data) {
          glyphs += 1;
          const cols = Object.values(r.data_source.data);
          if (cols.length) rows = Math.max(rows, cols[0].length);
        }
      }
      const title = (m.title && m.title.text !== undefined) ? String(m.title.text) : '';
      plots.push({id: m.id, title, has_view: !!(v && v.canvas_view), width: w, height: h,
                  canvas_width: cw, canvas_height: ch, painted, glyphs, rows});
    }
  }
  return {loaded: true, plots, docs: B.documents.length, version: B.version};
}
"""

#: JS: named ColumnDataSources of all bokeh documents -> {column: [rows, numbers, sum, min, max,
#: first, last]} (rows: the column's length; numbers: the count of numbers in it, nested lists
#: of a multi-line flattened): a digest that changes when the plotted data change.
BOKEH_SOURCES_JS = r"""
() => {
  const B = window.Bokeh;
  if (!B || !B.documents) return null;
  const out = {};
  for (const d of B.documents) {
    for (const m of d._all_models ? d._all_models.values() : d.all_models) {
      if (m.type !== 'ColumnDataSource' || !m.name) continue;
      const cols = {};
      for (const [k, v] of Object.entries(m.data)) {
        const flat = [];
        const push = (x) => { if (x && typeof x !== 'string' && x.length !== undefined)
                                for (const y of x) push(y);
                              else if (typeof x === 'number') flat.push(x); };
        push(v);
        const fin = flat.filter(Number.isFinite);
        let s = 0; for (const x of fin) s += x;
        cols[k] = [v.length, flat.length, s, fin.length ? Math.min(...fin) : null,
                   fin.length ? Math.max(...fin) : null,
                   fin.length ? fin[0] : null, fin.length ? fin[fin.length - 1] : null];
      }
      out[m.name] = cols;
    }
  }
  return out;
}
"""


#: JS: the text of every bokeh ``Div`` (the panels' summaries).
BOKEH_DIVS_JS = r"""
() => {
  const B = window.Bokeh;
  if (!B || !B.documents) return [];
  const out = [];
  for (const d of B.documents)
    for (const m of d.all_models)
      if (m.type === 'Div') out.push(String(m.text));
  return out;
}
"""


def bokeh_divs(page) -> list[str]:
    """Texts (HTML) of the bokeh ``Div`` models on the page."""
    return page.evaluate(BOKEH_DIVS_JS)


def bokeh_plots(page) -> dict:
    """Bokeh plots on the page (see :data:`BOKEH_PLOTS_JS`)."""
    return page.evaluate(BOKEH_PLOTS_JS)


def bokeh_sources(page) -> dict | None:
    """Digest of the named ColumnDataSources (see :data:`BOKEH_SOURCES_JS`)."""
    return page.evaluate(BOKEH_SOURCES_JS)


def wait_for_bokeh(page, n_plots: int | None = None, timeout: float = 60.0,
                   with_data: bool = False) -> dict:
    """Wait until BokehJS has views for all plots (at least ``n_plots``), with non-zero canvases
    (and, ``with_data``, data in every plot: a live panel fills its figures after its first
    computation, which a loaded machine delays).

    Returns the last :func:`bokeh_plots` reading even when it times out, so the caller's
    assertion shows what was missing.
    """
    deadline = time.monotonic() + timeout * patience()
    info = {"loaded": False, "plots": []}
    while time.monotonic() < deadline:
        info = bokeh_plots(page)
        plots = info["plots"]
        if info["loaded"] and plots and (n_plots is None or len(plots) >= n_plots) and all(
                p["has_view"] and min(p["width"], p["height"], p["canvas_width"],
                                    p["canvas_height"]) > 0 and (p["rows"] > 0 or not with_data)
                for p in plots):
            # settle: a second reading a moment later must agree
            page.wait_for_timeout(250)
            again = bokeh_plots(page)
            if len(again["plots"]) == len(plots):
                return again
        page.wait_for_timeout(250)
    return info


# ------------------------------------------------------------------------------ servers
def free_port() -> int:
    """A TCP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class VoilaServer:
    """``voila NOTEBOOK`` on 127.0.0.1, a random free port and a token, in its own process group.

    Two ways in: ``plain=False`` is what ``dlfkit voila`` runs (``--template=dlfkit``, the
    template found through ``JUPYTER_PATH``, in the notebook's folder); ``plain=True`` is a
    student's ``voila notebooks/NAME.ipynb`` typed in the repository's root, no option: the
    template comes from the root's ``voila.json`` and the installed environment's Jupyter data
    path (pyproject's shared-data).

    A third, ``readme=True``, is the README's ``dlfkit voila -- --port=... --no-browser`` typed
    in ``cwd`` (any folder): dlfkit's ``notebooks/`` served as a list; ``args`` go after
    ``--``, before the port and token.

    Use as a context manager (or call :meth:`stop`): the server and its kernels are terminated
    on exit, whatever happened, SIGKILL after a grace period.
    """

    def __init__(self, notebook: Path, log_path: Path, startup_timeout: float = 90.0,
                 env: dict | None = None, plain: bool = False, args=(), readme: bool = False,
                 cwd: Path | None = None):
        import secrets
        self.args = list(args)
        self.readme = bool(readme)
        self.cwd = cwd
        self.plain = bool(plain)
        self.extra_env = dict(env or {})
        self.notebook = Path(notebook)
        self.log_path = Path(log_path)
        self.token = secrets.token_hex(16)
        self.port = None
        self.proc = None
        self.startup_timeout = startup_timeout

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}/?token={self.token}"

    def _env(self) -> dict:
        env = dict(os.environ)
        # the kernel imports dlfkit from this checkout even when it is not pip-installed
        env["PYTHONPATH"] = os.pathsep.join(
            [str(REPO)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
        # private Jupyter dirs: no user-level config or kernelspec (a "python3" spec of another
        # Python) can change what this server runs; labextensions come from sys.prefix
        for var, sub in (("JUPYTER_RUNTIME_DIR", "runtime"), ("JUPYTER_DATA_DIR", "data"),
                         ("JUPYTER_CONFIG_DIR", "config")):
            path = self.log_path.parent / f"jupyter-{sub}"
            path.mkdir(parents=True, exist_ok=True)
            env[var] = str(path)
        env.pop("JUPYTER_PATH", None)
        if not self.plain:
            # dlfkit's Voilà template (`dlfkit voila`): the stock one without its CDN sheets
            from dlfkit.app.classroom import voila_env
            env = voila_env(env)
        env.setdefault("OMP_NUM_THREADS", "1")
        env.setdefault("OPENBLAS_NUM_THREADS", "1")
        env["PYDEVD_DISABLE_FILE_VALIDATION"] = "1"
        env.update(self.extra_env)
        return env

    def start(self) -> "VoilaServer":
        last = None
        for _attempt in range(3):   # a port taken between free_port() and bind: try another
            self.port = free_port()
            self._log = open(self.log_path, "ab")
            if self.readme:   # the README's `dlfkit voila -- --port=8866 --no-browser`
                cmd, cwd = [sys.executable, "-m", "dlfkit", "voila", "--"], self.cwd
            elif self.plain:
                cmd = [sys.executable, "-m", "voila",
                       str(self.notebook.resolve().relative_to(REPO))]
                cwd = REPO
            else:   # what `dlfkit voila` runs: its template and options
                from dlfkit.app.classroom import voila_command
                cmd, cwd = voila_command(self.notebook.name), self.notebook.parent
            self.proc = subprocess.Popen(
                [*cmd, *self.args, f"--port={self.port}",
                 "--no-browser", "--Voila.ip=127.0.0.1", f"--token={self.token}",
                 "--show_tracebacks=True"],
                cwd=cwd, env=self._env(), stdin=subprocess.DEVNULL,
                stdout=self._log, stderr=subprocess.STDOUT, start_new_session=True)
            try:
                self._wait_ready()
                return self
            except RuntimeError as exc:
                last = exc
                self.stop()
        raise RuntimeError(f"Voilà did not start: {last}")

    def _wait_ready(self) -> None:
        deadline = time.monotonic() + self.startup_timeout
        probe = f"http://127.0.0.1:{self.port}/voila/static/voila.js?token={self.token}"
        opener = urllib.request.build_opener(urllib.request.ProxyHandler({}))  # never a proxy
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"exited with {self.proc.returncode}:\n{self.log_tail()}")
            try:
                with opener.open(probe, timeout=2) as r:
                    if r.status < 500:
                        return
            except urllib.error.HTTPError as e:
                if e.code < 500:   # the server answers: it is up
                    return
            except OSError:
                pass
            time.sleep(0.2)
        raise RuntimeError(f"no answer on port {self.port} within {self.startup_timeout} s:\n"
                           f"{self.log_tail()}")

    def log_tail(self, n: int = 40) -> str:
        try:
            return "\n".join(self.log_path.read_text(errors="replace").splitlines()[-n:])
        except OSError:
            return ""

    def stop(self) -> None:
        if self.proc is None:
            return
        proc, self.proc = self.proc, None
        if proc.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGTERM)
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                pass
        # the kernels are in the same process group: make sure nothing of it survives
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(proc.pid, signal.SIGKILL)
        with contextlib.suppress(subprocess.TimeoutExpired):
            proc.wait(timeout=5)
        with contextlib.suppress(Exception):
            self._log.close()

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()


# ------------------------------------------------------------------------------ tables
#: JS: every <table> as rendered text, rows of cells with colspans repeated, and which rows are
#: header rows (in <thead>, or made of <th> cells only).
TABLES_JS = r"""
() => Array.from(document.querySelectorAll('table')).map(t => ({
  visible: t.getBoundingClientRect().width > 0 && t.getBoundingClientRect().height > 0,
  rows: Array.from(t.rows).map(r => ({
    head: r.parentElement.tagName === 'THEAD' ||
          Array.from(r.cells).every(c => c.tagName === 'TH'),
    cells: Array.from(r.cells).flatMap(c => Array(c.colSpan || 1).fill(c.innerText.trim())),
  })),
}))
"""


@dataclass
class Table:
    """A rendered HTML table (as pandas writes a DataFrame): column labels joined over the header
    rows, row labels from the first cell of each body row."""

    columns: list
    index: list
    body: list     # rows of cell texts, the row label excluded
    visible: bool

    @classmethod
    def from_js(cls, t: dict) -> "Table":
        head = [r["cells"] for r in t["rows"] if r["head"]]
        body = [r["cells"] for r in t["rows"] if not r["head"]]
        width = max([len(r) for r in head + body] or [0])
        cols = []
        for j in range(1, width):
            parts = [r[j] for r in head if j < len(r) and r[j]]
            cols.append(" / ".join(dict.fromkeys(parts)))
        return cls(columns=cols, index=[r[0] if r else "" for r in body],
                   body=[r[1:] for r in body], visible=t["visible"])

    def cell(self, row: str, column: str) -> str:
        """Text of the cell at row label ``row`` and a column whose label ends with ``column``."""
        i = self.index.index(row)
        matches = [j for j, c in enumerate(self.columns) if c == column or c.endswith(
            " / " + column)]
        if not matches:
            raise KeyError(f"no column {column!r} in {self.columns}")
        return self.body[i][matches[0]]

    def has_columns(self, *names) -> bool:
        return all(any(c == n or c.endswith(" / " + n) for c in self.columns) for n in names)


def tables(page) -> list[Table]:
    """The page's tables as rendered (see :data:`TABLES_JS`)."""
    return [Table.from_js(t) for t in page.evaluate(TABLES_JS)]


def shows_number(text: str, expected: float) -> bool:
    """True when ``text`` is ``expected`` written to the precision it shows
    (``"15.26"`` for 15.2600001, ``"3.9352"`` for 3.93518, ``"3.5025e+06"``)."""
    text = text.strip().replace("\u2212", "-").replace(",", "")
    try:
        value = float(text)
    except ValueError:
        return False
    mantissa = text.lower().split("e")[0]
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    exponent = int(text.lower().split("e")[1]) if "e" in text.lower() else 0
    return abs(value - expected) <= 0.5000001 * 10.0 ** (exponent - decimals) + 1e-12 * abs(
        expected)


def outside(watch, allowed) -> list[str]:
    """The outside requests a page made that ``allowed`` does not tolerate, sorted."""
    return sorted(set(watch.unexpected_blocked(tuple(allowed))))


def patience() -> float:
    """How much longer than on an idle machine a wait may take: the 1-minute load average per
    core (at least 1, at most 6), times ``$DLFKIT_BROWSER_PATIENCE`` (default 1).

    The waits poll a condition, so an idle machine pays nothing for a long ceiling; a loaded
    one (the suite's other workers, a colleague's benchmark on the 2 shared cores) gets the
    time it needs instead of a timeout (a live Voilà test failed once so).
    """
    try:
        load = os.getloadavg()[0] / max(1, os.cpu_count() or 1)
    except OSError:                                    # no load average on this platform
        load = 1.0
    try:
        factor = float(os.environ.get("DLFKIT_BROWSER_PATIENCE", "1") or 1)
    except ValueError:
        factor = 1.0
    return min(6.0, max(1.0, load)) * max(1.0, factor)


def wait_until(page, predicate, timeout: float = 60.0) -> bool:
    """Poll ``predicate()`` every 0.1 s (letting the page run) until true; False after
    ``timeout`` [s] of wall time scaled by :func:`patience` (so a slow predicate, or a loaded
    machine, does not cut the wait short, and an idle one returns as soon as it holds)."""
    deadline = time.monotonic() + timeout * patience()
    while time.monotonic() < deadline:
        if predicate():
            return True
        page.wait_for_timeout(100)
    return bool(predicate())


def settle(page, read, quiet: float = 1.0, timeout: float = 60.0):
    """Wait until ``read()`` gives the same value for ``quiet`` [s] (nothing still queued
    lands); return that value. The ceiling is ``timeout`` scaled by :func:`patience`."""
    deadline = time.monotonic() + timeout * patience()
    value, since = read(), time.monotonic()
    while time.monotonic() < deadline:
        page.wait_for_timeout(100)
        now = read()
        if now != value:
            value, since = now, time.monotonic()
        elif time.monotonic() - since >= quiet:
            break
    return value


#: JS: per bokeh plot, whether a legend is inside the plot frame (model: in ``center``; view:
#: the legend's box overlaps the frame's), and how many legends it has.
LEGENDS_JS = r"""
() => {
  const B = window.Bokeh;
  const Legend = B.require('models/annotations/legend').Legend;
  const Plot = B.require('models/plots/plot').Plot;
  const out = [];
  for (const d of B.documents) for (const m of d.all_models) {
    if (!(m instanceof Plot)) continue;
    const v = B.index.find_one(m);
    const inside = m.center.filter(r => r instanceof Legend).length;
    let overlap = 0, legends = 0;
    for (const side of ['center', 'left', 'right', 'above', 'below']) {
      for (const r of m[side]) {
        if (!(r instanceof Legend)) continue;
        legends += 1;
        const lv = v ? v.views.find_one(r) || v.renderer_view(r) : null;
        if (lv && lv.bbox && v.frame) {
          const a = lv.bbox, f = v.frame.bbox;
          const w = Math.min(a.right, f.right) - Math.max(a.left, f.left);
          const h = Math.min(a.bottom, f.bottom) - Math.max(a.top, f.top);
          if (w > 1 && h > 1 && a.width > 0) overlap += 1;
        }
      }
    }
    out.push({title: m.title ? String(m.title.text) : '', inside, overlap, legends});
  }
  return out;
}
"""


def legends(page) -> list[dict]:
    """Per bokeh plot: its title, legends inside its frame (model) and overlapping it (view)."""
    try:
        return page.evaluate(LEGENDS_JS)
    except Exception:          # a BokehJS without views.find_one: the model check alone
        return page.evaluate(LEGENDS_JS.replace(
            "v.views.find_one(r) || v.renderer_view(r)", "null"))


#: JS: words drawn on two lines (issue #26: "dynami / c"). Text is split at white space and
#: after the marks a line may break after (hyphen, dashes, slash); a piece whose characters
#: sit on more than one line was broken mid-word. Code, maths (typeset glyphs) and hidden
#: elements are left out. Returns ``[{word, where, text}]``.
BROKEN_WORDS_JS = r"""
() => {
  const out = [];
  const skip = el => !el || el.closest('code, script, style, .jp-InputArea, ' +
      '.jp-Cell-inputWrapper, .katex, math, .bk-Canvas');
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  let node;
  while ((node = walker.nextNode())) {
    const el = node.parentElement;
    if (skip(el) || !node.textContent.trim()) continue;
    if (getComputedStyle(el).visibility === 'hidden' || !el.getClientRects().length) continue;
    const text = node.textContent, re = /[^\s\-\u2013\u2014\/]+/g;
    let m;
    while ((m = re.exec(text))) {
      if (m[0].length < 2) continue;
      const r = document.createRange();
      r.setStart(node, m.index); r.setEnd(node, m.index + m[0].length);
      const tops = new Set(Array.from(r.getClientRects()).filter(q => q.width > 0)
                                .map(q => Math.round(q.top)));
      if (tops.size > 1) out.push({word: m[0], where: el.tagName + '.' + el.className,
          text: text.slice(Math.max(0, m.index - 30), m.index + m[0].length + 30)});
    }
  }
  return out;
}
"""

#: JS: the visible prose of a report page (code, maths, navigation and scripts left out), for
#: checks on what a reader sees written (maths typeset: issue #26).
PROSE_TEXT_JS = r"""
() => {
  const body = document.body.cloneNode(true);
  body.querySelectorAll('script, style, nav, .jp-InputArea, .jp-Cell-inputWrapper, ' +
      '.katex, math, .jp-CodeCell.celltag_parameters, table.dlf-params, code')
      .forEach(e => e.remove());
  return body.textContent;
}
"""

#: JS: the printed outputs (text/plain) that are visible, with their font and the body's.
PRINTED_JS = r"""
() => Array.from(document.querySelectorAll(
    '.jp-RenderedText[data-mime-type="text/plain"] pre'))
  .filter(p => p.getClientRects().length)
  .map(p => ({text: p.textContent.slice(0, 80), font: getComputedStyle(p).fontFamily,
              prose: getComputedStyle(document.querySelector('.jp-RenderedMarkdown p')
                                      || document.body).fontFamily,
              size: getComputedStyle(p).fontSize,
              para: getComputedStyle(p.closest('.jp-OutputArea') || document.body).fontSize}))
"""
