"""Where Table 5's time goes, per stage, and the compiled loop's FLOP rate against the cores' peak
(docs/speed.md). Public API plus the engine's counters (``dlfkit.simulation.ENGINE_STATS``)::

    python docs/scripts/speed_roofline.py            # 3 warm runs of 4 trucks x 50 x 20
    PYTHONPATH=<checkout> python docs/scripts/speed_roofline.py t5   # the T5 loop, to compare
    PYTHONPATH=<checkout> python docs/scripts/speed_roofline.py first  # what the first call compiles

    python docs/scripts/speed_roofline.py 3d [MiB]   # 3-D / planar T5 on the grillage

``3d``: the T5 crossing of ``dlfkit bench``'s girder-bridge line, planar in lane 0 and in 3-D on
two coherent tracks, in CPU time and loop time per call (best of 10); ``MiB`` sets the size
limit of a remembered set of wheel-path tables for the run (``wheel_paths._STEP_TABLES_MAX_BYTES``,
64 MiB; it was 16 MiB, which the 3-D T5's tables exceed).

``first``: a new process with an empty numba cache runs ``import dlfkit`` and one S2 crossing
(``dlfkit bench --cold``'s first call) and reports its CPU time: the import, the engine's import,
and each compiled function's compile time (numba's dispatchers, nested ones indented).

``t5``: the compiled loop's time of ``dlf_spectrum("T5", 25, 20)``, best of 3, for comparing
checkouts back to back (run from outside the checkout, as ``docs/scripts/speed_versions.py``).

The CPU time (``time.process_time``, all threads, best run) is printed beside the wall time:
on a machine others share it moves less with their load than the wall time does.

Each run is the paper's Table 5 Monte Carlo (``dlf_spectrum`` of S2, S3, T4 and T5, 50 weights x
20 profiles, seed 1) after a warm-up; the best run is reported. Stages: ``trucks`` (building the
vehicles), ``profiles`` (road synthesis), ``crossings`` (the engine calls), split into the
compiled time loop (``ENGINE_STATS["seconds"]``) and the rest of the calls (the bridge tables,
the static curves, the initial state, the lane arrays); anything else in the wall time is the
sampling and the result frames. The loop's floating-point operations are counted from its body
(:func:`dlfkit._kernel.flops_per_step`); the peak assumes two 256-bit FMA pipes a core (AVX2 +
FMA: 16 double-precision operations a cycle) at the clock /proc/cpuinfo reports.
"""
import os
import sys
import time


def peak_gflops():
    """Cores, clock [GHz] and the assumed double-precision peak of all cores [GFLOP/s]."""
    mhz, flags = None, ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("cpu MHz") and mhz is None:
                    mhz = float(line.split(":")[1])
                if line.startswith("flags") and not flags:
                    flags = line
    except OSError:
        pass
    per_cycle = 16 if (" avx2" in flags and " fma" in flags) else 8
    cores = os.cpu_count() or 1
    ghz = (mhz or 0.0) / 1e3
    return cores, ghz, cores * ghz * per_cycle


def table5_run(seed=1):
    import pandas as pd

    import dlfkit
    from dlfkit.simulation import ENGINE_STATS
    ENGINE_STATS.update(seconds=0.0, crossing_steps=0, flops=0.0)
    t0, c0 = time.perf_counter(), time.process_time()
    spectra = [dlfkit.dlf_spectrum(t, 50, 20, seed=seed, progress=False)
               for t in ("S2", "S3", "T4", "T5")]
    wall = time.perf_counter() - t0
    cpu = time.process_time() - c0               # every thread of the process
    phases = pd.DataFrame([s.timing for s in spectra]).sum()
    return wall, phases, dict(ENGINE_STATS), spectra, cpu


def main(repeats=3):
    import numba

    import dlfkit
    from dlfkit.montecarlo import table5
    dlfkit.dlf_spectrum("S2", 2, 5, progress=False)          # compile / load the loops
    best, best_cpu = None, float("inf")
    for _ in range(repeats):
        run = table5_run()
        best_cpu = min(best_cpu, run[4])
        if best is None or run[0] < best[0]:
            best = run
    wall, phases, stats, spectra, _ = best
    loop = stats["seconds"]
    cores, ghz, peak = peak_gflops()
    rate = stats["flops"] / loop / 1e9
    print(f"Table 5 (4 trucks x 50 x 20 = 4,000 crossings), best of {repeats} warm runs: "
          f"wall {wall:.2f} s on {cores} cores ({numba.get_num_threads()} engine threads); "
          f"CPU time (best of {repeats}) {best_cpu:.2f} s, {best_cpu / cores:.2f} s a core; "
          f"load average {os.getloadavg()[0]:.1f}")
    rows = [("trucks (vehicle models)", phases.get("trucks", 0.0)),
            ("profiles (road synthesis)", phases.get("profiles", 0.0)),
            ("engine calls outside the loop (tables, static curves, set-up)",
             phases.get("crossings", 0.0) - loop),
            ("compiled time loop", loop),
            ("the rest (sampling, frames)", wall - phases.sum())]
    for label, s in rows:
        print(f"  {label:<66s} {s:6.2f} s  {s / wall:5.1%}")
    print(f"  loop: {stats['crossing_steps'] / loop / 1e6:.2f} M crossing-steps/s, "
          f"{stats['flops'] / stats['crossing_steps']:.0f} FLOP a crossing-step, "
          f"{rate:.2f} GFLOP/s achieved")
    print(f"  peak: {cores} cores x {ghz:.2f} GHz x 16 FLOP/cycle (AVX2 + 2 FMA pipes, "
          f"assumed) = {peak:.0f} GFLOP/s: the loop runs at {rate / peak:.1%} of it")
    print(table5(dict(zip(("S2", "S3", "T4", "T5"), spectra))).round(3).to_string(index=False))
    print(f"frames SHA-1 {frames_hash(spectra)} (the same bits across checkouts: the same hash)")


def frames_hash(spectra) -> str:
    """SHA-1 of every numeric column of the spectra's frames, in order: two checkouts give
    the same results to the bit when they give the same hash."""
    import hashlib

    import numpy as np
    h = hashlib.sha1()
    for sp in spectra:
        h.update(np.ascontiguousarray(sp.frame.select_dtypes("number").to_numpy()).tobytes())
    return h.hexdigest()


_FIRST_CALL = """
import time
c0 = time.process_time()
import dlfkit
c1 = time.process_time()
import numba.core.compiler as C
import dlfkit.simulation
c2 = time.process_time()
orig, depth = C.compile_extra, [0]
def timed(typingctx, targetctx, func, args, return_type, flags, locals, **kw):
    depth[0] += 1
    t = time.process_time()
    try:
        return orig(typingctx, targetctx, func, args, return_type, flags, locals, **kw)
    finally:
        depth[0] -= 1
        if time.process_time() - t > 0.05:
            name = getattr(func, "__qualname__", str(func)).split(".<locals>")[0]
            print(f"  {'  ' * depth[0]}compile {name}: {time.process_time() - t:.2f} s")
C.compile_extra = timed
from dlfkit.vehicles import paper_truck
dlfkit.simulate(paper_truck("S2", 150e3), dlfkit.Bridge.paper_example(), 24.6)
c3 = time.process_time()
print(f"import dlfkit {c1 - c0:.2f} s, the engine's import {c2 - c1:.2f} s, the first "
      f"crossing {c3 - c2:.2f} s: {c3 - c0:.2f} s of CPU time in all (target 4 s)")
"""


def three_d(limit_mib=None, repeats=10):
    """The 3-D T5 against the planar one on the paper's grillage, CPU time per call."""
    from dlfkit import RoadProfile, simulate
    from dlfkit.bridges import Grillage
    from dlfkit.responses import Moment
    from dlfkit.simulation import ENGINE_STATS, required_profile_range, wheel_paths
    from dlfkit.tracks import ParallelTracks
    from dlfkit.vehicles.paper_trucks import paper_truck
    if limit_mib is not None:
        wheel_paths._STEP_TABLES_MAX_BYTES = int(limit_mib) * 1024**2
    deck, speed = Grillage.paper_example(), 24.6
    resp = deck.girder_responses(Moment(0.5 * deck.length))
    y = deck.lane_centre(0)
    truck, truck3d = paper_truck("T5", 350e3), paper_truck("T5", 350e3, model="3d")
    lo, hi = required_profile_range(truck.length, deck.length, speed, 50.0)
    road = RoadProfile.from_psd(5e-6, 2.0, start=lo - 1, end=hi + 1, method="fft", seed=1)
    tracks = ParallelTracks.from_psd(5e-6, 2.0, track_spacing=truck3d.track_width,
                                     start=lo - 1, end=hi + 1, method="fft", seed=1).as_lanes()
    cases = {"planar": lambda: simulate(truck, deck, speed, road, responses=resp,
                                        lateral_position=y),
             "3-D": lambda: simulate(truck3d, deck, speed, tracks, responses=resp,
                                     lateral_position=y)}
    best = {}
    for f in cases.values():
        f()
    for _ in range(repeats):
        for k, f in cases.items():               # interleaved: the load hits both
            s0, c0 = ENGINE_STATS["seconds"], time.process_time()
            f()
            cpu, loop = time.process_time() - c0, ENGINE_STATS["seconds"] - s0
            b = best.get(k, (float("inf"), float("inf")))
            best[k] = (min(b[0], cpu), min(b[1], loop))
    for k, (cpu, loop) in best.items():
        print(f"{k}: CPU time {cpu * 1e3:.2f} ms a call, compiled loop {loop * 1e3:.2f} ms "
              f"(best of {repeats})")
    print(f"3-D / planar: {best['3-D'][0] / best['planar'][0]:.2f}x in CPU time (target 1.5x); "
          f"table limit {wheel_paths._STEP_TABLES_MAX_BYTES / 1024**2:g} MiB; load average "
          f"{os.getloadavg()[0]:.1f}")


def first_call():
    """The first call of a fresh process with an empty numba cache, in CPU time, by part."""
    import subprocess
    import tempfile
    with tempfile.TemporaryDirectory(prefix="dlfkit-first-") as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        subprocess.run([sys.executable, "-c", _FIRST_CALL], env=env, check=True)
    print(f"(load average {os.getloadavg()[0]:.1f})")


def t5_loop(repeats=3):
    """The compiled loop's best time over ``repeats`` runs of a T5 spectrum of 500 crossings,
    and the best CPU time of the whole spectrum (every thread)."""
    import dlfkit
    from dlfkit.simulation import ENGINE_STATS
    dlfkit.dlf_spectrum("T5", 2, 5, progress=False)
    best, best_cpu = float("inf"), float("inf")
    for _ in range(repeats):
        ENGINE_STATS.update(seconds=0.0, crossing_steps=0, flops=0.0)
        c0 = time.process_time()
        dlfkit.dlf_spectrum("T5", 25, 20, seed=1, progress=False)
        best_cpu = min(best_cpu, time.process_time() - c0)
        best = min(best, ENGINE_STATS["seconds"])
    print(f"{dlfkit.__file__}: T5 loop {best:.3f} s, spectrum CPU time {best_cpu:.3f} s "
          f"(best of {repeats})")


if __name__ == "__main__":
    if sys.argv[1:] == ["t5"]:
        t5_loop()
    elif sys.argv[1:] == ["first"]:
        first_call()
    elif sys.argv[1:2] == ["3d"]:
        three_d(*sys.argv[2:3])
    else:
        main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
