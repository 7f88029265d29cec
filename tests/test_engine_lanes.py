"""The lock-step lane kernel (issue #11): bit-identical results whatever the lane count and
batch, the compiled-kernel cache of a read-only install, and the benchmark's report.

No timings are asserted here: speed is measured with ``dlfkit bench``.
"""

import os
import re
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import dlfkit
from dlfkit import simulation as S
from dlfkit.road import RoadProfile
from dlfkit.simulation import required_profile_range

ROOT = Path(__file__).resolve().parents[1]
FIELDS = ("response_max", "response_min", "min_contact_force", "lift_off_time")
HISTORIES = ("response_dynamic_all", "contact_force_all", "vehicle_displacement_all",
             "leaf_friction_force_all")


def _batch(truck="T5", n=11, a=2e-5, seed0=0):
    bridge = dlfkit.Bridge.paper_example()
    trucks = [dlfkit.paper_truck(truck, w) for w in np.linspace(150e3, 300e3, n)]
    lo, hi = required_profile_range(trucks[0].length, bridge.length, 24.6, 50.0)
    prof = RoadProfile.from_psd(np.full(n, a), np.full(n, 2.0), start=lo - 1, end=hi + 1,
                                dx=0.05, method="fft", n_profiles=n,
                                seed=list(range(seed0, seed0 + n)))
    return trucks, bridge, prof


def _same(a, b, i=None, history=True):
    for name in FIELDS + (HISTORIES if history else ()):
        x, y = getattr(a, name), getattr(b, name)
        if i is not None:           # b is a lone crossing: a batch axis of 1
            x, y = x[i], y[0]
        assert np.array_equal(x, y, equal_nan=True), name


@pytest.mark.parametrize("truck", ["S2", "T5"])
def test_lane_count_does_not_change_a_bit(truck, monkeypatch):
    # rough enough for lift-off (the branch-free select) and leaf springs slipping
    trucks, bridge, prof = _batch(truck)
    wide = S.simulate(trucks, bridge, 24.6, prof)
    assert np.isfinite(wide.lift_off_time).any()
    for lanes in (1, 3, 4):
        monkeypatch.setattr(S, "LANES", lanes)
        _same(S.simulate(trucks, bridge, 24.6, prof), wide)


def test_alone_or_anywhere_in_a_batch_is_the_same():
    trucks, bridge, prof = _batch("T4", n=37, a=5e-6)
    full = S.simulate(trucks, bridge, 24.6, prof, history=False)
    z = prof.as_batch()
    for i in (0, 17, 36):          # first lane, middle, the padded last group
        one = S.simulate(trucks[i], bridge, 24.6, RoadProfile(prof.x, z[i]), history=False)
        _same(full, one, i, history=False)
    part = S.simulate(trucks[5:30], bridge, 24.6, RoadProfile(prof.x, z[5:30]), history=False)
    for name in FIELDS:
        assert np.array_equal(getattr(part, name), getattr(full, name)[5:30], equal_nan=True)


def test_threads_do_not_change_a_bit(monkeypatch):
    trucks, bridge, prof = _batch("S3", n=40)
    two = S.simulate(trucks, bridge, 24.6, prof, history=False)
    monkeypatch.setattr(S, "_threads", lambda: 1)
    _same(S.simulate(trucks, bridge, 24.6, prof, history=False), two, history=False)


@pytest.mark.parametrize("n", [1, 9])
def test_skipping_the_quiet_approach_changes_no_number(n, monkeypatch):
    """Steps with no axle on the deck and the bridge at rest skip the modal sums; marking every
    half-step as 'on the deck' (nothing skipped) gives the same numbers, histories included."""
    trucks, bridge, prof = _batch("T5", n=n)
    real, seen = S._on_deck, []
    monkeypatch.setattr(S, "_TABLES", {})              # no remembered tables: computed afresh
    monkeypatch.setattr(S, "_on_deck", lambda phi: seen.append(real(phi)) or seen[-1])
    skip = S.simulate(trucks, bridge, 24.6, prof)
    # the 50 m approach is quiet (about half the steps), the crossing is not
    assert 0.3 < (seen[0] == 0).mean() < 0.7
    monkeypatch.setattr(S, "_TABLES", {})
    monkeypatch.setattr(S, "_on_deck", lambda phi: np.ones(phi.shape[:2], np.int64))
    _same(S.simulate(trucks, bridge, 24.6, prof), skip)


def test_the_loops_exp_is_within_two_ulp_of_libm():
    from dlfkit._kernel import _exp_nonpositive
    rng = np.random.default_rng(0)
    x = np.concatenate([-np.logspace(-300, np.log10(708), 20000), -rng.uniform(0, 50, 20000),
                        [0.0, -0.0, -708.0]])
    y = np.array([_exp_nonpositive(v) for v in x])
    assert np.all(np.abs(y - np.exp(x)) <= 2 * np.spacing(np.exp(x)))
    assert _exp_nonpositive(-1e4) == _exp_nonpositive(-708.0) > 2.2e-308  # clamped, normal


def test_the_loops_power_of_two_and_index_are_exact():
    """The bit tricks that replace float-to-integer conversions in the loops (which AVX2 cannot
    vectorise) give exactly ``2.0 ** k`` and ``uint64(f)`` over their whole ranges."""
    from numba import njit

    from dlfkit._kernel import _index_of, _pow2

    @njit
    def pow2_all(k):
        out = np.empty(k.size)
        for i in range(k.size):
            out[i] = _pow2(k[i])
        return out

    @njit
    def index_all(f):
        out = np.empty(f.size, np.uint64)
        for i in range(f.size):
            out[i] = _index_of(f[i])
        return out

    k = np.arange(-1022, 1024)
    assert np.array_equal(pow2_all(k.astype(float)), np.ldexp(1.0, k))
    j = np.concatenate([np.arange(0, 5000), 2 ** np.arange(12, 52), 2 ** np.arange(12, 53) - 1])
    assert np.array_equal(index_all(j.astype(float)), j.astype(np.uint64))


def test_the_loops_exp_is_its_polynomial_to_the_bit():
    """``_exp_nonpositive`` is its range reduction and polynomial times ``2 ** k``, bit for bit,
    as NumPy evaluates the same operations in the same order (the loops' results rest on it)."""
    from dlfkit import _kernel as K
    rng = np.random.default_rng(1)
    x = np.concatenate([-rng.uniform(0, 800, 20000), -np.logspace(-300, 2, 2000), [0.0, -708.0]])
    y = np.array([K._exp_nonpositive(v) for v in x])
    xc = np.maximum(x, K._EXP_MIN)
    kf = np.floor(xc * K._INV_LN2 + 0.5)
    r = (xc - kf * K._LN2_HI) - kf * K._LN2_LO
    r2 = r * r
    r4 = r2 * r2
    r8 = r4 * r4
    c = K._C
    lo = (c[0] + c[1] * r) + (c[2] + c[3] * r) * r2 + ((c[4] + c[5] * r) + (c[6] + c[7] * r) * r2) * r4
    hi = (c[8] + c[9] * r) + (c[10] + c[11] * r) * r2 + (c[12] + c[13] * r) * r4
    assert np.array_equal(y, (lo + hi * r8) * np.ldexp(1.0, kf.astype(np.int64)))


def test_mixed_geometries_group_apart():
    bridge = dlfkit.Bridge.paper_example()
    a, b = dlfkit.paper_truck("T5", 200e3), dlfkit.paper_truck("T5", 260e3)
    # the same truck type: one layout, here the same geometry, in an interleaved batch
    res = S.simulate([a, b, a, b, a], bridge, 24.6)
    alone = S.simulate(b, bridge, 24.6)
    _same(res, alone, 3)


def test_engine_is_compiled_after_a_crossing():
    S.simulate(dlfkit.paper_truck("S2", 150e3), dlfkit.Bridge.paper_example(), 24.6,
               history=False)
    assert S.engine_is_compiled()


def test_read_only_install_caches_elsewhere(tmp_path):
    """A read-only package directory and an unwritable home: import works, the kernel is
    cached in a per-user temporary directory (subprocess; compiles once, ~10 s).

    Unwritable for root too: every ``__pycache__`` and ``~/.cache`` is a plain file, so no
    directory can be made there, on top of the permission bits.
    """
    site = tmp_path / "site"
    shutil.copytree(ROOT / "dlfkit", site / "dlfkit",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    shutil.copytree(ROOT / "data", site / "dlfkit" / "data")
    for d in [p for p in (site / "dlfkit").rglob("*") if p.is_dir()] + [site / "dlfkit"]:
        (d / "__pycache__").write_text("not a directory")
    home = tmp_path / "home"
    home.mkdir()
    (home / ".cache").write_text("not a directory")
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    for d in (site, home):
        for p in [d, *d.rglob("*")]:
            p.chmod(p.stat().st_mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CACHE_DIR", "XDG_CACHE_HOME", "PYTHONPATH")}
    env.update(HOME=str(home), TMPDIR=str(tmp), PYTHONPATH=str(site))
    code = ("import dlfkit, dlfkit._kernel as K, dlfkit.simulation as S;"
            "assert K.__file__.startswith(%r), K.__file__;"
            "print(K.cache_dir()); print(S.engine_is_compiled());"
            "S.warm_up(); print(S.engine_is_compiled())" % str(site))
    try:
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                             text=True, timeout=600, cwd=tmp)
        assert out.returncode == 0, out.stderr
        cache, before, after = out.stdout.split()
        assert cache.startswith(str(tmp)), cache
        assert before == "False" and after == "True"
        assert list(Path(cache).rglob("*.nbi")), "nothing was cached"
        # a second process loads it from there
        again = subprocess.run([sys.executable, "-c", "import dlfkit.simulation as S;"
                                "print(S.engine_is_compiled())"], env=env,
                               capture_output=True, text=True, timeout=600, cwd=tmp)
        assert again.stdout.split() == ["True"], again.stderr
    finally:
        for p in [site, home, *site.rglob("*"), *home.rglob("*")]:
            if p.is_dir():
                p.chmod(p.stat().st_mode | stat.S_IWUSR)


def test_cache_fallback_order(tmp_path, monkeypatch):
    """The choice itself, without compiling: unwritable package dir -> user cache -> temp."""
    from dlfkit import _kernel as K
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setattr(K, "__file__", str(tmp_path / "ro" / "_kernel.py"))
    real = K._writable_dir
    monkeypatch.setattr(K, "_writable_dir",
                        lambda p: False if "ro" in p.parts or "home" in p.parts else real(p))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    monkeypatch.setitem(sys.modules, "platformdirs", None)
    chosen, cache = K._choose_cache_dir()
    assert cache and chosen == str(tmp_path / "xdg" / "dlfkit" / "numba")
    monkeypatch.setattr(K, "_writable_dir", lambda p: False)
    assert K._choose_cache_dir() == (None, False)


def test_bench_reports_rates_flops_and_reference_ratio():
    pytest.importorskip("pandas")
    # One truck and 3 calls per timing: the command's every part, in a fraction of its time.
    out = subprocess.run([sys.executable, "-m", "dlfkit", "bench", "--weights", "2",
                          "--profiles", "2", "--reference", "1", "--cold", "--repeats", "3",
                          "--trucks", "S2"], capture_output=True,
                         text=True, timeout=900, cwd=ROOT,
                         env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert out.returncode == 0, out.stderr
    text = out.stdout
    assert "crossings/s" in text
    assert "GFLOP/s" in text
    assert "reference ratio" in text and "x faster" in text
    assert re.search(r"one T5 crossing with histories .*: min [0-9.]+ / median [0-9.]+ ms", text)
    cold = re.search(r"first crossing ([0-9.]+) s, first batch of 8 ([0-9.]+) s", text)
    assert cold and float(cold.group(1)) > 0.3      # it did compile: an empty cache
    assert "1 truck x 2 weights x 2 profiles = 4 crossings" in text
    assert re.search(r"girder bridge .*: [0-9.]+x \(medians\)", text)
    assert "Monte Carlo on it, 1 truck x 2 x 2 = 4 crossings" in text
    # issue 27: every figure beside its target, with the machine's cores
    assert re.search(r"lateral wander on the girder bridge .*: [0-9.]+x", text)
    assert re.search(r"targets, on \d+ cores", text)
    for label in ("lateral wander / fixed position", "3-D / planar T5", "first call, fresh",
                  "import dlfkit"):
        assert re.search(label + r".*: [0-9.]+(x| s) \(target <= [0-9.]+(x| s): (met|NOT met)\)",
                         text), label
    assert "Table 5 warm" not in text          # only for the paper's 4 x 50 x 20
    # the fresh process's CPU time too: on a shared machine it moves less than its wall time
    assert re.search(r"first call, fresh process.*\n\s+the same in CPU time: [0-9.]+ s "
                     r"\(target <= 4 s: (met|NOT met)\)", text)
    assert "wall time" in text and re.search(r"CPU time [0-9.]+ s on \d+ engine threads", text)


@pytest.mark.parametrize("kwargs, message", [
    ({"trucks": ["S9"]}, "trucks must be distinct names among S2, S3, T4, T5"),
    ({"trucks": ["S2", "S2"]}, "trucks must be distinct"),
    ({"repeats": 0}, "repeats must be a whole number >= 1"),
])
def test_bench_refuses_bad_options(kwargs, message):
    from dlfkit.app.bench import run_bench
    with pytest.raises(ValueError, match=message):
        run_bench(1, 1, reference_samples=0, print_fn=lambda *a: None, **kwargs)


def test_one_specialization_per_kind():
    """Smooth or rough road, histories or not, any batch size: never a new compilation beyond
    one signature of each loop (scalar for a few crossings, lanes for more)."""
    from dlfkit._kernel import run_groups, run_single
    bridge = dlfkit.Bridge.paper_example()
    prof = RoadProfile.from_psd(5e-6, 2.0, start=-80, end=80, dx=0.05, method="fft", seed=1)
    S.simulate(dlfkit.paper_truck("T5", 200e3), bridge, 24.6)
    S.simulate(dlfkit.paper_truck("S2", 200e3), bridge, 20.0, prof, history=False)
    S.simulate([dlfkit.paper_truck("T4", w) for w in (150e3, 200e3)], bridge, 24.6, prof)
    S.simulate([dlfkit.paper_truck("T4", w) for w in np.linspace(150e3, 250e3, 9)], bridge,
               24.6, prof, history=False)
    S.simulate([dlfkit.paper_truck("S3", 200e3)] * 7, bridge, 24.6)
    dlfkit.dlf_spectrum("S3", 2, 3, progress=False)
    # a grillage, at one position or at one per crossing (its girder-line tables)
    from dlfkit.bridges import Grillage
    deck = Grillage.paper_example(n_modes=6)
    S.simulate(dlfkit.paper_truck("S3", 200e3), deck, 24.6, lateral_position=1.0)
    S.simulate([dlfkit.paper_truck("S3", 200e3)] * 2, deck, 24.6, lateral_position=[0.0, 1.0])
    S.simulate([dlfkit.paper_truck("S3", 200e3)] * 7, deck, 24.6,
               lateral_position=np.linspace(-2, 2, 7))
    assert len(run_groups.signatures) == 1 and len(run_single.signatures) == 1
    assert S.engine_is_compiled() and S.engine_is_compiled(batch=True)


def test_warm_up_in_the_background():
    th = S.warm_up(batch=True, background=True)
    th.join(timeout=600)
    assert not th.is_alive() and S.engine_is_compiled(batch=True)
    assert S.warm_up() >= 0.0
