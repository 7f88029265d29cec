"""Calibration validates before it searches, and resumes only its own run (issue #19).

The spectrum is replaced by a fast stand-in (``_fake_spectrum``, DLF rising with speed and
friction): what is tested is what is refused and when, not the physics.
"""

import types

import numpy as np
import pandas as pd
import pytest

import dlfkit.calibration.evaluation as evaluation
from dlfkit.bridges import ContinuousBeam
from dlfkit.calibration import Parameter, calibrate, read_target
from dlfkit.runstore import DamagedRunError, RunLock, RunLockedError, RunMismatchError

CALLS = []


def _fake_spectrum(truck, n_weights, n_profiles, *, bridge, seed, options, progress):
    CALLS.append(truck)
    rng = np.random.default_rng(seed)
    k = n_weights * n_profiles
    dlf = (1.0 + 0.004 * options.speed + options.assumptions.friction_ratio
           + 0.01 * rng.standard_normal(k))
    frame = pd.DataFrame({"weight_index": np.repeat(np.arange(n_weights), n_profiles),
                          "dlf": dlf, "lift_off": np.zeros(k, bool),
                          "a_m3": np.full(k, 2e-7), "n": np.full(k, 2.0)})
    return types.SimpleNamespace(frame=frame)


@pytest.fixture(autouse=True)
def fake(monkeypatch):
    CALLS.clear()
    monkeypatch.setattr(evaluation, "dlf_spectrum", _fake_spectrum)
    monkeypatch.setattr(evaluation, "_deck_iri", lambda frame, opt: 2.0)


TARGET = pd.DataFrame({"truck": ["S2"], "mean": [1.2]})
KW = dict(budget=8, seed=1, n_weights=4, n_profiles=2, final_top=0, jacobian=False,
          progress=False)
FRICTION = [Parameter("friction_ratio", 0.05, 0.15)]


@pytest.mark.parametrize("column, value, message", [
    ("lift_off_fraction", 1.2, r"S2 lift_off_fraction = 1\.2 is impossible.*\[0, 1\]"),
    ("mean", 0.95, r"S2 mean = 0\.95 is impossible.*\[1, 3\]"),
    ("mean", 40.0, r"S2 mean = 40 is impossible"),
    ("sd", -0.01, r"S2 sd = -0\.01 is impossible"),
])
def test_impossible_targets_refused_before_the_first_run(column, value, message):
    target = pd.DataFrame({"truck": ["S2"], column: [value]})
    with pytest.raises(ValueError, match=message):
        calibrate(target, FRICTION, **KW)
    assert CALLS == []


def test_percentiles_out_of_order_and_cells_named(tmp_path):
    with pytest.raises(ValueError, match=r"S3's percentiles are out of order \(p50 = 1\.3 > "
                                         r"p95 = 1\.2\)"):
        read_target(pd.DataFrame({"truck": ["S3"], "p05": [1.0], "p50": [1.3], "p95": [1.2]}))
    f = tmp_path / "t.csv"
    f.write_text("truck,mean\nS2,1.2\nT4,abc\n")
    with pytest.raises(ValueError, match=r"t\.csv: T4 mean = 'abc' is not a number"):
        read_target(f)


def test_a_choice_that_does_not_exist_is_refused_before_running():
    p = Parameter("psd_frequency", choices=("radians", "cycle"))
    with pytest.raises(ValueError, match=r"psd_frequency: the choice 'cycle' is not a value"):
        calibrate(TARGET, [p], **KW)
    assert CALLS == []


def test_a_range_end_the_options_refuse_is_refused_before_running():
    with pytest.raises(ValueError, match=r"speed: the range end 300.*not a value"):
        calibrate(TARGET, [Parameter("speed", 10.0, 300.0, unit="m/s")], **KW)
    assert CALLS == []


def test_a_range_on_a_field_of_choices_is_refused():
    with pytest.raises(ValueError, match=r"tires_other_axle: .*takes choices"):
        Parameter("tires_other_axle", 2, 4)            # 2.7 tires is no truck
    with pytest.raises(ValueError, match=r"psd_frequency: .*takes choices"):
        Parameter("psd_frequency", 0.0, 1.0)


def test_all_weights_zero_is_refused():
    with pytest.raises(ValueError, match="all 1 are zero"):
        calibrate(TARGET, FRICTION, weights={"S2_mean": 0.0}, **KW)
    assert CALLS == []


def test_most_candidates_failing_stops_with_the_reason(monkeypatch):
    def picky(truck, n_weights, n_profiles, *, options, **kw):
        if options.assumptions.friction_ratio > 0.1:
            raise ValueError("this truck does not exist")
        return _fake_spectrum(truck, n_weights, n_profiles, options=options, **kw)
    monkeypatch.setattr(evaluation, "dlf_spectrum", picky)
    with pytest.raises(ValueError, match=r"stopped: \d+ of \d+ candidates failed.*does not exist"):
        calibrate(TARGET, [Parameter("friction_ratio", 0.09, 0.5, nominal=0.09)],
                  **dict(KW, budget=20))


def test_a_failed_candidate_is_counted_in_the_summary(monkeypatch):
    def picky(truck, n_weights, n_profiles, *, options, **kw):
        if options.assumptions.friction_ratio > 0.14:
            raise ValueError("too much friction")
        return _fake_spectrum(truck, n_weights, n_profiles, options=options, **kw)
    monkeypatch.setattr(evaluation, "dlf_spectrum", picky)
    res = calibrate(TARGET, [Parameter("friction_ratio", 0.05, 0.15, nominal=0.06)],
                    **dict(KW, budget=16))
    n_failed = int((res.evaluations["error"] != "").sum())
    assert n_failed >= 1
    assert f"failed candidates: {n_failed} of {len(res.evaluations)}" in res.summary()


# ---------------------------------------------------------------------------------- resume
def test_resume_without_the_run_description_is_refused(tmp_path):
    out = tmp_path / "run"
    calibrate(TARGET, FRICTION, out=out, **KW)
    (out / "run.json").unlink()
    with pytest.raises(DamagedRunError, match=r"run\.json \(the run's description\) is missing"):
        calibrate(TARGET, FRICTION, out=out, resume=True, **KW)


def test_resume_with_nan_or_foreign_evaluations_is_refused(tmp_path):
    out = tmp_path / "run"
    calibrate(TARGET, FRICTION, out=out, **KW)
    f = out / "evaluations.jsonl"
    lines = f.read_text().splitlines(keepends=True)
    f.write_text(lines[0] + lines[1].replace('"S2_mean": ', '"S2_mean": NaN, "x": ', 1))
    with pytest.raises(DamagedRunError, match=r"evaluations\.jsonl, line 2: non-finite 'S2_mean'"):
        calibrate(TARGET, FRICTION, out=out, resume=True, **KW)
    other = tmp_path / "other"
    calibrate(TARGET, FRICTION, out=other, **dict(KW, seed=2))
    f.write_text(lines[0] + (other / "evaluations.jsonl").read_text().splitlines()[1] + "\n")
    with pytest.raises(DamagedRunError, match="line 2: an evaluation of another run"):
        calibrate(TARGET, FRICTION, out=out, resume=True, **KW)
    f.write_text("".join(lines))
    CALLS.clear()
    calibrate(TARGET, FRICTION, out=out, resume=True, **KW)
    assert CALLS == []                                   # every evaluation was read back


def test_resume_with_another_bridge_definition_is_refused(tmp_path):
    a = ContinuousBeam(spans=(20.0, 20.0), flexural_rigidity=2e10, mass_per_length=8e3)
    b = ContinuousBeam(spans=(20.0, 20.0), flexural_rigidity=4e10, mass_per_length=16e3)
    out = tmp_path / "run"
    calibrate(TARGET, FRICTION, out=out, bridge=a, **KW)
    with pytest.raises(RunMismatchError, match=r"other arguments \(differs in.*fingerprints"):
        calibrate(TARGET, FRICTION, out=out, bridge=b, resume=True, **KW)


def test_a_held_calibration_folder_is_refused(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    with RunLock(out / "run.lock", "held"):
        with pytest.raises(RunLockedError, match="in use by another process"):
            calibrate(TARGET, FRICTION, out=out, **KW)
    assert CALLS == []
    calibrate(TARGET, FRICTION, out=out, **KW)
    assert not (out / "run.lock").exists()
