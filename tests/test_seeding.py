"""dlfkit._seeding: numpy's SeedSequence and PCG64 seeding for many seeds at once, bit for bit."""

import numpy as np
import pytest

from dlfkit import _seeding, montecarlo, road

EDGE_SEEDS = [0, 1, 2, 2**31, 2**32 - 1, 2**32, 2**32 + 1, 2**63 - 1, 2**63, 2**64 - 1]


def test_available_here():
    # the self-check against numpy passes (if it failed, callers would silently be slow)
    assert _seeding.available()


def test_uniform_rows_are_a_generator_per_seed():
    seeds = EDGE_SEEDS + [int(s) for s in np.random.default_rng(5).integers(0, 2**63, 300)]
    rows = _seeding.uniform_rows(seeds, 0.0, 2.0 * np.pi, 40)
    for row, s in zip(rows, seeds):
        np.testing.assert_array_equal(row, np.random.default_rng(s).uniform(0.0, 2.0 * np.pi, 40))


@pytest.mark.parametrize("root", [0, 7, 2**32, 2**64 + 3, 2**130 + 99])
@pytest.mark.parametrize("key_length", [0, 1, 3, 6])
def test_spawned_seeds_are_seed_sequences(root, key_length):
    keys = np.random.default_rng(key_length).integers(0, 2**32, (60, key_length))
    keys[:3] = 0
    got = _seeding.spawned_seeds(root, keys)
    for v, k in zip(got, keys.tolist()):
        ss = np.random.SeedSequence(root, spawn_key=tuple(k))
        assert int(v) == int(ss.generate_state(1, np.uint64)[0])
    with pytest.raises(ValueError, match="32-bit"):
        _seeding.spawned_seeds(root, np.full((1, max(1, key_length)), 2**32))


def test_profile_seeds_of_a_batch_equal_one_by_one(monkeypatch):
    wi, pj = np.divmod(np.arange(37, 537), 20)
    one_by_one = [montecarlo._profile_seed(11, i, j) for i, j in zip(wi, pj)]
    np.testing.assert_array_equal(montecarlo._profile_seeds(11, wi, pj), one_by_one)
    # numpy's own path (taken should the self-check ever fail) gives the same
    monkeypatch.setattr(_seeding, "available", lambda: False)
    np.testing.assert_array_equal(montecarlo._profile_seeds(11, wi, pj), one_by_one)


def test_phases_with_or_without_the_shortcut(monkeypatch):
    fast = road._seeded_phases(EDGE_SEEDS, 25)
    # a numpy int or a SeedSequence among the seeds: numpy's path for all of them
    mixed = road._seeded_phases(EDGE_SEEDS + [np.int64(5), np.random.SeedSequence(3)], 25)
    np.testing.assert_array_equal(mixed[:len(EDGE_SEEDS)], fast)
    np.testing.assert_array_equal(mixed[-2], np.random.default_rng(5).uniform(0, 2 * np.pi, 25))
    monkeypatch.setattr(_seeding, "available", lambda: False)
    np.testing.assert_array_equal(road._seeded_phases(EDGE_SEEDS, 25), fast)
