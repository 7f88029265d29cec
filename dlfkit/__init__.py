"""dlfkit: dynamic load factors of girder bridges under trucks (Hwang & Nowak 1989).

SI units throughout (N, m, kg, s); see :mod:`dlfkit.units` for conversions at the edges.

>>> import dlfkit
>>> res = dlfkit.simulate(dlfkit.paper_truck("T5", 200e3), dlfkit.Bridge.paper_example(), speed=24.6)
"""

__version__ = "0.2.0"

from . import bridges, codes, responses, tracks, units, vehicles
from .bridges import Bridge, cantieni_frequency
from .montecarlo import SpectrumOptions, SpectrumResult, dlf_spectrum, mixture_summary, traffic_mix
from .results import SimulationResult
from .road import RoadProfile
from .simulation import simulate
from .tracks import ParallelTracks
from .vehicles import TruckAssumptions, paper_truck

__all__ = ["Bridge", "RoadProfile", "simulate", "SimulationResult", "cantieni_frequency",
           "dlf_spectrum", "SpectrumResult", "SpectrumOptions", "traffic_mix", "mixture_summary",
           "paper_truck", "TruckAssumptions", "bridges", "responses", "vehicles", "codes",
           "units", "ParallelTracks", "tracks", "__version__"]
