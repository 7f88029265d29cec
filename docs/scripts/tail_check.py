"""Diagnostic: where the SD comes from. For a configuration, DLF stats of all crossings, of the
crossings without wheel lift-off, and of the weights whose deck a is below its 90th percentile.

Run:  cd /work/main && PYTHONPATH=. /tmp/venv/bin/python docs/scripts/tail_check.py CONFIG [NW NP SEED]
"""
import sys
import numpy as np
sys.path.insert(0, "docs/scripts")
from _common import TRUCKS, config, run, tire_damping_ratio
name = sys.argv[1] if len(sys.argv) > 1 else "C9"
NW, NP, SEED = (int(x) for x in (sys.argv[2:5] if len(sys.argv) > 4 else (150, 10, 2024)))
opt, zt = config(name)
for t in TRUCKS:
    fr = run(t, opt, NW, NP, SEED, modify=tire_damping_ratio(zt) if zt else None)
    d = fr.dlf
    nl = fr[~fr.lift_off].dlf
    low = fr[fr.a_m3 <= fr.a_m3.quantile(0.9)].dlf
    print(f"{name} {t}: all {d.mean():.3f}/{d.std():.3f} (p99 {d.quantile(.99):.2f}, max {d.max():.2f})"
          f" | no lift-off ({len(nl)}) {nl.mean():.3f}/{nl.std():.3f}"
          f" | a<=p90 ({len(low)}) {low.mean():.3f}/{low.std():.3f}", flush=True)
