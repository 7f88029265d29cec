"""Design-code dynamic provisions that Hwang & Nowak (1989) compare their simulated DLF against.

Three codes are covered, each as a function returning the *allowance* (the fraction of the static
live-load effect added for dynamics; the dynamic factor is ``1 + allowance``):

* :func:`aashto_standard_impact` - AASHTO Standard Specifications, Art. 3.8.2.1, the paper's Eq 1,
  ``I = 50 / (L + 125) <= 0.30`` with L in feet. Eq 1 is [P]; the 0.30 cap is [S].
* :func:`aashto_lrfd_im` - AASHTO LRFD Table 3.6.2.1-1, a constant IM per limit state [S].
* :func:`ohbdc_1983_dla` - Ontario Highway Bridge Design Code 1983, dynamic load allowance against
  the first flexural frequency (the paper's Figure 1). The curve's breakpoints are **[R]**
  (recalled, not legible in the paper's OCR and not confirmed in any stored source); they live in
  :data:`OHBDC_1983_BREAKPOINTS` and can be overridden.

:func:`dynamic_factor` dispatches on a code name and :func:`code_table` tabulates all three for one
bridge. For the paper's example bridge (span 100 ft = 30.48 m, f1 = 3.935 Hz) the factors are
1.222, 1.33 and 1.40.

:func:`lrfd_distribution_factors` gives the AASHTO LRFD live-load distribution factors (Art.
4.6.2.2, girders with a concrete deck, cross-section types a, e, k) that turn a one-lane girder
effect into the effect on one girder; it returns an :class:`LRFDDistributionFactors`.

Units: dlfkit is SI inside. Spans are in metres [m] and frequencies in hertz [Hz] at every public
signature; Eq 1's foot-based formula converts from metres internally (there is no foot keyword).
Functions taking ``span`` or ``frequency`` accept a scalar or a numpy array and return a Python
float for scalar input, an array of the same shape otherwise.

Source tags follow docs/model.md §1.1: [P] stated in the paper, [S] found in a
stored public source, [R] recalled from the literature and unverified.

Modules: :mod:`.impact` (the dynamic allowances and the table of the three codes) and
:mod:`.distribution` (LRFD live-load distribution); every name is also here, as before the
split.
"""

from .distribution import (LRFD_DF_RANGE, LRFD_LANE_WIDTH,  # noqa: F401
                           LRFD_MULTIPLE_PRESENCE, _DF_ROWS, LRFDDistributionFactors,
                           LRFDRangeWarning, LRFDRigidSection, _check_lrfd_range, _lever_rule,
                           lrfd_distribution_factors, lrfd_rigid_section)
from .impact import (AASHTO_LRFD_IM, AASHTO_STANDARD_CAP, CLAUSES, CODES,  # noqa: F401
                     OHBDC_1983_BREAKPOINTS, SOURCE_TAGS, _NEEDS, _check_breakpoints, _out,
                     _positive_values, aashto_lrfd_im, aashto_standard_impact, code_table,
                     dynamic_factor, ohbdc_1983_dla)

from . import distribution as _distribution, impact as _impact

# the names of the two modules, in the order they had before the split
__all__ = list(_impact.__all__) + list(_distribution.__all__)
