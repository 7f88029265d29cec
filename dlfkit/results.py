"""Result of :func:`dlfkit.simulate`: histories, maxima, the DLF and lift-off, per crossing."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

__all__ = ["SimulationResult"]


def _one(a):
    """Drop the batch axis of a batch of one, so a single crossing reads naturally."""
    if a is None:
        return None
    return a[0] if a.shape[0] == 1 else a


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Everything one call of :func:`dlfkit.simulate` computed.

    Arrays named ``*_all`` keep the batch axis first; the plain-named properties drop it for a
    batch of one. Deflections are downward positive [m], forces [N], times [s], positions [m].

    Attributes
    ----------
    t : numpy.ndarray
        Time grid [s], ``(n_t,)``.
    front_axle_position : numpy.ndarray
        Front axle position from the left support [m], ``(n_t,)``.
    axle_offsets : numpy.ndarray
        Axle-group offsets behind the front axle [m], ``(B, n_axles)``.
    midspan_deflection_all, midspan_static_all : numpy.ndarray or None
        Dynamic and static midspan deflection [m], ``(B, n_t)`` (None without history).
    contact_force_all : numpy.ndarray or None
        Load of each axle group on the road or deck [N], ``(B, n_t, n_axles)``.
    vehicle_displacement_all : numpy.ndarray or None
        Vehicle DOFs from static equilibrium, upward [m], ``(B, n_t, n_dof)``.
    leaf_friction_force_all : numpy.ndarray or None
        Friction part ``h`` of each leaf-spring force [N], ``(B, n_t, n_leaf)``.
    max_dynamic, max_static : numpy.ndarray
        Maximum dynamic and static midspan deflection [m], ``(B,)``.
    lift_off_time : numpy.ndarray
        First time each axle group's contact force reached zero [s], NaN if never, ``(B, n_axles)``.
    min_contact_force : numpy.ndarray
        Smallest contact force of each axle group [N], ``(B, n_axles)``.
    static_loads : numpy.ndarray
        Static axle-group loads [N], ``(B, n_axles)``.
    """

    t: np.ndarray
    front_axle_position: np.ndarray
    axle_offsets: np.ndarray
    midspan_deflection_all: np.ndarray | None
    midspan_static_all: np.ndarray | None
    contact_force_all: np.ndarray | None
    vehicle_displacement_all: np.ndarray | None
    leaf_friction_force_all: np.ndarray | None
    max_dynamic: np.ndarray
    max_static: np.ndarray
    lift_off_time: np.ndarray
    min_contact_force: np.ndarray
    static_loads: np.ndarray
    dof_names: tuple
    kind: str
    speed: float
    dt: float
    approach_length: float
    free_vibration: float
    n_modes: int
    span: float

    # ------------------------------------------------------------ the headline numbers
    @property
    def batch_size(self) -> int:
        """Number of crossings."""
        return self.max_dynamic.shape[0]

    @property
    def dlf_all(self) -> np.ndarray:
        """Dynamic load factor of each crossing [-], ``(B,)``."""
        return self.max_dynamic / self.max_static

    @property
    def dlf(self):
        """Dynamic load factor, max dynamic / max static midspan deflection [-].

        A float for a single crossing, an array ``(B,)`` for a batch.
        """
        d = self.dlf_all
        return float(d[0]) if d.size == 1 else d

    @property
    def lifted_off(self):
        """Whether any tire lost contact during the crossing (bool or array of bool)."""
        out = np.any(np.isfinite(self.lift_off_time), axis=1)
        return bool(out[0]) if out.size == 1 else out

    # ------------------------------------------------------------ histories
    @property
    def axle_positions(self) -> np.ndarray:
        """Position of each axle group [m], ``(n_t, n_axles)`` or ``(B, n_t, n_axles)``."""
        return _one(self.front_axle_position[None, :, None] - self.axle_offsets[:, None, :])

    @property
    def midspan_deflection(self):
        """Dynamic midspan deflection [m], downward positive."""
        return _one(self._need(self.midspan_deflection_all))

    @property
    def midspan_static(self):
        """Static midspan deflection for the same axle positions [m]."""
        return _one(self._need(self.midspan_static_all))

    @property
    def contact_force(self):
        """Axle-group loads on the road or deck [N]."""
        return _one(self._need(self.contact_force_all))

    @property
    def vehicle_displacement(self):
        """Vehicle DOFs from static equilibrium, upward [m] (names in ``dof_names``)."""
        return _one(self._need(self.vehicle_displacement_all))

    @property
    def leaf_friction_force(self):
        """Friction part of each leaf-spring force [N]."""
        return _one(self._need(self.leaf_friction_force_all))

    @staticmethod
    def _need(a):
        if a is None:
            raise AttributeError("this result was computed with history=False; rerun "
                                 "simulate(..., history=True) for time histories")
        return a

    def static_loads_of(self, i: int) -> np.ndarray:
        """Static axle-group loads of crossing ``i`` [N].

        Parameters
        ----------
        i : int
            Crossing index in the batch.
        """
        return self.static_loads[i]

    # ------------------------------------------------------------ tables
    def to_frame(self) -> pd.DataFrame:
        """One row per crossing: maxima [m], DLF [-], lift-off flag and time [s]."""
        first = np.nanmin(np.where(np.isfinite(self.lift_off_time), self.lift_off_time, np.inf),
                          axis=1)
        return pd.DataFrame({
            "max_dynamic_m": self.max_dynamic,
            "max_static_m": self.max_static,
            "dlf": self.dlf_all,
            "lift_off": np.any(np.isfinite(self.lift_off_time), axis=1),
            "first_lift_off_s": np.where(np.isfinite(first), first, np.nan),
            "gross_weight_n": self.static_loads.sum(axis=1),
        })

    def history_frame(self, i: int = 0) -> pd.DataFrame:
        """Time history of crossing ``i``: time, front axle position, deflections, forces.

        Parameters
        ----------
        i : int
            Crossing index in the batch.
        """
        cols = {"t_s": self.t, "front_axle_position_m": self.front_axle_position,
                "midspan_deflection_m": self._need(self.midspan_deflection_all)[i],
                "midspan_static_m": self.midspan_static_all[i]}
        for k in range(self.contact_force_all.shape[2]):
            cols[f"contact_force_{k}_n"] = self.contact_force_all[i, :, k]
        for j, name in enumerate(self.dof_names):
            cols[f"{name}_m"] = self.vehicle_displacement_all[i, :, j]
        return pd.DataFrame(cols)
