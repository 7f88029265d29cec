"""dlfkit.ui.plotting: the data in each figure's ColumnDataSource equal the inputs, probability paper
is a proper normal-quantile axis, log axes are log, units reach axis labels and hover tooltips."""

import numpy as np
import pandas as pd
import pytest
from bokeh.embed import file_html
from bokeh.layouts import column
from bokeh.models import FactorRange, FixedTicker, HoverTool, LinearScale, LogAxis, LogScale
from bokeh.resources import INLINE
from scipy import stats

from dlfkit.ui import plotting as P


def _tooltips(fig):
    return [t for t in fig.tools if isinstance(t, HoverTool)][0].tooltips


def test_line_figure_source_equals_inputs_and_labels_carry_units():
    x = np.linspace(0.0, 3.0, 7)
    fig = P.line_figure(x, {"a": x**2, "b": -x}, legend={"a": "square"}, x_label="time",
                        x_unit="s", y_label="force", y_unit="kN", title="t")
    src = P.source_of(fig)
    np.testing.assert_array_equal(src.data["x"], x)
    np.testing.assert_array_equal(src.data["a"], x**2)
    np.testing.assert_array_equal(src.data["b"], -x)
    assert fig.xaxis.axis_label == "time [s]" and fig.yaxis.axis_label == "force [kN]"
    tips = dict(_tooltips(fig))
    assert tips["time [s]"] == "@x{0.000}" and tips["square [kN]"] == "@{a}{0.000}"
    assert fig.width == P.FIG_WIDTH and fig.height == P.FIG_HEIGHT
    assert isinstance(fig.x_scale, LinearScale) and isinstance(fig.y_scale, LinearScale)


def test_set_units_relabels_axes_and_tooltips():
    fig = P.deflection_figure([0.0, 1.0], [0.1, 0.2], [0.1, 0.1], length_unit="ft",
                              deflection_unit="in")
    P.set_units(fig, x_unit="m", y_unit="mm")
    assert fig.xaxis.axis_label == "front axle position [m]"
    assert fig.yaxis.axis_label == "midspan deflection (down) [mm]"
    names = [n for n, _ in _tooltips(fig)]
    assert "front axle position [m]" in names and "dynamic [mm]" in names
    assert len([t for t in fig.tools if isinstance(t, HoverTool)]) == 1


def test_deflection_figure_columns():
    pos, dyn, sta = np.arange(5.0), np.arange(5.0) * 2, np.arange(5.0) * 1.5
    src = P.source_of(P.deflection_figure(pos, dyn, sta))
    assert src.name == "deflection"
    for k, v in {"x": pos, "dynamic": dyn, "static": sta}.items():
        np.testing.assert_array_equal(src.data[k], v)


def test_line_figure_rejects_mismatched_series():
    with pytest.raises(ValueError, match="series 'a' has 2 points"):
        P.line_figure([1, 2, 3], {"a": [1, 2]})
    with pytest.raises(ValueError, match="may not be called 'x'"):
        P.line_figure([1, 2], {"x": [1, 2]})


def test_multi_line_figure_and_errors():
    xs = [np.arange(3.0), np.arange(4.0)]
    ys = [np.ones(3), np.zeros(4)]
    fig = P.multi_line_figure(xs, ys, ["one", "two"], x_unit="s", y_unit="kN")
    src = P.source_of(fig)
    assert src.data["label"] == ["one", "two"]
    for a, b in zip(src.data["ys"], ys):
        np.testing.assert_array_equal(a, b)
    assert src.data["color"] == list(P.PALETTE[:2])
    with pytest.raises(ValueError, match="equal lengths"):
        P.multi_line_data(xs, ys, ["one"])
    with pytest.raises(ValueError, match="curve 1"):
        P.multi_line_data(xs, [np.ones(3), np.ones(3)], ["a", "b"])


def test_psd_figure_is_log_log_and_keeps_positive_points():
    g = np.array([0.0, 0.05, 0.1, 1.0, 2.0])
    s = np.array([1.0, 2e-3, 1e-3, 0.0, 1e-6])
    fig = P.psd_figure(g, s, [0.05, 3.0], [1e-3, 1e-7])
    assert isinstance(fig.x_scale, LogScale) and isinstance(fig.y_scale, LogScale)
    assert isinstance(fig.xaxis[0], LogAxis) and isinstance(fig.yaxis[0], LogAxis)
    est = P.source_of(fig, "estimate")
    np.testing.assert_array_equal(est.data["x"], [0.05, 0.1, 2.0])
    np.testing.assert_array_equal(est.data["psd"], [2e-3, 1e-3, 1e-6])
    tgt = P.source_of(fig, "target")
    np.testing.assert_array_equal(tgt.data["psd"], [1e-3, 1e-7])
    with pytest.raises(KeyError):
        P.source_of(fig, "nothing")


def test_plotting_positions():
    np.testing.assert_allclose(P.plotting_positions(4), [0.125, 0.375, 0.625, 0.875])
    np.testing.assert_allclose(P.plotting_positions(3, "weibull"), [0.25, 0.5, 0.75])
    with pytest.raises(ValueError):
        P.plotting_positions(0)
    with pytest.raises(ValueError):
        P.plotting_positions(3, "gringorten")


def test_probability_paper_z_is_normal_quantile_of_plotting_positions():
    rng = np.random.default_rng(3)
    a, b = rng.normal(1.2, 0.1, 50), rng.normal(1.3, 0.2, 20)
    fig = P.probability_paper_figure({"S2": a, "T5": b})
    d = P.source_of(fig, "points").data
    np.testing.assert_array_equal(d["value"][:50], np.sort(a))
    np.testing.assert_array_equal(d["value"][50:], np.sort(b))
    np.testing.assert_allclose(d["z"][:50], stats.norm.ppf((np.arange(1, 51) - 0.5) / 50),
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(d["z"][50:], stats.norm.ppf(P.plotting_positions(20)),
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(d["probability"][50:], P.plotting_positions(20))
    assert d["series"][:50] == ["S2"] * 50 and d["series"][50:] == ["T5"] * 20
    # A proper probability axis: ticks at z = Phi^-1(p), labelled with p in percent.
    ticker = fig.yaxis[0].ticker
    assert isinstance(ticker, FixedTicker)
    expected = stats.norm.ppf(np.array(P.PROBABILITY_TICKS_PERCENT) / 100)
    np.testing.assert_allclose(ticker.ticks, expected)
    labels = fig.yaxis[0].major_label_overrides
    assert [labels[z] for z in ticker.ticks] == ["0.1", "1", "5", "10", "25", "50", "75", "90",
                                                 "95", "99", "99.9"]
    assert fig.y_range.start < expected[0] and fig.y_range.end > expected[-1]


def test_probability_paper_matches_montecarlo_and_takes_frames():
    mc = pytest.importorskip("dlfkit.montecarlo")
    values = np.random.default_rng(1).normal(1.2, 0.15, 30)
    ref = mc.probability_paper(values)
    d = P.probability_paper_data({"x": values})
    np.testing.assert_allclose(d["z"], ref["z"])
    np.testing.assert_allclose(d["probability"], ref["probability"])
    # A frame with its own positions (a traffic mixture) is plotted as given.
    frame = pd.DataFrame({"dlf": [1.3, 1.1], "probability": [0.9, 0.2]})
    frame["z"] = stats.norm.ppf(frame["probability"])
    d = P.probability_paper_data({"mix": frame})
    np.testing.assert_array_equal(d["value"], [1.1, 1.3])
    np.testing.assert_allclose(d["z"], stats.norm.ppf([0.2, 0.9]))
    with pytest.raises(ValueError, match="empty"):
        P.probability_paper_data({"e": []})
    with pytest.raises(ValueError, match="NaN"):
        P.probability_paper_data({"e": [1.0, np.nan]})


def test_mode_shape_figure():
    x = np.linspace(0, 10, 11)
    shapes = np.sin(np.outer([1, 2], np.pi * x / 10))
    fig = P.mode_shape_figure(x, shapes, [3.9, 15.7], length_unit="ft")
    d = P.source_of(fig, "modes").data
    np.testing.assert_array_equal(d["ys"][1], shapes[1])
    np.testing.assert_array_equal(d["xs"][0], x)
    assert d["label"] == ["mode 1: 3.90 Hz", "mode 2: 15.70 Hz"]
    assert fig.xaxis.axis_label == "position [ft]"
    with pytest.raises(ValueError, match="shapes must have shape"):
        P.mode_shape_figure(x, shapes[:, :5], [1, 2])


def test_hysteresis_figure():
    d = np.sin(np.linspace(0, 2 * np.pi, 50))
    fig = P.hysteresis_figure([d], [3 * d], ["loop"], compression_unit="in", force_unit="kips")
    src = P.source_of(fig, "hysteresis")
    np.testing.assert_array_equal(src.data["xs"][0], d)
    np.testing.assert_array_equal(src.data["ys"][0], 3 * d)
    assert fig.xaxis.axis_label == "compression [in]"
    assert fig.yaxis.axis_label == "spring force increment [kips]"


def test_band_and_category_figures():
    fig = P.band_figure([30, 50], [1.2, 1.3], [0.1, 0.2], x_label="speed", x_unit="mph")
    d = P.source_of(fig, "band").data
    np.testing.assert_allclose(d["lower"], [1.1, 1.1])
    np.testing.assert_allclose(d["upper"], [1.3, 1.5])
    np.testing.assert_array_equal(d["x"], [30, 50])
    fig = P.category_figure(["A", "B", "C"], [1.0, 1.1, 1.4], [0.0, 0.1, 0.2])
    assert isinstance(fig.x_range, FactorRange) and list(fig.x_range.factors) == ["A", "B", "C"]
    d = P.source_of(fig, "categories").data
    assert d["x"] == ["A", "B", "C"]
    np.testing.assert_allclose(d["upper"], [1.0, 1.2, 1.6])


def test_add_points():
    fig = P.line_figure([1.0, 2.0], {"y": [0.2, 0.4]})
    P.add_points(fig, 3.935, 0.27, "simulated", name="sim")
    src = P.source_of(fig, "sim")
    np.testing.assert_array_equal(src.data["x"], [3.935])
    np.testing.assert_array_equal(src.data["y"], [0.27])


def test_figures_render_to_standalone_html_offline():
    figs = [P.line_figure([0, 1], {"y": [0, 1]}), P.psd_figure([0.1, 1], [1, 0.1]),
            P.probability_paper_figure({"a": [1.0, 1.1, 1.3]}),
            P.band_figure([1, 2], [1, 2], [0, 0]), P.category_figure(["a"], [1], [0])]
    html = file_html(column(*figs), INLINE, "test")
    assert "cdn.bokeh.org" not in html and "Bokeh" in html


# ------------------------------------------------------------------ issue #12: reading figures
def _every_builder():
    import numpy as np
    x = np.linspace(0.0, 1.0, 11)
    yield P.line_figure(x, {"a": x, "b": 2 * x}, legend_location="top_left")
    yield P.deflection_figure(x, x, x)
    yield P.multi_line_figure([x, x], [x, -x], ["one", "two"])
    yield P.psd_figure(x[1:], x[1:], x[1:], x[1:])
    yield P.mode_shape_figure(x, np.ones((2, x.size)), [1.0, 4.0])
    yield P.hysteresis_figure([x], [x], ["loop"])
    yield P.probability_paper_figure({"s": np.arange(10.0)})
    yield P.band_figure(x, x, 0.1 * x)
    yield P.category_figure(["A", "B"], [1.0, 1.1], [0.1, 0.1])
    yield P.add_points(P.line_figure(x, {"a": x}), [0.5], [0.5], "points", labels=["T5"])


def test_every_legend_sits_outside_the_frame_and_hides_on_click():
    from bokeh.models import Legend
    for fig in _every_builder():
        assert not P.legend_inside(fig), fig.title.text
        legends = fig.legend
        assert legends, fig.title.text
        for lg in legends:
            assert isinstance(lg, Legend) and lg.click_policy == "hide"
            assert lg in fig.right or lg in fig.below
        assert fig.sizing_mode == "stretch_width" and fig.min_width <= fig.max_width


def test_finish_figure_below_and_bad_place():
    fig = P.finish_figure(P.line_figure([0, 1], {"a": [0, 1]}), "below")
    assert fig.legend[0] in fig.below and fig.legend[0].orientation == "horizontal"
    with pytest.raises(ValueError):
        P.finish_figure(fig, "inside")


def test_psd_range_is_the_band_plus_a_decade():
    import numpy as np
    g = np.geomspace(1e-4, 50.0, 400)
    S = 1e-6 * g ** -2.0
    S[g > 3.0] = 1e-30                        # round-off beyond the band
    band_g = np.geomspace(0.05, 3.0, 50)
    fig = P.psd_figure(g, S, band_g, 1e-6 * band_g ** -2.0)
    # a decade below the band; above it the window ends where the estimate drops to round-off
    assert fig.x_range.start == pytest.approx(0.005)
    assert fig.x_range.end == pytest.approx(3.0)            # the band's top: the drop follows
    decades = np.log10(fig.y_range.end / fig.y_range.start)
    assert decades < 8, decades               # not the 24 decades of the raw estimate
    assert fig.y_range.start <= 1e-6 * 3.0 ** -2 and fig.y_range.end >= 1e-6 * 0.05 ** -2
    smooth = P.psd_figure(g, 1e-6 * g ** -2.0, band_g, 1e-6 * band_g ** -2.0)
    # no cliff: the window goes on past the band until the curve falls a decade below it
    assert 6.0 < smooth.x_range.end < 30.0
    assert smooth.y_range.start <= 1e-6 * smooth.x_range.end ** -2.0


def test_psd_estimate_and_target_stay_inside_the_frame():
    """Notebook 02's figure (issue #20): a generated profile's estimate, whose band edge drops
    from 1e-4 to 1e-14 within a few bins, does not run out of the frame."""
    import numpy as np
    import dlfkit
    a = 1.8e-6
    prof = dlfkit.RoadProfile.from_psd(a, 1.92, start=0.0, end=400.0, method="fft",
                                       n_profiles=4, seed=1)
    gamma, S = dlfkit.road.psd_estimate(prof)
    g_t = np.geomspace(0.05, 3.0, 200)
    fig = P.psd_figure(gamma, S / 1e-4, g_t, a * g_t ** -1.92 / 1e-4)
    x0, x1, y0, y1 = fig.x_range.start, fig.x_range.end, fig.y_range.start, fig.y_range.end
    assert x0 <= 0.05 and x1 >= 3.0                       # the whole band shows
    for name in ("estimate", "target"):
        d = P.source_of(fig, name).data
        x, y = np.asarray(d["x"]), np.asarray(d["psd"])
        shown = (x >= x0) & (x <= x1)
        assert shown.sum() > 10, name
        assert y[shown].min() >= y0 and y[shown].max() <= y1, (name, y[shown].min(), y0)
    assert np.log10(y1 / y0) < 6                           # and the band is not a strip


def test_probability_paper_shows_the_largest_sample():
    import numpy as np
    from scipy import stats
    fig = P.probability_paper_figure({"big": np.arange(5000.0)})
    z_max = stats.norm.ppf((5000 - 0.5) / 5000)
    assert z_max > stats.norm.ppf(0.999)      # beyond the old 99.9 % clip
    assert fig.y_range.end > z_max and fig.y_range.start < -z_max


def test_add_points_labels():
    fig = P.add_points(P.line_figure([0, 1], {"a": [0, 1]}), [1, 1], [0.2, 0.3], "sim",
                       labels=["S2", "T5"])
    from bokeh.models import LabelSet
    assert any(isinstance(r, LabelSet) for r in fig.center)
    assert list(P.source_of(fig, "sim").data["text"]) == ["S2", "T5"]
    with pytest.raises(ValueError):
        P.add_points(fig, [1], [1], "x", labels=["a", "b"])


def test_format_number():
    assert P.format_number(0.012) == "0.012"
    assert P.format_number(3.93518) == "3.935"
    assert P.format_number(197545.52) == "197,546"
    assert P.format_number(1.0) == "1"
    assert P.format_number(float("nan")) == "–"
    assert P.format_number(2.4e-6) == "2.4e-06"


def test_multi_line_legend_entry_hides_its_own_curve():
    import numpy as np
    x = np.linspace(0, 1, 5)
    fig = P.multi_line_figure([x, x, x], [x, 2 * x, 3 * x], ["front", "drive", "trailer"])
    items = fig.legend[0].items
    assert [it.label.value for it in items] == ["front", "drive", "trailer"]
    assert all(len(it.renderers) == 1 for it in items)
    assert len({id(it.renderers[0]) for it in items}) == 3          # one curve each
    assert [list(it.renderers[0].view.filter.indices) for it in items] == [[0], [1], [2]]
    P.set_multi_line(fig, P.multi_line_data([x, x], [x, -x], ["front", "rear"]))
    assert [it.label.value for it in fig.legend[0].items] == ["front", "rear"]
    assert len([r for r in fig.renderers if r.name.startswith("curve-")]) == 2
    P.set_multi_line(fig, P.multi_line_data([x] * 4, [x] * 4, list("abcd")))
    assert len(fig.legend[0].items) == 4 and not P.legend_inside(fig)
    empty = P.multi_line_figure([], [], [])
    assert P.source_of(empty).data["xs"] == [] and not empty.legend
    P.set_multi_line(empty, P.multi_line_data([x], [x], ["one"]))
    assert len(empty.legend) == 1 and not P.legend_inside(empty)


def test_paper_table5_on_probability_paper():
    """Fig 9 with the paper's values (issue #20): Table 5's mean at z = 0 and mean ∓ SD at
    z = ∓1 per truck, in the truck's colour, one legend entry "paper"."""
    import numpy as np
    from dlfkit.data import load_table
    rng = np.random.default_rng(1)
    fig = P.probability_paper_figure({t: 1.2 + 0.1 * rng.standard_normal(50)
                                      for t in ("S2", "S3", "T4", "T5")})
    paper = load_table("dlf")
    P.add_normal_points(fig, paper, label="paper (Table 5)")
    d = P.source_of(fig, "paper (Table 5)").data
    t5 = [i for i, s in enumerate(d["series"]) if s == "T5"]
    np.testing.assert_allclose(np.asarray(d["x"])[t5], [1.271 - 0.171, 1.271, 1.271 + 0.171])
    np.testing.assert_allclose(np.asarray(d["z"])[t5], [-1, 0, 1])
    points = P.source_of(fig, "points").data
    t5_color = points["color"][list(points["series"]).index("T5")]
    assert {d["color"][i] for i in t5} == {t5_color}
    labels = [getattr(it.label, "value", None) for lg in fig.legend for it in lg.items]
    assert labels.count("paper (Table 5)") == 1
    from bokeh.models import DataRange1d                # inside the frame: x follows all data
    assert isinstance(fig.x_range, DataRange1d) and not fig.x_range.renderers
    assert fig.y_range.start < -1 and fig.y_range.end > 1


# ------------------------------------------------------------------------------ issue #26
def test_girder_labels_count_from_one():
    from dlfkit.ui.girder_plots import girder_label
    assert [girder_label(g) for g in range(5)] == ["G1", "G2", "G3", "G4", "G5"]
    with pytest.raises(ValueError, match=r"girder = -1"):
        girder_label(-1)


def test_flagged_figure_fades_small_shares_and_fits_the_axis():
    """Issue #26 item 7: a far girder's DLF of 5.1 no longer sets the axis; it is drawn faded
    and dashed under the small-share legend entry."""
    from bokeh.models import Legend, Range1d
    from dlfkit.ui import girder_plots as GP
    x = np.array([-10.0, 0.0, 10.0])
    values = {"G1": np.array([1.10, 1.15, 1.20]), "G5": np.array([5.1, 1.30, 1.25])}
    small = {"G1": np.array([False, False, False]), "G5": np.array([True, False, False])}
    fig = GP.flagged_figure(x, values, small, reference=np.array([1.12, 1.13, 1.14]),
                            reference_label="section", title="t", x_label="y", y_label="DLF")
    assert isinstance(fig.y_range, Range1d)
    assert fig.y_range.end < 1.5 and fig.y_range.start > 1.0, (fig.y_range.start,
                                                                fig.y_range.end)
    shown = P.source_of(fig, "lines").data["G5"]
    assert np.isnan(shown[0]) and shown[1] == pytest.approx(1.30)
    faded = P.source_of(fig, "small_static").data["G5"]
    assert faded[0] == pytest.approx(5.1) and faded[1] == pytest.approx(1.30)  # joins solid
    labels = [it.label["value"] for lg in fig.select(type=Legend) for it in lg.items]
    assert GP.SMALL_LABEL in labels and "section" in labels
    dashed = [r for r in fig.renderers if getattr(r.glyph, "line_dash", None) == [6]
              or getattr(r.glyph, "line_dash", None) == "dashed"]
    assert dashed and all(r.glyph.line_alpha == GP.FADED_ALPHA for r in dashed)
    with pytest.raises(ValueError, match=r"small\['G1'\] has shape"):
        GP.flagged_figure(x, values, {"G1": [True], "G5": small["G5"]})


def test_fade_small_samples_on_probability_paper():
    from dlfkit.ui import girder_plots as GP
    rng = np.random.default_rng(1)
    fig = P.probability_paper_figure({"G1": 1.1 + 0.05 * rng.standard_normal(20),
                                      "G5": 3.0 + 1.0 * rng.standard_normal(20)})
    GP.fade_small_samples(fig, ["G5"])
    data = P.source_of(fig, "points").data
    assert set(data["series"]) == {"G1", "G5 (small static share, faded)"}
    assert fig.x_range.end < 1.5                       # fitted to G1
    assert min(data["alpha"]) < max(data["alpha"])


def test_deck_mode_maps_share_one_frame_at_least_200_px_high():
    """Issue #26 item 9: every map 200 px high or more, one frame size (one scale)."""
    from bokeh.models import Plot
    from dlfkit.ui.plan import MIN_FRAME_HEIGHT, deck_modes_figure
    x, y = np.linspace(0, 100, 11), np.linspace(-16, 16, 5)
    grid = deck_modes_figure(x, y, np.zeros((4, 5, 11)), [3.9, 4.2, 15.7, 16.0],
                             length_unit="ft")
    plots = list(grid.select({"type": Plot}))
    assert len(plots) == 4
    assert {p.frame_height for p in plots} == {200} and MIN_FRAME_HEIGHT == 200
    assert len({p.frame_width for p in plots}) == 1
    with pytest.raises(ValueError, match=r"height = 80 px"):
        deck_modes_figure(x, y, np.zeros((1, 5, 11)), [3.9], height=80)


# ------------------------------------------------- issue #26 item 16: log axes an engineer reads
def _log_axis(axis, grid, lo, hi):
    """The visible major ticks, their labels and the minor ticks of a log axis in [lo, hi]."""
    ticker = axis.ticker
    assert isinstance(ticker, FixedTicker), type(ticker).__name__   # not bokeh's LogTicker
    assert grid.ticker is ticker                                   # grid lines on the ticks
    major = [t for t in ticker.ticks if lo <= t <= hi]
    minor = [t for t in ticker.minor_ticks if lo <= t <= hi]
    return major, [axis.major_label_overrides[t] for t in major], minor


def test_psd_figure_log_axes_are_labelled_1_2_5_per_decade_in_plain_numbers():
    """Notebook 02's PSD window (0.005 to 3 c/m, 4.5 decades of PSD): the frequency axis reads
    0.005, 0.01, 0.02, 0.05, ... 2 (bokeh's LogTicker gave three labels 10^-2, 10^-1, 10^0, or
    linear ticks 0.05, 0.1, 0.15, ... bunched at one end under two decades); the PSD axis one
    label a decade, plain numbers; minor ticks at 1-9 x 10^k."""
    g = np.geomspace(1e-4, 50.0, 400)
    S = 0.016 * g ** -1.92
    S[g > 3.0] = 1e-30                    # a generated profile's estimate ends at its band
    band = np.geomspace(0.05, 3.0, 200)
    fig = P.psd_figure(g, S, band, 0.016 * band ** -1.92)
    x0, x1 = fig.x_range.start, fig.x_range.end
    assert (x0, x1) == pytest.approx((0.005, 3.0), rel=1e-12)
    major, labels, minor = _log_axis(fig.xaxis[0], fig.xgrid[0], x0, x1)
    assert labels == ["0.005", "0.01", "0.02", "0.05", "0.1", "0.2", "0.5", "1", "2"]
    np.testing.assert_allclose(major, [float(s) for s in labels], rtol=1e-15)
    assert 0.03 in minor and 0.3 in minor and 0.1 not in minor
    y0, y1 = fig.y_range.start, fig.y_range.end
    major, labels, minor = _log_axis(fig.yaxis[0], fig.ygrid[0], y0, y1)
    assert np.log10(y1 / y0) > 3.5                         # decades only: no crowding
    assert (y0, y1) == pytest.approx((9.705e-4, 835.1), rel=1e-3)       # 5.9 decades
    assert labels == ["0.001", "0.01", "0.1", "1", "10", "100"]
    assert all(np.log10(t) == pytest.approx(round(np.log10(t)), abs=1e-12) for t in major)
    assert len(minor) >= 8 * (len(major) - 1)
    # a wider band, 0.0005 to 3 c/m in the window (3.8 decades): one plain label a decade
    wide = np.geomspace(0.005, 3.0, 200)
    fig = P.psd_figure(g, S, wide, 0.016 * wide ** -1.92)
    x0, x1 = fig.x_range.start, fig.x_range.end
    assert (x0, x1) == pytest.approx((0.0005, 3.0), rel=1e-12)
    major, labels, minor = _log_axis(fig.xaxis[0], fig.xgrid[0], x0, x1)
    assert labels == ["0.001", "0.01", "0.1", "1"] and 0.02 in minor and 0.05 in minor


def test_log_ticks_under_a_decade_and_over_ten_decades():
    # 0.05 to 0.5 (a road panel's band): 1-2-5 where bokeh put linear ticks
    major, minor, labels = P.log_ticks(0.05, 0.5)
    shown = [labels[t] for t in major if 0.05 <= t <= 0.5]
    assert shown == ["0.05", "0.1", "0.2", "0.5"]
    # too narrow for 1-2-5: every mantissa is a major tick
    major, minor, labels = P.log_ticks(0.06, 0.095)
    assert [labels[t] for t in major if 0.06 <= t <= 0.095] == ["0.06", "0.07", "0.08", "0.09"]
    # 24 decades of a raw estimate: every third decade, powers of ten beyond 1e-4 to 1e5
    major, minor, labels = P.log_ticks(1e-20, 1e4)
    shown = [labels[t] for t in major if 1e-20 <= t <= 1e4]
    assert 5 <= len(shown) <= 9 and "10⁻¹⁸" in shown and "1" in shown
    assert P.log_tick_label(2e-6) == "2×10⁻⁶" and P.log_tick_label(3e5) == "3×10⁵"
    assert P.log_tick_label(0.0005) == "0.0005" and P.log_tick_label(20000.0) == "20000"
    for bad in [(0.0, 1.0), (2.0, 1.0), (1.0, float("inf")), (-1.0, 1.0)]:
        with pytest.raises(ValueError, match=r"lo, hi must be finite and 0 < lo < hi"):
            P.log_ticks(*bad)
    with pytest.raises(ValueError, match=r"value must be finite and > 0, got -1"):
        P.log_tick_label(-1.0)


def test_road_panel_psd_ticks_follow_its_band():
    """The live road panel sets its PSD window on every update: the ticks follow it."""
    from dlfkit.ui.panels import road_panel
    p = road_panel()
    fig = p.figures["psd"]
    x0, x1 = fig.x_range.start, fig.x_range.end
    major, labels, _ = _log_axis(fig.xaxis[0], fig.xgrid[0], x0, x1)
    assert len(labels) >= 4 and all("^" not in s and "e-" not in s for s in labels)
