"""ContinuousBeam: closed forms, an independent finite-element model, SimplySupported, damping."""

import numpy as np
import pytest
import scipy.linalg

from dlfkit.bridges import ContinuousBeam, SimplySupported, rayleigh_damping
from dlfkit.responses import Deflection, Moment, Reaction, Shear

# clamped-pinned root of tan x = tanh x
CLAMPED_PINNED = 3.92660231204792

SPANS = (20.0, 30.0, 25.0)
EIS = (1.2e10, 2.0e10, 1.5e10)
MS = (5.0e3, 6.5e3, 5.5e3)


@pytest.fixture(scope="module")
def three_span():
    return ContinuousBeam(spans=SPANS, flexural_rigidity=EIS, mass_per_length=MS, n_modes=5)


# ------------------------------------------------------------------ independent FE model
def fe_model(spans, eis, ms, per_span=48):
    """Hermite cubic beam elements, consistent mass; pinned supports (w = 0), DOFs (w, w')."""
    xs, eil, ml = [0.0], [], []
    for L, ei, m in zip(spans, eis, ms):
        x0 = xs[-1]
        xs.extend(x0 + L * np.arange(1, per_span + 1) / per_span)
        eil += [ei] * per_span
        ml += [m] * per_span
    xs = np.array(xs)
    nn = xs.size
    K = np.zeros((2 * nn, 2 * nn))
    M = np.zeros_like(K)
    for e in range(nn - 1):
        l, ei, m = xs[e + 1] - xs[e], eil[e], ml[e]
        k = ei / l**3 * np.array([[12, 6 * l, -12, 6 * l], [6 * l, 4 * l * l, -6 * l, 2 * l * l],
                                  [-12, -6 * l, 12, -6 * l], [6 * l, 2 * l * l, -6 * l, 4 * l * l]])
        me = m * l / 420 * np.array([[156, 22 * l, 54, -13 * l], [22 * l, 4 * l * l, 13 * l, -3 * l * l],
                                     [54, 13 * l, 156, -22 * l], [-13 * l, -3 * l * l, -22 * l, 4 * l * l]])
        d = slice(2 * e, 2 * e + 4)
        K[d, d] += k
        M[d, d] += me
    sup = np.concatenate(([0.0], np.cumsum(spans)))
    fixed = [2 * int(np.argmin(np.abs(xs - s))) for s in sup]
    free = np.setdiff1d(np.arange(2 * nn), fixed)
    return xs, K, M, free, np.array(eil)


@pytest.fixture(scope="module")
def fe():
    return fe_model(SPANS, EIS, MS)


def test_frequencies_against_fe(three_span, fe):
    xs, K, M, free, _ = fe
    lam = scipy.linalg.eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], eigvals_only=True,
                            subset_by_index=[0, 4])
    np.testing.assert_allclose(three_span.angular_frequencies, np.sqrt(lam), rtol=1e-4)


def test_mode_shapes_against_fe(three_span, fe):
    xs, K, M, free, _ = fe
    _, vec = scipy.linalg.eigh(K[np.ix_(free, free)], M[np.ix_(free, free)],
                               subset_by_index=[0, 4])
    full = np.zeros((2 * xs.size, 5))
    full[free] = vec
    w_fe = full[0::2].T                                  # (5, nodes)
    phi = three_span.mode_shapes(xs)
    for n in range(5):
        a = w_fe[n] / np.abs(w_fe[n]).max()
        b = phi[n] / np.abs(phi[n]).max()
        a *= np.sign(a @ b)
        np.testing.assert_allclose(a, b, atol=1e-3)
    # the documented normalisation: max |phi| = 1
    fine = np.linspace(0, three_span.length, 20001)
    np.testing.assert_allclose(np.abs(three_span.mode_shapes(fine)).max(axis=1), 1.0, atol=1e-6)


def test_modal_masses_by_adaptive_quadrature(three_span):
    from scipy.integrate import quad
    sup = three_span.supports
    for n in range(5):
        total = 0.0
        for j, m in enumerate(MS):
            total += m * quad(lambda x: three_span.mode_shapes(x)[n] ** 2, sup[j], sup[j + 1],
                              limit=200, epsabs=0, epsrel=1e-13)[0]
        assert three_span.modal_masses[n] == pytest.approx(total, rel=1e-10)


def test_influence_lines_against_fe(three_span, fe):
    xs, K, M, free, eil = fe
    Kf = K[np.ix_(free, free)]
    loads = np.arange(xs.size)
    F = np.zeros((2 * xs.size, loads.size))
    F[2 * loads, loads] = 1.0
    U = np.zeros_like(F)
    U[free] = np.linalg.solve(Kf, F[free])                # (dofs, load cases)
    # deflection at a few nodes
    for node in (24, 60, 100, 130):
        exact = three_span.influence(Deflection(xs[node]), xs)
        fe_line = U[2 * node]
        np.testing.assert_allclose(exact, fe_line, atol=1e-6 * np.abs(fe_line).max())
    # moment at the end of the element left of a node: M = -EI w''(l) (sagging positive)
    for node in (24, 48, 60, 120, 130):
        e, l = node - 1, xs[node] - xs[node - 1]
        d = U[2 * e:2 * e + 4]
        wpp = np.array([6 / l**2, 2 / l, -6 / l**2, 4 / l]) @ d
        fe_line = -eil[e] * wpp
        exact = three_span.influence(Moment(xs[node]), xs)
        np.testing.assert_allclose(exact, fe_line, atol=1e-6 * np.abs(fe_line).max())


def test_twenty_modes_none_skipped_against_fe(fe):
    xs, K, M, free, _ = fe
    lam = scipy.linalg.eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], eigvals_only=True,
                            subset_by_index=[0, 19])
    b = ContinuousBeam(spans=SPANS, flexural_rigidity=EIS, mass_per_length=MS, n_modes=20)
    np.testing.assert_allclose(b.angular_frequencies, np.sqrt(lam), rtol=1e-4)


def test_mode_count_no_root_skipped(three_span):
    conv = three_span.mode_convergence()
    assert list(conv["count_below"]) == list(range(5))
    assert list(conv["count_above"]) == list(range(1, 6))
    assert three_span.mode_count(0.0) == 0


# ------------------------------------------------------------------ closed forms
def test_two_equal_spans_frequencies():
    L, ei, m = 30.0, 1e10, 5e3
    two = ContinuousBeam(spans=(L, L), flexural_rigidity=ei, mass_per_length=m, n_modes=4)
    one = SimplySupported(L, ei, m)
    w = two.angular_frequencies
    assert w[0] == pytest.approx(one.angular_frequencies[0], rel=1e-9)
    assert w[1] / w[0] == pytest.approx((CLAMPED_PINNED / np.pi) ** 2, rel=1e-6)


def test_three_equal_spans_cluster_found():
    L, ei, m = 25.0, 1e10, 5e3
    b = ContinuousBeam(spans=(L, L, L), flexural_rigidity=ei, mass_per_length=m, n_modes=6)
    one = SimplySupported(L, ei, m, n_modes=2)
    w = b.angular_frequencies
    # three modes in the first cluster, the lowest is the simple-span one; next cluster from w2
    assert w[0] == pytest.approx(one.angular_frequencies[0], rel=1e-9)
    assert np.all(w[:3] < one.angular_frequencies[1]) and w[3] == pytest.approx(
        one.angular_frequencies[1], rel=1e-9)
    conv = b.mode_convergence()
    assert list(conv["count_below"]) == list(range(6))


def test_two_span_point_load_closed_forms():
    L, ei, P = 30.0, 1e10, 1.0
    b = ContinuousBeam(spans=(L, L), flexural_rigidity=ei, mass_per_length=5e3)
    assert b.influence(Deflection(L / 2), [L / 2])[0] == pytest.approx(
        23 * P * L**3 / (1536 * ei), rel=1e-12)
    assert b.influence(Moment(L), [L / 2])[0] == pytest.approx(-3 * P * L / 32, rel=1e-12)
    # reactions 13/32, 22/32, -3/32
    R = [b.influence(Reaction(k), [L / 2])[0] for k in range(3)]
    np.testing.assert_allclose(R, [13 / 32, 22 / 32, -3 / 32], rtol=1e-12)


def test_single_span_moment_and_reactions_sum(three_span):
    one = ContinuousBeam(spans=20.0, flexural_rigidity=1e10, mass_per_length=5e3)
    assert one.influence(Moment(10.0), [10.0])[0] == pytest.approx(20.0 / 4, rel=1e-12)
    a = np.linspace(0.0, three_span.length, 313)
    total = sum(three_span.influence(Reaction(k), a) for k in range(4))
    np.testing.assert_allclose(total, 1.0, rtol=1e-12)


def test_maxwell_reciprocity(three_span):
    x = np.array([3.0, 17.0, 20.0, 33.3, 49.0, 61.0, 74.0])
    G = np.array([three_span.influence(Deflection(xi), x) for xi in x])
    np.testing.assert_allclose(G, G.T, rtol=1e-12, atol=1e-12 * np.abs(G).max())


def test_shear_is_moment_derivative_and_reaction_jump(three_span):
    a = np.linspace(0.0, three_span.length, 301)
    d = 1e-4
    for x in (7.0, 33.0, 60.0):
        a = np.linspace(0.0, three_span.length, 301)
        a = a[np.abs(a - x) > 0.01]                    # the shear jumps under the load
        dm = (three_span.influence(Moment(x + d), a) - three_span.influence(Moment(x - d), a)) / (2 * d)
        np.testing.assert_allclose(three_span.influence(Shear(x), a), dm, atol=1e-6)
    a = np.linspace(0.0, three_span.length, 301)
    sup = three_span.supports
    for k in (1, 2):
        jump = three_span.influence(Shear(sup[k], "right"), a) - three_span.influence(
            Shear(sup[k], "left"), a)
        off = np.abs(a - sup[k]) > 1e-9
        np.testing.assert_allclose(jump[off], three_span.influence(Reaction(k), a)[off], atol=1e-12)
        # modal coefficients follow the same rule
        np.testing.assert_allclose(
            three_span.modal_coefficients(Reaction(k)),
            three_span.modal_coefficients(Shear(sup[k], "right"))
            - three_span.modal_coefficients(Shear(sup[k], "left")), rtol=1e-12)


def test_shear_side_semantics_load_at_point():
    one = ContinuousBeam(spans=20.0, flexural_rigidity=1e10, mass_per_length=5e3)
    assert one.influence(Shear(5.0, "left"), [5.0])[0] == pytest.approx(15 / 20, rel=1e-12)
    assert one.influence(Shear(5.0, "right"), [5.0])[0] == pytest.approx(-5 / 20, rel=1e-12)


# ------------------------------------------------------------------ one span = SimplySupported
def test_one_span_equals_simply_supported():
    L, ei, m = 27.0, 8e9, 4.2e3
    c = ContinuousBeam(spans=L, flexural_rigidity=ei, mass_per_length=m, n_modes=6)
    s = SimplySupported(L, ei, m, n_modes=6)
    np.testing.assert_allclose(c.angular_frequencies, s.angular_frequencies, rtol=1e-9)
    np.testing.assert_allclose(c.modal_masses, s.modal_masses, rtol=1e-9)
    x = np.linspace(-1.0, L + 1.0, 233)
    np.testing.assert_allclose(c.mode_shapes(x), s.mode_shapes(x), atol=1e-9)
    np.testing.assert_allclose(c.mode_slopes(x), s.mode_slopes(x), atol=1e-9 * np.pi * 6 / L)
    for r in (Deflection(9.0), Moment(13.5), Moment(0.0), Shear(4.0), Shear(L, "left"),
              Shear(0.0), Reaction(0), Reaction(1)):
        a, b = c.modal_coefficients(r), s.modal_coefficients(r)
        scale = max(np.abs(b).max(), ei * (6 * np.pi / L) ** 2 if isinstance(r, Moment) else 0)
        np.testing.assert_allclose(a, b, atol=1e-9 * scale)
        a, b = c.influence(r, x), s.influence(r, x)
        np.testing.assert_allclose(a, b, atol=1e-9 * max(np.abs(b).max(), 1e-30), rtol=1e-9)


# ------------------------------------------------------------------ modal truncation
def test_modal_static_response_converges(three_span):
    kw = dict(spans=SPANS, flexural_rigidity=EIS, mass_per_length=MS)
    errs_d, errs_m = [], []
    for n in (5, 10, 20, 40):
        b = ContinuousBeam(n_modes=n, **kw)
        for r, errs in ((Deflection(10.0), errs_d), (Moment(20.0), errs_m)):
            ex = b.static_response(r, [13.0], [1.0])
            errs.append(abs(b.modal_static_response(r, [13.0], [1.0]) / ex - 1))
    assert all(np.diff(errs_d) < 0) and errs_d[-1] < 1e-4
    # the mode-displacement moment at a pier converges slowly: only check it improves
    assert all(np.diff(errs_m) < 0)


# ------------------------------------------------------------------ damping and bad input
def test_rayleigh_damping_and_overdamped_modes():
    b = ContinuousBeam(spans=SPANS, flexural_rigidity=EIS, mass_per_length=MS, n_modes=12)
    xi = rayleigh_damping(b.natural_frequencies, 0, 2, 0.02, 0.03)
    assert xi[0] == pytest.approx(0.02, rel=1e-12) and xi[2] == pytest.approx(0.03, rel=1e-12)
    xi_hot = rayleigh_damping(b.natural_frequencies, 0, 1, 0.02, 0.5)
    assert xi_hot[-1] >= 1.0                           # overdamped high modes
    b2 = ContinuousBeam(spans=SPANS, flexural_rigidity=EIS, mass_per_length=MS, n_modes=12,
                        damping_ratio=tuple(xi_hot))
    np.testing.assert_allclose(b2.damping_ratios, xi_hot, rtol=1e-15)
    assert np.all(np.isfinite(b2.modal_propagators(1e-3)))
    s = SimplySupported(20.0, 1e10, 5e3, n_modes=12,
                        damping_ratio=tuple(rayleigh_damping(np.arange(1, 13) ** 2, 0, 1, 0.02, 0.5)))
    assert s.damping_ratios[-1] >= 1.0


@pytest.mark.parametrize("kwargs, name", [
    (dict(spans=(20.0, -3.0)), "spans"),
    (dict(spans=(20.0, np.nan)), "spans"),
    (dict(spans=()), "spans"),
    (dict(flexural_rigidity=(1e10, 2e10)), "flexural_rigidity"),
    (dict(flexural_rigidity=np.nan), "flexural_rigidity"),
    (dict(mass_per_length=(5e3, 0.0, 5e3)), "mass_per_length"),
    (dict(mass_per_length=(5e3,) * 4), "mass_per_length"),
    (dict(n_modes=0), "n_modes"),
    (dict(damping_ratio=-0.1), "damping_ratio"),
])
def test_bad_input_names_parameter(kwargs, name):
    kw = dict(spans=SPANS, flexural_rigidity=EIS, mass_per_length=MS)
    kw.update(kwargs)
    with pytest.raises(ValueError, match=name):
        ContinuousBeam(**kw)
