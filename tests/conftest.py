"""Shared fixtures. BLAS threads are pinned to one: the engine parallelizes over crossings and
many tiny matrix operations only thrash when BLAS spreads them over cores (pycba does the same)."""

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import dlfkit  # noqa: E402


@pytest.fixture(scope="session")
def paper_bridge():
    """The paper's 100-ft bridge with the default number of modes."""
    return dlfkit.Bridge.paper_example()


@pytest.fixture(scope="session")
def rough_profile():
    """A deterministic good deck (IRI 2.3 m/km, a = 0.002 cm^2/(c/m), n = 1.92, one-sided),
    x in [-80, 80] m: rough enough to excite every mode, mild enough that the paper's S2 keeps
    its wheels on the deck."""
    return dlfkit.RoadProfile.from_psd(0.002e-4, 1.92, start=-80.0, end=80.0, dx=0.02,
                                       convention="one-sided", seed=7)


@pytest.fixture(scope="session")
def severe_profile():
    """Table 4's mean spectrum read literally (paper amplitudes sqrt(4 S dg)), IRI ~7 m/km."""
    return dlfkit.RoadProfile.from_psd(0.0098e-4, 1.92, start=-80.0, end=80.0, dx=0.02,
                                       seed=7)


@pytest.fixture(scope="module")
def browser():
    """One headless Chromium per test module (skips, or fails under DLFKIT_REQUIRE_BROWSER=1);
    tests/test_browser.py and tests/test_browser_live.py use it."""
    import browser_support as bs
    exe = bs.require_chromium()
    b = bs.Browser(exe)
    try:
        yield b
    finally:
        b.close()


# ------------------------------------------------------------------ the report, executed once
#: Parameters the shared report overrides (``-p NAME VALUE``, as typed on the command line).
#: Each belongs to one notebook and is not its default, so the override path of ``dlfkit
#: report`` and some non-default code paths of the notebooks run on every test run.
REPORT_OVERRIDES = {"bump_height_in": "0.4",            # 01
                    "convention": "one-sided",          # 02
                    "n_modes": "3",                     # 03
                    "iso_classes": '["A", "C"]',        # 05
                    "n_girders": "4", "girder_spacing_ft": "9.0"}   # 06


@pytest.fixture(scope="session")
def kernel_env():
    """Kernels of this Python that import this checkout's dlfkit (absolute PYTHONPATH)."""
    import sys
    from pathlib import Path

    from dlfkit.app import report

    root = Path(__file__).resolve().parents[1]
    km = report.current_env_kernel_manager()(kernel_name="python3")
    assert km.kernel_spec.argv[0] == sys.executable, km.kernel_spec.argv
    saved = os.environ.get("PYTHONPATH")
    paths = [str(Path(p).resolve()) for p in (saved or "").split(os.pathsep) if p]
    os.environ["PYTHONPATH"] = os.pathsep.join([str(root)] + paths)
    yield
    if saved is None:
        os.environ.pop("PYTHONPATH", None)
    else:
        os.environ["PYTHONPATH"] = saved


@pytest.fixture(scope="session")
def quick_report(tmp_path_factory, kernel_env):
    """``dlfkit report --quick -p ... --out DIR`` (:data:`REPORT_OVERRIDES`), once a session.

    Every notebook is executed once here in report mode; tests/test_notebooks.py checks the
    executed notebooks and files, tests/test_browser.py opens the pages (``--dist loadgroup``
    keeps both modules on one worker, see ``pytest_xdist_make_scheduler``). Returns
    ``(folder, printed output, overrides)``; ``DLFKIT_BROWSER_REPORT=DIR`` reuses a report
    made before (with the same overrides).
    """
    import argparse
    import contextlib
    import io
    from pathlib import Path

    reuse = os.environ.get("DLFKIT_BROWSER_REPORT")
    if reuse:
        return Path(reuse), "", dict(REPORT_OVERRIDES)
    from dlfkit.app.report import add_report_parser
    out = tmp_path_factory.mktemp("report")
    parser = argparse.ArgumentParser(prog="dlfkit")
    add_report_parser(parser.add_subparsers())
    argv = ["report", "--out", str(out), "--quick"]
    for name, value in REPORT_OVERRIDES.items():
        argv += ["-p", name, value]
    args = parser.parse_args(argv)
    log = io.StringIO()
    with contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        status = args.func(args)
    assert status == 0, f"dlfkit report failed:\n{log.getvalue()}"
    return out, log.getvalue(), dict(REPORT_OVERRIDES)


#: Test files whose tests share one pytest-xdist worker: they share ``quick_report``.
REPORT_GROUP = ("test_notebooks.py", "test_browser.py", "test_pdf.py")


#: Files started before the rest: the longest units of work after the report's.
EARLY = ("test_browser_live.py",)


def _group(nodeid: str) -> int:
    """Run order of a test: the report's files first (the longest unit of work), then the live
    browser tests, the notebooks under nbval, then the rest in collection order."""
    path = nodeid.split("::", 1)[0]
    name = path.rsplit("/", 1)[-1]
    if name in REPORT_GROUP:
        return 0
    if name in EARLY:
        return 1
    return 2 if path.endswith(".ipynb") else 3


def pytest_collection_modifyitems(config, items):
    """Start the longest units of work first, so that two workers finish together."""
    items.sort(key=lambda item: _group(item.nodeid))      # stable: files keep their order


@pytest.hookimpl(optionalhook=True)        # a plain run (-p no:xdist) has no such hook
def pytest_xdist_make_scheduler(config, log):
    """``--dist loadscope`` (pyproject's addopts) with the report's files as one unit.

    loadscope keeps each file on one worker: a notebook's nbval cells share one kernel and
    must run in order, and a module's fixtures are built once. The files that read the
    session's ``quick_report`` go together, so it is built once. Units are handed out in
    collection order (longest first, see :func:`pytest_collection_modifyitems`).
    """
    if config.getvalue("dist") != "loadscope":
        return None
    from xdist.scheduler import LoadScopeScheduling

    class ReportTogether(LoadScopeScheduling):
        def _split_scope(self, nodeid):
            if nodeid.split("::", 1)[0].rsplit("/", 1)[-1] in REPORT_GROUP:
                return "the report"
            return super()._split_scope(nodeid)

    config.option.loadscopereorder = False
    return ReportTogether(config, log)
