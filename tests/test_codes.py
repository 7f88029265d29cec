"""Tests of dlfkit.codes: AASHTO Standard (Eq 1), AASHTO LRFD, OHBDC 1983 and the code table.

Every numeric assertion states its tolerance. Reference values: docs/model.md §10.1, §4.2, §10.
"""

import inspect
import math

import numpy as np
import pandas as pd
import pytest

from dlfkit import codes
from dlfkit.codes import (
    AASHTO_LRFD_IM,
    CODES,
    OHBDC_1983_BREAKPOINTS,
    aashto_lrfd_im,
    aashto_standard_impact,
    code_table,
    dynamic_factor,
    ohbdc_1983_dla,
)
from dlfkit.units import FT

EXACT = 1e-12          # pure arithmetic on exact inputs
CAP_SPAN_FT = 125.0 / 3.0   # 50/(L+125) = 0.30  <=>  L = 41.67 ft = 12.70 m

# --------------------------------------------------------------------------- AASHTO Standard


def test_eq1_at_100_ft():
    # 50 / 225 = 0.2222, tolerance 1e-4 (paper's 1.222 factor)
    assert aashto_standard_impact(100 * FT) == pytest.approx(0.2222, abs=1e-4)
    assert aashto_standard_impact(30.48) == pytest.approx(50.0 / 225.0, abs=EXACT)


def test_eq1_formula_above_cap():
    # spans above the cap boundary follow 50/(L_ft+125) exactly, tolerance 1e-12
    for L_ft in (42.0, 60.0, 100.0, 200.0, 500.0):
        assert aashto_standard_impact(L_ft * FT) == pytest.approx(50 / (L_ft + 125), abs=EXACT)
        assert aashto_standard_impact(L_ft * FT) < 0.30


def test_eq1_cap_below_boundary():
    # below 41.67 ft (12.70 m) the cap 0.30 governs, tolerance 1e-12
    for L_ft in (1.0, 10.0, 20.0, 41.0, 41.66):
        assert aashto_standard_impact(L_ft * FT) == pytest.approx(0.30, abs=EXACT)
    assert CAP_SPAN_FT * FT == pytest.approx(12.70, abs=5e-3)   # boundary in m, tol 5 mm


def test_eq1_exactly_at_boundary():
    # formula and cap meet at L = 125/3 ft: 0.30 from both sides, tolerance 1e-12
    at = aashto_standard_impact(CAP_SPAN_FT * FT)
    assert at == pytest.approx(0.30, abs=EXACT)
    assert at <= 0.30
    assert aashto_standard_impact(CAP_SPAN_FT * FT * (1 + 1e-9)) == pytest.approx(0.30, abs=1e-9)


def test_eq1_vectorized_same_shape():
    spans_ft = np.array([[10.0, CAP_SPAN_FT], [100.0, 300.0]])
    out = aashto_standard_impact(spans_ft * FT)
    assert isinstance(out, np.ndarray) and out.shape == (2, 2)
    expected = np.minimum(0.30, 50.0 / (spans_ft + 125.0))
    np.testing.assert_allclose(out, expected, rtol=0, atol=EXACT)   # tolerance 1e-12
    # a list works too, and a scalar returns a float
    assert aashto_standard_impact([30.48]).shape == (1,)
    assert isinstance(aashto_standard_impact(30.48), float)


# --------------------------------------------------------------------------- AASHTO LRFD


@pytest.mark.parametrize("state, im", [("strength", 0.33), ("service", 0.33),
                                        ("fatigue", 0.15), ("deck_joints", 0.75),
                                        ("FATIGUE", 0.15)])
def test_lrfd_values(state, im):
    assert aashto_lrfd_im(state) == pytest.approx(im, abs=EXACT)   # tolerance 1e-12


def test_lrfd_default_is_strength():
    assert aashto_lrfd_im() == pytest.approx(0.33, abs=EXACT)      # tolerance 1e-12


@pytest.mark.parametrize("bad", ["extreme", "", None, 3])
def test_lrfd_unknown_limit_state(bad):
    with pytest.raises(ValueError, match="limit_state") as err:
        aashto_lrfd_im(bad)
    for name in AASHTO_LRFD_IM:                 # the message lists the allowed names
        assert repr(name) in str(err.value)


# --------------------------------------------------------------------------- OHBDC 1983


def test_ohbdc_breakpoint_constant_is_the_recalled_curve():
    assert OHBDC_1983_BREAKPOINTS == ((1.0, 0.20), (2.5, 0.40), (4.5, 0.40), (6.0, 0.25))
    # the [R] flag is documented on the constant's module docs and the function
    assert "[R]" in codes.__doc__ and "[R]" in ohbdc_1983_dla.__doc__
    src = open(inspect.getsourcefile(ohbdc_1983_dla)).read()     # the module defining the curve
    assert "[R] EVERY value" in src


@pytest.mark.parametrize("f, dla", list(OHBDC_1983_BREAKPOINTS))
def test_ohbdc_at_breakpoints(f, dla):
    assert ohbdc_1983_dla(f) == pytest.approx(dla, abs=EXACT)       # tolerance 1e-12


@pytest.mark.parametrize("f, dla", [(1.75, 0.30), (3.5, 0.40), (5.25, 0.325)])
def test_ohbdc_ramp_midpoints(f, dla):
    # midpoints of 1-2.5 Hz ramp, plateau, 4.5-6 Hz ramp; tolerance 1e-12
    assert ohbdc_1983_dla(f) == pytest.approx(dla, abs=EXACT)


@pytest.mark.parametrize("f, dla", [(0.1, 0.20), (0.5, 0.20), (7.0, 0.25), (50.0, 0.25)])
def test_ohbdc_tails_constant(f, dla):
    assert ohbdc_1983_dla(f) == pytest.approx(dla, abs=EXACT)       # tolerance 1e-12


@pytest.mark.parametrize("f, _", list(OHBDC_1983_BREAKPOINTS))
def test_ohbdc_continuity_at_breakpoints(f, _):
    # left and right limits agree: |jump| <= 2 * max slope * eps; slope <= 0.2/1.5 per Hz
    eps = 1e-9
    left, right = ohbdc_1983_dla(f - eps), ohbdc_1983_dla(f + eps)
    assert abs(left - right) <= 1e-9
    assert abs(ohbdc_1983_dla(f) - left) <= 1e-9


def test_ohbdc_monotone_pieces():
    # non-decreasing up to 2.5 Hz, flat 2.5-4.5 Hz, non-increasing from 4.5 Hz (exact, no tol)
    rising = ohbdc_1983_dla(np.linspace(0.01, 2.5, 500))
    flat = ohbdc_1983_dla(np.linspace(2.5, 4.5, 500))
    falling = ohbdc_1983_dla(np.linspace(4.5, 20.0, 500))
    assert np.all(np.diff(rising) >= 0) and np.all(np.diff(falling) <= 0)
    np.testing.assert_allclose(flat, 0.40, rtol=0, atol=EXACT)    # tolerance 1e-12
    assert rising[-1] > rising[0] and falling[-1] < falling[0]


def test_ohbdc_vectorized_same_shape():
    f = np.array([[1.0, 1.75], [3.935, 5.25]])
    out = ohbdc_1983_dla(f)
    assert out.shape == (2, 2)
    np.testing.assert_allclose(out, [[0.20, 0.30], [0.40, 0.325]], rtol=0, atol=EXACT)


def test_ohbdc_override_breakpoints():
    bp = ((2.0, 0.8), (4.0, 0.8), (5.0, 0.4))     # an SIA-160-like reading, illustrative only
    assert ohbdc_1983_dla(1.0, breakpoints=bp) == pytest.approx(0.8, abs=EXACT)
    assert ohbdc_1983_dla(4.5, breakpoints=bp) == pytest.approx(0.6, abs=EXACT)
    assert ohbdc_1983_dla(9.0, breakpoints=bp) == pytest.approx(0.4, abs=EXACT)
    np.testing.assert_allclose(ohbdc_1983_dla(np.array([3.0, 4.5]), breakpoints=np.array(bp)),
                               [0.8, 0.6], rtol=0, atol=EXACT)   # tolerance 1e-12
    # the default is untouched afterwards
    assert ohbdc_1983_dla(4.5) == pytest.approx(0.40, abs=EXACT)


@pytest.mark.parametrize("bp", [
    ((1.0, 0.2),),                         # one point
    ((2.0, 0.2), (1.0, 0.4)),              # decreasing f
    ((1.0, 0.2), (1.0, 0.4)),              # repeated f
    ((1.0, 0.2), (2.0, -0.1)),             # negative allowance
    ((-1.0, 0.2), (2.0, 0.4)),             # negative f
    ((1.0, 0.2, 0.0), (2.0, 0.4, 0.0)),    # not pairs
    ((1.0, float("nan")), (2.0, 0.4)),     # NaN
    [1.0, 2.0],                            # 1-D
])
def test_ohbdc_bad_breakpoints(bp):
    with pytest.raises(ValueError, match="breakpoints"):
        ohbdc_1983_dla(3.0, breakpoints=bp)


# --------------------------------------------------------------------------- dispatcher and table


def test_dynamic_factor_each_code():
    # tolerance 1e-12 against the component functions
    assert dynamic_factor("aashto_standard", span=30.48) == pytest.approx(1 + 50 / 225, abs=EXACT)
    assert dynamic_factor("aashto_lrfd") == pytest.approx(1.33, abs=EXACT)
    assert dynamic_factor("aashto_lrfd", limit_state="fatigue") == pytest.approx(1.15, abs=EXACT)
    assert dynamic_factor("ohbdc_1983", frequency=3.935) == pytest.approx(1.40, abs=EXACT)
    assert dynamic_factor("OHBDC_1983", frequency=1.75,
                          breakpoints=OHBDC_1983_BREAKPOINTS) == pytest.approx(1.30, abs=EXACT)
    out = dynamic_factor("aashto_standard", span=np.array([10.0, 30.48]))
    assert out.shape == (2,)


def test_dynamic_factor_missing_input():
    with pytest.raises(ValueError, match="span"):
        dynamic_factor("aashto_standard", frequency=3.9)
    with pytest.raises(ValueError, match="frequency"):
        dynamic_factor("ohbdc_1983", span=30.48)


def test_dynamic_factor_unknown_code_and_keyword():
    with pytest.raises(ValueError, match="code") as err:
        dynamic_factor("eurocode", span=30.0)
    for name in CODES:
        assert repr(name) in str(err.value)
    with pytest.raises(TypeError, match="limit_state"):
        dynamic_factor("ohbdc_1983", frequency=3.0, limit_state="fatigue")


def test_code_table_paper_bridge():
    t = code_table(30.48, 3.935)
    assert isinstance(t, pd.DataFrame)
    assert list(t.columns) == ["code", "clause", "allowance", "factor", "source_tag"]
    assert list(t["code"]) == list(CODES)
    # the paper's bridge: 1.222, 1.33, 1.40, tolerance 1e-3
    np.testing.assert_allclose(t["factor"], [1.222, 1.33, 1.40], rtol=0, atol=1e-3)
    np.testing.assert_allclose(t["factor"] - t["allowance"], 1.0, rtol=0, atol=EXACT)
    assert list(t["source_tag"]) == ["[P]/[S]", "[S]", "[R]"]
    assert "3.8.2.1" in t["clause"][0] and "3.6.2.1-1" in t["clause"][1]


def test_code_table_with_cantieni_frequency_value():
    # f1 = 95.4 * 30.48**-0.933 = 3.9352 Hz (docs/model.md §4.2), computed here, not imported
    f1 = 95.4 * 30.48 ** -0.933
    assert f1 == pytest.approx(3.935, abs=5e-4)
    np.testing.assert_allclose(code_table(30.48, f1)["factor"], [1.222, 1.33, 1.40],
                               rtol=0, atol=1e-3)


def test_code_table_options():
    t = code_table(30.48, 3.935, limit_state="fatigue", breakpoints=((1.0, 0.5), (9.0, 0.5)))
    np.testing.assert_allclose(t["factor"], [1 + 50 / 225, 1.15, 1.5], rtol=0, atol=EXACT)


# --------------------------------------------------------------------------- bad input

BAD_NUMBERS = [0.0, -1.0, -30.48, math.nan, math.inf, -math.inf]


@pytest.mark.parametrize("bad", BAD_NUMBERS)
def test_bad_span_scalar(bad):
    with pytest.raises(ValueError, match="span"):
        aashto_standard_impact(bad)
    with pytest.raises(ValueError, match="span"):
        dynamic_factor("aashto_standard", span=bad)
    with pytest.raises(ValueError, match="span"):
        code_table(bad, 3.935)


@pytest.mark.parametrize("bad", BAD_NUMBERS)
def test_bad_frequency_scalar(bad):
    with pytest.raises(ValueError, match="frequency"):
        ohbdc_1983_dla(bad)
    with pytest.raises(ValueError, match="frequency"):
        dynamic_factor("ohbdc_1983", frequency=bad)
    with pytest.raises(ValueError, match="frequency"):
        code_table(30.48, bad)


@pytest.mark.parametrize("bad", [[30.0, 0.0], [30.0, -5.0], [30.0, math.nan], [math.inf]])
def test_bad_array_inputs(bad):
    with pytest.raises(ValueError, match="span"):
        aashto_standard_impact(np.array(bad))
    with pytest.raises(ValueError, match="frequency"):
        ohbdc_1983_dla(np.array(bad))


def test_range_stated_in_message():
    with pytest.raises(ValueError, match=r"span must be > 0 m"):
        aashto_standard_impact(-1.0)
    with pytest.raises(ValueError, match=r"frequency must be > 0 Hz"):
        ohbdc_1983_dla(np.array([1.0, 0.0]))
    with pytest.raises(ValueError, match=r"frequency .*allowed: finite and > 0 Hz"):
        ohbdc_1983_dla(np.array([1.0, math.nan]))
    with pytest.raises(ValueError, match=r"span .*allowed: finite and > 0 m"):
        aashto_standard_impact(math.nan)


def test_non_numeric_input_type_error():
    with pytest.raises(TypeError, match="span"):
        aashto_standard_impact("thirty")
    with pytest.raises(TypeError, match="frequency"):
        ohbdc_1983_dla(["a", "b"])


# --------------------------------------------------------------------------- LRFD distribution
# The published worked example (AASHTO LRFD steel girder design example: S = 8 ft, de = 2 ft,
# L = 151 ft, ts = 7.5 in, Kg = n (I + A eg^2) with n = 1.54). Its printed factors carry 4-5
# significant digits; each is checked to half a unit of its last printed digit (abs 5e-5 or 5e-4).

from dlfkit.codes import (  # noqa: E402
    LRFD_DF_RANGE,
    LRFDDistributionFactors,
    LRFDRangeWarning,
    lrfd_distribution_factors,
)
from dlfkit.units import INCH  # noqa: E402

KG_EXAMPLE_IN4 = 1.54 * (960951.2 + 977.359 * 46.587**2)
EXAMPLE = dict(girder_spacing=8 * FT, span=151 * FT, slab_thickness=7.5 * INCH,
               longitudinal_stiffness=KG_EXAMPLE_IN4 * INCH**4, overhang=2 * FT, n_girders=6)


def test_lrfd_df_published_example():
    df = lrfd_distribution_factors(**EXAMPLE)
    assert isinstance(df, LRFDDistributionFactors)
    # printed value, absolute tolerance = half a unit of its last printed digit
    assert df.interior_moment_one_lane == pytest.approx(0.4575, abs=5e-5)
    assert df.interior_moment_multi_lane == pytest.approx(0.67665, abs=5e-6)
    assert df.interior_shear_one_lane == pytest.approx(0.680, abs=5e-4)
    assert df.interior_shear_multi_lane == pytest.approx(0.8144, abs=5e-5)
    assert df.exterior_moment_multi_lane == pytest.approx(0.6697, abs=5e-5)
    assert df.exterior_shear_multi_lane == pytest.approx(0.6515, abs=5e-5)


def test_lrfd_df_formulas_exact():
    # the closed forms evaluated by hand in US units, tolerance 1e-12 (same arithmetic)
    df = lrfd_distribution_factors(**EXAMPLE)
    S, L, ts, Kg, de = 8.0, 151.0, 7.5, KG_EXAMPLE_IN4, 2.0
    stiff = (Kg / (12 * L * ts**3)) ** 0.1
    m2 = 0.075 + (S / 9.5) ** 0.6 * (S / L) ** 0.2 * stiff
    v2 = 0.2 + S / 12 - (S / 35) ** 2
    assert df.interior_moment_one_lane == pytest.approx(
        0.06 + (S / 14) ** 0.4 * (S / L) ** 0.3 * stiff, rel=EXACT)
    assert df.interior_moment_multi_lane == pytest.approx(m2, rel=EXACT)
    assert df.interior_shear_one_lane == pytest.approx(0.36 + S / 25, rel=EXACT)
    assert df.interior_shear_multi_lane == pytest.approx(v2, rel=EXACT)
    assert df.exterior_moment_multi_lane == pytest.approx((0.77 + de / 9.1) * m2, rel=EXACT)
    assert df.exterior_shear_multi_lane == pytest.approx((0.6 + de / 10) * v2, rel=EXACT)


def test_lrfd_df_lever_rule_by_hand():
    # de = 2 ft and the outer wheel 2 ft from the curb: the outer wheel stands on the exterior
    # girder (reaction 1 x 1/2 lane), the inner wheel 6 ft inboard, i.e. 2 ft from the first
    # interior girder (reaction 2/8 x 1/2 lane): R = 0.5 + 0.125 = 0.625 lanes, x 1.2 = 0.75.
    # Tolerance 1e-12.
    df = lrfd_distribution_factors(**EXAMPLE)
    assert df.exterior_moment_one_lane == pytest.approx(0.75, abs=EXACT)
    assert df.exterior_shear_one_lane == pytest.approx(0.75, abs=EXACT)
    # without the multiple presence factor the bare lever-rule reaction
    bare = lrfd_distribution_factors(**EXAMPLE, multiple_presence_one_lane=1.0)
    assert bare.exterior_moment_one_lane == pytest.approx(0.625, abs=EXACT)
    # overhang 4 ft: outer wheel 2 ft out on the cantilever (10/8 x 1/2), inner wheel 4 ft
    # inboard (4/8 x 1/2): R = 0.875, x 1.2 = 1.05
    wide = lrfd_distribution_factors(**{**EXAMPLE, "overhang": 4 * FT})
    assert wide.exterior_moment_one_lane == pytest.approx(1.2 * 0.875, abs=EXACT)
    # S = 4 ft, de = 0: inner wheel 8 ft inboard, beyond the hinge at the first interior girder,
    # carried by the next panel: only the outer wheel, 2 ft inboard, 2/4 x 1/2 = 0.25
    narrow = lrfd_distribution_factors(**{**EXAMPLE, "girder_spacing": 4 * FT,
                                          "overhang": 0.0})
    assert narrow.exterior_moment_one_lane == pytest.approx(1.2 * 0.25, abs=EXACT)


def test_lrfd_df_frame_and_governing():
    df = lrfd_distribution_factors(**EXAMPLE)
    frame = df.to_frame()
    assert list(frame.columns) == ["girder", "action", "lanes", "distribution factor [lanes]"]
    assert len(frame) == 8
    row = frame[(frame.girder == "interior") & (frame.action == "shear") & (frame.lanes == "multi")]
    assert row["distribution factor [lanes]"].item() == df.interior_shear_multi_lane
    assert df.governing("interior", "moment") == df.interior_moment_multi_lane
    assert df.governing("Exterior", "moment") == 0.75     # lever rule governs here
    assert df.governing("exterior", "shear") == 0.75
    with pytest.raises(ValueError, match="girder"):
        df.governing("middle", "moment")
    with pytest.raises(ValueError, match="action"):
        df.governing("interior", "torsion")
    with pytest.raises(Exception):                        # frozen
        df.interior_moment_one_lane = 1.0


# (parameter, value just outside the range in SI)
OUTSIDE = [
    ("girder_spacing", 3.4 * FT), ("girder_spacing", 16.1 * FT),
    ("slab_thickness", 4.4 * INCH), ("slab_thickness", 12.1 * INCH),
    ("span", 19.9 * FT), ("span", 240.5 * FT),
    ("n_girders", 3),
    ("longitudinal_stiffness", 9_999.0 * INCH**4), ("longitudinal_stiffness", 7.1e6 * INCH**4),
    ("overhang", -1.1 * FT), ("overhang", 5.6 * FT),
]


@pytest.mark.parametrize("name, value", OUTSIDE)
def test_lrfd_df_range_error_names_parameter(name, value):
    with pytest.raises(ValueError, match=name) as info:
        lrfd_distribution_factors(**{**EXAMPLE, name: value})
    msg = str(info.value)
    assert "range of applicability" in msg
    lo, hi, _, to_si, unit_si = LRFD_DF_RANGE[name]
    if unit_si != "-":
        assert f"{lo * to_si:.6g}" in msg and unit_si in msg        # the range in SI
        assert f"{value:.6g}" in msg                                # the value in SI


@pytest.mark.parametrize("name, value", OUTSIDE)
def test_lrfd_df_range_warning_when_unchecked(name, value):
    with pytest.warns(LRFDRangeWarning, match=name):
        df = lrfd_distribution_factors(**{**EXAMPLE, name: value}, check_range=False)
    assert np.isfinite(df.interior_moment_multi_lane)


def test_lrfd_df_range_edges_accepted():
    # the range ends themselves, converted to SI, are inside (closed intervals)
    for name, (lo, hi, _, to_si, _) in LRFD_DF_RANGE.items():
        for end in (lo, hi):
            if end is not None:
                v = int(end) if name == "n_girders" else end * to_si
                lrfd_distribution_factors(**{**EXAMPLE, name: v})


@pytest.mark.parametrize("name", ["girder_spacing", "span", "slab_thickness",
                                  "longitudinal_stiffness", "overhang", "wheel_from_curb",
                                  "track_width", "multiple_presence_one_lane"])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_lrfd_df_non_finite(name, bad):
    with pytest.raises(ValueError, match=name):
        lrfd_distribution_factors(**{**EXAMPLE, name: bad})
    with pytest.raises(ValueError, match=name):
        lrfd_distribution_factors(**{**EXAMPLE, name: bad}, check_range=False)


@pytest.mark.parametrize("name, bad", [("girder_spacing", 0.0), ("span", -1.0),
                                       ("slab_thickness", 0.0), ("longitudinal_stiffness", -1.0),
                                       ("n_girders", 1), ("wheel_from_curb", -0.1),
                                       ("track_width", 0.0)])
def test_lrfd_df_impossible_inputs_always_error(name, bad):
    with pytest.raises(ValueError, match=name):
        lrfd_distribution_factors(**{**EXAMPLE, name: bad}, check_range=False)


def test_lrfd_df_type_errors():
    with pytest.raises(TypeError, match="n_girders"):
        lrfd_distribution_factors(**{**EXAMPLE, "n_girders": 4.5})
    with pytest.raises(TypeError, match="span"):
        lrfd_distribution_factors(**{**EXAMPLE, "span": "46"})
    with pytest.raises(TypeError, match="check_range"):
        lrfd_distribution_factors(**EXAMPLE, check_range="no")
