"""Where Table 5's time goes, per stage, and the compiled loop's FLOP rate against the cores' peak
(docs/speed.md). Public API plus the engine's counters (``dlfkit.simulation.ENGINE_STATS``)::

    python docs/scripts/speed_roofline.py            # 3 warm runs of 4 trucks x 50 x 20
    PYTHONPATH=<checkout> python docs/scripts/speed_roofline.py t5   # the T5 loop, to compare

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
    else:
        main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
