"""The ``dlfkit report`` command: its options, and the run that executes the notebooks.

:func:`run_report` checks the options before anything runs (bad ones raise ``ValueError``),
then per notebook: execute it, keep one BokehJS in the executed copy, write its CSVs and its
page; last the index and ``report.json``, and with ``--pdf`` the PDFs.
"""

from __future__ import annotations

import datetime as _dt
import json
import sys
import time
from pathlib import Path

from .bokehjs import bokehjs_file, dedupe_bokehjs
from .contents import _title, headline, visible_output_text
from .equations import katex_folder
from .execution import execute_notebook
from .figure_data import data_csv, write_figure_csvs
from .index import _index_page
from .notebooks import find_notebooks, notebook_dir
from .page import to_html
from .parameters import PAPER_PARAMETERS, _coerce, parse_value

__all__ = ["add_report_parser", "run_report"]


def add_report_parser(subparsers):
    """Add the ``report`` command to an argparse subparsers object (``dlfkit report``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``parser.add_subparsers()`` (dlfkit.cli.build_parser's).

    Returns
    -------
    argparse.ArgumentParser
        The ``report`` parser; its ``func`` default is :func:`run_report`.
    """
    r = subparsers.add_parser(
        "report", help="run every notebook and write an offline HTML report",
        description="Execute the workbench notebooks with papermill (report mode: static "
                    "figures) and write one HTML page per notebook plus index.html. The "
                    "pages embed their plotting JavaScript and open offline.")
    r.add_argument("--out", required=True, metavar="DIR",
                   help="output folder (created if needed; pages in it are replaced)")
    r.add_argument("-p", "--parameter", nargs=2, action="append", default=[],
                   metavar=("NAME", "VALUE"),
                   help="set a notebook parameter in every notebook that declares it, e.g. "
                        "-p speed_mph 60 [mph] or -p profile_counts '[10, 20]'; values are "
                        "Python literals, else text; repeatable")
    r.add_argument("--quick", action="store_true",
                   help="the notebooks' committed defaults (seconds each) instead of the "
                        "paper's sample sizes (50 weights x 20 profiles x 4 trucks)")
    r.add_argument("--notebooks", nargs="+", metavar="NAME",
                   help="only these notebooks, by name or number (e.g. 01 04)")
    r.add_argument("--source", metavar="DIR",
                   help="folder holding the notebooks (default: dlfkit's notebooks/)")
    r.add_argument("--timeout", type=float, default=1800.0,
                   help="time limit per notebook cell [s] (default 1800)")
    r.add_argument("--pdf", action="store_true",
                   help="also print every page and the index to PDF (NN_name.pdf) with the "
                        "system Chromium through Playwright, figures drawn and scaled to fit")
    r.set_defaults(func=run_report)
    return r


def run_report(args) -> int:
    """Run the report for parsed ``args``; return the exit status.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed by the parser of :func:`add_report_parser`: ``out``, ``parameter``, ``quick``,
        ``notebooks``, ``source``, ``timeout``.

    Returns
    -------
    int
        0 if every notebook ran, 1 if any failed (its page shows the traceback).

    Raises
    ------
    ValueError
        Bad options (unknown parameter, wrong type, missing folder), before anything runs.
    """
    try:
        import nbconvert  # noqa: F401
        import nbformat
        import papermill as pm
        from papermill.exceptions import PapermillExecutionError
    except ImportError as exc:
        raise ValueError(f"dlfkit report needs papermill and nbconvert ({exc}); install them "
                         "with: pip install 'dlfkit[notebooks]'") from None

    from ... import __version__

    source = Path(args.source) if args.source else notebook_dir()
    if not source.is_dir():
        raise ValueError(f"--source {source} is not a folder")
    books = find_notebooks(source, args.notebooks)
    if args.timeout <= 0:
        raise ValueError(f"--timeout must be > 0 s, got {args.timeout}")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} exists and is not a folder")

    declared = {b.stem: pm.inspect_notebook(str(b)) for b in books}
    overrides = {}
    for name, text in args.parameter:
        if not any(name in d for d in declared.values()):
            known = sorted({k for d in declared.values() for k in d})
            raise ValueError(f"-p {name}: no notebook has a parameter {name!r}; known: "
                             f"{', '.join(known)}")
        overrides[name] = parse_value(text)
    plans = []
    for b in books:
        params = {} if args.quick else dict(PAPER_PARAMETERS.get(b.stem, {}))
        params = {k: v for k, v in params.items() if k in declared[b.stem]}
        for k, v in overrides.items():
            if k in declared[b.stem]:
                params[k] = _coerce(k, v, declared[b.stem][k], b.stem)
        if "report_mode" in declared[b.stem]:
            params["report_mode"] = True
        plans.append((b, params))

    if getattr(args, "pdf", False):
        from ..pdf import require
        require()                        # no Playwright or Chromium: say so before the run
    out.mkdir(parents=True, exist_ok=True)
    mode = "the notebooks' quick defaults" if args.quick else "the paper's sample sizes"
    print(f"dlfkit report: {len(books)} notebooks from {source} -> {out} ({mode})", flush=True)
    rows, start = [], time.perf_counter()
    titles = [_title(nbformat.read(b, as_version=4)) or b.stem for b, _ in plans]
    bokeh_js = bokehjs_file(out)
    katex = katex_folder(out)
    for i, (b, params) in enumerate(plans):
        t0 = time.perf_counter()
        executed = out / b.name
        error = None
        try:
            nb = execute_notebook(b, executed, params, timeout=args.timeout)
        except PapermillExecutionError as exc:
            error = f"{exc.ename}: {exc.evalue}".strip()
            nb = nbformat.read(executed, as_version=4)
        except Exception as exc:          # kernel died, timeout, ...: report and go on
            error = f"{type(exc).__name__}: {exc}".splitlines()[0]
            nb = nbformat.read(b, as_version=4) if not executed.exists() else \
                nbformat.read(executed, as_version=4)
        if dedupe_bokehjs(nb):
            nbformat.write(nb, executed)
        from ...ui.tables import repr_artefacts
        reprs = repr_artefacts(visible_output_text(nb))
        if reprs:
            print(f"  {b.stem}: {len(reprs)} output(s) read like a Python repr, e.g. {reprs[0]}",
                  flush=True)
        csv_name = f"{b.stem}.csv"
        (out / csv_name).write_text(data_csv(nb), encoding="utf-8")
        write_figure_csvs(nb, out / f"{b.stem}_figures")
        nav = {"prev": {"href": f"{plans[i - 1][0].stem}.html", "title": titles[i - 1]}
               if i > 0 else None,
               "next": {"href": f"{plans[i + 1][0].stem}.html", "title": titles[i + 1]}
               if i + 1 < len(plans) else None,
               "csv": csv_name, "ipynb": executed.name, "figures": f"{b.stem}_figures/"}
        page = to_html(nb, out / f"{b.stem}.html", nav=nav, parameters=params,
                       declared=declared[b.stem], bokeh_js=bokeh_js, katex=katex)
        seconds = time.perf_counter() - t0
        rows.append({"name": b.stem, "title": _title(nb), "ok": error is None, "error": error,
                     "seconds": seconds, "parameters": params, "html": page.name,
                     "ipynb": executed.name, "csv": csv_name, "headline": headline(nb)})
        status = "ok" if error is None else f"FAILED ({error})"
        print(f"  {b.stem:<28} {status:<6} {seconds:7.1f} s", flush=True)
    total = time.perf_counter() - start
    meta = {"dlfkit_version": __version__, "generated": _dt.datetime.now().isoformat(
        timespec="seconds"), "seconds": total, "mode": mode,
        "python": f"{sys.version.split()[0]} ({sys.executable})", "bokeh_js": bokeh_js}
    (out / "index.html").write_text(_index_page(rows, meta), encoding="utf-8")
    (out / "report.json").write_text(json.dumps({**meta, "notebooks": rows}, indent=2,
                                                default=str), encoding="utf-8")
    failed = [r["name"] for r in rows if not r["ok"]]
    print(f"dlfkit report: {len(rows) - len(failed)}/{len(rows)} notebooks ok in {total:.1f} s; "
          f"open {out / 'index.html'}", flush=True)
    if getattr(args, "pdf", False):
        from ..pdf import PdfError, print_pages
        print("dlfkit report: printing the pages to PDF (Chromium)", flush=True)
        try:
            print_pages([out / r["html"] for r in rows] + [out / "index.html"],
                        log=lambda line: print(line, flush=True))
        except PdfError as exc:
            print(f"dlfkit report --pdf: {exc}", file=sys.stderr)
            return 2
    if failed:
        print(f"dlfkit report: failed: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0
