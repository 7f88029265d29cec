"""``dlfkit report``: run every workbench notebook with papermill and write an offline HTML report.

Each notebook in ``notebooks/`` runs in a fresh kernel of *this* Python (whatever kernelspecs
the user has installed), with ``report_mode = True`` so that it shows static bokeh figures
instead of live widgets; nbconvert turns each executed notebook into an HTML page and an index
page links them. The pages share one local BokehJS file beside them (no CDN, no widget
JavaScript from unpkg), so they open and show their plots without a network connection; each
page has a navigation bar (index, previous, next), its parameters as a table, its code hidden
behind a "show code" button, and its plotted data as ``NN_name.csv`` beside it.

Sample sizes: by default the paper's (notebook 04: 50 weights x 20 profiles x 4 trucks, Fig 8
with 10, 20 and 40 profiles per weight) and correspondingly larger studies elsewhere, see
:data:`PAPER_PARAMETERS`; ``--quick`` keeps the notebooks' committed defaults (seconds each).
``-p NAME VALUE`` overrides a parameter in every notebook that declares it.

Wire into the command line with ``add_report_parser(subparsers)``; the parser calls
:func:`run_report`, which returns the exit status (0 all notebooks ran, 1 one or more failed;
bad options raise ``ValueError``, which the CLI prints as one line and exits with status 2).

The package, a module per part of the work: :mod:`.command` (the options and the run),
:mod:`.parameters` (sample sizes, overrides, how a page shows them), :mod:`.notebooks` (which
notebooks), :mod:`.execution` (papermill in this Python's kernel), :mod:`.contents` (a
notebook's title, headline and visible text), :mod:`.page` (one HTML page),
:mod:`.equations` (MathML or KaTeX), :mod:`.bokehjs` (one shared BokehJS), :mod:`.figure_data`
(the plotted data as CSV) and :mod:`.index` (the index page). Every name is re-exported here,
so ``from dlfkit.app.report import ...`` reads as it did when the report was one module.
"""

# The names of the one-module report, private ones too (tests and callers use some of them).
# Only the standard library is imported at module level below them (papermill, nbconvert and
# bokeh inside the functions), so `dlfkit --help` stays fast.
from .bokehjs import _share_bokehjs, bokehjs_file, dedupe_bokehjs, nbformat_output
from .command import add_report_parser, run_report
from .contents import _title, headline, visible_output_text
from .equations import (_DISPLAY, _MATH, _katex_head, equation_prefix, katex_folder,
                        math_to_mathml, number_equations)
from .execution import _kernel_env, current_env_kernel_manager, execute_notebook
from .figure_data import (_attrs, _decode_column, _walk, data_csv, figure_tables, plotted_data,
                          write_figure_csvs)
from .index import _index_page
from .notebooks import find_notebooks, notebook_dir
from .page import _PAGE_CSS, _TOGGLE_JS, _nav_bar, _visible_outputs, to_html
from .parameters import (PAPER_PARAMETERS, _coerce, parameters_table, parse_value,
                         show_parameters_used)

__all__ = ["PAPER_PARAMETERS", "add_report_parser", "run_report", "find_notebooks",
           "notebook_dir", "current_env_kernel_manager", "execute_notebook", "to_html",
           "parse_value", "math_to_mathml", "parameters_table", "bokehjs_file", "plotted_data",
           "data_csv", "headline", "nbformat_output", "dedupe_bokehjs", "visible_output_text",
           "figure_tables", "write_figure_csvs", "number_equations", "equation_prefix",
           "katex_folder",
           "show_parameters_used"]
