"""dlfkit: dynamic load factors of girder bridges under trucks (Hwang & Nowak 1989).

SI units throughout (N, m, kg, s); see :mod:`dlfkit.units` for conversions at the edges.

>>> import dlfkit
>>> from dlfkit.vehicles import paper_truck
>>> res = dlfkit.simulate(paper_truck("T5", 200e3), dlfkit.Bridge.paper_example(), speed=24.6)
"""

__version__ = "0.1.0"

from . import codes, units, vehicles
from .bridge import Bridge, cantieni_frequency
from .montecarlo import SpectrumResult, dlf_spectrum, mixture_summary, traffic_mix
from .results import SimulationResult
from .road import RoadProfile
from .simulation import simulate

__all__ = ["Bridge", "RoadProfile", "simulate", "SimulationResult", "cantieni_frequency",
           "dlf_spectrum", "SpectrumResult", "traffic_mix", "mixture_summary",
           "vehicles", "codes", "units", "__version__"]
