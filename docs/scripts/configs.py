"""Print the absolute value of every assumption of each named set (docs/calibration.md §8).

Run (repository root, after `pip install -e .`):  python docs/scripts/configs.py
Units as in _common.STUDY_TRUCK / STUDY_SPECTRUM: lb/in, in, lb, mph, c/m, m, s.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import CONFIGS, STUDY_SPECTRUM, STUDY_TRUCK, absolute, config, usage  # noqa: E402

usage(__doc__)
names = list(CONFIGS)
for n in names:
    config(n)                          # every set must build with this dlfkit
cols = {n: absolute(n) for n in names}
print("| field | " + " | ".join(names) + " |")
print("|---|" + "---|" * len(names))
for part, keys in ((0, STUDY_TRUCK), (1, STUDY_SPECTRUM)):
    prefix = "TruckAssumptions." if part == 0 else "SpectrumOptions."
    for k in keys:
        vals = [cols[n][part][k] for n in names]
        cells = [f"**{v}**" if v != keys[k] else f"{v}" for v in vals]
        print(f"| `{prefix}{k}` | " + " | ".join(cells) + " |")
