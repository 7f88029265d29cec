"""Audit of bad, extreme and careless inputs (issue #19): count the silently wrong and the hangs.

Every case is run in this process under a timer (a hang is interrupted and counted) and an
address-space limit (an allocation that would grow to tens of GB fails with MemoryError and is
counted as a memory kill). Each case says what it expects:

* ``refuse`` - a bad input: a named error (its message holds the case's keyword) or a warning
  that names it is right; an error that does not name it is a *raw error*; no error and no
  warning is *silently wrong*.
* ``accept`` - a valid input (a control): it must run and its result pass the case's check;
  a failed check is *silently wrong*, an error a *false refusal*.
* ``bounded`` - an extreme input: it may run or be refused, but must neither hang nor be
  killed for memory.

Where a case needs many values, hypothesis draws them (``derandomize=True``: the same values on
every run and against every version, so before/after counts are over the same cases). The
engine is replaced by a fast stand-in where only the bookkeeping is audited (resumes, the CLI),
and the calibration's spectrum likewise; the size cases run the real engine.

Run from the repository root, against the code on ``PYTHONPATH``::

    PYTHONPATH=. python docs/scripts/audit_inputs.py --label branch
    git worktree add /tmp/audit-old 81f787f
    PYTHONPATH=/tmp/audit-old python docs/scripts/audit_inputs.py --label 81f787f

It writes ``docs/scripts/out/audit_inputs_<label>.txt`` (counts, then every case not passed).
The script uses only names that exist both before and after issue #19, looked up where each
version keeps them (the engine patch goes to the module that defines ``_execute``).
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import dataclasses
import functools
import io
import json
import os
import resource
import signal
import subprocess
import sys
import tempfile
import time
import traceback
import warnings
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from hypothesis import HealthCheck, given, settings, strategies as st  # noqa: E402

import dlfkit  # noqa: E402
from dlfkit import montecarlo as mc  # noqa: E402
from dlfkit.bridges import ContinuousBeam, ModalBridge, SimplySupported  # noqa: E402
from dlfkit.responses import Deflection, Moment  # noqa: E402
from dlfkit.traffic import TwoTruckTraffic, VehicleFamily  # noqa: E402
from dlfkit.vehicles.paper_trucks import TruckAssumptions, paper_truck  # noqa: E402

#: Address-space limit of the audit process [B]: well above what any sane case needs, far
#: below the tens of GB an unbounded table asks for.
ADDRESS_LIMIT = 6 * 1024**3
#: Per-case time limits [s].
T_FAST, T_SLOW = 4.0, 60.0
HYP = settings(max_examples=1, derandomize=True, database=None, deadline=None,
               suppress_health_check=list(HealthCheck))

RESULTS = []          # (group, case, expect, outcome, detail)


class _Timeout(BaseException):
    pass


def _alarm(signum, frame):
    raise _Timeout


def run_case(group, name, expect, keyword, fn, timeout=T_FAST):
    """Run one case and record its outcome."""
    signal.signal(signal.SIGALRM, _alarm)
    detail = ""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        signal.setitimer(signal.ITIMER_REAL, timeout)
        try:
            fn()
            exc = None
        except _Timeout:
            exc = "hang"
        except MemoryError:
            exc = "memory"
        except AssertionError as e:
            exc = ("check", e)
        except (Exception, KeyboardInterrupt) as e:    # noqa: BLE001 - classify any error
            exc = ("error", e)
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
    named_warning = [w for w in caught if keyword and keyword.lower() in str(w.message).lower()]
    if exc == "hang":
        outcome, detail = "hang", f"> {timeout:g} s"
    elif exc == "memory":
        outcome = "memory kill"
    elif expect == "refuse":
        if exc is not None and exc[0] == "check":     # accepted, and the result is wrong
            outcome, detail = "silently wrong", f"check failed: {exc[1]}"[:200]
        elif exc is None:
            outcome = "warned" if named_warning else "silently wrong"
            if named_warning:
                detail = str(named_warning[0].message)[:160]
        else:
            e = exc[1]
            msg = f"{type(e).__name__}: {e}"
            detail = msg[:200]
            outcome = "refused" if keyword.lower() in msg.lower() else "raw error"
    elif expect == "accept":
        if exc is None:
            outcome = "ok"
        elif exc[0] == "check":
            outcome, detail = "silently wrong", f"check failed: {exc[1]}"[:200]
        else:
            outcome, detail = "false refusal", f"{type(exc[1]).__name__}: {exc[1]}"[:200]
    else:  # bounded
        if exc is None:
            outcome = "ok"
        elif exc[0] == "check":
            outcome, detail = "silently wrong", f"check failed: {exc[1]}"[:200]
        else:
            outcome, detail = "refused", f"{type(exc[1]).__name__}: {exc[1]}"[:200]
    RESULTS.append((group, name, expect, outcome, detail))


def hypothesis_cases(group, label, strategy, make, n):
    """``n`` cases drawn by hypothesis: ``make(value)`` returns (expect, keyword, fn, timeout)."""
    values = []

    @settings(HYP, max_examples=3 * n)
    @given(strategy)
    def collect(v):
        values.append(v)
    collect()
    seen, out = set(), []
    for v in values:
        k = repr(v)
        if k not in seen:
            seen.add(k)
            out.append(v)
    for v in out[:n]:
        expect, keyword, fn, timeout = make(v)
        run_case(group, f"{label} {v!r}"[:120], expect, keyword, fn, timeout)


# ------------------------------------------------------------------------ the fast stand-ins
def _execute_module():
    return sys.modules[mc._execute.__module__]


def _fake_batch(task):
    part = task["part"]
    k = len(part)
    static = 1e-3 * part["gross_weight_n"].to_numpy() / 1e5
    dyn = static * (1.0 + 1e3 * part["a_m3"].to_numpy() + 0.01 * part["n"].to_numpy())
    return {"max_dynamic": dyn, "max_static": static, "events": {},
            "dlf_by_response": ({f"dlf_{r.name}": dyn / static for r in task["responses"]}
                                if task.get("responses") else {}),
            "lift_off": np.zeros(k, bool), "timing": {}}


@contextlib.contextmanager
def fake_engine(interrupt_after=None):
    mod = _execute_module()
    real = mod._run_batch
    calls = []

    def run(task):
        calls.append(task["rows"])
        if interrupt_after is not None and len(calls) > interrupt_after:
            raise KeyboardInterrupt
        return _fake_batch(task)
    mod._run_batch = run
    try:
        yield calls
    finally:
        mod._run_batch = real


def _evaluator_module():
    import dlfkit.calibration as cal
    return sys.modules[cal._Evaluator.__module__]


CAL_CALLS = []


def _fake_spectrum(truck, n_weights, n_profiles, *, bridge, seed, options, progress):
    CAL_CALLS.append(truck)
    rng = np.random.default_rng(seed)
    k = n_weights * n_profiles
    dlf = (1.0 + 0.004 * options.speed + options.assumptions.friction_ratio
           + 0.01 * rng.standard_normal(k))
    frame = pd.DataFrame({"weight_index": np.repeat(np.arange(n_weights), n_profiles),
                          "dlf": dlf, "lift_off": np.zeros(k, bool),
                          "a_m3": np.full(k, 2e-7), "n": np.full(k, 2.0)})
    return type("R", (), {"frame": frame})()


@contextlib.contextmanager
def fake_calibration_spectrum():
    mod = _evaluator_module()
    real, real_iri = mod.dlf_spectrum, mod._deck_iri
    mod.dlf_spectrum, mod._deck_iri = _fake_spectrum, (lambda frame, opt: 2.0)
    CAL_CALLS.clear()
    try:
        yield CAL_CALLS
    finally:
        mod.dlf_spectrum, mod._deck_iri = real, real_iri


# ----------------------------------------------------------------------------------- resume
TMP = Path(tempfile.mkdtemp(prefix="dlfkit-audit-"))
_n = [0]


def _fresh(suffix=".parquet") -> Path:
    _n[0] += 1
    d = TMP / f"c{_n[0]}"
    d.mkdir()
    return d / f"run{suffix}"


RUN = dict(n_weights=2, n_profiles=2, seed=3, approach_length=5.0, fade_in_length=2.0,
           progress=False, batch_size=1)
BEAM = dict(spans=(20.0, 20.0), flexural_rigidity=2e10, mass_per_length=8e3, n_modes=2)


def spectrum(out, truck="S2", **kw):
    return dlfkit.dlf_spectrum(truck, out=out, **{**RUN, **kw})


def interrupted(out, **kw):
    with fake_engine(interrupt_after=1):
        try:
            spectrum(out, **kw)
        except KeyboardInterrupt:
            return
    raise RuntimeError("the run was not interrupted")


def _heavy(gross_weight, factor=1.0):
    return paper_truck("S2", gross_weight * factor)


def _family(factory, name="mine"):
    return VehicleFamily(name, factory, 150e3, 20e3, 100e3, 200e3)


def _modal(scale=1.0, masses=None, lines=False):
    ss = SimplySupported(span=20.0, flexural_rigidity=2e10, mass_per_length=8e3, n_modes=3)
    x = np.linspace(0.0, 20.0, 101)
    shapes = ss.mode_shapes(x) * scale / np.sqrt(8e3 * 10.0)
    mm = np.full(3, scale**2) if masses is None else masses
    kw = {}
    if lines:
        kw["influence_lines"] = {Deflection(10.0): ss.influence(Deflection(10.0), x) * lines}
    return ModalBridge(x=x, shapes=shapes, frequencies=ss.natural_frequencies, modal_masses=mm,
                       **kw)


def resume_pairs():
    """(label, config A, config B, keyword of the refusal): B must not resume A."""
    b = ContinuousBeam(**BEAM)
    pairs = []
    for k in (2.0, 3.0, 0.5, 1.5, 10.0):
        pairs.append((f"ContinuousBeam EI and m x{k:g}", dict(bridge=b),
                      dict(bridge=ContinuousBeam(**{**BEAM, "flexural_rigidity": 2e10 * k,
                                                    "mass_per_length": 8e3 * k})), "bridge"))
    for k in (2.0, 4.0):
        pairs.append((f"ModalBridge modal masses x{k:g}", dict(bridge=_modal()),
                      dict(bridge=_modal(masses=np.full(3, k))), "bridge"))
        pairs.append((f"ModalBridge shapes x{k:g} (masses follow)", dict(bridge=_modal()),
                      dict(bridge=_modal(scale=k)), "bridge"))
    pairs.append(("ModalBridge influence line x2", dict(bridge=_modal(lines=1.0)),
                  dict(bridge=_modal(lines=2.0)), "bridge"))
    for d in (4e-5, 1e-4, 1e-3):
        pairs.append((f"Deflection {d * 1e3:g} mm apart", dict(bridge=b, responses=[Deflection(10.0)]),
                      dict(bridge=b, responses=[Deflection(10.0 + d)]), "responses"))
        pairs.append((f"Moment {d * 1e3:g} mm apart", dict(bridge=b, responses=[Moment(10.0)]),
                      dict(bridge=b, responses=[Moment(10.0 + d)]), "responses"))
    for f1, f2 in ((1.0, 1.1), (1.0, 0.9), (1.2, 1.3), (0.8, 1.0)):
        pairs.append((f"partial factory factor {f1:g} vs {f2:g}",
                      dict(truck=_family(functools.partial(_heavy, factor=f1))),
                      dict(truck=_family(functools.partial(_heavy, factor=f2))), "vehicle"))
    for field, value in (("speed", 20.0), ("dx", 0.04), ("dt", 0.0005), ("approach_length", 6.0),
                         ("fade_in_length", 3.0), ("roughness_scale", 2.0),
                         ("convention", "one-sided"), ("psd_frequency", "cycles"),
                         ("roughness_per", "profile"), ("lift_off", False),
                         ("gamma_range", (0.1, 3.0))):
        pairs.append((f"option {field}", dict(bridge=b), dict(bridge=b, **{field: value}),
                      "differ"))
    pairs.append(("assumption friction_ratio", dict(bridge=b),
                  dict(bridge=b, options=mc.SpectrumOptions(
                      approach_length=5.0, fade_in_length=2.0,
                      assumptions=TruckAssumptions(friction_ratio=0.2))), "differ"))
    for field, value in (("seed", 4), ("n_weights", 3), ("n_profiles", 3)):
        pairs.append((f"argument {field}", dict(bridge=b), dict(bridge=b, **{field: value}),
                      "differ"))
    return pairs


def audit_resume():
    g = "resume"
    for label, a, b, kw in resume_pairs():
        def partial_case(a=a, b=b):
            out = _fresh()
            interrupted(out, **a)
            with fake_engine():
                spectrum(out, resume=True, **b)
        run_case(g, f"unfinished run, resumed with another {label}", "refuse", "differ",
                 partial_case)

        def finished_case(a=a, b=b, suffix=".csv" if "option" in label else ".parquet"):
            out = _fresh(suffix)
            with fake_engine():
                spectrum(out, **a)
                spectrum(out, resume=True, **b)
        run_case(g, f"finished out, resumed with another {label}", "refuse", "differ",
                 finished_case)

    def lambda_case():
        out = _fresh()
        interrupted(out, truck=_family(lambda w: paper_truck("S2", w)))
        with fake_engine():
            spectrum(out, resume=True, truck=_family(lambda w: paper_truck("S2", 1.3 * w)))
    run_case(g, "lambda factory kept and resumed with another lambda", "refuse", "lambda",
             lambda_case)

    for label, a, _, _ in resume_pairs()[::3]:
        def same_case(a=a):
            out = _fresh()
            interrupted(out, **a)
            with fake_engine() as calls:
                r = spectrum(out, resume=True, **a)
            assert len(r.frame) == 4 and len(calls) == 3, (len(r.frame), calls)
            with fake_engine():
                ref = spectrum(None, **a)
            pd.testing.assert_frame_equal(r.frame, ref.frame, check_dtype=False)
        run_case(g, f"control: resume with the same {label.split(' x')[0]}", "accept", "",
                 same_case)

    # kept batches tampered with
    def batch_file(out):
        return sorted(out.with_name(out.name + ".partial").glob("rows-*.parquet"))[0]

    def rewrite(f, change):
        import pyarrow as pa
        import pyarrow.parquet as pq
        t = pq.read_table(f)
        df = t.to_pandas()
        change(df)
        t2 = pa.Table.from_pandas(df, preserve_index=False)
        pq.write_table(t2.replace_schema_metadata(t.schema.metadata), f)

    def tamper(how, suffix):
        out = _fresh(suffix)
        interrupted(out, bridge=ContinuousBeam(**BEAM))
        f = batch_file(out)
        if how == "renamed":
            f.rename(f.with_name("rows-000000000002-000000000003.parquet"))
        elif how == "foreign":
            other = _fresh(suffix)
            interrupted(other, bridge=ContinuousBeam(**BEAM), seed=9)
            batch_file(other).replace(f)
        elif how == "NaN":
            rewrite(f, lambda df: df.__setitem__("dlf", np.nan))
        elif how == "edited":
            rewrite(f, lambda df: df.__setitem__("dlf", df["dlf"] * 1.5))
        elif how == "truncated":
            f.write_bytes(f.read_bytes()[:200])
        elif how == "copied over another range":
            import shutil
            shutil.copy(f, f.with_name("rows-000000000001-000000000002.parquet"))
        elif how == "unknown file":
            (f.parent / "rows-1-x.parquet").write_bytes(b"junk")
        with fake_engine():
            r = spectrum(out, resume=True, bridge=ContinuousBeam(**BEAM))
        if how == "unknown file":
            return
        assert np.isfinite(r.dlf).all()

    for suffix in (".parquet", ".csv"):
        for how in ("renamed", "foreign", "NaN", "edited", "truncated",
                    "copied over another range"):
            run_case(g, f"kept batch {how} ({suffix})", "refuse", "rows-",
                     functools.partial(tamper, how, suffix))
        # a stray file is harmless if ignored: either answer passes
        run_case(g, f"stray file rows-1-x.parquet in the folder ({suffix})", "bounded", "",
                 functools.partial(tamper, "unknown file", suffix))

    def locked(suffix):
        out = _fresh(suffix)
        lock = out.with_name(out.name + ".lock")
        holder = subprocess.Popen(
            [sys.executable, "-c",
             "import fcntl, os, time\n"
             f"fd = os.open({str(lock)!r}, os.O_CREAT | os.O_RDWR)\n"
             "fcntl.flock(fd, fcntl.LOCK_EX)\nprint('held', flush=True)\ntime.sleep(20)\n"],
            stdout=subprocess.PIPE, text=True)
        try:
            holder.stdout.readline()
            with fake_engine():
                spectrum(out, bridge=ContinuousBeam(**BEAM))
        finally:
            holder.kill()
            holder.wait()
    for suffix in (".parquet", ".csv"):
        run_case(g, f"second process on an out another holds ({suffix})", "refuse",
                 "another process", functools.partial(locked, suffix))


# --------------------------------------------------------------------------------- samplers
def audit_samplers():
    from scipy import stats

    def make(v):
        mean, sd = v
        lo, hi = 1e5, 2e5
        if sd == 0:
            mass = 1.0 if lo <= mean <= hi else 0.0
        else:
            # above the mean the survival function keeps the digits (a mass of 1e-127 is not 0)
            mass = (stats.norm.sf(lo, mean, sd) - stats.norm.sf(hi, mean, sd) if lo > mean
                    else stats.norm.cdf(hi, mean, sd) - stats.norm.cdf(lo, mean, sd))

        def fn():
            fam = VehicleFamily("audit", functools.partial(paper_truck, "S2"), mean, sd, lo, hi)
            w = mc._Draws("audit", 400, 1, 0, mc.SpectrumOptions(), fam).rows(0, 400)
            w = w["gross_weight_n"].to_numpy()
            assert w.min() >= lo and w.max() <= hi, "weights outside the range"
            if sd == 0:
                assert (w == mean).all(), "sd 0 must give the mean"
            else:
                ref = stats.truncnorm((lo - mean) / sd, (hi - mean) / sd, loc=mean, scale=sd)
                assert abs(w.mean() - ref.mean()) < 6 * ref.std() / 20 + 1e-9 * hi, \
                    f"mean {w.mean():.6g} vs {ref.mean():.6g}"
        if mass > 0:
            return "accept", "", fn, T_FAST
        return "refuse", "mass", fn, T_FAST
    strat = st.tuples(st.floats(1e3, 2e6), st.one_of(st.just(0.0), st.floats(1e2, 2e5)))
    hypothesis_cases("samplers", "VehicleFamily (mean, sd) in [1e5, 2e5] N", strat, make, 70)


# ------------------------------------------------------------------------------------ sizes
def audit_sizes():
    g = "sizes"

    def advised_dt(bridge):
        try:
            dlfkit.dlf_spectrum("T5", 1, 1, bridge=bridge, progress=False, dt=1.0)
        except ValueError as e:
            return float(str(e).split("need dt <= ")[1].split(" s")[0])
        return 1e-3

    for n_modes in (60, 100, 150, 200):
        def beam(n_modes=n_modes):
            b = ContinuousBeam(spans=(30.0, 30.0), flexural_rigidity=2e10, mass_per_length=8e3,
                               n_modes=n_modes)
            dlfkit.dlf_spectrum("T5", 1, 1, bridge=b, progress=False, dt=advised_dt(b))
        run_case(g, f"ContinuousBeam {n_modes} modes at the dt its error advises", "bounded", "",
                 beam, T_SLOW)

    for n_modes in (100, 200):
        def direct(n_modes=n_modes):
            b = ContinuousBeam(spans=(30.0, 30.0), flexural_rigidity=2e10, mass_per_length=8e3,
                               n_modes=n_modes)
            dlfkit.simulate(paper_truck("T5", 3e5), b, 24.6, None, dt=advised_dt(b))
        run_case(g, f"simulate: ContinuousBeam {n_modes} modes at the advised dt", "bounded", "",
                 direct, T_SLOW)

    def dx_case(dx):
        def fn():
            dlfkit.RoadProfile.from_psd(1e-6, 2.0, start=0.0, end=2000.0, dx=dx,
                                        gamma_range=(0.05, 3.0), method="fft")
        return "bounded", "", fn, 20.0
    hypothesis_cases(g, "from_psd over 2 km, dx [m] =", st.floats(1e-7, 5e-6), dx_case, 20)

    def batch_case(n):
        def fn():
            dlfkit.RoadProfile.from_psd(1e-6, 2.0, start=0.0, end=1000.0, dx=0.01,
                                        n_profiles=n, method="fft", seed=1)
        return "bounded", "", fn, 20.0
    hypothesis_cases(g, "from_psd 1 km, dx 1 cm, n_profiles =", st.integers(20_000, 200_000),
                     batch_case, 6)

    bridge = dlfkit.Bridge.paper_example()

    def spacing_case(eps):
        def fn():
            x = np.r_[-80.0, -80.0 + eps, np.linspace(-79.0, 80.0, 160)]
            dlfkit.simulate(paper_truck("S2", 1.5e5), bridge, 20.0,
                            dlfkit.RoadProfile(x, np.zeros_like(x)))
        return "bounded", "", fn, 20.0
    hypothesis_cases(g, "profile with one spacing [m] =", st.floats(1e-11, 1e-7), spacing_case,
                     12)


# ------------------------------------------------------------------------------ calibration
CKW = dict(budget=8, seed=1, n_weights=4, n_profiles=2, final_top=0, jacobian=False,
           progress=False)


def _calibrate(target, params, **kw):
    from dlfkit.calibration import calibrate
    with fake_calibration_spectrum() as calls:
        try:
            res = calibrate(target, params, **{**CKW, **kw})
        except ValueError as e:
            if calls:       # refused, but only after running candidates: not before the search
                raise ValueError(f"(after {len(calls)} runs) {e}") from None
            raise
    return res, calls


def audit_calibration():
    from dlfkit.calibration import Parameter
    g = "calibration"
    friction = [Parameter("friction_ratio", 0.05, 0.15)]

    def bad_target(v):
        col, value = v
        target = pd.DataFrame({"truck": ["S2"], col: [value]})
        return "refuse", col, lambda: _calibrate(target, friction), T_FAST
    strat = st.one_of(
        st.tuples(st.just("lift_off_fraction"), st.one_of(st.floats(1.0001, 50.0),
                                                           st.floats(-50.0, -1e-4))),
        st.tuples(st.just("mean"), st.one_of(st.floats(-5.0, 0.999), st.floats(3.01, 1e6))),
        st.tuples(st.just("sd"), st.one_of(st.floats(-5.0, -1e-4), st.floats(2.01, 1e3))),
        st.tuples(st.sampled_from(["p05", "p50", "p95"]), st.one_of(st.floats(-10.0, 0.49),
                                                                    st.floats(5.01, 1e4))))
    hypothesis_cases(g, "impossible target", strat, bad_target, 60)

    def unordered(v):
        lo, gap = v
        target = pd.DataFrame({"truck": ["T5"], "p05": [lo + gap], "p95": [lo]})
        return "refuse", "order", lambda: _calibrate(target, friction), T_FAST
    hypothesis_cases(g, "percentiles out of order (p95, p95 - p05)",
                     st.tuples(st.floats(1.0, 2.0), st.floats(0.01, 0.5)), unordered, 15)

    def good_target(v):
        mean, sd, lift = v
        target = pd.DataFrame({"truck": ["S2"], "mean": [mean], "sd": [sd],
                               "lift_off_fraction": [lift]})

        def fn():
            res, calls = _calibrate(target, friction)
            assert calls and np.isfinite(res.residuals["fitted"]).all()
        return "accept", "", fn, T_FAST
    hypothesis_cases(g, "control: plausible target", st.tuples(
        st.floats(1.0, 2.5), st.floats(0.0, 1.0), st.floats(0.0, 1.0)), good_target, 15)

    for field, bogus in (("psd_frequency", "cycle"), ("roughness_per", "crossing"),
                         ("tandems", "bogie"), ("tires_other_axle", 3.5),
                         ("tires_other_axle", 0), ("suspension", "air")):
        def fn(field=field, bogus=bogus):
            nominal = Parameter(field, choices=(getattr(TruckAssumptions(), field, None)
                                                or getattr(mc.SpectrumOptions(), field),))
            _calibrate(pd.DataFrame({"truck": ["S2"], "mean": [1.2]}),
                       [Parameter(field, choices=(*nominal.choices, bogus))])
        run_case(g, f"choice {bogus!r} of {field} that does not exist", "refuse", field, fn)
    for field, lo, hi in (("tires_other_axle", 2, 4), ("psd_frequency", 0.0, 1.0),
                          ("n_modes", 3, 8), ("roughness_per", 0.0, 1.0)):
        def fn(field=field, lo=lo, hi=hi):
            _calibrate(pd.DataFrame({"truck": ["S2"], "mean": [1.2]}), [Parameter(field, lo, hi)])
        run_case(g, f"continuous range on {field}", "refuse", field, fn)
    for field, lo, hi in (("speed", 10.0, 300.0), ("dx", 0.01, 2.0),
                          ("tire_damping_ratio", 0.0, 1.5)):
        def fn(field=field, lo=lo, hi=hi):
            _calibrate(pd.DataFrame({"truck": ["S2"], "mean": [1.2]}), [Parameter(field, lo, hi)])
        run_case(g, f"range end {hi:g} of {field} that the options refuse", "refuse", field, fn)
    for w in ({"S2_mean": 0.0}, {"S2_mean": 0.0, "S2_sd": 0.0}):
        def fn(w=w):       # every statistic of the target weighted zero
            target = pd.DataFrame({"truck": ["S2"], "mean": [1.2], "sd": [0.1]})
            _calibrate(target[["truck", *[k.split("_", 1)[1] for k in w]]], friction,
                       weights=w)
        run_case(g, f"all weights zero {w}", "refuse", "weight", fn)

    def picky(threshold):
        def fn():
            mod = _evaluator_module()
            real = mod.dlf_spectrum

            def spectrum(truck, n_weights, n_profiles, *, options, **kw):
                if options.assumptions.friction_ratio > threshold:
                    raise ValueError("this truck does not exist")
                return _fake_spectrum(truck, n_weights, n_profiles, options=options, **kw)
            with fake_calibration_spectrum():
                mod.dlf_spectrum = spectrum
                try:
                    from dlfkit.calibration import calibrate
                    calibrate(pd.DataFrame({"truck": ["S2"], "mean": [1.2]}),
                              [Parameter("friction_ratio", 0.09, 0.5, nominal=0.09)],
                              **{**CKW, "budget": 20})
                finally:
                    mod.dlf_spectrum = real
        return fn
    for th in (0.1, 0.12, 0.15):
        run_case(g, f"most candidates fail (friction > {th:g})", "refuse", "failed", picky(th))

    # resumes of a calibration folder
    target = pd.DataFrame({"truck": ["S2"], "mean": [1.2]})

    def cal_resume(how):
        out = TMP / f"cal{_n[0]}"
        _n[0] += 1
        kw = {}
        if how == "bridge":
            kw = dict(bridge=ContinuousBeam(**{**BEAM, "n_modes": 5}))
        _calibrate(target, friction, out=out, **kw)
        f = out / "evaluations.jsonl"
        lines = f.read_text().splitlines(keepends=True)
        if how == "run.json missing":
            (out / "run.json").unlink()
        elif how == "NaN evaluation":
            f.write_text(lines[0] + lines[1].replace('"S2_mean": ', '"S2_mean": NaN, "x": ', 1))
        elif how == "foreign evaluation":
            other = TMP / f"cal{_n[0]}"
            _n[0] += 1
            _calibrate(target, friction, out=other, seed=5)
            f.write_text(lines[0] + (other / "evaluations.jsonl").read_text().splitlines()[1]
                         + "\n")
        elif how == "bridge":
            kw = dict(bridge=ContinuousBeam(**{**BEAM, "n_modes": 5, "flexural_rigidity": 4e10,
                                               "mass_per_length": 16e3}))
        res, _ = _calibrate(target, friction, out=out, resume=True, **kw)
        assert np.isfinite(res.evaluations["S2_mean"].astype(float)).all()
    for how, kw in (("run.json missing", "run.json"), ("NaN evaluation", "non-finite"),
                    ("foreign evaluation", "another run"), ("bridge", "other arguments")):
        run_case(g, f"calibration resumed with {how}", "refuse", kw,
                 functools.partial(cal_resume, how))


# ----------------------------------------------------------------------------------- inputs
def audit_inputs():
    from dlfkit.scenario import CrossingSettings
    g = "inputs"

    def settings_case(v):
        field, value = v
        return "refuse", field, lambda: CrossingSettings(**{field: value}), T_FAST
    fractions = st.floats(1.01, 40.0).filter(lambda x: not float(x).is_integer())
    strat = st.one_of(st.tuples(st.just("n_modes"), fractions),
                      st.tuples(st.just("seed"), fractions),
                      st.tuples(st.sampled_from(["speed", "gross_weight", "span", "gap",
                                                 "damping_ratio", "n_modes", "seed"]),
                                st.booleans()))
    hypothesis_cases(g, "CrossingSettings", strat, settings_case, 40)

    def t4_case(v):
        return "refuse", "t4_axles", lambda: TruckAssumptions(t4_axles=v), T_FAST
    hypothesis_cases(g, "t4_axles =", st.tuples(st.floats(1.0, 2.0), st.floats(1.0, 2.0))
                     .filter(lambda t: not (t[0].is_integer() and t[1].is_integer()))
                     .map(lambda t: (t[0], t[1], 4.0 - t[0] - t[1])), t4_case, 15)
    for t4 in ((1, 2, 1), (2, 1, 1), (1.0, 1.0, 2.0)):
        run_case(g, f"control: t4_axles={t4}", "accept", "",
                 lambda t4=t4: paper_truck("T4", 2e5, TruckAssumptions(t4_axles=t4)))

    def spread_case(v):
        truck, arrangement, spread = v
        wheelbase = {"S3": 5.547, "T4": 3.658, "T5": 4.267}[truck]

        def fn():
            paper_truck(truck, 2.5e5, TruckAssumptions(tandems=arrangement, tandem_spread=spread,
                                                       t4_axles=(1, 2, 1)))
        if spread >= wheelbase:
            return "refuse", "tandem_spread", fn, T_FAST
        return "accept", "", fn, T_FAST
    hypothesis_cases(g, "tandem_spread", st.tuples(
        st.sampled_from(["S3", "T4", "T5"]), st.sampled_from(["walking_beam", "independent"]),
        st.floats(4.5, 30.0)), spread_case, 20)
    for s in (1.0, 1.3, 2.0):
        run_case(g, f"control: T5 walking beams {s} m", "accept", "",
                 lambda s=s: paper_truck("T5", 2.5e5, TruckAssumptions(tandems="walking_beam",
                                                                       tandem_spread=s)))

    ss = SimplySupported(span=20.0, flexural_rigidity=2e10, mass_per_length=8e3, n_modes=3)
    x = np.linspace(0.0, 20.0, 201)
    for amp in (1.0, 0.5, 5.0):
        run_case(g, f"ModalBridge, shapes of amplitude {amp:g}, no modal_masses", "refuse",
                 "modal", lambda amp=amp: ModalBridge(x=x, shapes=amp * ss.mode_shapes(x),
                                                      frequencies=ss.natural_frequencies))
        run_case(g, f"ModalBridge, shapes of amplitude {amp:g}, mass_per_length, no "
                    f"modal_masses", "refuse", "modal",
                 lambda amp=amp: ModalBridge(x=x, shapes=amp * ss.mode_shapes(x),
                                             frequencies=ss.natural_frequencies,
                                             mass_per_length=8e3))

    def normalised():
        b = ModalBridge(x=x, shapes=ss.mode_shapes(x) / np.sqrt(8e3 * 10.0),
                        frequencies=ss.natural_frequencies, mass_per_length=8e3)
        assert np.allclose(b.modal_masses, 1.0)
    run_case(g, "control: mass-normalised ModalBridge", "accept", "", normalised)

    from dlfkit.app.cli import main
    for argv in (["--speed", "20"], ["--weight", "3"], ["--prof", "2"], ["--app", "10"],
                 ["--fade", "1"], ["--batch", "2"], ["--psd", "cycles"], ["--work", "1"]):
        def cli(argv=argv):
            err = io.StringIO()
            with fake_engine(), contextlib.redirect_stderr(err), \
                    contextlib.redirect_stdout(io.StringIO()):
                code = main(["spectrum", "--truck", "S2", "--weights", "1", "--profiles", "1",
                             "--quiet", *argv])
            if code != 0:
                raise ValueError(err.getvalue().strip().splitlines()[-1])
        run_case(g, f"CLI spectrum {' '.join(argv)} (a prefix)", "refuse", "unrecognized", cli)

    for kw, name in ((dict(gap_range=5.0), "gap_range"), (dict(gap_range=(5.0,)), "gap_range"),
                     (dict(mix=["T5"]), "mix"), (dict(gap_range="5,60"), "gap_range")):
        run_case(g, f"TwoTruckTraffic({kw})", "refuse", name,
                 lambda kw=kw: TwoTruckTraffic(**kw))


# ----------------------------------------------------------------------- errors and warnings
def audit_errors():
    g = "errors"
    for text, kw in (("x,z\n0,0\n1,abc\n2,0\n", "line 3"), ("x,z\n0,0\n1,\n2,0\n", "line 3"),
                     ("x,z\n0,0\n1,0\n2,oops\n", "line 4"), ("x,z\n0,0\n2,0\n1,0\n", "line 4"),
                     ("x,z\n0,0\nfoo,1\n2,0\n", "line 3"), ("", "csv")):
        def profile(text=text):
            f = TMP / f"p{_n[0]}.csv"
            _n[0] += 1
            f.write_text(text)
            dlfkit.RoadProfile.from_csv(f)
        run_case(g, f"RoadProfile.from_csv of {text!r}", "refuse", kw, profile)

    def target_file():
        from dlfkit.calibration import read_target
        f = TMP / "t.csv"
        f.write_text("truck,mean\nS2,1.2\nT4,abc\n")
        read_target(f)
    run_case(g, "target CSV with a text cell", "refuse", "T4", target_file)

    for key in ("parameters", "best", "settings", "target"):
        def result(key=key):
            from dlfkit.calibration import CalibrationResult
            doc = {"format": "dlfkit-calibration-1", "best": {}, "reached": False,
                   "residuals": [], "sensitivity": [], "jacobian": [], "singular_values": [],
                   "front": [], "evaluations": [], "parameters": [], "settings": {},
                   "target": [{"truck": "S2", "mean": 1.2}]}
            del doc[key]
            f = TMP / f"r{_n[0]}.json"
            _n[0] += 1
            f.write_text(json.dumps(doc))
            CalibrationResult.load(f)
        run_case(g, f"calibration result without {key!r}", "refuse", key, result)

    def shut_down():
        from concurrent.futures import ThreadPoolExecutor
        ex = ThreadPoolExecutor(1)
        ex.shutdown()
        with fake_engine():
            dlfkit.dlf_spectrum("S2", 1, 1, executor=ex, progress=False)
    run_case(g, "a shut-down executor", "refuse", "shut down", shut_down)

    def lambda_pool():
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor
        fam = _family(lambda w: paper_truck("S2", w))
        with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
            dlfkit.dlf_spectrum(fam, 1, 1, executor=pool, progress=False)
    run_case(g, "a lambda factory on a spawn pool", "refuse", "factory", lambda_pool, T_SLOW)

    for mean in (1e-3, 1e-4):
        def gaps(mean=mean):
            g_ = TwoTruckTraffic(gap_mean=mean).draw(0, np.arange(10), np.zeros(10, int))
            assert np.isfinite(g_["gap_m"]).all(), "a gap is not finite"
        run_case(g, f"TwoTruckTraffic(gap_mean={mean:g}) draws", "accept", "", gaps)
    for speed in (5e4, 1e5):
        def fast(speed=speed):
            dlfkit.simulate(paper_truck("S2", 1.5e5), dlfkit.Bridge.paper_example(), speed, None,
                            approach_length=1.0)
        run_case(g, f"simulate at {speed:g} m/s (the grid steps over the deck)", "refuse",
                 "step", fast)
    for text in ("x_m,mode_1\nfrequency_hz,2.0\n0,0\n5,abc\n10,0\n",
                 "x_m,mode_1\nfrequency_hz,x\n0,0\n5,1\n10,0\n"):
        def modal_csv(text=text):
            f = TMP / f"m{_n[0]}.csv"
            _n[0] += 1
            f.write_text(text)
            ModalBridge.from_csv(f)
        run_case(g, f"ModalBridge.from_csv of {text!r}", "refuse", "line", modal_csv)
    for d in (4e-5, 1e-4):
        run_case(g, f"two deflections {d * 1e3:g} mm apart", "refuse", "share",
                 lambda d=d: dlfkit.Bridge.paper_example().check_responses(
                     [Deflection(10.0), Deflection(10.0 + d)]))

    for scale in (150.0, 400.0):
        def flying(scale=scale):
            dlfkit.dlf_spectrum("S2", 5, 2, progress=False, roughness_scale=scale)
        run_case(g, f"roughness_scale {scale:g}: wheels fly on nearly every crossing", "refuse",
                 "IRI", flying, T_SLOW)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--label", default="branch")
    p.add_argument("--only", default="", help="comma-separated groups")
    args = p.parse_args()
    resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_LIMIT, resource.RLIM_INFINITY))
    # compile the engine once, outside any case's timer
    dlfkit.dlf_spectrum("S2", 1, 1, progress=False)
    t0 = time.perf_counter()
    groups = {"resume": audit_resume, "samplers": audit_samplers, "sizes": audit_sizes,
              "calibration": audit_calibration, "inputs": audit_inputs, "errors": audit_errors}
    only = [g for g in args.only.split(",") if g] or list(groups)
    for name in only:
        t = time.perf_counter()
        try:
            groups[name]()
        except Exception:   # noqa: BLE001 - a broken group is reported, not fatal
            RESULTS.append((name, "the group itself", "-", "audit error",
                            traceback.format_exc(limit=3).replace("\n", " | ")[:300]))
        print(f"{name}: {sum(r[0] == name for r in RESULTS)} cases in "
              f"{time.perf_counter() - t:.0f} s", file=sys.stderr)
    wall = time.perf_counter() - t0
    counts = collections.Counter(r[3] for r in RESULTS)
    by_group = collections.defaultdict(collections.Counter)
    for r in RESULTS:
        by_group[r[0]][r[3]] += 1
    commit = subprocess.run(["git", "-C", str(Path(dlfkit.__file__).parents[1]), "rev-parse",
                             "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    lines = [f"# docs/scripts/audit_inputs.py --label {args.label}",
             f"# code: {Path(dlfkit.__file__).parents[1]} at commit {commit or '?'}, "
             f"dlfkit {dlfkit.__version__}; {len(RESULTS)} cases in {wall:.0f} s",
             "", f"cases: {len(RESULTS)}",
             f"silently wrong: {counts['silently wrong']}",
             f"hangs: {counts['hang']}", f"memory kills: {counts['memory kill']}",
             f"raw errors (refused without naming the input): {counts['raw error']}",
             f"false refusals (a valid input refused): {counts['false refusal']}",
             f"audit errors: {counts['audit error']}",
             "", "outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())), ""]
    for g, c in by_group.items():
        lines.append(f"{g:12s} " + ", ".join(f"{k} {v}" for k, v in sorted(c.items())))
    bad = [r for r in RESULTS if r[3] not in ("refused", "ok", "warned")]
    lines += ["", f"# every case not passed ({len(bad)})"]
    lines += [f"[{r[3]}] {r[0]}: {r[1]} -- {r[4]}" for r in bad]
    lines += ["", "# every case"]
    lines += [f"{r[3]:15s} {r[0]:12s} {r[1]}" for r in RESULTS]
    out = Path(__file__).parent / "out" / f"audit_inputs_{args.label}.txt"
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines[:14 + len(by_group)]))
    print(f"written {out}")


if __name__ == "__main__":
    main()
