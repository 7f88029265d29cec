"""Diagnostic: where the SD comes from. For a configuration, DLF stats of all crossings, of the
crossings without wheel lift-off, and of the weights whose deck a is below its 90th percentile.

Run (repository root, after `pip install -e .`):
    python docs/scripts/tail_check.py CONFIG [NW NP SEED]      (calibration: C9 150 10 2024)
Writes docs/scripts/out/tail_check_<CONFIG>.txt (with header).
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import TRUCKS, Output, config, run, usage  # noqa: E402

usage(__doc__)
name = sys.argv[1] if len(sys.argv) > 1 else "C9"
NW, NP, SEED = (int(x) for x in (sys.argv[2:5] if len(sys.argv) > 4 else (150, 10, 2024)))
opt = config(name)
with Output(f"tail_check_{name}.txt", options={name: opt},
            note=f"{NW} weights x {NP} profiles, seed {SEED}") as out:
    for t in TRUCKS:
        fr = run(t, opt, NW, NP, SEED)
        d = fr.dlf
        nl = fr[~fr.lift_off].dlf
        low = fr[fr.a_m3 <= fr.a_m3.quantile(0.9)].dlf
        out.print(f"{name} {t}: all {d.mean():.3f}/{d.std():.3f} (p99 {d.quantile(.99):.2f}, "
                  f"max {d.max():.2f}) | no lift-off ({len(nl)}) {nl.mean():.3f}/{nl.std():.3f}"
                  f" | a<=p90 ({len(low)}) {low.mean():.3f}/{low.std():.3f}")
