"""No hangs, no memory kills, no silent reinterpretation (issue #19).

Each test here would hang, allocate tens of GB or accept a wrong input on the code before the
issue; every one is refused (or sampled exactly) at once.
"""

import functools

import numpy as np
import pytest
from scipy import stats

import dlfkit
from dlfkit import montecarlo as mc
from dlfkit.bridges import ContinuousBeam
from dlfkit.data import load_table
from dlfkit.montecarlo import SpectrumOptions, dlf_spectrum
from dlfkit.road import MAX_PROFILE_SAMPLES, RoadProfile
from dlfkit.traffic import VehicleFamily
from dlfkit.units import KIP
from dlfkit.vehicles.paper_trucks import paper_truck

S2 = functools.partial(paper_truck, "S2")


def _no_engine(task):
    raise AssertionError("the engine ran although the run should have been refused")


# ---------------------------------------------------------------------------------- samplers
@pytest.mark.parametrize("mean, sd", [(5e5, 0.0), (5e6, 1e4), (1e4, 1e3)])
def test_a_weight_distribution_with_no_mass_is_refused_at_construction(mean, sd):
    with pytest.raises(ValueError, match=r"puts no mass inside \[weight_min, weight_max\]"):
        VehicleFamily("x", S2, mean, sd, 1e5, 2e5)


def test_a_tiny_mass_is_sampled_exactly_by_inverse_cdf():
    # mean 8 sd below the range: rejection would need ~1e15 draws a value (it hung)
    fam = VehicleFamily("far", S2, 5e5, 5e4, 1e5, 2e5)
    w = mc._Draws("far", 4000, 1, 0, SpectrumOptions(), fam).rows(0, 4000)["gross_weight_n"]
    w = w.to_numpy()
    assert w.min() >= 1e5 and w.max() <= 2e5
    ref = stats.truncnorm(-8.0, -6.0, loc=5e5, scale=5e4)
    assert abs(w.mean() - ref.mean()) < 4 * ref.std() / np.sqrt(w.size)
    assert stats.kstest(w, ref.cdf).pvalue > 1e-3
    # above the range too (survival side), and the same values whatever the windows
    up = VehicleFamily("up", S2, 1e4, 1e4, 1e5, 2e5)
    d = mc._Draws("up", 300, 1, 1, SpectrumOptions(), up)
    whole = d.rows(0, 300)["gross_weight_n"].to_numpy()
    d2 = mc._Draws("up", 300, 1, 1, SpectrumOptions(), up)
    parts = np.concatenate([d2.rows(r, r + 100)["gross_weight_n"].to_numpy()
                            for r in (0, 100, 200)])
    np.testing.assert_array_equal(whole, parts)
    assert whole.min() >= 1e5 and whole.max() <= 2e5


def test_weight_sd_zero_gives_the_mean_exactly():
    fam = VehicleFamily("fixed", S2, 1.5e5, 0.0, 1e5, 2e5)
    w = mc._Draws("fixed", 20, 1, 0, SpectrumOptions(), fam).rows(0, 20)["gross_weight_n"]
    assert (w == 1.5e5).all()


def test_a_usual_mass_keeps_the_draws_of_rejection():
    # Tables 2 and 4 keep >= 80 % of their mass: the draws are those of plain rejection
    row = load_table("gross_weight").loc["T5"]
    rng = np.random.default_rng(5)
    x = rng.normal(row.mean_kips, row.sd_kips, 4000)
    kept = x[(x >= row.min_kips) & (x <= row.max_kips)][:100]
    got = mc.sample_gross_weights("T5", 100, np.random.default_rng(5))
    np.testing.assert_array_equal(got, kept * KIP)


# ----------------------------------------------------------------------------- table sizes
BEAM200 = ContinuousBeam(spans=(30.0, 30.0), flexural_rigidity=2e10, mass_per_length=8e3,
                         n_modes=200)


def test_a_200_mode_beam_at_the_advised_dt_is_refused_before_allocating(monkeypatch):
    monkeypatch.setattr(mc.spectrum, "_run_batch", _no_engine)
    with pytest.raises(ValueError, match=r"need dt <= (\S+) s; at that dt the engine's mode "
                                         r"tables would take [\d.]+ GiB") as e:
        dlf_spectrum("T5", 1, 1, bridge=BEAM200, progress=False)
    advised = float(str(e.value).split("need dt <= ")[1].split(" s")[0])
    with pytest.raises(ValueError, match=r"mode tables for 200 modes .* GiB, beyond "
                                         r"MAX_TABLE_BYTES"):
        dlf_spectrum("T5", 1, 1, bridge=BEAM200, progress=False, dt=advised * 0.99)


def test_from_psd_with_a_dx_beyond_its_point_limit_is_refused_at_once():
    with pytest.raises(ValueError, match=r"needs [\d,]+ points; the limit is MAX_PROFILE_SAMPLES"):
        RoadProfile.from_psd(1e-6, 2.0, start=0.0, end=1000.0, dx=1e-6, gamma_range=(0.05, 3.0))
    with pytest.raises(ValueError, match=r"profile\(s\) x .* exceed MAX_PROFILE_SAMPLES"):
        RoadProfile.from_psd(1e-6, 2.0, start=0.0, end=1000.0, dx=0.01, n_profiles=20_000,
                             method="fft")
    assert MAX_PROFILE_SAMPLES >= 10**7


def test_a_profile_with_one_tiny_spacing_is_not_resampled_at_it(paper_bridge):
    x = np.r_[-80.0, -80.0 + 1e-9, np.linspace(-79.0, 80.0, 160)]
    prof = RoadProfile(x, np.zeros_like(x))
    with pytest.raises(ValueError, match=r"not uniform and its finest spacing is 1e-09 m"):
        dlfkit.simulate(paper_truck("S2", 1.5e5), paper_bridge, 20.0, prof)


# ------------------------------------------------------------- inputs no longer reinterpreted
@pytest.mark.parametrize("kw, exc, message", [
    (dict(speed=True), TypeError, r"speed must be a real number"),
    (dict(n_modes=2.7), TypeError, r"n_modes must be a whole number >= 1, got 2.7"),
    (dict(seed=1.9), TypeError, r"seed must be a whole number >= 0, got 1.9"),
    (dict(seed=True), TypeError, r"seed must be a whole number"),
    (dict(n_spans=2.5, bridge_type="continuous"), TypeError, r"n_spans must be a whole number"),
    (dict(gap=False), TypeError, r"gap must be a real number"),
    (dict(extra_assumptions=[("t4_axles", (1, 2, 1))]), TypeError, r"extra_assumptions must"),
])
def test_crossing_settings_refuse_what_they_used_to_truncate(kw, exc, message):
    from dlfkit.scenario import CrossingSettings
    with pytest.raises(exc, match=message):
        CrossingSettings(**kw)


def test_crossing_settings_still_read_text_and_whole_floats():
    from dlfkit.scenario import CrossingSettings
    s = CrossingSettings(speed="25", n_modes=5.0, seed="3")
    assert (s.speed, s.n_modes, s.seed) == (25.0, 5, 3)


@pytest.mark.parametrize("t4, message", [((1, 1.5, 2), r"t4_axles\[1\] must be a whole"),
                                         ((True, 1, 2), r"t4_axles\[0\]"),
                                         (4, r"t4_axles must be 3 whole numbers")])
def test_t4_axles_must_be_whole_numbers(t4, message):
    from dlfkit.vehicles.paper_trucks import TruckAssumptions
    with pytest.raises(TypeError, match=message):
        TruckAssumptions(t4_axles=t4)


def test_tandem_spread_beyond_the_wheelbase_is_refused():
    from dlfkit.vehicles.paper_trucks import TruckAssumptions
    A = TruckAssumptions(tandems="walking_beam", tandem_spread=5.0)
    paper_truck("S3", 2e5, A)                        # S3's wheelbase is 5.55 m
    with pytest.raises(ValueError, match=r"tandem_spread 5 m is too wide for the T5.*< 4\.267"):
        paper_truck("T5", 3e5, A)
    paper_truck("T5", 3e5, TruckAssumptions(tandem_spread=50.0))   # lumped: spread unused


def test_modal_bridge_without_modal_masses_is_checked_or_warned():
    from dlfkit.bridges import ModalBridge, SimplySupported
    ss = SimplySupported(span=20.0, flexural_rigidity=2e10, mass_per_length=8e3, n_modes=3)
    x = np.linspace(0.0, 20.0, 201)
    unit = ss.mode_shapes(x)                          # amplitude 1, not mass-normalised
    with pytest.raises(ValueError, match=r"hold \[.*\] kg; pass modal_masses"):
        ModalBridge(x=x, shapes=unit, frequencies=ss.natural_frequencies, mass_per_length=8e3)
    with pytest.warns(UserWarning, match="taken as mass-normalised"):
        ModalBridge(x=x, shapes=unit, frequencies=ss.natural_frequencies)
    normalised = unit / np.sqrt(8e3 * 10.0)           # int m phi^2 = m L / 2 = 1 kg
    b = ModalBridge(x=x, shapes=normalised, frequencies=ss.natural_frequencies,
                    mass_per_length=8e3)
    np.testing.assert_allclose(b.modal_masses, 1.0)


def test_cli_prefixes_are_not_options(capsys):
    from dlfkit.app.cli import main
    assert main(["spectrum", "--truck", "S2", "--speed", "20", "--quiet"]) == 2
    assert "unrecognized arguments: --speed 20" in capsys.readouterr().err


@pytest.mark.parametrize("kw, message", [(dict(gap_range=5.0), "gap_range must be two numbers"),
                                         (dict(mix=["T5"]), "mix must be a dict")])
def test_two_truck_traffic_names_its_bad_argument(kw, message):
    from dlfkit.traffic import TwoTruckTraffic
    with pytest.raises(TypeError, match=message):
        TwoTruckTraffic(**kw)


# ------------------------------------------------------------------ raw errors, named errors
@pytest.mark.parametrize("text, message", [
    ("x,z\n0,0\n1,abc\n2,0\n", r"p\.csv, line 3, column 'z' = 'abc' is not a finite number"),
    ("x,z\n0,0\n1,\n2,0\n", r"p\.csv, line 3, column 'z' is empty"),
    ("x,z\n0,0\n2,0\n1,0\n", r"p\.csv, line 4, column 'x': x = 1\.0 is not above"),
    ("", r"p\.csv is not a readable CSV table"),
])
def test_road_profile_csv_errors_name_file_line_and_column(tmp_path, text, message):
    p = tmp_path / "p.csv"
    p.write_text(text)
    with pytest.raises(ValueError, match=message):
        RoadProfile.from_csv(p)


def test_a_damaged_calibration_result_is_named(tmp_path):
    import json
    from dlfkit.calibration import CalibrationResult
    p = tmp_path / "r.json"
    p.write_text(json.dumps({"format": "dlfkit-calibration-1", "best": {}}))
    with pytest.raises(ValueError, match=r"r\.json: the calibration result lacks its "
                                         r"'parameters' entry"):
        CalibrationResult.load(p)


def test_executor_shut_down_or_unable_to_pickle_is_named(monkeypatch):
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
    monkeypatch.setattr(mc.spectrum, "_run_batch", _no_engine)
    ex = ThreadPoolExecutor(1)
    ex.shutdown()
    with pytest.raises(ValueError, match="executor: it has been shut down"):
        dlf_spectrum("S2", 1, 1, executor=ex, progress=False)
    fam = VehicleFamily("anon", lambda w: paper_truck("S2", w), 1.5e5, 1e4, 1e5, 2e5)
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
        with pytest.raises(TypeError, match=r"process pool cannot send the factory of 'anon'"):
            dlf_spectrum(fam, 1, 1, executor=pool, progress=False)


def test_wheels_flying_on_nearly_every_crossing_warn_with_the_iri(monkeypatch):
    def flying(task):
        k = len(task["part"])
        return {"max_dynamic": np.full(k, 2.0), "max_static": np.ones(k), "events": {},
                "dlf_by_response": {}, "lift_off": np.ones(k, bool), "timing": {}}
    monkeypatch.setattr(mc.spectrum, "_run_batch", flying)
    with pytest.warns(mc.LiftOffWarning, match=r"100% of the crossings lifted a wheel.*median "
                                               r"IRI [\d.]+ m/km; roughness_scale 40"):
        dlf_spectrum("S2", 5, 2, progress=False, roughness_scale=40.0)


def test_two_responses_micrometres_apart_are_not_called_repeated(paper_bridge):
    from dlfkit.responses import Deflection
    with pytest.raises(ValueError, match=r"are different but share the column name"):
        paper_bridge.check_responses([Deflection(10.0), Deflection(10.00004)])
    with pytest.raises(ValueError, match="repeated"):
        paper_bridge.check_responses([Deflection(10.0), Deflection(10.0)])


def test_a_tiny_gap_mean_draws_finite_gaps_inside_the_range():
    from dlfkit.traffic import TwoTruckTraffic
    gaps = TwoTruckTraffic(gap_mean=1e-3).draw(0, np.arange(20), np.zeros(20, int))["gap_m"]
    assert np.isfinite(gaps).all() and min(gaps) >= 5.0 and max(gaps) < 5.1   # was inf


def test_simulate_sizes_its_mode_tables_before_building_them():
    with pytest.raises(ValueError, match=r"mode tables of this crossing \(200 modes .* GiB "
                                         r"\(limit MAX_TABLE_BYTES"):
        dlfkit.simulate(paper_truck("T5", 3e5), BEAM200, 24.6, None, dt=9e-6)


def test_a_speed_far_too_high_is_not_blamed_on_a_support(paper_bridge):
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", dlfkit.simulation.SpeedWarning)
        with pytest.raises(ValueError, match=r"advance 50 m a step.*lower the speed or dt"):
            dlfkit.simulate(paper_truck("S2", 1.5e5), paper_bridge, 5e4, None,
                            approach_length=1.0)


def test_modal_csv_errors_name_file_line_and_column(tmp_path):
    from dlfkit.bridges import ModalBridge
    p = tmp_path / "m.csv"
    p.write_text("x_m,mode_1\nfrequency_hz,2.0\n0,0\n5,abc\n10,0\n")
    with pytest.raises(ValueError, match=r"m\.csv, line 4, column 'mode_1': 'abc' is not a "
                                         r"number"):
        ModalBridge.from_csv(p)
    p.write_text("x_m,mode_1\nfrequency_hz,x\n0,0\n5,1\n10,0\n")
    with pytest.raises(ValueError, match=r"line 2, column 'mode_1': 'x'"):
        ModalBridge.from_csv(p)
