"""The compiled form of a vehicle: :class:`VehicleSystem`, all that :func:`dlfkit.simulate` needs.

Every vehicle model's ``system()`` returns one: mass, stiffness and damping matrices about static
equilibrium, the contact (tire) elements and the leaf-spring friction elements. A new vehicle
model is a new ``system()`` (README, "Extending dlfkit").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["VehicleSystem"]


@dataclass(frozen=True, eq=False)
class VehicleSystem:
    """Linear matrices about static equilibrium plus contact and leaf-friction elements.

    Attributes
    ----------
    kind : str
        Model class name; vehicles of one kind share the layout below and can run in one batch.
    dof_names : tuple of str
        Names of the ``n`` degrees of freedom (may be empty: a moving force has none).
    mass, stiffness, damping : numpy.ndarray
        ``(n, n)`` matrices [kg], [N/m], [N s/m]; stiffness includes the tires on rigid ground
        and the leaf-spring envelope rates.
    contact_dof : numpy.ndarray of int
        DOF index carrying each tire, ``-1`` for a force without dynamics.
    axle_offsets : numpy.ndarray
        Distance of each axle group behind the front axle [m].
    static_loads : numpy.ndarray
        Static load ``W_k`` of each axle group on the road [N].
    tire_stiffness, tire_damping : numpy.ndarray
        Per axle group [N/m], [N s/m].
    leaf_body_dof, leaf_axle_dof : numpy.ndarray of int
        DOFs joined by each leaf spring (the friction element acts between them).
    leaf_friction, leaf_decay_length, leaf_initial : numpy.ndarray
        ``F_c`` [N], ``beta`` [m] and start state ``h0`` [N] of each leaf spring.
    """

    kind: str
    dof_names: tuple
    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    contact_dof: np.ndarray
    axle_offsets: np.ndarray
    static_loads: np.ndarray
    tire_stiffness: np.ndarray
    tire_damping: np.ndarray
    leaf_body_dof: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    leaf_axle_dof: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    leaf_friction: np.ndarray = field(default_factory=lambda: np.zeros(0))
    leaf_decay_length: np.ndarray = field(default_factory=lambda: np.ones(0))
    leaf_initial: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom."""
        return len(self.dof_names)

    @property
    def n_contacts(self) -> int:
        """Number of axle groups (contact points)."""
        return self.static_loads.size

    @property
    def n_leaf(self) -> int:
        """Number of leaf springs."""
        return self.leaf_friction.size

    def layout(self) -> tuple:
        """What must agree for two systems to run in one batch."""
        return (self.kind, self.dof_names, tuple(self.contact_dof), tuple(self.leaf_body_dof),
                tuple(self.leaf_axle_dof))

    def small_amplitude_stiffness(self) -> np.ndarray:
        """Stiffness with every leaf spring locked up (``K + F_c / beta``) [N/m]."""
        K = self.stiffness.copy()
        for b, a, fc, beta in zip(self.leaf_body_dof, self.leaf_axle_dof, self.leaf_friction,
                                  self.leaf_decay_length):
            d = np.zeros(self.n_dof)
            d[a], d[b] = 1.0, -1.0
            K += (fc / beta) * np.outer(d, d)
        return K

    def natural_frequencies(self, leaf: str = "envelope") -> np.ndarray:
        """Undamped natural frequencies of the vehicle on a rigid road [Hz], ascending.

        Parameters
        ----------
        leaf : {"envelope", "lockup"}
            Leaf springs at their envelope rate ``K`` (large strokes) or locked up at
            ``K + F_c / beta`` (small strokes).
        """
        if self.n_dof == 0:
            return np.zeros(0)
        if leaf not in ("envelope", "lockup"):
            raise ValueError(f"leaf must be 'envelope' or 'lockup', got {leaf!r}")
        K = self.stiffness if leaf == "envelope" else self.small_amplitude_stiffness()
        w2 = np.linalg.eigvals(np.linalg.solve(self.mass, K)).real
        return np.sort(np.sqrt(np.maximum(w2, 0.0))) / (2.0 * np.pi)
