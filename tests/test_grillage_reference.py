"""Checks of the dense grillage reference (tests/grillage_reference.py) against closed forms.

The reference is only useful if it is right on its own, so every check here is against a closed
form or an exact identity: Euler-Bernoulli beam frequencies, deflection, moment, shear and
reactions of simply supported and two-span beams, statics of a two-girder deck, Maxwell's
reciprocity, exact static condensation, and the modal series of a constant force crossing a
simply supported beam. Every numeric assertion states its tolerance.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

sys.path.insert(0, str(Path(__file__).parent))

from grillage_reference import DenseGrillage  # noqa: E402

L, EI, MASS, GJ = 20.0, 2.0e10, 1.0e4, 1.0e9     # m, N m^2, kg/m, N m^2
OMEGA1 = (np.pi / L) ** 2 * np.sqrt(EI / MASS)   # rad/s of the continuous beam


def beam(n_elements, spans=(L,)):
    """One girder, no deck."""
    return DenseGrillage(spans, 1, 0.0, EI, GJ, MASS, 0.0, 0.0, n_elements)


def ss_deflection(x, a, length=L, rigidity=EI):
    """Simply supported beam, unit load at a: deflection at x (downward) [m/N]."""
    if x > a:
        x, a = length - x, length - a
    b = length - a
    return b * x * (length**2 - b**2 - x**2) / (6 * length * rigidity)


def ss_moment(x, a, length=L):
    return (length - a) * x / length if x <= a else a * (length - x) / length


def ss_shear(x, a, length=L):
    return (length - a) / length if x < a else -a / length


# --------------------------------------------------------------------------- one girder: modes

def test_frequencies_converge_h4():
    # Hermite elements with consistent mass: omega^2 converges as h^4, so halving h divides the
    # frequency error by ~16. Checked: error ratio 8 -> 16 elements within [13, 19] for modes 1-2,
    # and 16 elements within 2e-6 (mode 1) / 3e-5 (mode 2) relative.
    exact = np.array([n**2 * OMEGA1 for n in (1, 2, 3)]) / (2 * np.pi)
    err = {ne: np.abs(beam(ne).frequencies(3) / exact - 1) for ne in (4, 8, 16)}
    for ne in (4, 8, 16):
        assert np.all(beam(ne).frequencies(3) > exact)          # stiffer than the continuum
    for mode in (0, 1):
        assert 13 < err[8][mode] / err[16][mode] < 19
        assert 13 < err[4][mode] / err[8][mode] < 19
    assert err[16][0] < 2e-6 and err[16][1] < 3e-5


def test_mode_shape_scaling_and_modal_mass():
    g = beam(12)
    shapes = g.mode_shapes(3)[:, :, 0]
    for n in range(3):
        # largest |w| is 1 and positive, tolerance 1e-12
        assert np.abs(shapes[n]).max() == pytest.approx(1.0, abs=1e-12)
        assert shapes[n][np.argmax(np.abs(shapes[n]))] > 0
        # sin(n pi x / L) up to sign and the FE error, tolerance 1e-3 (nodes of a 12-element mesh)
        exact = np.sin((n + 1) * np.pi * g.stations / L)
        exact /= exact[np.argmax(np.abs(exact))]
        assert np.allclose(shapes[n], exact, atol=1e-3)
    # modal mass of a unit-amplitude sine mode: m L / 2, tolerance 1e-4 relative
    assert g.modal_masses(1)[0] == pytest.approx(MASS * L / 2, rel=1e-4)


def test_two_span_frequency_and_reaction():
    # two equal continuous spans: mode 1 is the simply supported span's (antisymmetric), the FE
    # error the same as a single span on the same mesh, tolerance 1e-10 relative
    g = DenseGrillage((L, L), 1, 0.0, EI, GJ, MASS, 0.0, 0.0, 8)
    assert g.frequencies(1)[0] == pytest.approx(beam(8).frequencies(1)[0], rel=1e-10)
    # unit load at midspan of span 1: middle reaction 11/16, end ones 13/32 and -3/32 (1e-12)
    assert g.static_response("reaction", 1, 0, L / 2, 0.0) == pytest.approx(11 / 16, abs=1e-12)
    assert g.static_response("reaction", 0, 0, L / 2, 0.0) == pytest.approx(13 / 32, abs=1e-12)
    assert g.static_response("reaction", 2, 0, L / 2, 0.0) == pytest.approx(-3 / 32, abs=1e-12)


# --------------------------------------------------------------------------- one girder: statics

@pytest.mark.parametrize("n_elements", [6, 7])        # midspan a node / inside an element
def test_midspan_deflection(n_elements):
    # P L^3 / (48 EI), tolerance 1e-12 relative
    w = beam(n_elements).static_response("deflection", L / 2, 0, L / 2, 0.0)
    assert w == pytest.approx(L**3 / (48 * EI), rel=1e-12)


def test_beam_formulas_anywhere():
    # loads and points anywhere, between nodes and in the same element as the load (this is the
    # local clamped-clamped correction): deflection, moment, shear and reactions equal the
    # simply supported beam formulas, tolerance 1e-10 of each response's scale.
    g = beam(5)
    rng = np.random.default_rng(1)
    loads = list(rng.uniform(0.0, L, 6)) + [4.0, 5.5, 12.0]   # 4.0 a station, 5.5 inside
    points = list(rng.uniform(0.0, L, 6)) + [4.0, 5.2, 5.5, 5.9, 13.0]
    w_scale, m_scale = L**3 / (48 * EI), L / 4
    for a in loads:
        for x in points:
            assert abs(g.static_response("deflection", x, 0, a, 0.0) - ss_deflection(x, a)) \
                < 1e-10 * w_scale
            assert abs(g.static_response("moment", x, 0, a, 0.0) - ss_moment(x, a)) \
                < 1e-10 * m_scale
            if abs(x - a) > 1e-9:
                assert abs(g.static_response("shear", x, 0, a, 0.0) - ss_shear(x, a)) < 1e-10
        assert g.static_response("reaction", 0, 0, a, 0.0) == pytest.approx(1 - a / L, abs=1e-12)
        assert g.static_response("reaction", 1, 0, a, 0.0) == pytest.approx(a / L, abs=1e-12)


def test_shear_at_the_load_station_takes_the_side():
    # load on the station x = 8 of a 5-element beam: left/right shear 1 - a/L and -a/L (1e-10)
    g = beam(5)
    assert g.static_response("shear", 8.0, 0, 8.0, 0.0, side="left") == \
        pytest.approx(1 - 8.0 / L, abs=1e-10)
    assert g.static_response("shear", 8.0, 0, 8.0, 0.0, side="right") == \
        pytest.approx(-8.0 / L, abs=1e-10)


def test_eccentric_load_on_the_rigid_overhang_twists_the_girder():
    # one girder, a load on the overhang edge (y = e) at a station a: bending as a beam plus the
    # twist of a shaft with both ends held, theta(x) = P e x (L - a) / (GJ L) for x <= a
    # (linear elements are exact at the nodes for a nodal torque); the edge moves by w + e theta.
    # Tolerance 1e-10 of the edge deflection.
    e = 1.5
    g = DenseGrillage((L,), 1, 0.0, EI, GJ, MASS, 0.0, 0.0, 5, overhang=e)
    Kinv = np.linalg.inv(g.K)
    for a, x in ((8.0, 4.0), (8.0, 8.0), (12.0, 16.0)):
        edge = g.load_vector(x, e) @ Kinv @ g.load_vector(a, e)
        lo, hi = min(a, x), max(a, x)
        theta = e * lo * (L - hi) / (GJ * L)
        expected = ss_deflection(x, a) + e * theta
        assert edge == pytest.approx(expected, rel=1e-10)
        # the girder itself only bends
        assert g.static_response("deflection", x, 0, a, e) == pytest.approx(
            ss_deflection(x, a), rel=1e-10)


# --------------------------------------------------------------------------- two girders

def two_girders(**kw):
    args = dict(spans=(L,), n_girders=2, girder_spacing=2.5, girder_flexural_rigidity=EI,
                girder_torsional_rigidity=GJ, girder_mass_per_length=MASS,
                deck_flexural_rigidity=5e7, deck_torsional_rigidity=3e7, n_elements=6,
                overhang=0.8)
    args.update(kw)
    return DenseGrillage(**args)


def test_two_girder_statics_total_moment():
    # the deck strips carry no longitudinal moment and each end's reactions sum by statics, so
    # the girders' moments add to the beam moment of the load at a section between stations,
    # and their shears to its shear; tolerance 1e-10 of L/4 (moment) and 1e-10 (shear)
    g = two_girders(diaphragms=[(7.0, 2e8, 1e7)])
    for load_x, load_y in [(5.0, -1.25), (5.0, 0.3), (11.1, 2.05), (13.3, -2.0), (7.0, 0.0)]:
        for x in (1.7, 5.0, 7.7, 9.999, 15.1):
            total = sum(g.static_response("moment", x, i, load_x, load_y) for i in range(2))
            assert abs(total - ss_moment(x, load_x)) < 1e-10 * L / 4
            if abs(x - load_x) > 1e-9:
                total_v = sum(g.static_response("shear", x, i, load_x, load_y) for i in range(2))
                assert abs(total_v - ss_shear(x, load_x)) < 1e-10
        r0 = sum(g.static_response("reaction", 0, i, load_x, load_y) for i in range(2))
        assert r0 == pytest.approx(1 - load_x / L, abs=1e-10)     # round-off of K u: ~2e-12


def test_two_girder_symmetric_mode_is_the_single_girders():
    # both girders bending alike do not strain the deck: the first (symmetric bending) mode is the
    # single girder's on the same mesh, tolerance 1e-10 relative
    g = two_girders(overhang=0.0)
    assert g.frequencies(1)[0] == pytest.approx(beam(6).frequencies(1)[0], rel=1e-10)
    shape = g.mode_shapes(1)[0]
    assert np.allclose(shape[:, 0], shape[:, 1], atol=1e-12)


def test_static_condensation_is_exact():
    # the finite eigenvalues of the singular-mass problem K phi = lambda M phi equal the
    # condensed ones, tolerance 1e-8 relative (QZ on the full pencil)
    g = two_girders(n_elements=4, diaphragms=[(10.0, 2e8, 1e7)])
    lam = scipy.linalg.eigvals(g.K, g.M)
    lam = np.sort(lam[np.isfinite(lam)].real)
    omega = np.sqrt(lam[lam > 0])[:6] / (2 * np.pi)
    assert np.allclose(omega, g.frequencies(6), rtol=1e-8)
    # with a polar inertia nothing is condensed
    gp = two_girders(n_elements=4, polar_inertia=50.0)
    assert gp.massless.size == 0 and g.massless.size > 0


def test_load_vector_rigid_overhang_and_single_girder():
    # the weights of a load at the deck edge: w weight 1 and wy weight (y - y_0) on girder 0
    g = two_girders()
    y_edge = g.girder_y[0] - g.overhang
    N = g.load_vector(g.stations[2], y_edge)
    assert N[g.free_index[2, 0, 0]] == pytest.approx(1.0, abs=1e-15)
    assert N[g.free_index[2, 0, 2]] == pytest.approx(-g.overhang, abs=1e-15)
    assert np.count_nonzero(N) == 2
    with pytest.raises(ValueError, match="y must be on the deck"):
        g.load_vector(3.0, y_edge - 0.01)


# --------------------------------------------------------------------------- reciprocity

def test_maxwell_reciprocity():
    # deflection of girder j at xB under a unit load on girder i at xA equals the deflection of
    # girder i at xA under a unit load on girder j at xB, the local correction included (points
    # in the same element), and N_A^T K^-1 N_B for any two deck points; tolerance 1e-12 of the
    # midspan deflection scale
    g = DenseGrillage((L, 0.8 * L), 3, 2.2, [EI, 1.3 * EI, 0.9 * EI], [GJ, 2 * GJ, GJ],
                      MASS, 4e7, 2e7, 5, overhang=0.9, diaphragms=[(9.0, 1e8, 5e6)])
    y = g.girder_y
    scale = L**3 / (48 * EI)
    cases = [(0, 3.1, 2, 27.7), (1, 3.1, 1, 3.9), (0, 9.0, 1, 5.5), (2, 30.0, 2, 33.3),
             (1, 12.7, 0, 12.7)]
    for i, xa, j, xb in cases:
        ab = g.static_response("deflection", xb, j, xa, y[i])
        ba = g.static_response("deflection", xa, i, xb, y[j])
        assert abs(ab - ba) < 1e-12 * scale
    Kinv = np.linalg.inv(g.K)
    pts = [(2.3, -3.1), (17.5, 0.4), (25.0, 1.1), (31.0, 3.0)]
    for (xa, ya) in pts:
        for (xb, yb) in pts:
            ab = g.load_vector(xb, yb) @ Kinv @ g.load_vector(xa, ya)
            ba = g.load_vector(xa, ya) @ Kinv @ g.load_vector(xb, yb)
            assert abs(ab - ba) < 1e-12 * scale


# --------------------------------------------------------------------------- moving force

def fryba_midspan(t, speed, force, n_terms=200):
    """Undamped simply supported beam under a constant force entering at t = 0: modal series."""
    w = np.zeros_like(t)
    for n in range(1, n_terms + 1):
        wn, Om = n * n * OMEGA1, n * np.pi * speed / L
        w += (force / (MASS * L / 2) / (wn**2 - Om**2)
              * (np.sin(Om * t) - Om / wn * np.sin(wn * t)) * np.sin(n * np.pi / 2))
    return w


def test_moving_force_matches_the_modal_series():
    # speed parameter v / (2 f1 L) = 0.1: the direct integration on 6 elements follows the
    # continuous beam's series to 1e-3 of the static maximum (the FE error, ~4e-4 here); its DLF
    # to 1e-3. Integrator tolerances rtol 1e-8, absolute 1e-7 of the static scale.
    g = beam(6)
    speed = 0.1 * 2 * (OMEGA1 / (2 * np.pi)) * L
    t, dyn, st = g.moving_force_response(1e5, speed, 0.0, "deflection", L / 2, 0, 0.0,
                                         n_out=401, rtol=1e-8, atol_factor=1e-7)
    series = fryba_midspan(t, speed, 1e5)
    assert np.abs(dyn - series).max() < 1e-3 * st.max()
    assert dyn.max() / st.max() == pytest.approx(series.max() / st.max(), abs=1e-3)
    # the static counterpart at the output time the force is at midspan (401 points): P L^3/48EI
    assert st[200] == pytest.approx(1e5 * L**3 / (48 * EI), rel=1e-12)
    assert st.max() == st[200]


@pytest.mark.slow
def test_slow_moving_force_is_quasi_static():
    # speed parameter 0.03, no damping: DLF within 0.04 of 1 and the history within 4 % of the
    # static maximum of the static influence line, for deflection, moment and reaction with and
    # without the support DOF's inertia force (~3-5 s:
    # the undamped highest mode of the mesh bounds the explicit step)
    g = beam(4)
    speed = 0.03 * 2 * (OMEGA1 / (2 * np.pi)) * L
    for kind, x, inertia in (("deflection", L / 2, True), ("moment", 7.0, True),
                             ("reaction", 0, True), ("reaction", 0, False)):
        t, dyn, st = g.moving_force_response(1e5, speed, 0.0, kind, x, 0, 0.0, n_out=300,
                                             rtol=1e-7, atol_factor=1e-6,
                                             reaction_inertia=inertia)
        assert abs(dyn.max() / st.max() - 1) < 0.04, kind
        assert np.abs(dyn - st).max() < 0.04 * np.abs(st).max(), kind


def test_damping_and_free_vibration():
    # with 5 % damping in every mode the free vibration after the force leaves decays like
    # exp(-zeta w1 t): over 4 periods the envelope falls by exp(-0.05 * 2 pi * 4) = 0.28;
    # checked with generous bounds (0.15, 0.45) since higher modes ride on it
    g = beam(4)
    f1 = g.frequencies(1)[0]
    speed = 0.15 * 2 * f1 * L
    t_cross = L / speed
    t, dyn, _ = g.moving_force_response(1e5, speed, 0.0, "deflection", L / 2, 0, 0.05,
                                        t_end=t_cross + 5 / f1, n_out=1000, rtol=1e-8,
                                        atol_factor=1e-7)
    first = np.abs(dyn[(t > t_cross) & (t <= t_cross + 1 / f1)]).max()
    last = np.abs(dyn[t > t_cross + 4 / f1]).max()
    assert 0.15 < last / first < 0.45


def test_bad_inputs():
    g = beam(4)
    with pytest.raises(ValueError, match="kind"):
        g.static_response("torque", 1.0, 0, 1.0, 0.0)
    with pytest.raises(ValueError, match="girder"):
        g.static_response("moment", 1.0, 1, 1.0, 0.0)
    with pytest.raises(ValueError, match="support index"):
        g.static_response("reaction", 2, 0, 1.0, 0.0)
    with pytest.raises(ValueError, match="x must be"):
        g.static_response("moment", L + 1, 0, 1.0, 0.0)
    with pytest.raises(ValueError, match="singular"):
        DenseGrillage((L,), 1, 0.0, EI, 0.0, MASS, 0.0, 0.0, 4)
