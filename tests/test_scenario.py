"""CrossingSettings beyond the paper: continuous spans, responses, tandems, a second truck;
the copied code reproduces each; response_study runs on common random numbers."""

import numpy as np
import pytest

from dlfkit import scenario
from dlfkit.bridges import ContinuousBeam
from dlfkit.responses import Deflection, Moment
from dlfkit.vehicles import Convoy


@pytest.mark.parametrize("kw", [
    dict(bridge_type="continuous", n_spans=3, response="pier_moment"),
    dict(response="shear", tandems="walking_beam"),
    dict(second_truck="T4", gap=20.0, response="moment", roughness="iso"),
])
def test_settings_build_and_the_copied_code_reproduces_them(kw):
    s = scenario.CrossingSettings(**kw)
    res = s.simulate()
    ns = {}
    exec(s.to_code(), ns)
    assert ns["result"].dlf == pytest.approx(res.dlf, rel=1e-12)
    assert np.isfinite(res.dlf) and 0.8 < res.dlf < 2.5


def test_settings_parts():
    s = scenario.CrossingSettings(bridge_type="continuous", n_spans=2, second_truck="S2")
    assert isinstance(s.bridge(), ContinuousBeam) and s.bridge().length == pytest.approx(2 * s.span)
    assert isinstance(s.vehicle(), Convoy)
    assert s.response_spec() == Deflection(s.span / 2)
    assert s.replace(response="pier_moment").response_spec() == Moment(s.span)


@pytest.mark.parametrize("kw, match", [
    (dict(response="pier_moment"), "continuous"), (dict(n_spans=7), "n_spans"),
    (dict(bridge_type="arch"), "bridge_type"), (dict(second_truck="T9"), "second_truck"),
    (dict(gap=-1.0), "gap"), (dict(tandems="bogie"), "tandems"),
])
def test_bad_settings_are_named(kw, match):
    with pytest.raises((ValueError, TypeError), match=match):
        scenario.CrossingSettings(**kw)


def test_response_study_shares_the_decks():
    base = scenario.CrossingSettings()
    b = base.bridge()
    out = scenario.response_study(base, {"simple": b}, {"d": lambda br: Deflection(15.24),
                                                         "m": lambda br: Moment(15.24)}, 3)
    assert list(out["response"]) == ["d", "m"] and (out["n"] == 3).all()
    again = scenario.response_study(base, {"simple": b}, {"d": lambda br: Deflection(15.24)}, 3)
    assert again["mean"].iloc[0] == out["mean"].iloc[0]


def test_panel_physics_runs_without_widgets():
    t = np.arange(0.0, 4.0, 1e-3)
    assert scenario.dominant_frequency(np.sin(2 * np.pi * 2.5 * t), 1e-3) == \
        pytest.approx(2.5, abs=0.05)
    assert np.isnan(scenario.dominant_frequency(np.zeros(10), 1e-3))
    b = scenario.CrossingSettings().bridge()
    res, fryba = scenario.moving_force_crossing(b, 1e5, 20.0)
    assert np.max(np.abs(res.midspan_deflection - fryba)) < 0.01 * fryba.max()
    eng, ref = scenario.moving_force_amplification(b, [10.0, 30.0])
    assert eng == pytest.approx(ref, rel=0.01)


def test_the_settings_table_gives_the_psd_band_its_unit():
    """Issue 26 item 13: "gamma range 0.05, 3.0" with no unit on 05's page."""
    frame = scenario.CrossingSettings().to_frame()
    assert frame.loc["gamma_range", "unit"] == "cycles/m"
    assert tuple(frame.loc["gamma_range", "value"]) == scenario.CrossingSettings().gamma_range
