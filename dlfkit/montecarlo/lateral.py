"""Where trucks drive across the deck in a Monte Carlo run: :class:`LateralPosition`.

On a bridge with girders (:class:`dlfkit.bridges.Grillage`) the girder a truck loads most
depends on where across the deck it drives. ``dlf_spectrum(..., lateral=...)`` takes

* ``LateralPosition.fixed(y)`` - every truck's centre line at ``y`` [m from the bridge axis];
* ``LateralPosition.lane(i)`` - every truck centred in lane ``i``;
* ``LateralPosition.wander(i, sd)`` - centred in lane ``i`` plus a normal wander of standard
  deviation ``sd`` [A: 0.25 m, the order of the lateral wander of trucks measured on highways
  (docs/model.md §9.7)], truncated so both wheels stay inside the lane.

Each crossing's position comes from its own seed (the crossing's profile seed with a key of its
own), so a spectrum is the same whatever its batches and executor.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate as V

__all__ = ["LateralPosition", "DEFAULT_WANDER_SD", "lateral_positions"]

#: Standard deviation of a truck's lateral wander about its lane centre [m] [A].
DEFAULT_WANDER_SD = 0.25
#: Key that separates the wander stream from the profile stream of the same seed.
_KEY_WANDER = 0x1A7E


@dataclass(frozen=True)
class LateralPosition:
    """A distribution of the vehicle's centre line across the deck (see the module docstring).

    Parameters
    ----------
    kind : {"fixed", "lane", "wander"}
        Which distribution.
    y : float
        ``fixed``: the centre line [m across, from the bridge axis]. Default 0.
    lane : int
        ``lane`` and ``wander``: the lane index (0 on the side of girder 0). Default 0.
    sd : float
        ``wander``: standard deviation of the wander [m], > 0. Default 0.25 m [A].
    """

    kind: str = "fixed"
    y: float = 0.0
    lane: int = 0
    sd: float = DEFAULT_WANDER_SD

    def __post_init__(self):
        if self.kind not in ("fixed", "lane", "wander"):
            raise ValueError(f"kind must be 'fixed', 'lane' or 'wander', got {self.kind!r}")
        object.__setattr__(self, "y", V.as_float("y", self.y, "a position across [m]"))
        object.__setattr__(self, "lane", V.integer("lane", self.lane, 0, 100))
        object.__setattr__(self, "sd", V.positive("sd", self.sd, "m"))

    @classmethod
    def fixed(cls, y: float = 0.0) -> "LateralPosition":
        """Every vehicle's centre line at ``y``.

        Parameters
        ----------
        y : float
            Centre line [m across, from the bridge axis].
        """
        return cls("fixed", y=y)

    @classmethod
    def in_lane(cls, lane: int = 0) -> "LateralPosition":
        """Every vehicle centred in lane ``lane``.

        Parameters
        ----------
        lane : int
            Lane index, 0 first.
        """
        return cls("lane", lane=lane)

    @classmethod
    def wander(cls, lane: int = 0, sd: float = DEFAULT_WANDER_SD) -> "LateralPosition":
        """Centred in lane ``lane`` with a normal wander of standard deviation ``sd``, truncated
        to keep the wheels in the lane.

        Parameters
        ----------
        lane : int
            Lane index, 0 first.
        sd : float
            Standard deviation [m], > 0. Default 0.25 m [A].
        """
        return cls("wander", lane=lane, sd=sd)

    def to_dict(self) -> dict:
        """The fields, for a run's parameters."""
        return {"kind": self.kind, "y": self.y, "lane": self.lane, "sd": self.sd}

    def check(self, bridge, track_width: float) -> None:
        """Raise ValueError if the position puts a wheel off the roadway or the lane is absent.

        Parameters
        ----------
        bridge : Grillage
            The bridge.
        track_width : float
            The vehicle's track width [m].
        """
        if not hasattr(bridge, "lane_centres"):
            raise ValueError("lateral needs a bridge with girders (dlfkit.bridges.Grillage); "
                             f"this {type(bridge).__name__} is one beam")
        if self.kind == "fixed":
            bridge.check_wheels([self.y - track_width / 2, self.y + track_width / 2], "lateral")
            return
        c = bridge.lane_centre(self.lane)
        if track_width > bridge.lane_width:
            raise ValueError(f"lateral: a {track_width:g} m track does not fit a "
                             f"{bridge.lane_width:g} m lane")
        bridge.check_wheels([c - track_width / 2, c + track_width / 2], "lateral")

    def sample(self, bridge, track_width: float, seeds) -> np.ndarray:
        """Centre line of each crossing [m across], one per seed.

        Parameters
        ----------
        bridge : Grillage
            The bridge (its lanes).
        track_width : float
            The vehicle's track width [m].
        seeds : sequence of int
            One seed per crossing (its profile seed).
        """
        seeds = np.asarray(seeds, dtype=np.int64).ravel()
        if self.kind == "fixed":
            return np.full(seeds.size, self.y)
        c = bridge.lane_centre(self.lane)
        if self.kind == "lane":
            return np.full(seeds.size, c)
        from scipy.special import ndtr, ndtri
        room = 0.5 * (bridge.lane_width - track_width)      # wheels stay in the lane
        lo, hi = ndtr(-room / self.sd), ndtr(room / self.sd)
        u = np.array([np.random.default_rng(np.random.SeedSequence(
            int(s), spawn_key=(_KEY_WANDER,))).random() for s in seeds])
        # inverse CDF of the truncated normal: exact, and it terminates whatever the mass
        z = ndtri(lo + u * (hi - lo)) if hi > lo else np.zeros(seeds.size)
        return c + self.sd * np.clip(z, -room / self.sd, room / self.sd)


def lateral_positions(lateral) -> "LateralPosition | None":
    """``lateral=`` as given to :func:`dlf_spectrum`: None, a number (fixed) or a
    :class:`LateralPosition`.

    Parameters
    ----------
    lateral : None, float or LateralPosition
        The lateral position or its distribution.
    """
    if lateral is None or isinstance(lateral, LateralPosition):
        return lateral
    if isinstance(lateral, (int, float, np.integer, np.floating)) and not isinstance(lateral, bool):
        return LateralPosition.fixed(float(lateral))
    raise TypeError("lateral must be None, a position across [m] or a dlfkit.montecarlo."
                    f"LateralPosition, got {type(lateral).__name__}")
