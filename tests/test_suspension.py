"""Fancher leaf spring: friction band, lock-up, rate independence (docs/model.md §2.5)."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dlfkit.vehicles.suspension import LeafSpring, LinearSuspension, leaf_spring_loop

SPRING = LeafSpring(rate=8.8e5, friction=3.5e3, decay_length=2.5e-3)   # ~5000 lb/in, 800 lb


def _loop(amplitude, n_cycles=3, n=4000):
    s = np.linspace(0, 2 * np.pi * n_cycles, n * n_cycles)
    d = amplitude * np.sin(s)
    return d, leaf_spring_loop(SPRING, d)


def test_large_amplitude_approaches_coulomb_band():
    X = 100 * SPRING.decay_length
    d, F = _loop(X)
    last = slice(-4000, None)                # a settled cycle
    h = F[last] - SPRING.rate * d[last]       # friction part
    assert np.max(np.abs(h)) <= SPRING.friction * (1 + 1e-12)
    # At mid-stroke the force sits on the envelopes: |h| within 1 % of F_c.
    mid = np.abs(d[last]) < 0.05 * X
    assert np.all(np.abs(np.abs(h[mid]) - SPRING.friction) < 0.01 * SPRING.friction)
    # Energy per cycle tends to the Coulomb value 4 F_c X (within 3 %: the exponential
    # approach over beta at each reversal costs ~2 beta / X).
    energy = np.trapezoid(F[last], d[last])   # work done on the spring per cycle
    assert energy == pytest.approx(4 * SPRING.friction * X, rel=0.03)


def test_small_amplitude_locks_up():
    X = 0.01 * SPRING.decay_length
    d, F = _loop(X, n_cycles=2)
    k_eff = (F.max() - F.min()) / (2 * X)
    assert k_eff == pytest.approx(SPRING.small_amplitude_stiffness, rel=0.02)
    assert SPRING.small_amplitude_stiffness == pytest.approx(8.8e5 + 3.5e3 / 2.5e-3)


def test_map_composes_exactly_for_linear_envelopes():
    # Along a monotone path the result does not depend on how finely it is stepped.
    coarse = leaf_spring_loop(SPRING, np.linspace(0, 0.01, 5))
    fine = leaf_spring_loop(SPRING, np.linspace(0, 0.01, 5001))
    assert fine[-1] == pytest.approx(coarse[-1], rel=1e-12)


@pytest.mark.parametrize("freq", [0.5, 15.0])
def test_ode_form_is_rate_independent_and_matches_map(freq):
    # The engine integrates dh/dt = |d'| (F_c sign(d') - h) / beta; solved at two rates it
    # must give the exponential map's loop (tolerance 0.1 % of F_c).
    X = 3 * SPRING.decay_length
    w = 2 * np.pi * freq
    K, fc, beta = SPRING.rate, SPRING.friction, SPRING.decay_length

    def rhs(t, y):
        dd = X * w * np.cos(w * t)
        return [(fc * dd - abs(dd) * y[0]) / beta]

    t = np.linspace(0, 2 / freq, 2001)
    sol = solve_ivp(rhs, (0, t[-1]), [0.0], t_eval=t, rtol=1e-10, atol=1e-6, max_step=t[1])
    d = X * np.sin(w * t)
    F_map = leaf_spring_loop(SPRING, d)
    F_ode = K * d + sol.y[0]
    assert np.max(np.abs(F_ode - F_map)) < 1e-3 * fc


def test_linear_suspension_and_errors():
    s = LinearSuspension(1e6, 2e3)
    assert s.small_amplitude_stiffness == 1e6
    with pytest.raises(ValueError, match="stiffness"):
        LinearSuspension(0.0)
    with pytest.raises(ValueError, match="friction"):
        LeafSpring(1e6, -1.0, 1e-3)
    with pytest.raises(ValueError, match="compression"):
        leaf_spring_loop(SPRING, [0.0, np.nan])
