"""Unit conversion factors: dlfkit computes in SI (N, m, kg, s) and converts only at the edges.

Multiply a value in the named unit by the factor to get SI, divide an SI value by it to get the
named unit back: ``30.0 * FT`` is 30 ft in metres, ``res.dlf`` needs none, ``v / MPH`` is mph.
"""

__all__ = [
    "G", "INCH", "FT", "LB", "KIP", "LB_PER_IN", "LB_IN2", "MPH", "KMH",
    "CM2_PER_CYCLE_PER_M", "KIPS_PER_FT", "UNIT_SYSTEMS", "unit_system", "unit_label", "to_display", "to_si",
]

import numpy as np

#: Standard gravity [m/s^2].
G = 9.80665
#: One inch [m].
INCH = 0.0254
#: One foot [m].
FT = 0.3048
#: One pound-force [N].
LB = 4.4482216152605
#: One kip (1000 lbf) [N].
KIP = 1000.0 * LB
#: Stiffness of one lbf per inch [N/m].
LB_PER_IN = LB / INCH
#: Flexural rigidity of one lbf inch^2 [N m^2].
LB_IN2 = LB * INCH**2
#: One mile per hour [m/s].
MPH = 0.44704
#: One kilometre per hour [m/s].
KMH = 1.0 / 3.6
#: Road PSD of one cm^2 per (cycle/m) [m^2/(cycle/m)], the unit of Table 4's roughness coefficient.
CM2_PER_CYCLE_PER_M = 1e-4
#: A line load of one kip per foot [N/m].
KIPS_PER_FT = KIP / FT


#: Unit systems: quantity -> (display unit, SI value of one display unit). Quantities without a
#: US/SI difference (roughness, percent, ...) appear in both with the same entry.
UNIT_SYSTEMS = {
    "US": {"length": ("ft", FT), "speed": ("mph", MPH), "force": ("kips", KIP),
           "moment": ("kip ft", KIP * FT),
           "deflection": ("in", INCH), "short": ("in", INCH), "elevation": ("in", INCH),
           "stiffness": ("lb/in", LB_PER_IN)},
    "SI": {"length": ("m", 1.0), "speed": ("km/h", KMH), "force": ("kN", 1e3),
           "moment": ("kN m", 1e3),
           "deflection": ("mm", 1e-3), "short": ("mm", 1e-3), "elevation": ("mm", 1e-3),
           "stiffness": ("kN/m", 1e3)},
}
for _sys in UNIT_SYSTEMS.values():
    _sys.update({"percent": ("%", 0.01), "ratio": ("-", 1.0),
                 "roughness": ("cm²/(c/m)", CM2_PER_CYCLE_PER_M), "exponent": ("-", 1.0),
                 "spatial_frequency": ("c/m", 1.0), "psd": ("cm²/(c/m)", CM2_PER_CYCLE_PER_M),
                 "frequency": ("Hz", 1.0), "time": ("s", 1.0)})
del _sys


def unit_system(units: str) -> dict:
    """The display units of one system: quantity -> (unit, SI value of one unit).

    Parameters
    ----------
    units : {"US", "SI"}
        Unit system.
    """
    if units not in UNIT_SYSTEMS:
        raise ValueError(f"units must be one of {list(UNIT_SYSTEMS)}, got {units!r}")
    return UNIT_SYSTEMS[units]


def unit_label(quantity: str, units: str) -> str:
    """Display unit of a quantity, e.g. ``unit_label("speed", "US") == "mph"``.

    Parameters
    ----------
    quantity : str
        A key of :data:`UNIT_SYSTEMS` (``"length"``, ``"speed"``, ``"force"``, ...).
    units : {"US", "SI"}
        Unit system.
    """
    return unit_system(units)[quantity][0]


def to_display(value, quantity: str, units: str):
    """SI value(s) -> display units (``to_display(24.5872, "speed", "US") == 55.0``).

    Parameters
    ----------
    value : float or array_like
        Value(s) in SI.
    quantity : str
        A key of :data:`UNIT_SYSTEMS`.
    units : {"US", "SI"}
        Unit system to display in.
    """
    factor = unit_system(units)[quantity][1]
    if np.ndim(value):
        return np.asarray(value, dtype=float) / factor
    return float(value) / factor


def to_si(value, quantity: str, units: str):
    """Display value(s) -> SI (``to_si(55, "speed", "US") == 24.5872`` m/s).

    Parameters
    ----------
    value : float or array_like
        Value(s) in the display unit.
    quantity : str
        A key of :data:`UNIT_SYSTEMS`.
    units : {"US", "SI"}
        Unit system of ``value``.
    """
    factor = unit_system(units)[quantity][1]
    if np.ndim(value):
        return np.asarray(value, dtype=float) * factor
    return float(value) * factor
