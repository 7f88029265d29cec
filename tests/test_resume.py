"""A resume is the run it resumes, or it refuses (issue #19): fingerprints, kept batches, locks.

The engine is replaced by a fast stand-in (``_fake_batch``): what is tested is which runs are
accepted, not the physics, and the whole file runs in a few seconds.
"""

import dataclasses
import functools
import json
import subprocess
import sys
import time

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import dlfkit
from dlfkit import montecarlo as mc
from dlfkit.bridges import ContinuousBeam
from dlfkit.montecarlo import dlf_spectrum
from dlfkit.responses import Deflection
from dlfkit.runstore import (DamagedRunError, RunLock, RunLockedError, RunMismatchError,
                             UnidentifiableError, describe, fingerprint)
from dlfkit.traffic import VehicleFamily
from dlfkit.vehicles.paper_trucks import paper_truck

SHORT = dict(approach_length=5.0, fade_in_length=2.0, progress=False)


def _fake_batch(task):
    """Deterministic outputs from the inputs, in a millisecond."""
    part = task["part"]
    k = len(part)
    static = 1e-3 * part["gross_weight_n"].to_numpy() / 1e5
    dyn = static * (1.0 + 1e3 * part["a_m3"].to_numpy() + 0.01 * part["n"].to_numpy())
    return {"max_dynamic": dyn, "max_static": static, "events": {},
            "dlf_by_response": ({f"dlf_{r.name}": dyn / static for r in task["responses"]}
                                if task.get("responses") else {}),
            "lift_off": np.zeros(k, bool), "timing": {}}


@pytest.fixture(autouse=True)
def fake_engine(monkeypatch):
    monkeypatch.setattr(mc.spectrum, "_run_batch", _fake_batch)


def _interrupted(out, after=1, **kw):
    """Run until the batch after ``after`` batches, leaving ``<out>.partial``."""
    calls = []

    def flaky(task):
        calls.append(task["rows"])
        if len(calls) > after:
            raise KeyboardInterrupt
        return _fake_batch(task)
    mp = pytest.MonkeyPatch()
    mp.setattr(mc.spectrum, "_run_batch", flaky)
    try:
        with pytest.raises(KeyboardInterrupt):
            dlf_spectrum(out=out, batch_size=1, **kw)
    finally:
        mp.undo()
    assert out.with_name(out.name + ".partial").exists()


BEAM = ContinuousBeam(spans=(20.0, 20.0), flexural_rigidity=2e10, mass_per_length=8e3,
                      n_modes=2)
# EI and m both doubled: the same frequencies, another bridge (other static deflections)
BEAM2 = ContinuousBeam(spans=(20.0, 20.0), flexural_rigidity=4e10, mass_per_length=16e3,
                       n_modes=2)
RUN = dict(truck="S2", n_weights=2, n_profiles=2, seed=3, **SHORT)


def test_doubled_ei_and_m_is_another_bridge():
    np.testing.assert_allclose(BEAM.natural_frequencies, BEAM2.natural_frequencies)
    assert fingerprint(describe(BEAM)) != fingerprint(describe(BEAM2))
    # the summary kept before this issue could not tell them apart
    assert mc._bridge_params(BEAM) == mc._bridge_params(BEAM2)


def test_resume_with_another_bridge_definition_is_refused(tmp_path):
    out = tmp_path / "r.parquet"
    _interrupted(out, bridge=BEAM, **RUN)
    with pytest.raises(RunMismatchError, match=r"different run.*bridge \(full definition\)"):
        dlf_spectrum(bridge=BEAM2, out=out, resume=True, **RUN)
    done = dlf_spectrum(bridge=BEAM, out=out, resume=True, **RUN)
    assert len(done.frame) == 4


def test_finished_out_with_another_configuration_is_refused_not_returned(tmp_path):
    out = tmp_path / "r.csv"
    first = dlf_spectrum(bridge=BEAM, out=out, **RUN)
    assert dlf_spectrum(bridge=BEAM, out=out, resume=True, **RUN).params == first.params
    with pytest.raises(RunMismatchError, match=r"r\.csv is a different run.*bridge"):
        dlf_spectrum(bridge=BEAM2, out=out, resume=True, **RUN)
    with pytest.raises(RunMismatchError, match=r"options \(full definition\)"):
        dlf_spectrum(bridge=BEAM, out=out, resume=True, dt=0.0005, **RUN)


def test_responses_at_exact_positions(tmp_path):
    a, b = Deflection(20.0), Deflection(20.00004)        # 40 um apart, one name at 4 digits
    assert a.name == b.name
    out = tmp_path / "r.parquet"
    _interrupted(out, bridge=BEAM, responses=[a], **RUN)
    with pytest.raises(RunMismatchError, match=r"responses \(full definition\)"):
        dlf_spectrum(bridge=BEAM, responses=[b], out=out, resume=True, **RUN)


def _heavy(gross_weight, factor=1.0):
    return paper_truck("S2", gross_weight * factor)


def _family(factory):
    return VehicleFamily("mine", factory, 150e3, 20e3, 100e3, 200e3)


def test_partials_of_different_arguments_are_different_factories(tmp_path):
    out = tmp_path / "r.parquet"
    run = dict(RUN, truck=_family(functools.partial(_heavy, factor=1.0)))
    _interrupted(out, **run)
    other = dict(RUN, truck=_family(functools.partial(_heavy, factor=1.1)))
    with pytest.raises(RunMismatchError, match=r"vehicle \(full definition\)"):
        dlf_spectrum(out=out, resume=True, **other)
    assert len(dlf_spectrum(out=out, resume=True, **run).frame) == 4


def test_a_lambda_factory_cannot_be_kept_but_runs_without_out(tmp_path):
    run = dict(RUN, truck=_family(lambda w: paper_truck("S2", w)))
    assert len(dlf_spectrum(**run).frame) == 4
    with pytest.raises(UnidentifiableError, match=r"vehicle\.factory.*lambda"):
        dlf_spectrum(out=tmp_path / "r.parquet", **run)
    assert not list(tmp_path.iterdir())                 # refused before anything was written


class _Plain:
    def __init__(self, f):
        self.f = f


def test_describe_refuses_closures_and_unknown_objects():
    def inner(w):
        return w
    with pytest.raises(UnidentifiableError, match="inside"):
        describe(inner, "factory")
    with pytest.raises(UnidentifiableError, match="cannot identify"):
        describe(object(), "thing")
    # a plain object by its type and state; a state holding a lambda cannot be identified
    assert describe(_Plain(1.0)) != describe(_Plain(2.0))
    with pytest.raises(UnidentifiableError, match=r"thing\.f: .*lambda"):
        describe(_Plain(lambda: 1), "thing")
    assert describe(2.0) == describe(2) and describe(0.1) != describe(0.1 + 1e-17 + 1e-16)
    x = np.arange(4.0)
    y = x.copy()
    y[2] += 1e-12
    assert describe(x) != describe(y)


# ----------------------------------------------------------------------------- kept batches
def _batch_files(out):
    return sorted(out.with_name(out.name + ".partial").glob("rows-*.parquet"))


def _resume(out):
    return dlf_spectrum(bridge=BEAM, out=out, resume=True, **RUN)


def test_renamed_batch_is_refused_naming_it(tmp_path):
    out = tmp_path / "r.parquet"
    _interrupted(out, bridge=BEAM, **RUN)
    (f,) = _batch_files(out)
    g = f.with_name("rows-000000000002-000000000003.parquet")
    f.rename(g)
    with pytest.raises(DamagedRunError, match=rf"{g.name} holds rows 0\.\.1 - 1.*renamed"):
        _resume(out)


def test_foreign_batch_is_refused(tmp_path):
    a, b = tmp_path / "a.parquet", tmp_path / "b.parquet"
    _interrupted(a, bridge=BEAM, **RUN)
    _interrupted(b, bridge=BEAM, **dict(RUN, seed=4))
    (fa,), (fb,) = _batch_files(a), _batch_files(b)
    fb.replace(fa)                                       # b's first batch into a's folder
    with pytest.raises(DamagedRunError, match=rf"{fa.name} belongs to another run"):
        _resume(a)


def _rewrite(f, change):
    table = pq.read_table(f)
    df = table.to_pandas()
    change(df)
    t2 = pa.Table.from_pandas(df, preserve_index=False).replace_schema_metadata(
        table.schema.metadata)
    pq.write_table(t2, f)


def test_nan_or_edited_batch_is_refused(tmp_path):
    out = tmp_path / "r.parquet"
    _interrupted(out, bridge=BEAM, **RUN)
    (f,) = _batch_files(out)
    _rewrite(f, lambda df: df.__setitem__("dlf", df["dlf"] * 1.5))
    with pytest.raises(DamagedRunError, match=rf"{f.name} was changed.*checksum"):
        _resume(out)
    _rewrite(f, lambda df: df.__setitem__("dlf", np.nan))
    with pytest.raises(DamagedRunError, match=f.name):
        _resume(out)


def test_damaged_or_unknown_file_is_refused(tmp_path):
    out = tmp_path / "r.parquet"
    _interrupted(out, bridge=BEAM, **RUN)
    (f,) = _batch_files(out)
    f.write_bytes(f.read_bytes()[:100])
    with pytest.raises(DamagedRunError, match=rf"{f.name} is damaged"):
        _resume(out)
    f.unlink()
    odd = f.with_name("rows-1-x.parquet")
    odd.write_bytes(b"")
    with pytest.raises(DamagedRunError, match=rf"{odd.name} is not a batch"):
        _resume(out)
    odd.unlink()
    assert len(_resume(out).frame) == 4                  # the deleted batch ran again


def test_a_batch_without_its_record_is_refused(tmp_path):
    out = tmp_path / "r.parquet"
    _interrupted(out, bridge=BEAM, **RUN)
    (f,) = _batch_files(out)
    pq.write_table(pq.read_table(f).replace_schema_metadata({}), f)
    with pytest.raises(DamagedRunError, match="no row range, fingerprint and checksum"):
        _resume(out)


# ----------------------------------------------------------------------------------- locks
def test_second_process_is_refused_while_one_holds_the_run(tmp_path):
    out = tmp_path / "r.parquet"
    lock = out.with_name(out.name + ".lock")
    holder = subprocess.Popen(
        [sys.executable, "-c",
         "import fcntl, os, sys, time\n"
         f"fd = os.open({str(lock)!r}, os.O_CREAT | os.O_RDWR)\n"
         "fcntl.flock(fd, fcntl.LOCK_EX)\n"
         "os.write(fd, b'4242 elsewhere')\n"
         "print('held', flush=True)\n"
         "time.sleep(30)\n"], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(RunLockedError, match=r"in use by another process.*4242 elsewhere"):
            dlf_spectrum(bridge=BEAM, out=out, **RUN)
        assert not out.exists() and not out.with_name(out.name + ".partial").exists()
    finally:
        holder.kill()
        holder.wait()
    # the holder died without cleaning up: its lock went with it
    assert len(dlf_spectrum(bridge=BEAM, out=out, **RUN).frame) == 4
    assert not lock.exists()


def test_lock_in_one_process_is_exclusive_and_released(tmp_path):
    p = tmp_path / "x.lock"
    with RunLock(p, "x"):
        with pytest.raises(RunLockedError, match="x is in use"):
            RunLock(p, "x").acquire()
    with RunLock(p, "x"):
        pass
    assert not p.exists()


def test_cli_reports_a_held_run_in_one_line(tmp_path, capsys):
    from dlfkit.app.cli import main
    out = tmp_path / "r.parquet"
    with RunLock(out.with_name(out.name + ".lock"), "held"):
        code = main(["spectrum", "--truck", "S2", "--weights", "1", "--profiles", "1",
                     "--out", str(out), "--quiet"])
    assert code == 2
    assert "in use by another process" in capsys.readouterr().err
