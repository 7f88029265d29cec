"""Tests of dlfkit.tracks: parallel wheel tracks with the coherence of an isotropic surface.

Every tolerance is written next to its assertion with the reason for its size.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pytest
import scipy.integrate
import scipy.signal
import scipy.special

from dlfkit.road import RoadProfile
from dlfkit.tracks import ParallelTracks, isotropic_coherence
from dlfkit.units import CM2_PER_CYCLE_PER_M

A = 0.0098 * CM2_PER_CYCLE_PER_M          # Table 4 mean coefficient [m^3]
N = 1.92                                  # Table 4 mean exponent [-]
BAND = (0.05, 3.0)                        # default band [c/m]
B = 1.8                                   # a truck's track width [m]
LENGTH, DX, NPROF, NPERSEG = 400.0, 0.05, 24, 1024


@lru_cache(maxsize=None)
def ensemble(convention="paper", spacing=B, n=N) -> ParallelTracks:
    """A long two-track ensemble (FFT synthesis: fast), shared by the statistical tests."""
    return ParallelTracks.from_psd(A, n, track_spacing=spacing, start=0.0, end=LENGTH, dx=DX,
                                   convention=convention, method="fft", n_profiles=NPROF,
                                   seed=20261221)


def welch_dof(n_x: int, nperseg: int, n_profiles: int) -> float:
    """Effective number of independent complex spectral samples per Welch bin [-].

    Half-overlapping Hann segments: K segments carry the information of K / (1 + 2 c^2)
    independent ones, c = 0.167 the window's overlap correlation (Welch 1967), pooled over
    the batch.
    """
    k = (n_x - nperseg) // (nperseg // 2) + 1
    return n_profiles * k / (1.0 + 2.0 * 0.167**2)


# ------------------------------------------------------------------------------------------
# the coherence function
# ------------------------------------------------------------------------------------------

def coherence_from_line_spectrum(gamma, b, n):
    """The isotropic construction done literally, by quadrature, from G(m) = m^-n.

    2-D spectrum by Abel inversion, Phi(k) = -(1/pi) int_k^inf G'(m) / sqrt(m^2 - k^2) dm,
    then the cross-spectrum of two lines b apart, int Phi(sqrt(gamma^2 + g^2)) cos(2 pi b g) dg,
    over the spectrum of one line, int Phi(sqrt(gamma^2 + g^2)) dg.
    """
    def phi(k):
        # m = k cosh(u): dm / sqrt(m^2 - k^2) = du, no endpoint singularity
        f = lambda u: n * (k * math.cosh(u)) ** (-n - 1.0)
        return scipy.integrate.quad(f, 0.0, 60.0 / n, limit=200)[0] / math.pi

    line = lambda g: phi(math.hypot(gamma, g))
    cross = scipy.integrate.quad(line, 0.0, np.inf, weight="cos", wvar=2 * math.pi * b)[0]
    auto = scipy.integrate.quad(line, 0.0, np.inf, limit=200)[0]
    return cross / auto


@pytest.mark.parametrize("n", [1.2, 1.92, 2.0, 3.0])
def test_coherence_is_that_of_the_isotropic_construction(n):
    gamma = np.array([0.05, 0.2, 0.5])
    rho = isotropic_coherence(gamma, B, n)
    ref = [coherence_from_line_spectrum(g, B, n) for g in gamma]
    # two nested quadratures of smooth integrands: ~1e-7 absolute
    np.testing.assert_allclose(rho, ref, rtol=0, atol=2e-6)
    # and the line spectrum itself came back (Abel pair): int Phi = G = gamma^-n
    assert rho[0] > rho[1] > rho[2] > 0


def test_closed_forms():
    z = np.array([1e-3, 0.1, 0.5, 1.0, 2.0, 5.0, 20.0])
    gamma = z / (2 * np.pi * B)
    # n = 2: Dodds & Robson's exponent: z K1(z)
    np.testing.assert_allclose(isotropic_coherence(gamma, B, 2.0), z * scipy.special.k1(z),
                               rtol=1e-12)
    # n = 1: exp(-z); n = 3: (1 + z) exp(-z) (K_1/2 and K_3/2 are elementary)
    np.testing.assert_allclose(isotropic_coherence(gamma, B, 1.0), np.exp(-z), rtol=1e-12)
    np.testing.assert_allclose(isotropic_coherence(gamma, B, 3.0), (1 + z) * np.exp(-z),
                               rtol=1e-12)


def test_coherence_limits():
    g = np.geomspace(0.01, 10.0, 50)
    # spacing 0: one line, coherence 1 at every frequency
    np.testing.assert_array_equal(isotropic_coherence(g, 0.0, N), 1.0)
    np.testing.assert_array_equal(isotropic_coherence(0.0, B, N), 1.0)
    # decreasing in gamma and in spacing, in (0, 1]
    rho = isotropic_coherence(g, B, N)
    assert np.all(np.diff(rho) < 0) and np.all((rho > 0) & (rho <= 1))
    assert np.all(isotropic_coherence(g, 2 * B, N) < rho)
    # wide spacing: coherence -> 0 at high gamma (~ z^((n-1)/2) e^-z)
    assert isotropic_coherence(1.0, 10.0, N) < 1e-25
    assert isotropic_coherence(3.0, B, N) < 1e-12


def test_band_limited_surface():
    gb = BAND[1]
    g = np.array([0.06, 0.3, 1.0, 2.0, 2.9])
    band = isotropic_coherence(g, B, N, gamma_range=BAND)
    # independent quadrature of rho = -int G'(m) J0(2 pi b sqrt(m^2 - g^2)) dm / G + jump term
    def ref(gam):
        j0 = lambda m: scipy.special.j0(2 * np.pi * B * math.sqrt(m * m - gam * gam))
        body = scipy.integrate.quad(lambda m: N * m ** (-N - 1) * j0(m), gam, gb, limit=400)[0]
        return (body + gb**-N * j0(gb)) / gam**-N
    np.testing.assert_allclose(band, [ref(v) for v in g], rtol=0, atol=1e-9)
    # the cut changes rho by less than 2 (gamma/gamma_b)^n (two terms, each at most r^-n)
    pure = isotropic_coherence(g, B, N)
    assert np.all(np.abs(band - pure) < 2 * (g / gb) ** N)
    # spacing 0 is 1; at gamma_b every line's content is along the track: coherence 1; NaN above
    np.testing.assert_allclose(isotropic_coherence(g, 0.0, N, gamma_range=BAND), 1.0, atol=1e-12)
    assert isotropic_coherence(gb, B, N, gamma_range=BAND) == pytest.approx(1.0, abs=1e-12)
    assert math.isnan(isotropic_coherence(gb * 1.01, B, N, gamma_range=BAND))


# ------------------------------------------------------------------------------------------
# generated tracks: PSD and coherence
# ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("convention", ["paper", "one-sided"])
def test_each_track_has_the_psd(convention):
    tr = ensemble(convention)
    gamma, s = tr.psd_estimate(nperseg=NPERSEG, convention="paper" if convention == "paper"
                               else "one-sided")
    sel = (gamma >= 2 * BAND[0]) & (gamma <= BAND[1] / 1.5)
    ratio = s[:, sel] / (A * gamma[sel] ** -N)
    k = welch_dof(tr.x.size, NPERSEG, NPROF)
    # a single bin's relative sampling error is 1/sqrt(K) ~ 4.5 %; 5 sigma per bin
    assert np.all(np.abs(ratio - 1) < 5.0 / math.sqrt(k))
    # the log-average over ~150 bins: ~0.4 % sampling error; 3 % (bias of the Welch window
    # on a steep spectrum included)
    assert np.all(np.abs(np.exp(np.mean(np.log(ratio), axis=1)) - 1) < 0.03)


@pytest.mark.parametrize("spacing, n", [(B, N), (0.6, 2.5), (3.6, 1.5)])
def test_tracks_have_the_isotropic_coherence(spacing, n):
    tr = ensemble("paper", spacing, n)
    gamma, rho_hat = tr.coherence_estimate(0, 1, nperseg=NPERSEG)
    sel = (gamma >= 2 * BAND[0]) & (gamma <= BAND[1] / 1.2)
    rho = isotropic_coherence(gamma[sel], spacing, n)
    k = welch_dof(tr.x.size, NPERSEG, NPROF)
    # Sampling error of the real coherence from K complex Gaussian pairs: (1 - rho^2)/sqrt(2K)
    sigma = (1 - rho**2) / math.sqrt(2 * k)
    zscore = (rho_hat[sel] - rho) / sigma
    assert np.all(np.abs(zscore) < 4.5), np.abs(zscore).max()      # ~200 bins, 4.5 sigma
    # the sampling error is what it is said to be: mean z^2 ~ 1 (chi^2 over ~200 bins)
    assert 0.6 < np.mean(zscore**2) < 1.5


def test_band_limited_surface_generates_its_coherence():
    tr = ParallelTracks.from_psd(A, N, track_spacing=B, start=0.0, end=LENGTH, dx=DX,
                                 method="fft", n_profiles=NPROF, seed=77,
                                 coherence="isotropic-band")
    gamma, rho_hat = tr.coherence_estimate(nperseg=NPERSEG)
    sel = (gamma >= 2 * BAND[0]) & (gamma <= 2.9)
    rho = isotropic_coherence(gamma[sel], B, N, gamma_range=BAND)
    k = welch_dof(tr.x.size, NPERSEG, NPROF)
    # the same 4.5-sigma sampling bound as the power-law surface, up to gamma_b, where this
    # model's rho oscillates (-0.2 .. 0.3 at 2.8-2.95 c/m) and returns to 1
    assert np.all(np.abs(rho_hat[sel] - rho) < 4.5 * (1 - rho**2) / math.sqrt(2 * k))


def test_per_profile_spectra_and_seeds():
    a, n = np.array([A, 3 * A]), np.array([1.5, 2.5])
    kw = dict(track_spacing=B, start=0.0, end=30.0, method="fft")
    both = ParallelTracks.from_psd(a, n, n_profiles=2, seed=[3, 4], **kw)
    for i in range(2):   # each row has its own spectrum and coherence, as if made alone
        alone = ParallelTracks.from_psd(a[i], n[i], seed=[3, 4][i], **kw)
        np.testing.assert_allclose(both.elevations[:, i], alone.elevations, rtol=0,
                                   atol=1e-12 * alone.elevations.std())


def test_magnitude_squared_coherence_is_scipys():
    tr = ensemble()
    one = ParallelTracks(tr.x, tr.elevations[:, 0], tr.offsets)
    g, msc = one.coherence_estimate(nperseg=512, kind="magnitude-squared")
    g2, ref = scipy.signal.coherence(one.elevations[0], one.elevations[1], fs=1 / one.dx,
                                     nperseg=512)
    np.testing.assert_array_equal(g, g2)
    np.testing.assert_allclose(msc, ref, rtol=1e-10, atol=1e-14)


def test_spacing_zero_gives_identical_tracks():
    for method in ("cosine", "fft"):
        tr = ParallelTracks.from_psd(A, N, track_spacing=0.0, start=0.0, end=60.0,
                                     method=method, seed=4)
        np.testing.assert_allclose(tr.elevations[1], tr.elevations[0], rtol=0,
                                   atol=1e-12 * tr.elevations[0].std())


def test_wide_spacing_decorrelates_the_short_waves():
    tr = ensemble("paper", 12.0, N)
    gamma, rho_hat = tr.coherence_estimate(nperseg=NPERSEG)
    high = (gamma > 0.3) & (gamma < 2.5)          # z > 22: rho < 1e-8
    k = welch_dof(tr.x.size, NPERSEG, NPROF)
    assert np.all(np.abs(rho_hat[high]) < 4.5 / math.sqrt(2 * k))


def test_callable_coherence_and_three_tracks():
    corr = lambda g, b: np.exp(-b * g / 0.5)            # an exponential model of one's own
    tr = ParallelTracks.from_psd(A, 2.0, offsets=[-1.0, 0.0, 1.0], start=0.0, end=LENGTH,
                                 dx=DX, method="fft", n_profiles=NPROF, seed=9, coherence=corr)
    assert tr.n_tracks == 3 and tr.spacing == pytest.approx(1.0)
    k = welch_dof(tr.x.size, NPERSEG, NPROF)
    for i, j in ((0, 1), (1, 2), (0, 2)):
        gamma, rho_hat = tr.coherence_estimate(i, j, nperseg=NPERSEG)
        sel = (gamma >= 0.1) & (gamma <= 2.5)
        rho = corr(gamma[sel], abs(tr.offsets[i] - tr.offsets[j]))
        assert np.all(np.abs(rho_hat[sel] - rho) < 4.5 * (1 - rho**2) / math.sqrt(2 * k))


# ------------------------------------------------------------------------------------------
# exact relations to RoadProfile, seeds, fade-in
# ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("method", ["cosine", "fft"])
def test_track_zero_is_roadprofile_from_psd(method):
    kw = dict(start=-20.0, end=40.0, dx=0.05, method=method, n_profiles=3, seed=11,
              convention="one-sided", fade_in_length=5.0)
    tr = ParallelTracks.from_psd(A, N, track_spacing=B, **kw)
    np.testing.assert_array_equal(tr.tracks[0].as_batch(), RoadProfile.from_psd(A, N, **kw)
                                  .as_batch())
    np.testing.assert_array_equal(tr.x, RoadProfile.from_psd(A, N, **kw).x)
    iso = ParallelTracks.iso8608("c", track_spacing=B, start=0.0, end=50.0, seed=2)
    np.testing.assert_array_equal(iso.tracks[0].elevation,
                                  RoadProfile.iso8608("C", start=0.0, end=50.0, seed=2).elevation)


@pytest.mark.parametrize("method", ["cosine", "fft"])
def test_seeds_and_batches(method):
    def make(seed, n_profiles=3):
        return ParallelTracks.from_psd(A, N, track_spacing=B, start=0.0, end=30.0,
                                       method=method, n_profiles=n_profiles,
                                       seed=seed).elevations

    np.testing.assert_array_equal(make(7), make(7))
    assert not np.allclose(make(7)[1], make(8)[1])
    np.testing.assert_array_equal(make(np.random.SeedSequence(7)), make(7))
    small = make(7, 3)
    # a larger batch starts with the smaller one's profiles, on every track (to rounding)
    np.testing.assert_allclose(make(7, 5)[:, :3], small, rtol=0, atol=1e-12 * small.std())
    # a sequence of seeds: row i of every track is what seed i alone gives
    rows = make([5, 6, 7])
    np.testing.assert_allclose(rows[:, 2], make(7, 1), rtol=0, atol=1e-12 * small.std())
    # a Generator is used as-is: reproducible from the same state, advancing between calls
    g1, g2 = np.random.default_rng(3), np.random.default_rng(3)
    np.testing.assert_array_equal(make(g1), make(g2))
    assert not np.allclose(make(g1)[1], make(np.random.default_rng(3))[1])
    # the second track is not the first
    assert not np.allclose(small[0], small[1])


def test_faded_in_matches_from_psd_fade():
    kw = dict(track_spacing=B, start=0.0, end=40.0, method="fft", n_profiles=2, seed=1)
    faded = ParallelTracks.from_psd(A, N, fade_in_length=8.0, **kw)
    np.testing.assert_array_equal(ParallelTracks.from_psd(A, N, **kw).faded_in(8.0).elevations,
                                  faded.elevations)
    assert np.all(faded.elevations[..., 0] == 0.0)


def test_lanes_feed_simulate():
    import dlfkit
    from dlfkit.vehicles import Convoy, SprungMass
    bridge = dlfkit.Bridge.paper_example()
    tr = ParallelTracks.from_psd(A, N, track_spacing=B, start=-15.0, end=bridge.length + 5.0,
                                 seed=3, method="fft", fade_in_length=5.0)
    lanes = tr.as_lanes()
    assert len(lanes) == 2 and all(isinstance(p, RoadProfile) for p in lanes)
    np.testing.assert_array_equal(lanes[1].elevation, tr.elevations[1])
    # a vehicle whose contacts are in lane 1 rides track 1: the same run as over track 1 alone
    car = SprungMass(20e3, 2e6, 2e4)
    kw = dict(speed=20.0, approach_length=10.0, history=False)
    in_lane_1 = dlfkit.simulate(Convoy((car,), lanes=(1,)), bridge, profile=lanes, **kw)
    alone = dlfkit.simulate(car, bridge, profile=tr.tracks[1], **kw)
    on_track_0 = dlfkit.simulate(car, bridge, profile=tr.tracks[0], **kw)
    assert in_lane_1.dlf == pytest.approx(alone.dlf, rel=1e-12)
    assert in_lane_1.dlf != pytest.approx(on_track_0.dlf, rel=1e-6)


# ------------------------------------------------------------------------------------------
# tables
# ------------------------------------------------------------------------------------------

def test_csv_round_trip(tmp_path):
    tr = ParallelTracks.from_psd(A, N, track_spacing=B, start=0.0, end=10.0, n_profiles=2,
                                 seed=5, method="fft")
    back = ParallelTracks.from_csv(tr.to_csv(tmp_path / "t.csv"))
    np.testing.assert_array_equal(back.elevations, tr.elevations)
    np.testing.assert_array_equal(back.x, tr.x)
    np.testing.assert_array_equal(back.offsets, tr.offsets)
    one = ParallelTracks(tr.x, tr.elevations[:, 0], tr.offsets)
    back1 = ParallelTracks.from_csv(one.to_csv(tmp_path / "one.csv"), offsets=[0.0, 2.0])
    np.testing.assert_array_equal(back1.elevations, one.elevations)
    assert back1.spacing == 2.0


def test_measured_two_track_file(tmp_path):
    f = tmp_path / "measured.csv"
    x = np.arange(0, 20) * 0.25
    lines = ["dist_ft,left_mm,right_mm"] + [f"{v / 0.3048},{math.sin(v)},{math.cos(v)}"
                                            for v in x]
    f.write_text("\n".join(lines) + "\n")
    tr = ParallelTracks.from_csv(f, x_column="dist_ft", x_unit=0.3048, elevation_unit=1e-3,
                                 track_spacing=1.8)
    np.testing.assert_allclose(tr.x, x, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(tr.elevations[1], np.cos(x) * 1e-3, rtol=1e-12)
    np.testing.assert_allclose(tr.offsets, [-0.9, 0.9])


def _write(path, text):
    path.write_text(text)
    return path


@pytest.mark.parametrize("text, message", [
    ("x,l,r\n0,1,1\n1,2,2\n2,3,\n", r"m\.csv: column 'r' ends at line 3 .*line 4: tracks of "
                                    r"different lengths"),
    ("x,l,r\n0,1,1\n1,2,\n2,3,3\n", r"line 3, column 'r': empty cell"),
    ("x,l,r\n0,1,1\n1,2,abc\n2,3,3\n", r"line 3, column 'r': 'abc' is not a number"),
    ("x,l,r\n0,1,1\n1,2,2\n2.5,3,3\n", r"line 4, column 'x': step 1.5 differs .* uniformly"),
    ("x,l,r\n0,1,1\n1,2,2\n1,3,3\n", r"line 4, column 'x': x must be strictly increasing"),
    ("x,l,r\n0,1,1\n1,2,nan\n2,3,3\n", r"line 3, column 'r': 'nan' is not a finite number"),
])
def test_bad_csv_names_file_line_and_column(tmp_path, text, message):
    with pytest.raises(ValueError, match=message):
        ParallelTracks.from_csv(_write(tmp_path / "m.csv", text), track_spacing=1.8)


def test_from_profiles_checks_the_grids():
    p = RoadProfile.flat(0.0, 10.0, 0.05)
    tr = ParallelTracks.from_profiles([p, p], track_spacing=1.8)
    assert tr.n_tracks == 2 and tr.spacing == pytest.approx(1.8)
    with pytest.raises(ValueError, match=r"profiles\[1\].*different lengths or spacing"):
        ParallelTracks.from_profiles([p, RoadProfile.flat(0.0, 12.0, 0.05)], track_spacing=1.8)
    with pytest.raises(ValueError, match=r"profiles\[1\].*different lengths or spacing"):
        ParallelTracks.from_profiles([p, RoadProfile.flat(0.0, 10.0, 0.1)], track_spacing=1.8)


# ------------------------------------------------------------------------------------------
# bad input
# ------------------------------------------------------------------------------------------

X = np.linspace(0.0, 1.0, 11)
Z = np.zeros((2, 11))
KW = dict(start=0.0, end=10.0)


@pytest.mark.parametrize("call, error, message", [
    (lambda: ParallelTracks.from_psd(A, N, track_spacing=-1.0, **KW), ValueError,
     "track_spacing must be >= 0"),
    (lambda: ParallelTracks.from_psd(A, N, **KW), TypeError, "track_spacing"),
    (lambda: ParallelTracks.from_psd(A, N, track_spacing=1.0, offsets=[0, 1], **KW), ValueError,
     "not both"),
    (lambda: ParallelTracks.from_psd(A, N, offsets=[1.0, 0.0], **KW), ValueError,
     "offsets must be non-decreasing"),
    (lambda: ParallelTracks.from_psd(A, N, track_spacing=1.0, n_tracks=1, **KW), ValueError,
     "n_tracks"),
    (lambda: ParallelTracks.from_psd(A, N, track_spacing=1.0, coherence="gaussian", **KW),
     ValueError, "coherence must be one of"),
    (lambda: ParallelTracks.from_psd(A, N, track_spacing=1.0, coherence=lambda g, b: 1.5 + 0 * g,
                                     **KW), ValueError, r"coherence must lie in \[0, 1\]"),
    (lambda: ParallelTracks.from_psd(A, N, track_spacing=1.0, coherence=lambda g, b: -0.1 + 0 * g,
                                     **KW), ValueError, r"coherence must lie in \[0, 1\]"),
    (lambda: ParallelTracks.from_psd(A, N, offsets=[0, 1, 2],
                                     coherence=lambda g, b: np.where(b < 1.5, 1.0, 0.0) + 0 * g,
                                     **KW), ValueError, "not positive semi-definite"),
    (lambda: ParallelTracks.from_psd(A, N, offsets=[0, 1, 2],
                                     coherence=lambda g, b: np.where(b < 1.5, 0.9, 0.0) + 0 * g,
                                     **KW), ValueError, "not positive semi-definite"),
    (lambda: ParallelTracks.from_psd(A, N, track_spacing=1.0, psd_frequency="hz", **KW),
     ValueError, "psd_frequency"),
    (lambda: ParallelTracks.from_psd(A, 7.0, track_spacing=1.0, **KW), ValueError, "n must be"),
    (lambda: ParallelTracks.from_psd(A, N, track_spacing=1.0, seed=[1, 2], **KW), ValueError,
     "seed"),
    (lambda: ParallelTracks(X, [np.zeros(11), np.zeros(10)], [0, 1]), ValueError,
     "different lengths"),
    (lambda: ParallelTracks(X, np.zeros((2, 10)), [0, 1]), ValueError, "len\\(x\\)"),
    (lambda: ParallelTracks(X, Z, [0, 1, 2]), ValueError, "offsets must give one"),
    (lambda: ParallelTracks(X, Z, [1, 0]), ValueError, "offsets must be non-decreasing"),
    (lambda: ParallelTracks(X, Z[:1], [0]), ValueError, "at least 2 tracks"),
    (lambda: ParallelTracks(X ** 2, Z, [0, 1]), ValueError, "uniformly spaced"),
    (lambda: ParallelTracks(X, Z, [0, 1]).coherence_estimate(0, 2), IndexError, "j=2"),
    (lambda: ParallelTracks(X, Z, [0, 1]).coherence_estimate(kind="abs"), ValueError, "kind"),
    (lambda: ParallelTracks(X, Z, [0, 1]).faded_in(-1), ValueError, "length"),
    (lambda: ParallelTracks(X, np.zeros((3, 11)), [0, 1, 3]).spacing, ValueError,
     "not equally spaced"),
    (lambda: isotropic_coherence(1.0, -1.0, N), ValueError, "track_spacing must be >= 0"),
    (lambda: isotropic_coherence(-1.0, 1.0, N), ValueError, "gamma must be >= 0"),
    (lambda: isotropic_coherence(1.0, 1.0, 0.0), ValueError, "n must be"),
    (lambda: isotropic_coherence(1.0, 1.0, N, gamma_range=(3, 1)), ValueError, "gamma_range"),
])
def test_bad_input_names_the_parameter(call, error, message):
    with pytest.raises(error, match=message):
        call()


def test_numbers_quoted_in_the_model_document():
    # docs/model.md §3.6: n = 1.92, b = 1.8 m
    rho = isotropic_coherence([0.05, 0.1, 0.2, 0.5], B, N)
    np.testing.assert_allclose(rho, [0.79, 0.53, 0.22, 0.01], atol=0.006)
    assert isotropic_coherence(0.108, B, N) == pytest.approx(0.5, abs=0.002)
