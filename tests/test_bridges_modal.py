"""ModalBridge: tabulated modes reproduce SimplySupported / ContinuousBeam; CSV; bad input."""

import numpy as np
import pytest

from dlfkit.bridges import ContinuousBeam, ModalBridge, SimplySupported
from dlfkit.responses import Deflection, Moment, Reaction, Shear

L, EI, M = 30.0, 1e10, 5e3


@pytest.fixture(scope="module")
def ss40():
    return SimplySupported(L, EI, M, n_modes=40)


@pytest.fixture(scope="module")
def tab(ss40):
    x = np.linspace(0.0, L, 2001)              # response points 9, 15 m lie on the grid
    return ModalBridge.from_bridge(ss40, x, responses=[Moment(15.0), Moment(9.0),
                                                       Reaction(0), Shear(9.0)], n_modes=5)


def test_frequencies_masses_shapes_slopes(tab):
    s5 = SimplySupported(L, EI, M, n_modes=5)
    np.testing.assert_allclose(tab.angular_frequencies, s5.angular_frequencies, rtol=1e-12)
    np.testing.assert_allclose(tab.modal_masses, s5.modal_masses, rtol=1e-12)
    np.testing.assert_allclose(tab.damping_ratios, s5.damping_ratios, rtol=1e-12)
    x = np.linspace(-0.5, L + 0.5, 157)
    np.testing.assert_allclose(tab.mode_shapes(x), s5.mode_shapes(x), atol=1e-6)
    k = (s5.modes * np.pi / L)[:, None]
    np.testing.assert_allclose(tab.mode_slopes(x) / k, s5.mode_slopes(x) / k, atol=1e-6)
    assert tab.mode_shapes(x).shape == (5, x.size)


def test_deflection_influence_from_all_tabulated_modes(tab, ss40):
    # 40 tabulated modes: the series tail leaves ~3e-6 of the peak; asserted 1e-5
    a = np.linspace(0.0, L, 121)
    for xr in (15.0, 7.3):
        exact = ss40.influence(Deflection(xr), a)
        np.testing.assert_allclose(tab.influence(Deflection(xr), a), exact,
                                   atol=1e-5 * exact.max())
    # the documented error estimate is the order of the last mode's term
    est = abs(tab.deflection_truncation(7.3, [7.3])[0])
    assert 0 < est < 1e-6 * ss40.influence(Deflection(7.3), [7.3])[0]


def test_user_influence_lines_and_modal_coefficients(tab):
    s5 = SimplySupported(L, EI, M, n_modes=5)
    a = np.linspace(0.0, L, 61)                # grid points: the linear interpolation is exact
    for r in (Moment(15.0), Moment(9.0), Reaction(0)):
        np.testing.assert_allclose(tab.influence(r, a), s5.influence(r, a), atol=1e-12)
        np.testing.assert_allclose(tab.modal_coefficients(r), s5.modal_coefficients(r),
                                   rtol=1e-4, atol=1e-4 * np.abs(s5.modal_coefficients(r)).max())
    # a shear line jumps at the point: O(k h) smearing, 1 % on this grid
    r = Shear(9.0)
    np.testing.assert_allclose(tab.modal_coefficients(r), s5.modal_coefficients(r),
                               atol=1.5e-2 * np.abs(s5.modal_coefficients(r)).max())
    np.testing.assert_allclose(tab.modal_coefficients(Deflection(9.0)),
                               s5.modal_coefficients(Deflection(9.0)), atol=1e-9)


def test_from_continuous_beam():
    c = ContinuousBeam(spans=(20.0, 30.0), flexural_rigidity=(1e10, 2e10), mass_per_length=M,
                       n_modes=30)
    x = np.linspace(0.0, 50.0, 2501)
    tab = ModalBridge.from_bridge(c, x, responses=[Moment(20.0), Moment(35.0)], n_modes=4)
    np.testing.assert_allclose(tab.supports, c.supports)
    c4 = ContinuousBeam(spans=(20.0, 30.0), flexural_rigidity=(1e10, 2e10), mass_per_length=M,
                        n_modes=4)
    for r in (Moment(20.0), Moment(35.0)):
        np.testing.assert_allclose(tab.modal_coefficients(r), c4.modal_coefficients(r),
                                   atol=1e-4 * np.abs(c4.modal_coefficients(r)).max())
    a = np.linspace(0, 50, 101)
    exact = c.influence(Deflection(35.0), a)
    np.testing.assert_allclose(tab.influence(Deflection(35.0), a), exact, atol=1e-4 * exact.max())


def test_csv_round_trip(tab, tmp_path):
    p = tmp_path / "modes.csv"
    tab.to_csv(p)
    back = ModalBridge.from_csv(p, n_modes=5, supports=tab.supports)
    np.testing.assert_array_equal(back.x, tab.x)
    np.testing.assert_array_equal(back.shapes, tab.shapes)
    np.testing.assert_array_equal(back.frequencies, tab.frequencies)
    np.testing.assert_array_equal(back.modal_masses, tab.modal_masses)
    np.testing.assert_array_equal(back.mass_per_length, np.full(tab.x.size, M))
    xs = np.linspace(0, L, 37)
    np.testing.assert_array_equal(back.mode_shapes(xs), tab.mode_shapes(xs))
    text = p.read_text().splitlines()
    assert text[0].startswith("x_m,mode_1,mode_2") and text[1].startswith("frequency_hz,")
    # frequencies as arguments, minimal file without labelled rows
    q = tmp_path / "bare.csv"
    q.write_text("x_m,mode_1\n" + "".join(f"{v},{np.sin(np.pi * v / 10)}\n"
                                          for v in np.linspace(0, 10, 11)))
    bare = ModalBridge.from_csv(q, frequencies=[2.0])
    assert bare.modal_masses[0] == 1.0 and bare.length == 10.0
    with pytest.raises(ValueError, match="frequencies"):
        ModalBridge.from_csv(q)


def test_missing_lines_and_mass_are_clear_errors():
    x = np.linspace(0, L, 201)
    s = SimplySupported(L, EI, M, n_modes=3)
    b = ModalBridge(x=x, shapes=s.mode_shapes(x), frequencies=s.natural_frequencies,
                    modal_masses=s.modal_masses, influence_lines={Moment(15.0): s.influence(
                        Moment(15.0), x)})
    with pytest.raises(ValueError, match="influence_lines"):
        b.modal_coefficients(Moment(10.0))
    with pytest.raises(ValueError, match="influence_lines"):
        b.influence(Shear(10.0), [3.0])
    with pytest.raises(ValueError, match="mass_per_length"):
        b.modal_coefficients(Moment(15.0))


def test_overdamped_modes_accepted():
    x = np.linspace(0, L, 201)
    s = SimplySupported(L, EI, M, n_modes=3)
    b = ModalBridge(x=x, shapes=s.mode_shapes(x), frequencies=s.natural_frequencies,
                    damping_ratio=(0.02, 0.8, 3.0))
    assert b.damping_ratios[-1] == 3.0 and np.all(np.isfinite(b.modal_propagators(1e-3)))


@pytest.mark.parametrize("change, name", [
    (dict(shapes=np.ones((3, 50))), "shapes"),
    (dict(x=np.linspace(1, 30, 201)), "x"),
    (dict(x=np.linspace(30, 0, 201)), "x"),
    (dict(frequencies=[1.0, 2.0]), "frequencies"),
    (dict(frequencies=[1.0, -2.0, 3.0]), "frequencies"),
    (dict(modal_masses=[1.0, -2.0, 3.0]), "modal_masses"),
    (dict(modal_masses=[1.0, 2.0]), "modal_masses"),
    (dict(n_modes=4), "n_modes"),
    (dict(mass_per_length=[1.0, 2.0]), "mass_per_length"),
    (dict(supports=[0.0, 40.0]), "supports"),
    (dict(damping_ratio=[0.1, 0.2]), "damping_ratio"),
])
def test_bad_input_names_parameter(change, name):
    x = np.linspace(0, L, 201)
    s = SimplySupported(L, EI, M, n_modes=3)
    kw = dict(x=x, shapes=s.mode_shapes(x), frequencies=s.natural_frequencies)
    kw.update(change)
    with pytest.raises(ValueError, match=name):
        ModalBridge(**kw)
