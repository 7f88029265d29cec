"""The calibrated defaults against the paper's Table 5, at the tolerance the calibration reached.

docs/calibration.md (§7) ran the defaults at 150 weights x 10 profiles per truck (seed 2024):
means S2 1.232, S3 1.208, T4 1.160, T5 1.151 against the paper's 1.288, 1.249, 1.179, 1.271 -
gaps of -0.056, -0.041, -0.019, -0.120 - and SDs 0.186, 0.177, 0.123, 0.124 against 0.184,
0.168, 0.096, 0.171. The ±0.03 target is not met for the means of S2, S3 and T5 nor T5's SD;
this test holds the defaults to what was reached, so that a change that moves them away from
the paper fails. A smaller run is used
here, and its own sampling error (clustered by weight: a and n are drawn per weight) widens the
tolerance.
"""

import numpy as np
import pytest

import dlfkit
from dlfkit.data import load_table

# truck: (gap of the mean reached, gap of the SD reached) in docs/calibration.md §4
REACHED = {"S2": (0.056, 0.002), "S3": (0.041, 0.009), "T4": (0.019, 0.027),
           "T5": (0.120, 0.047)}
N_WEIGHTS, N_PROFILES, SEED = 100, 4, 31
#: The SD of a heavy-tailed sample is biased low in a smaller run, beyond what a bootstrap over
#: that run sees: T5's SD came out 0.103-0.106 at 100 x 4 (seeds 31, 32) against 0.124 at
#: 150 x 10. This allowance covers that bias.
SD_SMALL_SAMPLE_BIAS = 0.03


@pytest.fixture(scope="module")
def spectra():
    return {t: dlfkit.dlf_spectrum(t, N_WEIGHTS, N_PROFILES, seed=SEED) for t in REACHED}


def _clustered_se(spec):
    per_weight = spec.frame.groupby("weight_index")["dlf"].mean()
    return per_weight.std(ddof=1) / np.sqrt(per_weight.size)


def _bootstrap_se_sd(spec, n_boot=400):
    rng = np.random.default_rng(0)
    groups = [g["dlf"].to_numpy() for _, g in spec.frame.groupby("weight_index")]
    sds = [np.concatenate([groups[i] for i in rng.integers(len(groups), size=len(groups))])
           .std(ddof=1) for _ in range(n_boot)]
    return float(np.std(sds))


@pytest.mark.slow
@pytest.mark.parametrize("truck", list(REACHED))
def test_mean_and_sd_within_the_reached_tolerance(spectra, truck):
    paper = load_table("dlf").loc[truck]
    s = spectra[truck].summary()
    gap_mean, gap_sd = REACHED[truck]
    se = _clustered_se(spectra[truck])
    assert abs(s["mean"] - paper["mean"]) <= gap_mean + 3 * se
    assert abs(s["sd"] - paper["sd"]) <= (gap_sd + 3 * _bootstrap_se_sd(spectra[truck])
                                          + SD_SMALL_SAMPLE_BIAS)
    # Plausibility: with the defaults most crossings keep every wheel on the deck (9-22 % lift
    # a wheel in the calibration run); the literal reading lifts a wheel in 91-100 %.
    assert s["lift_off_fraction"] < (0.45 if truck == "T4" else 0.3)


@pytest.mark.slow
def test_every_mean_is_above_one_and_s2_is_highest(spectra):
    means = {t: s.summary()["mean"] for t, s in spectra.items()}
    assert all(m > 1.0 for m in means.values())
    # The paper's S2 is the highest; the defaults reproduce that (T4 lowest they do not).
    assert means["S2"] == max(means.values())
