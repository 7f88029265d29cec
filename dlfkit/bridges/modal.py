"""A bridge given by its own tabulated modes (e.g. exported from a finite-element program).

:class:`ModalBridge` takes mode shapes on a grid ``x`` along the wheel path (``x[0] = 0``,
``x[-1]`` = deck length), their natural frequencies and modal masses, and gives the engine what
:class:`~dlfkit.bridges.BeamBridge` asks for:

* ``mode_shapes`` / ``mode_slopes`` - cubic spline (:class:`scipy.interpolate.CubicSpline`,
  not-a-knot) through the tabulated values and its derivative, zero off the deck. The error
  is ``O(h^4)`` in the shapes and ``O(h^3)`` in the slopes for a grid spacing ``h``: about
  20 points per half-wave of the highest mode used give 1e-5 in the slopes.
* ``influence(Deflection(x_r), a)`` - the user's own influence line if given, otherwise the
  modal flexibility of **all** tabulated modes,
  ``sum_n phi_n(x_r) phi_n(a) / (M_n w_n^2)``. Only the first ``n_modes`` modes run
  dynamically; the rest enter quasi-statically through this sum (a residual-flexibility
  correction, the engine adds the static part of every tabulated mode). Its truncation error
  is the tail of the series beyond the last tabulated mode: for a beam the terms fall like
  ``n^-4`` so the tail is about ``N/3`` times the last term, of order
  :meth:`ModalBridge.deflection_truncation` (the last mode's contribution); e.g. 20 modes of a
  simple span leave about 1e-5 of the midspan deflection.
* ``influence`` of other responses - the user's influence lines (tabulated on ``x``, linear
  between grid points, so exact at grid points; give the response points on the grid).
* ``modal_coefficients`` - deflection: ``phi_n(x_r)``; any other response from its influence
  line, ``r_n = w_n^2 int m(x) phi_n(x) I_R(x) dx``: the inertia load ``m w_n^2 phi_n`` of a
  mode deflects the beam statically into that mode, so this is exact for a continuum (it
  needs ``mass_per_length``). The integral is done exactly for the interpolants (3-point
  Gauss-Legendre in every grid interval: spline x linear x linear). With the response point
  on the grid, a continuous influence line with a kink (moment, reaction) gives ``O(h^2)``
  accuracy; a shear line jumps at the response point and the interval holding the jump is
  smeared, an ``O(k h)`` relative error (``k`` the mode's wavenumber): use a fine grid.

CSV format (:meth:`ModalBridge.to_csv`, :meth:`ModalBridge.from_csv`)::

    x_m,mode_1,mode_2,...,mode_N[,mass_per_length_kg_m]
    frequency_hz,3.93,15.7,...          <- natural frequencies [Hz] (optional row)
    modal_mass_kg,39300,39300,...       <- modal masses [kg] (optional row; absent = 1)
    0.0,0.0,0.0,...
    0.1,0.0103,0.0206,...               <- one row per grid point: x [m], shapes [-]

The labelled rows come first (their first cell is the label, the optional last column is left
empty there); every other row is a grid point. Frequencies and modal masses may instead be
given as arguments to :meth:`ModalBridge.from_csv` (arguments win).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field

import numpy as np

from .. import _validate as V
from ..responses import Deflection, Response
from .base import BeamBridge, damping_array

__all__ = ["ModalBridge"]

_G3_X, _G3_W = np.polynomial.legendre.leggauss(3)


def _cell(path, line, column, text) -> float:
    """One number of a modes CSV, or an error naming file, line and column (issue #19)."""
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"path {path!s}, line {line}, column {column!r}: {text!r} is not a "
                         f"number") from None


def _check_mass_normalised(x, phi, m):
    """Without ``modal_masses`` the shapes are taken as mass-normalised (1 kg): check it
    against ``mass_per_length`` (refuse if not, naming the masses), or warn if it cannot be."""
    import warnings
    if m is None:
        warnings.warn("ModalBridge: no modal_masses, so each shape is taken as mass-normalised "
                      "(modal mass 1 kg); give modal_masses [kg], or mass_per_length to have "
                      "this checked", UserWarning, stacklevel=4)
        return
    mm = np.trapezoid(np.broadcast_to(m, x.shape) * phi ** 2, x, axis=1)
    if np.any(np.abs(mm - 1.0) > 0.01):
        raise ValueError(f"ModalBridge: no modal_masses were given, so the shapes must be "
                         f"mass-normalised (int m phi^2 dx = 1 kg), but with mass_per_length "
                         f"they hold {np.array2string(mm, precision=4)} kg; pass "
                         f"modal_masses=those values, or mass-normalised shapes")


@dataclass(frozen=True, eq=False)
class ModalBridge(BeamBridge):
    """A bridge defined by tabulated mode shapes (see the module docstring for the method).

    Parameters
    ----------
    x : array_like
        Grid along the wheel path [m], strictly increasing, ``x[0] = 0``; the deck is
        ``[0, x[-1]]``. At least 4 points.
    shapes : array_like
        Mode shapes on the grid [-], shape ``(n_tab_modes, len(x))``.
    frequencies : array_like
        Natural frequency of each tabulated mode [Hz], > 0, ascending.
    modal_masses : array_like or None
        Modal mass ``int m phi_n^2 dx`` of each tabulated mode [kg], > 0. None (default):
        the shapes are mass-normalised (modal mass 1 kg). After construction the attribute
        holds the masses of the ``n_modes`` modes run dynamically.
    damping_ratio : float or sequence of float
        Modal damping ratio [-], >= 0, one number or one per dynamic mode (overdamped
        modes accepted). Default 0.02.
    n_modes : int or None
        Number of modes run dynamically, 1..n_tab_modes. Default all tabulated.
    mass_per_length : float, array_like or None
        Mass per length [kg/m], > 0: one number or one per grid point. Needed only for
        :meth:`modal_coefficients` of responses other than deflection.
    supports : array_like or None
        Support positions [m], increasing, in ``[0, x[-1]]``, at least two. Default
        ``(x[0], x[-1])``.
    influence_lines : dict or None
        ``{Response: values on the grid x}`` - the user's static influence lines per unit
        downward load [response unit / N]. A deflection without one is built from the modes.
    """

    x: np.ndarray
    shapes: np.ndarray
    frequencies: np.ndarray
    modal_masses: np.ndarray | None = None
    damping_ratio: float | tuple = 0.02
    n_modes: int | None = None
    mass_per_length: float | np.ndarray | None = None
    supports: np.ndarray | None = None
    influence_lines: dict | None = None
    _mm_all: np.ndarray = field(init=False, repr=False)
    _w_all: np.ndarray = field(init=False, repr=False)
    _xi: np.ndarray = field(init=False, repr=False)
    _spline: object = field(init=False, repr=False)
    _dspline: object = field(init=False, repr=False)

    def __post_init__(self):
        x = V.finite_array("x", self.x, ndim=(1,))
        if x.size < 4:
            raise ValueError(f"x must have at least 4 grid points [m], got {x.size}")
        if x[0] != 0.0:
            raise ValueError(f"x must start at 0 m (the left end of the deck), got x[0]={x[0]}")
        if np.any(np.diff(x) <= 0):
            raise ValueError("x must be strictly increasing [m]")
        phi = V.finite_array("shapes", self.shapes, ndim=(1, 2))
        phi = np.atleast_2d(phi)
        if phi.shape[1] != x.size:
            raise ValueError(f"shapes must have shape (n_tab_modes, len(x)={x.size}), "
                             f"got {phi.shape}")
        n_tab = phi.shape[0]
        f = V.finite_array("frequencies", self.frequencies, ndim=(0, 1)).ravel()
        if f.size != n_tab:
            raise ValueError(f"frequencies must have one value per tabulated mode ({n_tab}), "
                             f"got {f.size}")
        if np.any(f <= 0):
            raise ValueError("frequencies must be > 0 Hz")
        if np.any(np.diff(f) < 0):
            raise ValueError("frequencies must be in ascending order [Hz]")
        if self.modal_masses is None:
            mm = np.ones(n_tab)
        else:
            mm = V.finite_array("modal_masses", self.modal_masses, ndim=(0, 1)).ravel()
            if mm.size != n_tab:
                raise ValueError(f"modal_masses must have one value per tabulated mode "
                                 f"({n_tab}), got {mm.size}")
            if np.any(mm <= 0):
                raise ValueError("modal_masses must be > 0 kg")
        n = n_tab if self.n_modes is None else self.n_modes
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= n_tab:
            raise ValueError(f"n_modes must be an integer in 1..{n_tab} (the tabulated modes), "
                             f"got {self.n_modes!r}")
        n = int(n)
        xi = damping_array(self.damping_ratio, n)
        m = self.mass_per_length
        if m is not None:
            m = V.finite_array("mass_per_length", m, ndim=(0, 1))
            if m.ndim == 1 and m.size != x.size:
                raise ValueError(f"mass_per_length must be one number or one per grid point "
                                 f"({x.size}) [kg/m], got {m.size}")
            if np.any(m <= 0):
                raise ValueError("mass_per_length must be > 0 kg/m")
            m = float(m) if m.ndim == 0 else _ro(m)
        if self.modal_masses is None:       # issue #19: never take 1 kg modes silently
            _check_mass_normalised(x, phi, m)
        L = float(x[-1])
        if self.supports is None:
            sup = np.array([0.0, L])
        else:
            sup = V.finite_array("supports", self.supports, ndim=(1,))
            if sup.size < 2 or np.any(np.diff(sup) <= 0) or sup[0] < 0 or sup[-1] > L:
                raise ValueError(f"supports must be two or more increasing positions in "
                                 f"[0, {L:g}] m, got {sup}")
        set_ = object.__setattr__
        set_(self, "x", _ro(x))
        set_(self, "shapes", _ro(phi))
        set_(self, "frequencies", _ro(f))
        set_(self, "_mm_all", _ro(mm))
        set_(self, "modal_masses", _ro(mm[:n]))
        set_(self, "_w_all", _ro(2.0 * np.pi * f))
        set_(self, "n_modes", n)
        set_(self, "_xi", xi)
        set_(self, "damping_ratio", float(xi[0]) if np.ndim(self.damping_ratio) == 0
             else tuple(float(v) for v in xi))
        set_(self, "mass_per_length", m)
        set_(self, "supports", _ro(sup))
        from scipy.interpolate import CubicSpline   # not at import: ~0.15 s
        spl = CubicSpline(x, phi, axis=1)
        set_(self, "_spline", spl)
        set_(self, "_dspline", spl.derivative())
        lines = {}
        for r, vals in dict(self.influence_lines or {}).items():
            if not isinstance(r, Response):
                raise TypeError("influence_lines keys must be dlfkit.responses.Response objects, "
                                f"got {type(r).__name__}")
            r.check(self)
            v = V.finite_array(f"influence_lines[{r.name}]", vals, ndim=(1,))
            if v.size != x.size:
                raise ValueError(f"influence_lines[{r.name}] must have one value per grid point "
                                 f"({x.size}), got {v.size}")
            lines[r] = _ro(v)
        set_(self, "influence_lines", lines)

    # ---------------------------------------------------------------- constructors
    @classmethod
    def from_bridge(cls, bridge: BeamBridge, x, responses=(), **kwargs) -> "ModalBridge":
        """Tabulate another bridge's modes (and optionally influence lines) on a grid.

        Parameters
        ----------
        bridge : BeamBridge
            The bridge; all its ``bridge.n_modes`` modes are tabulated.
        x : array_like
            Grid [m], from 0 to ``bridge.length``.
        responses : sequence of Response
            Responses whose exact influence lines ``bridge.influence`` are tabulated too.
        **kwargs
            ``n_modes``, ``damping_ratio`` (default the bridge's), ``mass_per_length``
            (default the bridge's, if it has one; one value per span is sampled on the grid,
            so a jump of mass at a pier is smeared over one grid interval), ``supports``
            (default the bridge's).
        """
        x = V.finite_array("x", x, ndim=(1,))
        if x.size and not np.isclose(x[-1], bridge.length, rtol=1e-12, atol=0):
            raise ValueError(f"x must end at the bridge length {bridge.length:g} m, got {x[-1]}")
        n = kwargs.get("n_modes") or bridge.n_modes
        kwargs.setdefault("damping_ratio", tuple(bridge.damping_ratios[:n]))
        kwargs.setdefault("supports", bridge.supports)
        if "mass_per_length" not in kwargs and getattr(bridge, "mass_per_length", None) is not None:
            m = bridge.mass_per_length
            if np.ndim(m) == 0:
                kwargs["mass_per_length"] = float(m)
            else:                                 # one value per span: sample on the grid
                sup = bridge.supports
                j = np.clip(np.searchsorted(sup, x, side="right") - 1, 0, len(m) - 1)
                kwargs["mass_per_length"] = np.asarray(m, dtype=float)[j]
        lines = {r: bridge.influence(r, x) for r in bridge.check_responses(responses)} \
            if len(tuple(responses)) else None
        return cls(x=x, shapes=bridge.mode_shapes(x), frequencies=bridge.natural_frequencies,
                   modal_masses=bridge.modal_masses, influence_lines=lines, **kwargs)

    @classmethod
    def from_csv(cls, path, frequencies=None, modal_masses=None, **kwargs) -> "ModalBridge":
        """Read tabulated modes from a CSV file (format in the module docstring).

        Parameters
        ----------
        path : str or path-like
            The CSV file.
        frequencies : array_like or None
            Natural frequencies [Hz]; default the file's ``frequency_hz`` row (one is needed).
        modal_masses : array_like or None
            Modal masses [kg]; default the file's ``modal_mass_kg`` row, else 1 kg.
        **kwargs
            Any other :class:`ModalBridge` argument (``damping_ratio``, ``n_modes``,
            ``supports``, ``influence_lines``, ``mass_per_length`` overriding the column).
        """
        with open(path, newline="") as fh:
            rows = [r for r in csv.reader(fh) if r and any(c.strip() for c in r)]
        if not rows:
            raise ValueError(f"path {path!s}: the CSV file is empty")
        head = [c.strip() for c in rows[0]]
        if not head or head[0] != "x_m":
            raise ValueError(f"path {path!s}: the first column must be 'x_m', got {head[:1]}")
        mode_cols = [i for i, c in enumerate(head) if c.startswith("mode_")]
        if not mode_cols:
            raise ValueError(f"path {path!s}: no 'mode_1', 'mode_2', ... columns")
        expect = [f"mode_{k}" for k in range(1, len(mode_cols) + 1)]
        if [head[i] for i in mode_cols] != expect:
            raise ValueError(f"path {path!s}: mode columns must be {expect}")
        m_col = head.index("mass_per_length_kg_m") if "mass_per_length_kg_m" in head else None
        labelled, grid = {}, []
        for k, r in enumerate(rows[1:], start=2):
            key = r[0].strip()
            try:
                float(key)
            except ValueError:
                if key not in ("frequency_hz", "modal_mass_kg"):
                    raise ValueError(f"path {path!s}, line {k}: unknown row label {key!r} "
                                     "(allowed: frequency_hz, modal_mass_kg)") from None
                if len(r) <= max(mode_cols):
                    raise ValueError(f"path {path!s}, line {k}: expected {len(head)} values")
                labelled[key] = [_cell(path, k, head[i], r[i]) for i in mode_cols]
                continue
            if len(r) < len(head):
                raise ValueError(f"path {path!s}, line {k}: expected {len(head)} values")
            grid.append([_cell(path, k, h, c) for h, c in zip(head, r[:len(head)])])
        g = np.array(grid, dtype=float)
        if g.ndim != 2 or g.shape[0] == 0:
            raise ValueError(f"path {path!s}: no grid rows")
        if frequencies is None:
            if "frequency_hz" not in labelled:
                raise ValueError("frequencies must be given (argument or a 'frequency_hz' row)")
            frequencies = labelled["frequency_hz"]
        if modal_masses is None:
            modal_masses = labelled.get("modal_mass_kg")
        if m_col is not None and "mass_per_length" not in kwargs:
            kwargs["mass_per_length"] = g[:, m_col]
        return cls(x=g[:, 0], shapes=g[:, mode_cols].T, frequencies=frequencies,
                   modal_masses=modal_masses, **kwargs)

    def to_csv(self, path) -> None:
        """Write the tabulated modes (all of them) in the CSV format of the module docstring.

        Parameters
        ----------
        path : str or path-like
            Where to write.
        """
        n_tab = self.shapes.shape[0]
        has_m = self.mass_per_length is not None
        head = ["x_m"] + [f"mode_{k}" for k in range(1, n_tab + 1)]
        head += ["mass_per_length_kg_m"] if has_m else []
        extra = [""] if has_m else []
        m = np.broadcast_to(self.mass_per_length, self.x.shape) if has_m else None
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(head)
            w.writerow(["frequency_hz"] + [repr(float(v)) for v in self.frequencies] + extra)
            w.writerow(["modal_mass_kg"] + [repr(float(v)) for v in self._mm_all] + extra)
            for i, xi in enumerate(self.x):
                row = [repr(float(xi))] + [repr(float(v)) for v in self.shapes[:, i]]
                w.writerow(row + ([repr(float(m[i]))] if has_m else []))

    # ---------------------------------------------------------------- BeamBridge
    @property
    def length(self) -> float:
        """Deck length ``x[-1]`` [m]."""
        return float(self.x[-1])

    @property
    def angular_frequencies(self) -> np.ndarray:
        """Circular natural frequencies of the dynamic modes [rad/s]."""
        return self._w_all[:self.n_modes]

    @property
    def damping_ratios(self) -> np.ndarray:
        """Damping ratio of each dynamic mode [-]."""
        return self._xi

    @property
    def n_tabulated(self) -> int:
        """Number of tabulated modes (all enter the deflection influence lines)."""
        return int(self.shapes.shape[0])

    def _all_shapes(self, x, deriv=False):
        x = V.finite_array("x", x)
        spl = self._dspline if deriv else self._spline
        on = (x >= 0.0) & (x <= self.length)
        out = spl(np.clip(x, 0.0, self.length))          # (n_tab,) + x.shape
        return np.where(on, out, 0.0)

    def mode_shapes(self, x) -> np.ndarray:
        """Spline-interpolated mode shapes at ``x`` [-], ``(n_modes,) + x.shape``, 0 off deck.

        Parameters
        ----------
        x : array_like
            Positions from the left end [m].
        """
        return self._all_shapes(x)[:self.n_modes]

    def mode_slopes(self, x) -> np.ndarray:
        """Derivative of the spline mode shapes at ``x`` [1/m], zero off the deck.

        Parameters
        ----------
        x : array_like
            Positions from the left end [m].
        """
        return self._all_shapes(x, deriv=True)[:self.n_modes]

    def _modal_flexibility(self, xr, a, modes=slice(None)):
        phi_r = self._all_shapes(xr)[modes]
        phi_a = self._all_shapes(a)[modes]
        k = (self._mm_all * self._w_all**2)[modes]
        return np.tensordot(phi_r / k, phi_a, axes=(0, 0))

    def influence(self, response: Response, positions) -> np.ndarray:
        """Static influence line per unit downward load [unit/N], zero off the deck.

        The user's line if given (linear between grid points); for a deflection without one,
        the modal flexibility of all tabulated modes (module docstring: accuracy).

        Parameters
        ----------
        response : Response
            A :mod:`dlfkit.responses` response on this bridge.
        positions : array_like
            Load positions from the left end [m], any shape.
        """
        (response,) = self.check_responses(response)
        a = V.finite_array("positions", positions)
        on = (a >= 0) & (a <= self.length)
        if response in self.influence_lines:
            g = np.interp(a, self.x, self.influence_lines[response])
        elif isinstance(response, Deflection):
            g = self._modal_flexibility(response.x, a)
        else:
            raise ValueError(self._no_line(response))
        return np.where(on, g, 0.0)

    def deflection_truncation(self, x, positions) -> np.ndarray:
        """Contribution of the last tabulated mode to the deflection influence line [m/N].

        An estimate of the truncation error of the modal-flexibility influence line (the
        omitted tail is of this order, about ``N/3`` times it for a beam's ``n^-4`` terms).

        Parameters
        ----------
        x : float
            Where the deflection is read [m].
        positions : array_like
            Load positions [m].
        """
        x = V.as_float("x", x)
        return self._modal_flexibility(x, positions, slice(-1, None))

    def _no_line(self, response):
        return (f"{response.name}: this ModalBridge has no influence line for it; give "
                f"influence_lines={{{type(response).__name__}(...): values on x}} (only a "
                "deflection can be built from the modes)")

    def modal_coefficients(self, response: Response) -> np.ndarray:
        """Response of each dynamic mode at unit modal amplitude, ``(n_modes,)``.

        Deflection: ``phi_n(x)``. Any other response: ``w_n^2 int m phi_n I_R dx`` from its
        influence line ``I_R`` (needs ``influence_lines`` and ``mass_per_length``).

        Parameters
        ----------
        response : Response
            A :mod:`dlfkit.responses` response on this bridge.
        """
        (response,) = self.check_responses(response)
        if isinstance(response, Deflection):
            return self.mode_shapes(response.x)
        if response not in self.influence_lines:
            raise ValueError(self._no_line(response))
        if self.mass_per_length is None:
            raise ValueError(f"{response.name}: modal coefficients from an influence line need "
                             "mass_per_length (kg/m, one number or one per grid point)")
        x = self.x
        h = 0.5 * np.diff(x)
        xq = (0.5 * (x[:-1] + x[1:])[:, None] + h[:, None] * _G3_X).ravel()
        wq = (h[:, None] * _G3_W).ravel()
        I = np.interp(xq, x, self.influence_lines[response])
        m = np.interp(xq, x, np.broadcast_to(self.mass_per_length, x.shape))
        phi = self._spline(xq)[:self.n_modes]
        return self.angular_frequencies**2 * (phi @ (m * I * wq))


def _ro(a):
    a = np.array(a, dtype=float)
    a.flags.writeable = False
    return a
