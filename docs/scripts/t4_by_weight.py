"""Diagnostic: S2, T4 and T5 mean DLF and lift-off by gross-weight tercile, for a configuration.

Run (repository root, after `pip install -e .`):
    python docs/scripts/t4_by_weight.py CONFIG [NW NP SEED]      (calibration: C1 30 10 3)
Writes docs/scripts/out/t4_by_weight_<CONFIG>.txt (with header).
"""
import sys
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Output, config, run, usage  # noqa: E402

from dlfkit.units import KIP  # noqa: E402

usage(__doc__)
name = sys.argv[1] if len(sys.argv) > 1 else "C1"
NW, NP, SEED = (int(x) for x in (sys.argv[2:5] if len(sys.argv) > 4 else (30, 10, 3)))
opt = config(name)
with Output(f"t4_by_weight_{name}.txt", options={name: opt},
            note=f"{NW} weights x {NP} profiles, seed {SEED}") as out:
    for t in ("S2", "T4", "T5"):
        fr = run(t, opt, NW, NP, SEED)
        fr["W_kips"] = fr.gross_weight_n / KIP
        fr["tercile"] = pd.qcut(fr.W_kips, 3, labels=["light", "mid", "heavy"])
        g = fr.groupby("tercile", observed=True).agg(W=("W_kips", "mean"), mean=("dlf", "mean"),
                                                     sd=("dlf", "std"), lift=("lift_off", "mean"))
        out.print(f"{name} {t}\n{g.round(3)}")
