"""The dynamics of one loading event: its vehicles as a convoy over the bridge's road.

dlfkit's engine moves every vehicle of a crossing at one speed, each in its lane's direction, so
an event of the traffic stream is simulated as follows (docs/model.md §13.3) [A]:

* the vehicles are those on the bridge at the time of the event's static maximum (for a lone
  truck: the truck), at the relative positions they have then;
* they move together at the mean of their speeds (a lone truck: its own speed);
* each runs in its own lane on that lane's road, at the lane centre plus its ``lateral`` offset
  on a bridge with girders (a beam has no width: every lane acts on the one line);
* the simulation starts with the front axle ``approach_length`` before the bridge, with the
  bridge at rest, and ends when the last axle leaves.

A lone truck's event is therefore exactly ``dlfkit.simulate`` of that truck (tested bit for bit).
The total effect of the event is the simulated response's extreme of the response's governing
sign; its static effect is the one of :mod:`.events` (every event's, on the same footing).
Traffic in direction -1 crosses from the right end (``simulate(direction=-1)``: its own
travelled coordinate, the lane's road read from the right end), in the same convoy as the
traffic it meets; 3-D trucks cross from the left end only.
"""

from __future__ import annotations

import numpy as np

from ..simulation import DEFAULT_APPROACH_LENGTH, simulate
from ..simulation.preparation import _prepared
from ..vehicles.models import DEFAULT_TRACK_WIDTH, Convoy

__all__ = ["event_convoy", "simulate_event", "MAX_CONVOY_VEHICLES", "RowVehicles", "RowForces"]

#: The most vehicles simulated together [-] [A]: the ones nearest the bridge's middle at the
#: static maximum are kept (a bridge of 30-50 m carries at most 4-6 trucks at once).
MAX_CONVOY_VEHICLES = 8
#: Clear distance kept between two vehicles of one lane if speeds closed their gap [m] [A].
_MIN_GAP = 1.0


def event_convoy(rows, t_peak: float, length: float, vehicle_of, lateral_of=None):
    """The convoy that stands for an event: vehicles, spacings, lanes, lateral positions, speed.

    Parameters
    ----------
    rows : pandas.DataFrame
        The event's traffic rows (front first in time).
    t_peak : float
        Time of the event's static maximum [s].
    length : float
        Bridge length [m].
    vehicle_of : callable
        ``row index -> dlfkit vehicle``.
    lateral_of : callable, optional
        ``(lane, lateral offset) -> lateral position [m across]`` on a bridge with girders.

    Returns
    -------
    dict
        ``vehicle`` (a vehicle, or a Convoy), ``speed`` [m/s], ``lanes`` (the event's lanes in
        profile order), ``lateral`` (None, a float or a tuple), ``subset`` (True when some of
        the event's vehicles were left out: off the bridge at the peak, or beyond the cap),
        ``direction`` (+1/-1, one per vehicle of a Convoy).
    """
    t0 = rows["time"].to_numpy(float)
    direction = np.where(rows["direction"].to_numpy() < 0, -1, 1)
    v = rows["speed"].to_numpy(float)
    # front axle past its entry at the peak [m]: its travelled coordinate, either direction
    front = v * (t_peak - t0)
    vehicles = [vehicle_of(i) for i in range(len(rows))]
    # a vehicle's length from its compiled system, which the simulation then reuses
    lengths = np.array([float(_prepared(veh).system.axle_offsets.max()) for veh in vehicles])
    on = (front >= 0) & (front - lengths <= length)
    if not on.any():
        on[np.argmin(np.abs(front - 0.5 * length))] = True
    keep = np.flatnonzero(on)
    if keep.size > MAX_CONVOY_VEHICLES:
        keep = keep[np.argsort(np.abs(front[keep] - lengths[keep] / 2 - length / 2),
                               kind="stable")[:MAX_CONVOY_VEHICLES]]
    keep = keep[np.argsort(-front[keep], kind="stable")]      # the front vehicle first
    subset = keep.size < len(rows)
    lanes_all = rows["lane"].to_numpy(np.int64)
    lat = (rows["lateral"].to_numpy(float) if "lateral" in rows.columns
           else np.zeros(len(rows)))
    speed = float(v[keep].mean())
    if keep.size == 1:
        i = keep[0]
        y = None if lateral_of is None else lateral_of(int(lanes_all[i]), float(lat[i]))
        return {"vehicle": vehicles[i], "speed": float(v[i]), "lanes": [int(lanes_all[i])],
                "lateral": y, "subset": subset, "direction": int(direction[i])}
    used = sorted(set(lanes_all[keep].tolist()))
    lane_index = {lane: k for k, lane in enumerate(used)}
    pos = front[keep].copy()
    # vehicles of one lane must not overlap in the convoy (speeds may have closed a gap)
    for a in range(1, keep.size):
        for b in range(a):
            if lanes_all[keep[b]] == lanes_all[keep[a]]:
                pos[a] = min(pos[a], pos[b] - lengths[keep[b]] - _MIN_GAP)
    convoy = Convoy(tuple(vehicles[i] for i in keep), spacing=tuple(-np.diff(pos)),
                    lanes=tuple(lane_index[int(lanes_all[i])] for i in keep))
    y = None if lateral_of is None else tuple(lateral_of(int(lanes_all[i]), float(lat[i]))
                                             for i in keep)
    return {"vehicle": convoy, "speed": speed, "lanes": used, "lateral": y, "subset": subset,
            "direction": tuple(int(direction[i]) for i in keep)}


def simulate_event(convoy: dict, bridge, responses, roads, *, history: bool = False,
                   approach_length: float = DEFAULT_APPROACH_LENGTH, dt=None,
                   free_vibration: float = 0.0):
    """``dlfkit.simulate`` of an event's convoy on its lanes' roads.

    Parameters
    ----------
    convoy : dict
        From :func:`event_convoy`.
    bridge : BeamBridge
        The bridge.
    responses : tuple of Response
        What to compute.
    roads : LaneRoads
        The bridge's roads.
    history : bool
        Keep the response histories (for fatigue).
    approach_length : float
        Front axle before the bridge at the start [m]. Default 50 m [A].
    dt : float, optional
        Time step [s]; default ``simulate``'s.
    free_vibration : float
        Time simulated after the last axle leaves [s] (fatigue: the ringing down).
    """
    profiles = roads.for_lanes(convoy["lanes"])
    profile = None if not profiles or profiles[0] is None else (
        profiles[0] if len(profiles) == 1 else profiles)
    kw = {} if dt is None else {"dt": dt}
    d = convoy.get("direction", 1)
    if np.all(np.asarray(d) > 0):
        d = None                            # the plain run (a lone truck: simulate's bits)
    return simulate(convoy["vehicle"], bridge, convoy["speed"], profile, responses=responses,
                    history=history, approach_length=approach_length,
                    lateral_position=convoy["lateral"], free_vibration=free_vibration,
                    direction=d, **kw)


class RowVehicles:
    """``traffic row -> dynamic dlfkit vehicle``, the same object for the same row values.

    :func:`dlfkit.lifetime.fleet.to_vehicle` with a cache: the paper's classes ("S2" ... "T5")
    become :func:`~dlfkit.paper_truck` with tandems of real axles (walking beams, one contact per
    axle) [A]; other rows get axle groups from their spacings and suspensions by class.

    Parameters
    ----------
    assumptions : TruckAssumptions, optional
        Default :data:`dlfkit.lifetime.fleet.FLEET_ASSUMPTIONS`.
    model : {"planar", "3d"}
        Planar trucks or 3-D trucks on two wheel tracks.
    group_spacing : float
        Axles closer than this form a group [m]. Default 2.0 m [A].
    """

    def __init__(self, assumptions=None, model: str = "planar", group_spacing=None):
        from .fleet import FLEET_ASSUMPTIONS, GROUP_SPACING
        if model not in ("planar", "3d"):
            raise ValueError(f"model must be 'planar' or '3d', got {model!r}")
        self.model = model
        self.assumptions = assumptions if assumptions is not None else FLEET_ASSUMPTIONS
        self.group_spacing = GROUP_SPACING if group_spacing is None else group_spacing
        self._cache = {}

    def __getstate__(self):
        return {**self.__dict__, "_cache": {}}

    def __call__(self, row):
        key = (row["vehicle_class"],) + tuple(
            float(v) for k, v in row.items() if k.startswith(("spacing_", "weight_"))
            and v == v)
        hit = self._cache.get(key)
        if hit is None:
            from .fleet import to_vehicle
            if len(self._cache) > 4096:
                self._cache.clear()
            hit = self._cache[key] = to_vehicle(row, self.assumptions, model=self.model,
                                                group_spacing=self.group_spacing)
        return hit


class RowForces:
    """``traffic row -> MovingForce``: the row's axle weights as constant moving loads.

    No vehicle dynamics and no interaction, each axle on two wheels ``track_width`` apart:
    the textbook check of a lifetime run (its dynamics are the bridge's alone, and events
    superpose exactly).

    Parameters
    ----------
    track_width : float
        Left to right wheel [m]. Default 6 ft, as the static influence lines [A].
    """

    model = "planar"

    def __init__(self, track_width: float = DEFAULT_TRACK_WIDTH):
        self.track_width = float(track_width)

    def __call__(self, row):
        from ..vehicles.models import MovingForce
        n = int(row["n_axles"])
        loads = [float(row[f"weight_{i}"]) for i in range(1, n + 1)]
        spacings = [float(row[f"spacing_{i}"]) for i in range(1, n)]
        return MovingForce(tuple(loads), tuple(spacings), track_width=self.track_width)
