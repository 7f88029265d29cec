"""Truck suspensions: a linear spring with viscous damper, and Fancher's multi-leaf spring.

Leaf spring (Fancher et al. 1980, SAE 800905; paper p. 85; docs/model.md §2.5 [R]). With ``delta`` the
spring compression (axle minus body displacement, positive compressing) and ``F`` the spring force
increment over its static value, the force lies between an upper (loading) envelope
``K delta + F_c`` and a lower (unloading) envelope ``K delta - F_c`` and moves exponentially
towards the envelope of the current direction with decay length ``beta``::

    F_i = F_env(delta_i) + [F_{i-1} - F_env(delta_{i-1})] exp(-|delta_i - delta_{i-1}| / beta)

dlfkit writes ``F = K delta + h`` and integrates the equivalent rate-independent ODE for the
friction part ``h`` (exact for linear parallel envelopes):

    dh/dt = |d delta/dt| (F_c sign(d delta/dt) - h) / beta,     |h| <= F_c

Large strokes (>> beta) give Coulomb friction of half-width ``F_c``; small strokes (<< beta) lock
the spring to ``K + F_c/beta``; nothing depends on the rate of motion ("frequency independent over
0-15 Hz" [P, quoting Fancher]).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate as V

__all__ = ["LinearSuspension", "LeafSpring", "leaf_spring_loop", "leaf_spring_update"]


@dataclass(frozen=True)
class LinearSuspension:
    """A linear suspension spring with an optional parallel viscous damper.

    Parameters
    ----------
    stiffness : float
        Spring rate of the whole axle group [N/m], > 0.
    damping : float
        Viscous damping coefficient [N s/m], >= 0. Default 0.
    """

    stiffness: float
    damping: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "stiffness", V.positive("stiffness", self.stiffness, "N/m"))
        object.__setattr__(self, "damping", V.nonnegative("damping", self.damping, "N s/m"))

    @property
    def small_amplitude_stiffness(self) -> float:
        """Stiffness seen by small motions [N/m] (the spring rate)."""
        return self.stiffness


@dataclass(frozen=True)
class LeafSpring:
    """Fancher's multi-leaf spring: linear envelopes, a friction band and a decay length.

    Parameters
    ----------
    rate : float
        Slope ``K`` of both envelopes, the spring rate of the axle group [N/m], > 0.
    friction : float
        Half-width ``F_c`` of the friction band between the envelopes [N], >= 0.
    decay_length : float
        ``beta``, the travel over which the force closes 1/e of its gap to the envelope [m], > 0.
    initial_friction : float
        Start state ``h0 / F_c`` in [-1, 1]: 0 starts on the mid-line between the envelopes
        (docs/model.md §2.5 [A]), +1 on the loading envelope, -1 on the unloading one. Default 0.
    shock_damping : float
        A viscous shock absorber in parallel with the leaves [N s/m], >= 0. Default 0 (the
        paper's suspensions are leaf springs alone).
    """

    rate: float
    friction: float
    decay_length: float
    initial_friction: float = 0.0
    shock_damping: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "rate", V.positive("rate", self.rate, "N/m"))
        object.__setattr__(self, "shock_damping",
                           V.nonnegative("shock_damping", self.shock_damping, "N s/m"))
        object.__setattr__(self, "friction", V.nonnegative("friction", self.friction, "N"))
        object.__setattr__(self, "decay_length",
                           V.positive("decay_length", self.decay_length, "m"))
        object.__setattr__(self, "initial_friction",
                           V.in_range("initial_friction", self.initial_friction, -1.0, 1.0))

    @property
    def stiffness(self) -> float:
        """Envelope rate ``K`` [N/m]: the stiffness of large motions about the friction band."""
        return self.rate

    @property
    def damping(self) -> float:
        """Viscous damping [N s/m]: the shock absorber, if any (the leaves dissipate by friction)."""
        return self.shock_damping

    @property
    def small_amplitude_stiffness(self) -> float:
        """Lock-up stiffness ``K + F_c / beta`` [N/m] seen by strokes much shorter than beta."""
        return self.rate + self.friction / self.decay_length


def leaf_spring_update(spring: LeafSpring, delta_prev, delta, force_prev):
    """One step of Fancher's exponential map (the discrete form of the leaf-spring law).

    Parameters
    ----------
    spring : LeafSpring
        The spring.
    delta_prev, delta : float or numpy.ndarray
        Compression before and after the step [m].
    force_prev : float or numpy.ndarray
        Force increment before the step [N].

    Returns
    -------
    float or numpy.ndarray
        Force increment after the step [N].
    """
    K, fc, beta = spring.rate, spring.friction, spring.decay_length
    env_sign = np.where(delta > delta_prev, 1.0, -1.0)
    env = K * np.asarray(delta) + env_sign * fc
    env_prev = K * np.asarray(delta_prev) + env_sign * fc
    return env + (force_prev - env_prev) * np.exp(-np.abs(delta - delta_prev) / beta)


def leaf_spring_loop(spring: LeafSpring, compression) -> np.ndarray:
    """Force increments [N] along a prescribed compression history (for hysteresis loops).

    Uses the exponential map of :func:`leaf_spring_update` from ``h0 = initial_friction * F_c``.

    Parameters
    ----------
    spring : LeafSpring
        The spring.
    compression : array_like
        Compression history ``delta`` [m], starting from the static position 0 or anywhere.

    Returns
    -------
    numpy.ndarray
        Force increment at each sample [N].
    """
    d = V.finite_array("compression", compression, ndim=(1,))
    out = np.empty_like(d)
    if d.size == 0:
        return out
    out[0] = spring.rate * d[0] + spring.initial_friction * spring.friction
    for i in range(1, d.size):
        out[i] = leaf_spring_update(spring, d[i - 1], d[i], out[i - 1])
    return out
