"""Bridges: beams analysed by modal superposition.

* :mod:`.base` - :class:`BeamBridge`, what every bridge gives the engine (modes, damping,
  modal response coefficients, exact static influence lines);
* :mod:`.simple` - :class:`SimplySupported` (= :class:`dlfkit.Bridge`), the paper's girder;
"""

from .base import BeamBridge, rayleigh_damping
from .simple import (Bridge, SimplySupported, cantieni_frequency, fryba_midspan_deflection,
                     fryba_modal_coordinates, fryba_response,
                     PAPER_FLEXURAL_RIGIDITY, PAPER_FREQUENCY, PAPER_SPAN)

__all__ = ["BeamBridge", "SimplySupported", "Bridge", "rayleigh_damping", "cantieni_frequency",
           "fryba_midspan_deflection", "fryba_modal_coordinates", "fryba_response", "PAPER_SPAN", "PAPER_FREQUENCY",
           "PAPER_FLEXURAL_RIGIDITY"]
