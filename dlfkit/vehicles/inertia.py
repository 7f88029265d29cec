"""Pitch inertia of a truck body with a trapezoidal mass distribution (Hwang & Nowak Eqs 2-3)."""

from __future__ import annotations

from .. import _validate as V

__all__ = ["trapezoid_inertia", "body_pitch_inertia"]


def trapezoid_inertia(density, p, q, h) -> float:
    """Pitch inertia of a trapezoidal mass strip about its centroid (paper Eq 2).

    Parameters
    ----------
    density : float
        Mass per unit area of the planar trapezoid [kg/m^2], > 0.
    p, q : float
        The parallel (vertical) sides [m], >= 0, not both zero.
    h : float
        Length between them [m], > 0.

    Returns
    -------
    float
        ``rho h^3 (p^2 + 4 p q + q^2) / (36 (p + q))`` [kg m^2].
    """
    rho = V.positive("density", density, "kg/m^2")
    p, q = V.nonnegative("p", p, "m"), V.nonnegative("q", q, "m")
    h = V.positive("h", h, "m")
    if p + q <= 0:
        raise ValueError("p + q must be > 0 m")
    return rho * h**3 * (p * p + 4 * p * q + q * q) / (36.0 * (p + q))


def body_pitch_inertia(mass, a, b, c, *, clip: bool = False) -> float:
    """Pitch inertia of a truck body with a trapezoidal mass distribution (paper Eq 3).

    ``I = (W/6) [4 (r^2 + r + 1) a b + (2 r^2 + 2 r - 1)(a^2 + b^2)]``, ``r = c / (a + b)``,
    which equals ``(W/6)(4 A B - A^2 - B^2)`` with body ends ``A = a + c``, ``B = b + c`` from
    the mass centre (docs/model.md §2.1 [D]).

    Parameters
    ----------
    mass : float
        Body mass ``W`` [kg], > 0.
    a, b : float
        Mass centre to front and to rear support (axle or kingpin) [m], > 0.
    c : float
        Body overhang beyond each support [m], >= 0.
    clip : bool
        If the mass centre lies outside the middle third of the body (no trapezoid with
        non-negative sides has it), use the nearest valid trapezoid - a triangle,
        ``W (A + B)^2 / 18`` - instead of raising [A] (docs/model.md §2.1).

    Returns
    -------
    float
        Pitch inertia about the mass centre [kg m^2].

    Raises
    ------
    ValueError
        If the ends do not form a trapezoid with non-negative sides
        (``A / (A + B)`` outside [1/3, 2/3]) and ``clip`` is False.
    """
    W = V.positive("mass", mass, "kg")
    a, b = V.positive("a", a, "m"), V.positive("b", b, "m")
    c = V.nonnegative("c", c, "m")
    A, B = a + c, b + c
    ratio = A / (A + B)
    if not (1.0 / 3.0 - 1e-12 <= ratio <= 2.0 / 3.0 + 1e-12):
        if clip:
            return W * (A + B) ** 2 / 18.0
        raise ValueError(f"body ends a+c={A:.3f} m and b+c={B:.3f} m from the mass centre give "
                         f"(a+c)/(a+b+2c) = {ratio:.3f}; a trapezoid needs it in [1/3, 2/3]")
    r = c / (a + b)
    return W / 6.0 * (4.0 * (r * r + r + 1.0) * a * b + (2 * r * r + 2 * r - 1.0) * (a * a + b * b))
