"""The bridge as the engine sees it under vehicles that cross it in either direction.

dlfkit's engine moves every contact of a crossing forward along one coordinate: contact ``k``
is at ``s_k(t) = s_0 + v t - o_k``. A vehicle driving the other way (from the right end to
the left) is the same motion in its own travelled coordinate ``s``, at the bridge's
``x = L - s``: its mode shapes there are ``phi_n(L - s)`` and their rate is
``d/dt phi_n(L - s(t)) = -v phi_n'(L - s)``, and its road is the lane's profile read from the
right end (:func:`dlfkit.simulation.preparation._mirrored_profile`). :class:`DirectedPath`
is a bridge with that view per contact, so the engine and its compiled loop run vehicles of
both directions in one crossing without a change (docs/model.md §13.3).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import BeamBridge, DeckView

__all__ = ["DirectedPath"]


@dataclass(frozen=True)
class DirectedPath(DeckView):
    """A bridge seen by contacts that travel in a direction each (the engine's view).

    Every position array the engine passes has the contacts on its last axis, each contact
    ``k`` at its travelled coordinate ``s``: at ``x = s`` on the deck if ``directions[k]`` is
    +1, at ``x = length - s`` if -1 (its slopes along ``s`` change sign).

    Parameters
    ----------
    deck : BeamBridge
        The bridge (or a grillage's :class:`~dlfkit.bridges.grillage.WheelPath`).
    directions : tuple of int
        +1 or -1 per contact.
    """

    deck: BeamBridge
    directions: tuple

    def __post_init__(self):
        if not isinstance(self.deck, BeamBridge):
            raise TypeError(f"deck must be a dlfkit bridge, got {type(self.deck).__name__}")
        d = tuple(int(v) for v in self.directions)
        if not d or any(v not in (1, -1) for v in d):
            raise ValueError(f"directions must be +1 or -1 per contact, got {self.directions!r}")
        object.__setattr__(self, "directions", d)

    def _signs(self, x) -> np.ndarray:
        K = len(self.directions)
        if np.shape(x)[-1:] != (K,):
            raise ValueError(f"positions must have the contacts ({K}) on their last axis, got "
                             f"shape {np.shape(x)}")
        return np.asarray(self.directions, float)

    def _on_deck(self, s) -> np.ndarray:
        """Each contact's position on the deck for travelled coordinates ``s`` [m]."""
        s = np.asarray(s, float)
        back = self._signs(s) < 0
        return np.where(back, self.length - s, s)

    def mode_shapes(self, x) -> np.ndarray:
        """Mode shapes under each contact, ``(n_modes,) + x.shape``.

        Parameters
        ----------
        x : array_like
            Travelled coordinates [m], contacts on the last axis.
        """
        return self.deck.mode_shapes(self._on_deck(x))

    def mode_slopes(self, x) -> np.ndarray:
        """``d phi / ds`` along each contact's travel [1/m], ``(n_modes,) + x.shape``.

        Parameters
        ----------
        x : array_like
            Travelled coordinates [m], contacts on the last axis.
        """
        return self.deck.mode_slopes(self._on_deck(x)) * self._signs(x)

    @property
    def _slopes_scaled_last(self) -> bool:
        """As the deck's: its tables are then remembered across speeds (the same bits)."""
        return bool(getattr(self.deck, "_slopes_scaled_last", False))

    def _modes_at(self, x):
        """Mode shapes and slopes along each contact's travel at travelled coordinates ``x``
        (contacts on the last axis), each ``x.shape + (n_modes,)``."""
        at = getattr(self.deck, "_modes_at", None)
        if at is None:                      # a beam: its mode_shapes and mode_slopes
            return super()._modes_at(x)
        phi, dphi = at(self._on_deck(x))
        return phi, dphi * self._signs(x)[:, None]

    def influence(self, response, positions) -> np.ndarray:
        """Exact static ``response`` per newton on each contact.

        Parameters
        ----------
        response : Response
            A response on the deck.
        positions : array_like
            Travelled coordinates [m], contacts on the last axis.
        """
        return self.deck.influence(response, self._on_deck(positions))

    def influence_many(self, responses, positions) -> np.ndarray:
        """:meth:`influence` of several responses, ``positions.shape + (R,)``.

        Parameters
        ----------
        responses : sequence of Response
            Responses on the deck (checked).
        positions : array_like
            Travelled coordinates [m], contacts on the last axis.
        """
        x = self._on_deck(positions)
        many = getattr(self.deck, "influence_many", None)
        if many is not None:
            return many(tuple(responses), x)
        return np.stack([self.deck.influence(r, x) for r in responses], axis=-1)
