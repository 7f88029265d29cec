"""Prose and the columns beside it say the same number (issue #26 item 14).

A sentence that quotes a table's value reads it from the digits the table shows: "walking
beams 98 %" beside a column's 0.97, "±0.07 in" beside 0.075 and α = 0.1 printed "0.1000" were
seen on the full-size report.
"""

import re
from pathlib import Path

import nbformat
import pandas as pd
import pytest

from dlfkit.ui import captions as C
from dlfkit.ui import tables as T

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"


def _cell(book: str, needle: str) -> str:
    nb = nbformat.read(NOTEBOOKS / f"{book}.ipynb", as_version=4)
    hits = [c.source for c in nb.cells if c.cell_type == "code" and needle in c.source]
    assert len(hits) == 1, f"{book}: {len(hits)} code cells hold {needle!r}"
    return hits[0]


@pytest.mark.parametrize("fraction, decimals, text", [
    (0.975, 2, "97 %"), (0.985, 2, "98 %"), (0.0, 2, "0 %"), (1.0, 2, "100 %"),
    (0.0425, 3, "4.3 %"), (0.0415, 3, "4.2 %"), (0.52349, 3, "52.3 %"), (float("nan"), 2, "–")])
def test_percent_reads_the_tables_digits(fraction, decimals, text):
    assert T.percent(fraction, decimals) == text
    shown = T.number(fraction, decimals)
    if shown != "–":                      # the table's text, the point moved two places
        assert float(T.percent(fraction, decimals)[:-2]) == pytest.approx(100 * float(shown))


def test_tandem_caption_quotes_the_tables_lift_off_share():
    # 0.975 is 0.97 in the table (the float lies just below the half); the caption said 98 %
    study = pd.DataFrame({"value": ["lumped", "walking_beam", "independent"],
                          "lift_off_fraction": [0.0, 0.975, 0.045], "mean": [1.18, 1.13, 1.12],
                          "sd": 0.1, "min": 1.0, "max": 1.3, "p95": 1.25, "n": 20})
    text = C.tandem_lift_off(study, [8.85], "T5")
    html = T.sweep(study, "tandems").to_html()
    column = re.findall(r"<td[^>]*>(0\.\d\d)</td>", html)
    assert column == ["0.00", "0.97", "0.04"], column
    said = re.findall(r"(\d+) %", text.split(":", 1)[1].split(".", 1)[0])
    assert [float(s) / 100 for s in said] == [float(c) for c in column], (text, column)
    assert "walking beams 97 %" in text


def test_decimals_given_and_an_index_with_its_own_digits():
    assert T.decimals_given([0.1, 0.5, 1.0]) == 1
    assert T.decimals_given([0.25, 1.0]) == 2
    assert T.decimals_given([1.0, 2.0]) == 0
    assert T.decimals_given([1 / 3]) == 4
    frame = pd.DataFrame({"alpha": [0.1, 0.5, 1.0], "daf": [1.0312, 1.3, 1.5]}).set_index("alpha")
    html = T.table(frame, {"index": "α"}, decimals={"index": 1, "*": 4}).to_html()
    assert ">0.1<" in html and ">0.1000<" not in html and ">1.0312<" in html


def test_notebook_03_prints_alpha_as_given():
    src = _cell("03_bridge_dynamics", "fryba = pd.DataFrame(rows)")
    assert '"index": tables.decimals_given(alphas)' in src.replace("'", '"')


def test_notebook_01_legend_and_table_share_the_amplitudes_digits():
    src = _cell("01_truck_models", "hysteresis_figure")
    table = _cell("01_truck_models", "loop_energy")
    # the legend's amplitude and the table's column come from one number of digits
    assert "AMPLITUDE_DECIMALS" in src and '"amplitude [in]": AMPLITUDE_DECIMALS' in table
    assert ":.2f} in" not in src


def test_notebook_06_shares_in_prose_use_the_tables_digits():
    for needle in ("captions.notice(\n    f\"{G(wid['girder'])}", "static_pair_"):
        src = _cell("06_girder_bridges", needle)
        assert ":.1%}" not in src and ":.0%}" not in src, needle
        assert "percent(" in src, needle
