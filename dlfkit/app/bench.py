"""``dlfkit bench``: time the full Table 5 Monte Carlo and compare with the solve_ivp reference.

Measured in one run: the time of one crossing with histories (a T5 on a rough deck: the same
truck again, a new truck object per call as a weight slider makes, and a new truck and speed per
call, nothing reused), optionally the first calls of a fresh install (``cold=True``: a new
process with an empty compiled-kernel cache), the wall time of 4 trucks x ``n_weights`` x
``n_profiles`` crossings, crossings per second, peak resident memory, where the time goes (sampling, profile synthesis, the compiled
crossing loop), the estimated GFLOP/s of the compiled loop (operations counted from its body,
:func:`dlfkit._kernel.flops_per_step`), and - on a few of the same samples - the time per
crossing of the independent ``solve_ivp`` reference of the test suite (``tests/reference.py``,
found in a source checkout) with the DLF difference between the two: the ratio is given against
the tight reference (DOP853, rtol 1e-10) and at equal accuracy (the loosest rtol of 1e-4 ...
1e-8 whose DLF error against the tight run is no larger than the engine's).
"""

from __future__ import annotations

import importlib.util
import resource
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["run_bench", "load_reference", "single_crossing_times", "grillage_times",
           "cold_start_times", "wander_times", "TARGETS", "print_targets"]

#: The speed targets (issue 27) each figure is printed beside: lateral wander per crossing
#: against a fixed position [x], Table 5 warm [s], the 3-D T5 against the planar one on the
#: grillage [x, min over repeats], the first call of a fresh process with an empty kernel
#: cache, import included [s], and the import [s].
TARGETS = {"wander_ratio": 1.5, "table5_s": 1.0, "grillage_3d_ratio": 1.5,
           "first_call_s": 4.0, "import_s": 0.5}


def load_reference():
    """The test suite's independent reference module, or None outside a source checkout."""
    path = Path(__file__).resolve().parents[2] / "tests" / "reference.py"
    if not path.is_file():
        return None
    spec = importlib.util.spec_from_file_location("dlfkit_tests_reference", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod          # dataclasses look their module up while it loads
    spec.loader.exec_module(mod)
    return mod


def _cores() -> int:
    """CPUs this process may run on [-]."""
    import os
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (
        os.cpu_count() or 1)


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _reference_comparison(spectrum, n_samples: int, bridge, out: list):
    """Re-run the first ``n_samples`` crossings of a spectrum with the engine and the reference."""
    from .. import simulate
    from ..montecarlo import _sample_profiles
    from ..vehicles.paper_trucks import paper_truck

    ref = load_reference()
    if ref is None or n_samples <= 0:
        return None
    fr = spectrum.frame.iloc[:n_samples]
    opt = spectrum.options
    trucks = [paper_truck(spectrum.params["truck"], w, opt.assumptions)
              for w in fr["gross_weight_n"]]
    prof = _sample_profiles(fr, opt, bridge, trucks[0].length)
    t0 = time.perf_counter()
    eng = simulate(trucks, bridge, opt.speed, prof, approach_length=opt.approach_length,
                   dt=opt.dt, lift_off=opt.lift_off, history=False)
    t_eng = (time.perf_counter() - t0) / n_samples
    def run(rtol):
        t0 = time.perf_counter()
        dlf = [ref.reference_crossing(trucks[i], bridge, opt.speed, prof.x, prof.as_batch()[i],
                                      approach_length=opt.approach_length,
                                      lift_off=opt.lift_off, rtol=rtol).dlf
               for i in range(n_samples)]
        return np.array(dlf), (time.perf_counter() - t0) / n_samples

    dlf_ref, t_ref = run(1e-10)
    err_eng = np.abs(eng.dlf_all[:n_samples] / dlf_ref - 1).max()
    t_equal, rtol_equal = t_ref, 1e-10
    for rtol in _EQUAL_ACCURACY_RTOLS:          # loosest first: the first good enough is it
        dlf, t = run(rtol)
        if np.abs(dlf / dlf_ref - 1).max() <= err_eng:
            t_equal, rtol_equal = t, rtol
            break
    for i in range(n_samples):
        out.append({"truck": spectrum.params["truck"], "sample": i, "dlf_engine": eng.dlf_all[i],
                    "dlf_reference": dlf_ref[i]})
    return t_eng, t_ref, t_equal, rtol_equal


#: Tolerances tried for the reference at the engine's accuracy, loosest first.
_EQUAL_ACCURACY_RTOLS = (1e-4, 1e-6, 1e-8)


#: The paper's trucks, the benchmark's default.
PAPER_TRUCKS = ("S2", "S3", "T4", "T5")


def _check_trucks(trucks) -> tuple:
    trucks = (trucks,) if isinstance(trucks, str) else tuple(trucks)
    bad = [t for t in trucks if t not in PAPER_TRUCKS]
    if not trucks or bad or len(set(trucks)) != len(trucks):
        raise ValueError(f"trucks must be distinct names among {', '.join(PAPER_TRUCKS)}, "
                         f"got {list(trucks)}")
    return trucks


def _count(trucks) -> str:
    return f"{len(trucks)} truck" + ("s" if len(trucks) != 1 else "")


def _stats(ms) -> str:
    ms = np.asarray(ms)
    return f"min {ms.min():.2f} / median {np.median(ms):.2f} ms"


def single_crossing_times(repeats: int = 30) -> dict:
    """Wall time of one T5 crossing with histories [ms], three ways, ``repeats`` calls each.

    A T5 of 350 kN at 24.6 m/s over the paper's bridge and a rough profile
    (``RoadProfile.from_psd(5e-6, 2.0, ..., method="fft", seed=1)``), after one call to warm
    up: ``same`` calls with the same truck, ``new_truck`` builds ``paper_truck("T5", 350e3 +
    i)`` for call ``i`` (a weight slider), ``nothing_reused`` also moves the speed by ``1e-6 i``
    (no remembered tables). ``loop`` is the compiled loop's share of ``same``.

    Parameters
    ----------
    repeats : int
        Calls per case [-].

    Returns
    -------
    dict
        Arrays of milliseconds per call, by case.
    """
    from .. import Bridge, RoadProfile, simulate
    from ..simulation import ENGINE_STATS, required_profile_range
    from ..vehicles.paper_trucks import paper_truck

    bridge, speed = Bridge.paper_example(), 24.6
    truck = paper_truck("T5", 350e3)
    lo, hi = required_profile_range(truck.length, bridge.span, speed, 50.0)
    profile = RoadProfile.from_psd(5e-6, 2.0, start=lo - 1, end=hi + 1, method="fft", seed=1)
    simulate(truck, bridge, speed, profile)
    out = {"same": [], "loop": [], "new_truck": [], "nothing_reused": []}
    for i in range(repeats):
        for case in ("same", "new_truck", "nothing_reused"):
            t = truck if case == "same" else paper_truck("T5", 350e3 + i + 1)
            v = speed * (1 + 1e-6 * (i + 1)) if case == "nothing_reused" else speed
            loop0 = ENGINE_STATS["seconds"]
            t0 = time.perf_counter()
            simulate(t, bridge, v, profile)
            out[case].append((time.perf_counter() - t0) * 1e3)
            if case == "same":
                out["loop"].append((ENGINE_STATS["seconds"] - loop0) * 1e3)
    return {k: np.array(v) for k, v in out.items()}


def grillage_times(repeats: int = 30, n_weights: int = 50, n_profiles: int = 20,
                   seed: int = 1, trucks=PAPER_TRUCKS) -> dict:
    """The girder bridge's speed: one T5 crossing on ``Grillage.paper_example()`` (5 girders,
    20 modes) against the beam, and the four trucks' Monte Carlo on it.

    The crossing is :func:`single_crossing_times`' (T5, 350 kN, 24.6 m/s, the same rough road,
    the same truck each call, with histories), on the grillage in lane 0 with every girder's
    mid-span moment, and on the paper's beam (5 modes, its midspan deflection). The Monte Carlo
    runs S2, S3, T4 and T5 at ``n_weights`` x ``n_profiles`` each, centred in lane 0, every
    girder's mid-span moment.

    Parameters
    ----------
    repeats : int
        Calls per crossing case [-].
    n_weights, n_profiles : int
        Monte Carlo size per truck [-].
    seed : int
        Root seed [-].
    trucks : sequence of str
        The Monte Carlo's trucks (default S2, S3, T4, T5).

    Returns
    -------
    dict
        ``grillage_ms``, ``grillage_3d_ms`` (the T5 in 3-D on two coherent wheel tracks),
        ``beam_ms`` (per call), ``monte_carlo_s`` and ``crossings``.
    """
    from .. import Bridge, RoadProfile, dlf_spectrum, simulate
    from ..bridges import Grillage
    from ..montecarlo import LateralPosition
    from ..responses import Moment
    from ..simulation import required_profile_range
    from ..vehicles.paper_trucks import paper_truck

    grillage, beam, speed = Grillage.paper_example(), Bridge.paper_example(), 24.6
    resp = grillage.girder_responses(Moment(0.5 * grillage.length))
    y = grillage.lane_centre(0)
    truck = paper_truck("T5", 350e3)
    lo, hi = required_profile_range(truck.length, beam.span, speed, 50.0)
    profile = RoadProfile.from_psd(5e-6, 2.0, start=lo - 1, end=hi + 1, method="fft", seed=1)
    truck3d = paper_truck("T5", 350e3, model="3d")
    from ..tracks import ParallelTracks
    tracks = ParallelTracks.from_psd(5e-6, 2.0, track_spacing=truck3d.track_width,
                                     start=lo - 1, end=hi + 1, method="fft", seed=1).as_lanes()
    cases = {"grillage": lambda: simulate(truck, grillage, speed, profile, responses=resp,
                                          lateral_position=y),
             "grillage_3d": lambda: simulate(truck3d, grillage, speed, tracks, responses=resp,
                                             lateral_position=y),
             "beam": lambda: simulate(truck, beam, speed, profile)}
    out = {k: [] for k in cases}
    for f in cases.values():
        f()
    for _ in range(repeats):
        for k, f in cases.items():          # interleaved: the machine's drift hits both
            t0 = time.perf_counter()
            f()
            out[k].append((time.perf_counter() - t0) * 1e3)
    dlf_spectrum("S2", 1, 2, bridge=grillage, responses=resp, seed=seed, progress=False,
                 lateral=LateralPosition.in_lane(0))
    t0 = time.perf_counter()
    for name in trucks:
        dlf_spectrum(name, n_weights, n_profiles, bridge=grillage, responses=resp, seed=seed,
                     progress=False, lateral=LateralPosition.in_lane(0))
    mc = time.perf_counter() - t0
    return {"grillage_ms": np.array(out["grillage"]), "beam_ms": np.array(out["beam"]),
            "grillage_3d_ms": np.array(out["grillage_3d"]),
            "monte_carlo_s": mc, "crossings": len(trucks) * n_weights * n_profiles}


def wander_times(n_weights: int = 10, n_profiles: int = 20, seed: int = 1,
                 repeats: int = 3) -> dict:
    """Lateral wander against a fixed position on ``Grillage.paper_example()``: the T5 Monte
    Carlo (``n_weights`` x ``n_profiles`` crossings, every girder's mid-span moment) centred in
    lane 0 and wandering about it (``LateralPosition.wander(0)``, sd 0.25 m), each the best of
    ``repeats`` runs after one to warm up.

    Parameters
    ----------
    n_weights, n_profiles : int
        Monte Carlo size [-].
    seed : int
        Root seed [-].
    repeats : int
        Runs of each case [-] (the min counts).

    Returns
    -------
    dict
        ``fixed_ms`` and ``wander_ms`` (wall time per crossing, best run), ``ratio``, the same
        in CPU time of the process (``fixed_cpu_ms``, ``wander_cpu_ms``, ``cpu_ratio``: the
        work, less sensitive to other loads on a shared machine) and ``crossings``.
    """
    from .. import dlf_spectrum
    from ..bridges import Grillage
    from ..montecarlo import LateralPosition
    from ..responses import Moment

    deck = Grillage.paper_example()
    resp = deck.girder_responses(Moment(0.5 * deck.length))
    cases = {"fixed": LateralPosition.in_lane(0), "wander": LateralPosition.wander(0)}
    best, cpu = {}, {}
    n = n_weights * n_profiles
    for k, lat in cases.items():
        dlf_spectrum("T5", 1, 5, bridge=deck, responses=resp, seed=seed, progress=False,
                     lateral=lat)
    for _ in range(repeats):
        for k, lat in cases.items():          # interleaved: the machine's drift hits both
            t0, c0 = time.perf_counter(), time.process_time()
            dlf_spectrum("T5", n_weights, n_profiles, bridge=deck, responses=resp, seed=seed,
                         progress=False, lateral=lat)
            best[k] = min(best.get(k, np.inf), (time.perf_counter() - t0) / n * 1e3)
            cpu[k] = min(cpu.get(k, np.inf), (time.process_time() - c0) / n * 1e3)
    return {"fixed_ms": best["fixed"], "wander_ms": best["wander"],
            "ratio": best["wander"] / best["fixed"], "fixed_cpu_ms": cpu["fixed"],
            "wander_cpu_ms": cpu["wander"], "cpu_ratio": cpu["wander"] / cpu["fixed"],
            "crossings": n}


def _target(value, key, unit) -> str:
    goal = TARGETS[key]
    return f"{value:.2f}{unit} (target <= {goal:g}{unit}: {'met' if value <= goal else 'NOT met'})"


def print_targets(result: dict, print_fn=print) -> None:
    """Each measured figure beside its target (:data:`TARGETS`), with the machine's cores.

    Parameters
    ----------
    result : dict
        What :func:`run_bench` measured (figures it did not measure are left out).
    print_fn : callable
        Where the lines go.
    """
    import os

    import numba
    print_fn(f"targets, on {os.cpu_count()} cores ({numba.get_num_threads()} engine threads):")
    rows = [("lateral wander / fixed position per crossing (grillage, T5)", "wander_ratio",
             "wander_ratio", "x"),
            ("  the same in CPU time", "wander_cpu_ratio", "wander_ratio", "x"),
            ("Table 5 warm (4 trucks x 50 weights x 20 profiles)", "table5_s", "table5_s", " s"),
            ("  its CPU time over the cores (the wall time's floor, whatever the load)",
             "table5_cpu_per_core_s", "table5_s", " s"),
            ("3-D / planar T5 on the grillage (min over repeats)", "grillage_3d_ratio_min",
             "grillage_3d_ratio", "x"),
            ("first call, fresh process, empty cache, import included", "cold_first_call_s",
             "first_call_s", " s"),
            ("  the same in CPU time", "cold_first_call_cpu_s", "first_call_s", " s"),
            ("import dlfkit (fresh process)", "cold_import_s", "import_s", " s")]
    for label, key, target, unit in rows:
        if key in result:
            print_fn(f"  {label}: {_target(result[key], target, unit)}")


_COLD_CODE = """
import json, time
t0, c0 = time.perf_counter(), time.process_time()
import dlfkit
t1 = time.perf_counter()
from dlfkit.vehicles import paper_truck
bridge = dlfkit.Bridge.paper_example()
dlfkit.simulate(paper_truck("S2", 150e3), bridge, 24.6)
t2, c2 = time.perf_counter(), time.process_time()
dlfkit.simulate([paper_truck("S2", 150e3 + i) for i in range(8)], bridge, 24.6, history=False)
t3 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "first_crossing": t2 - t1, "first_batch": t3 - t2,
                  "first_call_cpu": c2 - c0}))
"""


def cold_start_times() -> dict:
    """The first calls of a fresh install [s], in a new process with an empty kernel cache.

    ``import``: ``import dlfkit``; ``first_crossing``: one S2 crossing, importing what it
    uses (the engine, the vehicles, the bridge) and compiling the scalar loop; ``first_batch``:
    then a batch of 8, compiling the lanes loop (wall times); ``first_call_cpu``: the CPU time
    of the process up to the end of the first crossing, the interpreter's start excluded (on a
    shared machine less sensitive to the other loads than the wall time).

    Returns
    -------
    dict
        Seconds by step.
    """
    import json
    import os
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory(prefix="dlfkit-cold-") as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        done = subprocess.run([sys.executable, "-c", _COLD_CODE], env=env, capture_output=True,
                              text=True, timeout=900, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def run_bench(n_weights: int = 50, n_profiles: int = 20, seed: int = 1,
              reference_samples: int = 2, print_fn=print, cold: bool = False,
              repeats: int = 30, trucks=PAPER_TRUCKS) -> dict:
    """Run the benchmark and print its report.

    Parameters
    ----------
    n_weights, n_profiles : int
        Monte Carlo size per truck [-] (the paper's 50 x 20 by default).
    seed : int
        Root seed [-].
    reference_samples : int
        Crossings per truck re-run with the solve_ivp reference [-] (0 skips it).
    print_fn : callable
        Where the report lines go.
    cold : bool
        Also time the first calls of a fresh install (:func:`cold_start_times`, ~10 s).
    repeats : int
        Calls per single-crossing case [-] (the min / median are over these).
    trucks : sequence of str
        The trucks of the Monte Carlo runs and the reference comparison (default all four:
        Table 5); fewer make a quick check of the command.

    Returns
    -------
    dict
        The measured numbers.
    """
    import numba

    from .. import Bridge, dlf_spectrum
    from ..montecarlo import table5
    from ..simulation import ENGINE_STATS

    trucks = _check_trucks(trucks)
    if isinstance(repeats, bool) or int(repeats) != repeats or repeats < 1:
        raise ValueError(f"repeats must be a whole number >= 1, got {repeats!r}")
    bridge = Bridge.paper_example()
    result = {}
    if cold:
        c = cold_start_times()
        print_fn(f"fresh install (new process, empty kernel cache): import {c['import']:.2f} s, "
                 f"first crossing {c['first_crossing']:.2f} s, first batch of 8 "
                 f"{c['first_batch']:.2f} s (each loop compiles once)")
        result.update(cold_import_s=c["import"], cold_first_crossing_s=c["first_crossing"],
                      cold_first_batch_s=c["first_batch"],
                      cold_first_call_s=c["import"] + c["first_crossing"],
                      cold_first_call_cpu_s=c["first_call_cpu"])
    from ..simulation import warm_up
    warm_up()                                                   # both loops compiled (or
    warm_up(batch=True)                                         # loaded) outside the timing
    dlf_spectrum("S2", 1, 2, seed=seed, progress=False)
    one = single_crossing_times(int(repeats))
    print_fn(f"one T5 crossing with histories (3,857 steps): {_stats(one['same'])} (compiled "
             f"loop {_stats(one['loop'])}); a new truck each call {_stats(one['new_truck'])}; "
             f"nothing reused {_stats(one['nothing_reused'])}")
    result.update({f"one_crossing_{k}_ms": float(np.median(v)) for k, v in one.items()})
    ENGINE_STATS.update(seconds=0.0, crossing_steps=0, flops=0.0)
    timings = {}
    spectra = {}
    t_all, cpu_all = time.perf_counter(), time.process_time()
    for truck in trucks:
        t0 = time.perf_counter()
        spectra[truck] = dlf_spectrum(truck, n_weights, n_profiles, bridge=bridge, seed=seed,
                                      progress=False)
        timings[truck] = time.perf_counter() - t0
    wall = time.perf_counter() - t_all
    cpu = time.process_time() - cpu_all               # every thread of the process
    n = len(trucks) * n_weights * n_profiles
    phases = pd.DataFrame([s.timing for s in spectra.values()]).sum()
    print_fn(f"Table 5 Monte Carlo: {_count(trucks)} x {n_weights} weights x {n_profiles} profiles = "
             f"{n} crossings on {numba.get_num_threads()} threads")
    print_fn(f"  wall time {wall:.2f} s   ({', '.join(f'{k} {v:.2f} s' for k, v in timings.items())})"
             f"; CPU time {cpu:.2f} s on {numba.get_num_threads()} engine threads")
    print_fn(f"  {n / wall:.0f} crossings/s   {wall / n * 1e3:.2f} ms per crossing   "
             f"peak memory {_peak_rss_mb():.0f} MB")
    if len(phases):
        total = phases.sum()
        print_fn("  where the time goes: " + ", ".join(
            f"{k} {v:.2f} s ({v / total:.0%})" for k, v in phases.items()))
    loop_s = ENGINE_STATS["seconds"]
    gflops = ENGINE_STATS["flops"] / loop_s / 1e9 if loop_s > 0 else float("nan")
    print_fn(f"  compiled loop {loop_s:.2f} s: {n / loop_s:.0f} crossings/s, "
             f"{ENGINE_STATS['crossing_steps'] / loop_s / 1e6:.2f} M crossing-steps/s, "
             f"estimated {gflops:.2f} GFLOP/s ({gflops / numba.get_num_threads():.2f} per thread)")
    print_fn(table5(spectra).round(3).to_string(index=False))
    result.update({"wall_s": wall, "cpu_s": cpu, "crossings": n, "crossings_per_s": n / wall,
                   "ms_per_crossing": wall / n * 1e3, "peak_rss_mb": _peak_rss_mb(),
                   "loop_s": loop_s, "gflops": gflops})
    if tuple(trucks) == PAPER_TRUCKS and (n_weights, n_profiles) == (50, 20):
        result["table5_s"] = wall                      # the paper's Table 5 itself
        # what the run cost in CPU time, shared over the cores it may use: the wall time an
        # idle machine could reach at best, read about the same under other loads
        result["table5_cpu_per_core_s"] = cpu / _cores()
    g = grillage_times(int(repeats), n_weights=n_weights, n_profiles=n_profiles, seed=seed,
                       trucks=trucks)
    ratio = np.median(g["grillage_ms"]) / np.median(g["beam_ms"])
    print_fn(f"girder bridge (Grillage.paper_example(): 5 girders, 20 modes, truck in lane 0, "
             f"every girder's mid-span moment): one T5 crossing with histories "
             f"{_stats(g['grillage_ms'])}, the beam's (5 modes) {_stats(g['beam_ms'])}: "
             f"{ratio:.2f}x (medians)")
    r3 = np.median(g["grillage_3d_ms"]) / np.median(g["grillage_ms"])
    r3_min = np.min(g["grillage_3d_ms"]) / np.min(g["grillage_ms"])
    print_fn(f"  the same T5 in 3-D on two wheel tracks: {_stats(g['grillage_3d_ms'])}: "
             f"{r3:.2f}x the planar T5 on the grillage (medians), {r3_min:.2f}x (minima)")
    print_fn(f"  Monte Carlo on it, {_count(trucks)} x {n_weights} x {n_profiles} = {g['crossings']} "
             f"crossings: {g['monte_carlo_s']:.2f} s")
    result.update(grillage_one_crossing_ms=float(np.median(g["grillage_ms"])),
                  beam_one_crossing_ms=float(np.median(g["beam_ms"])),
                  grillage_ratio=float(ratio), grillage_monte_carlo_s=g["monte_carlo_s"],
                  grillage_3d_one_crossing_ms=float(np.median(g["grillage_3d_ms"])),
                  grillage_3d_ratio=float(r3), grillage_3d_ratio_min=float(r3_min))
    result.update(_wander_section(print_fn, n_weights, n_profiles, seed))
    rows = []
    per = [_reference_comparison(spectra[t], reference_samples, bridge, rows) for t in spectra]
    per = [p for p in per if p is not None]
    if per:
        t_eng = np.mean([p[0] for p in per])
        t_ref = np.mean([p[1] for p in per])
        t_equal = np.mean([p[2] for p in per])
        rtol_equal = "/".join(f"{r:g}" for r in sorted({p[3] for p in per}))
        df = pd.DataFrame(rows)
        rel = (df["dlf_engine"] / df["dlf_reference"] - 1).abs()
        # The engine's per-crossing cost in the full run (batches of 250) is what counts.
        ratio = t_ref / (wall / n)
        print_fn(f"solve_ivp reference (tests/reference.py, DOP853 rtol 1e-10, compiled RHS): "
                 f"{t_ref:.2f} s per crossing on {len(df)} of the same samples")
        ratio_equal = t_equal / (wall / n)
        print_fn(f"  engine {wall / n * 1e3:.2f} ms per crossing in the full run: {ratio:.0f}x "
                 f"faster; DLF difference max {rel.max():.2e}, mean {rel.mean():.2e}")
        print_fn(f"  at equal accuracy (reference rtol {rtol_equal}, DLF error <= the "
                 f"engine's): {t_equal:.2f} s per crossing, reference ratio {ratio_equal:.0f}x")
        result.update(reference_s_per_crossing=t_ref, speedup=ratio,
                      dlf_rel_diff_max=float(rel.max()),
                      reference_equal_s_per_crossing=t_equal, speedup_equal=ratio_equal,
                      reference_equal_rtol=rtol_equal)
    else:
        print_fn("solve_ivp reference not found (needs a source checkout with tests/); skipped")
    print_targets(result, print_fn)
    return result


def _wander_section(print_fn, n_weights, n_profiles, seed) -> dict:
    """The wander benchmark's lines (:func:`wander_times`, at most 10 x 20 crossings)."""
    w = wander_times(min(n_weights, 10), min(n_profiles, 20), seed)
    print_fn(f"lateral wander on the girder bridge (T5 Monte Carlo, {w['crossings']} "
             f"crossings, every girder's mid-span moment, best of 3): in lane 0 "
             f"{w['fixed_ms']:.2f} ms per crossing, wandering about it (sd 0.25 m) "
             f"{w['wander_ms']:.2f} ms: {w['ratio']:.2f}x (CPU time {w['fixed_cpu_ms']:.2f} "
             f"against {w['wander_cpu_ms']:.2f} ms: {w['cpu_ratio']:.2f}x)")
    return {"wander_fixed_ms": w["fixed_ms"], "wander_ms": w["wander_ms"],
            "wander_ratio": w["ratio"], "wander_cpu_ratio": w["cpu_ratio"]}
