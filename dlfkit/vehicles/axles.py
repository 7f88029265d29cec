"""Axle groups: lumped (the paper's), walking-beam tandems and independent axles.

A truck body rests on its axle groups through their suspensions; each group puts one tire
contact per axle on the road (docs/model.md §2.7). :class:`AxleGroup` holds a group's physical
data; :func:`assemble` turns a body (its mass matrix over the body DOFs and the body's vertical
displacement at any point, a row over those DOFs) plus its groups into a
:class:`~dlfkit.vehicles.system.VehicleSystem`: contacts and suspension strokes become rows over
the degrees of freedom, so the engine needs nothing new.

Arrangements (``axle_offsets`` ``e_j`` from the group centre, positive behind):

* ``"lumped"`` - one DOF ``y`` (group bounce) and one contact at the group centre carrying all
  the group's tires (``n`` axles x ``tire_stiffness``): the paper's model of a tandem.
* ``"walking_beam"`` - DOFs ``y`` (bounce) and ``theta`` (pitch, rear axle up positive) of a
  beam of mass ``mass`` and pitch inertia ``pitch_inertia``; one suspension at the centre
  (stroke ``y - y_body``), each axle's tires rigidly on the beam (``y + e_j theta``).
* ``"independent"`` - one DOF per axle (mass ``mass / n`` each); the group's suspension shared
  between them, each axle with ``1/n`` of its rate, damping and friction, acting between the
  axle and the body above it. ``load_sharing`` ``lam`` in [0, 1] adds an equalizing link: each
  axle's suspension stroke becomes ``d_j - lam e_j r / sum(e^2)``, ``r = sum e_j d_j`` the
  group's rocking stroke; ``lam = 1`` shares the load as a walking beam does (the suspension
  sees the mean stroke only, and with ``pitch_inertia = mass mean(e^2)`` the group *is* a
  walking beam), ``lam = 0`` leaves the axles independent.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate as V
from ..units import G
from .suspension import LeafSpring, LinearSuspension
from .system import VehicleSystem

__all__ = ["AxleGroup", "ARRANGEMENTS", "assemble", "assemble_3d", "Roll", "lumped_groups"]

#: The axle-group arrangements.
ARRANGEMENTS = ("lumped", "walking_beam", "independent")


@dataclass(frozen=True)
class AxleGroup:
    """One axle group (a single axle, a tandem, a tridem) under a truck body.

    Parameters
    ----------
    mass : float
        Unsprung mass of the whole group (axles, wheels, a walking beam) [kg], > 0.
    tire_stiffness : float
        Tire stiffness of one axle, all its tires together [N/m], > 0.
    tire_damping : float
        Tire damping of one axle [N s/m], >= 0. Default 0.
    axle_offsets : sequence of float
        Each axle's distance from the group centre, positive behind [m]; their mean must be 0
        (the wheelbases run to the group centre). Default ``(0.0,)``, a single axle.
    pitch_inertia : float
        Pitch inertia of a walking beam about the group centre [kg m^2]; > 0 for
        ``arrangement="walking_beam"`` with more than one axle. Default 0.
    arrangement : {"lumped", "walking_beam", "independent"}
        How the axles move (module docstring). Default "lumped".
    load_sharing : float
        With ``"independent"``: the equalizing link's share ``lam`` in [0, 1] [-]. Default 0.
    roll_inertia : float, optional
        Roll inertia of the whole group (its axles and wheels) about the vehicle's centre line
        [kg m^2], > 0; only a three-dimensional truck reads it. Default ``mass`` times the
        truck's ``axle_roll_gyration`` squared.
    """

    mass: float
    tire_stiffness: float
    tire_damping: float = 0.0
    axle_offsets: tuple = (0.0,)
    pitch_inertia: float = 0.0
    arrangement: str = "lumped"
    load_sharing: float = 0.0
    roll_inertia: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "mass", V.positive("mass", self.mass, "kg"))
        object.__setattr__(self, "tire_stiffness",
                           V.positive("tire_stiffness", self.tire_stiffness, "N/m"))
        object.__setattr__(self, "tire_damping",
                           V.nonnegative("tire_damping", self.tire_damping, "N s/m"))
        e = V.finite_array("axle_offsets", self.axle_offsets, ndim=(0, 1)).ravel()
        if e.size == 0:
            raise ValueError("axle_offsets must give at least one axle (0.0 for a single axle)")
        if abs(e.mean()) > 1e-9 * max(1.0, np.abs(e).max()):
            raise ValueError(f"axle_offsets must be measured from the group centre (mean 0), got "
                             f"{tuple(e.tolist())} with mean {e.mean():.4g} m")
        if e.size > 1 and np.any(np.diff(e) <= 0):
            raise ValueError(f"axle_offsets must increase front to rear, got {tuple(e.tolist())}")
        object.__setattr__(self, "axle_offsets", tuple(float(v) for v in e))
        object.__setattr__(self, "pitch_inertia",
                           V.nonnegative("pitch_inertia", self.pitch_inertia, "kg m^2"))
        if self.arrangement not in ARRANGEMENTS:
            raise ValueError(f"arrangement must be one of {ARRANGEMENTS}, got "
                             f"{self.arrangement!r}")
        if self.arrangement == "walking_beam" and e.size > 1 and self.pitch_inertia <= 0:
            raise ValueError("a walking beam needs pitch_inertia > 0 kg m^2 (its beam and axles "
                             "pitching about the centre), e.g. mass * mean(axle_offsets**2)")
        object.__setattr__(self, "load_sharing",
                           V.in_range("load_sharing", self.load_sharing, 0.0, 1.0))
        if self.load_sharing and self.arrangement != "independent":
            raise ValueError("load_sharing applies to arrangement='independent' only")
        if self.roll_inertia is not None:
            object.__setattr__(self, "roll_inertia",
                               V.positive("roll_inertia", self.roll_inertia, "kg m^2"))

    @property
    def n_axles(self) -> int:
        """Number of axles."""
        return len(self.axle_offsets)

    @property
    def spread(self) -> float:
        """Front to last axle of the group [m]."""
        return self.axle_offsets[-1] - self.axle_offsets[0]


def lumped_groups(axle_masses, tire_stiffness, tire_damping) -> tuple:
    """The paper's groups: one lumped contact each (the legacy per-group arguments).

    Parameters
    ----------
    axle_masses, tire_stiffness, tire_damping : sequence of float
        Per group: unsprung mass [kg], tire stiffness [N/m], tire damping [N s/m].
    """
    return tuple(AxleGroup(m, k, c) for m, k, c in zip(axle_masses, tire_stiffness, tire_damping))


def assemble(kind, body_names, body_mass, body_row, centres, sprung_loads, groups, suspensions,
             group_names) -> VehicleSystem:
    """A vehicle system from a body, its axle groups and their suspensions.

    Parameters
    ----------
    kind : str
        Model name (``VehicleSystem.kind``).
    body_names : tuple of str
        Names of the body DOFs.
    body_mass : numpy.ndarray
        Body mass matrix over the body DOFs [kg, kg m^2].
    body_row : callable
        ``(group, x) -> row``: the upward displacement of the body that carries group number
        ``group`` at ``x`` behind the front group centre, as a row over the body DOFs.
    centres : sequence of float
        Each group's centre behind the front group centre [m].
    sprung_loads : sequence of float
        Static load of the body on each group's suspension [N].
    groups : sequence of AxleGroup
        The axle groups, front first.
    suspensions : sequence of LinearSuspension or LeafSpring
        Each group's suspension (for the whole group).
    group_names : sequence of str
        Names of the groups ("front", "rear", ...), for the DOF names.
    """
    nb = len(body_names)
    names = list(body_names)
    blocks = []          # (dof slice start, group)
    for g, name in zip(groups, group_names):
        blocks.append(len(names))
        if g.arrangement == "lumped" or g.n_axles == 1:
            names.append(f"axle_{name}")
        elif g.arrangement == "walking_beam":
            names += [f"axle_{name}", f"axle_{name}_pitch"]
        else:
            names += [f"axle_{name}_{j + 1}" for j in range(g.n_axles)]
    n = len(names)
    M = np.zeros((n, n))
    M[:nb, :nb] = body_mass
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    contacts, offsets, W, kt, ct = [], [], [], [], []
    leaf_rows, leaf = [], []

    def spring(row, s, share):
        _add_spring(K, C, leaf_rows, leaf, row, s, share)

    for gi, (g, i0, xc, S, s) in enumerate(zip(groups, blocks, centres, sprung_loads,
                                               suspensions)):
        e = np.array(g.axle_offsets)
        load = S + g.mass * G
        if g.arrangement == "lumped" or g.n_axles == 1:
            M[i0, i0] = g.mass
            row = np.zeros(n); row[i0] = 1.0
            contacts.append(row); offsets.append(xc); W.append(load)
            kt.append(g.tire_stiffness * g.n_axles); ct.append(g.tire_damping * g.n_axles)
            susp = row.copy(); susp[:nb] -= body_row(gi, xc)
            spring(susp, s, 1.0)
        elif g.arrangement == "walking_beam":
            M[i0, i0] = g.mass
            M[i0 + 1, i0 + 1] = g.pitch_inertia
            k = np.full(g.n_axles, g.tire_stiffness)
            # the beam's static equilibrium on its tires: sum P = load, sum P e = 0
            A = np.array([[k.sum(), (k * e).sum()], [(k * e).sum(), (k * e * e).sum()]])
            yth = np.linalg.lstsq(A, [load, 0.0], rcond=None)[0]
            for j in range(g.n_axles):
                row = np.zeros(n); row[i0], row[i0 + 1] = 1.0, e[j]
                contacts.append(row); offsets.append(xc + e[j])
                W.append(k[j] * (yth[0] + e[j] * yth[1]))
                kt.append(g.tire_stiffness); ct.append(g.tire_damping)
            susp = np.zeros(n); susp[i0] = 1.0; susp[:nb] -= body_row(gi, xc)
            spring(susp, s, 1.0)
        else:
            na = g.n_axles
            d = []
            for j in range(na):
                M[i0 + j, i0 + j] = g.mass / na
                row = np.zeros(n); row[i0 + j] = 1.0
                contacts.append(row); offsets.append(xc + e[j]); W.append(load / na)
                kt.append(g.tire_stiffness); ct.append(g.tire_damping)
                dj = row.copy(); dj[:nb] -= body_row(gi, xc + e[j])
                d.append(dj)
            d = np.array(d)
            see = float((e * e).sum())
            rock = (e[:, None] * d).sum(axis=0)
            for j in range(na):
                row = d[j] - (g.load_sharing * e[j] / see * rock if see > 0 else 0.0)
                spring(row, s, 1.0 / na)
    return _system(kind, names, M, K, C, contacts, offsets, W, kt, ct, leaf_rows, leaf)


def _add_spring(K, C, leaf_rows, leaf, row, s, share) -> None:
    """A suspension element of stroke ``row`` carrying ``share`` of suspension ``s``: its rate
    and damper into ``K`` and ``C`` (in place), a leaf spring's friction element listed."""
    K += share * s.stiffness * np.outer(row, row)
    C += share * s.damping * np.outer(row, row)
    if isinstance(s, LeafSpring):
        leaf_rows.append(row)
        leaf.append((share * s.friction, s.decay_length, share * s.initial_friction * s.friction))


def _system(kind, names, M, K, C, contacts, offsets, W, kt, ct, leaf_rows, leaf,
            **per_contact) -> VehicleSystem:
    """The tires added to ``K`` and ``C`` (on a rigid road), the contacts ordered front to
    rear (stably), and the :class:`VehicleSystem`; ``per_contact`` arrays follow the order."""
    n = len(names)
    for row, k, c in zip(contacts, kt, ct):         # the tires, on a rigid road
        K += k * np.outer(row, row)
        C += c * np.outer(row, row)
    offsets = np.array(offsets)
    order = np.argsort(offsets, kind="stable")
    first = offsets[order[0]]
    lf = np.array(leaf, dtype=float).reshape(-1, 3)
    return VehicleSystem(
        kind=kind, dof_names=tuple(names), mass=M, stiffness=K, damping=C,
        contact_matrix=np.array(contacts)[order], axle_offsets=offsets[order] - first,
        static_loads=np.array(W)[order], tire_stiffness=np.array(kt)[order],
        tire_damping=np.array(ct)[order],
        leaf_matrix=np.array(leaf_rows).reshape(-1, n), leaf_friction=lf[:, 0],
        leaf_decay_length=lf[:, 1], leaf_initial=lf[:, 2],
        **{k: np.array(v)[order] for k, v in per_contact.items()})


@dataclass(frozen=True)
class Roll:
    """What a three-dimensional truck adds to the planar one (see :func:`assemble_3d`).

    Parameters
    ----------
    body_inertias : tuple of float
        Roll inertia of each rigid body (the truck; or the tractor and the trailer) [kg m^2].
    body_of_group : tuple of int
        Which body carries each axle group.
    track_width : float
        Left to right tire centres of every axle [m].
    suspension_spread : float
        Left to right springs of every group [m].
    axle_roll_gyration : float
        Roll radius of gyration of a group without its own ``roll_inertia`` [m].
    couplings : tuple
        ``(body_a, body_b, stiffness [N m/rad])``: roll springs between bodies (a fifth wheel).
    """

    body_inertias: tuple
    body_of_group: tuple
    track_width: float
    suspension_spread: float
    axle_roll_gyration: float
    couplings: tuple = ()


def assemble_3d(kind, body_names, body_mass, body_row, centres, sprung_loads, groups,
                suspensions, group_names, roll: Roll) -> VehicleSystem:
    """A three-dimensional vehicle: :func:`assemble`'s, plus roll, left and right.

    Every rigid body gets a roll DOF and every axle one (a walking beam also the opposite
    pitch of its left and right beams); every group's suspension is a left and a right spring
    ``suspension_spread`` apart, every axle a left and a right tire ``track_width`` apart, each
    with half the group's or axle's rates, damping, leaf friction and static load (a leaf
    spring per side keeps Fancher's law). A point at lateral offset ``e`` (positive to the
    right, +y) of a body or an axle moves by ``z + e phi``. Contacts come left then right for
    each axle, the left ones on track (lane) 0 and the right ones on track 1, each one wheel
    line at ``-+ track_width / 2`` from the centre line (``contact_lateral``). For motion
    symmetric about the centre line the roll DOFs stay at rest and the vehicle is the planar
    one of :func:`assemble` (docs/model.md §2.8).

    Parameters
    ----------
    kind, body_names, body_mass, body_row, centres, sprung_loads, groups, suspensions,
    group_names
        As :func:`assemble`.
    roll : Roll
        The roll inertias, geometry and couplings.
    """
    nb = len(body_names)
    n_bodies = len(roll.body_inertias)
    names = list(body_names) + [f"roll_{b}" for b in (
        ("body",) if n_bodies == 1 else ("tractor", "trailer")[:n_bodies])]
    broll = {b: nb + b for b in range(n_bodies)}
    blocks = []
    for g, name in zip(groups, group_names):
        blocks.append(len(names))
        if g.arrangement == "lumped" or g.n_axles == 1:
            names += [f"axle_{name}", f"axle_{name}_roll"]
        elif g.arrangement == "walking_beam":
            names += [f"axle_{name}", f"axle_{name}_pitch", f"axle_{name}_roll",
                      f"axle_{name}_pitch_lr"]
        else:
            for j in range(g.n_axles):
                names += [f"axle_{name}_{j + 1}", f"axle_{name}_{j + 1}_roll"]
    n = len(names)
    M = np.zeros((n, n))
    M[:nb, :nb] = body_mass
    for b, inertia in enumerate(roll.body_inertias):
        M[broll[b], broll[b]] = inertia
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    for a, b, k in roll.couplings:
        r = np.zeros(n); r[broll[a]], r[broll[b]] = 1.0, -1.0
        K += k * np.outer(r, r)
    contacts, offsets, W, kt, ct, lane, lateral = [], [], [], [], [], [], []
    leaf_rows, leaf = [], []
    sides = (-1.0, 1.0)
    et, es = 0.5 * roll.track_width, 0.5 * roll.suspension_spread

    def spring(row, s, share):
        _add_spring(K, C, leaf_rows, leaf, row, s, share)

    def body_at(gi, x, e):
        r = np.zeros(n)
        r[:nb] = body_row(gi, x)
        r[broll[roll.body_of_group[gi]]] += e
        return r

    def contact(row, x, load, k, c, side):
        contacts.append(row); offsets.append(x); W.append(0.5 * load)
        kt.append(0.5 * k); ct.append(0.5 * c)
        lane.append(0 if side < 0 else 1); lateral.append(side * et)

    for gi, (g, i0, xc, S, s) in enumerate(zip(groups, blocks, centres, sprung_loads,
                                               suspensions)):
        e = np.array(g.axle_offsets)
        load = S + g.mass * G
        i_roll = g.roll_inertia if g.roll_inertia is not None else \
            g.mass * roll.axle_roll_gyration ** 2
        if g.arrangement == "lumped" or g.n_axles == 1:
            M[i0, i0], M[i0 + 1, i0 + 1] = g.mass, i_roll
            for side in sides:
                row = np.zeros(n); row[i0], row[i0 + 1] = 1.0, side * et
                contact(row, xc, load, g.tire_stiffness * g.n_axles,
                        g.tire_damping * g.n_axles, side)
            for side in sides:
                susp = np.zeros(n); susp[i0], susp[i0 + 1] = 1.0, side * es
                spring(susp - body_at(gi, xc, side * es), s, 0.5)
        elif g.arrangement == "walking_beam":
            M[i0, i0], M[i0 + 1, i0 + 1] = g.mass, g.pitch_inertia
            M[i0 + 2, i0 + 2], M[i0 + 3, i0 + 3] = i_roll, g.pitch_inertia
            k = np.full(g.n_axles, g.tire_stiffness)
            A = np.array([[k.sum(), (k * e).sum()], [(k * e).sum(), (k * e * e).sum()]])
            yth = np.linalg.lstsq(A, [load, 0.0], rcond=None)[0]
            for j in range(g.n_axles):
                for side in sides:
                    # the side's beam pitches by theta + side * theta_lr
                    row = np.zeros(n)
                    row[i0], row[i0 + 1], row[i0 + 2], row[i0 + 3] = \
                        1.0, e[j], side * et, side * e[j]
                    contact(row, xc + e[j], k[j] * (yth[0] + e[j] * yth[1]), g.tire_stiffness,
                            g.tire_damping, side)
            for side in sides:
                susp = np.zeros(n); susp[i0], susp[i0 + 2] = 1.0, side * es
                spring(susp - body_at(gi, xc, side * es), s, 0.5)
        else:
            na = g.n_axles
            d = {side: [] for side in sides}
            for j in range(na):
                a = i0 + 2 * j
                M[a, a], M[a + 1, a + 1] = g.mass / na, i_roll / na
                for side in sides:
                    row = np.zeros(n); row[a], row[a + 1] = 1.0, side * et
                    contact(row, xc + e[j], load / na, g.tire_stiffness, g.tire_damping, side)
                for side in sides:
                    dj = np.zeros(n); dj[a], dj[a + 1] = 1.0, side * es
                    d[side].append(dj - body_at(gi, xc + e[j], side * es))
            see = float((e * e).sum())
            for side in sides:
                dd = np.array(d[side])
                rock = (e[:, None] * dd).sum(axis=0)
                for j in range(na):
                    row = dd[j] - (g.load_sharing * e[j] / see * rock if see > 0 else 0.0)
                    spring(row, s, 0.5 / na)
    return _system(kind + "3D", names, M, K, C, contacts, offsets, W, kt, ct, leaf_rows, leaf,
                   contact_lane=lane, contact_lateral=lateral)


def check_suspension(name, s):
    """``s`` if it is a suspension model, else a TypeError naming ``name``.

    Parameters
    ----------
    name : str
        Parameter name for the message.
    s : object
        The candidate.
    """
    if not isinstance(s, (LinearSuspension, LeafSpring)):
        raise TypeError(f"{name} must be LinearSuspension or LeafSpring, got {type(s).__name__}")
    return s
