"""The controls the workbench panels share: each setting's label, unit quantity and range per unit
system (sliders), options (choices), integer range, and its help text with a source tag.

A panel lists its keys in tabs (``Panel._TABS``); :class:`~dlfkit.ui.panels.base.Panel` builds the
ipywidgets from these tables, so a new control (e.g. a grillage option of the crossing panel) is
one entry here, one help line and its key in a tab.
"""

from __future__ import annotations

from ...road import ISO8608_CLASSES
from ...vehicles.paper_trucks import PAPER_TRUCKS

__all__ = ["HELP"]

#: Control specs: key -> (label, quantity, {"US": (min, max, step), "SI": (min, max, step)}).
_SLIDERS = {
    "gross_weight": ("gross weight", "force", {"US": (10.0, 90.0, 0.1), "SI": (45.0, 400.0, 0.5)}),
    "speed": ("speed", "speed", {"US": (5.0, 80.0, 0.5), "SI": (10.0, 130.0, 1.0)}),
    "span": ("span", "length", {"US": (30.0, 250.0, 1.0), "SI": (10.0, 76.0, 0.5)}),
    "damping_ratio": ("bridge damping", "percent", {"US": (0.0, 10.0, 0.1),
                                                    "SI": (0.0, 10.0, 0.1)}),
    "a": ("roughness a", "roughness", {"US": (0.0, 0.06, 0.0002), "SI": (0.0, 0.06, 0.0002)}),
    "n": ("roughness n", "exponent", {"US": (1.3, 2.5, 0.01), "SI": (1.3, 2.5, 0.01)}),
    "friction_ratio": ("leaf friction ratio", "ratio", {"US": (0.0, 0.3, 0.005),
                                                        "SI": (0.0, 0.3, 0.005)}),
    "decay_length": ("leaf decay β", "short", {"US": (0.02, 0.5, 0.005), "SI": (0.5, 12.5, 0.1)}),
    "suspension_damping_ratio": ("linear damper ζ", "ratio", {"US": (0.0, 0.5, 0.01),
                                                              "SI": (0.0, 0.5, 0.01)}),
    "spring_rate_front": ("spring rate front", "stiffness",
                          {"US": (1000.0, 20000.0, 100.0), "SI": (175.0, 3500.0, 25.0)}),
    "spring_rate_drive": ("spring rate drive", "stiffness",
                          {"US": (1000.0, 20000.0, 100.0), "SI": (175.0, 3500.0, 25.0)}),
    "spring_rate_trailer": ("spring rate trailer", "stiffness",
                            {"US": (1000.0, 20000.0, 100.0), "SI": (175.0, 3500.0, 25.0)}),
    "force": ("moving force", "force", {"US": (2.0, 110.0, 0.5), "SI": (10.0, 500.0, 1.0)}),
    "length": ("profile length", "length", {"US": (200.0, 6000.0, 50.0),
                                            "SI": (50.0, 2000.0, 10.0)}),
    "gamma_a": ("γa (band start)", "spatial_frequency", {"US": (0.01, 0.5, 0.01),
                                                         "SI": (0.01, 0.5, 0.01)}),
    "gamma_b": ("γb (band end)", "spatial_frequency", {"US": (1.0, 10.0, 0.1),
                                                       "SI": (1.0, 10.0, 0.1)}),
    "bump_height": ("bump height", "short", {"US": (0.1, 4.0, 0.05), "SI": (2.0, 100.0, 1.0)}),
    "amplitude": ("loop amplitude", "short", {"US": (0.01, 2.0, 0.01), "SI": (0.25, 50.0, 0.25)}),
    "second_gross_weight": ("follower weight", "force", {"US": (10.0, 90.0, 0.1),
                                                             "SI": (45.0, 400.0, 0.5)}),
    "gap": ("gap to the follower", "length", {"US": (15.0, 200.0, 1.0),
                                                  "SI": (5.0, 60.0, 0.5)}),
    "girder_spacing": ("girder spacing", "length", {"US": (4.0, 14.0, 0.5),
                                                    "SI": (1.2, 4.2, 0.05)}),
    "lateral_position": ("truck across the deck", "length", {"US": (-20.0, 20.0, 0.25),
                                                             "SI": (-6.0, 6.0, 0.05)}),
}
#: Choice controls: key -> (label, options as (text, value) pairs, style).
_CHOICES = {
    "truck": ("truck", [(t, t) for t in PAPER_TRUCKS], "dropdown"),
    "roughness": ("road", [("a·γ⁻ⁿ (Table 4)", "psd"), ("ISO 8608", "iso"),
                           ("smooth", "smooth")], "toggle"),
    "iso_class": ("ISO class", [(c, c) for c in ISO8608_CLASSES], "dropdown"),
    "convention": ("amplitudes", [("√(4SΔγ) paper", "paper"), ("√(2SΔγ) one-sided", "one-sided")],
                   "toggle"),
    "psd_frequency": ("γ of Table 4 in", [("rad/m (calibrated)", "radians"),
                                          ("c/m (as printed)", "cycles")], "toggle"),
    "suspension": ("suspension", [("leaf (Fancher)", "leaf"), ("linear", "linear")], "toggle"),
    "group": ("spring", [("front", 0), ("drive", 1), ("trailer", 2)], "dropdown"),
    "bridge_type": ("bridge", [("simple span", "simple"), ("continuous", "continuous"),
                               ("girders (grillage)", "grillage")], "toggle"),
    # engineers number girders G1, G2, ... from the left; the value is the API's index from 0
    "girder": ("girder", [("whole section", -1)] + [(f"G{i + 1}", i) for i in range(10)],
               "dropdown"),
    "response": ("response", [("deflection, mid span 1", "deflection"),
                              ("moment, mid span 1", "moment"), ("shear, left end", "shear"),
                              ("moment over pier 1", "pier_moment")], "dropdown"),
    "tandems": ("tandems", [("lumped (paper)", "lumped"), ("walking beam", "walking_beam"),
                            ("independent axles", "independent")], "dropdown"),
    "second_truck": ("follower", [("none", "none")] + [(t, t) for t in PAPER_TRUCKS],
                     "dropdown"),
    "truck_model": ("truck model", [("planar (paper)", "planar"), ("3-D, two wheel tracks", "3d")],
                    "toggle"),
    "second_beside": ("second truck", [("follows, same lane", False),
                                       ("beside, next lane", True)], "toggle"),
    "mix": ("truck mix", [("the paper's (Tables 1-3)", "paper")], "dropdown"),
}
_INTS = {"n_modes": ("bridge modes", 1, 10), "seed": ("seed", 0, 999_999),
         "n_spans": ("spans", 2, 5), "n_girders": ("girders", 2, 10),
         "grillage_modes": ("grillage modes", 4, 40),
         "n_profiles": ("profiles", 1, 40), "days": ("days of traffic", 10, 500),
         "trucks_per_day": ("trucks per day per lane", 50, 4000)}
#: Help of every control: key -> (what it is, source tag). The tooltip adds the unit. Tags:
#: [P] the paper gives it, [A] an assumption (dlfkit's choice where the paper is silent).
HELP = {
    "units": ("display units of every control, plot and summary; results are computed in SI",
              "[A]"),
    "truck": ("paper truck type (Figure 2): S2/S3 single units, T4/T5 tractor-semitrailers",
              "[P]"),
    "gross_weight": ("gross vehicle weight; the range is Table 2's minimum to maximum", "[P]"),
    "speed": ("constant vehicle speed (the paper does not state it; 55 mph default)", "[A]"),
    "span": ("span of the simply supported bridge; f1 follows Cantieni's Eq 22", "[P]"),
    "damping_ratio": ("modal damping ratio of every bridge mode (paper: 2 %)", "[P]"),
    "n_modes": ("bridge modes kept in the modal superposition (Eq 19)", "[A]"),
    "roughness": ("road model: a·γ⁻ⁿ spectrum (Eq 17, Table 4), an ISO 8608 class, or a "
                  "smooth deck", "[P]"),
    "a": ("PSD coefficient a of S = a·γ⁻ⁿ (Table 4 mean 0.0098)", "[P]"),
    "n": ("PSD exponent n of S = a·γ⁻ⁿ (Table 4 mean 1.92)", "[P]"),
    "iso_class": ("ISO 8608 road class, A (very good) ... H (very poor)", "[A]"),
    "convention": ("amplitudes √(4 S Δγ) as Eq 15, or √(2 S Δγ) for a one-sided PSD", "[P]"),
    "psd_frequency": ("unit of γ in Table 4's spectrum: rad/m (dlfkit's calibrated reading) or "
                      "c/m (as printed)", "[A]"),
    "seed": ("seed of the random phases of the road profile (same seed, same road)", "[A]"),
    "suspension": ("Fancher multi-leaf springs with friction (the paper's) or linear springs "
                   "with viscous dampers", "[P]"),
    "friction_ratio": ("leaf-spring friction half-band over the static load on the spring",
                       "[A]"),
    "decay_length": ("leaf-spring decay length β of the hysteresis (Fancher)", "[A]"),
    "suspension_damping_ratio": ("viscous damper of the linear suspension, fraction of "
                                 "critical", "[A]"),
    "spring_rate_front": ("suspension envelope rate per front axle", "[A]"),
    "spring_rate_drive": ("suspension envelope rate per drive axle (tandem lumped)", "[A]"),
    "spring_rate_trailer": ("suspension envelope rate per trailer axle (T4/T5 only)", "[A]"),
    "force": ("the moving constant force (Frýba's check of the bridge model)", "[A]"),
    "length": ("length of each generated road profile", "[A]"),
    "gamma_a": ("lowest spatial frequency γa of the generated band", "[A]"),
    "gamma_b": ("highest spatial frequency γb of the generated band", "[A]"),
    "bump_height": ("height of the half-cosine bump (1 m long) of the free-vibration test",
                    "[A]"),
    "amplitude": ("stroke amplitude of the largest drawn hysteresis loop", "[A]"),
    "group": ("the axle group whose spring loop is drawn", "[A]"),
    "n_profiles": ("independent profiles averaged in the PSD estimate", "[A]"),
    "bridge_type": ("a simple span (the paper's), equal continuous spans of the same section, "
                    "or the simple span as girders under a concrete deck (a grillage)", "[A]"),
    "n_girders": ("girders of the grillage, sharing the span's EI and mass", "[A]"),
    "girder_spacing": ("centre-to-centre spacing of the girders", "[A]"),
    "girder": ("whose response: one girder (G1 on the left, G2 next...; dlfkit's API numbers "
               "them from 0: G1 is girder=0) or the whole cross-section (the paper's one beam)",
               "[A]"),
    "lateral_position": ("the truck's centre line across the deck, from the bridge axis (its "
                         "wheels must stay on the roadway)", "[A]"),
    "grillage_modes": ("modes of the grillage kept (bending, twisting and transverse)", "[A]"),
    "n_spans": ("number of equal continuous spans", "[A]"),
    "response": ("whose DLF: deflection or moment at mid span 1, shear at the left end, or the "
                 "hogging moment over the first pier (continuous only)", "[A]"),
    "tandems": ("tandem axles lumped into one (the paper's), on a walking beam, or independent",
                "[P]"),
    "second_truck": ("a second truck following in the same lane (a two-truck event)", "[A]"),
    "second_gross_weight": ("gross weight of the second truck", "[A]"),
    "gap": ("clear gap from the first truck's last axle to the second's front axle (beside: "
            "its front axle behind the first's)", "[A]"),
    "truck_model": ("the paper's planar trucks, or 3-D ones that roll on two coherent wheel "
                    "tracks (left and right springs and tires)", "[A]"),
    "second_beside": ("on a grillage: the second truck beside the first in the next lane, or "
                      "following it in the same lane", "[A]"),
    "days": ("days of traffic simulated (250 a year); return levels extrapolate from them",
             "[A]"),
    "trucks_per_day": ("mean trucks per day in each of the two lanes (free-flow headways)",
                       "[A]"),
    "mix": ("the truck mix: the paper's types (Table 1), weights (Table 2) and axles (Table 3)",
            "[P]"),
}
_PLAIN_UNITS = ("-", "")
#: SI units in error messages and their display quantity (see :meth:`Panel.display_message`).
_SI_IN_TEXT = {"m/s": "speed", "kN": None, "N/m": "stiffness", "mm": None, "m": "length",
               "N": "force"}
