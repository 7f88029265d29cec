"""DLF spectra by Monte Carlo (Hwang & Nowak 1989, Fig 6, Figs 8-9, Table 5).

For one truck type, ``n_weights`` gross weights are drawn from Table 2 (normal, truncated at the
table's minimum and maximum, by rejection) and for each weight ``n_profiles`` road profiles are
generated from Table 4's spectrum: ``a`` exponential with mean 0.0098 cm^2/(c/m) truncated to
[0, 0.06], ``n`` normal (1.92, 0.283) truncated to [1.3, 2.5]. Whether ``a`` and ``n`` are drawn
once per weight (default: Fig 6 draws "total weight, roughness coefficient and index" in one
step, and the text says infinitely many profiles share one spectrum) or once per profile is the
option ``roughness_per`` [A].

Reproducibility: every random number comes from ``numpy.random.SeedSequence(seed, spawn_key=...)``
with a key naming what it is for (weights, roughness, the profile of crossing ``(i, j)``), so a
result depends only on the seed and the options - never on the batch size or the executor that
ran it. Crossings are run in batches through :func:`dlfkit.simulate` (compiled and threaded);
``executor=`` takes any :class:`concurrent.futures.Executor` (a process pool, or a Dask cluster
through ``client.get_executor()``) to spread the batches.

The package's modules: :mod:`~dlfkit.montecarlo.options` (:class:`SpectrumOptions`),
:mod:`~dlfkit.montecarlo.sampling` (weights, roughness, the random streams),
:mod:`~dlfkit.montecarlo.spectrum` (:func:`dlf_spectrum`, its batches and executors),
:mod:`~dlfkit.montecarlo.results` (:class:`SpectrumResult`, :func:`probability_paper`),
:mod:`~dlfkit.montecarlo.store` (result files, ``out`` and its ``.partial`` folder),
:mod:`~dlfkit.montecarlo.mix` (:func:`traffic_mix`, :func:`mixture_summary`, :func:`table5`),
:mod:`~dlfkit.montecarlo.lateral` (:class:`LateralPosition`: where trucks drive across a bridge
with girders).
"""

from .lateral import DEFAULT_WANDER_SD, LateralPosition
from .mix import _occurrence, mixture_summary, table5, traffic_mix  # noqa: F401
from .options import DEFAULT_SPEED, MAX_SPEED, SpectrumOptions
from .results import SpectrumResult, probability_paper
from .sampling import REJECTION_MIN_MASS, sample_gross_weights, sample_roughness
from .spectrum import (LIFT_OFF_WARNING, MAX_BATCH_SAMPLES, MAX_CROSSINGS, MAX_STEPS_PER_CROSSING,
                       MAX_TABLE_BYTES, LiftOffWarning, dlf_spectrum)
from .store import SUFFIXES, check_output_path
# Private names other dlfkit modules, scripts and tests reach through the package, kept where
# they were before the split. Patch them in their module (e.g. ``montecarlo.spectrum._run_batch``
# is what ``_execute`` calls): rebinding them here changes nothing.
from .sampling import (_KEY_PROFILE, _KEY_ROUGHNESS, _KEY_WEIGHTS, _TRUCK_KEY, _Draws,  # noqa: F401
                       _TruncatedStream, _draws, _profile_seed, _truncated)
from .spectrum import (_EVENTS_PER_CALL, _OUTPUT_COLUMNS, _bridge_params,  # noqa: F401
                       _check_executor, _check_sizes, _execute, _frame, _missing_batches,
                       _progress, _run_batch, _sample_profiles, _two_truck_events)
from .store import (_COLUMNS, _CSV_MARK, _Partial, _checked_frame, _params_from_text,  # noqa: F401
                    _read_batch, _read_csv, _read_parquet, _suffix_checked)

__all__ = [
    "dlf_spectrum", "SpectrumResult", "traffic_mix", "mixture_summary", "table5",
    "sample_gross_weights", "sample_roughness", "probability_paper", "DEFAULT_SPEED",
    "SpectrumOptions", "check_output_path", "MAX_CROSSINGS", "MAX_STEPS_PER_CROSSING",
    "MAX_BATCH_SAMPLES", "MAX_SPEED", "SUFFIXES", "LateralPosition", "DEFAULT_WANDER_SD",
    "MAX_TABLE_BYTES", "REJECTION_MIN_MASS", "LiftOffWarning", "LIFT_OFF_WARNING",
]
