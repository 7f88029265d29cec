"""What every bridge gives the engine: :class:`BeamBridge`.

A bridge is a beam along the wheel path, ``0 <= x <= length``, on supports at ``supports``, with
``n_modes`` vibration modes. :func:`dlfkit.simulate` needs from it only

* ``angular_frequencies``, ``damping_ratios``, ``modal_masses`` - one per mode;
* ``mode_shapes(x)`` and ``mode_slopes(x)`` at the axle positions (zero off the deck);
* ``influence(response, positions)`` - the exact static response per unit downward load;
* ``modal_coefficients(response)`` - the response of each mode shape at unit modal amplitude.

The engine precomputes these at every axle position the time grid visits, so the time loop holds
no geometry of a particular bridge. A new bridge type is a subclass that implements the abstract
members below (README, "Extending dlfkit"). Damping ratios may be any value >= 0, overdamped
modes included (Rayleigh damping gives them): the modal propagators are exact matrix
exponentials whatever the damping.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from .. import _validate as V
from ..responses import Deflection, Response, as_responses

__all__ = ["BeamBridge", "DeckView", "rayleigh_damping", "damping_array"]


def rayleigh_damping(frequencies, mode_i: int = 0, mode_j: int = 1, xi_i: float = 0.02,
                     xi_j: float | None = None) -> np.ndarray:
    """Damping ratio of every mode for Rayleigh damping ``C = a M + b K``.

    ``a`` and ``b`` are fixed by the damping ratios ``xi_i``, ``xi_j`` of two modes; every mode
    then has ``xi = a / (2 w) + b w / 2``, which grows without bound in the high modes (they may
    be overdamped, which :func:`dlfkit.simulate` accepts).

    Parameters
    ----------
    frequencies : array_like
        Natural frequencies of all the modes kept [Hz], > 0.
    mode_i, mode_j : int
        Indices (0-based) of the two modes whose damping is given. Default modes 1 and 2.
    xi_i, xi_j : float
        Their damping ratios [-], >= 0; ``xi_j`` defaults to ``xi_i``.

    Returns
    -------
    numpy.ndarray
        Damping ratio of each mode [-].
    """
    f = V.finite_array("frequencies", frequencies, ndim=(1,))
    if f.size < 2 or np.any(f <= 0):
        raise ValueError("frequencies must be two or more values > 0 Hz")
    for name, k in (("mode_i", mode_i), ("mode_j", mode_j)):
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 0 <= k < f.size:
            raise ValueError(f"{name} must be a mode index in 0..{f.size - 1}, got {k!r}")
    if mode_i == mode_j or f[mode_i] == f[mode_j]:
        raise ValueError("mode_i and mode_j must be two modes of different frequency")
    xi_i = V.nonnegative("xi_i", xi_i)
    xi_j = xi_i if xi_j is None else V.nonnegative("xi_j", xi_j)
    wi, wj = 2 * np.pi * f[mode_i], 2 * np.pi * f[mode_j]
    # xi(w) = a/(2w) + b w/2 through the two given points
    A = np.array([[1 / (2 * wi), wi / 2], [1 / (2 * wj), wj / 2]])
    a, b = np.linalg.solve(A, [xi_i, xi_j])
    w = 2 * np.pi * f
    xi = a / (2 * w) + b * w / 2
    if np.any(xi < 0):
        raise ValueError("these two damping ratios give negative damping in some modes "
                         f"(a = {a:.3g} 1/s, b = {b:.3g} s); choose modes or ratios that do not")
    return xi


def damping_array(damping_ratio, n_modes: int) -> np.ndarray:
    """Validated damping ratio per mode (one number for all, or one per mode), read-only.

    Parameters
    ----------
    damping_ratio : float or sequence of float
        Modal damping ratio(s) [-], >= 0 (values >= 1 are overdamped modes, accepted).
    n_modes : int
        Number of modes.
    """
    xi = V.finite_array("damping_ratio", damping_ratio, ndim=(0, 1))
    if xi.ndim == 1 and xi.size != n_modes:
        raise ValueError(f"damping_ratio must be one number or n_modes={n_modes} numbers, "
                         f"got {xi.size}")
    if np.any(xi < 0):
        raise ValueError("damping_ratio must be >= 0 in every mode")
    out = np.broadcast_to(xi, (n_modes,)).astype(float)
    out.flags.writeable = False
    return out


class BeamBridge(ABC):
    """A beam bridge analysed by modal superposition (the engine's view of a bridge)."""

    # ------------------------------------------------------------ what a bridge must give
    @property
    @abstractmethod
    def length(self) -> float:
        """Deck length along the wheel path [m]; the deck is ``0 <= x <= length``."""

    @property
    @abstractmethod
    def supports(self) -> np.ndarray:
        """Support positions, left end first [m]."""

    @property
    @abstractmethod
    def n_modes(self) -> int:
        """Number of modes kept."""

    @property
    @abstractmethod
    def angular_frequencies(self) -> np.ndarray:
        """Circular natural frequencies ``w_n`` [rad/s], ascending."""

    @property
    @abstractmethod
    def damping_ratios(self) -> np.ndarray:
        """Damping ratio of each mode [-]."""

    @property
    @abstractmethod
    def modal_masses(self) -> np.ndarray:
        """Modal mass ``M_n = int m phi_n^2 dx`` of each mode [kg]."""

    @abstractmethod
    def mode_shapes(self, x) -> np.ndarray:
        """Mode shapes at ``x`` [-], shape ``(n_modes,) + x.shape``, zero off the deck.

        Parameters
        ----------
        x : array_like
            Positions from the left end [m].
        """

    @abstractmethod
    def mode_slopes(self, x) -> np.ndarray:
        """``d phi_n / dx`` at ``x`` [1/m], shape ``(n_modes,) + x.shape``, zero off the deck.

        Parameters
        ----------
        x : array_like
            Positions from the left end [m].
        """

    @abstractmethod
    def influence(self, response: Response, positions) -> np.ndarray:
        """Exact static ``response`` per unit downward load at ``positions`` (0 off the deck).

        Parameters
        ----------
        response : Response
            A :mod:`dlfkit.responses` response on this bridge.
        positions : array_like
            Load positions from the left end [m], any shape.

        Returns
        -------
        numpy.ndarray
            Response per newton [response unit / N], shape of ``positions``.
        """

    @abstractmethod
    def modal_coefficients(self, response: Response) -> np.ndarray:
        """Response of each mode shape at unit modal amplitude, ``(n_modes,)``.

        Parameters
        ----------
        response : Response
            A :mod:`dlfkit.responses` response on this bridge.
        """

    # ------------------------------------------------------------ shared
    @property
    def natural_frequencies(self) -> np.ndarray:
        """Natural frequencies [Hz]."""
        return self.angular_frequencies / (2.0 * np.pi)

    @property
    def modes(self) -> np.ndarray:
        """Mode numbers ``1 .. n_modes``."""
        return np.arange(1, self.n_modes + 1)

    @property
    def first_span(self) -> tuple[float, float]:
        """Ends of the first span [m]."""
        s = self.supports
        return float(s[0]), float(s[1])

    def default_response(self) -> Deflection:
        """The paper's response on this bridge: deflection at the middle of the first span."""
        a, b = self.first_span
        return Deflection(0.5 * (a + b))

    def check_responses(self, responses) -> tuple:
        """Validated responses on this bridge (default :meth:`default_response`).

        Parameters
        ----------
        responses : Response, sequence of Response or None
            What to compute.
        """
        return as_responses(responses, self)

    def modal_propagators(self, dt: float) -> np.ndarray:
        """Exact one-step transition matrices of the free modal oscillators.

        Parameters
        ----------
        dt : float
            Time step [s].

        Returns
        -------
        numpy.ndarray
            Shape ``(n_modes, 2, 2)``: ``[z, z'](t + dt) = E @ [z, z'](t)`` without load, for
            any damping ratio (under-, critically or overdamped).
        """
        from scipy.linalg import expm
        dt = V.positive("dt", dt, "s")
        w, xi = self.angular_frequencies, self.damping_ratios
        E = np.empty((self.n_modes, 2, 2))
        for n in range(self.n_modes):
            E[n] = expm(np.array([[0.0, 1.0], [-w[n] ** 2, -2.0 * xi[n] * w[n]]]) * dt)
        return E

    def _modes_on_grid(self, x0, step, n_points, offsets, slope_scale=1.0):
        """Mode shapes and scaled slopes at every axle position of a constant-speed crossing.

        The engine's tables (:func:`dlfkit.simulate`): the front axle at ``x0 + step * j``,
        ``j = 0 .. n_points - 1``, axle ``k`` of geometry ``g`` at that minus ``offsets[g, k]``.
        This evaluates :meth:`mode_shapes` and :meth:`mode_slopes` there; a bridge with a
        cheaper way for its own shapes overrides it (the engine calls nothing else for them).

        Parameters
        ----------
        x0 : float
            Front axle position at ``j = 0`` [m].
        step : float
            Front axle advance per point [m], > 0.
        n_points : int
            Number of points along the path.
        offsets : numpy.ndarray
            ``(G, K)`` axle distances behind the front axle [m].
        slope_scale : float
            Factor on the slopes (the speed [m/s], for ``speed * dphi/dx``).

        Returns
        -------
        tuple of numpy.ndarray
            ``phi`` [-] and ``slope_scale * dphi/dx`` [1/m times its unit], each C-ordered
            ``(G, n_points, K, n_modes)``, zero off the deck.
        """
        pos = (x0 + step * np.arange(n_points))[None, :, None] - offsets[:, None, :]
        phi = np.ascontiguousarray(np.moveaxis(self.mode_shapes(pos), 0, -1))
        dphi = np.ascontiguousarray(slope_scale * np.moveaxis(self.mode_slopes(pos), 0, -1))
        return phi, dphi

    def static_response(self, response: Response, positions, loads) -> np.ndarray:
        """Exact static response under point loads (sum over the last axis).

        Parameters
        ----------
        response : Response
            What to compute.
        positions : array_like
            Load positions [m]; the last axis indexes the loads.
        loads : array_like
            Downward point loads [N], broadcastable against ``positions``.
        """
        (response,) = self.check_responses(response)
        P = V.finite_array("loads", loads)
        return np.sum(self.influence(response, positions) * P, axis=-1)

    def modal_static_response(self, response: Response, positions, loads) -> np.ndarray:
        """Static response from the truncated modal series (mode-displacement; for checks).

        Parameters
        ----------
        response : Response
            What to compute.
        positions : array_like
            Load positions [m]; the last axis indexes the loads.
        loads : array_like
            Downward point loads [N].
        """
        (response,) = self.check_responses(response)
        phi = self.mode_shapes(positions)                  # (n_modes, ..., n_loads)
        P = V.finite_array("loads", loads)
        k = (self.modal_masses * self.angular_frequencies ** 2).reshape(
            (-1,) + (1,) * (phi.ndim - 1))
        z = np.sum(phi * P / k, axis=-1)
        return np.tensordot(self.modal_coefficients(response), z, axes=(0, 0))

    def to_frame(self) -> pd.DataFrame:
        """One row per mode: mode, frequency [Hz], angular frequency [rad/s], damping, modal mass."""
        import pandas as pd
        return pd.DataFrame({
            "mode": self.modes,
            "frequency_hz": self.natural_frequencies,
            "angular_frequency_rad_s": self.angular_frequencies,
            "damping_ratio": self.damping_ratios,
            "modal_mass_kg": self.modal_masses,
        })


class DeckView(BeamBridge):
    """A bridge seen through another, ``self.deck`` (the engine's views of a deck: a
    grillage's wheel paths and girder-line basis, contacts of either direction): modes,
    damping and responses are the deck's; a view gives its own shapes and influence values
    at the positions the engine passes."""

    length = property(lambda self: self.deck.length, doc="Deck length [m].")
    supports = property(lambda self: self.deck.supports, doc="Support positions [m].")
    n_modes = property(lambda self: self.deck.n_modes, doc="Modes kept.")
    angular_frequencies = property(lambda self: self.deck.angular_frequencies,
                                   doc="Circular natural frequencies [rad/s].")
    damping_ratios = property(lambda self: self.deck.damping_ratios, doc="Damping ratios [-].")
    modal_masses = property(lambda self: self.deck.modal_masses, doc="Modal masses [kg].")

    def check_responses(self, responses) -> tuple:
        """Validated responses on the deck.

        Parameters
        ----------
        responses : Response, sequence of Response or None
            What to compute.
        """
        return self.deck.check_responses(responses)

    def default_response(self):
        """The deck's default response."""
        return self.deck.default_response()

    def modal_coefficients(self, response) -> np.ndarray:
        """The deck's modal coefficients of ``response``.

        Parameters
        ----------
        response : Response
            A response on the deck.
        """
        return self.deck.modal_coefficients(response)

    def _modes_on_grid(self, x0, step, n_points, offsets, slope_scale=1.0):
        # the engine's tables through the view's own evaluation at any positions
        pos = (x0 + step * np.arange(n_points))[None, :, None] - offsets[:, None, :]
        phi, dphi = self._modes_at(pos)
        if slope_scale != 1.0:
            dphi *= slope_scale
        return np.ascontiguousarray(phi), np.ascontiguousarray(dphi)

    def _modes_at(self, x):
        """Mode shapes and slopes at positions ``x`` (contacts on the last axis), each
        ``x.shape + (..., n_modes)``: a view's tables at any positions. Default: its
        :meth:`mode_shapes` and :meth:`mode_slopes`, modes moved last."""
        return (np.moveaxis(self.mode_shapes(x), 0, -1),
                np.moveaxis(self.mode_slopes(x), 0, -1))
