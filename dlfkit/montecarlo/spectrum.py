""":func:`dlf_spectrum`: a DLF spectrum by Monte Carlo, its draws and crossings streamed batch by
batch.

Crossings are run in batches (:func:`_run_batch`, a top-level function of plain data, so it
pickles) through :func:`dlfkit.simulate` (compiled and threaded); ``executor=`` takes any
:class:`concurrent.futures.Executor` (a process pool, or a Dask cluster through
``client.get_executor()``) to spread the batches (:func:`_execute`).
"""

from __future__ import annotations

import dataclasses
import json
import os
from concurrent.futures import Executor

import numpy as np
import pandas as pd

from .. import _validate as V
from ..bridges import BeamBridge, Bridge
from ..road import RoadProfile
# MAX_TABLE_BYTES: the engine's limit, checked here before any crossing of a run
from ..simulation import MAX_TABLE_BYTES, largest_time_step, required_profile_range
from ..traffic import SideBySideTraffic, TwoTruckTraffic, VehicleFamily, paper_family
from ..vehicles.paper_trucks import PAPER_TRUCKS
from .lateral import LateralPosition, lateral_positions
from .options import SpectrumOptions
from .results import SpectrumResult
from .sampling import _Draws
from ..runstore import DamagedRunError, UnidentifiableError, describe, fingerprint
from .store import _Partial, _lock, _read_batch, _same_run, check_output_path
# the batches themselves (moved there; the names stay here, where tests patch _run_batch)
from .crossings import (_EVENTS_PER_CALL, _as_road, _crossings, _lane_of, _rows_of,  # noqa: F401
                        _run_batch, _sample_profiles, _side_by_side_events, _two_truck_events)

__all__ = ['dlf_spectrum', 'MAX_CROSSINGS', 'MAX_STEPS_PER_CROSSING', 'MAX_BATCH_SAMPLES',
           'MAX_TABLE_BYTES', 'LiftOffWarning', 'LIFT_OFF_WARNING']

#: Most crossings one spectrum may hold [-]. Draws and crossings stream batch by batch, so only
#: the returned frame grows with the run: about 81 bytes a crossing, 1.6 GB at this limit.
MAX_CROSSINGS = 20_000_000
#: Most time steps one crossing may take [-] (distance driven / speed / dt).
MAX_STEPS_PER_CROSSING = 2_000_000
#: Most road-profile samples one batch may hold [-] (batch_size x profile points, 8 bytes each).
MAX_BATCH_SAMPLES = 50_000_000


def _progress(total, enabled, unit="crossing", desc="DLF spectrum"):
    """A progress bar of ``total`` ``unit``s, or None (off, in tests, or one step only)."""
    if enabled is None:
        enabled = "PYTEST_CURRENT_TEST" not in os.environ and total > 1
    if not enabled:
        return None
    from tqdm.auto import tqdm     # notebook-aware; comes with papermill
    return tqdm(total=total, unit=unit, desc=desc)


_OUTPUT_COLUMNS = ("max_dynamic_m", "max_static_m", "dlf", "lift_off")


def dlf_spectrum(truck, n_weights: int = 50, n_profiles: int = 20, *,
                 bridge: Bridge | None = None, seed: int = 0, executor: Executor | None = None,
                 batch_size: int = 250, progress: bool | None = None,
                 options: SpectrumOptions | None = None, out=None, resume: bool = False,
                 responses=None, traffic: TwoTruckTraffic | None = None,
                 lateral=None, **option_overrides) -> SpectrumResult:
    """DLF spectrum of one truck type by Monte Carlo over weights and road profiles.

    Draws and crossings stream batch by batch: the working memory is that of one batch (per
    worker), whatever the number of crossings; only the returned frame (about 81 bytes a
    crossing) grows with the run, up to :data:`MAX_CROSSINGS`.

    Parameters
    ----------
    truck : {"S2", "S3", "T4", "T5"} or VehicleFamily
        A paper truck type (gross weights from Table 2, built with the options' assumptions)
        or any vehicle factory with its weight distribution
        (:class:`dlfkit.traffic.VehicleFamily`).
    n_weights : int
        Gross weights drawn from the weight distribution [-], >= 1. Default 50 [P].
    n_profiles : int
        Road profiles per weight [-], >= 1. Default 20 [P]. ``n_weights * n_profiles`` must
        not exceed :data:`MAX_CROSSINGS`.
    bridge : BeamBridge, optional
        Any :mod:`dlfkit.bridges` model. Default :meth:`Bridge.paper_example`.
    seed : int
        Root seed [-], >= 0. Same seed and options, same result, on any executor.
    executor : concurrent.futures.Executor, optional
        Where batches run. None runs them in this process, where each batch is already spread
        over all cores by the compiled kernel (on one machine this beats a process pool, which
        would pay the start-up of every worker). Give a ``ProcessPoolExecutor`` with a
        ``spawn`` or ``forkserver`` context, or a Dask ``client.get_executor()``, to spread
        batches over processes or machines; a ``fork`` pool is refused (README, "Which executors are safe").
    batch_size : int
        Crossings per batch [-], in [1, 1000000]. Memory grows with it, results do not change.
    progress : bool, optional
        Show a progress bar; None shows one outside pytest for more than one crossing.
    options : SpectrumOptions, optional
        Speed, roughness reading, approach, truck assumptions, ...
    out : str or pathlib.Path, optional
        Write the result to this ``.parquet`` or ``.csv`` file. It is checked before any
        crossing runs; finished batches are kept as they come in the folder
        ``<out>.partial`` (see :class:`_Partial`), so an interrupted run loses nothing, and
        ``out`` is written and the folder removed at the end.
    resume : bool
        Finish the unfinished run of ``out`` (same arguments): only the missing batches run
        and the result equals an uninterrupted run bit for bit. If ``out`` is already
        complete it is loaded and returned. Only the same configuration is resumed, compared
        by the fingerprints of its full definitions (:mod:`dlfkit.runstore`). Default False.
    responses : Response or sequence of Response, optional
        Bridge responses (:mod:`dlfkit.responses`); the frame gets a column ``dlf_<name>`` for
        each, and ``max_dynamic_m``, ``max_static_m``, ``dlf`` are the first one's (in its
        unit). Default the paper's midspan deflection, without extra columns.
    traffic : TwoTruckTraffic or SideBySideTraffic, optional
        Also run each crossing as a two-truck event, a following truck (type from Table 1's
        mix, weight from Table 2, a random gap) on the same deck; the frame gets
        ``follower_truck``, ``follower_weight_n``, ``gap_m`` and ``dlf_two_truck`` (against the
        pair's own static curve), and ``summary()`` the events' statistics. The decks then
        cover the longest pair, so the single-truck DLFs differ from a run without traffic.
        On a bridge with girders, ``SideBySideTraffic()`` runs each crossing again with a
        second truck in the adjacent lane (multiple presence): ``side_truck``,
        ``side_weight_n``, ``side_offset_m``, ``side_lateral_m``, ``dlf_side_by_side`` and,
        per response, ``dlf_pair_<name>`` and ``static_pair_<name>``.
    lateral : float or LateralPosition, optional
        On a bridge with girders (:class:`~dlfkit.bridges.Grillage`): where each truck's centre
        line runs across the deck, a position [m from the bridge axis] or a
        :class:`~dlfkit.montecarlo.LateralPosition` (a lane, or wander about a lane centre
        [A]). Default centred (y = 0). The frame gets ``lateral_position_m`` and, for each
        response, ``static_<name>`` (its static extreme) beside ``dlf_<name>``; give every
        girder's response (``bridge.girder_responses(Moment(x))``) for every girder's DLF
        and :meth:`SpectrumResult.girder_summary`.
    **option_overrides
        Fields of :class:`SpectrumOptions` to replace, e.g. ``speed=20.0``.

    Returns
    -------
    SpectrumResult

    Raises
    ------
    KeyboardInterrupt
        On Ctrl-C, after the finished batches are on disk (with ``out``); the message says how
        to resume.
    dlfkit.runstore.RunMismatchError
        On resume, when the kept run (or the finished ``out``) has another configuration;
        the message names the part that differs.
    dlfkit.runstore.DamagedRunError
        On resume, for a kept batch that is damaged, renamed, foreign, edited or not finite.
    dlfkit.runstore.UnidentifiableError
        With ``out``, for a configuration that cannot be identified (a lambda factory).
    dlfkit.runstore.RunLockedError
        With ``out``, while another process holds the same run.
    """
    if isinstance(truck, VehicleFamily):
        family = truck
    elif not isinstance(truck, str) or truck not in PAPER_TRUCKS:
        raise ValueError(f"truck must be one of {PAPER_TRUCKS} or a dlfkit.traffic."
                         f"VehicleFamily, got {truck!r}")
    else:
        family = None
    if traffic is not None and not isinstance(traffic, (TwoTruckTraffic, SideBySideTraffic)):
        raise TypeError(f"traffic must be a dlfkit.traffic.TwoTruckTraffic or "
                        f"SideBySideTraffic, got {type(traffic).__name__}")
    n_weights = V.integer("n_weights", n_weights, 1)
    n_profiles = V.integer("n_profiles", n_profiles, 1)
    batch_size = V.integer("batch_size", batch_size, 1, 1_000_000)
    seed = V.integer("seed", seed, 0)
    if n_weights * n_profiles > MAX_CROSSINGS:
        raise ValueError(f"n_weights x n_profiles = {n_weights * n_profiles:,} crossings; the "
                         f"limit is {MAX_CROSSINGS:,} (MAX_CROSSINGS: the result frame takes "
                         f"~81 bytes a crossing): split the run over seeds")
    if progress is not None:
        V.flag("progress", progress)
    resume = V.flag("resume", resume)
    _check_executor(executor)
    if options is not None and not isinstance(options, SpectrumOptions):
        raise TypeError(f"options must be a SpectrumOptions, got {type(options).__name__}")
    V.check_keywords("dlf_spectrum", option_overrides,
                     [f.name for f in dataclasses.fields(SpectrumOptions)])
    opt = dataclasses.replace(options or SpectrumOptions(), **option_overrides)
    if bridge is None:
        bridge = Bridge.paper_example()
    elif not isinstance(bridge, BeamBridge):
        raise TypeError(f"bridge must be a dlfkit bridge (dlfkit.Bridge or a dlfkit.bridges "
                        f"model), got {type(bridge).__name__}")
    resp = None if responses is None else bridge.check_responses(responses)
    lat = lateral_positions(lateral)
    if lat is not None and not hasattr(bridge, "lane_centres"):
        raise ValueError("lateral needs a bridge with girders (dlfkit.bridges.Grillage); this "
                         f"{type(bridge).__name__} is one beam")
    if lat is None and hasattr(bridge, "lane_centres"):
        lat = LateralPosition.fixed(0.0)
    if lat is not None and isinstance(traffic, TwoTruckTraffic):
        raise ValueError("traffic=TwoTruckTraffic() (a follower in the same lane) is not yet "
                         "combined with a bridge with girders; use SideBySideTraffic() there, "
                         "or run the following trucks on a beam")
    if isinstance(traffic, SideBySideTraffic) and lat is None:
        raise ValueError("traffic=SideBySideTraffic() needs a bridge with girders (dlfkit."
                         "bridges.Grillage): two trucks side by side need a deck with lanes")
    extra = [] if resp is None else [f"dlf_{r.name}" for r in resp]
    if lat is not None:
        extra = extra + ([] if resp is None else [f"static_{r.name}" for r in resp]) \
            + ["lateral_position_m"]
    if resume and out is None:
        raise ValueError("resume=True needs out= (the file of the run to finish)")
    out = None if out is None else check_output_path(out, "out")
    family = family or paper_family(truck, opt.assumptions)
    _check_executor(executor, family)
    truck = family.name
    # Axle spacings do not depend on the weight: one truck gives the profile extent.
    draws = _Draws(truck, n_weights, n_profiles, seed, opt, family)
    first = family.build(draws.rows(0, 1)["gross_weight_n"].iloc[0])
    length = first.length
    first_system = first.system()
    track = float(np.max(first_system.contact_track)) if lat is not None else 0.0
    # a three-dimensional truck runs two coherent tracks, its track width apart
    spacing = None
    if int(first_system.contact_lane.max()) == 1 and np.any(first_system.contact_lateral):
        spacing = float(np.ptp(first_system.contact_lateral))
        track = spacing
    if lat is not None:
        lat.check(bridge, track)
    if isinstance(traffic, SideBySideTraffic):       # the second truck may lead or trail
        length += traffic.longest_offset + max(
            paper_family(k, opt.assumptions).build(paper_family(k).weight_mean).length
            for k in traffic.mix)
        lane2 = traffic.other_lane(bridge, _lane_of(bridge, lat, lat.y))   # two lanes?
        if lat.kind == "fixed":             # issue #25: the pair must keep 4 ft apart
            LateralPosition.in_lane(lane2).sample_beside(bridge, track, 0, lat.y)
    elif traffic is not None:    # the deck under the longest pair
        length += traffic.longest_gap + max(
            paper_family(k, opt.assumptions).build(paper_family(k).weight_mean).length
            for k in traffic.mix)
    _check_sizes(opt, bridge, family, length, batch_size, traffic)
    n = n_weights * n_profiles
    from .. import __version__
    params = {"truck": truck, "n_weights": n_weights, "n_profiles": n_profiles,
              "seed": seed, "options": opt.to_dict(), "dlfkit_version": __version__,
              "bridge": _bridge_params(bridge), "rows": n}
    if resp is not None:
        params["responses"] = [r.name for r in resp]
    if family.seed_key >= len(PAPER_TRUCKS):
        params["vehicle_family"] = family.to_dict()
    if traffic is not None:
        params["traffic"] = traffic.to_dict()
    if lat is not None:
        params["lateral"] = lat.to_dict()
    # The full definitions, not the summaries above: a resume, and a finished out, must match
    # these (a beam with EI and m both doubled has the same frequencies but is another run).
    parts = {"vehicle": family, "options": opt, "bridge": bridge, "responses": resp,
             "traffic": traffic, "lateral": lat}
    try:
        params["fingerprints"] = {k: fingerprint(describe(v, k)) for k, v in parts.items()}
    except UnidentifiableError as exc:
        if out is not None:
            raise UnidentifiableError(f"out: a kept run is resumed only by the same "
                                      f"configuration, and this one cannot be identified: "
                                      f"{exc}") from None
    params = json.loads(json.dumps(params))
    if "fingerprints" in params:
        params["fingerprint"] = fingerprint(params)
    # What every batch's task carries besides its rows (plain data, so it pickles).
    base = {"truck": truck, "bridge": bridge, "options": opt, "vehicle_length": length,
            "responses": resp, "family": family, "traffic": traffic, "seed": seed,
            "lateral": lat, "track_width": track, "track_spacing": spacing}
    if out is None:
        return _run_rows(base, draws, params, extra, batch_size, executor, progress)
    with _lock(out):            # one process at a time on one out (RunLockedError otherwise)
        if resume and out.exists() and not _Partial(out).dir.exists():
            old = SpectrumResult.load(out)
            _same_run(old.params, params, f"out: {out}")
            return old
        partial = _Partial(out)
        done = partial.start(params, resume)
        return _run_rows(base, draws, params, extra, batch_size, executor, progress, partial,
                         done)


def _run_rows(base, draws, params, extra, batch_size, executor, progress, partial=None,
              done=()) -> SpectrumResult:
    """Run the rows of a spectrum not yet in the kept batches ``done``, keeping each batch."""
    n, truck, traffic = params["rows"], base["truck"], base["traffic"]
    # Every column filled batch by batch (no copy of the whole run at the end).
    cols = {"weight_index": np.empty(n, np.int64), "profile_index": np.empty(n, np.int64),
            "gross_weight_n": np.empty(n), "a_m3": np.empty(n), "n": np.empty(n),
            "profile_seed": np.empty(n, np.int64), "max_dynamic_m": np.empty(n),
            "max_static_m": np.empty(n), "dlf": np.empty(n), "lift_off": np.empty(n, bool),
            **{c: np.empty(n) for c in extra},
            **({"follower_truck": np.empty(n, dtype=object), "follower_weight_n": np.empty(n),
                "gap_m": np.empty(n), "dlf_two_truck": np.empty(n)}
               if isinstance(traffic, TwoTruckTraffic) else {}),
            **({"side_truck": np.empty(n, dtype=object), "side_weight_n": np.empty(n),
                "side_offset_m": np.empty(n), "side_lateral_m": np.empty(n),
                "dlf_side_by_side": np.empty(n),
                **{f"{k}_pair_{r.name}": np.empty(n) for r in (base["responses"] or ())
                   for k in ("dlf", "static")}}
               if isinstance(traffic, SideBySideTraffic) else {})}
    filled = np.zeros(n, bool)
    for r0, r1, f in done:
        if r1 > n or filled[r0:r1].any():
            raise DamagedRunError(f"out: the kept batch {f} overlaps another or lies beyond the "
                                  f"run's {n:,} rows; delete it and resume")
        rows = _read_batch(f, r0, r1, partial.fingerprint, cols)
        for c in cols:
            cols[c][r0:r1] = rows[c].to_numpy()
        filled[r0:r1] = True

    def tasks():
        for r0, r1 in _missing_batches(filled, batch_size):
            yield {**base, "part": draws.rows(r0, r1), "rows": (r0, r1)}

    timing = {}
    bar = _progress(n, progress)
    if bar is not None and filled.any():
        bar.update(int(filled.sum()))

    def finished(task, result):
        r0, r1 = task["rows"]
        part = task["part"]
        for c in ("weight_index", "profile_index", "gross_weight_n", "a_m3", "n",
                  "profile_seed"):
            cols[c][r0:r1] = part[c].to_numpy()
        mx, ms = result["max_dynamic"], result["max_static"]
        cols["max_dynamic_m"][r0:r1], cols["max_static_m"][r0:r1] = mx, ms
        cols["dlf"][r0:r1] = mx / ms
        cols["lift_off"][r0:r1] = result["lift_off"]
        for c, v in {**result["dlf_by_response"], **result["events"]}.items():
            cols[c][r0:r1] = v
        filled[r0:r1] = True
        if partial is not None:
            partial.add(r0, r1, _frame(truck, {c: v[r0:r1] for c, v in cols.items()}))
        for k, v in result["timing"].items():
            timing[k] = timing.get(k, 0.0) + float(v)
        if bar is not None:
            bar.update(r1 - r0)

    try:
        _execute(tasks(), executor, finished)
    except KeyboardInterrupt:
        kept = int(filled.sum())
        if partial is not None:
            msg = (f"interrupted: {kept:,} of {n:,} crossings are kept in {partial.dir}; "
                   f"finish with the same call and resume=True (dlfkit spectrum ... --out "
                   f"{partial.out} --resume)")
        else:
            msg = (f"interrupted after {kept:,} of {n:,} crossings; nothing was kept (give "
                   f"out=PATH, or --out, to keep finished batches and resume)")
        raise KeyboardInterrupt(msg) from None
    finally:
        if bar is not None:
            bar.close()
    result = SpectrumResult(_frame(truck, cols), params, timing)
    if partial is not None:
        partial.finish(result)
    _warn_if_wheels_fly(result, base["options"])
    return result


class LiftOffWarning(UserWarning):
    """Nearly every crossing of a spectrum lifted a wheel: the decks are rougher than roads."""


#: Share of crossings with lift-off above which :func:`dlf_spectrum` warns [-] (the literal
#: per-cycle reading of Table 4 gives 91-100 %, docs/calibration.md).
LIFT_OFF_WARNING = 0.9


def _warn_if_wheels_fly(result: SpectrumResult, opt: SpectrumOptions) -> None:
    """Say so when wheels fly on most crossings, with the median IRI of the decks sampled."""
    lift = result.frame["lift_off"].to_numpy()
    if lift.size < 5 or lift.mean() < LIFT_OFF_WARNING:
        return
    import warnings
    per = result.frame.drop_duplicates("weight_index").iloc[:20]
    try:       # one 300 m deck per sampled (a, n), as the calibration scores plausibility
        decks = RoadProfile.from_psd(per["a_m3"].to_numpy(), per["n"].to_numpy(), start=0.0,
                                     end=300.0, dx=0.025, gamma_range=opt.gamma_range,
                                     convention=opt.convention, method="fft",
                                     n_profiles=len(per), seed=0)
        iri = f"median IRI {float(np.median(np.atleast_1d(decks.iri()))):.1f} m/km"
    except ValueError:
        iri = "IRI unknown"
    warnings.warn(f"{lift.mean():.0%} of the crossings lifted a wheel off the deck: the decks "
                  f"sampled ({iri}; roughness_scale {opt.roughness_scale:g}, psd_frequency "
                  f"{opt.psd_frequency!r}) are rougher than a road a truck drives on, and the "
                  f"DLFs are those of wheels hitting the deck", LiftOffWarning, stacklevel=4)


def _frame(truck, cols) -> pd.DataFrame:
    """The frame of some rows: the input columns, then the outputs."""
    order = ("weight_index", "profile_index", "gross_weight_n", "a_m3", "n", "profile_seed",
             "max_dynamic_m", "max_static_m", "dlf", "lift_off")
    extra = [c for c in cols if c not in order]   # a DLF per response, two-truck events
    return pd.DataFrame({"truck": truck, **{c: cols[c] for c in (*order, *extra)}}, copy=False)


def _bridge_params(bridge) -> dict:
    """What identifies the bridge of a run (stored with the result, compared on resume)."""
    if isinstance(bridge, Bridge):
        return {"span": bridge.span, "flexural_rigidity": bridge.flexural_rigidity,
                "mass_per_length": bridge.mass_per_length,
                "damping_ratio": bridge.damping_ratio, "n_modes": bridge.n_modes}
    extra = {} if getattr(bridge, "n_girders", None) is None else {
        "n_girders": int(bridge.n_girders)}     # issue #25: girder_summary knows the section
    return {**extra, "type": type(bridge).__name__, "length": float(bridge.length),
            "supports": [float(x) for x in bridge.supports], "n_modes": int(bridge.n_modes),
            "frequencies_hz": [float(f) for f in bridge.natural_frequencies],
            "damping_ratios": [float(x) for x in bridge.damping_ratios]}


def _missing_batches(filled: np.ndarray, batch_size: int):
    """Row ranges not yet done, in order, cut in batches of at most ``batch_size``."""
    todo = np.flatnonzero(~filled)
    if todo.size == 0:
        return
    breaks = np.flatnonzero(np.diff(todo) > 1)
    starts = np.r_[todo[0], todo[breaks + 1]]
    ends = np.r_[todo[breaks] + 1, todo[-1] + 1]
    for s, e in zip(starts, ends):
        for r0 in range(int(s), int(e), batch_size):
            yield r0, min(r0 + batch_size, int(e))


def _table_bytes(n_modes: int, contacts: int, steps: float, geometries: int = 1) -> float:
    """Peak bytes of the engine's mode tables for one call [B] (before building them).

    ``simulate`` tabulates the mode shapes and slopes at every half-step for every contact:
    two ``(geometries, 2 steps + 1, contacts, n_modes)`` float arrays, each briefly held twice
    while made contiguous.
    """
    return 4.0 * 8.0 * geometries * (2.0 * steps + 1.0) * contacts * n_modes


def _check_sizes(opt: SpectrumOptions, bridge: Bridge, family: VehicleFamily, length: float,
                 batch_size: int, traffic=None):
    """Refuse runs whose crossings would take unbounded time or memory."""
    lo, hi = required_profile_range(length, bridge.length, opt.speed, opt.approach_length)
    steps = (hi - lo) / opt.speed / opt.dt
    if steps > MAX_STEPS_PER_CROSSING:
        raise ValueError(f"speed {opt.speed:g} m/s with dt {opt.dt:g} s takes {steps:,.0f} time "
                         f"steps per crossing; the limit is {MAX_STEPS_PER_CROSSING:,} (raise "
                         f"speed or dt, or shorten approach_length)")
    # The engine's time-step limit, for the lightest and heaviest truck of the distribution.
    trucks = [family.build(w) for w in (family.weight_min, family.weight_max)]
    limit = min(largest_time_step(bridge, v) for v in trucks)
    contacts = max(v.system().n_contacts for v in trucks)
    if traffic is not None:      # a pair: the longest follower's contacts too, a few per call
        contacts += max(paper_family(k).build(paper_family(k).weight_mean).system().n_contacts
                        for k in traffic.mix)

    def table_bytes(dt):
        return _table_bytes(bridge.n_modes, contacts, (hi - lo) / opt.speed / dt,
                            _EVENTS_PER_CALL if traffic is not None else 1)

    if opt.dt > limit:
        hint = ""
        if table_bytes(limit) > MAX_TABLE_BYTES:     # the advice itself would not fit
            hint = (f"; at that dt the engine's mode tables would take "
                    f"{table_bytes(limit) / 1024**3:,.1f} GiB (limit MAX_TABLE_BYTES "
                    f"{MAX_TABLE_BYTES / 1024**3:g} GiB): keep fewer modes (n_modes)")
        raise ValueError(f"dt {opt.dt:g} s is too coarse for this bridge ({bridge.n_modes} "
                         f"modes) and truck: need dt <= {limit:.3g} s{hint}")
    if table_bytes(opt.dt) > MAX_TABLE_BYTES:
        raise ValueError(f"the engine's mode tables for {bridge.n_modes} modes x {contacts} tire "
                         f"contacts x {2 * steps:,.0f} half-steps (dt {opt.dt:g} s) would take "
                         f"{table_bytes(opt.dt) / 1024**3:,.1f} GiB, beyond MAX_TABLE_BYTES "
                         f"({MAX_TABLE_BYTES / 1024**3:g} GiB): keep fewer modes (n_modes), "
                         f"raise dt or the speed, or shorten approach_length")
    samples = batch_size * ((hi - lo + 2.0) / opt.dx + 1)
    if samples > MAX_BATCH_SAMPLES:
        raise ValueError(f"batch_size {batch_size} x {(hi - lo + 2.0) / opt.dx:,.0f} profile "
                         f"points (dx {opt.dx:g} m) exceeds {MAX_BATCH_SAMPLES:,} samples per "
                         f"batch: lower batch_size or raise dx")


def _check_executor(executor, family=None):
    """Refuse what is not an Executor, a pool already shut down, process pools that fork
    (README, "Which executors are safe") and a factory a process pool cannot pickle."""
    if executor is None:
        return
    if getattr(executor, "_shutdown_thread", False) or getattr(executor, "_shutdown", False):
        raise ValueError("executor: it has been shut down; give one that can still run work")
    if not isinstance(executor, Executor):
        raise TypeError("executor must be a concurrent.futures.Executor (for Dask: "
                        "client.get_executor())")
    from concurrent.futures import ProcessPoolExecutor
    if isinstance(executor, ProcessPoolExecutor):
        ctx = getattr(executor, "_mp_context", None)
        method = ctx.get_start_method() if ctx is not None else None
        if family is not None:
            import pickle
            try:   # a process pool pickles every task; a lambda fails only in the first one
                pickle.dumps(family.factory)
            except (pickle.PicklingError, AttributeError, TypeError) as exc:
                raise TypeError(f"executor: a process pool cannot send the factory of "
                                f"{family.name!r} to its workers ({exc}); use a module-level "
                                f"function or class, or executor=None") from None
        if method == "fork":
            raise ValueError(
                "executor: a ProcessPoolExecutor that forks dies (BrokenProcessPool) once the "
                "compiled kernel's threads have started in this process; use "
                "ProcessPoolExecutor(mp_context=multiprocessing.get_context('spawn')) "
                "(or 'forkserver'), a Dask client.get_executor(), or executor=None")


def _execute(tasks, executor, finished, window: int | None = None, fn=None):
    """Run tasks here or on an executor, calling ``finished(task, result)`` as each ends.

    Tasks are taken from the iterator lazily: at most ``window`` are in flight, so the draws of
    a long run are never all in memory. On any exception (Ctrl-C included) the tasks not yet
    started are cancelled and the exception propagates. ``fn`` is the module-level function
    each task runs (default :func:`_run_batch`; a lifetime run's blocks give their own).
    """
    run = _run_batch if fn is None else fn
    if executor is None:
        for t in tasks:
            finished(t, run(t))
        return
    from concurrent.futures import FIRST_COMPLETED, wait
    if window is None:
        window = 2 * max(1, int(getattr(executor, "_max_workers", 0) or os.cpu_count() or 1))
    pending = {}

    def submit(t):
        try:
            return executor.submit(run, t)
        except RuntimeError as exc:       # "cannot schedule new futures after shutdown"
            raise RuntimeError(f"executor: cannot run batches on it ({exc}); give an "
                               f"executor that is not shut down") from None

    try:
        for t in tasks:
            pending[submit(t)] = t
            while len(pending) >= window:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for f in done:
                    finished(pending.pop(f), f.result())
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for f in done:
                finished(pending.pop(f), f.result())
    finally:
        for f in pending:
            f.cancel()
