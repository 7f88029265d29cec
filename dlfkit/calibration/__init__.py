"""Calibrate a vehicle-bridge model to measured DLF statistics (issue #13).

:func:`calibrate` searches the open assumptions of a spectrum (fields of
:class:`~dlfkit.montecarlo.SpectrumOptions`, of :class:`~dlfkit.paper_trucks.TruckAssumptions`,
or the bridge's ``n_modes`` / ``damping_ratio``; :func:`dlfkit.sensitivity.parameter_kind`),
each within a plausible range that carries its physical justification (:class:`Parameter`), for
the set whose DLF statistics per truck type (mean, SD, percentiles, lift-off fraction) best
match a target table.

Method
------
1. **Common random numbers.** Every candidate of the search runs every target truck with the
   same seed and sample size, hence the same weights, roughness draws and profile phases: the
   differences between candidates are their effect, not sampling noise, and the objective is
   smooth in the continuous parameters (up to the jumps of wheel lift-off).
2. **Objective.** ``sum_i w_i ((fitted_i - target_i) / s_i)^2`` over the target statistics, where
   ``s_i`` is the sampling standard error of statistic ``i`` (clustered by weight: the SE of a
   mean is sd(per-weight means)/sqrt(n_weights), that of an SD or percentile a bootstrap over
   weights, as docs/calibration.md does) of the *nominal* set at the screening size, combined in
   quadrature with the target's own SE when the target gives one (``<stat>_se`` columns). The
   scale is fixed for the whole search so that a candidate is never rewarded for being noisier.
3. **Screen.** Scrambled Sobol points (:class:`scipy.stats.qmc.Sobol`) on the continuous
   parameters for *every* combination of the categorical ones (a cell), interleaved across the
   cells, plus the nominal set.
4. **Refinement.** Bounded Nelder-Mead (:func:`scipy.optimize.minimize`) on the continuous
   parameters from the best screened point of the best cells, on the same random numbers.
5. **Sensitivity.** A regression of every statistic (and of the log objective) on the normalised
   parameters over the screen (global effect sizes), and the local Jacobian of the statistics
   (over their SE) at the best point: its singular values and the Gauss-Newton standard error
   of each parameter say which parameters the target can identify.
6. **Final.** The best few distinct candidates (each at least :data:`FINAL_SPACING` from the
   others, RMS over the normalised parameters) are re-run at a larger sample with a seed not
   used in the search; the best of them is the result, with each statistic's residual and
   its sampling SE.

A candidate's plausibility is scored three ways, giving the Pareto front of fit against
plausibility: the lift-off fraction (mean over the target trucks), the median IRI of the decks
it samples (one 300 m deck per sampled (a, n), up to :data:`IRI_DECKS` of them, golden car,
:func:`dlfkit.road.iri`; cached per roughness reading) and the distance from the nominal
values (root mean square over the parameters of the normalised distance, a categorical one
counting 0 or 1).

The package's modules: :mod:`~dlfkit.calibration.parameters` (:class:`Parameter`,
:data:`TABLE5_PARAMETERS`), :mod:`~dlfkit.calibration.targets` (:func:`read_target`,
:func:`spectrum_statistics`), :mod:`~dlfkit.calibration.evaluation` (one candidate's run),
:mod:`~dlfkit.calibration.search` (:func:`calibrate`), :mod:`~dlfkit.calibration.sensitivity`
(effect sizes, Jacobian), :mod:`~dlfkit.calibration.result` (:class:`CalibrationResult`).
"""

from .evaluation import IRI_DECKS
from .parameters import PRESETS, TABLE5_PARAMETERS, Parameter, table5_parameters
from .result import CalibrationResult
from .search import FINAL_SPACING, calibrate
from .targets import STATISTICS, read_target, spectrum_statistics
# Private names reached through the package before the split. Patch them in their module
# (e.g. ``calibration.evaluation.dlf_spectrum``): rebinding them here changes nothing.
from ..montecarlo import SpectrumOptions, dlf_spectrum  # noqa: F401
from .evaluation import (_Evaluator, _Exhausted, _append_row, _deck_iri, _key,  # noqa: F401
                         _open_out, _read_rows)
from .parameters import (_apply, _check_values, _default_value, _has_field, _plain,  # noqa: F401
                         _same, _tandems_parameter)
from .result import _FORMAT, _json_default  # noqa: F401
from .search import _KEY_SCREEN, _pareto, _sobol, _spacing, _stop  # noqa: F401
from .sensitivity import _features, _jacobian, _screen_sensitivity  # noqa: F401
from .targets import _KEY_BOOT, _is_percentile, _target_items  # noqa: F401

__all__ = ["spectrum_statistics", "Parameter", "CalibrationResult", "calibrate",
           "table5_parameters", "read_target", "TABLE5_PARAMETERS", "PRESETS", "IRI_DECKS",
           "STATISTICS", "FINAL_SPACING"]
