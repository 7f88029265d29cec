"""Bridges: beams analysed by modal superposition.

* :mod:`.base` - :class:`BeamBridge`, what every bridge gives the engine (modes, damping,
  modal response coefficients, exact static influence lines);
* :mod:`.simple` - :class:`SimplySupported` (= :class:`dlfkit.Bridge`), the paper's girder;
* :mod:`.continuous` - :class:`ContinuousBeam`, a beam continuous over pinned piers (any number
  of spans, per-span ``EI`` and mass), exact modes and influence lines;
* :mod:`.modal` - :class:`ModalBridge`, a bridge given by its own tabulated modes (e.g. from a
  finite-element program, CSV import/export);
* :mod:`.grillage` - :class:`Grillage`, a girder bridge in plan: girders and deck as a
  finite-element grillage, trucks placed across it, a response per girder.
"""

from .base import BeamBridge, rayleigh_damping
from .continuous import ContinuousBeam
from .grillage import Diaphragm, Grillage
from .modal import ModalBridge
from .simple import (Bridge, SimplySupported, cantieni_frequency, fryba_midspan_deflection,
                     fryba_modal_coordinates, fryba_response,
                     PAPER_FLEXURAL_RIGIDITY, PAPER_FREQUENCY, PAPER_SPAN)

__all__ = ["BeamBridge", "SimplySupported", "ContinuousBeam", "ModalBridge", "Grillage",
           "Diaphragm", "Bridge",
           "rayleigh_damping", "cantieni_frequency", "fryba_midspan_deflection",
           "fryba_modal_coordinates", "fryba_response", "PAPER_SPAN", "PAPER_FREQUENCY",
           "PAPER_FLEXURAL_RIGIDITY"]
