"""The deck as the engine sees it under a vehicle's wheels: :class:`WheelPath`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...responses import Deflection, Reaction, Response
from ..base import BeamBridge

__all__ = ["WheelPath"]


@dataclass(frozen=True)
class WheelPath(BeamBridge):
    """A :class:`Grillage` seen along the wheel paths of a vehicle's contacts (the engine's view).

    Contact ``k`` (the last axis of every position array the engine passes) has its wheels at
    the lateral positions ``wheels[k]``, each carrying ``1 / len(wheels[k])`` of its force; the
    deck under a contact moves with the mean of its wheels' deflections. With that, the
    grillage is a beam to the engine: mode shapes, slopes and influence values per contact.

    Parameters
    ----------
    deck : Grillage
        The bridge.
    wheels : tuple of tuple of float
        Lateral wheel positions of each contact [m across], on the roadway.
    """

    deck: BeamBridge               # a Grillage (its module builds wheel paths: no import back)
    wheels: tuple

    def __post_init__(self):
        if not (isinstance(self.deck, BeamBridge) and callable(getattr(self.deck, "check_wheels",
                                                                         None))):
            raise TypeError("deck must be a dlfkit.bridges.Grillage (a deck with wheel "
                            f"positions across it), got {type(self.deck).__name__}")
        flat = [v for w in self.wheels for v in w]
        if not flat or any(len(w) == 0 for w in self.wheels):
            raise ValueError("wheels must give one or more wheel positions per contact")
        self.deck.check_wheels(flat)

    # what the engine needs, from the deck
    length = property(lambda self: self.deck.length, doc="Deck length [m].")
    supports = property(lambda self: self.deck.supports, doc="Support positions [m].")
    n_modes = property(lambda self: self.deck.n_modes, doc="Modes kept.")
    angular_frequencies = property(lambda self: self.deck.angular_frequencies,
                                   doc="Circular natural frequencies [rad/s].")
    damping_ratios = property(lambda self: self.deck.damping_ratios, doc="Damping ratios [-].")
    modal_masses = property(lambda self: self.deck.modal_masses, doc="Modal masses [kg].")

    @property
    def n_girders(self) -> int:
        """Number of girders of the deck."""
        return self.deck.n_girders

    def check_responses(self, responses) -> tuple:
        """Validated responses on the deck.

        Parameters
        ----------
        responses : Response, sequence of Response or None
            What to compute.
        """
        return self.deck.check_responses(responses)

    def default_response(self) -> Deflection:
        """The deck's default response."""
        return self.deck.default_response()

    def modal_coefficients(self, response: Response) -> np.ndarray:
        """The deck's modal coefficients of ``response``.

        Parameters
        ----------
        response : Response
            A response on the deck.
        """
        return self.deck.modal_coefficients(response)

    def _wheel_points(self, x):
        """Each wheel row ``j``: its located points and each contact's weight (``1 / n`` of
        its ``n`` wheels; 0 where a contact has fewer wheels)."""
        x = np.asarray(x, float)
        K = len(self.wheels)
        if x.shape[-1:] != (K,):
            raise ValueError(f"positions must have the contacts ({K}) on their last axis, got "
                             f"shape {x.shape}")
        out = []
        for j in range(max(len(w) for w in self.wheels)):
            y = np.array([w[j] if j < len(w) else w[0] for w in self.wheels])
            wt = np.array([1.0 / len(w) if j < len(w) else 0.0 for w in self.wheels])
            out.append((self.deck._points(x, y), wt))
        return out

    def _mean_field(self, fld, x, order):
        self._check_contacts(x)
        val = self.deck._along_contacts(fld, x, self.wheels, slope=order == 1)
        return val[1] if order == 1 else val

    def _check_contacts(self, x):
        K = len(self.wheels)
        if np.shape(x)[-1:] != (K,):
            raise ValueError(f"positions must have the contacts ({K}) on their last axis, got "
                             f"shape {np.shape(x)}")

    def mode_shapes(self, x) -> np.ndarray:
        """Mean mode shape under each contact's wheels, ``(n_modes,) + x.shape``.

        Parameters
        ----------
        x : array_like
            Positions along the bridge [m], contacts on the last axis.
        """
        return np.moveaxis(self._mean_field(self.deck._fe.modes, x, 0), -1, 0)

    def mode_slopes(self, x) -> np.ndarray:
        """Mean ``d phi / dx`` under each contact's wheels [1/m].

        Parameters
        ----------
        x : array_like
            Positions along the bridge [m], contacts on the last axis.
        """
        return np.moveaxis(self._mean_field(self.deck._fe.modes, x, 1), -1, 0)

    def influence(self, response: Response, positions) -> np.ndarray:
        """Exact static ``response`` per newton on a contact (shared by its wheels).

        Parameters
        ----------
        response : Response
            A response on the deck.
        positions : array_like
            Positions along the bridge [m], contacts on the last axis.
        """
        (response,) = self.check_responses(response)
        return self.influence_many((response,), positions)[..., 0]

    def influence_many(self, responses, positions) -> np.ndarray:
        """:meth:`influence` of several responses at once, ``positions.shape + (R,)``.

        Parameters
        ----------
        responses : sequence of Response
            Responses on the deck (checked).
        positions : array_like
            Positions along the bridge [m], contacts on the last axis.
        """
        responses = tuple(responses)
        self._check_contacts(positions)
        deck = self.deck
        fields = np.concatenate([deck._adjoint(r) for r in responses], axis=-1)
        val = deck._along_contacts(fields, positions, self.wheels)
        # the clamped-clamped term of loads inside a response's element, per wheel
        for p, wt in self._wheel_points(positions):
            on = p.on
            for k, r in enumerate(responses):
                if isinstance(r, Reaction):
                    continue
                loc = np.where(on, deck._local_at(r, p), 0.0).reshape(p.shape)
                val[..., k] += loc * wt
        return val

    def _modes_on_grid(self, x0, step, n_points, offsets, slope_scale=1.0):
        pos = (x0 + step * np.arange(n_points))[None, :, None] - offsets[:, None, :]
        phi, dphi = self.deck._along_contacts(self.deck._fe.modes, pos, self.wheels, slope=True)
        if slope_scale != 1.0:
            dphi *= slope_scale
        return phi, dphi
