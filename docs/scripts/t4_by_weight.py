"""Diagnostic: T4 (and T5) mean DLF and lift-off by gross-weight tercile, for a configuration.

Run:  cd /work/main && PYTHONPATH=. /tmp/venv/bin/python docs/scripts/t4_by_weight.py CONFIG [NW NP SEED]
"""
import sys
import numpy as np, pandas as pd
sys.path.insert(0, "docs/scripts")
from _common import config, run, tire_damping_ratio
from dlfkit.units import KIP
name = sys.argv[1] if len(sys.argv) > 1 else "C1"
NW, NP, SEED = (int(x) for x in (sys.argv[2:5] if len(sys.argv) > 4 else (30, 10, 3)))
opt, zt = config(name)
for t in ("S2", "T4", "T5"):
    fr = run(t, opt, NW, NP, SEED, modify=tire_damping_ratio(zt) if zt else None)
    fr["W_kips"] = fr.gross_weight_n / KIP
    fr["tercile"] = pd.qcut(fr.W_kips, 3, labels=["light", "mid", "heavy"])
    g = fr.groupby("tercile", observed=True).agg(W=("W_kips", "mean"), mean=("dlf", "mean"),
                                                 sd=("dlf", "std"), lift=("lift_off", "mean"))
    print(f"{name} {t}\n{g.round(3)}")
