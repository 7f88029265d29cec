"""Issue #10: bad or extreme inputs end in a clear error naming the parameter, or a finite result.

Covers the validators, SpectrumOptions, dlf_spectrum's argument checks, SpectrumResult files,
the command line (in process, through ``main``), interrupt and resume, fork pools and the
memory of the streamed draws. Engine runs are at most a few crossings of a 25 m bridge.
"""

import dataclasses
import multiprocessing
import re
import time
import tracemalloc
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

import dlfkit
from dlfkit import _validate as V
from dlfkit import montecarlo as mc
from dlfkit.app.cli import main
from dlfkit.montecarlo import SpectrumOptions, SpectrumResult, dlf_spectrum

FAST = settings(max_examples=25, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])
SLOW = settings(max_examples=4, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])
SHORT = dict(approach_length=5.0, fade_in_length=2.0, progress=False)

#: Every bad case the suite tries is counted here (by the tests that loop over lists).
JUNK = [True, False, np.True_, "20", "abc", "", None, b"1", [1.0], (1, 2), {}, 1j, object(),
        float("nan"), float("inf"), -float("inf")]


@pytest.fixture(scope="module")
def bridge():
    return dataclasses.replace(dlfkit.Bridge.paper_example(), span=25.0)


@pytest.fixture(scope="module")
def tiny(bridge):
    """The reference: 2 weights x 2 profiles, uninterrupted."""
    return dlf_spectrum("S2", 2, 2, bridge=bridge, seed=7, batch_size=1, **SHORT)


def _names(exc_info, name):
    assert name in str(exc_info.value), f"{name!r} not in {exc_info.value!r}"


# ---------------------------------------------------------------------------------- validators
@pytest.mark.parametrize("bad", JUNK)
@pytest.mark.parametrize("check", [
    lambda v: V.positive("speed", v, "m/s"), lambda v: V.nonnegative("speed", v),
    lambda v: V.in_range("speed", v, 0.0, 10.0), lambda v: V.as_float("speed", v)])
def test_numbers_refuse_junk(check, bad):
    with pytest.raises((TypeError, ValueError)) as e:
        check(bad)
    _names(e, "speed")


def test_bool_is_not_a_number_and_messages_give_range():
    with pytest.raises(TypeError, match=r"speed must be a real number > 0 m/s, got True"):
        V.positive("speed", True, "m/s")
    with pytest.raises(ValueError, match=r"speed must be in \[0, 10\], got 11"):
        V.in_range("speed", 11, 0, 10)
    with pytest.raises(TypeError, match="speed"):
        V.positive("speed", np.array(True), "m/s")
    assert V.positive("speed", np.float32(2.5)) == 2.5


@given(st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**30, 10**30),
                 st.booleans(), st.text(max_size=5), st.none(),
                 st.lists(st.floats(), max_size=3)))
@FAST
def test_positive_returns_finite_positive_or_names_parameter(value):
    try:
        out = V.positive("span", value, "m")
    except (TypeError, ValueError) as exc:
        assert "span" in str(exc)
    else:
        assert isinstance(out, float) and np.isfinite(out) and out > 0
        assert not isinstance(value, (bool, str))


@pytest.mark.parametrize("bad", ["no", "yes", None, 0, 1, 1.0, "True", np.int8(1), [True]])
def test_flag_refuses_non_booleans(bad):
    with pytest.raises(TypeError, match="lift_off must be True or False"):
        V.flag("lift_off", bad)


def test_flag_accepts_booleans():
    assert V.flag("f", True) is True and V.flag("f", np.False_) is False


@pytest.mark.parametrize("bad, exc", [(True, TypeError), (2.5, TypeError), ("3", TypeError),
                                      (None, TypeError), (float("nan"), TypeError),
                                      (float("inf"), TypeError), (1e300, TypeError),
                                      (0, ValueError), (-3, ValueError), (11, ValueError),
                                      ([1], TypeError), (1j, TypeError)])
def test_integer_refuses(bad, exc):
    with pytest.raises(exc, match=r"n_weights must be .*\[1, 10\]"):
        V.integer("n_weights", bad, 1, 10)


@given(st.integers(-100, 100))
@FAST
def test_integer_accepts_whole_numbers(k):
    for v in (k, np.int64(k), float(k)):
        try:
            out = V.integer("k", v, 0, 50)
        except ValueError as exc:
            assert not 0 <= k <= 50 and "k must be in [0, 50]" in str(exc)
        else:
            assert out == k and type(out) is int


def test_check_keywords_lists_valid_ones():
    with pytest.raises(TypeError, match=r"unknown keyword 'sped' for f \(did you mean 'speed'"
                                        r"\?\); valid: dt, speed"):
        V.check_keywords("f", {"sped": 1}, ["speed", "dt"])
    V.check_keywords("f", {"speed": 1}, ["speed", "dt"])


@pytest.mark.parametrize("bad", [[True, False], np.array([1, 0], bool), ["1", "2"], "12",
                                 [[1, 2], [3]], [1, "a"], [1j], [np.nan], [1, np.inf]])
def test_finite_array_refuses(bad):
    with pytest.raises((TypeError, ValueError)) as e:
        V.finite_array("loads", bad)
    _names(e, "loads")


# --------------------------------------------------------------------------- SpectrumOptions
OPTION_JUNK = {
    "speed": [True, "20", 0, -1, float("nan"), 1e9, None],
    "roughness_per": ["day", None, 1, ["weight"]],
    "convention": ["three-sided", None, True],
    "psd_frequency": ["hz", None, 2],
    "roughness_scale": [-1, True, "1", float("inf"), 1e9],
    "dx": [0, -0.1, 5.0, True, "0.02"],
    "dt": [0, -1e-3, True, float("nan")],
    "approach_length": [-1, True, float("inf")],
    "fade_in_length": [-1, "10", float("nan")],
    "lift_off": ["no", None, 0, 1, "False"],
    "gamma_range": [(3.0, 0.05), (0.0, 3.0), (1.0,), "ab", 5, (True, 2.0), (1.0, np.nan)],
    "assumptions": [{}, None, "leaf"],
}
OPTION_CASES = [(k, v) for k, vals in OPTION_JUNK.items() for v in vals]


@pytest.mark.parametrize("field, bad", OPTION_CASES)
def test_options_refuse_with_field_name(field, bad):
    with pytest.raises((TypeError, ValueError)) as e:
        SpectrumOptions(**{field: bad})
    _names(e, field)


# ------------------------------------------------------------------ dlf_spectrum's arguments
CALL_JUNK = [
    (dict(truck="S9"), "truck"), (dict(truck=None), "truck"), (dict(truck=["S2"]), "truck"),
    (dict(n_weights=True), "n_weights"), (dict(n_weights=0), "n_weights"),
    (dict(n_weights="3"), "n_weights"), (dict(n_weights=2.5), "n_weights"),
    (dict(n_weights=None), "n_weights"), (dict(n_profiles=-2), "n_profiles"),
    (dict(n_profiles=np.nan), "n_profiles"), (dict(seed=-1), "seed"), (dict(seed=True), "seed"),
    (dict(seed=1.5), "seed"), (dict(seed="0"), "seed"), (dict(batch_size=0), "batch_size"),
    (dict(batch_size=True), "batch_size"), (dict(batch_size=10**9), "batch_size"),
    (dict(executor="pool"), "executor"), (dict(progress="yes"), "progress"),
    (dict(options={"speed": 3}), "options"), (dict(bridge="paper"), "bridge"),
    (dict(sped=20.0), "sped"), (dict(lift_off="no"), "lift_off"),
    (dict(lift_off=None), "lift_off"), (dict(speed=True), "speed"),
    (dict(resume=True), "resume"), (dict(resume="yes", out="x.csv"), "resume"),
    (dict(out="x.txt"), "out"), (dict(out=""), "out"), (dict(out=3), "out"),
    (dict(out="/no/such/folder/x.csv"), "out"), (dict(out="/proc/x.csv"), "out"),
    (dict(n_weights=10**7, n_profiles=20), "n_weights x n_profiles"),
    (dict(speed=1e-4), "speed"), (dict(dt=1.0, speed=1e-3), "dt"),
    (dict(dx=1e-6), "batch_size"), (dict(dx=0.2), "dx"), (dict(dt=0.05), "dt"),
]


@pytest.mark.parametrize("kwargs, name", CALL_JUNK, ids=[str(k) for k, _ in CALL_JUNK])
def test_dlf_spectrum_refuses_before_running(kwargs, name, monkeypatch):
    monkeypatch.setattr(mc.spectrum, "_run_batch", _no_engine)
    args = dict(truck="S2", n_weights=1, n_profiles=1, progress=False)
    args.update(kwargs)
    t0 = time.perf_counter()
    with pytest.raises((TypeError, ValueError)) as e:
        dlf_spectrum(args.pop("truck"), **args)
    _names(e, name)
    assert time.perf_counter() - t0 < 5.0            # refused at once (no 5 GB of draws)


def test_out_folder_is_refused(tmp_path, monkeypatch):
    monkeypatch.setattr(mc.spectrum, "_run_batch", _no_engine)
    (tmp_path / "d.csv").mkdir()
    with pytest.raises(ValueError, match="out: .* is a folder"):
        dlf_spectrum("S2", 1, 1, out=tmp_path / "d.csv", progress=False)


def _no_engine(task):
    raise AssertionError("the engine ran although the arguments are bad")


@given(speed=st.floats(3.0, 40.0), scale=st.floats(0.0, 3.0),
       per=st.sampled_from(["weight", "profile"]), conv=st.sampled_from(["paper", "one-sided"]),
       freq=st.sampled_from(["cycles", "radians"]), dx=st.floats(0.02, 0.16),
       lift=st.booleans(), seed=st.integers(0, 2**63))
@SLOW
def test_extreme_but_valid_options_give_finite_results(bridge, speed, scale, per, conv, freq,
                                                       dx, lift, seed):
    r = dlf_spectrum("S2", 1, 2, bridge=bridge, seed=seed, speed=speed, roughness_scale=scale,
                     roughness_per=per, convention=conv, psd_frequency=freq, dx=dx,
                     lift_off=lift, **SHORT)
    f = r.to_frame()
    assert len(f) == 2 and np.isfinite(f[["dlf", "max_dynamic_m", "max_static_m"]]).all().all()
    assert (f["dlf"] > 0.2).all() and (f["dlf"] < 20).all()


# ------------------------------------------------------------------------------------- files
@pytest.mark.parametrize("suffix", [".PARQUET", ".Parquet", ".CSV", ".csv", ".parquet"])
def test_suffix_any_case(tiny, tmp_path, suffix):
    path = tiny.save(tmp_path / f"t{suffix}")
    head = path.read_bytes()[:4]
    assert (head == b"PAR1") == (suffix.lower() == ".parquet")
    back = SpectrumResult.load(path)
    pd.testing.assert_frame_equal(back.frame, tiny.frame, check_dtype=False)
    assert back.params["rows"] == 4


@pytest.mark.parametrize("name", ["t.txt", "t", "t.parquet.gz", "t.xlsx", "t.json"])
def test_unknown_suffix_refused(tiny, tmp_path, name):
    with pytest.raises(ValueError, match=r"allowed: \.parquet, \.csv"):
        tiny.save(tmp_path / name)
    with pytest.raises(ValueError, match=r"allowed: \.parquet, \.csv"):
        SpectrumResult.load(tmp_path / name)
    assert not any(tmp_path.iterdir())


def _bad_files(tiny, d):
    """(path, what the message must say) for files dlfkit must not load."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    out = []
    good_csv = tiny.save(d / "good.csv").read_text()
    good_pq = tiny.save(d / "good.parquet").read_bytes()
    pq.write_table(pa.Table.from_pandas(tiny.frame), d / "foreign.parquet")
    out.append((d / "foreign.parquet", "not written by dlfkit"))
    (d / "foreign.csv").write_text(tiny.frame.to_csv(index=False))
    out.append((d / "foreign.csv", "not a dlfkit spectrum file"))
    (d / "empty.csv").write_text("")
    out.append((d / "empty.csv", "not a dlfkit spectrum file"))
    (d / "empty.parquet").write_bytes(b"")
    out.append((d / "empty.parquet", "not a readable Parquet"))
    (d / "junk.parquet").write_bytes(b"\x00\xff" * 100)
    out.append((d / "junk.parquet", "not a readable Parquet"))
    (d / "junk.csv").write_bytes(b"\xff\xfe\x00" * 100)
    out.append((d / "junk.csv", "not"))
    (d / "cut.parquet").write_bytes(good_pq[:len(good_pq) // 2])
    out.append((d / "cut.parquet", "not a readable Parquet"))
    (d / "midrow.csv").write_text(good_csv[:-7])
    out.append((d / "midrow.csv", "truncated"))
    lines = good_csv.splitlines(keepends=True)
    (d / "rowless.csv").write_text("".join(lines[:-1]))
    out.append((d / "rowless.csv", "rows"))
    (d / "nocol.csv").write_text(lines[0] + tiny.frame.drop(columns="dlf").to_csv(index=False))
    out.append((d / "nocol.csv", "lacks the columns ['dlf']"))
    f = tiny.frame.copy()
    f.loc[1, "dlf"] = np.nan
    (d / "nan.csv").write_text(lines[0] + f.to_csv(index=False))
    out.append((d / "nan.csv", "missing values"))
    f = tiny.frame.astype({"dlf": str})
    f.loc[0, "dlf"] = "abc"
    (d / "text.csv").write_text(lines[0] + f.to_csv(index=False))
    out.append((d / "text.csv", "must be numbers"))
    (d / "badjson.csv").write_text("# dlfkit: {not json\n" + "".join(lines[1:]))
    out.append((d / "badjson.csv", "parameters are damaged"))
    (d / "folder.csv").mkdir()
    out.append((d / "folder.csv", "is a folder"))
    return out


def test_load_refuses_bad_files_naming_them(tiny, tmp_path):
    cases = _bad_files(tiny, tmp_path)
    for path, what in cases:
        with pytest.raises(ValueError) as e:
            SpectrumResult.load(path)
        assert str(path) in str(e.value) and what in str(e.value), (path, e.value)
    with pytest.raises(FileNotFoundError, match="missing.csv"):
        SpectrumResult.load(tmp_path / "missing.csv")


@given(cut=st.floats(0.0, 0.999), kind=st.sampled_from([".csv", ".parquet"]))
@FAST
def test_any_truncation_is_detected(tiny, tmp_path, cut, kind):
    data = tiny.save(tmp_path / f"full{kind}").read_bytes()
    bad = tmp_path / f"cut{kind}"
    bad.write_bytes(data[:int(cut * len(data))])
    with pytest.raises(ValueError) as e:
        SpectrumResult.load(bad)
    assert str(bad) in str(e.value)


def test_save_into_missing_folder_names_path(tiny, tmp_path):
    with pytest.raises(ValueError, match="path: folder .* does not exist"):
        tiny.save(tmp_path / "no" / "x.csv")


# -------------------------------------------------------------------------- interrupt/resume
def _interrupt_on(monkeypatch, call):
    real, calls = mc.spectrum._run_batch, []

    def flaky(task):
        calls.append(task["rows"])
        if len(calls) == call:
            raise KeyboardInterrupt
        return real(task)
    monkeypatch.setattr(mc.spectrum, "_run_batch", flaky)
    return calls


@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_interrupt_keeps_batches_and_resume_is_bit_identical(tiny, bridge, tmp_path, suffix,
                                                             monkeypatch):
    out = tmp_path / f"run{suffix}"
    _interrupt_on(monkeypatch, 2)
    with pytest.raises(KeyboardInterrupt, match=r"1 of 4 crossings are kept .*resume=True"):
        dlf_spectrum("S2", 2, 2, bridge=bridge, seed=7, batch_size=1, out=out, **SHORT)
    partial = tmp_path / f"run{suffix}.partial"
    assert sorted(p.name for p in partial.iterdir()) == ["rows-000000000000-000000000001.parquet",
                                                         "run.json"]
    assert not out.exists()
    with pytest.raises(ValueError, match="unfinished run; resume it with resume=True"):
        dlf_spectrum("S2", 2, 2, bridge=bridge, seed=7, batch_size=1, out=out, **SHORT)
    with pytest.raises(ValueError, match=r"different run \(differs in \['seed'\]\)"):
        dlf_spectrum("S2", 2, 2, bridge=bridge, seed=8, out=out, resume=True, **SHORT)
    calls = _interrupt_on(monkeypatch, 0)
    done = dlf_spectrum("S2", 2, 2, bridge=bridge, seed=7, batch_size=3, out=out, resume=True,
                        **SHORT)
    assert calls == [(1, 4)]                          # only the missing rows ran
    pd.testing.assert_frame_equal(done.frame, tiny.frame, check_exact=True)
    assert done.params == tiny.params
    assert not partial.exists() and out.exists()
    pd.testing.assert_frame_equal(SpectrumResult.load(out).frame, tiny.frame, check_dtype=False)
    again = dlf_spectrum("S2", 2, 2, bridge=bridge, seed=7, out=out, resume=True, **SHORT)
    pd.testing.assert_frame_equal(again.frame, done.frame, check_dtype=False)


def test_interrupt_without_out_says_how_to_keep(bridge, monkeypatch):
    _interrupt_on(monkeypatch, 1)
    with pytest.raises(KeyboardInterrupt, match="give out=PATH"):
        dlf_spectrum("S2", 1, 2, bridge=bridge, batch_size=1, **SHORT)


def test_thread_pool_gives_the_same_frame(tiny, bridge):
    with ThreadPoolExecutor(2) as pool:
        r = dlf_spectrum("S2", 2, 2, bridge=bridge, seed=7, batch_size=1, executor=pool, **SHORT)
    pd.testing.assert_frame_equal(r.frame, tiny.frame, check_exact=True)


def test_fork_pool_refused_with_the_fix(tiny):
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("fork")) as pool:
        with pytest.raises(ValueError, match=r"executor: .*get_context\('spawn'\)"):
            dlf_spectrum("S2", 1, 1, executor=pool, progress=False)


# ------------------------------------------------------------------------- streaming memory
def _peak_of_draws(n_batches, batch=2000):
    opt = SpectrumOptions(roughness_per="profile")
    d = mc._Draws("T5", n_batches * batch // 10, 10, 3, opt)
    tracemalloc.start()
    for r0 in range(0, n_batches * batch, batch):
        d.rows(r0, r0 + batch)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak


def test_draw_memory_does_not_grow_with_the_batch_count():
    few, many = _peak_of_draws(2), _peak_of_draws(20)
    assert many < 1.3 * few + 200_000, (few, many)


def test_streamed_draws_equal_whole_run_sampling():
    """The old whole-run sampling, written out here: the stream must reproduce it exactly."""
    opt = SpectrumOptions(roughness_per="profile")
    seed, nw, npf = 5, 40, 7
    ss = lambda *key: np.random.SeedSequence(seed, spawn_key=key)
    w = mc.sample_gross_weights("T4", nw, np.random.default_rng(ss(0, mc._TRUCK_KEY["T4"])))
    a, n = mc.sample_roughness(nw * npf, np.random.default_rng(ss(1)))
    d = mc._Draws("T4", nw, npf, seed, opt)
    cuts = [0, 1, 2, 9, 10, 50, 51, 200, 280]
    got = pd.concat([d.rows(r0, r1) for r0, r1 in zip(cuts, cuts[1:])], ignore_index=True)
    np.testing.assert_array_equal(got["gross_weight_n"], np.repeat(w, npf))
    np.testing.assert_array_equal(got["n"], n)
    np.testing.assert_array_equal(
        got["a_m3"], dlfkit.road.coefficient_per_cycle(a, n, opt.psd_frequency))


# --------------------------------------------------------------------------- command line
CLI_BAD = [
    (["crossing", "--speed-mph", "0"], "--speed-mph must be > 0 mph, got 0"),
    (["crossing", "--speed-mph", "-3"], "--speed-mph must be > 0 mph"),
    (["crossing", "--speed-mph", "nan"], "--speed-mph must be finite"),
    (["crossing", "--speed-mph", "inf"], "--speed-mph must be finite"),
    (["crossing", "--speed-mph", "0.01"], "--speed-mph must be >= 1 mph"),
    (["crossing", "--speed-mph", "1e9"], "--speed-mph must be <= 220 mph"),
    (["crossing", "--speed-mph", "fast"], "--speed-mph: invalid float"),
    (["crossing", "--batch", "0"], "--batch must be >= 1, got 0"),
    (["crossing", "--batch", "-1"], "--batch must be >= 1"),
    (["crossing", "--batch", "1e9"], "--batch: must be a whole number"),
    (["crossing", "--batch", "100000000"], "--batch must be <= 10000"),
    (["crossing", "--roughness", "-1"], "--roughness must be >= 0 cm^2/(c/m), got -1"),
    (["crossing", "--roughness", "nan"], "--roughness must be finite"),
    (["crossing", "--roughness", "50"], "--roughness must be <= 1"),
    (["crossing", "--index", "0"], "--index must be > 0"),
    (["crossing", "--index", "-inf"], "--index"),
    (["crossing", "--index=-inf"], "--index must be finite"),
    (["crossing", "--gross-weight-kips", "0"], "--gross-weight-kips must be > 0 kips"),
    (["crossing", "--gross-weight-kips", "1e6"], "--gross-weight-kips must be <= 500 kips"),
    (["crossing", "--modes", "0"], "--modes must be >= 1"),
    (["crossing", "--modes", "2.5"], "--modes: must be a whole number"),
    (["crossing", "--seed", "-1"], "--seed must be >= 0"),
    (["crossing", "--approach", "-5"], "--approach must be >= 0 m"),
    (["crossing", "--approach", "1e7"], "--approach must be <= 500 m"),
    (["crossing", "--fade-in", "-1"], "--fade-in must be >= 0 m"),
    (["crossing", "--truck", "T9"], "invalid choice"),
    (["spectrum"], "--truck"),
    (["spectrum", "--truck", "S2", "--weights", "0"], "--weights: must be >= 1"),
    (["spectrum", "--truck", "S2", "--profiles", "x"], "--profiles: must be a whole number"),
    (["spectrum", "--truck", "S2", "--batch-size", "0"], "--batch-size: must be >= 1"),
    (["spectrum", "--truck", "S2", "--workers", "0"], "--workers: must be >= 1"),
    (["spectrum", "--truck", "S2", "--seed", "-4"], "--seed must be >= 0"),
    (["spectrum", "--truck", "S2", "--speed-mph", "0"], "--speed-mph must be > 0 mph, got 0"),
    (["spectrum", "--truck", "S2", "--weights", "10000000", "--profiles", "20"],
     "n_weights x n_profiles"),
    (["spectrum", "--truck", "S2", "--out", "/no/such/dir/x.csv"], "--out: folder"),
    (["spectrum", "--truck", "S2", "--out", "/proc/x.parquet"], "--out: cannot write"),
    (["spectrum", "--truck", "S2", "--out", "x.txt"], "--out: 'x.txt' has suffix '.txt'"),
    (["spectrum", "--truck", "S2", "--out", "/tmp"], "--out"),
    (["spectrum", "--truck", "S2", "--resume"], "--resume needs --out"),
    (["spectrum", "--truck", "S2", "--workers", "2", "--dask", "tcp://x:1"], "--dask"),
    (["bench", "--seed", "-1"], "--seed must be >= 0"),
    (["bench", "--reference", "-1"], "--reference must be >= 0"),
    (["bench", "--weights", "0"], "--weights: must be >= 1"),
    (["nothing"], "invalid choice"),
    ([], "required"),
]


@pytest.mark.parametrize("argv, message", CLI_BAD, ids=[" ".join(a) for a, _ in CLI_BAD])
def test_cli_bad_options_exit_2_naming_the_option(argv, message, capsys, monkeypatch):
    monkeypatch.setattr(mc.spectrum, "_run_batch", _no_engine)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    last = err.strip().splitlines()[-1]
    assert last.startswith("dlfkit") and "error:" in last


def test_cli_out_folder_refused(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(mc.spectrum, "_run_batch", _no_engine)
    (tmp_path / "d.csv").mkdir()
    assert main(["spectrum", "--truck", "S2", "--out", str(tmp_path / "d.csv")]) == 2
    assert "--out: " in capsys.readouterr().err


@given(opt=st.sampled_from(["--speed-mph", "--roughness", "--index", "--gross-weight-kips",
                            "--approach", "--fade-in"]),
       value=st.one_of(st.floats(max_value=0.0, exclude_max=True), st.just(float("nan")),
                       st.floats(min_value=1e7), st.sampled_from(["", "1,5", "x", "--"])))
@FAST
def test_cli_any_bad_number_exits_2(opt, value, capsys):
    code = main(["crossing", opt, str(value)] if value != "--" else ["crossing", opt])
    err = capsys.readouterr().err
    assert code == 2 and opt in err and "Traceback" not in err


def test_cli_interrupt_says_how_to_resume(bridge, tmp_path, capsys, monkeypatch):
    out = tmp_path / "s.parquet"
    _interrupt_on(monkeypatch, 2)
    argv = ["spectrum", "--truck", "S2", "--weights", "1", "--profiles", "2", "--seed", "3",
            "--batch-size", "1", "--quiet", "--out", str(out), "--approach", "5"]
    assert main(argv) == 130
    err = capsys.readouterr().err
    assert "--resume" in err and "1 of 2" in err
    _interrupt_on(monkeypatch, 0)
    assert main(argv + ["--resume"]) == 0
    ref = dlf_spectrum("S2", 1, 2, seed=3, approach_length=5.0, progress=False)
    np.testing.assert_array_equal(SpectrumResult.load(out).dlf, ref.dlf)
