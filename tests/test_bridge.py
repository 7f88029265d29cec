"""Bridge: modal frequencies, static influence lines and mode-count convergence (closed forms)."""

import numpy as np
import pytest
import scipy.linalg

from dlfkit import Bridge, cantieni_frequency
from dlfkit.bridges.simple import PAPER_FLEXURAL_RIGIDITY
from dlfkit.units import KIPS_PER_FT


def test_cantieni_eq22_at_100ft():
    # Eq 22 at L = 30.48 m gives 3.9352 Hz (docs/model.md §4.2); the paper prints 3.935.
    assert cantieni_frequency(30.48) == pytest.approx(3.9352, abs=5e-4)


def test_paper_example_frequencies_and_implied_mass(paper_bridge):
    f = paper_bridge.natural_frequencies
    assert f[0] == pytest.approx(3.935, rel=1e-12)
    np.testing.assert_allclose(f, 3.935 * paper_bridge.modes**2, rtol=1e-12)
    # Implied mass 1.733 kip/ft (docs/model.md §4.2, [C]).
    w = paper_bridge.mass_per_length * 9.80665 / KIPS_PER_FT
    assert w == pytest.approx(1.733, abs=1e-3)
    assert paper_bridge.flexural_rigidity == pytest.approx(PAPER_FLEXURAL_RIGIDITY, rel=1e-12)


def test_frequencies_closed_form():
    b = Bridge(span=25.0, flexural_rigidity=2.87e9 * 2.9, mass_per_length=2303.0, n_modes=8)
    w = (b.modes * np.pi / 25.0) ** 2 * np.sqrt(2.87e9 * 2.9 / 2303.0)
    np.testing.assert_allclose(b.angular_frequencies, w, rtol=1e-12)
    # Quoted benchmark w1 = 30.02 rad/s (docs/model.md §11.2, [C]).
    assert b.angular_frequencies[0] == pytest.approx(30.02, abs=0.01)


def test_from_frequency_round_trip():
    b = Bridge.from_frequency(40.0, 2.5, 5000.0)
    assert b.natural_frequencies[0] == pytest.approx(2.5, rel=1e-12)
    c = Bridge.from_span(30.48, 2578.7)
    assert c.natural_frequencies[0] == pytest.approx(cantieni_frequency(30.48), rel=1e-12)


def test_static_midspan_point_load_pl3_48ei(paper_bridge):
    b, P = paper_bridge, 100e3
    exact = P * b.span**3 / (48 * b.flexural_rigidity)
    assert b.static_midspan_deflection([b.span / 2], [P]) == pytest.approx(exact, rel=1e-12)
    assert b.static_deflection(b.span / 2, [b.span / 2], [P]) == pytest.approx(exact, rel=1e-12)


def test_general_influence_line_against_textbook(paper_bridge):
    # Deflection at x under P at a (x <= a): P b x (L^2 - b^2 - x^2) / (6 L EI), b = L - a.
    b, P = paper_bridge, 1.0
    L, EI = b.span, b.flexural_rigidity
    a = 0.7 * L
    x = np.linspace(0.0, L, 41)
    bb = L - a
    left = P * bb * x * (L**2 - bb**2 - x**2) / (6 * L * EI)
    xr = L - x   # mirror for x > a: same formula with the load at L - a
    right = P * a * xr * (L**2 - a**2 - xr**2) / (6 * L * EI)
    expected = np.where(x <= a, left, right)
    np.testing.assert_allclose(b.static_deflection(x, [a], [P]), expected, rtol=1e-12, atol=1e-20)
    # Maxwell reciprocity: deflection at x under a load at a equals that at a under a load at x.
    assert b.static_deflection(0.3 * L, [a], [P]) == pytest.approx(
        b.static_deflection(a, [0.3 * L], [P]), rel=1e-12)
    # Loads off the span add nothing.
    assert b.static_midspan_deflection([-1.0, L + 1.0], [1e5, 1e5]) == 0.0


@pytest.mark.parametrize("a_frac", [0.1, 0.3, 0.5])
def test_modal_static_series_converges_as_n_to_minus_4(a_frac):
    # The truncated modal series approaches the exact influence line; the error of N modes is
    # bounded by the tail sum over odd n > N of n^-4 in units of v0 = 2 P L^3 / (pi^4 EI).
    P, L = 1e5, 30.48
    exact = Bridge.paper_example(n_modes=1).static_midspan_deflection([a_frac * L], [P])
    v0 = 2 * P * L**3 / (np.pi**4 * Bridge.paper_example().flexural_rigidity)
    for n in (1, 3, 5, 9, 21):
        approx = Bridge.paper_example(n_modes=n).modal_static_midspan_deflection([a_frac * L], [P])
        tail = sum(k**-4.0 for k in range(n + 1, 20001) if k % 2)
        assert abs(approx - exact) <= tail * v0 * (1 + 1e-6)  # equality at midspan: every odd term adds
    assert abs(approx / exact - 1) < 2e-5


def test_default_modes_static_error_below_0p1_percent(paper_bridge):
    # Documented default: 5 modes leave < 0.1 % static error at midspan (0.07 % for a midspan
    # load, sum over odd n > 5 of n^-4 relative to pi^4/96).
    for a in np.linspace(0.2, 0.8, 7) * paper_bridge.span:
        exact = paper_bridge.static_midspan_deflection([a], [1.0])
        approx = paper_bridge.modal_static_midspan_deflection([a], [1.0])
        assert abs(approx / exact - 1) < 1e-3


def test_mode_shapes_and_propagator(paper_bridge):
    phi = paper_bridge.mode_shapes([0.0, paper_bridge.span / 2, -1.0])
    np.testing.assert_allclose(phi[:, 0], 0.0, atol=1e-15)
    np.testing.assert_allclose(phi[:, 1], np.sin(paper_bridge.modes * np.pi / 2), atol=1e-12)
    np.testing.assert_allclose(phi[:, 2], 0.0)
    # Exact free decay over one damped period: amplitude ratio exp(-2 pi xi / sqrt(1 - xi^2)).
    w, xi = paper_bridge.angular_frequencies[0], 0.02
    Td = 2 * np.pi / (w * np.sqrt(1 - xi**2))
    E = paper_bridge.modal_propagators(Td)[0]
    np.testing.assert_allclose(E @ [1.0, 0.0], [np.exp(-xi * w * Td), 0.0], atol=1e-12)
    # Every mode's closed form equals the matrix exponential of its state matrix.
    dt = 1e-3
    for Ej, wj, xj in zip(paper_bridge.modal_propagators(dt), paper_bridge.angular_frequencies,
                          paper_bridge.damping_ratios):
        A = np.array([[0.0, 1.0], [-wj**2, -2 * xj * wj]])
        np.testing.assert_allclose(Ej, scipy.linalg.expm(A * dt), rtol=1e-10, atol=1e-14)


@pytest.mark.parametrize("n_modes", [1, 2, 5, 9, 20, 60])
def test_engine_tables_match_mode_shapes(n_modes):
    # The engine's tables (recurrence and angle addition, on-span points only) against the
    # direct sin / cos of BeamBridge's generic version: the same zeros, values to rounding.
    from dlfkit.bridges.base import BeamBridge
    b = Bridge.paper_example(n_modes=n_modes)
    offsets = np.array([[0.0, 4.2672, 14.35608], [0.0, 3.1, 40.0]])
    args = (-50.0, 24.6 * 0.0005, 9000, offsets, 24.6)
    phi, vphi = b._modes_on_grid(*args)
    ref, vref = BeamBridge._modes_on_grid(b, *args)
    assert phi.shape == ref.shape == (2, 9000, 3, n_modes) and phi.flags.c_contiguous
    np.testing.assert_array_equal(phi == 0, ref == 0)
    np.testing.assert_array_equal(vphi == 0, vref == 0)
    np.testing.assert_allclose(phi, ref, rtol=0, atol=1e-13)
    k = 24.6 * n_modes * np.pi / b.span
    np.testing.assert_allclose(vphi / k, vref / k, rtol=0, atol=1e-13)


def test_damping_per_mode_and_to_frame():
    b = Bridge(30.0, 1e10, 2500.0, damping_ratio=[0.01, 0.02, 0.03], n_modes=3)
    np.testing.assert_allclose(b.damping_ratios, [0.01, 0.02, 0.03])
    df = b.to_frame()
    assert list(df["mode"]) == [1, 2, 3]
    np.testing.assert_allclose(df["frequency_hz"], b.natural_frequencies)


@pytest.mark.parametrize("kwargs, name", [
    (dict(span=0.0), "span"), (dict(span=-3.0), "span"), (dict(span=np.nan), "span"),
    (dict(flexural_rigidity=-1.0), "flexural_rigidity"),
    (dict(flexural_rigidity=np.inf), "flexural_rigidity"),
    (dict(mass_per_length=0.0), "mass_per_length"),
    (dict(damping_ratio=-0.1), "damping_ratio"), (dict(damping_ratio=float("nan")), "damping_ratio"),
    (dict(damping_ratio=[0.02, 0.02]), "damping_ratio"),
    (dict(n_modes=0), "n_modes"), (dict(n_modes=2.5), "n_modes"),
])
def test_bad_input_names_parameter(kwargs, name):
    args = dict(span=30.0, flexural_rigidity=1e10, mass_per_length=2500.0, n_modes=5)
    args.update(kwargs)
    with pytest.raises((ValueError, TypeError), match=name):
        Bridge(**args)
