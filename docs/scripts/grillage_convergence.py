"""Mesh convergence of the grillage (issue #17): frequencies and static girder shares.

Run (repository root, after `pip install -e .`):  python docs/scripts/grillage_convergence.py
Writes docs/scripts/out/grillage_convergence.txt. The paper's bridge as girders
(``Grillage.paper_example()``, 20 modes) at 8 to 192 elements per span; each mesh against the
finest: the largest relative error of the 20 frequencies, and the largest error of the static
share of the midspan moment of each girder for one axle (two wheels 6 ft apart) at midspan
with its centre at y = 0, 1.8 m and 3.66 m (one lane off the axis).
"""
import sys
from pathlib import Path

import numpy as np

from dlfkit.bridges import Grillage
from dlfkit.responses import Moment
from dlfkit.units import FT

if any(a in ("-h", "--help") for a in sys.argv[1:]):
    print(__doc__.strip())
    raise SystemExit(0)

MESHES = (8, 12, 16, 24, 32, 48, 96, 192)
half = 3.0 * FT


def shares(g):
    x = 0.5 * g.length
    out = []
    for y in (0.0, 1.8, 12.0 * FT):
        v = np.array([g.influence(Moment(x, girder=i), [x, x], [y - half, y + half]).sum()
                      for i in range(g.n_girders)])
        out.append(v / v.sum())
    return np.concatenate(out)


runs = {n: Grillage.paper_example(n_elements=n) for n in MESHES}
f_ref, s_ref = runs[MESHES[-1]].natural_frequencies, shares(runs[MESHES[-1]])
lines = [f"{'elements/span':>13} {'DOFs':>6} {'max |df/f|':>11} {'|df1/f1|':>10} "
         f"{'max |d share|':>13}"]
for n, g in runs.items():
    f, s = g.natural_frequencies, shares(g)
    lines.append(f"{n:>13} {g.n_dofs:>6} {np.max(np.abs(f / f_ref - 1)):>11.2e} "
                 f"{abs(f[0] / f_ref[0] - 1):>10.2e} {np.max(np.abs(s - s_ref)):>13.2e}")
lines.append("")
lines.append("frequencies at 192 elements [Hz]: " + ", ".join(f"{v:.4f}" for v in f_ref))
text = "\n".join(lines)
print(text)
out = Path(__file__).parent / "out" / "grillage_convergence.txt"
out.write_text(text + "\n")
