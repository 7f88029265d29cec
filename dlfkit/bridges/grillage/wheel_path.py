"""The deck as the engine sees it under a vehicle's wheels: :class:`WheelPath`."""

from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np

from ...responses import Reaction, Response
from ..base import BeamBridge, DeckView

__all__ = ["WheelPath", "LineBasis"]

#: Deck fields combined at a wheel path's wheels (:meth:`WheelPath._combined`), oldest first.
_COMBINED: dict = {}
_COMBINED_MAX = 16
_COMBINED_LOCK = threading.Lock()


def _on_deck_rows(evaluate, x, length):
    """``evaluate(x)`` at the rows of ``x`` (its last axis the contacts) where some contact is
    on the deck ``0 <= x <= length``, zeros at the others: what ``evaluate`` gives there.

    A deck field is zero off the deck (:meth:`Grillage._locate_x`'s mask) and each point is
    evaluated on its own, so the values are those of ``evaluate(x)``, bit for bit; the engine's
    tables spend half their points on the approach, where no wheel is on the deck. ``evaluate``
    returns an array or a tuple of arrays shaped ``x.shape + ...``.
    """
    x = np.asarray(x, float)
    flat = x.reshape(-1, x.shape[-1]) if x.ndim else x.reshape(1, 1)
    on = np.any((flat >= 0.0) & (flat <= length), axis=1)
    if on.all() or x.ndim < 2:
        return evaluate(x)
    rows = np.flatnonzero(on)
    part = evaluate(flat[rows] if rows.size else flat[:1])
    many = isinstance(part, tuple)

    def scatter(a):
        out = np.zeros((flat.shape[0],) + a.shape[1:], dtype=a.dtype)
        if rows.size:
            out[rows] = a
        return out.reshape(x.shape[:-1] + a.shape[1:])
    return tuple(scatter(a) for a in part) if many else scatter(part)


@dataclass(frozen=True)
class WheelPath(DeckView):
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

    # what the engine needs of the deck comes from DeckView
    @property
    def n_girders(self) -> int:
        """Number of girders of the deck."""
        return self.deck.n_girders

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
        return _on_deck_rows(lambda x: self._influence_many(responses, x), positions,
                             self.length)

    def _influence_many(self, responses, positions):
        deck = self.deck
        fields, combined = self._combined(responses)
        val = deck._along_contacts(fields, positions, self.wheels, combined=combined)
        # the clamped-clamped term of loads inside a response's element, per wheel
        for p, wt in self._wheel_points(positions):
            on = p.on
            for k, (r, loc) in enumerate(zip(responses, deck._local_many(responses, p))):
                if isinstance(r, Reaction):
                    continue
                loc = np.where(on, loc, 0.0).reshape(p.shape)
                val[..., k] += loc * wt
        return val

    def _combined(self, responses):
        """The deck field of ``responses`` (their adjoints side by side; None: the modes)
        and its combination at these wheels (:meth:`Grillage._combine`), remembered for the
        last few wheel paths: the events of a lifetime run come back to the same lanes."""
        key = (self, responses)
        try:
            with _COMBINED_LOCK:
                hit = _COMBINED.pop(key, None)
        except TypeError:                       # not a value: nothing to key on
            key, hit = None, None
        if hit is None:
            deck = self.deck
            fld = deck._fe.modes if responses is None else np.concatenate(
                [deck._adjoint(r) for r in responses], axis=-1)
            hit = (fld, deck._combine(fld, self.wheels))
            for a in hit[1] if responses is None else (fld,) + tuple(hit[1]):
                a.flags.writeable = False       # shared: read only (not the deck's modes)
        if key is not None:
            with _COMBINED_LOCK:
                while len(_COMBINED) >= _COMBINED_MAX:
                    _COMBINED.pop(next(iter(_COMBINED)))
                _COMBINED[key] = hit            # the most recently used last
        return hit

    #: its slopes are scaled by the speed last, one product (simulation._step_tables relies on it)
    _slopes_scaled_last = True

    def _modes_at(self, x):
        """Mode shapes and slopes under the contacts at positions ``x`` (contacts on the last
        axis), each ``x.shape + (n_modes,)``: the tables' evaluation, at any positions."""
        modes, combined = self._combined(None)
        return _on_deck_rows(
            lambda p: self.deck._along_contacts(modes, p, self.wheels, slope=True,
                                                combined=combined), x, self.length)


@dataclass(frozen=True)
class LineBasis(DeckView):
    """A :class:`Grillage` seen along its girder lines, for wheels anywhere across (the engine's
    view of crossings at many lateral positions).

    A deck field at a wheel ``y`` across is ``sum_l (Hw_l(y) [w, wx parts of line l] +
    Hy_l(y) [wy part of line l])`` (:meth:`Grillage._across`): linear in the lines' nodal
    fields, with weights that depend on ``y`` alone. So the tables of every lateral position are
    one set of per-line tables (this basis: column ``2 l`` the ``w`` part of girder line ``l``,
    ``2 l + 1`` its ``wy`` part) combined with each crossing's weights
    (:meth:`weights`), instead of tables rebuilt per position. Mode shapes, slopes and
    influence values carry the basis axis before their last one.

    Parameters
    ----------
    deck : Grillage
        The bridge.
    columns : tuple of int
        The basis columns kept (those some wheel of the call weighs), ascending.
    """

    deck: BeamBridge
    columns: tuple

    def __post_init__(self):
        if not (isinstance(self.deck, BeamBridge) and callable(getattr(self.deck, "check_wheels",
                                                                         None))):
            raise TypeError("deck must be a dlfkit.bridges.Grillage (a deck with wheel "
                            f"positions across it), got {type(self.deck).__name__}")
        J = 2 * self.deck.n_girders
        cols = tuple(int(c) for c in self.columns)
        if not cols or any(not 0 <= c < J for c in cols) or list(cols) != sorted(set(cols)):
            raise ValueError(f"columns must be distinct ascending basis columns in 0..{J - 1}, "
                             f"got {self.columns!r}")
        object.__setattr__(self, "columns", cols)

    n_girders = WheelPath.n_girders

    @staticmethod
    def weights(deck, wheels, shares=None) -> np.ndarray:
        """Each contact's weights of the full basis (``2 n_girders`` columns).

        Parameters
        ----------
        deck : Grillage
            The bridge.
        wheels : array_like
            Wheel positions across [m], ``(..., K, n_wheels)``: ``n_wheels`` wheels per contact.
        shares : array_like, optional
            Each wheel's share of its contact's force, ``(K, n_wheels)`` [-] (0 for a wheel
            a contact does not have); default equal shares.

        Returns
        -------
        numpy.ndarray
            ``(..., K, 2 n_girders)``.
        """
        y = np.asarray(wheels, float)
        nw = y.shape[-1]
        if shares is None:
            shares = np.full(y.shape[-2:], 1.0 / nw)
        shares = np.broadcast_to(np.asarray(shares, float), y.shape)
        i0, i1, Hy = deck._across(y)
        out = np.zeros(y.shape[:-1] + (2 * deck.n_girders,))
        flat = out.reshape(-1, out.shape[-1])
        rows = np.arange(flat.shape[0])
        for w in range(nw):
            a = i0[..., w].reshape(-1)
            b = i1[..., w].reshape(-1)
            H = Hy[..., w, :].reshape(-1, 4)
            s = shares[..., w].reshape(-1)
            # the same sums as Grillage._combine: a wheel's w and wy weights on its two lines
            for line, cw, cy in ((a, 0, 1), (b, 2, 3)):
                flat[rows, 2 * line] += s * H[:, cw]
                flat[rows, 2 * line + 1] += s * H[:, cy]
        return out

    def mode_shapes(self, x) -> np.ndarray:
        """Mode shapes of each basis column, ``(n_modes,) + x.shape + (J,)``.

        Parameters
        ----------
        x : array_like
            Positions along the bridge [m].
        """
        return np.moveaxis(self._along(self.deck._fe.modes, x), -1, 0)

    def mode_slopes(self, x) -> np.ndarray:
        """``d phi / dx`` of each basis column [1/m], ``(n_modes,) + x.shape + (J,)``.

        Parameters
        ----------
        x : array_like
            Positions along the bridge [m].
        """
        return np.moveaxis(self._along(self.deck._fe.modes, x, slope=True)[1], -1, 0)

    def influence(self, response: Response, positions) -> np.ndarray:
        """Exact static ``response`` per newton of each basis column, ``positions.shape + (J,)``.

        Parameters
        ----------
        response : Response
            A response on the deck.
        positions : array_like
            Positions along the bridge [m].
        """
        (response,) = self.check_responses(response)
        return self.influence_many((response,), positions)[..., 0]

    def _basis_fields(self, fld):
        """``A, B, T`` (see :meth:`Grillage._combine`) of each kept column: ``(J, ns, C)``."""
        J = len(self.columns)
        ns, C = fld.shape[0], fld.shape[-1]
        A, B, T = (np.zeros((J, ns, C)) for _ in range(3))
        for j, col in enumerate(self.columns):
            line, part = divmod(col, 2)
            if part == 0:
                A[j] = fld[:, line, 0]
                B[j] = fld[:, line, 1]
            else:
                T[j] = fld[:, line, 2]
        return A, B, T

    def _along(self, fld, x, slope=False):
        """A nodal field at positions ``x`` of each basis column: ``x.shape + (J, C)``."""
        from ._fields import eval_lines
        J = len(self.columns)
        x = np.asarray(x, float)
        xf = np.ascontiguousarray(np.repeat(x.ravel(), J))
        e, xi, h, on = self.deck._locate_x(xf)
        col = np.ascontiguousarray(np.tile(np.arange(J), x.size), dtype=np.int64)
        A, B, T = self._basis_fields(fld)
        C = fld.shape[-1]
        val = np.empty((xf.size, C))
        slo = np.empty((xf.size, C)) if slope else np.empty((1, C))
        eval_lines(e.astype(np.int64), xi, h, on, col, A, B, T, slope, val, slo)
        shape = x.shape + (J, C)
        val = val.reshape(shape)
        return (val, slo.reshape(shape)) if slope else val

    def _modes_at(self, x):
        """Mode shapes and slopes of each basis column at positions ``x``, each
        ``x.shape + (J, n_modes)``."""
        modes = self.deck._fe.modes
        return _on_deck_rows(lambda p: self._along(modes, p, slope=True), x, self.length)

    def influence_many(self, responses, positions) -> np.ndarray:
        """Exact static responses per newton of each basis column: ``positions.shape + (J, R)``.

        Parameters
        ----------
        responses : sequence of Response
            Responses on the deck (checked).
        positions : array_like
            Positions along the bridge [m].
        """
        responses = tuple(responses)
        return _on_deck_rows(lambda x: self._influence_many(responses, x), positions,
                             self.length)

    def _influence_many(self, responses, x):
        from .deck_points import _Points
        deck = self.deck
        x = np.asarray(x, float)
        fields = np.concatenate([deck._adjoint(r) for r in responses], axis=-1)
        val = self._along(fields, x)
        # the clamped-clamped term of a load inside a response's element: on the w column of
        # a line, the load's share on that line is 1
        xf = x.ravel()
        e, xi, h, on = deck._locate_x(xf)
        one = np.tile([1.0, 0.0, 0.0, 0.0], (xf.size, 1))
        for j, col in enumerate(self.columns):
            line, part = divmod(col, 2)
            if part:
                continue
            lines = np.full(xf.size, line, np.int64)
            p = _Points(x.shape, xf, e, xi, h, on, lines, lines, one)
            for k, (r, loc) in enumerate(zip(responses, deck._local_many(responses, p))):
                if isinstance(r, Reaction):
                    continue
                loc = np.where(on, loc, 0.0).reshape(x.shape)
                val[..., j, k] += loc
        return val
