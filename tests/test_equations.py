"""Equation numbers on the report's pages (issue #20): the paper's equations carry the paper's
numbers, the ones derived here the page's own (``1.1``, ``1.2``, ... on notebook 01)."""

import re
from pathlib import Path

import nbformat
import pytest

from dlfkit.app import report

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
#: The paper's numbered equations: Eqs 1-22.
PAPER_EQUATIONS = range(1, 23)


def test_own_numbers_have_the_pages_prefix_and_paper_tags_stay():
    src = ("$$a = b \\tag{Eq 17}$$ and $$c = d$$\n`$$e$$` $$f = g$$")
    out, nxt = report.number_equations(src, 1, report.equation_prefix("01_truck_models"))
    assert "\\tag{Eq 17}" in out and "$$c = d \\tag{1.1}$$" in out and "\\tag{1.2}" in out
    assert "`$$e$$`" in out and nxt == 3
    assert report.equation_prefix("00_index") == "0." and report.equation_prefix("x") == ""


@pytest.mark.parametrize("stem", ["01_truck_models", "02_road_roughness", "03_bridge_dynamics"])
def test_the_papers_display_equations_carry_its_numbers(stem):
    nb = nbformat.read(NOTEBOOKS / f"{stem}.ipynb", as_version=4)
    text = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    tags = re.findall(r"\\tag\{Eqs? (\d+)(?:-(\d+))?\}", text)
    assert tags, f"{stem}: no display equation with the paper's number"
    for lo, hi in tags:
        assert int(lo) in PAPER_EQUATIONS and (not hi or int(lo) < int(hi) <= 22), (lo, hi)
    expected = {"01_truck_models": {"2", "3", "4"}, "02_road_roughness": {"8", "15", "17"},
                "03_bridge_dynamics": {"18", "21"}}[stem]
    assert expected <= {lo for lo, _ in tags}, tags
