"""dlfkit.ui.panels: every control moved across its range changes the plotted data as it should.

No kernel or browser is needed: setting ``control.value`` fires the observers synchronously,
the panel recomputes and assigns its ColumnDataSources (which a BokehModel would push)."""

import numpy as np
import pytest
from bokeh.embed import file_html
from bokeh.resources import INLINE

import dlfkit
from dlfkit import scenario as Sc
from dlfkit import units as U
from dlfkit.ui import panels as Wd
from dlfkit.ui import plotting as Pl
from dlfkit.units import FT, INCH, KIP, MPH
from dlfkit.vehicles import MovingForce

PANELS = {"crossing": Wd.crossing_panel, "road": Wd.road_panel, "truck": Wd.truck_panel,
          "bridge": Wd.bridge_panel}


@pytest.fixture(scope="module")
def panels():
    # Short profiles keep the road panel quick; everything else at its defaults.
    return {"crossing": Wd.crossing_panel(), "road": Wd.road_panel(length=200.0, n_profiles=2),
            "truck": Wd.truck_panel(), "bridge": Wd.bridge_panel(n_speeds=8)}


def _snapshot(panel):
    out = {}
    for name, src in panel.sources.items():
        out[name] = {k: [np.array(x, dtype=float) for x in v] if k in ("xs", "ys")
                     else np.array(v) for k, v in src.data.items()}
    return out


def _changed(before, after) -> list:
    names = []
    for name in before:
        b, a = before[name], after[name]
        if b.keys() != a.keys():
            names.append(name)
            continue
        for k in b:
            bv, av = b[k], a[k]
            if isinstance(bv, list):
                same = len(bv) == len(av) and all(x.shape == y.shape and np.allclose(x, y)
                                                  for x, y in zip(bv, av))
            else:
                same = bv.shape == av.shape and (bv.dtype.kind not in "fc" or np.allclose(bv, av))
                same = same and (bv.dtype.kind in "fc" or np.array_equal(bv, av))
            if not same:
                names.append(name)
                break
    return names


# Controls whose effect needs a context (e.g. a damper only matters with linear springs), and
# the sources each control must change.
CONTEXT = {
    ("crossing", "suspension_damping_ratio"): {"suspension": "linear"},
    ("crossing", "iso_class"): {"roughness": "iso"},
    ("crossing", "n_spans"): {"bridge_type": "continuous"},
    ("crossing", "second_gross_weight"): {"second_truck": "S3"},
    ("crossing", "gap"): {"second_truck": "S3"},
    **{("crossing", k): {"bridge_type": "grillage"}
       for k in ("n_girders", "girder_spacing", "girder", "grillage_modes")},
    # the whole section's mean deflection hardly moves with the truck: watch girder 0
    ("crossing", "lateral_position"): {"bridge_type": "grillage", "girder": 0},
    ("crossing", "second_beside"): {"bridge_type": "grillage", "second_truck": "S3",
                                    "girder": 2, "gap": 5.0},
    ("truck", "suspension_damping_ratio"): {"suspension": "linear"},
    ("truck", "spring_rate_trailer"): {"group": 2},
    ("truck", "friction_ratio"): {"group": 0},
    ("road", "iso_class"): {"roughness": "iso"},
}
EXPECT = {
    "crossing": {"*": {"deflection"}, "span": {"deflection", "profile"},
                 "seed": {"deflection", "profile"}, "roughness": {"deflection", "profile"},
                 "a": {"deflection", "profile"}, "n": {"deflection", "profile"},
                 "iso_class": {"deflection", "profile"}, "convention": {"deflection", "profile"},
                 "psd_frequency": {"deflection", "profile"},
                 "truck": {"deflection", "contact"}, "gross_weight": {"deflection", "contact"},
                 "speed": {"deflection", "contact"},
                 "n_spans": {"deflection", "profile"}, "bridge_type": {"deflection", "profile"},
                 "second_truck": {"deflection", "contact"},
                 "second_gross_weight": {"deflection", "contact"},
                 "gap": {"deflection", "contact"}, "tandems": {"deflection", "contact"},
                 "truck_model": {"deflection", "contact"},
                 "second_beside": {"deflection", "contact"}},
    "road": {"*": {"profile", "estimate"}, "gamma_a": {"target"}, "gamma_b": {"target"},
             "n": {"target", "profile"}, "a": {"target", "profile"},
             "roughness": {"target", "profile"}, "iso_class": {"target", "profile"},
             # Eq 15's sqrt(4 S dg) vs sqrt(2 S dg): the profile scales by sqrt 2 while its PSD,
             # estimated in the same convention, still matches the target; more profiles change
             # the batch average only (the first profile is the same phase set).
             "convention": {"profile"}, "n_profiles": {"estimate"},
             "psd_frequency": {"profile", "estimate", "target"}},
    "truck": {"*": {"free_vibration"}, "truck": {"frequencies", "hysteresis", "free_vibration"},
              "gross_weight": {"frequencies", "free_vibration"},
              "group": {"hysteresis"}, "amplitude": {"hysteresis"},
              "friction_ratio": {"hysteresis", "frequencies"},
              "decay_length": {"hysteresis", "frequencies"},
              "suspension": {"hysteresis", "frequencies"},
              "spring_rate_front": {"frequencies", "hysteresis"},
              "spring_rate_drive": {"frequencies"},
              "spring_rate_trailer": {"frequencies", "hysteresis"},
              "suspension_damping_ratio": {"hysteresis"}},
    "bridge": {"*": {"moving_force"}, "span": {"modes", "influence", "moving_force", "daf"},
               "n_modes": {"modes", "influence", "moving_force", "daf"},
               "damping_ratio": {"moving_force", "daf"}, "force": {"influence", "moving_force"}},
}


CLASSES = {"crossing": Wd._CrossingPanel, "road": Wd._RoadPanel, "truck": Wd._TruckPanel,
           "bridge": Wd._BridgePanel}


def _cases():
    return [(name, key) for name, cls in CLASSES.items()
            for keys in cls._TABS.values() for key in keys]


def _values(w):
    if hasattr(w, "options") and not hasattr(w, "step"):
        return [v for _, v in w.options] if isinstance(w.options[0], tuple) else list(w.options)
    if type(w).__name__ == "BoundedIntText":
        return [w.value + 1, w.value + 2]
    return [w.min, w.max]


@pytest.mark.parametrize("panel_name, key", _cases())
def test_each_control_across_its_range_changes_its_plots(panels, panel_name, key):
    panel = panels[panel_name]
    initial = panel.state
    try:
        if (panel_name, key) in CONTEXT:
            panel.set(**CONTEXT[panel_name, key])
        w = panel.controls[key]
        expect = EXPECT[panel_name].get(key, EXPECT[panel_name]["*"])
        for value in _values(w):
            if value == w.value:
                continue
            before = _snapshot(panel)
            w.value = value
            assert panel.error is None, f"{key}={value}: {panel.error}"
            changed = set(_changed(before, _snapshot(panel)))
            assert expect <= changed, f"{key}={value} changed {changed}, expected {expect}"
            for src in panel.sources.values():
                for col, v in src.data.items():
                    if col in ("xs", "ys"):
                        assert all(np.all(np.isfinite(np.asarray(a, float))) for a in v)
                    elif np.asarray(v).dtype.kind == "f":
                        assert np.all(np.isfinite(v)), f"{key}={value}: {col} not finite"
    finally:
        panel.set(**initial)


def test_speed_changes_the_midspan_deflection_and_the_dlf():
    p = Wd.crossing_panel()
    before = p.sources["deflection"].data["dynamic"].copy()
    dlf = p.summary["dlf"]
    p.controls["speed"].value = 30.0          # mph
    assert p.state["speed"] == pytest.approx(30.0 * MPH)
    after = p.sources["deflection"].data["dynamic"]
    assert after.shape != before.shape or not np.allclose(after, before)
    assert p.summary["dlf"] != dlf
    # The static curve is the influence line: the same peak at any speed (to the sampling).
    assert p.sources["deflection"].data["static"].max() == pytest.approx(
        p.summary["max_static"] / INCH, rel=1e-3)


def test_unit_toggle_converts_the_display_not_the_si_result():
    p = Wd.crossing_panel(units="US")
    c = p.controls
    x_us = p.sources["deflection"].data["x"].copy()
    y_us = p.sources["deflection"].data["dynamic"].copy()
    f_us = p.sources["contact"].data["ys"][0].copy()
    dlf, state, speed_mph = p.summary["dlf"], p.state, c["speed"].value
    c["units"].value = "SI"
    assert p.summary["dlf"] == dlf and p.state == state     # nothing recomputed in SI
    np.testing.assert_allclose(p.sources["deflection"].data["x"], x_us * FT)
    np.testing.assert_allclose(p.sources["deflection"].data["dynamic"], y_us * INCH * 1e3)
    np.testing.assert_allclose(p.sources["contact"].data["ys"][0], f_us * KIP / 1e3)
    # shown on the control's grid (1 km/h steps), not as 88.51392 (issue #20)
    assert c["speed"].value == 89.0 == float(p.entries["speed"].value)
    assert float(p.entries["gross_weight"].value) == 197.5     # 44.41 kips = 197.5455 kN, 0.5 kN steps
    assert c["speed"].description == "speed [km/h]"
    assert c["gross_weight"].description == "gross weight [kN]"
    assert p.figures["deflection"].xaxis.axis_label == "front axle position [m]"
    tips = [t for t in p.figures["deflection"].tools if type(t).__name__ == "HoverTool"][0]
    assert "dynamic [mm]" in [n for n, _ in tips.tooltips]
    c["units"].value = "US"
    np.testing.assert_allclose(p.sources["deflection"].data["x"], x_us)
    assert c["speed"].value == pytest.approx(speed_mph)
    # A control moved in SI units still means the same SI setting.
    c["units"].value = "SI"
    c["speed"].value = 100.0                                # km/h
    assert p.state["speed"] == pytest.approx(100.0 / 3.6)


def test_truck_change_resets_weight_to_table2_mean_and_range():
    p = Wd.crossing_panel()
    c = p.controls
    c["truck"].value = "S2"
    assert p.state["gross_weight"] == pytest.approx(15.26 * KIP)
    assert (c["gross_weight"].min, c["gross_weight"].max) == pytest.approx((10.0, 30.0))
    assert c["gross_weight"].value == pytest.approx(15.3)      # on the 0.1 kips grid
    assert len(p.sources["contact"].data["ys"]) == 2
    c["truck"].value = "T4"
    assert len(p.sources["contact"].data["ys"]) == 3


def test_crossing_physics_through_the_panel():
    p = Wd.crossing_panel(roughness="smooth", speed=5.0)
    assert p.summary["dlf"] == pytest.approx(1.0, abs=0.01)       # creeping on a smooth deck
    p.set(roughness="psd", speed=55 * MPH)
    assert 1.0 < p.summary["dlf"] < 5.0 and np.isfinite(p.summary["dlf"])
    assert p.summary["alpha"] == pytest.approx(55 * MPH / (2 * 3.9352 * 30.48), rel=1e-3)


def test_bridge_panel_agrees_with_fryba_and_cantieni(panels):
    p = Wd.bridge_panel(n_speeds=6)
    assert p.summary["max_relative_error"] < 5e-3
    assert p.summary["f1"] == pytest.approx(dlfkit.cantieni_frequency(100 * FT))
    d = p.sources["daf"].data
    np.testing.assert_allclose(d["engine"], d["fryba"], rtol=5e-3)
    p.controls["n_modes"].value = 3
    assert len(p.sources["modes"].data["ys"]) == 3
    np.testing.assert_allclose(p.sources["influence"].data["modal"],
                               p.sources["influence"].data["exact"], rtol=0.02, atol=1e-9)


def test_road_panel_psd_tracks_target():
    p = Wd.road_panel(length=400.0, n_profiles=4)
    assert p.summary["psd_ratio_median"] == pytest.approx(1.0, abs=0.15)
    assert p.summary["rms"] == pytest.approx(p.summary["rms_theory"], rel=0.15)
    rms = p.summary["rms"]
    p.controls["convention"].value = "one-sided"
    assert p.summary["rms"] == pytest.approx(rms / np.sqrt(2), rel=1e-9)
    assert p.summary["psd_ratio_median"] == pytest.approx(1.0, abs=0.15)
    p.controls["units"].value = "SI"
    assert p.controls["length"].value == pytest.approx(400.0)
    p.set(roughness="iso", iso_class="C")
    assert p.summary["iso_class"] == "C"
    assert p.summary["psd_ratio_median"] == pytest.approx(1.0, abs=0.15)


def test_truck_panel_loops_and_frequencies():
    p = Wd.truck_panel(truck="S2", gross_weight=15.26 * KIP)
    s = p.summary
    assert np.all(s["f_lockup"] >= s["f_envelope"] - 1e-9)
    loops = p.sources["hysteresis"].data
    big = np.asarray(loops["ys"][-1])
    fc = p.spring.friction
    # A large stroke (>> beta) nearly reaches the Coulomb band: loop height ~ 2 F_c + 2 K A.
    height_kips = big.max() - big.min()
    assert height_kips * KIP == pytest.approx(2 * fc + 2 * p.spring.rate * 0.5 * INCH, rel=0.05)
    p.set(suspension="linear")
    np.testing.assert_allclose(p.summary["f_lockup"], p.summary["f_envelope"])
    f = p.summary["free_vibration_frequency"]
    assert np.min(np.abs(p.summary["f_envelope"] - f)) < 0.25 * f
    labels = list(p.sources["free_vibration"].data["label"])   # issue #20: legends in words
    assert labels and not [t for t in labels if "_" in t], labels


def test_bad_settings_report_an_error_not_an_exception():
    p = Wd.crossing_panel()
    p.set(gross_weight=1000.0)     # lighter than the axles themselves
    assert p.error and "gross_weight" in p.error
    assert "cannot compute" in p._div.text
    p.set(gross_weight=44.41 * KIP)
    assert p.error is None
    with pytest.raises(TypeError, match="unknown settings"):
        p.set(nonsense=1)
    with pytest.raises(TypeError, match="unknown settings"):
        Wd.crossing_panel(nonsense=1)
    with pytest.raises(ValueError, match="units"):
        Wd.crossing_panel(units="imperial")


def test_widget_is_a_vbox_with_a_bokeh_model_over_the_same_sources():
    import ipywidgets
    from jupyter_bokeh import BokehModel
    p = Wd.road_panel(length=100.0, n_profiles=1)
    w = p.widget
    assert isinstance(w, ipywidgets.VBox)
    bokeh = [c for c in _descendants(w) if isinstance(c, BokehModel)]
    assert len(bokeh) == 1
    # the figures beside the controls, in one column there (issue #20)
    row = [c for c in _descendants(w) if "dlf-controls" in getattr(c, "_dom_classes", ())]
    assert row and bokeh[0] in _descendants(w.children[1].children[1])
    assert all(type(r).__name__ != "Row" for r in p.layout.children)
    doc_sources = {m.id for m in bokeh[0]._document.models}
    assert all(src.id in doc_sources for src in p.sources.values())
    for f in p.figures.values():
        # figures stretch to the notebook column, between a floor and a ceiling (issue #12)
        assert f.width and f.height and f.sizing_mode == "stretch_width"
        assert 300 <= f.min_width <= f.width <= f.max_width
        assert not Pl.legend_inside(f)
    sent = []
    bokeh[0].send = lambda msg, buffers=None: sent.append(msg)   # capture the patches
    p.controls["seed"].value = p.controls["seed"].value + 1
    assert sent, "changing a control must push a document patch to the browser"


def _descendants(w):
    out = [w]
    for c in getattr(w, "children", ()):
        out += _descendants(c)
    return out


def test_static_layout_needs_no_widgets():
    p = Wd.truck_panel()
    assert p._controls is None and p._widget is None
    html = file_html(p.layout, INLINE, "truck")
    assert "cdn.bokeh.org" not in html and "unpkg" not in html


def test_psd_frequency_reading_and_fade_in():
    s = Sc.CrossingSettings()
    assert s.psd_frequency == "radians"                 # as dlfkit.montecarlo's default
    assert s.psd_coefficient() == pytest.approx(s.a * (2 * np.pi) ** (1 - s.n))
    assert s.replace(psd_frequency="cycles").psd_coefficient() == s.a
    prof = s.profiles()
    assert prof.elevation[0] == 0.0 and np.all(np.abs(prof.elevation[:5]) < 1e-6)   # faded in
    assert np.any(np.abs(s.replace(fade_in_length=0.0).profiles().elevation[:5]) > 1e-5)
    from dlfkit.montecarlo import SpectrumOptions
    o = SpectrumOptions()
    assert (o.psd_frequency, o.fade_in_length, o.convention, o.gamma_range) == (
        s.psd_frequency, s.fade_in_length, s.convention, s.gamma_range)


def test_crossing_settings_coerce_and_run():
    s = Sc.CrossingSettings(speed=25, n_modes=5.0, seed="3", iso_class="c")
    assert isinstance(s.speed, float) and s.n_modes == 5 and s.seed == 3 and s.iso_class == "C"
    with pytest.raises(ValueError, match="truck"):
        Sc.CrossingSettings(truck="T9")
    with pytest.raises(ValueError, match="roughness"):
        Sc.CrossingSettings(roughness="bumpy")
    res = s.run_batch(3)
    assert res.dlf_all.shape == (3,) and np.all(res.dlf_all > 1.0)
    assert s.replace(span=10.0).time_step() < 1e-3       # stiff short span: dt shrinks


def test_sweep_uses_common_random_numbers():
    base = Sc.CrossingSettings(roughness="iso", iso_class="C")
    df = Sc.sweep(base, "speed", [20.0, 20.0, 30.0], n_samples=3)
    assert list(df.columns) == ["value", "mean", "sd", "min", "max", "p95",
                                "lift_off_fraction", "n", "dlf"]
    assert df.loc[0, "mean"] == df.loc[1, "mean"]          # same decks, same answer
    np.testing.assert_array_equal(df.loc[0, "dlf"], df.loc[1, "dlf"])
    assert df.loc[2, "dlf"].shape == (3,)
    assert df.loc[2, "mean"] != df.loc[0, "mean"]
    df = Sc.sweep(base, "overrides", {"leaf": {}, "linear": {"suspension": "linear"}},
                  n_samples=2)
    assert list(df["value"]) == ["leaf", "linear"] and (df["n"] == 2).all()
    with pytest.raises(ValueError, match="CrossingSettings field"):
        Sc.sweep(base, "colour", [1])


def test_unit_helpers():
    assert U.to_display(55 * MPH, "speed", "US") == pytest.approx(55.0)
    assert U.to_si(100.0, "speed", "SI") == pytest.approx(100 / 3.6)
    np.testing.assert_allclose(U.to_display([FT, 2 * FT], "length", "US"), [1.0, 2.0])
    assert U.unit_label("force", "SI") == "kN" and U.unit_label("force", "US") == "kips"
    with pytest.raises(ValueError):
        U.unit_label("force", "cgs")


def test_truck_panel_offers_only_existing_springs():
    p = Wd.truck_panel()
    c = p.controls
    c["group"].value = 2                       # the T5's trailer spring
    c["truck"].value = "S3"
    assert [v for _, v in c["group"].options] == [0, 1]
    assert p.state["group"] == 1 and c["group"].value == 1 and p.error is None
    p.set(truck="T4")
    assert [v for _, v in c["group"].options] == [0, 1, 2]


# ------------------------------------------------------------------ issue #12: feedback, export
def test_copied_code_run_gives_the_panels_dlf():
    for settings in ({}, {"roughness": "iso", "iso_class": "C", "truck": "S3",
                          "gross_weight": 30 * KIP, "suspension": "linear"},
                     {"roughness": "smooth", "speed": 40 * MPH}):
        p = Wd.crossing_panel(**settings)
        code = p.to_code()
        assert "import dlfkit" in code and "dlfkit.simulate(" in code
        assert "dlfkit.scenario" not in code and "dlfkit.ui" not in code   # public API only
        ns = {}
        exec(compile(code, "<copied>", "exec"), ns)
        assert abs(ns["result"].dlf - p.summary["dlf"]) <= 1e-12, settings
        assert html_escape(code) in p._export_html()


def html_escape(text):
    import html
    return html.escape(text)


def test_download_data_is_the_plotted_series():
    import csv
    import io
    p = Wd.crossing_panel()
    rows = list(csv.DictReader(io.StringIO(p.data_csv())))
    dyn = [r for r in rows if r["figure"] == "deflection" and r["series"] == "dynamic"]
    src = p.sources["deflection"].data
    assert np.array_equal([float(r["x"]) for r in dyn], src["x"])
    assert np.array_equal([float(r["y"]) for r in dyn], src["dynamic"])
    assert dyn[0]["x_unit"] == "ft" and dyn[0]["y_unit"] == "in"
    front = [float(r["y"]) for r in rows if r["figure"] == "contact" and r["series"] == "front"]
    assert np.array_equal(front, p.sources["contact"].data["ys"][0])
    p.widget
    p.offer_download()
    assert "dlfkit-crossing.csv" in p._download.value
    p.controls["speed"].value = 50.0
    assert p._download.value == ""                      # stale after a change
    for make in (Wd.road_panel, Wd.truck_panel, Wd.bridge_panel):
        kw = {"length": 100.0, "n_profiles": 1} if make is Wd.road_panel else \
            {"n_speeds": 4} if make is Wd.bridge_panel else {}
        q = make(**kw)
        text = q.data_csv()
        assert text.count("\n") > 10 and "data:text/csv;base64," in q.download_html()
        assert "copy as code" in q._export_html()


def test_typed_value_out_of_range_is_reported_in_display_units_not_clamped():
    p = Wd.crossing_panel()
    before = p.state["speed"]
    box, slider = p.entries["speed"], p.controls["speed"]
    assert float(box.value) == pytest.approx(55.0)
    box.value = "150"                                   # mph, above the 80 mph maximum
    assert p.state["speed"] == before and slider.value == pytest.approx(55.0)
    assert float(box.value) == pytest.approx(55.0)      # the box shows what is in force
    assert "150 mph" in p.message and "80 mph" in p.message and "not applied" in p.message
    box.value = "60"                                    # in range: applied
    assert p.message is None and slider.value == pytest.approx(60.0)
    assert p.state["speed"] == pytest.approx(60 * MPH) and "60.0 mph" in p._div.text
    p.set_units("SI")
    p.entries["span"].value = "5"                       # m, below the 10 m minimum
    assert "5 m" in p.message and "10 m" in p.message
    p.widget
    p.set_units("US")                                   # the message spoke of metres
    assert p.message is None and "outside" not in p._status.value


def test_errors_carry_display_units():
    p = Wd.crossing_panel()
    msg = p.display_message("speed must be > 0 m/s, got -1 m/s; span 30.48 m")
    assert "mph" in msg and "100 ft" in msg
    p.set_units("SI")
    assert p.display_message("x 1 m") == "x 1 m"


def test_controls_that_do_not_apply_are_disabled():
    p = Wd.crossing_panel()
    c = p.controls
    assert not c["a"].disabled and c["iso_class"].disabled
    assert c["suspension_damping_ratio"].disabled and not c["friction_ratio"].disabled
    c["roughness"].value = "iso"
    assert c["a"].disabled and p.entries["a"].disabled and not c["iso_class"].disabled
    assert c["convention"].disabled and c["psd_frequency"].disabled
    c["roughness"].value = "smooth"
    assert c["seed"].disabled and c["iso_class"].disabled
    c["suspension"].value = "linear"
    assert c["friction_ratio"].disabled and not c["suspension_damping_ratio"].disabled
    c["truck"].value = "S2"
    assert c["spring_rate_trailer"].disabled
    road = Wd.road_panel(length=100.0, n_profiles=1)
    road.controls["roughness"].value = "iso"
    assert road.controls["gamma_a"].disabled and road.controls["n"].disabled


def test_every_control_has_a_full_label_and_a_help_tooltip():
    for make in (Wd.crossing_panel, Wd.truck_panel):
        p = make()
        for key, w in p.controls.items():
            tip = w.tooltip or ""
            assert "[P]" in tip or "[A]" in tip, (key, tip)
            if key in Wd._SLIDERS:
                unit = U.unit_label(Wd._SLIDERS[key][1], p.units)
                assert (f"Unit: {unit}" in tip) or unit in ("-", ""), (key, tip)
                label = w.description
                assert "…" not in label and label.startswith(Wd._SLIDERS[key][0])
                assert p.entries[key].tooltip == tip
        assert p.controls["a"].description == "roughness a [cm²/(c/m)]" if "a" in p.controls \
            else True


def test_busy_state_while_computing_and_summary_with_the_plot():
    p = Wd.crossing_panel()
    w = p.widget
    seen = []
    real = p._compute

    def spy():
        seen.append((p.busy, "dlf-busy" in w._dom_classes, "computing" in p._status.value))
        real()
    p._compute = spy
    p.controls["speed"].value = 50.0
    assert seen == [(True, True, True)]
    assert not p.busy and "dlf-busy" not in w._dom_classes and "up to date" in p._status.value
    assert "50.0 mph" in p._div.text


def test_settings_table_and_code_of_crossing_settings():
    s = Sc.CrossingSettings()
    df = s.to_frame("US")
    assert df.loc["speed", "unit"] == "mph" and df.loc["speed", "value"] == pytest.approx(55.0)
    assert "<table" in s._repr_html_() and "np.float64" not in s._repr_html_()


# ------------------------------------------------------------------ issue #20: keeping up
def test_quick_changes_in_a_live_session_give_one_recompute_of_the_last(monkeypatch):
    """In a kernel (an event loop runs): five quick changes, busy at once, one recompute."""
    import asyncio
    from dlfkit.ui.panels import base
    monkeypatch.setattr(base, "_engine_ready", lambda: True)

    async def run():
        p = Wd.crossing_panel()
        w = p.widget
        n0 = p.recomputes
        for v in (56.0, 57.0, 58.0, 59.0, 60.0):
            p.controls["speed"].value = v
            await asyncio.sleep(0.02)
            assert p.busy and "dlf-busy" in w._dom_classes and "computing" in p._status.value
        assert p.recomputes == n0 and "55.0 mph" in p._div.text     # nothing computed yet
        for _ in range(100):
            await asyncio.sleep(0.05)
            if not p.busy:
                break
        assert p.recomputes == n0 + 1 and p.state["speed"] == pytest.approx(60 * MPH)
        assert "60.0 mph" in p._div.text and "up to date" in p._status.value
        p.set(speed=50 * MPH)                               # code, not a control: at once
        assert p.recomputes == n0 + 2 and "50.0 mph" in p._div.text
    asyncio.run(run())


def test_first_run_on_a_fresh_install_says_it_compiles(monkeypatch):
    """In a kernel with the engine not compiled: the panel shows at once with the compile
    message, takes changes meanwhile, and draws the latest settings when the engine is ready;
    reading a result before that waits for it."""
    import asyncio
    import threading
    from dlfkit.ui.panels import base
    done = threading.Event()

    class Compile:
        def is_alive(self):
            return not done.is_set()

        def join(self):
            done.wait(30)
    monkeypatch.setattr(base, "_engine_ready", done.is_set)
    monkeypatch.setattr(base, "prepare_engine", lambda batch=False: Compile())

    async def run():
        p = Wd.crossing_panel()
        w = p.widget
        assert p.recomputes == 0 and p.busy
        assert "compiling the engine once" in p._status.value and "compiling" in p._div.text
        p.controls["speed"].value = 50.0
        await asyncio.sleep(0.3)
        assert p.recomputes == 0 and "compiling the engine once" in p._status.value
        done.set()
        for _ in range(100):
            await asyncio.sleep(0.05)
            if not p.busy:
                break
        assert p.recomputes == 1 and "50.0 mph" in p._div.text and "dlf-busy" not in w._dom_classes
        done.clear()
        q = Wd.crossing_panel()
        threading.Timer(0.2, done.set).start()
        assert q.summary["dlf"] > 1.0 and q.recomputes == 1           # waited, then computed
    asyncio.run(run())


def test_prepare_engine_is_a_no_op_when_compiled():
    from dlfkit.simulation import engine_is_compiled
    Wd.crossing_panel()
    assert engine_is_compiled() and Wd.prepare_engine() is None


def test_crossing_panel_numbers_girders_as_an_engineer_and_says_where():
    """Issue #26 item 10: the girder control reads G1...G5 (its value the API's index from 0)
    and the summary says where the chosen girder sits across the deck."""
    from dlfkit.ui.panels import crossing_panel
    from dlfkit.ui.panels.controls import _CHOICES
    options = _CHOICES["girder"][1]
    assert options[:3] == [("whole section", -1), ("G1", 0), ("G2", 1)]
    panel = crossing_panel(bridge_type="grillage", girder=0)
    line = panel._plan_line()[0]
    assert "girder G1 of G1-G5 (-16.00 ft from the axis)" in line, line
    assert "girder 0" not in line


def test_busy_panel_dims_its_figures_and_an_emptied_box_clears_the_message():
    """Issue #26 item 16: the panel carries the CSS that dims its figures while busy; a box
    emptied after an out-of-range value clears the message and shows the value in force."""
    from dlfkit.ui.panels import crossing_panel
    from dlfkit.ui.panels.base import BUSY_CSS
    panel = crossing_panel()
    widget = panel.widget
    styles = [c for c in widget.children if "<style>" in getattr(c, "value", "")]
    assert styles and BUSY_CSS in styles[0].value and "opacity: 0.45" in BUSY_CSS
    speed = panel._controls["speed"].value
    panel._on_entry("speed", 150.0)
    assert panel.message and "outside the range" in panel.message
    panel._on_entry("speed", None)
    assert panel.message is None
    panel._on_entry("speed", "150")
    panel._entries["speed"].value = ""                  # emptied in the browser: text ""
    assert panel.message is None
    panel._entries["speed"].value = "fast"
    assert "not a number" in panel.message
    assert float(panel._entries["speed"].value) == speed


def test_bridge_panel_gives_ei_in_the_panels_units():
    """Issue #26 item 13: no SI in a US panel (EI was "1.397e+10 N m²")."""
    from dlfkit.ui.panels import bridge_panel, road_panel
    from dlfkit.units import LB_IN2
    us = bridge_panel(units="US")
    line = us._summary_lines()[0]
    assert "lb in²" in line and "N m²" not in line, line
    assert f"{us.summary['ei'] / LB_IN2:.4g} lb in²" in line
    assert "N m²" in bridge_panel(units="SI")._summary_lines()[0]
    road = road_panel()
    assert "e-6" not in " ".join(road._summary_lines())
