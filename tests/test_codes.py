"""Tests of dlfkit.codes: AASHTO Standard (Eq 1), AASHTO LRFD, OHBDC 1983 and the code table.

Every numeric assertion states its tolerance. Reference values: docs/model.md §10.1, §4.2, §10.
"""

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
    src = open(codes.__file__).read()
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
