"""Bridge responses a crossing can be asked for: deflection, bending moment, shear, reactions.

Each response is a small frozen dataclass naming *what* to compute; the bridge
(:class:`dlfkit.bridges.BeamBridge`) knows *how*: its exact static influence line
(:meth:`~dlfkit.bridges.BeamBridge.influence`) and the response of each mode shape
(:meth:`~dlfkit.bridges.BeamBridge.modal_coefficients`). :func:`dlfkit.simulate` evaluates them
by the mode-acceleration method (docs/model.md §8.2):

``R(t) = sum_k P_k(t) I_R(x_k(t)) + sum_n r_n (z_n(t) - F_n(t) / (M_n w_n^2))``,

the exact static response under the instantaneous axle forces plus the dynamic part of each
mode, so moments and shears converge with a few modes.

Sign conventions (deflection downward positive, as everywhere in dlfkit):

* :class:`Deflection` - downward [m];
* :class:`Moment` - sagging positive [N m] (``M = -EI y''``), so a pier's hogging moment is negative;
* :class:`Shear` - ``V = dM/dx`` [N]: positive when the loads are to the right of ``x``.
  ``side`` picks the limit from the left (``x-``) or the right (``x+``) where ``V`` jumps (under a
  load, at a support);
* :class:`Reaction` - upward force on the beam at support ``support`` (0 = left end) [N].

On a bridge with girders (:class:`dlfkit.bridges.Grillage`) every response takes ``girder=i``:
girder ``i``'s own deflection, moment, shear or bearing reaction; ``girder=None`` (the default,
and the only choice on a beam) is the whole cross-section - the sum of the girders' moments,
shears and reactions, and the mean of their deflections - which is what the paper's one beam
stands for.

The DLF of a response is the extreme of the dynamic history with the sign of the static
extreme over the static extreme (so a hogging moment's DLF compares the most negative values).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Response", "Deflection", "Moment", "Shear", "Reaction", "default_response",
           "as_responses"]


class Response:
    """Base of the response types: a name, a position and a unit."""

    #: Unit of the response [SI].
    unit = ""
    #: Short kind name used in column names.
    kind = ""

    #: Girder index on a bridge with girders (None: the whole cross-section).
    girder = None

    @property
    def name(self) -> str:
        """A label such as ``"moment@15.24m"`` or ``"moment@15.24m:G3"`` (girder 3)."""
        return f"{self.kind}@{self.x:.4g}m{self._girder_tag()}"

    def _girder_tag(self) -> str:
        return "" if self.girder is None else f":G{self.girder}"

    def check(self, bridge) -> None:
        """Raise ValueError if this response is not on ``bridge``.

        Parameters
        ----------
        bridge : BeamBridge
            The bridge the response is asked of.
        """
        if not np.isfinite(self.x) or not (0.0 <= self.x <= bridge.length):
            raise ValueError(f"{type(self).__name__}(x={self.x!r}) is off the deck: x must be in "
                             f"[0, {bridge.length:.6g}] m")
        self._check_girder(bridge)

    def _check_girder(self, bridge) -> None:
        if self.girder is None:
            return
        n = getattr(bridge, "n_girders", None)
        if n is None:
            raise ValueError(f"{type(self).__name__}(girder={self.girder}): this "
                             f"{type(bridge).__name__} is one beam with no girders; give "
                             "girder=None, or use a dlfkit.bridges.Grillage")
        if not 0 <= self.girder < n:
            raise ValueError(f"{type(self).__name__}(girder={self.girder}) does not exist: the "
                             f"bridge has {n} girders, indices 0..{n - 1}")


def _girder(value):
    """``girder=``: None or a whole number >= 0 (its upper bound is the bridge's)."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"girder must be None or a girder index (an integer >= 0), got {value!r}")
    if value < 0:
        raise ValueError(f"girder must be an index >= 0 (girder 0 first), got {value}")
    return int(value)


def _position(x) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise TypeError(f"x must be a number [m], got {type(x).__name__}")
    x = float(x)
    if not np.isfinite(x):
        raise ValueError(f"x must be finite [m], got {x}")
    return x


@dataclass(frozen=True)
class Deflection(Response):
    """Downward deflection at ``x`` [m].

    Parameters
    ----------
    x : float
        Position from the left end of the deck [m].
    girder : int, optional
        On a :class:`~dlfkit.bridges.Grillage`, girder ``i``'s own (girder 0 first); None (the
        default, and the only choice on a beam) for the whole cross-section.
    """

    x: float
    girder: int | None = None
    unit = "m"
    kind = "deflection"

    def __post_init__(self):
        object.__setattr__(self, "x", _position(self.x))
        object.__setattr__(self, "girder", _girder(self.girder))


@dataclass(frozen=True)
class Moment(Response):
    """Bending moment at ``x``, sagging positive [N m].

    Parameters
    ----------
    x : float
        Position from the left end of the deck [m].
    girder : int, optional
        On a :class:`~dlfkit.bridges.Grillage`, girder ``i``'s own (girder 0 first); None (the
        default, and the only choice on a beam) for the whole cross-section.
    """

    x: float
    girder: int | None = None
    unit = "N m"
    kind = "moment"

    def __post_init__(self):
        object.__setattr__(self, "x", _position(self.x))
        object.__setattr__(self, "girder", _girder(self.girder))


@dataclass(frozen=True)
class Shear(Response):
    """Shear force ``V = dM/dx`` at ``x`` [N].

    Parameters
    ----------
    x : float
        Position from the left end of the deck [m].
    side : {"right", "left"}
        Which limit where the shear jumps (under a load or at a support): ``"right"`` is
        ``V(x+)``, ``"left"`` is ``V(x-)``. Default "right". At the left end only "right"
        and at the right end only "left" lie on the deck.
    girder : int, optional
        On a :class:`~dlfkit.bridges.Grillage`, girder ``i``'s own shear; None (default) for
        the whole cross-section.
    """

    x: float
    side: str = "right"
    girder: int | None = None
    unit = "N"
    kind = "shear"

    def __post_init__(self):
        object.__setattr__(self, "x", _position(self.x))
        object.__setattr__(self, "girder", _girder(self.girder))
        if self.side not in ("left", "right"):
            raise ValueError(f"side must be 'left' or 'right', got {self.side!r}")

    @property
    def name(self) -> str:
        """A label such as ``"shear@0m+"`` (``"shear@0m+:G1"`` for girder 1)."""
        return f"shear@{self.x:.4g}m{'+' if self.side == 'right' else '-'}{self._girder_tag()}"

    def check(self, bridge) -> None:
        """Raise ValueError if this response is not on ``bridge`` (see :class:`Response`).

        Parameters
        ----------
        bridge : BeamBridge
            The bridge.
        """
        super().check(bridge)
        if (self.x == 0.0 and self.side == "left") or (self.x == bridge.length
                                                       and self.side == "right"):
            raise ValueError(f"Shear(x={self.x:g}, side={self.side!r}) lies off the deck; use "
                             f"side={'right' if self.side == 'left' else 'left'!r}")


@dataclass(frozen=True)
class Reaction(Response):
    """Upward reaction at a support [N].

    Parameters
    ----------
    support : int
        Support index, 0 = the left end, counting piers; ``bridge.supports`` lists positions.
    girder : int, optional
        On a :class:`~dlfkit.bridges.Grillage`, the bearing of girder ``i`` at that support;
        None (default) for all the support's bearings together.
    """

    support: int
    girder: int | None = None
    unit = "N"
    kind = "reaction"

    def __post_init__(self):
        if isinstance(self.support, bool) or not isinstance(self.support, (int, np.integer)):
            raise TypeError(f"support must be an integer index, got {self.support!r}")
        object.__setattr__(self, "support", int(self.support))
        object.__setattr__(self, "girder", _girder(self.girder))

    @property
    def x(self) -> float:
        """Not a position until bound to a bridge; see :meth:`position`."""
        return float("nan")

    def position(self, bridge) -> float:
        """Support position on ``bridge`` [m].

        Parameters
        ----------
        bridge : BeamBridge
            The bridge.
        """
        return float(bridge.supports[self.support])

    @property
    def name(self) -> str:
        """A label such as ``"reaction@1"`` (``"reaction@1:G0"`` for girder 0's bearing)."""
        return f"reaction@{self.support}{self._girder_tag()}"

    def check(self, bridge) -> None:
        """Raise ValueError if the support index does not exist on ``bridge``.

        Parameters
        ----------
        bridge : BeamBridge
            The bridge.
        """
        n = len(bridge.supports)
        if not 0 <= self.support < n:
            raise ValueError(f"Reaction(support={self.support}) does not exist: this bridge has "
                             f"{n} supports, indices 0..{n - 1}")
        self._check_girder(bridge)


def default_response(bridge) -> Deflection:
    """The paper's response: deflection at the middle of the first span.

    Parameters
    ----------
    bridge : BeamBridge
        The bridge.
    """
    s = bridge.supports
    return Deflection(0.5 * (s[0] + s[1]))


def as_responses(responses, bridge) -> tuple:
    """Validated tuple of responses (default: :func:`default_response`).

    Parameters
    ----------
    responses : Response, sequence of Response or None
        What to compute.
    bridge : BeamBridge
        The bridge they are asked of.
    """
    if responses is None:
        return (default_response(bridge),)
    if isinstance(responses, Response):
        responses = (responses,)
    try:
        out = tuple(responses)
    except TypeError:
        raise TypeError("responses must be a Response or a sequence of them, got "
                        f"{type(responses).__name__}") from None
    if not out:
        raise ValueError("responses must name at least one response")
    for i, r in enumerate(out):
        if not isinstance(r, Response):
            raise TypeError(f"responses[{i}] must be a dlfkit.responses.Response (Deflection, "
                            f"Moment, Shear, Reaction), got {type(r).__name__}")
        r.check(bridge)
    names = [r.name for r in out]
    if len(set(names)) != len(names):
        i, j = next((i, j) for i in range(len(out)) for j in range(i) if names[i] == names[j])
        if out[i] == out[j]:
            raise ValueError(f"responses are repeated: {names}")
        # issue #19: two responses a few um apart are not "repeated"; their column names clash
        raise ValueError(f"responses[{j}] and responses[{i}] ({out[j]!r}, {out[i]!r}) are "
                         f"different but share the column name {names[i]!r} (positions to 4 "
                         f"significant digits): move one at least 0.05 % of x away")
    return out
