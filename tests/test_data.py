"""The paper's tables load through the package, and a built wheel carries them."""

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from dlfkit.data import TABLES, data_dir, load_table

ROOT = Path(__file__).resolve().parents[1]


def test_tables_hold_the_papers_values():
    assert load_table("occurrence")["frequency_percent"].sum() == 100
    t2 = load_table("gross_weight")
    assert t2.loc["T5", "mean_kips"] == 44.41 and t2.loc["S2", "max_kips"] == 30.0
    t3 = load_table("axles")
    assert t3.loc["T4", "distance2_ft"] == 29.7
    assert (t3[["front_percent", "middle_percent", "rear_percent"]].fillna(0).sum(axis=1)
            == 100).all()
    t4 = load_table("roughness")
    assert t4.loc["a", "mean"] == 0.0098 and t4.loc["n", "sd"] == 0.283
    t5 = load_table("dlf")
    assert t5.loc["T4", "mean"] == 1.179
    assert load_table("unsprung").loc["mid", "weight_lb"] == 2500
    with pytest.raises(ValueError, match="table name"):
        load_table("table9")


def test_data_found_independently_of_working_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert (data_dir() / TABLES["dlf"]).is_file()


@pytest.mark.slow
def test_wheel_contains_the_tables(tmp_path):
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet", "-w",
                    str(tmp_path), str(ROOT)], check=True)
    wheel = next(tmp_path.glob("dlfkit-*.whl"))
    names = set(zipfile.ZipFile(wheel).namelist())
    for fname in TABLES.values():
        assert f"dlfkit/data/{fname}" in names
