"""Vehicle models and their parts.

* :mod:`.system` - :class:`VehicleSystem`, the compiled form every simulation consumes;
* :mod:`.models` - :class:`MovingForce`, :class:`SprungMass`, :class:`RigidTruck` (Eq 4),
  :class:`TractorTrailer` (Eqs 5-7), :class:`Convoy` (several vehicles at once);
* :mod:`.axles` - :class:`AxleGroup`: lumped, walking-beam and independent axle groups;
* :mod:`.suspension` - :class:`LinearSuspension`, :class:`LeafSpring` (Fancher);
* :mod:`.inertia` - body pitch inertia (Eqs 2-3);
* :mod:`.paper_trucks` - the paper's S2, S3, T4, T5 (:func:`paper_truck`, :class:`TruckAssumptions`).
"""

from .axles import AxleGroup
from .inertia import body_pitch_inertia, trapezoid_inertia
from .models import Convoy, MovingForce, RigidTruck, SprungMass, TractorTrailer
from .paper_trucks import PAPER_TRUCKS, TruckAssumptions, paper_truck
from .suspension import LeafSpring, LinearSuspension
from .system import VehicleSystem

__all__ = ["VehicleSystem", "MovingForce", "SprungMass", "RigidTruck", "TractorTrailer",
           "Convoy", "AxleGroup",
           "LinearSuspension", "LeafSpring", "trapezoid_inertia", "body_pitch_inertia",
           "paper_truck", "TruckAssumptions", "PAPER_TRUCKS"]
