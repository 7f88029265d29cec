"""Peak memory of a streamed Monte Carlo run (issue #10), without running the crossings.

``python docs/scripts/stream_memory.py stub N_WEIGHTS N_PROFILES``: the full dlf_spectrum path
(draws per batch, result columns, progress) with the per-batch engine call replaced by a stub
that returns constants, so only the draws and bookkeeping are measured.
``python docs/scripts/stream_memory.py real N_WEIGHTS N_PROFILES``: the real engine.
Prints the peak RSS (ru_maxrss) and the size of the returned frame.
"""
import resource
import sys
import time

import numpy as np

import dlfkit
from dlfkit import montecarlo as mc


def _stub(task):
    k = len(task["part"])
    return {"max_dynamic": np.full(k, 1.1), "max_static": np.ones(k),
            "lift_off": np.zeros(k, bool), "timing": {"trucks": 0.0, "profiles": 0.0,
                                                      "crossings": 0.0}}


def main(mode, nw, npf):
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    if mode == "stub":
        mc.spectrum._run_batch = _stub   # the module whose _execute calls it
    t0 = time.perf_counter()
    r = dlfkit.dlf_spectrum("T5", nw, npf, seed=1, progress=False, roughness_per="profile")
    wall = time.perf_counter() - t0
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    frame_mb = r.frame.memory_usage(deep=True).sum() / 2**20
    print(f"{mode}: {nw * npf:,} crossings in {wall:.1f} s; peak RSS {rss:.0f} MB (after "
          f"imports {rss0:.0f} MB); returned frame {frame_mb:.0f} MB "
          f"({frame_mb * 2**20 / (nw * npf):.0f} B/crossing)")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]))
