"""A girder bridge in plan: :class:`Grillage`, girders and deck as a finite-element grillage.

The subpackage's modules: :mod:`.model` (:class:`Grillage`, :class:`Diaphragm`: the mesh, the
modes, the influence surfaces, the responses), :mod:`.deck_points` (where a point sits on the
mesh, nodal fields there and along wheel paths), :mod:`.wheel_path` (:class:`WheelPath`: the deck
along a vehicle's wheel paths, as the engine sees it), :mod:`.elements` (shape functions,
element matrices, the clamped-clamped term) and :mod:`._fields` (the compiled evaluation of
nodal fields along wheel paths).

The paper's bridge is one beam: "the static and dynamic load distribution factors are the same".
A grillage (Hambly, *Bridge Deck Behaviour*) keeps the girders apart: ``n_girders``
longitudinal beams with bending and torsion, joined by transverse deck strips with a bending
and a torsional rigidity per metre of bridge length, plus optional diaphragms. It is solved
once, when the bridge is made, for its lowest modes (``scipy.sparse.linalg.eigsh``,
shift-invert about 0) and for the exact static influence surfaces of the responses asked of
it (one sparse LU factorisation of the stiffness); the engine then reads mode shapes and
influence values along each wheel's path, exactly as for a beam (docs/model.md §5.5).

The model (docs/model.md §5.5 gives every formula; ``tests/grillage_reference.py`` is an
independent dense implementation of it):

* nodes at every station along each girder line; stations cut each span into ``n_elements``
  equal elements, with diaphragm positions inserted; three DOFs a node, ``w`` (downward),
  ``wx = dw/dx`` and ``wy = dw/dy`` (slopes, so every element has its textbook signs);
* girder elements: Hermite bending (``EI``) on ``(w, wx)``, linear torsion (``GJ``) on ``wy``,
  consistent translational mass ``m``, optional polar inertia on ``wy`` (default 0);
* deck strips at every station between adjacent girders, rigidities ``D t`` and ``T t`` for a
  tributary length ``t``: Hermite bending on ``(w, wy)`` across, linear torsion on ``wx``;
  massless (all mass is on the girder lines [A]);
* overhangs as rigid cantilevers on the exterior girders [A];
* every girder end (every support of a continuous bridge) vertically supported with its
  torsion restrained;
* a point on the deck moves with the girder lines' Hermite interpolation along ``x`` and the
  deck strip's Hermite interpolation across; a wheel load is the work-equivalent nodal load,
  so influence surfaces are reciprocal (Maxwell), and a load inside an element also gets that
  element's clamped-clamped solution, so one girder is exactly the Euler-Bernoulli beam.
"""

from .model import (DEFAULT_GRILLAGE_MODES, DEFAULT_N_ELEMENTS, LANE_WIDTH, MAX_DOFS,
                    SMALL_SHARE, TRUCK_GAP, WHEEL_FROM_CURB, Diaphragm, Grillage)
from .assembly import GrillageCostWarning
from .wheel_path import WheelPath

__all__ = ["Grillage", "Diaphragm", "WheelPath", "DEFAULT_N_ELEMENTS", "DEFAULT_GRILLAGE_MODES",
           "LANE_WIDTH", "MAX_DOFS", "SMALL_SHARE", "TRUCK_GAP", "WHEEL_FROM_CURB", "GrillageCostWarning"]
