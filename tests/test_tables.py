"""dlfkit.ui.tables: the pages' tables read like a document (issue #20)."""

import numpy as np
import pandas as pd

from dlfkit.ui import tables as T


def test_table_has_words_fixed_decimals_no_index_and_no_residue():
    df = pd.DataFrame({"mean": [1.23456, np.nan], "sd": [-4.48e-08, 0.1], "n": [20, 40],
                       "lift_off_fraction": [0.0, 0.975], "dlf": [np.ones(3), np.ones(3)]},
                      index=pd.Index(["S2", "T5"], name="truck"))
    html = T.table(df, headers={"mean": "mean DLF"}, caption="what to notice").to_html()
    for text in ("mean DLF", "lift-off fraction", "crossings", "SD", ">truck<", ">1.235<",
                 ">0.000<", ">–<", ">0.975<", "what to notice", 'class="dlf-table"'):
        assert text in html, text
    assert "e-08" not in html and "NaN" not in html and "lift_off" not in html
    assert "row_heading" not in html                   # no index column of pandas' own
    counts = T.table(pd.DataFrame({"count": [20.0, 40.0]})).to_html()
    assert ">20<" in counts and "20.000" not in counts
    plain = T.table(df.reset_index(drop=True)).to_html()
    assert ">truck<" not in plain and ">0<" not in plain.split("<tbody>")[1][:200]


def test_numbers_and_quantities():
    assert T.number(-4.48e-08) == "0.000" and T.number(float("nan")) == "–"
    assert T.number(-1.5, 2) == "−1.50" and T.number(True) == "yes"
    assert T.number(np.int64(12345)) == "12,345" and T.number(np.float64(2.0), 1) == "2.0"
    html = T.quantities({"f1": 3.93521, "lift-off": False}, decimals={"f1": 2},
                        units={"f1": "Hz"}).to_html()
    assert ">3.94<" in html and ">no<" in html and ">Hz<" in html


def test_repr_artefacts_finds_reprs_only():
    assert T.repr_artefacts("DLF 1.216 at 55.0 mph; EI 33,798,000 kip·ft²") == []
    text = "a    1.2\nName: DLF, dtype: float64 {'friction_ratio': 0.14450090331956744} 6.76e-04"
    kinds = {h.split(":")[0] for h in T.repr_artefacts(text)}
    assert {"pandas Series repr", "dict repr", "16-digit float", "e-notation"} <= kinds
    assert T.repr_artefacts("<bound method X.y of <X object at 0x7f00>>")
