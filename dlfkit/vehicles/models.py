"""Vehicle models: moving forces, a sprung mass, single-unit trucks and tractor-semitrailers.

Every model here is a frozen dataclass of physical parameters in SI units. :meth:`system` turns
it into a :class:`VehicleSystem` - mass, stiffness and damping matrices about static equilibrium,
the contact (tire) elements and the leaf-spring friction elements - which is all that
:func:`dlfkit.simulate` needs, so a user can add a model by writing another ``system()``.

Conventions (docs/model.md §1.2 and §2.2-2.3 [D]): vehicle displacements are increments from static equilibrium
on a flat rigid road, positive upward. Axle group ``k`` runs at ``axle_offsets[k]`` behind the
front axle. Its tire force increment is ``TF_k = k_t (y_k - u_k) + c_t (y_k' - u_k')`` with ``u_k``
the upward elevation of the contact point (road profile minus bridge deflection); the load on the
deck is ``P_k = W_k - TF_k`` with ``W_k`` the static axle-group load, never negative (lift-off).

* :class:`MovingForce` - constant loads, no dynamics (the textbook moving-load problem).
* :class:`SprungMass` - one mass on a spring and damper over a massless wheel (docs/model.md §11.2).
* :class:`RigidTruck` - single-unit truck, Eq 4: body bounce and pitch, two axle groups with hop.
* :class:`TractorTrailer` - Eqs 5-7: tractor and semitrailer joined at the fifth wheel, 6 DOF.
* :func:`paper_truck` - the paper's S2, S3, T4, T5 built from Tables 2-3 (see its docstring for
  every assumption and its default).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import _validate as V
from ..units import G
from .suspension import LeafSpring, LinearSuspension
from .system import VehicleSystem

__all__ = ["MovingForce", "SprungMass", "RigidTruck", "TractorTrailer"]


def _suspension_matrices(n, body, axle, suspensions, tire_k, tire_c):
    """Assemble K, C of suspensions between body[i] and axle[i] DOFs plus tires on axle DOFs."""
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    leaf = []
    for i, (b, a, s) in enumerate(zip(body, axle, suspensions)):
        d = np.zeros(n)
        d[a], d[b] = 1.0, -1.0          # compression = y_axle - y_body
        K += s.stiffness * np.outer(d, d)
        C += s.damping * np.outer(d, d)
        if isinstance(s, LeafSpring):
            leaf.append((b, a, s.friction, s.decay_length, s.initial_friction * s.friction))
        K[a, a] += tire_k[i]
        C[a, a] += tire_c[i]
    return K, C, leaf


def _leaf_arrays(leaf):
    if not leaf:
        return dict()
    b, a, fc, beta, h0 = map(np.array, zip(*leaf))
    return dict(leaf_body_dof=b.astype(int), leaf_axle_dof=a.astype(int),
                leaf_friction=fc.astype(float), leaf_decay_length=beta.astype(float),
                leaf_initial=h0.astype(float))


def _check_suspension(name, s):
    if not isinstance(s, (LinearSuspension, LeafSpring)):
        raise TypeError(f"{name} must be LinearSuspension or LeafSpring, got {type(s).__name__}")
    return s


def _tuple_of(name, values, n, check):
    vals = tuple(values) if np.ndim(values) else (values,) * n
    if len(vals) != n:
        raise ValueError(f"{name} needs {n} values (one per axle group), got {len(vals)}")
    return tuple(check(f"{name}[{i}]", v) for i, v in enumerate(vals))


class _Vehicle:
    """Shared read-outs of every vehicle model (each defines ``system()``)."""

    def system(self) -> VehicleSystem:  # pragma: no cover - every model overrides it
        raise NotImplementedError

    @property
    def static_axle_loads(self) -> np.ndarray:
        """Static load of each axle group on a level road [N]."""
        return self.system().static_loads

    @property
    def axle_offsets(self) -> np.ndarray:
        """Distance of each axle group behind the front axle [m]."""
        return self.system().axle_offsets

    @property
    def gross_weight(self) -> float:
        """Total weight [N]."""
        return float(self.static_axle_loads.sum())

    @property
    def length(self) -> float:
        """Front to last axle group [m]."""
        return float(self.axle_offsets.max())

    def natural_frequencies(self, leaf: str = "envelope") -> np.ndarray:
        """Linearized natural frequencies on a rigid road [Hz] (see VehicleSystem)."""
        return self.system().natural_frequencies(leaf)

    def to_frame(self) -> pd.DataFrame:
        """One row per axle group: offset [m], static load [N], tire stiffness [N/m]."""
        s = self.system()
        return pd.DataFrame({"axle_offset_m": s.axle_offsets, "static_load_n": s.static_loads,
                             "tire_stiffness_n_m": s.tire_stiffness,
                             "tire_damping_n_s_m": s.tire_damping})


# ---------------------------------------------------------------------------------------------
# Models
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class MovingForce(_Vehicle):
    """Constant point loads moving at constant speed (no vehicle dynamics, no interaction).

    Parameters
    ----------
    loads : sequence of float
        Axle loads, front first [N], each > 0.
    axle_spacings : sequence of float
        Distances between consecutive axles [m], ``len(loads) - 1`` values > 0.
    """

    loads: tuple
    axle_spacings: tuple = ()

    def __post_init__(self):
        loads = V.finite_array("loads", self.loads, ndim=(0, 1)).ravel()
        if loads.size == 0 or np.any(loads <= 0):
            raise ValueError("loads must be one or more values > 0 N")
        sp = V.finite_array("axle_spacings", self.axle_spacings, ndim=(0, 1)).ravel()
        if sp.size != loads.size - 1 or np.any(sp <= 0):
            raise ValueError(f"axle_spacings must be {loads.size - 1} values > 0 m")
        object.__setattr__(self, "loads", tuple(loads.tolist()))
        object.__setattr__(self, "axle_spacings", tuple(sp.tolist()))

    def system(self) -> VehicleSystem:
        """Compile to a :class:`VehicleSystem` without degrees of freedom."""
        n = len(self.loads)
        z = np.zeros((0, 0))
        return VehicleSystem(
            kind="MovingForce", dof_names=(), mass=z, stiffness=z, damping=z,
            contact_dof=np.full(n, -1), axle_offsets=np.concatenate([[0.0],
                                                                     np.cumsum(self.axle_spacings)]),
            static_loads=np.array(self.loads), tire_stiffness=np.zeros(n),
            tire_damping=np.zeros(n))


@dataclass(frozen=True)
class SprungMass(_Vehicle):
    """A mass on a spring and damper riding on a massless wheel (Biggs / Yang & Yau benchmark).

    Parameters
    ----------
    mass : float
        Sprung mass [kg], > 0.
    stiffness : float
        Suspension spring [N/m], > 0.
    damping : float
        Suspension damper [N s/m], >= 0. Default 0.
    """

    mass: float
    stiffness: float
    damping: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "mass", V.positive("mass", self.mass, "kg"))
        object.__setattr__(self, "stiffness", V.positive("stiffness", self.stiffness, "N/m"))
        object.__setattr__(self, "damping", V.nonnegative("damping", self.damping, "N s/m"))

    def system(self) -> VehicleSystem:
        """Compile: one DOF whose spring and damper are the contact element."""
        return VehicleSystem(
            kind="SprungMass", dof_names=("mass",), mass=np.array([[self.mass]]),
            stiffness=np.array([[self.stiffness]]), damping=np.array([[self.damping]]),
            contact_dof=np.array([0]), axle_offsets=np.array([0.0]),
            static_loads=np.array([self.mass * G]), tire_stiffness=np.array([self.stiffness]),
            tire_damping=np.array([self.damping]))


@dataclass(frozen=True)
class RigidTruck(_Vehicle):
    """Single-unit truck (paper Eq 4): a rigid body in bounce and pitch on two axle groups.

    Degrees of freedom ``y1, y2`` = body displacement above the front and rear axle group,
    ``y3, y4`` = front and rear axle (unsprung) displacement, all upward.

    Parameters
    ----------
    body_mass : float
        Sprung (body) mass ``m1`` [kg], > 0.
    pitch_inertia : float
        Body pitch inertia about its mass centre ``Iy`` [kg m^2], > 0.
    axle_spacing : float
        Front to rear axle group ``s`` [m], > 0.
    cg_fraction : float
        ``a1``: front axle to body mass centre over ``s`` [-], in (0, 1).
    axle_masses : tuple of 2 float
        Unsprung mass of the front and rear axle group [kg], > 0.
    suspensions : tuple of 2 LinearSuspension or LeafSpring
        Front and rear suspension.
    tire_stiffness : tuple of 2 float
        Tire stiffness of each axle group, all its tires together [N/m], > 0.
    tire_damping : tuple of 2 float
        Tire damping of each group [N s/m], >= 0. Default 0 (the paper's tires are springs).
    """

    body_mass: float
    pitch_inertia: float
    axle_spacing: float
    cg_fraction: float
    axle_masses: tuple
    suspensions: tuple
    tire_stiffness: tuple
    tire_damping: tuple = (0.0, 0.0)

    def __post_init__(self):
        object.__setattr__(self, "body_mass", V.positive("body_mass", self.body_mass, "kg"))
        object.__setattr__(self, "pitch_inertia",
                           V.positive("pitch_inertia", self.pitch_inertia, "kg m^2"))
        object.__setattr__(self, "axle_spacing",
                           V.positive("axle_spacing", self.axle_spacing, "m"))
        object.__setattr__(self, "cg_fraction", V.in_range("cg_fraction", self.cg_fraction,
                                                           0.0, 1.0, lo_open=True, hi_open=True))
        object.__setattr__(self, "axle_masses",
                           _tuple_of("axle_masses", self.axle_masses, 2, V.positive))
        object.__setattr__(self, "suspensions",
                           _tuple_of("suspensions", self.suspensions, 2, _check_suspension))
        object.__setattr__(self, "tire_stiffness",
                           _tuple_of("tire_stiffness", self.tire_stiffness, 2, V.positive))
        object.__setattr__(self, "tire_damping",
                           _tuple_of("tire_damping", self.tire_damping, 2, V.nonnegative))

    def body_mass_matrix(self) -> np.ndarray:
        """Body mass matrix in ``(y1, y2)`` (docs/model.md §2.2, symmetric form of Eq 4) [kg]."""
        a1 = self.cg_fraction
        # Body mass centre yc = a2 y1 + a1 y2 and pitch theta = (y1 - y2)/s; kinetic energy
        # m yc'^2/2 + I theta'^2/2 gives the matrix through these two Jacobian rows.
        jc = np.array([1.0 - a1, a1])
        jt = np.array([1.0, -1.0]) / self.axle_spacing
        return self.body_mass * np.outer(jc, jc) + self.pitch_inertia * np.outer(jt, jt)

    def system(self) -> VehicleSystem:
        """Compile to a :class:`VehicleSystem` with DOFs ``(y1, y2, y3, y4)``."""
        M = np.zeros((4, 4))
        M[:2, :2] = self.body_mass_matrix()
        M[2, 2], M[3, 3] = self.axle_masses
        K, C, leaf = _suspension_matrices(4, (0, 1), (2, 3), self.suspensions,
                                          self.tire_stiffness, self.tire_damping)
        a1 = self.cg_fraction
        sprung = self.body_mass * G * np.array([1.0 - a1, a1])
        return VehicleSystem(
            kind="RigidTruck", dof_names=("body_front", "body_rear", "axle_front", "axle_rear"),
            mass=M, stiffness=K, damping=C, contact_dof=np.array([2, 3]),
            axle_offsets=np.array([0.0, self.axle_spacing]),
            static_loads=sprung + G * np.array(self.axle_masses),
            tire_stiffness=np.array(self.tire_stiffness),
            tire_damping=np.array(self.tire_damping), **_leaf_arrays(leaf))


@dataclass(frozen=True)
class TractorTrailer(_Vehicle):
    """Tractor-semitrailer (paper Eqs 5-7): two rigid bodies joined at the fifth wheel.

    Degrees of freedom ``y1, y2`` = tractor body above the front and drive axle group,
    ``y3`` = trailer body above the trailer axle group, ``y4, y5, y6`` = front, drive and trailer
    axle displacements, all upward. The fifth wheel is a pin (no relative vertical motion).

    Parameters
    ----------
    tractor_mass, trailer_mass : float
        Sprung masses ``m1``, ``m2`` [kg], > 0.
    tractor_inertia, trailer_inertia : float
        Pitch inertias ``I1``, ``I2`` about each body's mass centre [kg m^2], > 0.
    tractor_wheelbase : float
        ``s1``: front to drive axle group [m], > 0.
    trailer_wheelbase : float
        ``s2``: kingpin (fifth wheel) to trailer axle group [m], > 0.
    tractor_cg_fraction : float
        ``a1``: front axle to tractor mass centre over ``s1`` [-], in (0, 1).
    fifth_wheel_fraction : float
        ``a3``: front axle to fifth wheel over ``s1`` [-], in (0, 1.5], != a1.
    trailer_cg_fraction : float
        ``a5``: kingpin to trailer mass centre over ``s2`` [-], in (0, 1).
    axle_masses : tuple of 3 float
        Unsprung mass of the front, drive and trailer axle group [kg], > 0.
    suspensions : tuple of 3 LinearSuspension or LeafSpring
        Front, drive, trailer suspension.
    tire_stiffness : tuple of 3 float
        Tire stiffness per axle group, all its tires [N/m], > 0.
    tire_damping : tuple of 3 float
        Tire damping per group [N s/m], >= 0. Default 0.
    """

    tractor_mass: float
    trailer_mass: float
    tractor_inertia: float
    trailer_inertia: float
    tractor_wheelbase: float
    trailer_wheelbase: float
    tractor_cg_fraction: float
    fifth_wheel_fraction: float
    trailer_cg_fraction: float
    axle_masses: tuple
    suspensions: tuple
    tire_stiffness: tuple
    tire_damping: tuple = (0.0, 0.0, 0.0)

    def __post_init__(self):
        for name, unit in (("tractor_mass", "kg"), ("trailer_mass", "kg"),
                           ("tractor_inertia", "kg m^2"), ("trailer_inertia", "kg m^2"),
                           ("tractor_wheelbase", "m"), ("trailer_wheelbase", "m")):
            object.__setattr__(self, name, V.positive(name, getattr(self, name), unit))
        for name in ("tractor_cg_fraction", "trailer_cg_fraction"):
            object.__setattr__(self, name, V.in_range(name, getattr(self, name), 0.0, 1.0,
                                                      lo_open=True, hi_open=True))
        a3 = V.in_range("fifth_wheel_fraction", self.fifth_wheel_fraction, 0.0, 1.5,
                        lo_open=True)
        if abs(a3 - self.tractor_cg_fraction) < 1e-9:
            raise ValueError("fifth_wheel_fraction must differ from tractor_cg_fraction")
        object.__setattr__(self, "fifth_wheel_fraction", a3)
        object.__setattr__(self, "axle_masses",
                           _tuple_of("axle_masses", self.axle_masses, 3, V.positive))
        object.__setattr__(self, "suspensions",
                           _tuple_of("suspensions", self.suspensions, 3, _check_suspension))
        object.__setattr__(self, "tire_stiffness",
                           _tuple_of("tire_stiffness", self.tire_stiffness, 3, V.positive))
        object.__setattr__(self, "tire_damping",
                           _tuple_of("tire_damping", self.tire_damping, 3, V.nonnegative))

    def body_mass_matrix(self) -> np.ndarray:
        """Body mass matrix in ``(y1, y2, y3)`` (Eq 7's c1..c6) [kg]."""
        a1, a3, a5 = self.tractor_cg_fraction, self.fifth_wheel_fraction, self.trailer_cg_fraction
        s1, s2 = self.tractor_wheelbase, self.trailer_wheelbase
        a2, a4, a6 = 1.0 - a1, 1.0 - a3, 1.0 - a5
        # Eq 6 as Jacobian rows: yc1 = a2 y1 + a1 y2, theta1 = (y1 - y2)/s1, kingpin
        # yk = a4 y1 + a3 y2, yc2 = a5 y3 + a6 yk, theta2 = (yk - y3)/s2.
        j_c1 = np.array([a2, a1, 0.0])
        j_t1 = np.array([1.0, -1.0, 0.0]) / s1
        j_k = np.array([a4, a3, 0.0])
        j_c2 = a6 * j_k + np.array([0.0, 0.0, a5])
        j_t2 = (j_k - np.array([0.0, 0.0, 1.0])) / s2
        return (self.tractor_mass * np.outer(j_c1, j_c1)
                + self.tractor_inertia * np.outer(j_t1, j_t1)
                + self.trailer_mass * np.outer(j_c2, j_c2)
                + self.trailer_inertia * np.outer(j_t2, j_t2))

    @property
    def kingpin_load(self) -> float:
        """Static fifth-wheel load ``P0 = m2 g a6`` [N]."""
        return self.trailer_mass * G * (1.0 - self.trailer_cg_fraction)

    def system(self) -> VehicleSystem:
        """Compile to a :class:`VehicleSystem` with DOFs ``(y1, ..., y6)``."""
        M = np.zeros((6, 6))
        M[:3, :3] = self.body_mass_matrix()
        M[3, 3], M[4, 4], M[5, 5] = self.axle_masses
        K, C, leaf = _suspension_matrices(6, (0, 1, 2), (3, 4, 5), self.suspensions,
                                          self.tire_stiffness, self.tire_damping)
        a1, a3, a5 = self.tractor_cg_fraction, self.fifth_wheel_fraction, self.trailer_cg_fraction
        p0 = self.kingpin_load
        w1 = self.tractor_mass * G
        sprung = np.array([w1 * (1 - a1) + p0 * (1 - a3), w1 * a1 + p0 * a3,
                           self.trailer_mass * G * a5])
        s1 = self.tractor_wheelbase
        return VehicleSystem(
            kind="TractorTrailer",
            dof_names=("tractor_front", "tractor_rear", "trailer", "axle_front", "axle_drive",
                       "axle_trailer"),
            mass=M, stiffness=K, damping=C, contact_dof=np.array([3, 4, 5]),
            axle_offsets=np.array([0.0, s1, a3 * s1 + self.trailer_wheelbase]),
            static_loads=sprung + G * np.array(self.axle_masses),
            tire_stiffness=np.array(self.tire_stiffness),
            tire_damping=np.array(self.tire_damping), **_leaf_arrays(leaf))
