"""The engine under careless input: only clear errors naming the parameter, or finite, bounded
results (hypothesis); Ctrl-C stops a long compiled run within about a second."""

import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import dlfkit
from dlfkit.responses import Deflection, Moment, Reaction, Shear
from dlfkit.vehicles import MovingForce, SprungMass, paper_truck

BRIDGE = dlfkit.Bridge.paper_example()
NAMES = ("speed", "dt", "approach_length", "free_vibration", "lift_off", "history", "vehicle",
         "responses", "x", "support", "side", "modal_method", "mass", "stiffness", "damping",
         "loads", "profile", "bridge")

anything = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6),
                     st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=4),
                     st.just([]), st.just([1.0, 2.0]))


def _clear(exc):
    return isinstance(exc, (ValueError, TypeError)) and any(n in str(exc) for n in NAMES)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(speed=st.one_of(st.floats(0.5, 40.0), anything), dt=st.one_of(st.just(1e-3), anything),
       approach=st.one_of(st.floats(0.0, 20.0), anything), lift=st.one_of(st.booleans(), anything))
def test_simulate_gives_a_result_or_names_the_parameter(speed, dt, approach, lift):
    try:
        res = dlfkit.simulate(SprungMass(5000.0, 1.5e6, 2e4), BRIDGE, speed,
                              approach_length=approach, dt=dt, lift_off=lift, history=False)
    except Exception as exc:        # noqa: BLE001 - the property: every refusal is clear
        assert _clear(exc), f"{type(exc).__name__}: {exc}"
        return
    assert np.isfinite(res.dlf) and 0.5 < res.dlf < 5.0


@settings(max_examples=40, deadline=None)
@given(kind=st.sampled_from(["deflection", "moment", "shear", "reaction"]),
       x=st.one_of(st.floats(-50, 80), anything), side=st.sampled_from(["left", "right", "up"]))
def test_responses_are_placed_or_refused_by_name(kind, x, side):
    try:
        resp = {"deflection": lambda: Deflection(x), "moment": lambda: Moment(x),
                "shear": lambda: Shear(x, side=side), "reaction": lambda: Reaction(x)}[kind]()
        res = dlfkit.simulate(MovingForce([1e5]), BRIDGE, 20.0, responses=resp, history=False)
    except Exception as exc:        # noqa: BLE001
        assert _clear(exc), f"{type(exc).__name__}: {exc}"
        return
    assert np.isfinite(res.dlf) and 0.5 < res.dlf < 3.0


@pytest.mark.parametrize("kw, match", [
    (dict(speed=True), "speed"), (dict(speed="fast"), "speed"), (dict(dt=0.0), "dt"),
    (dict(lift_off="no"), "lift_off"), (dict(lift_off=None), "lift_off"),
    (dict(history=1), "history"), (dict(speed=1e-6), "time steps"),
    (dict(approach_length=1e7), "approach_length"), (dict(free_vibration=1e6), "free_vibration"),
])
@pytest.mark.filterwarnings("ignore::dlfkit.simulation.SpeedWarning")
def test_careless_inputs_of_the_issue_are_refused(kw, match):
    args = dict(speed=20.0)
    args.update(kw)
    with pytest.raises((ValueError, TypeError), match=match):
        dlfkit.simulate(paper_truck("T5", 2e5), BRIDGE, args.pop("speed"), **args)


def test_huge_histories_are_refused_before_allocating():
    prof = dlfkit.RoadProfile.from_psd(3e-7, 1.92, start=-80, end=60, n_profiles=2, seed=1)
    trucks = [paper_truck("T5", 2e5)] * 2
    with pytest.raises(ValueError, match="history=False"):
        dlfkit.simulate(trucks * 5000, BRIDGE, 24.6, None, history=True)
    assert np.isfinite(dlfkit.simulate(trucks, BRIDGE, 24.6, prof, history=False).dlf).all()


def test_ctrl_c_stops_a_long_compiled_run_promptly():
    code = ("import dlfkit, sys\n"
            "from dlfkit.vehicles import paper_truck\n"
            "b = dlfkit.Bridge.paper_example()\n"
            "dlfkit.simulate(paper_truck('T5', 2e5), b, 24.6, history=False)\n"   # compile first
            "print('ready', flush=True)\n"
            "dlfkit.simulate([paper_truck('T5', 2e5)] * 2000, b, 5.0, history=False,\n"
            "                approach_length=1500.0)\n"
            "print('finished', flush=True)\n")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "ready"
        time.sleep(1.0)
        t0 = time.perf_counter()
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=30)
        waited = time.perf_counter() - t0
    finally:
        if p.poll() is None:
            p.kill()
    assert "KeyboardInterrupt" in err and p.returncode != 0
    assert waited < 5.0, f"took {waited:.1f} s to stop"     # about a second, generous here
