"""``dlfkit bench --lifetime``: a year of traffic on the paper's five girders, and its scaling.

Issue 24's benchmark: one year (250 days) of two lanes of the paper's mix at 2,000 trucks a
day each (a million trucks) on ``Grillage.paper_example()``, every girder's mid-span moment,
static for every event and dynamic for the governing ones, against its target (60 s on a
2-core machine), on the machine's cores as ``dlfkit lifetime --workers N`` runs it (a spawn
process pool) and on as many Dask workers; then the same traffic's rate on 1 and on 2 Dask
workers (a ``LocalCluster`` of processes) and the time it projects for 75 years. Workers load
the kernels before the clock starts. Timings are wall-clock of the runs (never a test),
printed with the machine's core count.
"""

from __future__ import annotations

import os
import time

__all__ = ["lifetime_times", "run_lifetime_bench", "LIFETIME_TARGET"]

#: Issue 24's target for one year on the paper's grillage [s].
LIFETIME_TARGET = 60.0


def _run(days, workers, trucks_per_day, seed=1, pool=False):
    from dlfkit import lifetime
    from dlfkit.bridges import Grillage
    from dlfkit.responses import Moment
    bridge = Grillage.paper_example()
    responses = bridge.girder_responses(Moment(0.5 * bridge.length))
    stream = lifetime.TrafficStream(lanes=2, trucks_per_day=trucks_per_day, seed=seed)
    if workers == 0:
        clock = time.perf_counter()
        res = lifetime.lifetime_load_effects(stream, bridge, responses, days=days, seed=seed,
                                             progress=False)
        return time.perf_counter() - clock, res
    if pool:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor, wait
        with ProcessPoolExecutor(workers,
                                 mp_context=multiprocessing.get_context("spawn")) as ex:
            wait([ex.submit(_warm) for _ in range(workers)])   # every worker up and warm
            clock = time.perf_counter()
            res = lifetime.lifetime_load_effects(stream, bridge, responses, days=days,
                                                 seed=seed, executor=ex, progress=False,
                                                 block_days=_block_days(days, workers))
            return time.perf_counter() - clock, res
    from dask.distributed import Client, LocalCluster
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        # the workers import dlfkit and load the compiled kernels before the clock starts
        client.run(_warm)
        clock = time.perf_counter()
        res = lifetime.lifetime_load_effects(stream, bridge, responses, days=days, seed=seed,
                                             executor=client.get_executor(), progress=False,
                                             block_days=_block_days(days, workers))
        return time.perf_counter() - clock, res


def _block_days(days, workers) -> int:
    """Blocks small enough that every worker has several (at most the default 25 days)."""
    return max(1, min(25, days // (4 * workers)))


def _warm():
    """Load the engine's and the lifetime kernels in a worker (a one-day run of light
    traffic), so the clock times the work, not each worker's first loading of them."""
    import dlfkit
    from dlfkit import lifetime
    from dlfkit.bridges import Grillage
    from dlfkit.responses import Moment
    g = Grillage.paper_example()
    dlfkit.simulate(dlfkit.paper_truck("T5", 200e3), g, 24.6, lateral_position=g.lane_centre(0))
    stream = lifetime.TrafficStream(lanes=2, trucks_per_day=50, seed=99)
    lifetime.lifetime_load_effects(stream, g, g.girder_responses(Moment(0.5 * g.length)),
                                   days=1, seed=99, progress=False)
    return True


def lifetime_times(days: int = 250, scaling_days: int = 50, trucks_per_day: float = 2000.0,
                   workers=(1, 2)) -> dict:
    """Time a lifetime run of ``days`` on all workers, and ``scaling_days`` on each count.

    Parameters
    ----------
    days : int
        Days of the main run (250: a year).
    scaling_days : int
        Days of each scaling run.
    trucks_per_day : float
        Trucks per day per lane.
    workers : sequence of int
        Dask worker counts of the scaling runs.

    Returns
    -------
    dict
        ``year_seconds`` (the main run on a spawn pool of ``max(workers)`` processes, as
        ``dlfkit lifetime --workers`` runs it), ``dask_year_seconds`` (the same on as many
        Dask workers), its ``trucks``, ``events`` and simulated ``dynamic`` events, and
        ``scaling``: Dask worker count -> seconds per day.
    """
    out = {}
    most = max(workers)
    secs, res = _run(days, most, trucks_per_day, pool=True)
    out["year_seconds"] = secs
    out["dask_year_seconds"] = _run(days, most, trucks_per_day)[0]
    out["days"] = days
    out["trucks"] = int(res.daily["vehicles"].sum())
    out["events"] = int(res.daily["events"].sum())
    out["dynamic"] = len(res.governing) + len(res.sample)
    out["workers"] = most
    out["scaling"] = {}
    for w in workers:
        s, _ = _run(scaling_days, w, trucks_per_day)
        out["scaling"][w] = s / scaling_days
    return out


def run_lifetime_bench(days: int = 250, scaling_days: int = 50, print_fn=print) -> dict:
    """Run and print the lifetime benchmark (module docstring).

    Parameters
    ----------
    days : int
        Days of the main run.
    scaling_days : int
        Days of each scaling run.
    print_fn : callable
        Where the lines go.
    """
    from dlfkit.lifetime.schema import DAYS_PER_YEAR
    r = lifetime_times(days, scaling_days)
    per_year = r["year_seconds"] * DAYS_PER_YEAR / r["days"]
    print_fn(f"lifetime loads on Grillage.paper_example() (5 girders, every girder's mid-span "
             f"moment), 2 lanes x 2,000 trucks/day, {os.cpu_count()} cores:")
    dask_year = r["dask_year_seconds"] * DAYS_PER_YEAR / r["days"]
    print_fn(f"  {r['days']} days ({r['trucks']:,} trucks, {r['events']:,} events, "
             f"{r['dynamic']:,} simulated with dynamics) on {r['workers']} processes "
             f"(dlfkit lifetime --workers {r['workers']}): {r['year_seconds']:.1f} s; a year "
             f"{per_year:.1f} s (target <= {LIFETIME_TARGET:.0f} s: "
             f"{'met' if per_year <= LIFETIME_TARGET else 'NOT met'})")
    print_fn(f"  the same on {r['workers']} Dask worker(s): {r['dask_year_seconds']:.1f} s; a "
             f"year {dask_year:.1f} s")
    for w, s in r["scaling"].items():
        print_fn(f"  {w} Dask worker(s): {s:.3f} s a day, {s * DAYS_PER_YEAR:.1f} s a year, "
                 f"75 years {s * DAYS_PER_YEAR * 75 / 60:.0f} min (projected from "
                 f"{scaling_days} days)")
    if len(r["scaling"]) > 1:
        ws = sorted(r["scaling"])
        print_fn(f"  speed-up {ws[-1]} against {ws[0]} worker(s): "
                 f"{r['scaling'][ws[0]] / r['scaling'][ws[-1]]:.2f}x")
    return r
