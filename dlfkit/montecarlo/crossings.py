"""One batch of a Monte Carlo run through the engine: its trucks, its profiles, its crossings
(one call, or one per lateral position), and the two-truck and side-by-side events of
:func:`dlfkit.montecarlo.dlf_spectrum` (which runs these batches on its executor)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..bridges import Bridge
from ..road import RoadProfile
from ..simulation import required_profile_range, simulate
from ..traffic import SideBySideTraffic
from .lateral import LateralPosition
from .options import SpectrumOptions

__all__ = []


def _sample_profiles(part: pd.DataFrame, opt: SpectrumOptions, bridge: Bridge,
                     vehicle_length: float, track_spacing: float | None = None):
    """The road profiles of some crossings, each from its own seed, faded in at the start.

    With ``track_spacing`` (a three-dimensional truck), two coherent wheel tracks that far
    apart (:class:`dlfkit.tracks.ParallelTracks`; its first track is the one-track profile).
    """
    lo, hi = required_profile_range(vehicle_length, bridge.length, opt.speed, opt.approach_length)
    if track_spacing is not None:
        from ..tracks import ParallelTracks
        return ParallelTracks.from_psd(
            part["a_m3"].to_numpy(), part["n"].to_numpy(), track_spacing=track_spacing,
            start=lo - 1.0, end=hi + 1.0, dx=opt.dx, gamma_range=opt.gamma_range,
            convention=opt.convention, method="fft", n_profiles=len(part),
            seed=[int(s) for s in part["profile_seed"]], fade_in_length=opt.fade_in_length)
    # Each profile from its own seed: the draws do not depend on how crossings are batched.
    prof = RoadProfile.from_psd(part["a_m3"].to_numpy(), part["n"].to_numpy(), start=lo - 1.0,
                                end=hi + 1.0, dx=opt.dx, gamma_range=opt.gamma_range,
                                convention=opt.convention, method="fft", n_profiles=len(part),
                                seed=[int(s) for s in part["profile_seed"]],
                                fade_in_length=opt.fade_in_length)
    if prof.n_profiles == 1:
        prof = RoadProfile(prof.x, prof.as_batch())
    return prof


def _run_batch(task: dict) -> dict:
    """Run one batch of crossings; a top-level function of plain data, so it pickles. Its
    large temporary arrays are kept off fresh page mappings in Dask's workers
    (:func:`dlfkit._malloc.large_arrays`)."""
    from .._malloc import large_arrays
    with large_arrays():
        return _batch(task)


def _batch(task: dict) -> dict:
    import time
    opt: SpectrumOptions = task["options"]
    bridge: Bridge = task["bridge"]
    part: pd.DataFrame = task["part"]
    t0 = time.perf_counter()
    family = task["family"]
    built = {}   # one truck per distinct weight: the profiles of a weight share it
    for w in part["gross_weight_n"].unique():
        built[w] = family.build(w)
    trucks = [built[w] for w in part["gross_weight_n"]]
    t1 = time.perf_counter()
    profiles = _sample_profiles(part, opt, bridge, task["vehicle_length"],
                                task.get("track_spacing"))
    t2 = time.perf_counter()
    out = _crossings(task, trucks, profiles)
    t3 = time.perf_counter()
    if isinstance(task.get("traffic"), SideBySideTraffic):
        events = _side_by_side_events(task, trucks, profiles, out.pop("_lateral"))
    else:
        out.pop("_lateral", None)
        events = _two_truck_events(task, trucks, profiles) if task.get("traffic") else {}
    t4 = time.perf_counter()
    out.update({"events": events,
                "timing": {"trucks": t1 - t0, "profiles": t2 - t1, "crossings": t3 - t2,
                           **({"two_truck_events": t4 - t3} if events else {})}})
    return out


def _crossings(task, trucks, profiles) -> dict:
    """The batch's crossings through the engine: one call, or on a bridge with girders one call
    per distinct lateral position (each position has its own wheel paths)."""
    opt, bridge, part = task["options"], task["bridge"], task["part"]
    lat: LateralPosition | None = task.get("lateral")
    resp = task.get("responses")
    kw = dict(approach_length=opt.approach_length, dt=opt.dt, lift_off=opt.lift_off,
              history=False, responses=resp)
    n = len(part)
    if lat is None:
        groups = [(None, np.arange(n))]
        y = None
    else:
        y = lat.sample(bridge, task["track_width"], part["profile_seed"].to_numpy())
        if lat.kind == "wander":
            # every crossing its own position: one call on the deck's girder-line tables (a
            # position per crossing, whatever the batch holds, so a draw does not depend on it)
            groups = [(y.reshape(n, 1), np.arange(n))]
        else:
            values, inverse = np.unique(y, return_inverse=True)
            groups = [(float(v), np.flatnonzero(inverse == k)) for k, v in enumerate(values)]
    batch = _rows_of(profiles) if len(groups) > 1 else None
    cols = {"max_dynamic": np.empty(n), "max_static": np.empty(n), "lift_off": np.empty(n, bool)}
    names = [] if resp is None else [r.name for r in resp]
    per = {f"dlf_{m}": np.empty(n) for m in names}
    if lat is not None and resp is not None:
        per.update({f"static_{m}": np.empty(n) for m in names})
    for pos, rows in groups:
        if batch is None:
            tr, prof = trucks, _as_road(profiles)
        else:
            tr = [trucks[r] for r in rows]
            prof = batch(rows)
        res = simulate(tr if len(tr) > 1 else tr[0], bridge, opt.speed, prof,
                       lateral_position=pos, **kw)
        cols["max_dynamic"][rows], cols["max_static"][rows] = res.max_dynamic, res.max_static
        cols["lift_off"][rows] = np.isfinite(res.lift_off_time).any(axis=1)
        for r in res.responses if resp is not None else ():
            per[f"dlf_{r.name}"][rows] = r.dlf_all
            if f"static_{r.name}" in per:
                per[f"static_{r.name}"][rows] = r.static_extreme
    out = dict(cols)
    out["dlf_by_response"] = per
    if y is not None:
        out["dlf_by_response"]["lateral_position_m"] = y
    out["_lateral"] = y
    return out


def _as_road(profiles):
    """What simulate takes: a RoadProfile, or the tracks' lanes of a three-dimensional truck."""
    return profiles.as_lanes() if hasattr(profiles, "as_lanes") else profiles


def _rows_of(profiles):
    """``rows -> road`` of some of the batch's crossings (one RoadProfile, or one per track)."""
    lanes = profiles.as_lanes() if hasattr(profiles, "as_lanes") else [profiles]
    batches = [(p.x, p.as_batch()) for p in lanes]

    def pick(rows):
        rows = np.atleast_1d(rows)
        out = [RoadProfile(x, b[rows] if rows.size > 1 else b[rows[0]]) for x, b in batches]
        return out if hasattr(profiles, "as_lanes") else out[0]
    return pick


def _lane_of(bridge, lat: LateralPosition, y: float) -> int:
    """The lane a crossing's truck is in: its distribution's, or the nearest for a position."""
    if lat.kind != "fixed":
        return lat.lane
    return int(np.argmin(np.abs(np.asarray(bridge.lane_centres) - y)))


def _side_by_side_events(task, trucks, profiles, y) -> dict:
    """Each crossing again with a second truck in the adjacent lane (multiple presence): the
    second truck's road is its own profile of the crossing's spectrum (its own seed) [A]."""
    opt, bridge, part = task["options"], task["bridge"], task["part"]
    tr: SideBySideTraffic = task["traffic"]
    lat: LateralPosition = task["lateral"]
    resp = task.get("responses")
    ev = tr.draw(task["seed"], part["weight_index"], part["profile_index"])
    n = len(part)
    names = [] if resp is None else [r.name for r in resp]
    out = {"side_truck": np.array(ev["side_truck"], dtype=object),
           "side_weight_n": np.array(ev["side_weight_n"]),
           "side_offset_m": np.array(ev["side_offset_m"]), "side_lateral_m": np.empty(n),
           "dlf_side_by_side": np.empty(n),
           **{f"dlf_pair_{m}": np.empty(n) for m in names},
           **{f"static_pair_{m}": np.empty(n) for m in names}}
    lo, hi = required_profile_range(task["vehicle_length"], bridge.length, opt.speed,
                                    opt.approach_length)
    pick = _rows_of(profiles)
    spacing = task.get("track_spacing")
    for r in range(n):
        lane2 = tr.other_lane(bridge, _lane_of(bridge, lat, float(y[r])))
        other = LateralPosition(kind="lane" if lat.kind == "fixed" else lat.kind, lane=lane2,
                                sd=lat.sd)
        # issue #25: its wheels kept TRUCK_GAP (4 ft) from the first truck's
        y2 = other.sample_beside(bridge, task["track_width"], ev["side_seed"][r], float(y[r]))
        row = part.iloc[r]
        first_road = pick([r])                          # the crossing's own road (or tracks)
        # the second truck's: the same spectrum, its own seed [A]
        second = dict(start=lo - 1.0, end=hi + 1.0, dx=opt.dx, gamma_range=opt.gamma_range,
                      convention=opt.convention, method="fft", seed=int(ev["side_seed"][r]),
                      fade_in_length=opt.fade_in_length)
        if spacing is not None:
            from ..tracks import ParallelTracks
            second_road = ParallelTracks.from_psd(float(row["a_m3"]), float(row["n"]),
                                                  track_spacing=spacing, **second).as_lanes()
        else:
            second_road = RoadProfile.from_psd(float(row["a_m3"]), float(row["n"]), **second)
        convoy, first_leads = tr.convoy(trucks[r], ev["side_truck"][r], ev["side_weight_n"][r],
                                        ev["side_offset_m"][r], opt.assumptions)
        as_list = lambda road: list(road) if isinstance(road, list) else [road]
        roads = as_list(first_road) + as_list(second_road)      # lanes 0 and 1
        res = simulate(convoy, bridge, opt.speed, roads,
                       lateral_position=(float(y[r]), y2) if first_leads else (y2, float(y[r])),
                       approach_length=opt.approach_length, dt=opt.dt, lift_off=opt.lift_off,
                       history=False, responses=resp)
        out["side_lateral_m"][r] = y2
        out["dlf_side_by_side"][r] = res.dlf_all[0]
        for rr in res.responses if resp is not None else ():
            out[f"dlf_pair_{rr.name}"][r] = rr.dlf_all[0]
            out[f"static_pair_{rr.name}"][r] = rr.static_extreme[0]
    return out


#: Two-truck events per engine call: each has its own geometry (its own lane group), so calls
#: of at most simulation._SCALAR_BATCH crossings run the scalar loop without padding lanes.
_EVENTS_PER_CALL = 4


def _two_truck_events(task, trucks, profiles) -> dict:
    """Each crossing again with its following truck (same deck); convoys of one follower type
    run as one batch."""
    opt, bridge, part = task["options"], task["bridge"], task["part"]
    tr = task["traffic"]
    ev = tr.draw(task["seed"], part["weight_index"], part["profile_index"])
    n = len(part)
    dlf = np.empty(n)
    batch = profiles.as_batch()
    for kind in sorted(set(ev["follower_truck"])):
        same = [r for r in range(n) if ev["follower_truck"][r] == kind]
        # every pair has its own gap, hence its own axle geometry and bridge tables: a few
        # pairs per call keep the tables' memory small (results do not depend on it)
        for k in range(0, len(same), _EVENTS_PER_CALL):
            rows = same[k:k + _EVENTS_PER_CALL]
            convoys = [tr.convoy(trucks[r], kind, ev["follower_weight_n"][r], ev["gap_m"][r],
                                 opt.assumptions) for r in rows]
            prof = RoadProfile(profiles.x, batch[rows] if len(rows) > 1 else batch[rows[0]])
            res = simulate(convoys if len(rows) > 1 else convoys[0], bridge, opt.speed, prof,
                           approach_length=opt.approach_length, dt=opt.dt,
                           lift_off=opt.lift_off, history=False,
                           responses=task.get("responses"))
            dlf[rows] = res.dlf_all
    return {"follower_truck": np.array(ev["follower_truck"], dtype=object),
            "follower_weight_n": np.array(ev["follower_weight_n"]),
            "gap_m": np.array(ev["gap_m"]), "dlf_two_truck": dlf}
