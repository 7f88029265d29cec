"""The paper's tables (Hwang & Nowak 1989, Tables 1-5 and the unsprung axle weights) as DataFrames.

The CSV files live in the repository's top-level ``data/`` folder; a built wheel carries them as
``dlfkit/data``. Values are kept in the paper's units (kips, ft, lb, percent) exactly as printed;
convert with :mod:`dlfkit.units` where they are used.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path


__all__ = ["data_dir", "load_table", "TABLES"]

#: Table name -> file name in ``data/``.
TABLES = {
    "occurrence": "table1_occurrence.csv",      # Table 1
    "gross_weight": "table2_gross_weight.csv",  # Table 2
    "axles": "table3_axles.csv",                # Table 3
    "roughness": "table4_roughness.csv",        # Table 4
    "dlf": "table5_dlf.csv",                    # Table 5
    "unsprung": "unsprung_weights.csv",         # text, p. 87
}


def data_dir() -> Path:
    """Folder holding the paper's CSV tables.

    Returns
    -------
    pathlib.Path
        ``dlfkit/data`` inside an installed wheel, else the source checkout's ``data/``.
    """
    here = Path(__file__).resolve().parent
    for candidate in (here / "data", here.parent / "data"):
        if (candidate / TABLES["gross_weight"]).is_file():
            return candidate
    raise FileNotFoundError(
        f"dlfkit's data tables were not found beside {here}; reinstall dlfkit")


@lru_cache(maxsize=None)
def _read(name: str) -> "pd.DataFrame":
    import pandas as pd       # only when a table is read: a first crossing needs none (issue 27)
    return pd.read_csv(data_dir() / TABLES[name], comment="#")


def load_table(name: str) -> pd.DataFrame:
    """Load one of the paper's tables.

    Parameters
    ----------
    name : str
        One of ``TABLES``: ``"occurrence"`` (Table 1), ``"gross_weight"`` (Table 2),
        ``"axles"`` (Table 3), ``"roughness"`` (Table 4), ``"dlf"`` (Table 5), ``"unsprung"``.

    Returns
    -------
    pandas.DataFrame
        A fresh copy, in the paper's units, indexed by truck type (or parameter/position).
    """
    if name not in TABLES:
        raise ValueError(f"table name must be one of {sorted(TABLES)}, got {name!r}")
    df = _read(name).copy()
    return df.set_index(df.columns[0])
