"""Shared fixtures. BLAS threads are pinned to one: the engine parallelizes over crossings and
many tiny matrix operations only thrash when BLAS spreads them over cores (pycba does the same)."""

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import dlfkit  # noqa: E402


@pytest.fixture(scope="session")
def paper_bridge():
    """The paper's 100-ft bridge with the default number of modes."""
    return dlfkit.Bridge.paper_example()


@pytest.fixture(scope="session")
def rough_profile():
    """A deterministic good deck (IRI 2.3 m/km, a = 0.002 cm^2/(c/m), n = 1.92, one-sided),
    x in [-80, 80] m: rough enough to excite every mode, mild enough that the paper's S2 keeps
    its wheels on the deck."""
    return dlfkit.RoadProfile.from_psd(0.002e-4, 1.92, start=-80.0, end=80.0, dx=0.02,
                                       convention="one-sided", seed=7)


@pytest.fixture(scope="session")
def severe_profile():
    """Table 4's mean spectrum read literally (paper amplitudes sqrt(4 S dg)), IRI ~7 m/km."""
    return dlfkit.RoadProfile.from_psd(0.0098e-4, 1.92, start=-80.0, end=80.0, dx=0.02,
                                       seed=7)
