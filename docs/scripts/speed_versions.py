"""One crossing and a fresh install's first call, on public API only, for comparing checkouts.

``dlfkit bench`` measures these for the installed version (its one-crossing line and
``--cold``); this script measures the same on any checkout, old ones included, so versions can
be compared in one session (README "Speed")::

    PYTHONPATH=<checkout> python docs/scripts/speed_versions.py one     # 30 warm calls
    PYTHONPATH=<checkout> python docs/scripts/speed_versions.py cold    # a new process, empty cache

Run it from outside the checkout (from its root, ``import dlfkit`` finds that checkout whatever
``PYTHONPATH`` says). ``one``: a T5 of 350 kN at 24.6 m/s with histories on the paper's bridge
over a rough profile, the same truck each call, min and median of 30 calls after one to warm
up. ``cold``: ``import dlfkit`` and the first crossing (an S2) in a new process whose
compiled-kernel cache (``NUMBA_CACHE_DIR``) is an empty temporary directory.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

_COLD = """
import json, time
t0 = time.perf_counter()
import dlfkit
from dlfkit.vehicles import paper_truck
t1 = time.perf_counter()
dlfkit.simulate(paper_truck("S2", 150e3), dlfkit.Bridge.paper_example(), 24.6)
print(json.dumps({"import_s": t1 - t0, "first_crossing_s": time.perf_counter() - t1}))
"""


def one(repeats=30):
    import numpy as np

    import dlfkit
    from dlfkit.simulation import required_profile_range
    from dlfkit.vehicles import paper_truck

    bridge, speed = dlfkit.Bridge.paper_example(), 24.6
    truck = paper_truck("T5", 350e3)
    lo, hi = required_profile_range(truck.length, bridge.span, speed, 50.0)
    profile = dlfkit.RoadProfile.from_psd(5e-6, 2.0, start=lo - 1, end=hi + 1, method="fft",
                                          seed=1)
    dlfkit.simulate(truck, bridge, speed, profile)
    ms = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = dlfkit.simulate(truck, bridge, speed, profile)
        ms.append((time.perf_counter() - t0) * 1e3)
    return {"min_ms": float(np.min(ms)), "median_ms": float(np.median(ms)), "dlf": float(res.dlf),
            "steps": int(res.t.size)}


def cold():
    with tempfile.TemporaryDirectory(prefix="dlfkit-cold-") as cache:
        out = subprocess.run([sys.executable, "-c", _COLD], capture_output=True, text=True,
                             env={**os.environ, "NUMBA_CACHE_DIR": cache}, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "one"
    if what not in ("one", "cold"):
        sys.exit("usage: speed_versions.py one|cold")
    print(json.dumps(one() if what == "one" else cold()))
