"""Simply supported prismatic girder bridge by modal superposition (Hwang & Nowak 1989, Eqs 18-22).

The deck is an Euler-Bernoulli beam of span ``L``, flexural rigidity ``EI`` and mass per length
``m`` (Eq 18, ``EI y'''' + m y'' = p``). Its modes are ``phi_n(x) = sin(n pi x / L)`` (Eq 20) with
circular frequencies ``w_n = n^2 pi^2 sqrt(EI / (m L^4))`` and modal masses ``M_n = m L / 2``;
each modal coordinate obeys ``z_n'' + 2 xi_n w_n z_n' + w_n^2 z_n = F_n / M_n`` (Eq 21) with
``F_n = sum_k P_k phi_n(x_k)`` for point loads ``P_k`` at ``x_k`` on the span. Deflection is
positive downward.

Default number of modes: the midspan deflection is carried by the odd modes, whose static
contributions fall as ``1/n^4``. Keeping ``n_modes = 5`` (modes 1, 3, 5 at midspan) leaves a
static error of 0.07 % for a midspan point load (``sum_{odd n > 5} n^-4 / (pi^4/96)``), and the
moving-load response changes by less than 0.01 % from 5 to 20 modes on the paper's bridge
(``tests/test_bridge.py`` measures both). Even modes are kept too since they matter for the
deflection under off-centre axles, which feeds back into the tire forces.

The paper's example (100-ft steel girder bridge) gives ``f1 = 3.935 Hz`` from Cantieni's formula
(Eq 22) and ``EI = 4.867e12 lb in^2``; the mass per length is not stated, so it is taken as the
value that makes ``EI`` and ``f1`` consistent (docs/model.md §4.2, [C]): ``m = EI (pi / (w1 L^2))^2``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _validate as V
from ..responses import Deflection, Moment, Reaction, Response, Shear
from ..units import FT, LB_IN2
from .base import BeamBridge, damping_array

__all__ = ["SimplySupported", "Bridge", "cantieni_frequency", "fryba_midspan_deflection",
           "fryba_modal_coordinates", "fryba_response", "DEFAULT_N_MODES", "DEFAULT_DAMPING_RATIO",
           "PAPER_SPAN", "PAPER_FREQUENCY", "PAPER_FLEXURAL_RIGIDITY"]

#: Default number of modes kept (see the module docstring for why five suffice).
DEFAULT_N_MODES = 5
#: Modal damping ratio of every mode [-] [P: "2 percent of the critical damping for each mode"].
DEFAULT_DAMPING_RATIO = 0.02
#: The paper's example span, 100 ft [m] [P].
PAPER_SPAN = 100.0 * FT
#: The paper's first flexural frequency [Hz] [P] (Cantieni's Eq 22 at 30.48 m gives 3.9352).
PAPER_FREQUENCY = 3.935
#: The paper's flexural rigidity, 4.867e12 lb in^2 [N m^2] [P].
PAPER_FLEXURAL_RIGIDITY = 4.867e12 * LB_IN2
#: Modes done by the Chebyshev recurrence in :meth:`SimplySupported._modes_on_grid`; higher
#: ones by angle addition onto them (the recurrence's rounding error grows with the mode).
_BLOCK = 8


def cantieni_frequency(span):
    """First flexural frequency of a highway bridge from its span (Cantieni 1983; paper Eq 22).

    Parameters
    ----------
    span : float or array_like
        Span length [m], > 0.

    Returns
    -------
    float or numpy.ndarray
        ``f = 95.4 L^-0.933`` [Hz].
    """
    L = V.finite_array("span", span)
    if np.any(L <= 0):
        raise ValueError("span must be > 0 m")
    out = 95.4 * L ** -0.933
    return float(out) if out.ndim == 0 else out


@dataclass(frozen=True)
class SimplySupported(BeamBridge):
    """A simply supported prismatic beam analysed by modal superposition (``dlfkit.Bridge``).

    Parameters
    ----------
    span : float
        Span length ``L`` [m], > 0.
    flexural_rigidity : float
        ``EI`` of the whole cross-section [N m^2], > 0.
    mass_per_length : float
        Mass per unit length ``m`` [kg/m], > 0.
    damping_ratio : float or sequence of float
        Modal damping ratio [-], >= 0: one number for every mode or one per mode (e.g. from
        :func:`~dlfkit.bridges.rayleigh_damping`; overdamped modes, >= 1, are accepted).
        Default 0.02 [P].
    n_modes : int
        Number of modes kept, >= 1. Default :data:`DEFAULT_N_MODES`.

    Examples
    --------
    >>> b = Bridge.paper_example()
    >>> round(b.natural_frequencies[0], 3)
    3.935
    """

    span: float
    flexural_rigidity: float
    mass_per_length: float
    damping_ratio: float | tuple = DEFAULT_DAMPING_RATIO
    n_modes: int = DEFAULT_N_MODES
    _xi: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "span", V.positive("span", self.span, "m"))
        object.__setattr__(self, "flexural_rigidity",
                           V.positive("flexural_rigidity", self.flexural_rigidity, "N m^2"))
        object.__setattr__(self, "mass_per_length",
                           V.positive("mass_per_length", self.mass_per_length, "kg/m"))
        if isinstance(self.n_modes, bool) or not isinstance(self.n_modes, (int, np.integer)) \
                or self.n_modes < 1:
            raise ValueError(f"n_modes must be an integer >= 1, got {self.n_modes!r}")
        object.__setattr__(self, "n_modes", int(self.n_modes))
        xi = damping_array(self.damping_ratio, self.n_modes)
        object.__setattr__(self, "damping_ratio", float(xi[0]) if np.ndim(self.damping_ratio) == 0
                           else tuple(float(v) for v in xi))
        object.__setattr__(self, "_xi", xi)

    # ---------------------------------------------------------------- constructors
    @classmethod
    def from_frequency(cls, span, frequency, mass_per_length, **kwargs) -> "Bridge":
        """Bridge whose first flexural frequency is ``frequency``; ``EI`` follows from it.

        Parameters
        ----------
        span : float
            Span length [m].
        frequency : float
            First flexural frequency [Hz], > 0.
        mass_per_length : float
            Mass per unit length [kg/m].
        **kwargs
            ``damping_ratio``, ``n_modes`` as for :class:`Bridge`.
        """
        L = V.positive("span", span, "m")
        f1 = V.positive("frequency", frequency, "Hz")
        m = V.positive("mass_per_length", mass_per_length, "kg/m")
        ei = m * (2.0 * np.pi * f1 * L**2 / np.pi**2) ** 2
        return cls(L, ei, m, **kwargs)

    @classmethod
    def from_span(cls, span, mass_per_length, **kwargs) -> "Bridge":
        """Bridge whose first frequency is Cantieni's ``f = 95.4 L^-0.933`` (Eq 22).

        Parameters
        ----------
        span : float
            Span length [m].
        mass_per_length : float
            Mass per unit length [kg/m].
        **kwargs
            ``damping_ratio``, ``n_modes`` as for :class:`Bridge`.
        """
        L = V.positive("span", span, "m")
        return cls.from_frequency(L, cantieni_frequency(L), mass_per_length, **kwargs)

    @classmethod
    def paper_example(cls, **kwargs) -> "Bridge":
        """The paper's 100-ft simply supported steel girder bridge.

        ``f1 = 3.935 Hz`` [P], ``EI = 4.867e12 lb in^2`` [P]; the mass per length
        (2579 kg/m, 1.733 kip/ft) is the one implied by those two numbers [C].

        Parameters
        ----------
        **kwargs
            ``damping_ratio``, ``n_modes`` as for :class:`Bridge`.
        """
        L, ei = PAPER_SPAN, PAPER_FLEXURAL_RIGIDITY
        m = ei * (np.pi**2 / (2.0 * np.pi * PAPER_FREQUENCY * L**2)) ** 2
        return cls(L, ei, m, **kwargs)

    # ---------------------------------------------------------------- modal data
    @property
    def length(self) -> float:
        """Deck length = span [m]."""
        return self.span

    @property
    def supports(self) -> np.ndarray:
        """The two supports, ``[0, L]`` [m]."""
        return np.array([0.0, self.span])

    @property
    def angular_frequencies(self) -> np.ndarray:
        """Circular natural frequencies ``w_n`` [rad/s]."""
        c = np.sqrt(self.flexural_rigidity / (self.mass_per_length * self.span**4))
        return (self.modes * np.pi) ** 2 * c

    @property
    def damping_ratios(self) -> np.ndarray:
        """Damping ratio of each mode [-]."""
        return self._xi

    @property
    def modal_mass(self) -> float:
        """Modal mass ``M_n = m L / 2`` of every mode [kg]."""
        return 0.5 * self.mass_per_length * self.span

    @property
    def modal_masses(self) -> np.ndarray:
        """Modal mass of each mode, all ``m L / 2`` [kg]."""
        return np.full(self.n_modes, self.modal_mass)

    @property
    def total_mass(self) -> float:
        """Mass of the span [kg]."""
        return self.mass_per_length * self.span

    def mode_shapes(self, x) -> np.ndarray:
        """Mode shapes ``sin(n pi x / L)`` at positions ``x`` (zero off the span).

        Parameters
        ----------
        x : array_like
            Positions from the left support [m].

        Returns
        -------
        numpy.ndarray
            Shape ``(n_modes,) + x.shape``.
        """
        x = V.finite_array("x", x)
        on = (x >= 0.0) & (x <= self.span)
        phi = np.sin(np.multiply.outer(self.modes, np.pi * x / self.span))
        return np.where(on, phi, 0.0)

    def mode_slopes(self, x) -> np.ndarray:
        """Mode slopes ``(n pi / L) cos(n pi x / L)`` at ``x`` [1/m] (zero off the span).

        Parameters
        ----------
        x : array_like
            Positions from the left support [m].
        """
        x = V.finite_array("x", x)
        on = (x >= 0.0) & (x <= self.span)
        k = (self.modes * np.pi / self.span).reshape((-1,) + (1,) * x.ndim)
        d = k * np.cos(np.multiply.outer(self.modes, np.pi * x / self.span))
        return np.where(on, d, 0.0)

    def _modes_on_grid(self, x0, step, n_points, offsets, slope_scale=1.0):
        """Mode shapes and scaled slopes along a constant-speed crossing (the engine's tables).

        As :meth:`BeamBridge._modes_on_grid`, about ten times faster: only the positions on the
        span are evaluated (an axle's path is monotone, so they are one run of points per axle,
        cut with the same ``0 <= x <= L`` test as :meth:`mode_shapes`), with one sine and one
        cosine of ``theta = pi x / L`` per point; ``sin(n theta)`` and ``cos(n theta)`` follow
        for ``n <= _BLOCK`` from the Chebyshev recurrence ``s_{n+1} = 2 cos(theta) s_n -
        s_{n-1}`` (its rounding error grows with ``n``), and above by angle addition onto
        those from direct ``sin(q _BLOCK theta)``, ``cos(q _BLOCK theta)``. The tables agree
        with :meth:`mode_shapes` and :meth:`mode_slopes` (over ``n pi / L``) to a few 1e-15 at
        5 modes and within the direct evaluation's own rounding error (``~ n eps``) at 60.
        Parameters and returns as there.
        """
        offsets = np.asarray(offsets, dtype=float)
        if not (step > 0 and np.isfinite(x0) and np.isfinite(step) and offsets.ndim == 2
                and np.all(np.isfinite(offsets))):
            return super()._modes_on_grid(x0, step, n_points, offsets, slope_scale)
        L, nm = self.span, self.n_modes
        G, K = offsets.shape
        front = x0 + step * np.arange(n_points)
        phi = np.zeros((G, n_points, K, nm))
        dphi = np.zeros((G, n_points, K, nm))
        runs, parts = [], []
        for g in range(G):
            for k in range(K):
                x = front - offsets[g, k]              # non-decreasing: the on-span points
                a = int(np.searchsorted(x, 0.0, "left"))   # are the run [a, b)
                b = int(np.searchsorted(x, L, "right"))
                if b > a:
                    runs.append((g, k, a, b))
                    parts.append(x[a:b])
        if not runs:
            return phi, dphi
        theta = np.pi * np.concatenate(parts) / L
        S = np.empty((nm, theta.size))                  # sin(n theta), n = 1 .. nm
        C = np.empty((nm, theta.size))                  # cos(n theta)
        np.sin(theta, out=S[0])
        np.cos(theta, out=C[0])
        two_c = 2.0 * C[0]
        for i in range(1, min(nm, _BLOCK)):
            np.multiply(two_c, S[i - 1], out=S[i])
            np.multiply(two_c, C[i - 1], out=C[i])
            if i == 1:                                  # sin 0 = 0, cos 0 = 1
                C[i] -= 1.0
            else:
                S[i] -= S[i - 2]
                C[i] -= C[i - 2]
        # higher modes n = q B + r from the first block by angle addition (no error growth)
        tmp = np.empty_like(theta)
        for q0 in range(_BLOCK, nm, _BLOCK):
            sq, cq = np.sin(q0 * theta), np.cos(q0 * theta)
            for r in range(min(_BLOCK, nm - q0)):
                i = q0 + r
                np.multiply(sq, C[r], out=S[i])
                S[i] += np.multiply(cq, S[r], out=tmp)
                np.multiply(cq, C[r], out=C[i])
                C[i] -= np.multiply(sq, S[r], out=tmp)
        C *= (slope_scale * np.pi / L * self.modes)[:, None]
        at = 0
        for g, k, a, b in runs:
            phi[g, a:b, k] = S[:, at:at + b - a].T
            dphi[g, a:b, k] = C[:, at:at + b - a].T
            at += b - a
        return phi, dphi

    def modal_coefficients(self, response: Response) -> np.ndarray:
        """Response of each sine mode at unit amplitude (closed forms).

        Deflection ``sin(k x)``, moment ``EI k^2 sin(k x)``, shear ``EI k^3 cos(k x)``, reactions
        ``EI k^3`` (left) and ``-EI k^3 cos(n pi)`` (right), with ``k = n pi / L``.

        Parameters
        ----------
        response : Response
            A :mod:`dlfkit.responses` response on this bridge.
        """
        (response,) = self.check_responses(response)
        k = self.modes * np.pi / self.span
        ei = self.flexural_rigidity
        if isinstance(response, Deflection):
            return np.sin(k * response.x)
        if isinstance(response, Moment):
            return ei * k**2 * np.sin(k * response.x)
        if isinstance(response, Shear):
            return ei * k**3 * np.cos(k * response.x)
        if isinstance(response, Reaction):
            sign = 1.0 if response.support == 0 else -np.cos(self.modes * np.pi)
            return ei * k**3 * sign
        raise TypeError(f"SimplySupported has no modal coefficients for {type(response).__name__}")

    def influence(self, response: Response, positions) -> np.ndarray:
        """Exact static influence line of ``response`` for a unit downward load [unit/N].

        Parameters
        ----------
        response : Response
            A :mod:`dlfkit.responses` response on this bridge.
        positions : array_like
            Load positions from the left support [m]; loads off the span carry nothing.
        """
        (response,) = self.check_responses(response)
        a = V.finite_array("positions", positions)
        L = self.span
        on = (a >= 0) & (a <= L)
        if isinstance(response, Deflection):
            x = response.x
            lo, hi = np.minimum(a, x), np.maximum(a, x)
            b = L - hi
            g = b * lo * (L**2 - b**2 - lo**2) / (6.0 * L * self.flexural_rigidity)
        elif isinstance(response, Moment):
            x = response.x
            g = np.where(a <= x, a * (L - x), x * (L - a)) / L
        elif isinstance(response, Shear):
            x = response.x
            right_of = (a > x) | ((a == x) & (response.side == "left"))
            g = np.where(right_of, (L - a) / L, -a / L)
        elif isinstance(response, Reaction):
            g = (L - a) / L if response.support == 0 else a / L
        else:
            raise TypeError(f"SimplySupported has no influence line for {type(response).__name__}")
        return np.where(on, g, 0.0)

    # ---------------------------------------------------------------- statics
    def static_deflection(self, x, positions, loads) -> np.ndarray:
        """Exact static deflection at ``x`` under point loads (beam influence line).

        Loads off the span (position < 0 or > L) carry no load onto the bridge.

        Parameters
        ----------
        x : float or array_like
            Where the deflection is wanted [m], in [0, L].
        positions : array_like
            Load positions from the left support [m]; any shape, the last axis indexes loads.
        loads : array_like
            Downward point loads [N], broadcastable against ``positions``.

        Returns
        -------
        numpy.ndarray
            Downward deflection [m], shape ``broadcast(positions, loads).shape[:-1] + x.shape``.
        """
        x = V.finite_array("x", x)
        if np.any((x < 0) | (x > self.span)):
            raise ValueError(f"x must be within the span [0, {self.span}] m")
        a = V.finite_array("positions", positions)
        P = V.finite_array("loads", loads)
        a, P = np.broadcast_arrays(np.atleast_1d(a), np.atleast_1d(P))
        L, ei = self.span, self.flexural_rigidity
        # Influence coefficient of a unit load at a for the deflection at x (Maxwell symmetric):
        # x <= a: b x (L^2 - b^2 - x^2) / (6 L EI) with b = L - a; else swap the roles.
        aa = a[..., None, :] if x.ndim else a
        xx = x[..., None] if x.ndim else x
        lo = np.minimum(aa, xx)
        hi = np.maximum(aa, xx)
        b = L - hi
        g = b * lo * (L**2 - b**2 - lo**2) / (6.0 * L * ei)
        g = np.where((aa >= 0) & (aa <= L), g, 0.0)
        PP = P[..., None, :] if x.ndim else P
        return np.sum(g * PP, axis=-1)

    @property
    def midspan(self) -> Deflection:
        """The paper's response, the deflection at midspan."""
        return Deflection(0.5 * self.span)

    def midspan_influence(self, positions) -> np.ndarray:
        """Static midspan deflection per unit load at ``positions`` [m/N] (zero off span).

        Parameters
        ----------
        positions : array_like
            Load positions from the left support [m].
        """
        return self.influence(self.midspan, positions)

    def static_midspan_deflection(self, positions, loads) -> np.ndarray:
        """Exact static midspan deflection under point loads [m] (``P L^3 / 48 EI`` at midspan).

        Parameters
        ----------
        positions : array_like
            Load positions [m]; the last axis indexes the loads.
        loads : array_like
            Downward point loads [N], broadcastable against ``positions``.
        """
        return self.static_response(self.midspan, positions, loads)

    def modal_static_midspan_deflection(self, positions, loads) -> np.ndarray:
        """Static midspan deflection from the truncated modal series (for convergence checks).

        Parameters
        ----------
        positions : array_like
            Load positions [m]; the last axis indexes the loads.
        loads : array_like
            Downward point loads [N].
        """
        return self.modal_static_response(self.midspan, positions, loads)


#: The paper's bridge type under its historical name: ``dlfkit.Bridge is SimplySupported``.
Bridge = SimplySupported


def fryba_modal_coordinates(t, force: float, speed: float, bridge: SimplySupported) -> np.ndarray:
    """Closed-form modal coordinates under a constant force crossing a damped simple beam [m].

    Each mode ``j`` obeys ``z'' + 2 xi w z' + w^2 z = (2P/(mL)) sin(Omega t)``,
    ``Omega = j pi v / L``, from rest while the force is on the span (``0 <= t <= L/v``), then
    vibrates freely (docs/model.md §11.1; Frýba's solution with the paper's modal damping). The
    force enters at ``t = 0``; the deflection is ``y(x, t) = sum_j sin(j pi x / L) z_j(t)``.

    Parameters
    ----------
    t : array_like
        Times from the force's entry [s].
    force : float
        The force [N], downward.
    speed : float
        Its speed [m/s].
    bridge : SimplySupported
        The beam (its modes and damping ratios are used; underdamped modes only).

    Returns
    -------
    numpy.ndarray
        ``z_j(t)`` [m], shape ``(n_modes,) + t.shape``.
    """
    t = np.asarray(t, dtype=float)
    L, m = bridge.span, bridge.mass_per_length
    F0 = 2.0 * float(force) / (m * L)
    T = L / float(speed)
    out = np.empty((bridge.n_modes,) + t.shape)
    for i, (j, w, xi) in enumerate(zip(bridge.modes, bridge.angular_frequencies,
                                       bridge.damping_ratios)):
        W = j * np.pi * speed / L
        D = (w**2 - W**2) ** 2 + (2 * xi * w * W) ** 2
        wd = w * np.sqrt(1 - xi**2)
        A = 2 * xi * w * W * F0 / D
        B = F0 * W / (D * wd) * (2 * xi**2 * w**2 - (w**2 - W**2))

        def z(tt):
            return (F0 / D * ((w**2 - W**2) * np.sin(W * tt) - 2 * xi * w * W * np.cos(W * tt))
                    + np.exp(-xi * w * tt) * (A * np.cos(wd * tt) + B * np.sin(wd * tt)))

        def zdot(tt):
            return (F0 / D * ((w**2 - W**2) * W * np.cos(W * tt)
                              + 2 * xi * w * W**2 * np.sin(W * tt))
                    + np.exp(-xi * w * tt) * ((wd * B - xi * w * A) * np.cos(wd * tt)
                                              - (wd * A + xi * w * B) * np.sin(wd * tt)))

        z0, v0 = z(T), zdot(T)
        tau = np.maximum(t - T, 0.0)      # the free phase only matters after T (no overflow)
        free = np.exp(-xi * w * tau) * (z0 * np.cos(wd * tau)
                                        + (v0 + xi * w * z0) / wd * np.sin(wd * tau))
        out[i] = np.where(t <= T, z(t), free)
    return out


def fryba_midspan_deflection(t, force: float, speed: float, bridge: SimplySupported) -> np.ndarray:
    """Closed-form midspan deflection under a constant force crossing a damped simple beam [m].

    The modal sum ``sum_j sin(j pi / 2) z_j(t)`` of :func:`fryba_modal_coordinates`.

    Parameters
    ----------
    t : array_like
        Times from the force's entry [s].
    force : float
        The force [N], downward.
    speed : float
        Its speed [m/s].
    bridge : SimplySupported
        The beam (its modes and damping ratios are used).

    Returns
    -------
    numpy.ndarray
        Downward midspan deflection [m] summed over ``bridge.n_modes`` modes.
    """
    z = fryba_modal_coordinates(t, force, speed, bridge)
    return np.tensordot(np.sin(bridge.modes * np.pi / 2), z, axes=(0, 0))


def fryba_response(t, force: float, speed: float, bridge: SimplySupported,
                   response: Response, *, static_correction: bool = True) -> np.ndarray:
    """Closed-form response to a constant force crossing a damped simple beam.

    With the static correction (mode acceleration), the exact static response under the force
    at ``v t`` plus each mode's dynamic part, ``R = P I_R(v t) + sum_j r_j (z_j - z_j,static)``
    with ``z_j,static = P phi_j(v t) / (M_j w_j^2)``; without it the plain modal series
    ``sum_j r_j z_j``. ``r_j`` are the closed-form modal coefficients
    (:meth:`SimplySupported.modal_coefficients`), ``z_j`` Frýba's solution.

    Parameters
    ----------
    t : array_like
        Times from the force's entry [s].
    force : float
        The force [N], downward.
    speed : float
        Its speed [m/s].
    bridge : SimplySupported
        The beam.
    response : Response
        Which response (:mod:`dlfkit.responses`).
    static_correction : bool
        Mode acceleration (default) or plain modal superposition.

    Returns
    -------
    numpy.ndarray
        The response history [its unit], shape of ``t``.
    """
    t = np.asarray(t, dtype=float)
    z = fryba_modal_coordinates(t, force, speed, bridge)
    r = bridge.modal_coefficients(response)
    out = np.tensordot(r, z, axes=(0, 0))
    if static_correction:
        x = float(speed) * t
        on = x <= bridge.span
        zs = float(force) * bridge.mode_shapes(np.where(on, x, -1.0)) / (
            bridge.modal_masses * bridge.angular_frequencies ** 2)[:, None]
        out = out - np.tensordot(r, zs, axes=(0, 0)) + float(force) * bridge.influence(
            response, np.where(on, x, -1.0))
    return out
