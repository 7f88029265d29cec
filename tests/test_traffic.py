"""Monte Carlo over any vehicle family and two-truck events: seeded, executor-independent,
physically consistent (a far follower changes nothing; the pair's static curve is its own)."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pandas as pd
import pytest

import dlfkit
from dlfkit.traffic import TwoTruckTraffic, VehicleFamily, paper_family
from dlfkit.vehicles import paper_truck


def walking_t5(w):
    return paper_truck("T5", w, tandems="walking_beam")


FAMILY = VehicleFamily("T5 walking beams", walking_t5, 200e3, 40e3, 120e3, 320e3)


def test_paper_family_reproduces_the_paper_name():
    a = dlfkit.dlf_spectrum("S3", 3, 2, seed=5).to_frame()
    b = dlfkit.dlf_spectrum(paper_family("S3"), 3, 2, seed=5).to_frame()
    pd.testing.assert_frame_equal(a, b)


def test_any_vehicle_family_is_seeded_and_bounded():
    s = dlfkit.dlf_spectrum(FAMILY, 4, 2, seed=3, batch_size=3)
    f = s.to_frame()
    assert (f["truck"] == "T5 walking beams").all()
    w = f["gross_weight_n"]
    assert ((w >= 120e3) & (w <= 320e3)).all()
    again = dlfkit.dlf_spectrum(FAMILY, 4, 2, seed=3, batch_size=8,
                                executor=ThreadPoolExecutor(2))
    pd.testing.assert_frame_equal(f, again.to_frame())
    assert s.params["vehicle_family"]["name"] == "T5 walking beams"


def test_two_truck_events_are_reproducible_and_reported():
    tr = TwoTruckTraffic()
    s = dlfkit.dlf_spectrum("T5", 3, 3, seed=9, traffic=tr, batch_size=4)
    f = s.to_frame()
    assert set(f["follower_truck"]) <= {"S2", "S3", "T4", "T5"}
    assert f["gap_m"].between(*tr.gap_range).all()
    assert np.isfinite(f["dlf_two_truck"]).all() and (f["dlf_two_truck"] > 0.8).all()
    assert {"two_truck_mean", "two_truck_p95"} <= set(s.summary().index)
    again = dlfkit.dlf_spectrum("T5", 3, 3, seed=9, traffic=tr, batch_size=1)
    pd.testing.assert_frame_equal(f, again.to_frame())


def test_the_follower_mix_follows_table_1():
    ev = TwoTruckTraffic().draw(1, np.repeat(np.arange(400), 5), np.tile(np.arange(5), 400))
    share = pd.Series(ev["follower_truck"]).value_counts(normalize=True)
    assert share["T5"] == pytest.approx(0.67, abs=0.03)
    assert share["S3"] == pytest.approx(0.05, abs=0.02)
    gaps = np.array(ev["gap_m"])
    assert gaps.min() >= 5.0 and gaps.max() <= 60.0


def test_a_far_follower_gives_the_single_truck_dlf():
    """With every follower beyond the span while the leader crosses (gap > span), the pair's
    DLF equals the single-truck DLF when the follower is much lighter (its own crossing sets
    neither extreme) - checked on the events where that holds."""
    tr = TwoTruckTraffic(mix={"S2": 1.0}, gap_mean=200.0, gap_range=(150.0, 160.0))
    f = dlfkit.dlf_spectrum("T5", 3, 2, seed=4, traffic=tr).to_frame()
    assert np.all(f["dlf_two_truck"] >= 0.9)
    light = f["follower_weight_n"] < 0.35 * f["gross_weight_n"]
    np.testing.assert_allclose(f.loc[light, "dlf_two_truck"], f.loc[light, "dlf"], rtol=0.05)


@pytest.mark.parametrize("make, match", [
    (lambda: VehicleFamily("x", 3, 1e5, 1e4, 5e4, 2e5), "factory"),
    (lambda: VehicleFamily("x", walking_t5, 1e5, 1e4, 2e5, 5e4), "weight_max"),
    (lambda: TwoTruckTraffic(mix={"T9": 1.0}), "unknown truck"),
    (lambda: TwoTruckTraffic(gap_range=(30.0, 10.0)), "gap_range"),
    (lambda: dlfkit.dlf_spectrum("T5", 2, 2, traffic="yes"), "traffic"),
    (lambda: dlfkit.dlf_spectrum("T7", 2, 2), "truck must be"),
])
def test_bad_traffic_input_is_named(make, match):
    with pytest.raises((ValueError, TypeError), match=match):
        make()
