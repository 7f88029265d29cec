"""Table 5 of named configurations (docs/scripts/_common.py CONFIGS), with SE, lift-off, IRI of the
sampled decks and the trucks' natural frequencies at their mean weight.

Run (repository root, after `pip install -e .`):
    python docs/scripts/candidates.py NW NP SEED NAME [NAME ...]     e.g. 30 10 3 C7 C8 C9
Writes docs/scripts/out/candidates_<NAMES>_<NW>x<NP>_s<SEED>.csv and .txt (with headers).
"""
import sys
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import (TRUCKS, PAPER, CONFIGS, Output, config, run, save_csv, stats, deck_iri,  # noqa: E402
                     frequencies, fmt_freq, usage, Timer)

usage(__doc__)
if len(sys.argv) < 5:
    raise SystemExit(__doc__)

NW, NP, SEED = (int(x) for x in sys.argv[1:4])
names = sys.argv[4:]
stem = f"candidates_{'-'.join(names)}_{NW}x{NP}_s{SEED}"
opts = {name: config(name) for name in names}
out = Output(stem + ".txt", options=opts)
rows = []
for name in names:
    opt = opts[name]
    iri = None
    with Timer() as T:
        for t in TRUCKS:
            try:
                fr = run(t, opt, NW, NP, SEED)
            except ValueError as e:
                out.print(name, t, "ERROR", e); continue
            if iri is None:
                iri = deck_iri(fr, opt)
            env, lock = frequencies(t, opt.assumptions)
            rows.append({"config": name, "truck": t, **stats(fr), **iri,
                         "f_envelope": fmt_freq(env), "f_lockup": fmt_freq(lock)})
    g = pd.DataFrame([r for r in rows if r["config"] == name])
    out.print(f"\n{name}: {NW}x{NP} seed {SEED} ({T.dt:.0f} s); IRI median {iri['iri_median']:.2f} "
          f"(p10 {iri['iri_p10']:.2f}, p90 {iri['iri_p90']:.2f}) m/km")
    for _, r in g.iterrows():
        pm, ps = PAPER[r.truck]
        ok = abs(r["mean"] - pm) <= 0.03 and abs(r.sd - ps) <= 0.03
        out.print(f"  {r.truck}: mean {r['mean']:.3f}±{r.se_mean:.3f} (paper {pm}, {r['mean']-pm:+.3f})"
              f"  sd {r.sd:.3f}±{r.se_sd:.3f} (paper {ps}, {r.sd-ps:+.3f})  lift {r.lift:.0%}"
              f"  {'OK' if ok else '--'}  f_env {r.f_envelope} Hz, f_lock {r.f_lockup} Hz")
out.close()
save_csv(pd.DataFrame(rows), stem + ".csv", options=opts)
