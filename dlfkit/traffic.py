"""What crosses the bridge in a Monte Carlo run: vehicle families and two-truck events.

* :class:`VehicleFamily` - any vehicle factory (gross weight -> vehicle) with its gross-weight
  distribution (normal truncated at a minimum and maximum), e.g. a user's own 6-axle truck;
  :func:`paper_family` gives the paper's S2 ... T5 with Table 2's weights.
* :class:`TwoTruckTraffic` - a following truck behind each crossing: its type from Table 1's
  mix, its weight from its own Table 2 row, the clear gap between the two from a truncated
  exponential [A]. :func:`dlfkit.dlf_spectrum` runs each such event on the same deck as the
  single-truck crossing and reports its DLF beside it.

Every draw of an event comes from ``SeedSequence(seed, spawn_key=(3, i, j))`` of its crossing,
so events, like the crossings, are the same whatever the batch size and the executor.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import _validate as V
from .data import load_table
from .units import KIP
from .vehicles.models import Convoy
from .vehicles.paper_trucks import PAPER_TRUCKS, TruckAssumptions, paper_truck

__all__ = ["VehicleFamily", "paper_family", "TwoTruckTraffic", "DEFAULT_GAP_MEAN",
           "DEFAULT_GAP_RANGE", "SideBySideTraffic", "DEFAULT_SIDE_OFFSET_RANGE"]

#: Mean clear gap between a truck and the one following it [m] [A]: about 0.8 s at 55 mph,
#: closely following traffic, the kind that puts two trucks on a span at once.
DEFAULT_GAP_MEAN = 20.0
#: Range of that gap [m] [A].
DEFAULT_GAP_RANGE = (5.0, 60.0)
_KEY_TRAFFIC = 3


@dataclass(frozen=True)
class _PaperFactory:
    """``gross_weight -> paper_truck(name, gross_weight, assumptions)`` (picklable)."""

    name: str
    assumptions: TruckAssumptions

    def __call__(self, gross_weight):
        return paper_truck(self.name, gross_weight, self.assumptions)


@dataclass(frozen=True)
class VehicleFamily:
    """A vehicle type for Monte Carlo: a factory and its gross-weight distribution.

    Parameters
    ----------
    name : str
        Its name in result tables.
    factory : callable
        ``gross_weight [N] -> vehicle`` (any :mod:`dlfkit.vehicles` model; vehicles of one
        family must share their layout). It must pickle to run on a process pool or a cluster
        (a module-level function or class, not a lambda).
    weight_mean, weight_sd : float
        Mean and standard deviation of the gross weight's normal distribution [N].
    weight_min, weight_max : float
        Truncation of that distribution [N], ``0 < min < max``.
    """

    name: str
    factory: Callable
    weight_mean: float
    weight_sd: float
    weight_min: float
    weight_max: float

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise TypeError(f"name must be a non-empty string, got {self.name!r}")
        if not callable(self.factory):
            raise TypeError(f"factory must be callable (gross weight -> vehicle), got "
                            f"{type(self.factory).__name__}")
        V.positive("weight_mean", self.weight_mean, "N")
        V.nonnegative("weight_sd", self.weight_sd, "N")
        lo = V.positive("weight_min", self.weight_min, "N")
        hi = V.positive("weight_max", self.weight_max, "N")
        if hi <= lo:
            raise ValueError(f"weight_max ({hi:g} N) must exceed weight_min ({lo:g} N)")
        mean, sd = float(self.weight_mean), float(self.weight_sd)
        if not _normal_mass(mean, sd, lo, hi) > 0.0:
            # nothing to draw: a sampler would search for ever (issue #19)
            raise ValueError(f"weight_mean {mean:g} N with weight_sd {sd:g} N puts no mass "
                             f"inside [weight_min, weight_max] = [{lo:g}, {hi:g}] N: no weight "
                             f"can be drawn; move weight_mean into the range or widen it")

    def build(self, gross_weight):
        """The vehicle at one gross weight.

        Parameters
        ----------
        gross_weight : float
            Gross weight [N].
        """
        v = self.factory(gross_weight)
        if not hasattr(v, "system"):
            raise TypeError(f"the factory of {self.name!r} must return a dlfkit vehicle, got "
                            f"{type(v).__name__}")
        return v

    @property
    def seed_key(self) -> int:
        """Spawn key of its weight stream: the paper types keep theirs, others a name hash."""
        if self.name in PAPER_TRUCKS and isinstance(self.factory, _PaperFactory):
            return PAPER_TRUCKS.index(self.name)
        return 1000 + zlib.crc32(self.name.encode()) % 1_000_000

    def to_dict(self) -> dict:
        """Its identity for stored parameters (the factory by name)."""
        return {"name": self.name, "factory": getattr(self.factory, "__qualname__",
                                                       type(self.factory).__name__),
                "weight_mean": self.weight_mean, "weight_sd": self.weight_sd,
                "weight_min": self.weight_min, "weight_max": self.weight_max}


def _normal_mass(mean: float, sd: float, lo: float, hi: float) -> float:
    """Share of a normal's mass inside ``[lo, hi]`` [-], on the side that keeps precision."""
    from scipy.special import ndtr
    if sd == 0.0:
        return 1.0 if lo <= mean <= hi else 0.0
    a, b = (lo - mean) / sd, (hi - mean) / sd
    # above the mean, the survival function keeps the digits that 1 - cdf would lose
    return float(ndtr(-a) - ndtr(-b)) if a > 0 else float(ndtr(b) - ndtr(a))


def paper_family(name: str, assumptions: TruckAssumptions | None = None) -> VehicleFamily:
    """The paper's truck type with Table 2's gross-weight distribution.

    Parameters
    ----------
    name : {"S2", "S3", "T4", "T5"}
        Truck type.
    assumptions : TruckAssumptions, optional
        The truck-building choices (default ``TruckAssumptions()``).
    """
    if name not in PAPER_TRUCKS:
        raise ValueError(f"truck must be one of {PAPER_TRUCKS}, got {name!r}")
    row = load_table("gross_weight").loc[name]
    return VehicleFamily(name, _PaperFactory(name, assumptions or TruckAssumptions()),
                         row.mean_kips * KIP, row.sd_kips * KIP, row.min_kips * KIP,
                         row.max_kips * KIP)


#: Range of the longitudinal offset between two trucks side by side (the second truck's
#: front axle behind the first's; negative: ahead) [m] [A: uniform over about a truck length
#: either way, so that both are on a short span together in most events].
DEFAULT_SIDE_OFFSET_RANGE = (-10.0, 10.0)
#: Spawn-key slot of side-by-side events (apart from the two-truck events' _KEY_TRAFFIC).
_KEY_SIDE = 5


@dataclass(frozen=True)
class SideBySideTraffic:
    """Multiple-presence events on a bridge with girders: a second truck in the adjacent lane.

    Each Monte Carlo crossing is run again with a second truck beside it: its type drawn from
    ``mix`` (Table 1 [P]), its weight from its Table 2 row [P], the longitudinal offset of its
    front axle uniform on ``offset_range`` [A], and both trucks' lateral positions drawn from
    the run's ``lateral`` distribution in their own lanes (the second in the lane next to the
    first's, on the side of the deck's axis) [A]. Each event's draws come from its crossing's
    ``SeedSequence``, so events are the same on any executor.

    Parameters
    ----------
    mix : dict, optional
        Second truck type -> frequency of occurrence (any scale); default Table 1 [P].
    offset_range : (float, float)
        Its front axle behind the first's [m] (negative: ahead), uniform. Default
        :data:`DEFAULT_SIDE_OFFSET_RANGE` [A].
    """

    mix: dict | None = None
    offset_range: tuple = DEFAULT_SIDE_OFFSET_RANGE

    def __post_init__(self):
        base = TwoTruckTraffic(mix=self.mix)            # the same checks of the mix
        object.__setattr__(self, "mix", base.mix)
        o = self.offset_range
        if isinstance(o, (str, bytes)) or np.ndim(o) != 1 or len(o) != 2:
            raise TypeError(f"offset_range must be two numbers (low, high) [m], got {o!r}")
        lo = V.as_float("offset_range[0]", o[0], "a distance [m]")
        hi = V.as_float("offset_range[1]", o[1], "a distance [m]")
        if hi < lo or max(abs(lo), abs(hi)) > 100.0:
            raise ValueError(f"offset_range must be (low, high) with low <= high, within "
                             f"+-100 m, got {self.offset_range}")
        object.__setattr__(self, "offset_range", (lo, hi))

    @property
    def longest_offset(self) -> float:
        """The largest distance between the two front axles [m]."""
        return max(abs(v) for v in self.offset_range)

    def other_lane(self, bridge, lane: int) -> int:
        """The lane of the second truck: next to ``lane``, towards the deck's axis.

        Parameters
        ----------
        bridge : Grillage
            The bridge (its lanes).
        lane : int
            The first truck's lane.
        """
        n = len(bridge.lane_centres)
        if n < 2:
            raise ValueError(f"side-by-side events need two lanes; this roadway has {n}")
        centre = bridge.lane_centre(lane)
        return lane + 1 if (centre <= 0 and lane + 1 < n) or lane == 0 else lane - 1

    def draw(self, seed: int, weight_index, profile_index) -> dict:
        """Second truck type, weight [N], offset [m] and a uniform number for its lateral
        position of each crossing ``(i, j)``.

        Parameters
        ----------
        seed : int
            The run's root seed.
        weight_index, profile_index : array_like of int
            The crossings.
        """
        types = list(self.mix)
        p = np.array([self.mix[k] for k in types], float)
        cum = np.cumsum(p / p.sum())
        t2 = load_table("gross_weight")
        from scipy.special import ndtr, ndtri
        lo, hi = self.offset_range
        out = {"side_truck": [], "side_weight_n": [], "side_offset_m": [], "side_u": [],
               "side_seed": []}
        for i, j in zip(np.asarray(weight_index), np.asarray(profile_index)):
            ss = np.random.SeedSequence(seed, spawn_key=(_KEY_SIDE, int(i), int(j)))
            u = np.random.default_rng(ss).random(4)
            k = types[min(int(np.searchsorted(cum, u[0], side="right")), len(types) - 1)]
            row = t2.loc[k]
            a, b = ndtr((row.min_kips - row.mean_kips) / row.sd_kips), \
                ndtr((row.max_kips - row.mean_kips) / row.sd_kips)
            w = (row.mean_kips + row.sd_kips * ndtri(a + u[1] * (b - a))) * KIP
            out["side_truck"].append(k)
            out["side_weight_n"].append(float(w))
            out["side_offset_m"].append(float(lo + u[2] * (hi - lo)))
            out["side_u"].append(float(u[3]))
            out["side_seed"].append(int(ss.generate_state(1)[0]))
        return out

    def convoy(self, first, side_type: str, side_weight: float, offset: float,
               assumptions: TruckAssumptions | None = None):
        """The two trucks of one event and which of them is in the first truck's lane.

        Parameters
        ----------
        first : vehicle model
            The crossing's truck.
        side_type : str
            Paper truck type of the second truck.
        side_weight : float
            Its gross weight [N].
        offset : float
            Its front axle behind the first's [m] (negative: ahead).
        assumptions : TruckAssumptions, optional
            For building the second truck.

        Returns
        -------
        tuple
            The :class:`~dlfkit.vehicles.Convoy` (the leading truck first, lanes 0 and 1
            for the first and the second truck) and whether the first truck leads.
        """
        second = paper_truck(side_type, side_weight, assumptions)
        if offset >= 0:
            return Convoy((first, second), (offset,), lanes=(0, 1)), True
        return Convoy((second, first), (-offset,), lanes=(1, 0)), False

    def to_dict(self) -> dict:
        """Its parameters, for stored results."""
        return {"kind": "side_by_side", "mix": dict(self.mix),
                "offset_range": list(self.offset_range)}


@dataclass(frozen=True)
class TwoTruckTraffic:
    """Two-truck events: a following truck behind each Monte Carlo crossing, same lane.

    Parameters
    ----------
    mix : dict, optional
        Follower type -> frequency of occurrence (any scale); default Table 1 [P].
    gap_mean : float
        Mean clear gap from the leader's last axle to the follower's front axle [m], > 0.
        Default :data:`DEFAULT_GAP_MEAN` [A].
    gap_range : (float, float)
        The gap's exponential distribution truncated to this range [m]. Default
        :data:`DEFAULT_GAP_RANGE` [A].
    """

    mix: dict | None = None
    gap_mean: float = DEFAULT_GAP_MEAN
    gap_range: tuple = DEFAULT_GAP_RANGE

    def __post_init__(self):
        if self.mix is None:
            t1 = load_table("occurrence")["frequency_percent"]
            object.__setattr__(self, "mix", {k: float(t1[k]) for k in PAPER_TRUCKS})
        if not isinstance(self.mix, dict):
            raise TypeError(f"mix must be a dict truck type -> frequency, got {self.mix!r}")
        mix = dict(self.mix)
        bad = set(mix) - set(PAPER_TRUCKS)
        if bad:
            raise ValueError(f"mix names unknown truck types {sorted(bad)}; use {PAPER_TRUCKS}")
        w = np.array([V.nonnegative(f"mix[{k!r}]", v) for k, v in mix.items()])
        if w.sum() <= 0:
            raise ValueError("mix must have a positive total frequency")
        object.__setattr__(self, "mix", mix)
        V.positive("gap_mean", self.gap_mean, "m")
        g = self.gap_range
        if isinstance(g, (str, bytes)) or np.ndim(g) != 1 or len(g) != 2:
            raise TypeError(f"gap_range must be two numbers (low, high) [m], got {g!r}")
        lo, hi = (V.nonnegative("gap_range[0]", self.gap_range[0], "m"),
                  V.positive("gap_range[1]", self.gap_range[1], "m"))
        if hi <= lo:
            raise ValueError(f"gap_range must be (low, high) with high > low, got {self.gap_range}")
        object.__setattr__(self, "gap_range", (lo, hi))

    @property
    def longest_gap(self) -> float:
        """The largest gap drawn [m]."""
        return self.gap_range[1]

    def draw(self, seed: int, weight_index, profile_index) -> dict:
        """Follower type, weight [N] and gap [m] of each crossing ``(i, j)``.

        Parameters
        ----------
        seed : int
            The run's root seed.
        weight_index, profile_index : array_like of int
            The crossings.
        """
        types = list(self.mix)
        p = np.array([self.mix[k] for k in types], float)
        cum = np.cumsum(p / p.sum())
        t2 = load_table("gross_weight")
        from scipy import stats     # here, not at import: scipy.stats costs ~0.2 s to import
        lo, hi = self.gap_range
        e_lo, e_hi = np.exp(-lo / self.gap_mean), np.exp(-hi / self.gap_mean)
        out = {"follower_truck": [], "follower_weight_n": [], "gap_m": []}
        for i, j in zip(np.asarray(weight_index), np.asarray(profile_index)):
            u = np.random.default_rng(np.random.SeedSequence(
                seed, spawn_key=(_KEY_TRAFFIC, int(i), int(j)))).random(3)
            k = types[min(int(np.searchsorted(cum, u[0], side="right")), len(types) - 1)]
            row = t2.loc[k]
            a, b = ((row.min_kips - row.mean_kips) / row.sd_kips,
                    (row.max_kips - row.mean_kips) / row.sd_kips)
            w = stats.truncnorm.ppf(u[1], a, b, loc=row.mean_kips, scale=row.sd_kips) * KIP
            if e_lo > 1e-300:
                gap = -self.gap_mean * np.log(e_lo - u[2] * (e_lo - e_hi))
            else:   # exp(-lo / mean) underflows: the same inverse CDF, measured from lo
                gap = lo - self.gap_mean * np.log1p(
                    -u[2] * -np.expm1(-(hi - lo) / self.gap_mean))
            out["follower_truck"].append(k)
            out["follower_weight_n"].append(float(w))
            out["gap_m"].append(float(gap))
        return out

    def convoy(self, leader, follower_type: str, follower_weight: float, gap: float,
               assumptions: TruckAssumptions | None = None) -> Convoy:
        """The two trucks of one event.

        Parameters
        ----------
        leader : vehicle model
            The crossing's truck.
        follower_type : str
            Paper truck type of the follower.
        follower_weight : float
            Its gross weight [N].
        gap : float
            Clear gap from the leader's last axle to the follower's front axle [m].
        assumptions : TruckAssumptions, optional
            For building the follower.
        """
        follower = paper_truck(follower_type, follower_weight, assumptions)
        return Convoy((leader, follower), (leader.length + gap,))

    def to_dict(self) -> dict:
        """Its parameters, for stored results."""
        return {"mix": dict(self.mix), "gap_mean": self.gap_mean,
                "gap_range": list(self.gap_range)}
