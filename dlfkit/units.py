"""Unit conversion factors: dlfkit computes in SI (N, m, kg, s) and converts only at the edges.

Multiply a value in the named unit by the factor to get SI, divide an SI value by it to get the
named unit back: ``30.0 * FT`` is 30 ft in metres, ``res.dlf`` needs none, ``v / MPH`` is mph.
"""

__all__ = [
    "G", "INCH", "FT", "LB", "KIP", "LB_PER_IN", "LB_IN2", "MPH", "KMH",
    "CM2_PER_CYCLE_PER_M", "KIPS_PER_FT",
]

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
